//! Property tests over random smooth curve sets (native only: proptest).
#![cfg(not(target_arch = "wasm32"))]

use glam::DVec3;
use pde_face::pde::{sample_parameter, BoundaryCurve, MeshOptions, Mesher, SolveError, SolverOptions, Surface};
use proptest::prelude::*;

/// A closed curve from a few random Fourier terms per axis, at height `y`,
/// plus a bump that no truncated series holds exactly.
fn curve(terms: &[(f64, f64, f64)], bump: f64, y: f64, samples: usize) -> BoundaryCurve {
    BoundaryCurve::new(
        (0..samples)
            .map(|m| {
                let v = sample_parameter(m, samples);
                let mut p = DVec3::new(3.0 * v.cos(), y, 2.0 * v.sin());
                for (n, &(ax, ay, az)) in terms.iter().enumerate() {
                    let nv = (n + 1) as f64 * v;
                    p += DVec3::new(ax * nv.cos(), ay * nv.sin(), az * (nv + 0.3).cos());
                }
                p.z += bump * (-(v - 1.5).powi(2) * 8.0).exp();
                p
            })
            .collect(),
    )
}

prop_compose! {
    fn curve_set()(
        patches in 1usize..=4,
        samples in prop::sample::select(vec![24usize, 46, 64]),
    )(
        terms in prop::collection::vec(prop::collection::vec((-0.5f64..0.5, -0.3f64..0.3, -0.5f64..0.5), 0..6), 3 * patches + 1),
        bumps in prop::collection::vec(-1.0f64..1.0, 3 * patches + 1),
        gaps in prop::collection::vec(0.2f64..2.0, 3 * patches + 1),
        samples in Just(samples),
    ) -> Vec<BoundaryCurve> {
        let mut y = 0.0;
        terms.iter().zip(&bumps).zip(&gaps).map(|((t, &b), &g)| { y += g; curve(t, b, y, samples) }).collect()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn the_surface_meets_every_sample(curves in curve_set(), modes in 0usize..8, a in 0.25f64..3.0) {
        let samples = curves[0].samples().len();
        let options = SolverOptions::default().with_modes(modes.min(samples / 2 - 1)).with_a(a);
        // On uneven curves the centripetal knots overshoot more than the
        // thirds do: at large a and N, past the bound, the options are
        // refused (and say so) rather than met.
        let surface = match Surface::new(&curves, &options) {
            Err(SolveError::Overshoot { .. }) => return Ok(()),
            other => other.unwrap(),
        };
        let size = 10.0;
        for (c, curve) in curves.iter().enumerate() {
            let (p, l) = if c + 1 == curves.len() { (surface.patch_count() - 1, 3) } else { (c / 3, c % 3) };
            let u = surface.options().patch_knots(p)[l];
            for (m, &sample) in curve.samples().iter().enumerate() {
                let got = surface.eval(p, u, sample_parameter(m, samples)).position;
                prop_assert!((got - sample).length() <= 1e-9 * size, "curve {} sample {}: {} vs {}", c + 1, m + 1, got, sample);
            }
        }
    }

    #[test]
    fn meshing_never_panics_and_either_works_or_says_why(
        curves in curve_set(),
        modes in 0usize..40,
        a in -1.0f64..50.0,
        nu in 0usize..12,
        nv in 0usize..12,
    ) {
        let samples = curves[0].samples().len();
        let options = SolverOptions::default().with_modes(modes).with_a(a).placed(&curves);
        match Mesher::new(curves.len(), samples, &options, &MeshOptions::default().with_grid(nu, nv)) {
            Ok(mut mesher) => {
                let mesh = mesher.mesh(&curves).unwrap();
                prop_assert!(mesh.positions().iter().flatten().all(|x| x.is_finite()));
            }
            Err(e) => prop_assert!(matches!(
                e,
                SolveError::ModesOutOfRange { .. } | SolveError::InvalidA { .. } | SolveError::InvalidGrid { .. } | SolveError::BasisOverflow { .. } | SolveError::Overshoot { .. }
            ), "{e}"),
        }
    }
}
