//! The PDE surface of a whole face: known answers that hold for any face.
//! One body for native `cargo test` and for wasm-bindgen-test.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec3;
use pde_face::face::{self, analytic_test_face, FaceMesher, CURVES, SAMPLES};
use pde_face::pde::{
    sample_parameter, GridPlan, GridTables, Knots, Mesh, MeshOptions, SolverOptions, Surface, Tangents, ENTRY_FLOATS,
};

/// Where curve j (from 0) is met: its patch and that patch's u-knot.
fn patch_and_u(surface: &Surface, j: usize) -> (usize, f64) {
    let (patch, l) = if j == CURVES - 1 { (8, 3) } else { (j / 3, j % 3) };
    (patch, surface.options().patch_knots(patch)[l])
}

/// The angle between two unit vectors, resolved below 1e-8 rad (which the
/// arccosine of their dot product is not).
fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

#[test]
fn the_surface_meets_every_sample_of_every_curve() {
    let face = analytic_test_face();
    let tolerance = 1e-9 * face.size();
    for options in [SolverOptions::default(), SolverOptions::default().with_modes(6).with_a(2.0)] {
        let surface = face::surface(&face, &options).unwrap();
        let mut worst = 0.0f64;
        for (j, curve) in face.boundary_curves().iter().enumerate() {
            let (patch, u) = patch_and_u(&surface, j);
            for (m, &sample) in curve.samples().iter().enumerate() {
                let got = surface.eval(patch, u, sample_parameter(m, SAMPLES)).position;
                worst = worst.max((got - sample).length());
            }
        }
        assert!(worst <= tolerance, "{options:?}: worst miss {worst:e} > {tolerance:e}");
    }
}

#[test]
fn james_meets_every_sample_at_the_default_and_the_papers_options() {
    let james = face::builtin("james").unwrap();
    let tolerance = 1e-9 * james.size();
    for options in [SolverOptions::default(), SolverOptions::paper()] {
        let surface = face::surface(&james, &options).unwrap();
        for (j, curve) in james.boundary_curves().iter().enumerate() {
            let (patch, u) = patch_and_u(&surface, j);
            for (m, &sample) in curve.samples().iter().enumerate() {
                let miss = (surface.eval(patch, u, sample_parameter(m, SAMPLES)).position - sample).length();
                assert!(miss <= tolerance, "{options:?}: curve {}, sample {}: {miss:e}", j + 1, m + 1);
            }
        }
    }
}

/// The sixth order's promise on the default face: the two patches at a
/// join have one normal on it (analytically, to 1e-9 rad: their `X_u` are
/// the chain's tangent times each patch's length, to 1e-9 of the face's
/// size, and their `X_v` the shared curve's), also at shared knots, where
/// the `X_u` are the same; and the mesh shows no fold there (from its
/// positions alone, `Mesh::join_creases`: median at most 4°, 95th
/// percentile at most 15°; the paper's configuration folds by 37° and
/// 116°).
#[test]
fn the_default_face_is_smooth_across_its_joins() {
    let james = face::builtin("james").unwrap();
    for options in [SolverOptions::default(), SolverOptions::default().with_knots(Knots::Shared)] {
        let surface = face::surface(&james, &options).unwrap();
        let length = |p: usize| surface.options().patch_length(p);
        for p in 0..8 {
            for k in 0..=200 {
                let v = std::f64::consts::TAU * k as f64 / 200.0;
                let (below, above) = (surface.eval(p, 1.0, v), surface.eval(p + 1, 0.0, v));
                let gap = (below.du / length(p) - above.du / length(p + 1)).length();
                let join = format!("{:?} knots, patches {} and {}, v = {v}", options.knots, p + 1, p + 2);
                assert!(gap <= 1e-9 * james.size(), "X_t at the join of {join}: {gap:e}");
                let turn = angle(below.normal(), above.normal());
                assert!(turn <= 1e-9, "the normals at the join of {join}: {turn:e} rad apart");
            }
        }
    }
    let percentiles = |options: &SolverOptions| {
        let mut creases =
            FaceMesher::new(options, &MeshOptions::default()).unwrap().mesh(&james).unwrap().join_creases();
        creases.sort_by(f32::total_cmp);
        let at = |q: f64| creases[((creases.len() - 1) as f64 * q).round() as usize];
        (at(0.5), at(0.95))
    };
    let (p50, p95) = percentiles(&SolverOptions::default());
    assert!(p50 <= 4.0 && p95 <= 15.0, "creases at the joins: median {p50}°, 95th percentile {p95}°");
    let (p50, p95) = percentiles(&SolverOptions::paper());
    assert!(p50 > 30.0 && p95 > 100.0, "the measure tells the paper's folds apart: {p50}°, {p95}°");
}

/// Neither built-in face shows bands: `Mesh::bands`, the normal's second
/// difference along u, stays low at the default options (measured: james
/// 1.20° at the 95th percentile and 2.35° at the 99th, mediapipe-canonical
/// 1.92° at the 95th; with central tangents 1.55°, 4.09° and 2.29°; at
/// shared knots, as before issue 31, 1.52°, 3.45° and 2.84°).
///
/// And the line across james's forehead is gone: the row of the mesh just
/// above curve 25 (the brows' upper edge), where patch 9 starts, bent by
/// 0.92° on average at shared knots, which force the patch to speed up
/// from the brow's 4 mm between curves to the forehead's 25 mm within a
/// few rows; on centripetal knots, 0.25°.
#[test]
fn the_built_in_faces_show_no_bands() {
    let mesh = |name: &str, options: &SolverOptions| {
        let face = face::builtin(name).unwrap();
        FaceMesher::new(options, &MeshOptions::default()).unwrap().mesh(&face).unwrap()
    };
    let bands = |name: &str, options: &SolverOptions| {
        let mut b = mesh(name, options).bands();
        b.sort_by(f32::total_cmp);
        let at = |q: f64| b[((b.len() - 1) as f64 * q).round() as usize];
        (at(0.95), at(0.99))
    };
    let (p95, p99) = bands("james", &SolverOptions::default());
    assert!(p95 <= 1.35 && p99 <= 2.7, "james's bands: {p95}° at the 95th percentile, {p99}° at the 99th");
    let (p95, _) = bands("mediapipe-canonical", &SolverOptions::default());
    assert!(p95 <= 2.2, "mediapipe-canonical's bands: {p95}° at the 95th percentile");
    let central = SolverOptions::default().with_tangents(Tangents::Central);
    let (p95, p99) = bands("james", &central);
    assert!(p95 > 1.35 && p99 > 2.7, "the measure tells central tangents apart: {p95}°, {p99}°");
    // Bands are column by column, each the inner rows 1..rows − 1.
    let forehead = |options: &SolverOptions| {
        let m = mesh("james", options);
        let (b, rows) = (m.bands(), m.rows());
        let row = 8 * (m.nu() - 1) + 1;
        let column = |j: usize| b[j * (rows - 2) + row - 1];
        (0..m.nv() - 2).map(column).sum::<f32>() / (m.nv() - 2) as f32
    };
    let (now, shared) =
        (forehead(&SolverOptions::default()), forehead(&SolverOptions::default().with_knots(Knots::Shared)));
    assert!(now <= 0.4 && shared >= 0.8, "james's forehead row bends by {now}° (shared knots: {shared}°)");
}

#[test]
fn neighbouring_patches_agree_on_their_shared_curve() {
    let face = analytic_test_face();
    let surface = face::surface(&face, &SolverOptions::default()).unwrap();
    for p in 0..8 {
        for k in 0..=100 {
            let v = std::f64::consts::PI * k as f64 / 100.0;
            let gap = (surface.eval(p, 1.0, v).position - surface.eval(p + 1, 0.0, v).position).length();
            assert!(gap < 1e-12 * face.size(), "patches {} and {} part by {gap:e} at v = {v}", p + 1, p + 2);
        }
    }
}

#[test]
fn partial_derivatives_match_finite_differences_on_the_face() {
    let face = analytic_test_face();
    for options in [SolverOptions::paper(), SolverOptions::default()] {
        let surface = face::surface(&face, &options).unwrap();
        // Not smaller: at a = 0.5 a position carries ~1e-10 of rounding
        // (the cardinal functions sum terms of ~1e5), which a difference
        // quotient divides by 2h.
        let h = 1e-4;
        for p in 0..9 {
            for (u, v) in [(0.1, 0.4), (0.5, 1.3), (0.85, 2.6)] {
                let point = surface.eval(p, u, v);
                let fu = (surface.eval(p, u + h, v).position - surface.eval(p, u - h, v).position) / (2.0 * h);
                let fv = (surface.eval(p, u, v + h).position - surface.eval(p, u, v - h).position) / (2.0 * h);
                let (eu, ev) = ((fu - point.du).length(), (fv - point.dv).length());
                assert!(eu < 1e-6 * (1.0 + point.du.length()), "{options:?}: X_u, patch {}: {eu:e}", p + 1);
                assert!(ev < 1e-6 * (1.0 + point.dv.length()), "{options:?}: X_v, patch {}: {ev:e}", p + 1);
            }
        }
    }
}

fn face_mesh(options: &MeshOptions) -> Mesh {
    FaceMesher::new(&SolverOptions::default(), options).unwrap().mesh(&analytic_test_face()).unwrap()
}

#[test]
fn a_mirror_symmetric_face_gives_a_mirror_symmetric_mesh() {
    let mesh = face_mesh(&MeshOptions::default());
    let nv = mesh.nv();
    let mut worst = 0.0f32;
    for p in 0..9 {
        for i in 0..mesh.nu() {
            for j in 0..nv {
                let (a, b) = (mesh.vertex(p, i, j), mesh.vertex(p, i, nv - 1 - j));
                let (pa, pb) = (mesh.positions()[a], mesh.positions()[b]);
                let (na, nb) = (mesh.normals()[a], mesh.normals()[b]);
                for (x, y) in [(pa, pb), (na, nb)] {
                    worst = worst.max((x[0] + y[0]).abs()).max((x[1] - y[1]).abs()).max((x[2] - y[2]).abs());
                }
            }
        }
    }
    assert!(worst < 1e-5, "mirror asymmetry {worst:e}");
}

#[test]
fn normals_have_unit_length_and_point_out_of_the_face() {
    let face = analytic_test_face();
    let mesh = face_mesh(&MeshOptions::default());
    for (k, (n, p)) in mesh.normals().iter().zip(mesh.positions()).enumerate() {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5, "vertex {k}: |n| = {len}");
        // Out of the face: away from the head's vertical axis, x = 0, z = z_mirror.
        let outward = n[0] * p[0] + n[2] * (p[2] - face.z_mirror() as f32);
        assert!(outward > 0.0, "vertex {k} at {p:?}: normal {n:?} points into the head");
    }
}

#[test]
fn the_mesh_grid_is_the_surface_on_its_grid() {
    let face = analytic_test_face();
    let options = MeshOptions::default();
    let mesh = face_mesh(&options);
    let surface = face::surface(&face, &SolverOptions::default()).unwrap();
    for p in [0, 4, 8] {
        for (i, j) in [(0, 0), (7, 13), (15, 20), (30, 40)] {
            // Row i is even in the patch's chart.
            let want = surface.eval(p, surface.options().local_u(p, options.u_at(i)), options.v_at(j)).position;
            let got = mesh.positions()[mesh.vertex(p, i, j)];
            let err = (0..3).map(|a| (got[a] as f64 - want[a]).abs()).fold(0.0, f64::max);
            assert!(err < 1e-6 * face.size(), "patch {} ({i}, {j}): {got:?} vs {want}", p + 1);
        }
    }
}

/// `X`, `X_u` and `X_v` at grid point (p, i, j) from a grid's tables and a
/// fit table, by the sum of `pde::grid`'s docs and nothing else, as a
/// shader would read them; `drop` leaves one group out (a broken reader).
fn from_tables(t: &GridTables, fit: &[f32], (p, i, j): (usize, usize, usize), drop: Option<usize>) -> [DVec3; 3] {
    let (modes, stride) = (t.modes, t.fit_stride());
    let mut out = [DVec3::ZERO; 3];
    for l in 0..t.conditions {
        let source = &fit[t.source(p, l) * stride..][..stride];
        let row = |r: usize| DVec3::from_array(std::array::from_fn(|a| source[ENTRY_FLOATS * r + a] as f64));
        for g in (0..modes + 2).filter(|&g| Some(g) != drop) {
            let at = (((p * (modes + 2) + g) * t.conditions + l) * t.nu + i) * 2;
            let (b, db) = (t.u[at] as f64, t.u[at + 1] as f64);
            let (h, hv) = if g == 0 {
                (row(0), DVec3::ZERO)
            } else if g <= modes {
                let v = &t.v[(j * modes + g - 1) * 4..][..4];
                let (a, bn) = (row(g), row(modes + g));
                (a * v[0] as f64 + bn * v[1] as f64, a * v[2] as f64 + bn * v[3] as f64)
            } else {
                (0..4).fold((DVec3::ZERO, DVec3::ZERO), |(d, dv), k| {
                    let r = row(2 * modes + 1 + t.stencil_samples[4 * j + k] as usize);
                    (d + r * t.stencil_weights[8 * j + k] as f64, dv + r * t.stencil_weights[8 * j + 4 + k] as f64)
                })
            };
            out[0] += h * b;
            out[1] += h * db;
            out[2] += hv * b;
        }
    }
    out
}

/// The grid's tables and a state's fit table hold the whole surface: read
/// by the documented sum, they give the mesher's mesh of james, at both
/// orders and two densities, to 1e-5 of the face's size for positions and
/// 0.1° for normals (off the joins' rows, where the mesh has its own
/// rules); with one group left out, they do not.
#[test]
fn the_grid_tables_and_a_fit_table_give_the_mesh() {
    let james = face::builtin("james").unwrap();
    let curves = james.boundary_curves();
    let tolerance = 1e-5 * james.size();
    for options in [SolverOptions::default(), SolverOptions::paper()] {
        for grid in [MeshOptions::default(), MeshOptions::default().with_grid(12, 17)] {
            let mut mesher = FaceMesher::new(&options, &grid).unwrap();
            let mesh = mesher.mesh(&james).unwrap();
            let fit = mesher.mesher().fit(&curves).unwrap();
            let mut plan = GridPlan::new(CURVES, SAMPLES, &james.solver_options(&options), &grid).unwrap();
            let mut table = Vec::new();
            plan.write_fit(&fit, &mut table);
            let t = plan.tables();
            assert_eq!(table.len(), t.sources() * t.fit_stride());
            assert!(table.chunks_exact(ENTRY_FLOATS).all(|e| e[3] == 0.0), "each entry's fourth float is a zero");
            let (mut far, mut turn, mut broken) = (0.0f64, 0.0f64, 0.0f64);
            for p in 0..t.patches {
                for i in 0..t.nu {
                    for j in 0..t.nv {
                        let k = mesh.vertex(p, i, j);
                        let want = DVec3::from_array(mesh.positions()[k].map(f64::from));
                        let [x, xu, xv] = from_tables(t, &table, (p, i, j), None);
                        far = far.max((x - want).length());
                        broken = broken.max((from_tables(t, &table, (p, i, j), Some(1))[0] - want).length());
                        if i > 0 && i + 1 < t.nu {
                            let normal = DVec3::from_array(mesh.normals()[k].map(f64::from));
                            turn = turn.max(xv.cross(xu).normalize().angle_between(normal).to_degrees());
                        }
                    }
                }
            }
            let case = format!("order {}, {} × {}", options.order.number(), grid.nu, grid.nv);
            assert!(far <= tolerance, "{case}: positions {far:e} apart (tolerance {tolerance:e})");
            assert!(turn <= 0.1, "{case}: normals {turn}° apart");
            assert!(broken > 100.0 * tolerance, "{case}: without mode 1 still within {broken:e}");
        }
    }
}

/// The rig's mesh of james in a mixed state, sampled every 101st vertex:
/// the same numbers natively and in wasm (the fixture is written natively,
/// with `PDE_FACE_BLESS=1`), to 1e-6 of the face's size for positions and
/// 1e-5 for normals (f32 output of f64 sums in another order).
#[test]
fn the_mesh_is_the_same_on_every_target() {
    let james = face::builtin("james").unwrap();
    let text = include_str!("fixtures/james-mesh-samples.json");
    check_fixture(&james, "james-mesh-samples.json", text, &SolverOptions::default(), 101);
}

/// The paper's configuration (order 4, a = 1) gives the mesh it gave before
/// the sixth-order option existed: a copy of that mesh, every 17th vertex of
/// the same mixed state, written before the option was added, of james as
/// the model was then (`james-planar-layout.json`: its curves were cut
/// level all the way round; since, curves 5 to 10 part beyond the mouth's
/// corners). Re-blessed once since, when AU2 of the state was redesigned
/// for the brow band's new layout (issue 16): the old AU2 still gave the old
/// copy exactly, so the solver's part of it had not changed. Re-blessed
/// again for issue 31, which redesigned the smile and AU2 and gave AU26 a
/// jaw of its own (no file of `src/pde/` changed): the state is the
/// paper's transforms alone since, as printed, so that designing the
/// action units never moves these copies again.
#[test]
fn the_papers_configuration_gives_the_mesh_it_always_gave() {
    let james = face::FaceModel::from_json(include_str!("fixtures/james-planar-layout.json")).unwrap();
    let text = include_str!("fixtures/james-paper-mesh.json");
    check_fixture(&james, "james-paper-mesh.json", text, &SolverOptions::paper(), 17);
}

fn check_fixture(neutral: &face::FaceModel, name: &str, text: &str, options: &SolverOptions, every: usize) {
    use pde_face::expr::{Expression, Rig};
    const STATE: &str = "paper-smile:0.7, paper-brow-raise-left:0.5, paper-mouth-open:0.3";
    let mut rig = Rig::new(neutral, options, &MeshOptions::default()).unwrap();
    let mesh = rig.mesh(&Expression::parse(STATE).unwrap()).unwrap();
    let picked: Vec<usize> = (0..mesh.positions().len()).step_by(every).collect();
    let sample = |a: &[[f32; 3]]| picked.iter().map(|&i| a[i].to_vec()).collect::<Vec<_>>();
    let (positions, normals) = (sample(mesh.positions()), sample(mesh.normals()));
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("PDE_FACE_BLESS").is_some() {
        let doc = serde_json::json!({ "state": STATE, "every": every, "positions": positions, "normals": normals });
        let path = format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
        std::fs::write(path, serde_json::to_string(&doc).unwrap() + "\n").unwrap();
        return;
    }
    let fixture: serde_json::Value = serde_json::from_str(text).expect("the fixture is JSON");
    assert_eq!((fixture["state"].as_str(), fixture["every"].as_u64()), (Some(STATE), Some(every as u64)), "{name}");
    let size = neutral.size() as f32;
    for (key, got, tolerance) in [("positions", &positions, 1e-6 * size), ("normals", &normals, 1e-5)] {
        let want = fixture[key].as_array().unwrap();
        assert_eq!(want.len(), got.len(), "{name}, {key}: sample count");
        for (k, (w, g)) in want.iter().zip(got).enumerate() {
            for c in 0..3 {
                let w = w[c].as_f64().unwrap() as f32;
                assert!(
                    (w - g[c]).abs() <= tolerance,
                    "{name}, {key} of vertex {}: {} here, {w} in the fixture",
                    k * every,
                    g[c]
                );
            }
        }
    }
}
