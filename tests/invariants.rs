//! The layering invariants of ARCHITECTURE.md, checked on the source.
#![cfg(not(target_arch = "wasm32"))]

use std::path::Path;

/// Every `.rs` file under `dir`, with its text.
fn sources(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push((path.display().to_string(), std::fs::read_to_string(&path).unwrap()));
        }
    }
    out
}

fn src(dir: &str) -> Vec<(String, String)> {
    sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(dir))
}

#[test]
fn the_solver_knows_nothing_of_faces_gpus_or_javascript() {
    let files = src("pde");
    assert!(files.len() > 5, "found the solver's files");
    for (path, text) in files {
        for word in [
            "crate::face",
            "crate::expr",
            "crate::render",
            "crate::web",
            "wgpu",
            "wasm_bindgen::",
            "#[wasm_bindgen]",
            "web_sys",
            "js_sys",
        ] {
            assert!(!text.contains(word), "{path} mentions {word}");
        }
    }
}

#[test]
fn expressions_know_nothing_of_gpus_or_javascript() {
    let files = src("expr");
    assert!(!files.is_empty(), "found the expressions' files");
    for (path, text) in files {
        for word in ["crate::render", "crate::web", "wgpu", "wasm_bindgen::", "#[wasm_bindgen]", "web_sys", "js_sys"] {
            assert!(!text.contains(word), "{path} mentions {word}");
        }
    }
}

#[test]
fn only_the_web_layer_touches_javascript() {
    for (path, text) in sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src")) {
        if path.contains("/src/web/") {
            continue;
        }
        for word in ["wasm_bindgen::", "#[wasm_bindgen]", "web_sys", "js_sys"] {
            assert!(!text.contains(word), "{path} mentions {word}");
        }
    }
}

#[test]
fn the_renderer_draws_meshes_and_never_solves() {
    let files = src("render");
    assert!(files.len() >= 3, "found the renderer's files");
    for (path, text) in files {
        for word in ["crate::pde", "crate::face", "crate::expr", "crate::web", "Mesher", "FaceModel", "Expression"] {
            assert!(!text.contains(word), "{path} mentions {word}");
        }
    }
}
