//! The method laid bare: line overlays of a rigged face, as the paper's
//! Figures 1 and 2 show it. The generating curves (those that the state's
//! controls move highlighted), the outlines of the patches, and the mesh's
//! wireframe.
//!
//! An [`Overlay`] only gathers points, segments and colours. Drawing them
//! is the renderer's business, and each line set maps onto one of its
//! `Lines`.

use crate::expr::{Expression, Rig};
use crate::face::CURVES;
use crate::pde::{push_run, Mesh};

/// Which overlays to show. All off by default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OverlayOptions {
    /// The 28 generating curves, as the surface carries them.
    pub curves: bool,
    /// The outlines of the nine patches.
    pub patches: bool,
    /// Every edge of the mesh.
    pub wireframe: bool,
}

impl OverlayOptions {
    /// The overlay names: `curves`, `patches`, `wireframe`.
    pub const NAMES: [&'static str; 3] = ["curves", "patches", "wireframe"];

    /// Options from names separated by spaces or commas ("curves patches"),
    /// lower case as listed. An unknown name is an error that names it and
    /// the known ones.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut options = Self::default();
        for name in text.split([' ', ',', '\t', '\n']).filter(|n| !n.is_empty()) {
            match name {
                "curves" => options.curves = true,
                "patches" => options.patches = true,
                "wireframe" => options.wireframe = true,
                _ => return Err(format!("unknown overlay {name:?} (overlays: {})", Self::NAMES.join(", "))),
            }
        }
        Ok(options)
    }

    pub fn any(&self) -> bool {
        self.curves || self.patches || self.wireframe
    }
}

/// The colours of the overlays, sRGB with straight alpha.
pub mod colours {
    /// The wireframe: a thin dark veil.
    pub const WIREFRAME: [f32; 4] = [0.08, 0.1, 0.14, 0.45];
    /// The patch outlines: cyan.
    pub const PATCHES: [f32; 4] = [0.0, 0.78, 0.95, 1.0];
    /// A generating curve at rest: white.
    pub const CURVE: [f32; 4] = [1.0, 1.0, 1.0, 0.9];
    /// A generating curve the state's controls move: orange.
    pub const MOVED: [f32; 4] = [1.0, 0.5, 0.05, 1.0];
}

/// One set of lines: segments (pairs of point indices) between the mesh's
/// vertices (`points` none) or between points of its own, in one colour.
#[derive(Clone, Copy, Debug)]
pub struct LineSet<'a> {
    pub points: Option<&'a [[f32; 3]]>,
    pub segments: &'a [u32],
    pub colour: [f32; 4],
}

/// The overlays of one face, with storage reused from update to update.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    options: OverlayOptions,
    /// (patches, nu, nv) of the mesh the segments below were made for.
    shape: Option<(usize, usize, usize)>,
    wireframe: Vec<u32>,
    outlines: Vec<u32>,
    /// Every curve's points, curve by curve, and the segments along each.
    curve_points: Vec<[f32; 3]>,
    curve_segments: Vec<u32>,
    /// The moved curves' points (a copy, drawn over the others) and segments.
    moved_points: Vec<[f32; 3]>,
    moved_segments: Vec<u32>,
}

impl Overlay {
    pub fn new(options: OverlayOptions) -> Self {
        Self { options, ..Self::default() }
    }

    pub fn options(&self) -> OverlayOptions {
        self.options
    }

    /// Gathers the overlays of `mesh`, the rig's last mesh of `state`
    /// ([`Rig::update`]): the curves are the rig's mesher's
    /// [`curve_points`](crate::pde::Mesher::curve_points), so they lie on it.
    pub fn update(&mut self, rig: &Rig, state: &Expression, mesh: &Mesh) {
        let mut curves = Vec::new();
        if self.options.curves {
            rig.mesher().curve_points(&mut curves);
        }
        self.update_with(rig, state, mesh, &curves);
    }

    /// As [`Overlay::update`], with the curves given: `3P + 1` curves of
    /// the mesh's `nv` points, curve by curve, as
    /// [`curve_points`](crate::pde::Mesher::curve_points) or
    /// [`GridTables::curve_points`](crate::pde::GridTables::curve_points)
    /// give them. `mesh` gives only the grid's shape here (its positions
    /// need not be made); the curves are read only when their option is on.
    ///
    /// # Panics
    /// If the curves option is on and `curves` is not of the mesh's shape.
    pub fn update_with(&mut self, rig: &Rig, state: &Expression, mesh: &Mesh, curves: &[[f32; 3]]) {
        if !self.options.any() {
            return;
        }
        let shape = (mesh.patches(), mesh.nu(), mesh.nv());
        if self.shape != Some(shape) {
            self.shape = Some(shape);
            self.wireframe = mesh.grid_lines();
            self.outlines = mesh.patch_outlines();
            self.curve_segments.clear();
            for c in 0..CURVES {
                push_run(&mut self.curve_segments, c * shape.2..(c + 1) * shape.2);
            }
        }
        if !self.options.curves {
            return;
        }
        assert_eq!(curves.len(), CURVES * shape.2, "the curves are not of the mesh's shape");
        self.curve_points.clear();
        self.curve_points.extend_from_slice(curves);
        let nv = shape.2;
        let moved = rig.moved_curves(state);
        self.moved_points.clear();
        for (c, _) in moved.iter().enumerate().filter(|(_, &m)| m) {
            self.moved_points.extend_from_slice(&self.curve_points[c * nv..(c + 1) * nv]);
        }
        let count = self.moved_points.len() / nv.max(1);
        self.moved_segments.clear();
        for k in 0..count {
            push_run(&mut self.moved_segments, k * nv..(k + 1) * nv);
        }
    }

    /// The line sets to draw, back to front (each only when its option is
    /// on): the wireframe, the curves at rest, the patch outlines, the moved
    /// curves. Where they coincide the later wins: a curve on a patch join
    /// shows as the join unless the state moves it.
    pub fn sets(&self) -> Vec<LineSet<'_>> {
        let mut out = Vec::new();
        let on_mesh = |segments, colour| LineSet { points: None, segments, colour };
        let (curves, moved) = (Some(&self.curve_points[..]), Some(&self.moved_points[..]));
        if self.options.wireframe {
            out.push(on_mesh(&self.wireframe[..], colours::WIREFRAME));
        }
        if self.options.curves {
            out.push(LineSet { points: curves, segments: &self.curve_segments, colour: colours::CURVE });
        }
        if self.options.patches {
            out.push(on_mesh(&self.outlines[..], colours::PATCHES));
        }
        if self.options.curves {
            out.push(LineSet { points: moved, segments: &self.moved_segments, colour: colours::MOVED });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::face;
    use crate::pde::{MeshOptions, SolverOptions};

    #[test]
    fn options_parse_names_and_refuse_unknown_ones() {
        assert_eq!(OverlayOptions::parse(""), Ok(OverlayOptions::default()));
        let all = OverlayOptions { curves: true, patches: true, wireframe: true };
        assert_eq!(OverlayOptions::parse(" curves,patches  wireframe"), Ok(all));
        assert!(OverlayOptions::parse("Curves").is_err(), "names are lower case");
        let err = OverlayOptions::parse("curves grid").unwrap_err();
        assert_eq!(err, "unknown overlay \"grid\" (overlays: curves, patches, wireframe)");
    }

    #[test]
    fn the_overlay_follows_the_mesh_and_highlights_what_moves() {
        let james = face::builtin("james").unwrap();
        let mut rig = Rig::new(&james, &SolverOptions::default(), &MeshOptions::default()).unwrap();
        let state = Expression::parse("au2-left").unwrap();
        let mesh = rig.mesh(&state).unwrap();
        let all = OverlayOptions { curves: true, patches: true, wireframe: true };
        let mut overlay = Overlay::new(all);
        overlay.update(&rig, &state, &mesh);
        let sets = overlay.sets();
        let colours: Vec<_> = sets.iter().map(|s| s.colour).collect();
        assert_eq!(colours, [colours::WIREFRAME, colours::CURVE, colours::PATCHES, colours::MOVED]);
        let (curves, moved) = (sets[1], sets[3]);
        assert_eq!(sets[0].segments, &mesh.grid_lines()[..]);
        let nv = mesh.nv();
        assert_eq!(curves.points.unwrap().len(), 28 * nv);
        assert_eq!(curves.segments.len(), 28 * 2 * (nv - 1));
        // Curve 1 (the chin, a patch's first knot) is the mesh's first row,
        // to rounding (the two sum in other orders).
        let tolerance = 1e-5 * james.size() as f32;
        for (p, q) in curves.points.unwrap()[..nv].iter().zip(&mesh.positions()[..nv]) {
            assert!((0..3).all(|k| (p[k] - q[k]).abs() < tolerance), "{p:?} against {q:?}");
        }
        // The moved set is a copy of exactly the moved curves.
        let which: Vec<usize> = (0..28).filter(|&c| rig.moved_curves(&state)[c]).collect();
        let points = moved.points.unwrap();
        assert_eq!(points.len(), which.len() * nv);
        assert!(!which.is_empty());
        for (k, &c) in which.iter().enumerate() {
            assert_eq!(points[k * nv..(k + 1) * nv], curves.points.unwrap()[c * nv..(c + 1) * nv]);
        }
        assert_eq!(moved.segments.len(), which.len() * 2 * (nv - 1));
        // Neutral: nothing moved, nothing highlighted.
        let neutral = Expression::neutral();
        let mesh = rig.mesh(&neutral).unwrap();
        overlay.update(&rig, &neutral, &mesh);
        let moved = overlay.sets()[3];
        assert!(moved.points.unwrap().is_empty() && moved.segments.is_empty());
        assert!(Overlay::new(OverlayOptions::default()).sets().is_empty());
    }
}
