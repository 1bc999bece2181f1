//! The eyes and the mouth's interior as triangle meshes of their own, for
//! export (OBJ, glTF): what a renderer casts rays onto (`render::anatomy`)
//! made solid, each part with its material, and which of the surface's
//! triangles a state's openings leave out, so that they show through.
//!
//! The parts take the state's pose as plain numbers (where each eye looks,
//! the jaw's transform, how far the tongue is out), so that this module
//! knows no expression.

use std::f64::consts::PI;

use glam::{DMat4, DVec3};

use crate::face::anatomy::{Anatomy, Arch, Opening, MAX_ARCH_ANGLE};
#[cfg(feature = "gltf-export")]
use crate::pde::{GlbMaterial, GlbPart};
use crate::pde::{MeshArrays, ObjMaterial, ObjPart, OBJ_MATERIAL};

/// What a part is made of: its material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stuff {
    Sclera,
    Iris,
    Pupil,
    Teeth,
    Gums,
    Tongue,
    /// The mouth's inside, behind the teeth: a dark lining that closes the
    /// surface's mouth opening from behind.
    Mouth,
}

impl Stuff {
    /// Its material's name in a file.
    pub fn name(self) -> &'static str {
        match self {
            Stuff::Sclera => "sclera",
            Stuff::Iris => "iris",
            Stuff::Pupil => "pupil",
            Stuff::Teeth => "teeth",
            Stuff::Gums => "gums",
            Stuff::Tongue => "tongue",
            Stuff::Mouth => "mouth",
        }
    }

    /// Its colour, linear light, as the renderer shades it (for the iris,
    /// a grey: an export takes the model's own, [`Anatomy::iris_linear`]).
    pub fn colour(self) -> [f32; 3] {
        match self {
            Stuff::Sclera => [0.5, 0.46, 0.42],
            Stuff::Iris => [0.2, 0.2, 0.2],
            Stuff::Pupil => [0.006, 0.005, 0.006],
            Stuff::Teeth => [0.8, 0.73, 0.58],
            Stuff::Gums => [0.45, 0.1, 0.1],
            Stuff::Tongue => [0.42, 0.09, 0.09],
            Stuff::Mouth => [0.05, 0.012, 0.014],
        }
    }
}

/// A part: its name, what it is made of, and its triangles (counter-clockwise
/// seen from where its normals point), in the face's frame (cm).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    pub name: &'static str,
    pub stuff: Stuff,
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

/// A state of the parts: where each eye looks (the face's right first; unit
/// vectors), the jaw's transform (which carries the lower teeth, their gums
/// and the tongue), how far the tongue is out (0 to 1), and how far each
/// eye's lids are shut and its lower lid raised (which the openings follow).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartPose {
    pub gazes: [DVec3; 2],
    pub jaw: DMat4,
    pub tongue_out: f64,
    pub shut: [f64; 2],
    pub raise: [f64; 2],
}

/// A state of a face as a file holds it: which of the surface's triangles
/// its openings leave, and its parts.
#[derive(Clone, Debug, PartialEq)]
pub struct Export {
    /// The surface's triangles outside the openings.
    pub skin: Vec<u32>,
    pub parts: Vec<Part>,
    /// The irises' colour (linear).
    pub iris: [f32; 3],
}

impl Export {
    /// `anatomy` in `pose` over a surface of `uvs` and `indices` (a mesh's,
    /// of the solver's knots `u_knots`).
    pub fn new(anatomy: &Anatomy, pose: &PartPose, uvs: &[[f32; 2]], indices: &[u32], u_knots: &[f64; 4]) -> Export {
        let eyes = [Opening::eye(false, u_knots), Opening::eye(true, u_knots)];
        let mouth = Opening::mouth(u_knots);
        let skin = indices
            .chunks_exact(3)
            .filter(|t| !opened([0, 1, 2].map(|k| uvs[t[k] as usize]), &eyes, &mouth, pose.shut, pose.raise))
            .flatten()
            .copied()
            .collect();
        Export { skin, parts: anatomy.parts(pose), iris: anatomy.iris_linear() }
    }

    /// The colour of `stuff`'s material (linear): the irises' own.
    fn colour(&self, stuff: Stuff) -> [f32; 3] {
        if stuff == Stuff::Iris {
            self.iris
        } else {
            stuff.colour()
        }
    }

    /// Every kind of stuff among the parts, once, in order.
    fn stuffs(&self) -> Vec<Stuff> {
        let mut stuffs: Vec<Stuff> = Vec::new();
        for part in &self.parts {
            if !stuffs.contains(&part.stuff) {
                stuffs.push(part.stuff);
            }
        }
        stuffs
    }

    /// The OBJ's parts: the surface (`skin`'s arrays, this state's
    /// triangles) in material `face`, then each part in its stuff's.
    pub fn obj<'a>(&'a self, skin: MeshArrays<'a>) -> Vec<ObjPart<'a>> {
        let surface = ObjPart {
            name: "skin",
            material: OBJ_MATERIAL,
            positions: skin.positions,
            normals: skin.normals,
            uvs: skin.uvs,
            indices: &self.skin,
        };
        let parts = self.parts.iter().map(|p| ObjPart {
            name: p.name,
            material: p.stuff.name(),
            positions: &p.positions,
            normals: &p.normals,
            uvs: &[],
            indices: &p.indices,
        });
        std::iter::once(surface).chain(parts).collect()
    }

    /// The OBJ's materials: `face` (white, `texture` its map), then each
    /// stuff's colour.
    pub fn obj_materials<'a>(&self, texture: Option<&'a str>) -> Vec<ObjMaterial<'a>> {
        let face = ObjMaterial { name: OBJ_MATERIAL, colour: [1.0; 3], texture };
        let stuffs =
            self.stuffs().into_iter().map(|s| ObjMaterial { name: s.name(), colour: self.colour(s), texture: None });
        std::iter::once(face).chain(stuffs).collect()
    }

    #[cfg(feature = "gltf-export")]
    /// The glTF's parts: the surface named `name` in material `skin`
    /// (`skin_colour` times the file's texture where `textured`), then each
    /// part in its stuff's material (the wet ones glossier).
    pub fn glb<'a>(
        &'a self,
        skin: MeshArrays<'a>,
        name: &'a str,
        skin_colour: [f32; 4],
        textured: bool,
    ) -> Vec<GlbPart<'a>> {
        let surface = GlbPart {
            name,
            mesh: MeshArrays { indices: &self.skin, ..skin },
            material: GlbMaterial { name: "skin", colour: skin_colour, textured, roughness: 0.6 },
        };
        let parts = self.parts.iter().map(|p| {
            let [r, g, b] = self.colour(p.stuff);
            let roughness = match p.stuff {
                Stuff::Sclera | Stuff::Iris | Stuff::Pupil => 0.15,
                Stuff::Teeth | Stuff::Tongue | Stuff::Gums => 0.35,
                Stuff::Mouth => 0.9,
            };
            GlbPart {
                name: p.name,
                mesh: MeshArrays { positions: &p.positions, normals: &p.normals, uvs: &[], indices: &p.indices },
                material: GlbMaterial { name: p.stuff.name(), colour: [r, g, b, 1.0], textured: false, roughness },
            }
        });
        std::iter::once(surface).chain(parts).collect()
    }
}

/// Segments around a sphere, rings along it, teeth per half arch.
const SEGMENTS: usize = 24;
const RINGS: usize = 16;

/// The teeth's widths from the midline, for an arch 2.6 cm across its half
/// (upper) or 2.45 (lower): incisors, canine, premolars, molars.
const UPPER_WIDTHS: [f64; 7] = [0.85, 0.66, 0.77, 0.7, 0.66, 1.0, 0.9];
const LOWER_WIDTHS: [f64; 7] = [0.53, 0.59, 0.69, 0.71, 0.71, 1.1, 1.0];

/// Triangles being built.
#[derive(Default)]
struct Builder {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
}

impl Builder {
    fn vertex(&mut self, p: DVec3, n: DVec3) -> u32 {
        self.positions.push(p.as_vec3().to_array());
        self.normals.push(n.normalize_or_zero().as_vec3().to_array());
        self.positions.len() as u32 - 1
    }

    /// A quad a, b, c, d (counter-clockwise), flat, facing `n`.
    fn quad(&mut self, [a, b, c, d]: [DVec3; 4], n: DVec3) {
        let k = [a, b, c, d].map(|p| self.vertex(p, n));
        self.indices.extend([k[0], k[1], k[2], k[0], k[2], k[3]]);
    }

    /// A grid of `(rows + 1) × (columns + 1)` vertices from `at(row,
    /// column) -> (position, normal)`, in triangles facing the normals
    /// (counter-clockwise when rows run along `a`, columns along `b` and
    /// `a × b` is the normal).
    fn grid(&mut self, rows: usize, columns: usize, at: impl Fn(usize, usize) -> (DVec3, DVec3)) {
        let first = self.positions.len() as u32;
        for r in 0..=rows {
            for c in 0..=columns {
                let (p, n) = at(r, c);
                self.vertex(p, n);
            }
        }
        let w = columns as u32 + 1;
        for r in 0..rows as u32 {
            for c in 0..columns as u32 {
                let (a, b) = (first + r * w + c, first + (r + 1) * w + c);
                self.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }

    fn transformed(mut self, m: &DMat4) -> Builder {
        for (p, n) in self.positions.iter_mut().zip(&mut self.normals) {
            *p = m.transform_point3(DVec3::from_array(p.map(f64::from))).as_vec3().to_array();
            *n = m.transform_vector3(DVec3::from_array(n.map(f64::from))).normalize_or_zero().as_vec3().to_array();
        }
        self
    }

    fn part(self, name: &'static str, stuff: Stuff) -> Part {
        Part { name, stuff, positions: self.positions, normals: self.normals, indices: self.indices }
    }
}

/// Two unit vectors square to `g` and to each other.
fn frame(g: DVec3) -> (DVec3, DVec3) {
    let side = g.cross(if g.y.abs() > 0.9 { DVec3::X } else { DVec3::Y }).normalize();
    (side, g.cross(side))
}

/// The band of a sphere (centre, radius) between the angles `from` and
/// `to` from its axis `g`, facing out.
fn sphere_band(centre: DVec3, radius: f64, g: DVec3, (from, to): (f64, f64), rings: usize) -> Builder {
    let (e1, e2) = frame(g);
    let mut b = Builder::default();
    b.grid(rings, SEGMENTS, |r, c| {
        let theta = from + (to - from) * r as f64 / rings as f64;
        let phi = 2.0 * PI * c as f64 / SEGMENTS as f64;
        let n = theta.cos() * g + theta.sin() * (phi.cos() * e1 + phi.sin() * e2);
        (centre + radius * n, n)
    });
    b
}

/// An ellipsoid (centre, radii along x, y, z), facing out.
fn ellipsoid(centre: DVec3, radii: DVec3) -> Builder {
    let mut b = Builder::default();
    b.grid(RINGS, SEGMENTS, |r, c| {
        let theta = PI * r as f64 / RINGS as f64;
        let phi = 2.0 * PI * c as f64 / SEGMENTS as f64;
        let unit = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
        (centre + unit * radii, unit / radii)
    });
    b
}

/// Where along an arch's front the arc length from the midline reaches
/// `length` (cm), by the arc's length summed over fine steps of φ.
fn angle_at(arch: &Arch, length: f64) -> f64 {
    let (a, b) = (arch.half_width, arch.depth);
    let (mut phi, mut run) = (0.0, 0.0);
    let step = 1e-3;
    while run < length && phi < MAX_ARCH_ANGLE {
        run += step * (a * a * phi.cos().powi(2) + b * b * phi.sin().powi(2)).sqrt();
        phi += step;
    }
    phi.min(MAX_ARCH_ANGLE)
}

/// A row of teeth on `arch`, each a block from its edge along the crowns
/// (`up` +1 for the upper row, −1 for the lower), its front on the arch,
/// its back 0.7 of a centimetre (scaled) inside, a gap of 4 % between
/// neighbours; and the gums above (below) them, a band along the front.
fn teeth_and_gums(arch: &Arch, widths: &[f64; 7], scale: f64, up: f64) -> (Builder, Builder) {
    let (a, b) = (arch.half_width, arch.depth);
    let zc = arch.edge.z - b;
    let thick = 0.7 * scale;
    let on = |phi: f64, inset: f64, y: f64| DVec3::new((a - inset) * phi.sin(), y, zc + (b - inset) * phi.cos());
    let outward = |phi: f64| DVec3::new(phi.sin() / a, 0.0, phi.cos() / b).normalize();
    let mut teeth = Builder::default();
    for side in [-1.0, 1.0] {
        let mut start = 0.0;
        for (k, w) in widths.iter().enumerate() {
            let width = w * scale;
            let (p0, p1) = (angle_at(arch, start + 0.02 * width), angle_at(arch, start + 0.98 * width));
            start += width;
            if p1 - p0 < 0.01 {
                // The arch is full: no room for the back molars.
                break;
            }
            let crown = arch.height * if k > 2 { 0.8 } else { 1.0 };
            let (y0, y1) = (arch.edge.y, arch.edge.y + up * crown);
            let (f0, f1) = (side * p0, side * p1);
            // Corners: front/back × near/far edge of the crown × the tooth's two sides.
            let c = |phi: f64, inset: f64, y: f64| on(phi, inset, y);
            let (fa, fb, fc, fd) = (c(f0, 0.0, y0), c(f1, 0.0, y0), c(f1, 0.0, y1), c(f0, 0.0, y1));
            let (ba, bb, bc, bd) = (c(f0, thick, y0), c(f1, thick, y0), c(f1, thick, y1), c(f0, thick, y1));
            let mid = 0.5 * (f0 + f1);
            // Wound so that each face's front is outward, whichever side and row.
            let turn = side * up;
            let face = |t: &mut Builder, q: [DVec3; 4], n: DVec3| {
                if turn > 0.0 {
                    t.quad(q, n)
                } else {
                    t.quad([q[0], q[3], q[2], q[1]], n)
                }
            };
            face(&mut teeth, [fa, fb, fc, fd], outward(mid));
            face(&mut teeth, [bb, ba, bd, bc], -outward(mid));
            face(&mut teeth, [ba, bb, fb, fa], DVec3::new(0.0, -up, 0.0));
            face(&mut teeth, [fd, fc, bc, bd], DVec3::new(0.0, up, 0.0));
            let along = |phi: f64| DVec3::new(a * phi.cos(), 0.0, -b * phi.sin()).normalize() * side;
            face(&mut teeth, [fa, fd, bd, ba], -along(f0));
            face(&mut teeth, [fb, bb, bc, fc], along(f1));
        }
    }
    let mut gums = Builder::default();
    let (g0, g1) = (arch.edge.y + up * arch.height, arch.edge.y + up * (arch.height + 0.35 * scale));
    gums.grid(1, 2 * SEGMENTS, |r, c| {
        let phi = MAX_ARCH_ANGLE * (2.0 * c as f64 / (2 * SEGMENTS) as f64 - 1.0);
        let y = if (r == 0) == (up > 0.0) { g0 } else { g1 };
        (on(phi, -0.02 * scale, y), outward(phi))
    });
    (teeth, gums)
}

impl Anatomy {
    /// The eyes and the mouth's interior in `pose`, as meshes (see the
    /// module docs): per eye its sclera, iris and pupil (the ball about its
    /// gaze, the iris's and pupil's rims exact rings, the pupil 0.3 of the
    /// iris); the upper teeth and gums as they rest, the lower ones, the
    /// tongue (as the renderer places it, put out by `tongue_out`) and the
    /// mouth's lining carried by the jaw (its lower half by its height).
    pub fn parts(&self, pose: &PartPose) -> Vec<Part> {
        let mut parts = Vec::new();
        for (k, eye) in self.eyes.iter().enumerate() {
            let g = pose.gazes[k].normalize();
            let iris = (eye.iris_radius / eye.radius).clamp(0.0, 1.0).asin();
            let pupil = (0.3 * eye.iris_radius / eye.radius).asin();
            let names = if k == 0 {
                ["right sclera", "right iris", "right pupil"]
            } else {
                ["left sclera", "left iris", "left pupil"]
            };
            parts.push(sphere_band(eye.centre, eye.radius, g, (iris, PI), RINGS).part(names[0], Stuff::Sclera));
            parts.push(sphere_band(eye.centre, eye.radius, g, (pupil, iris), 4).part(names[1], Stuff::Iris));
            parts.push(sphere_band(eye.centre, eye.radius, g, (0.0, pupil), 3).part(names[2], Stuff::Pupil));
        }
        let mouth = &self.mouth;
        let (upper, lower) = (&mouth.upper_teeth, &mouth.lower_teeth);
        let (teeth, gums) = teeth_and_gums(upper, &UPPER_WIDTHS, upper.half_width / 2.6, 1.0);
        parts.push(teeth.part("upper teeth", Stuff::Teeth));
        parts.push(gums.part("upper gums", Stuff::Gums));
        let (teeth, gums) = teeth_and_gums(lower, &LOWER_WIDTHS, lower.half_width / 2.45, -1.0);
        parts.push(teeth.transformed(&pose.jaw).part("lower teeth", Stuff::Teeth));
        parts.push(gums.transformed(&pose.jaw).part("lower gums", Stuff::Gums));
        let (centre, radii) = self.tongue(pose.tongue_out);
        parts.push(ellipsoid(centre, radii).transformed(&pose.jaw).part("tongue", Stuff::Tongue));
        parts.push(self.lining(&pose.jaw).part("mouth", Stuff::Mouth));
        parts
    }

    /// The tongue's ellipsoid in the jaw's rest frame, as `anatomy.wgsl`'s
    /// `tongue_hit` places it: behind the lower teeth, its top at their
    /// edge; put out (`out` to 1), risen onto them, narrower, slid forward
    /// past the lips.
    pub fn tongue(&self, out: f64) -> (DVec3, DVec3) {
        let lower = &self.mouth.lower_teeth;
        let out = out.clamp(0.0, 1.0);
        let radii = DVec3::new(
            0.8 * lower.half_width * (1.0 - 0.35 * out),
            0.65 * lower.height * (1.0 - 0.3 * out),
            0.55 * lower.depth,
        );
        let centre = DVec3::new(
            0.0,
            lower.edge.y - 0.72 * lower.height + 0.55 * out * lower.height,
            lower.edge.z - 0.64 * lower.depth + 0.72 * out * lower.depth,
        );
        (centre, radii)
    }

    /// The mouth's lining: the back of an ellipsoid behind the lips, its
    /// front at the upper teeth's, as wide as their arch and as tall as the
    /// crowns of both rows; its points below the teeth's edges carried by
    /// the jaw as far as they are below, so that it opens with it. Wound to
    /// face inward (it is seen from inside).
    fn lining(&self, jaw: &DMat4) -> Builder {
        let (upper, lower) = (&self.mouth.upper_teeth, &self.mouth.lower_teeth);
        let y = 0.5 * (upper.edge.y + lower.edge.y);
        let radii = DVec3::new(0.95 * upper.half_width, 1.3 * (upper.height + lower.height), upper.depth + 0.1);
        let centre = DVec3::new(0.0, y, upper.edge.z - upper.depth);
        let mut b = Builder::default();
        b.grid(RINGS, SEGMENTS, |r, c| {
            let theta = PI * r as f64 / RINGS as f64;
            // The back half only: φ from the one side round behind to the other.
            let phi = PI * c as f64 / SEGMENTS as f64;
            let unit = DVec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            let p = centre + unit * radii;
            let below = ((y - p.y) / radii.y).clamp(0.0, 1.0);
            let carried = p.lerp(jaw.transform_point3(p), below);
            (carried, -(unit / radii))
        });
        b
    }
}

/// Whether a state's openings leave out a triangle of the surface whose
/// corners lie at `(U, V)` `corners`: its centre lies inside an eye's lens
/// (shut by `shut`, raised by `raise`) or the mouth's.
pub fn opened(corners: [[f32; 2]; 3], eyes: &[Opening; 2], mouth: &Opening, shut: [f64; 2], raise: [f64; 2]) -> bool {
    let (u, v) = (
        corners.iter().map(|c| c[0] as f64).sum::<f64>() / 3.0,
        corners.iter().map(|c| c[1] as f64).sum::<f64>() / 3.0,
    );
    let open = |shut: f64| {
        let x = ((shut - 0.85) / 0.15).clamp(0.0, 1.0);
        1.0 - x * x * (3.0 - 2.0 * x)
    };
    (0..2).any(|k| eyes[k].inside_raised(u, v, open(shut[k]), raise[k])) || mouth.inside(u, v, 1.0)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::face;

    fn rest(anatomy: &Anatomy) -> PartPose {
        PartPose {
            gazes: anatomy.eyes.map(|e| e.gaze),
            jaw: DMat4::IDENTITY,
            tongue_out: 0.0,
            shut: [0.0; 2],
            raise: [0.0; 2],
        }
    }

    #[test]
    fn the_parts_are_whole_and_where_the_anatomy_puts_them() {
        let james = face::builtin("james").unwrap();
        let anatomy = *james.anatomy();
        let parts = anatomy.parts(&rest(&anatomy));
        let names: Vec<&str> = parts.iter().map(|p| p.name).collect();
        assert_eq!(names.len(), 12, "{names:?}");
        for part in &parts {
            assert!(!part.indices.is_empty() && part.indices.len() % 3 == 0, "{}", part.name);
            assert!(part.indices.iter().all(|&i| (i as usize) < part.positions.len()), "{}", part.name);
            assert!(part.positions.iter().flatten().all(|x| x.is_finite()), "{}", part.name);
            assert_eq!(part.positions.len(), part.normals.len());
        }
        // Each eye's parts lie on its ball; the pupil is where it looks.
        for (k, eye) in anatomy.eyes.iter().enumerate() {
            for part in &parts[3 * k..3 * k + 3] {
                for p in &part.positions {
                    let d = DVec3::from_array(p.map(f64::from)).distance(eye.centre);
                    assert!((d - eye.radius).abs() < 1e-5, "{}: {d}", part.name);
                }
            }
            let pupil = &parts[3 * k + 2];
            let apex = eye.centre + eye.radius * eye.gaze;
            assert!(pupil.positions.iter().any(|p| DVec3::from_array(p.map(f64::from)).distance(apex) < 1e-5));
        }
        // The upper incisors' front edge at the anatomy's edge; the teeth's
        // faces point outward (away from the block's middle).
        let teeth = &parts[6];
        let edge = anatomy.mouth.upper_teeth.edge;
        let nearest = teeth.positions.iter().map(|p| DVec3::from_array(p.map(f64::from)).distance(edge));
        assert!(nearest.fold(f64::INFINITY, f64::min) < 0.05, "the incisors at the edge");
        // Six faces of two triangles per tooth, the front face first.
        for tri in teeth.indices.chunks_exact(6 * 6) {
            let p = |i: u32| DVec3::from_array(teeth.positions[i as usize].map(f64::from));
            let n = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
            let normal = DVec3::from_array(teeth.normals[tri[0] as usize].map(f64::from));
            assert!(n.dot(normal) > 0.0, "the first face of each tooth winds to its normal: {n}, {normal}");
        }
    }

    #[test]
    fn the_jaw_carries_the_lower_parts_and_the_gaze_turns_the_eye() {
        let james = face::builtin("james").unwrap();
        let anatomy = *james.anatomy();
        let down = DMat4::from_translation(DVec3::new(0.0, -1.0, 0.0));
        let turned = DVec3::new(0.5, 0.0, 0.75f64.sqrt());
        let pose = PartPose { gazes: [turned, anatomy.eyes[1].gaze], jaw: down, ..rest(&anatomy) };
        let (before, after) = (anatomy.parts(&rest(&anatomy)), anatomy.parts(&pose));
        for (b, a) in before.iter().zip(&after) {
            let moved = b.positions.iter().zip(&a.positions).map(|(p, q)| (p[1] - q[1]).abs()).fold(0.0, f32::max);
            let carried = ["lower teeth", "lower gums", "tongue"].contains(&b.name);
            if carried {
                assert!((moved - 1.0).abs() < 1e-5, "{} drops with the jaw", b.name);
            }
            if b.name.starts_with("upper") {
                assert_eq!(moved, 0.0, "{} stays", b.name);
            }
        }
        let pupil = &after[2];
        let centre = pupil.positions.iter().map(|p| DVec3::from_array(p.map(f64::from))).sum::<DVec3>()
            / pupil.positions.len() as f64;
        assert!((centre - anatomy.eyes[0].centre).normalize().dot(turned) > 0.99, "the right pupil looks left");
    }

    #[test]
    fn the_openings_leave_out_the_triangles_inside_them() {
        let knots = crate::pde::DEFAULT_U_KNOTS;
        let eyes = [Opening::eye(false, &knots), Opening::eye(true, &knots)];
        let mouth = Opening::mouth(&knots);
        let at = |o: &Opening, s: f64, t: f64| {
            let v = o.v[0] + s * (o.v[1] - o.v[0]);
            let u = if t < 0.5 {
                o.u[0] + 2.0 * t * (o.u[1] - o.u[0])
            } else {
                o.u[1] + (2.0 * t - 1.0) * (o.u[2] - o.u[1])
            };
            [u as f32, v as f32]
        };
        let tri = |o: &Opening, s: f64, t: f64| [at(o, s, t), at(o, s + 0.01, t), at(o, s, t + 0.01)];
        let (open, shut) = ([0.0; 2], [1.0; 2]);
        assert!(opened(tri(&eyes[0], 0.5, 0.5), &eyes, &mouth, open, [0.0; 2]), "mid-eye, open");
        assert!(!opened(tri(&eyes[0], 0.5, 0.5), &eyes, &mouth, shut, [0.0; 2]), "mid-eye, shut");
        assert!(!opened(tri(&eyes[1], 0.5, -0.1), &eyes, &mouth, open, [0.0; 2]), "below the lens");
        assert!(!opened(tri(&eyes[1], 0.5, 0.3), &eyes, &mouth, open, [0.8; 2]), "a raised lower lid covers it");
        assert!(opened(tri(&mouth, 0.5, 0.5), &eyes, &mouth, open, [0.0; 2]), "between the lips");
        assert!(!opened(tri(&mouth, 0.5, 1.5), &eyes, &mouth, open, [0.0; 2]), "the upper lip");
    }
}
