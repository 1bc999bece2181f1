//! The sweep behind the default solver options (README, "Choosing the
//! method's options"): order × a × tangent scheme on shared knots, then the
//! knots' placements at order 6, measured on the built-in faces and on a
//! few expressions, printed as a Markdown table.
//!
//! ```sh
//! cargo run --release --example sweep                       # creases, X_u at the joins, update time
//! cargo run --release --example sweep -- --scan DIR         # and the fit to james's scan (menpo3d's data/)
//! ```
//!
//! `DIR` holds menpo3d 0.8.6's `james.obj` and `james.ljson`
//! (`tools/rebuild-james.sh` fetches them). Each column:
//! - crease p50 / p95 / max: [`Mesh::join_creases`] on james at 31 × 41,
//!   neutral; "worst p95" the largest p95 over the expressions below;
//! - sample miss: the largest distance from a curve sample to the surface
//!   at its knot, relative to the face's size;
//! - X_t gap: the largest `|X_t|` difference between the two patches at a
//!   join (`X_u` over the patch's length), analytically ([`Surface::eval`]),
//!   relative to the face's size; analytic p95: the 95th percentile of the
//!   angle between their normals;
//! - mediapipe p95: the crease p95 of mediapipe-canonical, neutral;
//! - bands p95 / p99: [`Mesh::bands`] on james, neutral (mediapipe bands:
//!   its p95 on mediapipe-canonical);
//! - scan: the mesh's distance to the scan (mean, p95, mm) and its normals'
//!   angle to the scan's (p50 / p95), from [`import::fit_report`], against
//!   the scan as given (the import cuts the curves from it smoothed);
//! - update: the median time of one rig update of an expression change.

use std::path::PathBuf;
use std::time::Instant;

use pde_face::expr::{Expression, Rig};
use pde_face::face::{self, FaceModel};
use pde_face::import::{self, ImportOptions, LandmarkSet, Scan, ScanIndex, Units};
use pde_face::pde::{Knots, Mesh, MeshOptions, Order, SolverOptions, Tangents};

const EXPRESSIONS: [&str; 5] = ["smile", "mouth-open", "eyes-closed", "surprise", "anger"];

fn percentile(mut v: Vec<f32>, q: f64) -> f32 {
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn mesh(face: &FaceModel, options: &SolverOptions, state: &str) -> Mesh {
    let mut rig = Rig::new(face, options, &MeshOptions::default()).expect("valid options");
    rig.mesh(&Expression::parse(state).expect("a known expression")).expect("an accepted state")
}

/// The largest `|X_u|` difference across the joins, relative to the face's
/// size, and the 95th percentile of the angle between the two sides'
/// normals there (degrees), analytically.
fn analytic_joins(face: &FaceModel, options: &SolverOptions) -> (f64, f32) {
    let surface = face::surface(face, options).expect("valid options");
    let length = |p: usize| surface.options().patch_length(p);
    let (mut worst, mut angles) = (0.0f64, Vec::new());
    for p in 0..8 {
        for k in 0..=200 {
            let v = std::f64::consts::PI * k as f64 / 200.0;
            let (below, above) = (surface.eval(p, 1.0, v), surface.eval(p + 1, 0.0, v));
            worst = worst.max((below.du / length(p) - above.du / length(p + 1)).length());
            let (a, b) = (below.normal(), above.normal());
            angles.push(a.cross(b).length().atan2(a.dot(b)).to_degrees() as f32);
        }
    }
    (worst / face.size(), percentile(angles, 0.95))
}

/// The largest miss of a curve sample by the surface, relative to the face's size.
fn sample_miss(face: &FaceModel, options: &SolverOptions) -> f64 {
    let surface = face::surface(face, options).expect("valid options");
    let mut worst = 0.0f64;
    for (j, curve) in face.boundary_curves().iter().enumerate() {
        let (patch, l) = if j == face::CURVES - 1 { (8, 3) } else { (j / 3, j % 3) };
        let u = surface.options().patch_knots(patch)[l];
        for (m, &sample) in curve.samples().iter().enumerate() {
            let v = pde_face::pde::sample_parameter(m, face::SAMPLES);
            worst = worst.max((surface.eval(patch, u, v).position - sample).length());
        }
    }
    worst / face.size()
}

/// The median over 15 rounds of the mean time of one rig update (µs).
fn update_time(face: &FaceModel, options: &SolverOptions) -> f64 {
    let mut rig = Rig::new(face, options, &MeshOptions::default()).expect("valid options");
    let states = [Expression::parse("smile:0.8, au2-left:0.5, blink:0.3").unwrap(), Expression::neutral()];
    let mut mesh = rig.mesh(&states[0]).unwrap();
    let mut rounds: Vec<f64> = (0..15)
        .map(|_| {
            let start = Instant::now();
            for k in 0..200 {
                rig.update(&states[k % 2], &mut mesh).unwrap();
            }
            start.elapsed().as_secs_f64() * 1e6 / 200.0
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    rounds[7]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scan_dir = args.iter().position(|a| a == "--scan").map(|k| PathBuf::from(&args[k + 1]));
    let james = face::builtin("james").unwrap();
    let mediapipe = face::builtin("mediapipe-canonical").unwrap();
    // James imported again from its scan: the model (the committed one, as
    // tools/rebuild-james.sh checks) and the scan in the model's frame.
    let imported = scan_dir.as_ref().map(|dir| {
        let scan = Scan::read(&dir.join("james.obj")).expect("james.obj");
        let text = std::fs::read_to_string(dir.join("james.ljson")).expect("james.ljson");
        let landmarks = LandmarkSet::from_json(&text, "james.ljson").expect("landmarks");
        let options = ImportOptions { units: Units::Millimetres, ..ImportOptions::default() };
        import::import_face(&scan, &landmarks, &options).expect("the import")
    });
    // The fit is to the scan as given, not as the import smoothed it.
    let raw = imported
        .as_ref()
        .zip(scan_dir.as_ref())
        .map(|(f, dir)| Scan::read(&dir.join("james.obj")).expect("james.obj").map_positions(|p| f.frame.apply(p)));
    let index = raw.as_ref().map(ScanIndex::new);
    println!("| order | tangents | a | knots | crease p50 | p95 | max | worst p95 | X_t gap | analytic p95 | sample miss | mediapipe p95 | bands p95 / p99 | mediapipe bands | scan: mean, p95 (mm) | normals p50 / p95 | update (µs) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut configs = vec![(Order::Fourth, Tangents::Central)];
    configs.extend([Tangents::Central, Tangents::Spline, Tangents::C2].map(|t| (Order::Sixth, t)));
    let shared = configs
        .into_iter()
        .flat_map(|(order, tangents)| [0.1, 0.25, 0.5, 0.75, 1.0].map(|a| (order, tangents, a, Knots::Shared)));
    let placed = [Knots::Centripetal, Knots::Chord].into_iter().flat_map(|knots| {
        [Tangents::Central, Tangents::C2].map(|tangents| (Order::Sixth, tangents, 0.5, knots.clone()))
    });
    for (order, tangents, a, knots) in shared.chain(placed) {
        {
            let options =
                SolverOptions::default().with_order(order).with_tangents(tangents).with_a(a).with_knots(knots);
            let neutral = mesh(&james, &options, "");
            let (creases, bands) = (neutral.join_creases(), neutral.bands());
            let mp_bands = percentile(mesh(&mediapipe, &options, "").bands(), 0.95);
            let worst = EXPRESSIONS
                .iter()
                .map(|e| percentile(mesh(&james, &options, e).join_creases(), 0.95))
                .fold(0.0f32, f32::max);
            let mp = percentile(mesh(&mediapipe, &options, "").join_creases(), 0.95);
            let (gap, analytic) = analytic_joins(&james, &options);
            let fit = match (&imported, &index) {
                (Some(f), Some(index)) => {
                    let r = import::fit_report(&f.model, index, &options).expect("valid options");
                    format!("{:.2}, {:.2} | {:.1}° / {:.1}°", 10.0 * r.mean, 10.0 * r.p95, r.normal_p50, r.normal_p95)
                }
                _ => "– | –".to_string(),
            };
            let tangents = if order == Order::Sixth { tangents.name() } else { "–" };
            println!(
                "| {} | {tangents} | {a} | {} | {:.1}° | {:.1}° | {:.1}° | {worst:.1}° | {:.0e} | {:.1}° | {:.0e} | {mp:.1}° | {:.2}° / {:.2}° | {mp_bands:.2}° | {fit} | {:.0} |",
                order.number(),
                options.knots.name(),
                percentile(creases.clone(), 0.5),
                percentile(creases.clone(), 0.95),
                percentile(creases, 1.0),
                gap,
                analytic,
                sample_miss(&james, &options),
                percentile(bands.clone(), 0.95),
                percentile(bands, 0.99),
                update_time(&james, &options),
            );
        }
    }
}
