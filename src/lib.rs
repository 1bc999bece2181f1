//! # pde-face
//!
//! A human face built from Bloor–Wilson PDE surfaces, after González Castro,
//! Ugail, Willis and Sheng, *Parametric Representations of Facial Expressions
//! on PDE-Based Surfaces* (2008). Equation numbers in the docs are the paper's.
//!
//! - [`pde`]: the solver. Closed boundary curves in, surfaces and meshes out.
//! - [`expr`]: expressions, transforms of the curves with an intensity, and
//!   the expression string.
//! - [`face`]: the face model. 28 generating curves of 23 points, their JSON
//!   format, validation, and the closed curves the solver takes.
//! - `import` (feature `import`, native): textured scans and landmarks in,
//!   face models out.
//! - `render` (feature `render`): the wgpu renderer, and `drawing`, what it
//!   is handed of a face (the one place that knows both).
//!
//! ```
//! use pde_face::face::{analytic_test_face, FaceMesher};
//! use pde_face::pde::{MeshOptions, SolverOptions};
//!
//! let face = analytic_test_face();
//! let mut mesher = FaceMesher::new(&SolverOptions::default(), &MeshOptions::default()).unwrap();
//! let mesh = mesher.mesh(&face).unwrap();
//! assert_eq!(mesh.positions().len(), (9 * 30 + 1) * 41);
//! ```

#[cfg(feature = "render")]
pub mod drawing;
pub mod expr;
pub mod face;
#[cfg(feature = "import")]
pub mod import;
pub mod pde;
#[cfg(feature = "render")]
pub mod render;
#[cfg(all(feature = "web", target_arch = "wasm32"))]
pub mod web;
