//! Native reference images: the renderer offscreen (Mesa's lavapipe or
//! llvmpipe on a machine with no GPU; `tools/test.sh` installs them) against
//! committed PNGs, within a tolerance that absorbs rasteriser differences.
//!
//! To re-bless after a deliberate change of the look: `PDE_FACE_BLESS=1
//! cargo test --test render`, then look at the new files in
//! `tests/reference/` before committing them.
#![cfg(not(target_arch = "wasm32"))]

use std::path::PathBuf;

use pde_face::expr::Expression;
use pde_face::face::{self, FaceMesher};
use pde_face::pde::{Knots, MeshOptions, SolverOptions};
use pde_face::render::offscreen::Offscreen;
use pde_face::render::{Bounds, Camera, MeshData, Style};

const SIZE: u32 = 256;

fn render(expression: &str, yaw: f32) -> image::RgbaImage {
    render_at(expression, yaw, SIZE, true).0
}

/// james in `expression`, `size` pixels square, with or without its eyes
/// and mouth's interior, and the camera it was drawn with.
fn render_at(expression: &str, yaw: f32, size: u32, anatomy: bool) -> (image::RgbaImage, Camera) {
    let neutral = face::builtin("james").unwrap();
    let state = Expression::parse(expression).unwrap();
    let model = state.apply(&neutral).unwrap();
    let mut mesher = FaceMesher::new(&SolverOptions::default(), &MeshOptions::default()).unwrap();
    let mesh = mesher.mesh(&model).unwrap();
    let mut offscreen = Offscreen::new().expect("an adapter: install mesa-vulkan-drivers (tools/test.sh does)");
    let texture = image::load_from_memory(face::builtin_texture("james").unwrap()).unwrap().to_rgba8();
    offscreen.renderer().set_texture(texture.width(), texture.height(), texture.as_raw()).unwrap();
    // The eyes and the mouth's interior, as the CLI and the widget draw them.
    let inside = pde_face::drawing::anatomy(&neutral, &state.pose(&neutral), &SolverOptions::default().u_knots);
    offscreen.renderer().set_anatomy(anatomy.then_some(&inside)).unwrap();
    let data =
        MeshData { positions: mesh.positions(), normals: mesh.normals(), uvs: mesh.uvs(), indices: mesh.indices() };
    let mut camera = Camera::framing(Bounds::of(mesh.positions()).unwrap());
    camera.set_angles_deg(yaw, 0.0);
    let style = Style { background: [1.0, 1.0, 1.0, 1.0], ..Style::default() };
    let pixels = offscreen.render(data, &[], size, size, &camera, &style).unwrap();
    (image::RgbaImage::from_raw(size, size, pixels).unwrap(), camera)
}

/// Where `p` (the face's frame) lands in a `size`-pixel picture drawn with `camera`.
fn pixel_of(camera: &Camera, size: u32, p: glam::DVec3) -> (u32, u32) {
    let clip = camera.view_proj(1.0) * p.as_vec3().extend(1.0);
    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
    (((x + 1.0) * 0.5 * size as f32) as u32, ((1.0 - y) * 0.5 * size as f32) as u32)
}

/// A pixel's mean of r, g, b and its spread (max − min).
fn tone(img: &image::RgbaImage, (x, y): (u32, u32)) -> (f32, f32) {
    let p = img.get_pixel(x, y).0;
    let (lo, hi) = (p[..3].iter().min().unwrap(), p[..3].iter().max().unwrap());
    (p[..3].iter().map(|&c| c as f32).sum::<f32>() / 3.0, (hi - lo) as f32)
}

/// Issue 31: the eyes and the mouth's interior draw inside their openings
/// only: with and without them, the forehead's and the cheeks' rows (away
/// from the eyes and the mouth) are the same pixels, in states that show
/// no crease. (A NaN at the lens's corner once drew the eye's socket down
/// a whole column of the face.)
#[test]
fn the_anatomy_draws_in_its_openings_only() {
    for text in ["", "mouth-open, au5, au61"] {
        let (with, camera) = render_at(text, 0.0, 512, true);
        let (without, _) = render_at(text, 0.0, 512, false);
        let james = face::builtin("james").unwrap();
        let row = |j: usize| pixel_of(&camera, 512, james.point(j, 12)).1;
        // Above the brows, and between the lower lids and the mouth.
        for (top, bottom) in [(row(28), row(23)), (row(16), row(11))] {
            for y in top.min(bottom)..top.max(bottom) {
                for x in 0..512 {
                    let (a, b) = (with.get_pixel(x, y).0, without.get_pixel(x, y).0);
                    let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
                    assert!(d <= 2, "{text:?}: pixel ({x}, {y}) differs by {d} with the anatomy drawn");
                }
            }
        }
    }
}

/// Issue 31: the eye is an eyeball behind the lids: open, the pupil is
/// dark at the iris's centre and the white shows beside it; AU5 bares the
/// white above the iris, where the neutral lid covers it; a blink shuts
/// it, the iris's place then skin.
#[test]
fn the_eye_shows_its_iris_and_white_au5_bares_the_white_and_a_blink_shuts_it() {
    let james = face::builtin("james").unwrap();
    let eye = james.anatomy().eyes[0];
    let (r, iris) = (eye.radius, eye.iris_radius);
    // On the ball: the pupil's centre, the white beside the iris, and just above the iris.
    let at = |yaw: f64, pitch: f64| {
        eye.centre + r * glam::DVec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos())
    };
    let rim = (iris / r).asin();
    let (pupil, beside, above) = (at(0.0, 0.0), at(-(rim + 0.35), 0.0), at(0.0, rim + 0.05));
    let (open, camera) = render_at("", 0.0, 512, true);
    let (wide, _) = render_at("au5", 0.0, 512, true);
    let (shut, _) = render_at("blink", 0.0, 512, true);
    let px = |p| pixel_of(&camera, 512, p);
    let (pupil_tone, _) = tone(&open, px(pupil));
    let (white, white_spread) = tone(&open, px(beside));
    assert!(pupil_tone < 40.0, "the pupil is dark: {pupil_tone}");
    assert!(white > 150.0 && white_spread < 40.0, "the white beside the iris: {white}, spread {white_spread}");
    let (wide_above, wide_spread) = tone(&wide, px(above));
    let (open_above, _) = tone(&open, px(above));
    assert!(wide_above > 110.0 && wide_spread < 45.0, "AU5: white above the iris: {wide_above}, {wide_spread}");
    // (On centripetal knots the skin above the lid rests a little higher:
    // 116 against 135 there; the white itself reads 150 and more.)
    assert!(open_above + 15.0 < wide_above, "at rest the lid covers it: {open_above} against {wide_above}");
    let (shut_tone, shut_spread) = tone(&shut, px(pupil));
    assert!(shut_tone > 70.0 && shut_spread > 30.0, "a blink shows skin there: {shut_tone}, spread {shut_spread}");
}

/// Issue 32: the head's pose carries the whole face, the eyes with it:
/// turned 20° to its left and 10° up (AU51 at 0.5, AU53 at 0.4), the pupil
/// is dark and the white beside it light where the head's transform takes
/// them, and the neutral face shows neither there (they moved).
#[test]
fn a_turned_head_carries_the_eyes_where_its_transform_says() {
    let james = face::builtin("james").unwrap();
    let eye = james.anatomy().eyes[0];
    let state = Expression::parse("au51:0.5, au53:0.4").unwrap();
    let pose = state.pose(&james);
    assert!((pose.head[0].to_degrees() - 20.0).abs() < 1e-9 && (pose.head[1].to_degrees() - 10.0).abs() < 1e-9);
    let head = pose.head_transform(james.anatomy());
    let rim = (eye.iris_radius / eye.radius).asin();
    let at = |yaw: f64| head.transform_point3(eye.centre + eye.radius * glam::DVec3::new(yaw.sin(), 0.0, yaw.cos()));
    let (turned, camera) = render_at("au51:0.5, au53:0.4", 0.0, 512, true);
    let (neutral, _) = render_at("", 0.0, 512, true);
    let px = |p| pixel_of(&camera, 512, p);
    let (pupil, beside) = (px(at(0.0)), px(at(-(rim + 0.35))));
    let (pupil_tone, _) = tone(&turned, pupil);
    let (white, white_spread) = tone(&turned, beside);
    assert!(pupil_tone < 40.0, "the turned pupil is dark at {pupil:?}: {pupil_tone}");
    // (Turned from the key light, the white reads 140 rather than 150.)
    assert!(white > 125.0 && white_spread < 30.0, "the white beside it at {beside:?}: {white}, {white_spread}");
    let rest = px(eye.centre + eye.radius * glam::DVec3::Z);
    assert!(
        pupil.0.abs_diff(rest.0) > 20 && pupil.1 < rest.1 - 5,
        "the pupil moved right and up: {rest:?} to {pupil:?}"
    );
    assert!(tone(&neutral, pupil).0 > 60.0, "the neutral face has no pupil there");
}

/// Issue 31: parted lips show the teeth and a dark mouth behind them; at
/// rest the lips meet in a dark line, with no tooth showing.
#[test]
fn parted_lips_show_teeth_and_a_dark_mouth() {
    let james = face::builtin("james").unwrap();
    let teeth = james.anatomy().mouth.upper_teeth;
    let (open, camera) = render_at("mouth-open", 0.0, 512, true);
    let (rest, _) = render_at("", 0.0, 512, true);
    let px = |p| pixel_of(&camera, 512, p);
    // The upper incisors' front just above their edge; the lip line at rest.
    let tooth = teeth.edge + glam::DVec3::new(0.05, 0.25 * teeth.height, 0.0);
    let (tooth_tone, _) = tone(&open, px(tooth));
    assert!(tooth_tone > 90.0, "the upper teeth show: {tooth_tone}");
    // Deep in the mouth, halfway between the lips, at the teeth's depth.
    let lips = 0.5
        * (Expression::parse("mouth-open").unwrap().apply(&james).unwrap().point(7, 12)
            + Expression::parse("mouth-open").unwrap().apply(&james).unwrap().point(8, 12));
    let (deep, _) = tone(&open, px(glam::DVec3::new(0.0, lips.y, teeth.edge.z - teeth.depth)));
    assert!(deep < 60.0, "the mouth is dark inside: {deep}");
    let line = 0.5 * (james.point(7, 12) + james.point(8, 12));
    let (slit, _) = tone(&rest, px(line));
    assert!(slit < 110.0, "closed, the lips meet in a dark line: {slit}");
}

fn reference(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference").join(name)
}

/// Mean absolute difference per channel (0–255) and the share of pixels
/// with any channel off by more than 16.
fn compare(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64) {
    assert_eq!(a.dimensions(), b.dimensions());
    let (mut sum, mut off) = (0u64, 0usize);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d: Vec<u8> = (0..3).map(|c| p[c].abs_diff(q[c])).collect();
        sum += d.iter().map(|&x| x as u64).sum::<u64>();
        off += usize::from(d.iter().any(|&x| x > 16));
    }
    let n = a.pixels().len();
    (sum as f64 / (3 * n) as f64, off as f64 / n as f64)
}

fn check(name: &str, image: &image::RgbaImage) {
    let path = reference(name);
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    image.save(&out).unwrap();
    if std::env::var_os("PDE_FACE_BLESS").is_some() {
        image.save(&path).unwrap();
        return;
    }
    let expected = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8();
    let (mean, off) = compare(image, &expected);
    assert!(
        mean < 1.5 && off < 0.01,
        "{name}: mean difference {mean:.2}, {:.2} % of pixels off by > 16; this render is {}",
        off * 100.0,
        out.display()
    );
}

#[test]
fn the_default_face_matches_its_reference_front_and_turned() {
    check("james-neutral.png", &render("", 0.0));
    check("james-smile-yaw30.png", &render("smile", 30.0));
}

#[test]
fn a_smile_changes_the_mouth_and_not_the_forehead() {
    let (neutral, smile) = (render("", 0.0), render("smile", 0.0));
    let region = |img: &image::RgbaImage, other: &image::RgbaImage, y0: u32, y1: u32| {
        let (mut sum, mut n) = (0u64, 0u64);
        for y in y0..y1 {
            for x in SIZE / 4..3 * SIZE / 4 {
                let (p, q) = (img.get_pixel(x, y), other.get_pixel(x, y));
                sum += (0..3).map(|c| p[c].abs_diff(q[c]) as u64).sum::<u64>();
                n += 3;
            }
        }
        sum as f64 / n as f64
    };
    // The face fills rows ~30..225 of 256: forehead ~35..70, mouth ~165..200.
    let mouth = region(&neutral, &smile, 165, 200);
    let forehead = region(&neutral, &smile, 35, 70);
    assert!(mouth > 3.0 && forehead < mouth / 10.0, "mouth {mouth:.2}, forehead {forehead:.2}");
}

/// A device with the adapter's own limits (compute and storage buffers,
/// which the renderer's WebGL2-shaped limits leave out).
fn compute_device() -> (wgpu::Device, wgpu::Queue) {
    pollster::block_on(async {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
        }
        let adapter = wgpu::Instance::new(desc)
            .request_adapter(&Default::default())
            .await
            .expect("an adapter: install mesa-vulkan-drivers (tools/test.sh does)");
        let descriptor = wgpu::DeviceDescriptor { required_limits: adapter.limits(), ..Default::default() };
        adapter.request_device(&descriptor).await.unwrap()
    })
}

/// The grid tables as the renderer takes them, with `v` in place of the
/// tables' own v-side (a test's way to break the shader's sum).
fn surface_grid<'a>(t: &'a pde_face::pde::GridTables, v: &'a [f32]) -> pde_face::render::surface::SurfaceGrid<'a> {
    pde_face::render::surface::SurfaceGrid { v, ..t.into() }
}

/// v-side tables with mode 1 dropped: what a shader that skipped a mode would draw.
fn without_mode_1(t: &pde_face::pde::GridTables) -> Vec<f32> {
    let mut v = t.v.clone();
    for j in 0..t.nv {
        v[j * t.modes * 4..][..4].fill(0.0);
    }
    v
}

/// The GPU's sum of the surface (`surface.wgsl`, in a compute pass) is the
/// CPU mesher's: james at both orders, positions to 1e-5 of the face's
/// size and normals to 0.1° (off the joins' rows, where the mesh has its
/// own rules). With mode 1's v-table zeroed (a shader that drops a mode),
/// it is not.
#[test]
fn the_gpu_evaluation_of_the_grid_tables_is_the_cpu_mesh() {
    use pde_face::face::{CURVES, SAMPLES};
    use pde_face::pde::GridPlan;
    use pde_face::render::surface::{self, Evaluated::GridPoints};

    let (device, queue) = compute_device();
    let james = face::builtin("james").unwrap();
    let tolerance = 1e-5 * james.size() as f32;
    let grid_options = MeshOptions::default();
    for options in [SolverOptions::default(), SolverOptions::paper()] {
        let mut mesher = FaceMesher::new(&options, &grid_options).unwrap();
        let mesh = mesher.mesh(&james).unwrap();
        let fit = mesher.mesher().fit(&james.boundary_curves()).unwrap();
        let mut plan = GridPlan::new(CURVES, SAMPLES, &james.solver_options(&options), &grid_options).unwrap();
        let mut table = Vec::new();
        plan.write_fit(&fit, &mut table);
        let t = plan.tables();
        let apart = |v: &[f32]| {
            let points = surface::evaluate(&device, &queue, &surface_grid(t, v), &table, GridPoints).unwrap();
            let (mut far, mut turn) = (0.0f32, 0.0f32);
            for p in 0..t.patches {
                for i in 0..t.nu {
                    for j in 0..t.nv {
                        let [x, xu, xv] = points[(p * t.nu + i) * t.nv + j].map(glam::Vec3::from_array);
                        let k = mesh.vertex(p, i, j);
                        far = far.max((x - glam::Vec3::from_array(mesh.positions()[k])).length());
                        if i > 0 && i + 1 < t.nu {
                            let normal = glam::Vec3::from_array(mesh.normals()[k]);
                            turn = turn.max(xv.cross(xu).normalize().angle_between(normal).to_degrees());
                        }
                    }
                }
            }
            (far, turn)
        };
        let (far, turn) = apart(&t.v);
        let order = options.order.number();
        eprintln!("order {order}: the GPU's positions {far:e} from the mesh's, normals {turn}°");
        assert!(far <= tolerance, "order {order}: positions {far:e} apart (tolerance {tolerance:e})");
        assert!(turn <= 0.1, "order {order}: normals {turn}° apart");
        let (broken, _) = apart(&without_mode_1(t));
        assert!(broken > 100.0 * tolerance, "order {order}: without mode 1 still within {broken:e}");
    }
}

/// The surface's vertices as the GPU evaluates them for drawing
/// (`welded_vertex`, here read back through a compute pass) are the CPU
/// mesh's, normals and join rules included: on
/// every vertex of james (plain, smiling with closed eyes, the paper's
/// order with the mouth open, and with curves 18 and 20 laid onto 19 over
/// ten samples, where central tangents vanish), positions within 1e-5 of
/// the face's size and normals within 0.1°. Without the vanishing rule the
/// normals where the curves meet are not.
#[test]
fn the_evaluated_vertices_are_the_cpu_meshs() {
    use pde_face::face::{CURVES, SAMPLES};
    use pde_face::pde::{BoundaryCurve, GridPlan, Mesher, Tangents, VANISHING_TANGENT};
    use pde_face::render::surface::{self, Evaluated::Vertices, SurfaceGrid};

    let (device, queue) = compute_device();
    let neutral = face::builtin("james").unwrap();
    let tolerance = 1e-5 * neutral.size() as f32;
    let grid_options = MeshOptions::default();
    // (Laid lids make the central tangents vanish on shared knots.)
    let central = SolverOptions::default().with_tangents(Tangents::Central).with_knots(Knots::Shared);
    let cases = [
        (SolverOptions::default(), "", false),
        (SolverOptions::default(), "smile:0.8, eyes-closed", false),
        (SolverOptions::paper(), "mouth-open", false),
        (central, "", true),
    ];
    for (options, expression, laid) in cases {
        // Every state on its neutral face's knots.
        let options = neutral.solver_options(&options);
        let mut curves = Expression::parse(expression).unwrap().apply(&neutral).unwrap().boundary_curves();
        if laid {
            // As lids laid onto each other: curves 18 and 20 onto 19 (from 1).
            let on = curves[18].samples().to_vec();
            for c in [17, 19] {
                let mut samples = curves[c].samples().to_vec();
                samples[4..14].copy_from_slice(&on[4..14]);
                curves[c] = BoundaryCurve::new(samples);
            }
        }
        let mut mesher = Mesher::new(CURVES, SAMPLES, &options, &grid_options).unwrap();
        let mesh = mesher.mesh(&curves).unwrap();
        let fit = mesher.fit(&curves).unwrap();
        let mut plan = GridPlan::new(CURVES, SAMPLES, &options, &grid_options).unwrap();
        let mut table = Vec::new();
        plan.write_fit(&fit, &mut table);
        let apart = |vanishing: f32| {
            let grid = SurfaceGrid { vanishing, ..surface_grid(plan.tables(), &plan.tables().v) };
            let vertices = surface::evaluate(&device, &queue, &grid, &table, Vertices).unwrap();
            assert_eq!(vertices.len(), mesh.positions().len());
            let (mut far, mut turn) = (0.0f32, 0.0f32);
            for (k, [x, n, _]) in vertices.into_iter().enumerate() {
                let [x, n] = [x, n].map(glam::Vec3::from_array);
                far = far.max((x - glam::Vec3::from_array(mesh.positions()[k])).length());
                let cpu = glam::Vec3::from_array(mesh.normals()[k]);
                turn = turn.max(if n.is_finite() { n.angle_between(cpu).to_degrees() } else { 180.0 });
            }
            (far, turn)
        };
        let (far, turn) = apart(VANISHING_TANGENT);
        let name = format!("order {}, {:?} tangents, {expression:?}", options.order.number(), options.tangents);
        let name = if laid { format!("{name}, curves laid onto 19") } else { name };
        eprintln!("{name}: vertices {far:e} from the mesh's, normals {turn}°");
        assert!(far <= tolerance && turn <= 0.1, "{name}: positions {far:e}, normals {turn}° apart");
        if laid {
            let (_, unruled) = apart(0.0);
            eprintln!("{name}, without the vanishing rule: normals {unruled}° apart");
            assert!(unruled > 1.0, "{name}: without the vanishing rule the normals are still within {unruled}°");
        }
    }
}

/// The face drawn from its tables and fit (evaluated on the GPU by
/// `surface_evaluate.wgsl`, drawn by `face_surface.wgsl`) is the face drawn
/// from the CPU mesh: james with
/// the patch outlines over it (lines that name the mesh's vertices, so
/// they too are evaluated on the GPU), at both orders and with an
/// expression that closes the eyes, within a mean difference of 0.25 per
/// channel and 0.2 % of pixels off by more than 16 (lavapipe gives 0.0001
/// and none; the margin is for GPUs that fuse or reorder the sums). A
/// shader that drops mode 1 is far outside that.
#[test]
fn the_surface_drawn_from_its_fit_is_the_cpu_mesh_drawn() {
    use pde_face::face::{CURVES, SAMPLES};
    use pde_face::pde::GridPlan;
    use pde_face::render::{Lines, SurfaceData};

    let neutral = face::builtin("james").unwrap();
    let texture = image::load_from_memory(face::builtin_texture("james").unwrap()).unwrap().to_rgba8();
    let mut offscreen = Offscreen::new().expect("an adapter: install mesa-vulkan-drivers (tools/test.sh does)");
    offscreen.renderer().set_texture(texture.width(), texture.height(), texture.as_raw()).unwrap();
    let style = Style { background: [1.0, 1.0, 1.0, 1.0], ..Style::default() };
    let grid_options = MeshOptions::default();
    let cases = [
        (SolverOptions::default(), "", 25.0),
        (SolverOptions::default(), "smile:0.8, eyes-closed", -40.0),
        (SolverOptions::paper(), "mouth-open", 10.0),
    ];
    for (options, expression, yaw) in cases {
        let model = Expression::parse(expression).unwrap().apply(&neutral).unwrap();
        let mut mesher = FaceMesher::new(&options, &grid_options).unwrap();
        let mesh = mesher.mesh(&model).unwrap();
        let fit = mesher.mesher().fit(&model.boundary_curves()).unwrap();
        let mut plan = GridPlan::new(CURVES, SAMPLES, &neutral.solver_options(&options), &grid_options).unwrap();
        let mut table = Vec::new();
        plan.write_fit(&fit, &mut table);
        let mut camera = Camera::framing(Bounds::of(mesh.positions()).unwrap());
        camera.set_angles_deg(yaw, 5.0);
        let outlines = mesh.patch_outlines();
        let lines = [Lines { points: None, segments: &outlines, colour: [0.1, 0.3, 0.9, 0.8] }];
        let data =
            MeshData { positions: mesh.positions(), normals: mesh.normals(), uvs: mesh.uvs(), indices: mesh.indices() };
        let cpu = offscreen.render(data, &lines, SIZE, SIZE, &camera, &style).unwrap();
        let cpu = image::RgbaImage::from_raw(SIZE, SIZE, cpu).unwrap();
        let mut draw = |v: &[f32]| {
            let grid = surface_grid(plan.tables(), v);
            let surface = SurfaceData { grid, fit: &table, uvs: mesh.uvs(), indices: mesh.indices() };
            let gpu = offscreen.render_surface(surface, &lines, SIZE, SIZE, &camera, &style).unwrap();
            image::RgbaImage::from_raw(SIZE, SIZE, gpu).unwrap()
        };
        let gpu = draw(&plan.tables().v);
        let name = format!(
            "surface-{}-{}",
            options.order.number(),
            if expression.is_empty() { "neutral" } else { expression }
        )
        .replace([':', ',', ' ', '.'], "_");
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        cpu.save(out.join(format!("{name}-cpu.png"))).unwrap();
        gpu.save(out.join(format!("{name}-gpu.png"))).unwrap();
        let (mean, off) = compare(&gpu, &cpu);
        eprintln!("{name}: mean difference {mean:.4}, {:.4} % of pixels off by > 16", off * 100.0);
        assert!(mean < 0.25 && off < 0.002, "{name}: mean {mean:.3}, {:.3} % off", off * 100.0);
        let broken = draw(&without_mode_1(plan.tables()));
        let (mean, off) = compare(&broken, &cpu);
        assert!(mean > 5.0 && off > 0.1, "{name} without mode 1: mean {mean:.3}, {:.3} % off", off * 100.0);
    }
}
