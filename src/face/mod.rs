//! The face model: 28 generating curves of 23 points, their JSON format and
//! validation, and the closed curves and meshes the solver makes of them.
//!
//! This module knows the solver, but nothing of GPUs or JavaScript.

mod anatomy;
mod model;
mod parts;
mod test_face;

pub use anatomy::{
    curve_u, point_v, Anatomy, AnatomyError, Arch, Eye, Mouth, Opening, DEFAULT_IRIS_COLOUR, EYE_LENS, MAX_ARCH_ANGLE,
    MAX_LOOK, MOUTH_LENS,
};
pub use model::{
    FaceCurve, FaceModel, ModelError, ModelMeta, COINCIDENT_TOLERANCE, CURVES, FLAT_TOLERANCE, FORMAT, FORMAT_VERSION,
    MAX_COORDINATE, MAX_MODEL_BYTES, MIDLINE_POINT, POINTS, SAMPLES,
};
pub use parts::{opened, Export, Part, PartPose, Stuff};
pub use test_face::analytic_test_face;

use crate::pde::{BoundaryCurve, Knots, Mesh, MeshOptions, Mesher, SolveError, SolverOptions, Surface};

/// Solves and meshes faces again and again with the same options, reusing
/// its plan and storage (see [`Mesher`]). At centripetal knots each face is
/// solved on its own model's ([`FaceModel::solver_options`]); the plan is
/// made again when a face of another model comes.
#[derive(Clone, Debug)]
pub struct FaceMesher {
    options: SolverOptions,
    mesher: Mesher,
    curves: Vec<BoundaryCurve>,
}

impl FaceMesher {
    /// A mesher with `options`, checked now (centripetal knots, which each
    /// face's model places, as shared ones until the first face).
    pub fn new(options: &SolverOptions, mesh_options: &MeshOptions) -> Result<Self, SolveError> {
        let planned = match options.knots {
            Knots::Centripetal | Knots::Chord => options.clone().with_knots(Knots::Shared),
            _ => options.clone(),
        };
        let mesher = Mesher::new(CURVES, SAMPLES, &planned, mesh_options)?;
        Ok(Self { options: options.clone(), mesher, curves: Vec::new() })
    }

    /// A new mesh of `face`.
    pub fn mesh(&mut self, face: &FaceModel) -> Result<Mesh, SolveError> {
        let mut mesh = self.mesher.new_mesh();
        self.update(face, &mut mesh)?;
        Ok(mesh)
    }

    /// Rewrites `mesh` (from this mesher) with the surface of `face`.
    pub fn update(&mut self, face: &FaceModel, mesh: &mut Mesh) -> Result<(), SolveError> {
        let placed = face.solver_options(&self.options);
        if placed.knots != self.mesher.options().knots {
            self.mesher = Mesher::new(CURVES, SAMPLES, &placed, self.mesher.mesh_options())?;
        }
        face.boundary_curves_into(&mut self.curves);
        self.mesher.update(&self.curves, mesh)
    }

    pub fn mesher(&self) -> &Mesher {
        &self.mesher
    }
}

/// The PDE surface of `face`: nine patches, for evaluation point by point
/// (at centripetal knots, its model's: [`FaceModel::solver_options`]).
pub fn surface(face: &FaceModel, options: &SolverOptions) -> Result<Surface, SolveError> {
    Surface::new(&face.boundary_curves(), &face.solver_options(options))
}

/// The names of the built-in models, the default first. The
/// mediapipe-canonical model is built in with the feature `mediapipe-model`
/// (on by default; the widget's wasm leaves it out and fetches its file).
#[cfg(feature = "mediapipe-model")]
pub const BUILTIN_MODELS: &[&str] = &["james", "mediapipe-canonical", "analytic-test-face"];
/// The names of the built-in models, the default first.
#[cfg(not(feature = "mediapipe-model"))]
pub const BUILTIN_MODELS: &[&str] = &["james", "analytic-test-face"];

/// The bytes of a JSON document without the whitespace between its tokens
/// (inside strings it stays), written into `out` when it is long enough;
/// returns their length. A `const fn`, so that a built-in model's file
/// stays as readable as `FaceModel::to_json` writes it while the binary
/// carries it compact (james's: 190 bytes gzipped less in the widget's
/// first load).
const fn compact_json(json: &[u8], out: &mut [u8]) -> usize {
    let (mut i, mut n, mut in_string, mut escaped) = (0, 0, false, false);
    while i < json.len() {
        let c = json[i];
        i += 1;
        if in_string {
            in_string = escaped || c != b'"';
            escaped = !escaped && c == b'\\';
        } else if c == b' ' || c == b'\n' || c == b'\r' || c == b'\t' {
            continue;
        } else {
            in_string = c == b'"';
        }
        if n < out.len() {
            out[n] = c;
        }
        n += 1;
    }
    n
}

/// A JSON file named relative to this one, [`compact_json`]ed at compile
/// time, as a `&'static str`.
macro_rules! compact_json {
    ($file:literal) => {{
        const SOURCE: &[u8] = include_str!($file).as_bytes();
        const LENGTH: usize = compact_json(SOURCE, &mut []);
        const COMPACT: [u8; LENGTH] = {
            let mut out = [0u8; LENGTH];
            compact_json(SOURCE, &mut out);
            out
        };
        match core::str::from_utf8(&COMPACT) {
            Ok(text) => text,
            Err(_) => panic!("a model file is UTF-8"),
        }
    }};
}

/// The default face: the scan "james" of menpo3d 0.8.6, imported by
/// `tools/rebuild-james.sh` (see `src/face/models/james/NOTICE`).
const JAMES: &str = compact_json!("models/james/james.json");
/// A stylised face: MediaPipe's canonical face mesh, imported by
/// `tools/rebuild-mediapipe.sh` with a painted texture (see
/// `src/face/models/mediapipe-canonical/NOTICE`).
#[cfg(feature = "mediapipe-model")]
const MEDIAPIPE: &str = compact_json!("models/mediapipe-canonical/mediapipe-canonical.json");

/// The built-in model called `name`, if there is one.
pub fn builtin(name: &str) -> Option<FaceModel> {
    match name {
        "james" => Some(FaceModel::from_json(JAMES).expect("the committed james model is valid (tested)")),
        #[cfg(feature = "mediapipe-model")]
        "mediapipe-canonical" => {
            Some(FaceModel::from_json(MEDIAPIPE).expect("the committed mediapipe model is valid (tested)"))
        }
        "analytic-test-face" => Some(analytic_test_face()),
        _ => None,
    }
}

/// The baked texture (JPEG) of the built-in model `name`, if it has one
/// (feature `textures`, on by default; wasm builds fetch textures instead).
#[cfg(feature = "textures")]
pub fn builtin_texture(name: &str) -> Option<&'static [u8]> {
    match name {
        "james" => Some(include_bytes!("models/james/james.jpg")),
        #[cfg(feature = "mediapipe-model")]
        "mediapipe-canonical" => Some(include_bytes!("models/mediapipe-canonical/mediapipe-canonical.jpg")),
        _ => None,
    }
}
