//! The Bloor–Wilson PDE solver (the paper's section 2, eqs. 1–6).
//!
//! A patch is the solution of `(∂²/∂u² + a² ∂²/∂v²)² X = 0` (eq. 1) through
//! four closed boundary curves, approximated by the spectral series of eq. 2
//! with a remainder term (eq. 6) that makes it meet every curve sample exactly.
//! A chain of `3 P + 1` curves gives P patches that share their end curves.
//! At [`Order::Sixth`] the PDE is `(∂²/∂u² + a² ∂²/∂v²)³ X = 0`, whose two
//! further conditions, `X_u` on the patch's first and last curve, come from
//! one tangent per shared curve ([`Tangents`]): the joins are C1.
//!
//! This module knows nothing of faces, GPUs or JavaScript: it takes closed
//! curves as samples and gives surfaces and meshes.

mod basis;
mod error;
mod export;
mod fourier;
mod gemm;
#[cfg(feature = "gltf-export")]
mod glb;
mod grid;
mod kernels;
mod mesh;
mod options;
mod spline;
mod surface;
mod tangent;
#[cfg(test)]
pub(crate) mod test_curves;

pub use basis::{Cardinal, Group, GroupKind, UBasis, MAX_CONDITIONS, MAX_OVERSHOOT};
pub use error::SolveError;
pub use export::{
    mtl, mtl_parts, write_obj, write_obj_parts, BadTextureName, MeshArrays, MeshDocument, ObjMaterial, ObjPart,
    OBJ_MATERIAL,
};
pub use fourier::{
    resolvable, sample_parameter, BoundaryCurve, Combination, CurveFit, CurveSeries, SeriesPlan, SparseFit, MAX_SAMPLE,
    MIN_EXTENT, MIN_EXTENT_TO_REACH,
};
#[cfg(feature = "gltf-export")]
pub use glb::{write_glb, write_glb_parts, GlbMaterial, GlbPart, GlbTexture, GltfError, PLAIN_SKIN};
pub use grid::{GridPlan, GridTables, SparseTable, ENTRY_FLOATS};
pub use mesh::{push_run, Mesh, Mesher, VANISHING_TANGENT};
pub use options::{
    chain_gaps, Knots, MeshOptions, Order, SolverOptions, Tangents, DEFAULT_A, DEFAULT_MODES, DEFAULT_NU, DEFAULT_NV,
    DEFAULT_ORDER, DEFAULT_TANGENTS, DEFAULT_U_KNOTS, DEFAULT_V_RANGE, MAX_GRID, MAX_GRID_POINTS,
};
pub use spline::Stencil;
pub use surface::{PatchCoefficients, Surface, SurfacePoint, CURVES_PER_PATCH};
pub use tangent::TangentPlan;
