//! One full update of a face: fit the 28 curves, solve the 9 patches, and
//! write the mesh's positions and exact normals. The target (issue 2) is
//! under 100 µs at the default 31 × 41 on one core.
//!
//! And one expression change on james, both ways (issue 4): moving the curves
//! and re-solving, against blending the rig's precomputed fits.

use criterion::{criterion_group, criterion_main, Criterion};
use pde_face::expr::{Expression, Rig};
use pde_face::face::{self, analytic_test_face, FaceMesher};
use pde_face::pde::{MeshOptions, SolverOptions};

fn update(c: &mut Criterion) {
    let face = analytic_test_face();
    for (nu, nv) in [(31, 41), (121, 161)] {
        let mut mesher = FaceMesher::new(&SolverOptions::default(), &MeshOptions::default().with_grid(nu, nv)).unwrap();
        let mut mesh = mesher.mesh(&face).unwrap();
        c.bench_function(&format!("update {nu}x{nv}"), |b| b.iter(|| mesher.update(&face, &mut mesh).unwrap()));
    }
}

fn expression(c: &mut Criterion) {
    let james = face::builtin("james").unwrap();
    let (options, mesh_options) = (SolverOptions::default(), MeshOptions::default());
    let state = Expression::parse("smile:0.8, au2-left:0.5, blink:0.3").unwrap();
    let mut solver = FaceMesher::new(&options, &mesh_options).unwrap();
    let mut mesh = solver.mesh(&james).unwrap();
    c.bench_function("expression re-solve 31x41", |b| {
        b.iter(|| solver.update(&state.apply(&james).unwrap(), &mut mesh).unwrap())
    });
    let mut rig = Rig::new(&james, &options, &mesh_options).unwrap();
    c.bench_function("expression blend 31x41", |b| b.iter(|| rig.update(&state, &mut mesh).unwrap()));
    c.bench_function("rig new", |b| b.iter(|| Rig::new(&james, &options, &mesh_options).unwrap()));
}

criterion_group!(benches, update, expression);
criterion_main!(benches);
