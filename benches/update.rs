//! One full update of a face: fit the 28 curves, solve the 9 patches, and
//! write the mesh's positions and exact normals. The target (issue 2) is
//! under 100 µs at the default 31 × 41 on one core.

use criterion::{criterion_group, criterion_main, Criterion};
use pde_face::face::{analytic_test_face, FaceMesher};
use pde_face::pde::{MeshOptions, SolverOptions};

fn update(c: &mut Criterion) {
    let face = analytic_test_face();
    for (nu, nv) in [(31, 41), (121, 161)] {
        let mut mesher = FaceMesher::new(&SolverOptions::default(), &MeshOptions::default().with_grid(nu, nv)).unwrap();
        let mut mesh = mesher.mesh(&face).unwrap();
        c.bench_function(&format!("update {nu}x{nv}"), |b| b.iter(|| mesher.update(&face, &mut mesh).unwrap()));
    }
}

criterion_group!(benches, update);
criterion_main!(benches);
