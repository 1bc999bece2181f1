//! The `pdeface` command line: output shapes and error messages.
#![cfg(not(target_arch = "wasm32"))]

use std::process::{Command, Output};

use pde_face::face::analytic_test_face;

fn pdeface(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pdeface")).args(args).output().expect("pdeface runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn stderr(out: &Output) -> String {
    assert!(!out.status.success(), "expected a failure");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("pdeface-test-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// A folder `pdeface-{name}-{pid}` holding james's model as `face.json`,
/// naming its texture `face.jpg` (not there yet).
fn james_in_a_folder(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("pdeface-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("face.json");
    let text = include_str!("../src/face/models/james/james.json").replace("\"james.jpg\"", "\"face.jpg\"");
    std::fs::write(&model, text).unwrap();
    (dir, model)
}

#[test]
fn curves_prints_28_curves_of_23_points_and_the_mirror() {
    let doc = json(&pdeface(&["curves", "--model", "analytic-test-face"]));
    let curves = doc["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 28);
    assert!(curves.iter().all(|c| c.as_array().unwrap().len() == 23));
    let face = analytic_test_face();
    assert_eq!(doc["z_mirror"].as_f64().unwrap(), face.z_mirror());
    assert_eq!(curves[6][5][0].as_f64().unwrap(), face.point(7, 6).x);
}

#[test]
fn mesh_json_lists_every_patch_point() {
    let doc = json(&pdeface(&["mesh", "--nu", "5", "--nv", "7"]));
    assert_eq!((doc["patches"].as_u64(), doc["nu"].as_u64(), doc["nv"].as_u64()), (Some(9), Some(5), Some(7)));
    let n = 9 * 5 * 7;
    for key in ["positions", "normals", "uvs"] {
        assert_eq!(doc[key].as_array().unwrap().len(), n, "{key}");
    }
    assert_eq!(doc["indices"].as_array().unwrap().len(), 9 * 4 * 6 * 6);
    // Point (patch 0, u 0, v 0) and (patch 8, u 1, v π): the corners of the face.
    assert_eq!(doc["uvs"][0], serde_json::json!([0.0, 0.0]));
    assert_eq!(doc["uvs"][n - 1], serde_json::json!([1.0, 1.0]));
}

#[test]
fn mesh_obj_is_welded_with_normals_and_texture_coordinates() {
    let out = pdeface(&["mesh", "--format", "obj", "--surface-only"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let count = |p: &str| text.lines().filter(|l| l.starts_with(p)).count();
    let vertices = (9 * 30 + 1) * 41;
    assert_eq!((count("v "), count("vt "), count("vn ")), (vertices, vertices, vertices));
    assert_eq!(count("f "), 9 * 30 * 40 * 2);
}

/// Issue 31: an OBJ holds the eyes and the mouth's interior as objects of
/// their own, each in its material of the library `--mtl` writes, and the
/// surface without the triangles of its open openings; a closed eye
/// leaves its lids whole.
#[test]
fn mesh_obj_holds_the_eyes_and_the_mouths_interior() {
    let dir = std::env::temp_dir().join(format!("pdeface-parts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mtl = dir.join("face.mtl");
    let obj = |expression: &str| {
        let out = pdeface(&["mesh", "--format", "obj", "--expression", expression, "--mtl", mtl.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let open = obj("mouth-open");
    let objects: Vec<&str> = open.lines().filter_map(|l| l.strip_prefix("o ")).collect();
    assert_eq!(objects[0], "skin");
    for part in ["right sclera", "left iris", "right pupil", "upper teeth", "lower teeth", "tongue", "mouth"] {
        assert!(objects.contains(&part), "{part} in {objects:?}");
    }
    let library = std::fs::read_to_string(&mtl).unwrap();
    let used: Vec<&str> = open.lines().filter_map(|l| l.strip_prefix("usemtl ")).collect();
    for m in &used {
        assert!(library.lines().any(|l| l == format!("newmtl {m}")), "{m} in the library");
    }
    // The skin's faces come first, up to the first part's object.
    let skin_faces = |text: &str| {
        text.lines()
            .skip_while(|l| *l != "o skin")
            .skip(1)
            .take_while(|l| !l.starts_with("o "))
            .filter(|l| l.starts_with("f "))
            .count()
    };
    let whole = 9 * 30 * 40 * 2;
    let shut = obj("eyes-closed");
    assert!(
        skin_faces(&open) < skin_faces(&shut) && skin_faces(&shut) < whole,
        "{} {}",
        skin_faces(&open),
        skin_faces(&shut)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_model_file_is_read_and_a_bad_one_is_named() {
    let good = temp_file("good.json", &analytic_test_face().to_json());
    assert_eq!(json(&pdeface(&["curves", "--model", good.to_str().unwrap()]))["curves"].as_array().unwrap().len(), 28);

    let mut doc: serde_json::Value = serde_json::from_str(&analytic_test_face().to_json()).unwrap();
    doc["curves"][9][3] = serde_json::json!([1.0, 2.0]);
    let bad = temp_file("bad.json", &doc.to_string());
    let err = stderr(&pdeface(&["mesh", "--model", bad.to_str().unwrap()]));
    assert!(err.contains("bad.json") && err.contains("curve 10, point 4"), "{err}");

    let err = stderr(&pdeface(&["curves", "--model", "no-such-model"]));
    assert!(err.contains("no-such-model") && err.contains("analytic-test-face"), "{err}");
}

#[test]
fn bad_options_are_refused_with_a_reason() {
    let err = stderr(&pdeface(&["mesh", "--modes", "23"]));
    assert!(err.contains("modes N = 23"), "{err}");
    let err = stderr(&pdeface(&["mesh", "--a", "-2"]));
    assert!(err.contains("a = -2"), "{err}");
    // Issue 17: at a = 40 the mesh reached 1e20 and its normals were NaN.
    let err = stderr(&pdeface(&["mesh", "--order", "4", "--a", "40"]));
    assert!(err.contains("a = 40 and N = 3") && err.contains("at most 100"), "{err}");
    let err = stderr(&pdeface(&["mesh", "--nu", "1"]));
    assert!(err.contains("1 × 41"), "{err}");
    let err = stderr(&pdeface(&["mesh", "--format", "stl"]));
    assert!(err.contains("stl"), "{err}");
    let err = stderr(&pdeface(&["render", "--order", "5", "-o", "x.png"]));
    assert!(err.contains("\"5\" is not an order") && err.contains("4 (eq. 1 as printed) or 6"), "{err}");
    let err = stderr(&pdeface(&["curves", "--tangents", "linear"]));
    assert!(err.contains("\"linear\" is not a tangent scheme"), "{err}");
    let err = stderr(&pdeface(&["mesh", "--knots", "even"]));
    assert!(err.contains("\"even\" is not a placement of the knots"), "{err}");
    let err = stderr(&pdeface(&["import", "--brow-layout", "middle"]));
    assert!(err.contains("'middle'") && err.contains("eyes") && err.contains("ends"), "{err}");
}

#[test]
fn the_order_is_an_option_and_the_papers_configuration_is_its_own_mesh() {
    let mesh = |args: &[&str]| {
        let doc = json(&pdeface(&[&["mesh", "--nu", "7", "--nv", "9"], args].concat()));
        doc["positions"].as_array().unwrap().clone()
    };
    let (default, six, paper) = (
        mesh(&[]),
        mesh(&["--order", "6", "--a", "0.5", "--knots", "centripetal"]),
        mesh(&["--order", "4", "--a", "1", "--knots", "shared"]),
    );
    assert_eq!(default, six, "the default is order 6 at a = 0.5 on centripetal knots");
    assert_ne!(default, paper);
    assert_ne!(default, mesh(&["--knots", "shared"]), "the knots are an option");
    assert_ne!(default, mesh(&["--knots", "chord"]));
    // The same through the library: SolverOptions::paper().
    let james = pde_face::face::builtin("james").unwrap();
    let options = pde_face::pde::MeshOptions::default().with_grid(7, 9);
    let want = pde_face::face::FaceMesher::new(&pde_face::pde::SolverOptions::paper(), &options)
        .unwrap()
        .mesh(&james)
        .unwrap();
    let got: Vec<f32> =
        paper.iter().flat_map(|p| p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32)).collect();
    let want: Vec<f32> = want.unwelded().flat_map(|k| want.positions()[k]).collect();
    assert_eq!(got.len(), want.len());
    let differ = got.iter().zip(&want).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} of {} coordinates differ from SolverOptions::paper()'s mesh", got.len());
    // Curves at order 6 come with the tangents on the shared curves, and
    // each scheme's differ from the others'.
    let tangents = |scheme: &str| json(&pdeface(&["curves", "--order", "6", "--tangents", scheme]))["tangents"].clone();
    let central = tangents("central");
    assert_eq!(central.as_array().unwrap().len(), 10);
    assert!(central.as_array().unwrap().iter().all(|t| t.as_array().unwrap().len() == 23));
    assert_ne!(central, tangents("spline"));
    assert_ne!(central, tangents("c2"));
    assert_eq!(json(&pdeface(&["curves"]))["tangents"], tangents("c2"), "c2 is the default");
    assert!(json(&pdeface(&["curves", "--order", "4"])).get("tangents").is_none());
}

#[test]
fn models_lists_the_built_ins_default_first() {
    let out = pdeface(&["models"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("james (default)\t") && lines[0].contains("BSD-3-Clause"), "{text}");
    assert!(lines[1].starts_with("mediapipe-canonical\t") && lines[1].contains("Apache-2.0"), "{text}");
    assert!(lines[2].starts_with("analytic-test-face\t"), "{text}");
    assert_eq!(
        json(&pdeface(&["curves"]))["curves"][0][0],
        json(&pdeface(&["curves", "--model", "james"]))["curves"][0][0]
    );
}

#[test]
fn import_names_each_bad_input() {
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
    let mesh = temp_file("quad.obj", quad);
    let bare = temp_file("bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let names = pde_face::import::REQUIRED_NAMES;
    let all: serde_json::Map<String, serde_json::Value> =
        names.iter().enumerate().map(|(k, n)| (n.to_string(), serde_json::json!([k as f64, 0.0, 1.0]))).collect();
    let landmarks = temp_file("named.json", &serde_json::Value::Object(all.clone()).to_string());
    let mut short = all;
    short.remove("nose-tip");
    let missing = temp_file("short.json", &serde_json::Value::Object(short).to_string());
    let not_image = temp_file("texture.jpg", "this is text");
    let out = std::env::temp_dir().join(format!("pdeface-test-{}-out.json", std::process::id()));
    let run = |mesh: &std::path::Path, lm: &std::path::Path| {
        stderr(&pdeface(&[
            "import",
            "--mesh",
            mesh.to_str().unwrap(),
            "--landmarks",
            lm.to_str().unwrap(),
            "--texture",
            not_image.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]))
    };
    let err = run(&bare, &landmarks);
    assert!(err.contains("no texture coordinates") && err.contains("bare.obj"), "{err}");
    let err = run(&mesh, &missing);
    assert!(err.contains("\"nose-tip\"") && err.contains("short.json"), "{err}");
    let err = run(&mesh, &landmarks);
    assert!(err.contains("texture.jpg") && err.contains("not an image"), "{err}");
}

#[test]
fn an_expression_moves_the_curves_and_a_bad_one_is_named() {
    let neutral = json(&pdeface(&["curves"]));
    let smiling = json(&pdeface(&["curves", "--expression", "paper-smile:0.7"]));
    assert_ne!(neutral["curves"][5], smiling["curves"][5], "curve 6 moves");
    assert_eq!(neutral["curves"][20], smiling["curves"][20], "curve 21 does not");
    let err = stderr(&pdeface(&["mesh", "--expression", "paper-smlie"]));
    assert!(err.contains("did you mean paper-smile"), "{err}");
    let err = stderr(&pdeface(&["curves", "--expression", "paper-smile:2"]));
    assert!(err.contains("intensities run from 0 to 1"), "{err}");
    // Every tracker name moves the face (issue 31): none is said to have no counterpart.
    let out = pdeface(&["curves", "--expression", "mouthSmileLeft:0.5, tongueOut, eyeLookUpLeft, cheekPuff"]);
    assert!(out.status.success());
    assert!(!String::from_utf8(out.stderr).unwrap().contains("no counterpart"));
}

#[test]
fn the_expression_list_gives_facs_numbers_sides_and_other_names() {
    let out = String::from_utf8(pdeface(&["expressions"]).stdout).unwrap();
    let line = |name: &str| out.lines().find(|l| l.split_whitespace().next() == Some(name)).unwrap_or_default();
    let au12 = line("au12-left");
    assert!(au12.contains("AU12") && au12.contains("left") && au12.contains("mouthSmileLeft"), "{au12}");
    assert!(line("smile").contains("au6-right + au6-left + au12-right + au12-left"), "{}", line("smile"));
    // Issue 31: 52 of 52 ARKit names move the face; none is listed as unsupported.
    assert!(line("cheekPuff").contains("au34-right + au34-left"), "{}", line("cheekPuff"));
    assert!(line("au19").contains("tongueOut") && line("au61-left").contains("eyeLookOutLeft"));
    assert!(!out.contains("unsupported"), "{out}");
    let doc = json(&pdeface(&["expressions", "--json"]));
    let controls = doc["controls"].as_array().unwrap();
    assert!(controls.iter().any(|c| c["name"] == "au30-left" && c["facs"] == 30 && c["side"] == "left"));
    assert!(doc["names"].as_array().unwrap().iter().any(|n| n["name"] == "happiness" && n["source"] == "emfacs"));
}

/// Issue 32: the head's codes (AU51-58) turn the drawn face; a mesh is
/// the face at rest, written with a note that says so.
#[test]
fn the_heads_pose_is_drawn_and_a_mesh_is_written_at_rest_with_a_note() {
    let list = String::from_utf8(pdeface(&["expressions"]).stdout).unwrap();
    let au51 = list.lines().find(|l| l.split_whitespace().next() == Some("au51")).unwrap_or_default();
    assert!(au51.contains("AU51") && au51.contains("head turn left"), "{au51}");
    let obj = |spec: &str| pdeface(&["mesh", "--expression", spec, "--format", "obj", "--surface-only"]);
    let (rest, turned) = (obj("smile"), obj("smile, au51:0.5, au53"));
    assert!(turned.status.success() && turned.stdout == rest.stdout, "the same mesh");
    assert!(String::from_utf8_lossy(&turned.stderr).contains("at rest"), "{}", String::from_utf8_lossy(&turned.stderr));
    assert!(!String::from_utf8_lossy(&rest.stderr).contains("at rest"));
    let png = std::env::temp_dir().join(format!("pdeface-head-{}.png", std::process::id()));
    let draw = |spec: &str| {
        let out = pdeface(&["render", "--expression", spec, "--size", "128", "-o", png.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        image::open(&png).unwrap().to_rgba8()
    };
    let (front, aside) = (draw(""), draw("au51:0.5"));
    // Turned to its left, the face's dark features (eyes, nostrils, lips:
    // the middle of the picture, away from the hair at its edges) move to
    // the viewer's right, as the head's front does.
    let features = |img: &image::RgbaImage| {
        let dark = |p: &image::Rgba<u8>| p[3] > 0 && p.0[..3].iter().map(|&c| c as u32).sum::<u32>() < 240;
        let middle = |x: u32, y: u32| (32..96).contains(&x) && (40..110).contains(&y);
        let xs: Vec<u32> = img.enumerate_pixels().filter(|p| middle(p.0, p.1) && dark(p.2)).map(|p| p.0).collect();
        xs.iter().sum::<u32>() as f64 / xs.len() as f64
    };
    assert!(features(&aside) > features(&front) + 3.0, "{} against {}", features(&aside), features(&front));
    std::fs::remove_file(&png).unwrap();
}

#[test]
fn render_writes_a_png_and_finds_a_model_files_texture_beside_it() {
    let (dir, model) = james_in_a_folder("render");
    let png = dir.join("face.png");
    let (model_arg, png_arg) = (model.to_str().unwrap(), png.to_str().unwrap());

    // The texture the model names is missing: a clear error naming it.
    let out = pdeface(&["render", "--model", model_arg, "--size", "64", "-o", png_arg]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("face.jpg"), "{}", stderr(&out));

    // With it beside the model, or with --plain, a 64² PNG.
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/src/face/models/james/james.jpg"), dir.join("face.jpg"))
        .unwrap();
    for extra in [None, Some("--plain")] {
        let mut args = vec!["render", "--model", model_arg, "--size", "64", "--background", "#ffffff", "-o", png_arg];
        args.extend(extra);
        let out = pdeface(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        // A render that succeeds prints no error, with no desktop session
        // too (Mesa's device-select layer probes Wayland when the Vulkan
        // instance is made; libwayland complained when XDG_RUNTIME_DIR is unset).
        let quiet =
            Command::new(env!("CARGO_BIN_EXE_pdeface")).args(&args).env_remove("XDG_RUNTIME_DIR").output().unwrap();
        let noise = String::from_utf8_lossy(&quiet.stderr);
        assert!(quiet.status.success() && !noise.contains("error"), "{noise}");
        let img = image::open(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (64, 64));
        assert_ne!(img.get_pixel(32, 32).0, [255, 255, 255], "the face is drawn in the middle");
    }
    let out = pdeface(&["render", "--background", "teal", "-o", png_arg]);
    assert!(stderr(&out).contains("#rrggbb"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mesh_glb_holds_the_welded_mesh_and_the_texture() {
    let out = pdeface(&["mesh", "--format", "glb", "--expression", "smile", "--surface-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (doc, buffers, images) = gltf::import_slice(&out.stdout).expect("a valid glb");
    let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    assert_eq!(reader.read_positions().unwrap().count(), (9 * 30 + 1) * 41);
    assert_eq!(reader.read_indices().unwrap().into_u32().count(), 9 * 30 * 40 * 6);
    assert_eq!(doc.meshes().count(), 1, "the surface alone");
    // By default the eyes and the mouth's interior are meshes of their own,
    // each with its material, the skin's first.
    let out = pdeface(&["mesh", "--format", "glb", "--expression", "smile"]);
    let (parts, _, _) = gltf::import_slice(&out.stdout).expect("a valid glb");
    let names: Vec<&str> = parts.meshes().filter_map(|m| m.name()).collect();
    assert_eq!(names.len(), 13, "{names:?}");
    assert!(names[0] == "james" && names.contains(&"left pupil") && names.contains(&"upper teeth"), "{names:?}");
    let materials: Vec<&str> = parts.materials().filter_map(|m| m.name()).collect();
    assert_eq!(materials, ["skin", "sclera", "iris", "pupil", "teeth", "gums", "tongue", "mouth"]);
    // james's texture, as its file has it.
    let jpeg = image::load_from_memory(include_bytes!("../src/face/models/james/james.jpg")).unwrap();
    assert_eq!((images[0].width, images[0].height), (jpeg.width(), jpeg.height()));
    assert_eq!(doc.meshes().next().unwrap().name(), Some("james"));
}

#[test]
fn render_draws_the_overlays_and_names_a_bad_one() {
    let dir = std::env::temp_dir().join(format!("pdeface-overlay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = |name: &str, overlay: &str| {
        let png = dir.join(name);
        let args = ["render", "--plain", "--size", "128", "--expression", "au2-left", "--overlay", overlay, "-o"];
        let out = pdeface(&[&args[..], &[png.to_str().unwrap()]].concat());
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        image::open(&png).unwrap().to_rgba8()
    };
    let (plain, curves) = (shot("plain.png", ""), shot("curves.png", "curves"));
    // The moved curves' orange: more red than green and little blue, where
    // the plain face has none of it.
    let orange =
        |img: &image::RgbaImage| img.pixels().filter(|p| p[3] > 0 && p[0] > 200 && p[1] < 170 && p[2] < 80).count();
    assert_eq!(orange(&plain), 0);
    assert!(orange(&curves) > 20, "{} orange pixels", orange(&curves));
    let wire = shot("wire.png", "wireframe");
    let changed = wire.pixels().zip(plain.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "{changed} pixels changed by the wireframe");
    let out = pdeface(&["render", "--overlay", "curves,grid", "-o", dir.join("x.png").to_str().unwrap()]);
    assert!(stderr(&out).contains("unknown overlay \"grid\""), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 19: `--path gpu` (the default: the surface evaluated on the GPU
/// from the fit) and `--path cpu` (the CPU mesh) draw the same picture, at
/// both orders and with lines over it; another path is refused by name.
#[test]
fn render_draws_the_same_face_on_both_paths() {
    let dir = std::env::temp_dir().join(format!("pdeface-paths-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for order in ["6", "4"] {
        let shot = |path: &str| {
            let png = dir.join(format!("{order}-{path}.png"));
            let args = ["render", "--size", "128", "--expression", "smile:0.7", "--overlay", "patches", "--yaw", "20"];
            let args = [&args[..], &["--order", order, "--path", path, "-o", png.to_str().unwrap()]].concat();
            let out = pdeface(&args);
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            image::open(&png).unwrap().to_rgba8()
        };
        let (gpu, cpu) = (shot("gpu"), shot("cpu"));
        let differences: Vec<u32> = gpu.as_raw().iter().zip(cpu.as_raw()).map(|(a, b)| a.abs_diff(*b) as u32).collect();
        let mean = differences.iter().sum::<u32>() as f64 / differences.len() as f64;
        let drawn = cpu.pixels().filter(|p| p[3] > 0).count();
        assert!(drawn > 3000, "order {order}: only {drawn} pixels of face");
        assert!(mean < 0.25, "order {order}: the paths differ by {mean} per channel");
    }
    let out = pdeface(&["render", "--path", "quantum", "-o", dir.join("x.png").to_str().unwrap()]);
    assert!(stderr(&out).contains("quantum") && stderr(&out).contains("gpu"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 17: a frame of no pixels, one past the GPU's buffers or textures,
/// and a camera that is not finite or out of range are each refused with a
/// message naming the bound, before any drawing (none of them panics, and
/// none leaves a file).
#[test]
fn render_refuses_sizes_and_cameras_beyond_their_bounds() {
    let dir = std::env::temp_dir().join(format!("pdeface-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("x.png");
    let png_arg = png.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["--size", "0"], "at least 1×1 pixel"),
        (&["--size", "10000"], "readback buffer"),
        (&["--size", "16384"], "readback buffer"),
        (&["--size", "16385"], "larger than this GPU's"),
        (&["--yaw", "nan"], "--yaw NaN is not a finite number"),
        (&["--pitch", "95"], "within ±80 degrees"),
        (&["--zoom", "0"], "--zoom 0 is not within"),
        (&["--zoom", "nan"], "--zoom NaN is not within"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["render", "--plain"];
        args.extend(extra);
        args.extend(["-o", png_arg]);
        let out = pdeface(&args);
        assert_eq!(out.status.code(), Some(1), "{extra:?}: {}", String::from_utf8_lossy(&out.stderr));
        let err = stderr(&out);
        assert!(err.contains(message) && !err.contains("panicked"), "{extra:?}: {err}");
        assert!(!png.exists(), "{extra:?} left a file");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 17: an output is written whole or not at all. A glTF export whose
/// texture is not an image fails before its file exists, and one already
/// there is left as it was; a good export replaces it whole.
#[test]
fn a_failed_export_leaves_no_partial_file() {
    let (dir, model) = james_in_a_folder("atomic");
    std::fs::write(dir.join("face.jpg"), "not an image").unwrap();
    let glb = dir.join("face.glb");
    let args = |glb: &str| ["mesh", "--model", model.to_str().unwrap(), "--format", "glb", "-o", glb].map(String::from);
    let run = |glb: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_pdeface")).args(args(glb.to_str().unwrap())).output().unwrap()
    };
    let err = stderr(&run(&glb));
    assert!(err.contains("neither PNG nor JPEG"), "{err}");
    assert!(!glb.exists(), "a failed export left {}", glb.display());
    std::fs::write(&glb, "kept").unwrap();
    stderr(&run(&glb));
    assert_eq!(std::fs::read_to_string(&glb).unwrap(), "kept", "a failed export changed the file already there");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/src/face/models/james/james.jpg"), dir.join("face.jpg"))
        .unwrap();
    let out = run(&glb);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(gltf::Gltf::from_slice(&std::fs::read(&glb).unwrap()).is_ok(), "the export replaced it whole");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 3, "no temporary file is left beside the output: {left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 17: a 200 MB model file (of empty curves) took 1.85 GB to refuse;
/// a model or landmark file over its bound is now refused by its length,
/// before it is read.
#[test]
fn a_huge_model_or_landmark_file_is_refused_unread() {
    let dir = std::env::temp_dir().join(format!("pdeface-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let huge = dir.join("huge.json");
    std::fs::File::create(&huge).unwrap().set_len(200 << 20).unwrap(); // sparse: no disk used
    let huge_arg = huge.to_str().unwrap();
    let err = stderr(&pdeface(&["mesh", "--model", huge_arg]));
    assert!(err.contains("209715200 bytes long; at most 1048576 bytes are read"), "{err}");
    let args = ["import", "--mesh", "scan.obj", "--landmarks", huge_arg, "-o", "x.json"];
    let err = stderr(&pdeface(&args));
    assert!(err.contains("cannot read the landmarks") && err.contains("at most 1048576 bytes"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
