//! Issue 31: every one of ARKit's (and MediaPipe's) 52 blendshape names
//! moves the face: a mesh point, an eye or the mouth's interior, on every
//! built-in face, and none is reported as having no counterpart.
#![cfg(all(not(target_arch = "wasm32"), feature = "render"))]

use pde_face::drawing;
use pde_face::expr::{arkit_names, Expression, Name, Rig};
use pde_face::face;
use pde_face::pde::{MeshOptions, SolverOptions};

#[test]
fn every_arkit_name_moves_a_mesh_point_an_eye_or_the_mouths_interior() {
    let options = SolverOptions::default();
    for model in face::BUILTIN_MODELS {
        let neutral = face::builtin(model).unwrap();
        let mut rig = Rig::new(&neutral, &options, &MeshOptions::default().with_grid(10, 21)).unwrap();
        let rest_mesh = rig.mesh(&Expression::neutral()).unwrap();
        let rest = drawing::anatomy(&neutral, &Expression::neutral().pose(&neutral), &options.u_knots);
        let names: Vec<&str> = arkit_names().collect();
        assert_eq!(names.len(), 52);
        let mut moved = Vec::new();
        for name in &names {
            // ARKit's mouthClose is jawOpen's corrective: it closes the lips
            // over an open jaw (alone it moves nothing), so it is taken
            // against jawOpen.
            let base = if *name == "mouthClose" { "jawOpen:0.6" } else { "" };
            let with = if base.is_empty() { name.to_string() } else { format!("{base}, {name}") };
            let (before, after) = (Expression::parse(base).unwrap(), Expression::parse(&with).unwrap());
            assert!(Name::by_name(name).unwrap().supported(), "{model}: {name} is reported unsupported");
            assert_eq!(after.unsupported().count(), 0, "{model}: {name}");
            let mesh_before = if base.is_empty() { rest_mesh.clone() } else { rig.mesh(&before).unwrap() };
            let mesh_after = rig.mesh(&after).unwrap_or_else(|e| panic!("{model}: {name}: {e}"));
            let far = mesh_before
                .positions()
                .iter()
                .zip(mesh_after.positions())
                .map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max))
                .fold(0.0, f32::max);
            let inside_before = if base.is_empty() {
                rest
            } else {
                drawing::anatomy(&neutral, &before.pose(&neutral), &options.u_knots)
            };
            let inside_after = drawing::anatomy(&neutral, &after.pose(&neutral), &options.u_knots);
            let eyes = (0..2).any(|k| (inside_after.eyes[k].gaze - inside_before.eyes[k].gaze).length() > 1e-3);
            let mouth = !inside_after.jaw.abs_diff_eq(inside_before.jaw, 1e-4)
                || (inside_after.tongue_out - inside_before.tongue_out).abs() > 1e-3;
            assert!(far > 1e-3 || eyes || mouth, "{model}: {name} moves nothing (mesh {far:e})");
            moved.push((*name, far > 1e-3, eyes, mouth));
        }
        // The gaze names turn the eyes; the jaw's and the tongue's move the mouth's interior.
        for (name, _, eyes, mouth) in &moved {
            if name.starts_with("eyeLook") {
                assert!(eyes, "{model}: {name} turns no eye");
            }
            if ["jawOpen", "jawForward", "jawLeft", "jawRight", "tongueOut"].contains(name) {
                assert!(mouth, "{model}: {name} moves not the lower teeth or tongue");
            }
        }
    }
}
