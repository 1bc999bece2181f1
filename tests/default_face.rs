//! The committed default face: valid, on the layout, with its texture.
#![cfg(all(not(target_arch = "wasm32"), feature = "import", feature = "textures"))]

use glam::{DMat3, DVec3};
use pde_face::face::{self, FaceMesher};
use pde_face::import::{layout_check, unsteady_patches, BrowLayout, Frame, LandmarkSet};
use pde_face::pde::{MeshOptions, SolverOptions};

const LANDMARKS: &str = include_str!("../src/face/models/james/james.landmarks.json");

#[test]
fn james_is_the_default_and_follows_the_layout() {
    assert_eq!(face::BUILTIN_MODELS[0], "james");
    let james = face::builtin("james").expect("built in");
    assert_eq!(james.meta().license, "BSD-3-Clause");
    assert_eq!(james.meta().texture.as_deref(), Some("james.jpg"));
    let set = LandmarkSet::from_json(LANDMARKS, "james.landmarks.json").unwrap();
    let identity = Frame { rotation: DMat3::IDENTITY, origin: DVec3::ZERO, scale: 1.0 };
    let landmarks = set.face_landmarks(&identity).unwrap();
    assert_eq!(layout_check(&james, &landmarks, BrowLayout::default()), Vec::<String>::new());
    let heights: [f64; 28] = std::array::from_fn(|k| james.point(k + 1, 12).y);
    assert_eq!(unsteady_patches(&heights), Vec::<usize>::new(), "no patch folds along the midline");
}

#[test]
fn james_meshes_and_its_texture_is_a_small_square_jpeg() {
    let james = face::builtin("james").unwrap();
    let mesh = FaceMesher::new(&SolverOptions::default(), &MeshOptions::default()).unwrap().mesh(&james).unwrap();
    assert!(mesh.positions().iter().flatten().all(|x| x.is_finite()));
    let bytes = face::builtin_texture("james").unwrap();
    assert!(bytes.len() <= 300 * 1024, "texture is {} bytes", bytes.len());
    let image = image::load_from_memory_with_format(bytes, image::ImageFormat::Jpeg).unwrap();
    assert_eq!((image.width(), image.height()), (1024, 1024));
    let notice = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/src/face/models/james/NOTICE")).unwrap();
    assert!(notice.contains("Copyright (c) 2014, Imperial College London and others"));
}

const MEDIAPIPE_LANDMARKS: &str =
    include_str!("../src/face/models/mediapipe-canonical/mediapipe-canonical.landmarks.json");

#[test]
fn the_mediapipe_face_is_built_in_and_follows_the_layout() {
    let face = face::builtin("mediapipe-canonical").expect("built in");
    assert_eq!(face.meta().license, "Apache-2.0");
    let set = LandmarkSet::from_json(MEDIAPIPE_LANDMARKS, "mediapipe-canonical.landmarks.json").unwrap();
    let identity = Frame { rotation: DMat3::IDENTITY, origin: DVec3::ZERO, scale: 1.0 };
    assert_eq!(
        layout_check(&face, &set.face_landmarks(&identity).unwrap(), BrowLayout::default()),
        Vec::<String>::new()
    );
    let bytes = face::builtin_texture("mediapipe-canonical").unwrap();
    let image = image::load_from_memory_with_format(bytes, image::ImageFormat::Jpeg).unwrap();
    assert_eq!((image.width(), image.height()), (1024, 1024));
}
