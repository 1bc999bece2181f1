//! One full update of a face: fit the 28 curves, solve the 9 patches, and
//! write the mesh's positions and exact normals, at both orders of the PDE
//! (issue 16: the default update stays under 100 µs at the default 31 × 41
//! on one core).
//!
//! And one expression change on james, both ways (issue 4): moving the curves
//! and re-solving, against blending the rig's precomputed fits; and the
//! change as a GPU reader of the surface takes it (issue 19): the check
//! of the moved curves and the rig's blend of fit tables, no fit, no mesh.
//!
//! And a tracker's frame (issue 32): ARKit's 52 weights read by name and
//! checked, as `setWeights` takes them, and their fit table.

use criterion::{criterion_group, criterion_main, Criterion};
use pde_face::expr::{arkit_names, Expression, Rig};
use pde_face::face::{self, analytic_test_face, FaceMesher};
use pde_face::face::{CURVES, SAMPLES};
use pde_face::pde::{GridPlan, MeshOptions, Order, SolverOptions};

/// The defaults at each order.
fn orders() -> [(u32, SolverOptions); 2] {
    [Order::Fourth, Order::Sixth].map(|o| (o.number(), SolverOptions::default().with_order(o)))
}

fn update(c: &mut Criterion) {
    let face = analytic_test_face();
    for (order, options) in orders() {
        for (nu, nv) in [(31, 41), (121, 161)] {
            let mut mesher = FaceMesher::new(&options, &MeshOptions::default().with_grid(nu, nv)).unwrap();
            let mut mesh = mesher.mesh(&face).unwrap();
            c.bench_function(&format!("update order {order} {nu}x{nv}"), |b| {
                b.iter(|| mesher.update(&face, &mut mesh).unwrap())
            });
        }
    }
}

fn expression(c: &mut Criterion) {
    let james = face::builtin("james").unwrap();
    let state = Expression::parse("smile:0.8, au2-left:0.5, blink:0.3").unwrap();
    let mesh_options = MeshOptions::default();
    for (order, options) in orders() {
        let mut solver = FaceMesher::new(&options, &mesh_options).unwrap();
        let mut mesh = solver.mesh(&james).unwrap();
        c.bench_function(&format!("expression re-solve order {order} 31x41"), |b| {
            b.iter(|| solver.update(&state.apply(&james).unwrap(), &mut mesh).unwrap())
        });
        let mut rig = Rig::new(&james, &options, &mesh_options).unwrap();
        c.bench_function(&format!("expression blend order {order} 31x41"), |b| {
            b.iter(|| rig.update(&state, &mut mesh).unwrap())
        });
        // The GPU reader's plan at james's own knots, as the widget makes it.
        let mut grid = GridPlan::new(CURVES, SAMPLES, &james.solver_options(&options), &mesh_options).unwrap();
        let (tables, mut table) = (rig.tables(&mut grid), Vec::new());
        c.bench_function(&format!("expression check order {order} 31x41"), |b| b.iter(|| rig.check(&state).unwrap()));
        c.bench_function(&format!("expression fit table order {order} 31x41"), |b| {
            b.iter(|| tables.blend(&rig.check(&state).unwrap(), &mut table))
        });
        c.bench_function(&format!("rig new order {order}"), |b| {
            b.iter(|| Rig::new(&james, &options, &mesh_options).unwrap())
        });
    }
}

fn tracker(c: &mut Criterion) {
    let james = face::builtin("james").unwrap();
    let (options, mesh_options) = (SolverOptions::default(), MeshOptions::default());
    let mut rig = Rig::new(&james, &options, &mesh_options).unwrap();
    let mut grid = GridPlan::new(CURVES, SAMPLES, &james.solver_options(&options), &mesh_options).unwrap();
    let (tables, mut table) = (rig.tables(&mut grid), Vec::new());
    // Every name a little, as a face at rest reads to a tracker.
    let names: Vec<&str> = arkit_names().collect();
    let frame = || Expression::from_weights(names.iter().map(|&n| (n, 0.1))).unwrap();
    c.bench_function("tracker frame weights and check (52 ARKit names)", |b| b.iter(|| rig.check(&frame()).unwrap()));
    c.bench_function("tracker frame fit table (52 ARKit names)", |b| {
        b.iter(|| tables.blend(&rig.check(&frame()).unwrap(), &mut table))
    });
}

criterion_group!(benches, update, expression, tracker);
criterion_main!(benches);
