//! The web layer: the only code that touches JavaScript (wasm only).
//!
//! - [`Face`] (feature `web`): a face model, its expression and animation,
//!   the mesh in wasm memory; typed arrays and OBJ out. Works in Node.
//!   Its static methods (`catalogue.rs`) list the action units and
//!   expression names, for user interfaces.
//! - [`View`] (feature `widget`): the renderer on a canvas with an orbit
//!   camera. The `<pde-face>` element (`src/web/js/`) drives both.
//!
//! Errors reach JS as `Error`s carrying the Rust error's message. The panic
//! hook is behind the `debug` feature: call `enablePanicMessages()`.

mod catalogue;
mod face;
#[cfg(feature = "widget")]
mod gpu;
#[cfg(feature = "widget")]
mod view;

#[cfg(feature = "gltf-export")]
pub use face::mesh_to_glb;
pub use face::Face;
#[cfg(feature = "widget")]
pub use gpu::Gpu;
#[cfg(feature = "widget")]
pub use view::View;

use wasm_bindgen::prelude::*;

/// Rust panics printed to the console (feature `debug`; otherwise does nothing).
#[wasm_bindgen(js_name = enablePanicMessages)]
pub fn enable_panic_messages() {
    #[cfg(feature = "debug")]
    console_error_panic_hook::set_once();
}

/// This build's version and variant features, e.g. "0.1.0 webgpu".
#[wasm_bindgen(js_name = buildInfo)]
pub fn build_info() -> String {
    let variant = if cfg!(feature = "webgl") {
        "webgl2"
    } else if cfg!(feature = "widget") {
        "webgpu"
    } else {
        "solver"
    };
    format!("{} {variant}", env!("CARGO_PKG_VERSION"))
}
