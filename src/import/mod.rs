//! Importing a textured scan as a face model (native only, feature `import`).
//!
//! The steps: read the scan ([`Scan`]) and its landmarks ([`LandmarkSet`]);
//! find the rigid [`Frame`] that puts the face in the conventions' frame
//! (midline at x = 0, +y up, +z forward, centimetres); then lay the 28 curves
//! out so that each feature falls on its curve and point, cut them from the
//! scan, and bake the texture in the (U, V) domain (the next steps of issue 3).

mod landmarks;
mod scan;

use std::path::PathBuf;

pub use landmarks::{
    FaceLandmarks, Frame, IbugGroups, LandmarkSet, Units, OPTIONAL_NAMES, REQUIRED_NAMES,
};
pub use scan::Scan;

/// Why an import failed. Each names the input at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ImportError {
    #[error("cannot read the mesh {}: {message}", path.display())]
    Mesh { path: PathBuf, message: String },
    #[error("the mesh {} has no texture coordinates (vt); a scan needs them to carry its texture", path.display())]
    NoTextureCoordinates { path: PathBuf },
    #[error("the mesh {} has no triangles", path.display())]
    EmptyMesh { path: PathBuf },
    #[error("the landmarks {} are unusable: {message}", path.display())]
    Landmarks { path: PathBuf, message: String },
    #[error("the landmarks {} lack the point {name:?}", path.display())]
    MissingLandmark { path: PathBuf, name: String },
    #[error("the landmarks do not fix a frame: {message}")]
    DegenerateLandmarks { message: String },
    #[error("{message}")]
    Units { message: String },
}
