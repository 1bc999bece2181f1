//! What lies behind the surface's openings, as the fragment shader takes
//! it (`anatomy.wgsl`): the eyeballs behind the lids, the teeth on their
//! arches, the tongue, and where in the surface's (U, V) domain each
//! opening lies. Plain numbers, which the caller makes from a face model
//! and its pose: the renderer knows no face.
//!
//! The surface stays one surface. A fragment inside an opening's lens is
//! shaded from the ray from the eye through it, cast onto what lies behind
//! (a sphere for an eyeball, elliptic cylinders for the rows of teeth, an
//! ellipsoid for the tongue, a dark throat beyond), so that nothing behind
//! the surface pokes through it and no gap shows beside the lids or lips:
//! where they close, the opening's image on the surface closes with them.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use super::creases::{CreaseUniforms, Creases};
use super::{srgb_to_linear, RenderError};

/// An opening in the (U, V) domain: the band between three rows
/// `u = [U_lower, U_middle, U_upper]` and two columns `v = [V_a, V_b]`, and
/// the lens inside it that opens: with `s` from `V_a` (0) to `V_b` (1) and
/// `t` piecewise linear in U through the rows (0, ½, 1), the points with
/// `½ − ½ o sin(π s)^lens[1] < t < ½ + ½ o sin(π s)^lens[0]`, where
/// `o = 1 − smoothstep(0.85, 1, shut)`; the lower margin raised by
/// `raise`: `½ − ½ o (1 − raise) sin(π s)^lens[1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opening {
    pub u: [f32; 3],
    pub v: [f32; 2],
    pub lens: [f32; 2],
    /// How far shut (0 open, 1 shut): the lids' curves close the band's
    /// image, and the last sliver closes by this.
    pub shut: f32,
    /// How far the lower margin rises towards the middle row (0 none, 1
    /// all the way): a lower lid pushed up over the eye.
    pub raise: f32,
}

/// An eyeball behind an opening (centimetres, the face's frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eyeball {
    pub opening: Opening,
    pub centre: Vec3,
    pub radius: f32,
    /// Where it looks now: a unit vector.
    pub gaze: Vec3,
    /// The iris's radius (of the limbus's circle on the ball).
    pub iris_radius: f32,
    /// The iris's colour, sRGB.
    pub iris_colour: [f32; 3],
}

/// A row of teeth on an elliptic arch: its front runs along
/// `x = a sin φ`, `z = z_edge − b (1 − cos φ)`, `|φ| < 75°`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Teeth {
    /// The incisal edge's midline point, at the teeth's front.
    pub edge: Vec3,
    pub half_width: f32,
    pub depth: f32,
    /// The crowns' height from the edge to the gums.
    pub height: f32,
}

/// The eyes (the face's right, then left), the mouth's opening, its teeth
/// and tongue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anatomy {
    pub eyes: [Eyeball; 2],
    pub mouth: Opening,
    /// Fixed to the skull.
    pub upper_teeth: Teeth,
    /// At rest, in the jaw's frame, which [`Anatomy::jaw`] carries.
    pub lower_teeth: Teeth,
    /// The jaw's rest frame to the face's: where the jaw's turn and slide
    /// take the lower teeth and the tongue (a rigid transform), and back.
    pub jaw: Mat4,
    pub jaw_inverse: Mat4,
    /// How far the tongue is out: 0 in, 1 out past the lips.
    pub tongue_out: f32,
    /// How much light gets into the mouth, 0 (the lips a slit: it shows
    /// dark) to 1 (parted).
    pub mouth_light: f32,
    /// U of the lowest row a tongue put out may show over (below the lips).
    pub tongue_floor: f32,
    /// The creases the expression shows on the skin.
    pub creases: Creases,
    /// The head's pose: the model's frame to the viewer's, a rigid
    /// transform that carries all of the above and the skin (the identity
    /// for a head at rest), and back.
    pub head: Mat4,
    pub head_inverse: Mat4,
}

impl Anatomy {
    /// Checks every number is finite and every size positive (what the
    /// shader divides by), so that a bad anatomy is refused here rather
    /// than drawn as garbage.
    pub fn validate(&self) -> Result<(), RenderError> {
        let uniforms = AnatomyUniforms::new(Some(self));
        let numbers = bytemuck::cast_slice::<_, f32>(std::slice::from_ref(&uniforms)).iter();
        let head = [self.head, self.head_inverse].map(|m| m.to_cols_array());
        if !numbers.chain(head.iter().flatten()).all(|x| x.is_finite()) {
            return Err(RenderError::Anatomy("a number is not finite".into()));
        }
        let openings = self.eyes.iter().map(|e| &e.opening).chain([&self.mouth]);
        let climbs = openings.clone().all(|o| o.u[0] < o.u[1] && o.u[1] < o.u[2] && o.v[0] != o.v[1]);
        let lenses = openings.flat_map(|o| o.lens).all(|k| k > 0.0);
        let eyes = self.eyes.iter().all(|e| e.radius > e.iris_radius && e.iris_radius > 0.0 && e.gaze.is_normalized());
        let teeth = [&self.upper_teeth, &self.lower_teeth]
            .iter()
            .all(|t| t.half_width > 0.0 && t.depth > 0.0 && t.height > 0.0);
        // The head's pose and its inverse undo each other.
        let rigid = (self.head * self.head_inverse).abs_diff_eq(Mat4::IDENTITY, 1e-3);
        if !(climbs && lenses && eyes && teeth && rigid && self.creases.scale.iter().all(|&x| x > 0.0)) {
            return Err(RenderError::Anatomy(
                "an opening's rows do not climb or its lens is not positive, or an eyeball, a row of teeth, the creases' scale or the head's pose is out of range".into(),
            ));
        }
        Ok(())
    }
}

/// The uniform block of `anatomy.wgsl`, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct AnatomyUniforms {
    flags: [f32; 4],
    eyes: [EyeUniforms; 2],
    mouth: OpeningUniforms,
    upper: ArchUniforms,
    lower: ArchUniforms,
    jaw: [[f32; 4]; 4],
    jaw_inverse: [[f32; 4]; 4],
    creases: CreaseUniforms,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct OpeningUniforms {
    u: [f32; 4],
    v: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct EyeUniforms {
    opening: OpeningUniforms,
    ball: [f32; 4],
    gaze: [f32; 4],
    iris: [f32; 4],
    raise: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ArchUniforms {
    edge: [f32; 4],
    shape: [f32; 4],
}

/// The pupil's radius per the iris's (3.5 mm in an 11.7 mm iris).
pub const PUPIL: f32 = 0.3;

impl AnatomyUniforms {
    /// None draws the surface alone (its openings' texture shows).
    pub(super) fn new(anatomy: Option<&Anatomy>) -> AnatomyUniforms {
        let Some(a) = anatomy else {
            return AnatomyUniforms::zeroed();
        };
        let opening = |o: &Opening| OpeningUniforms {
            u: [o.u[0], o.u[1], o.u[2], o.shut.clamp(0.0, 1.0)],
            v: [o.v[0], o.v[1], o.lens[0], o.lens[1]],
        };
        let eye = |e: &Eyeball| EyeUniforms {
            opening: opening(&e.opening),
            ball: e.centre.extend(e.radius).to_array(),
            gaze: e.gaze.extend(e.iris_radius).to_array(),
            iris: {
                let [r, g, b] = e.iris_colour.map(srgb_to_linear);
                [r, g, b, PUPIL]
            },
            raise: [e.opening.raise.clamp(0.0, 0.9), 0.0, 0.0, 0.0],
        };
        // The crowns run up from the upper edge, down from the lower.
        let arch = |t: &Teeth, way: f32| ArchUniforms {
            edge: t.edge.extend(t.height).to_array(),
            shape: [t.half_width, t.depth, way, 0.0],
        };
        AnatomyUniforms {
            flags: [1.0, a.tongue_out.clamp(0.0, 1.0), a.tongue_floor, a.mouth_light.clamp(0.0, 1.0)],
            eyes: [eye(&a.eyes[0]), eye(&a.eyes[1])],
            mouth: opening(&a.mouth),
            upper: arch(&a.upper_teeth, 1.0),
            lower: arch(&a.lower_teeth, -1.0),
            jaw: a.jaw.to_cols_array_2d(),
            jaw_inverse: a.jaw_inverse.to_cols_array_2d(),
            creases: CreaseUniforms::new(&a.creases),
        }
    }
}
