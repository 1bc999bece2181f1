//! Smooth test curves for the solver's own tests.

use glam::DVec3;

use crate::pde::{sample_parameter, BoundaryCurve, Knots, Order, SolverOptions, Tangents};

/// The shapes of [`smooth_chain`].
#[derive(Clone, Copy, Debug)]
pub enum CurveShape {
    /// A wavy, bumpy tube: several Fourier modes and a part that no truncated
    /// series holds (`|sin v|³`), so the remainder term has work to do.
    Wavy,
    /// The wavy tube with its curves unevenly apart (y = k + 0.35 sin 1.7 k:
    /// gaps from 0.4 to 1.6), as a face's are.
    Uneven,
}

/// `count` closed curves of `samples` samples, one unit apart in y.
pub fn smooth_chain(count: usize, samples: usize, shape: CurveShape) -> Vec<BoundaryCurve> {
    (0..count)
        .map(|k| {
            let t = k as f64;
            BoundaryCurve::new(
                (0..samples)
                    .map(|m| {
                        let v = sample_parameter(m, samples);
                        let y = match shape {
                            CurveShape::Wavy => t,
                            CurveShape::Uneven => t + 0.35 * (1.7 * t).sin(),
                        };
                        DVec3::new(
                            (2.0 + 0.3 * t.sin()) * v.cos() + 0.2 * (3.0 * v + t).cos(),
                            y + 0.1 * (2.0 * v).sin(),
                            (1.5 + 0.2 * (0.7 * t).cos()) * v.sin() + 0.3 * v.sin().abs().powi(3),
                        )
                    })
                    .collect(),
            )
        })
        .collect()
}

/// The paper's configuration, and the sixth order with each tangent scheme.
pub fn every_order() -> [SolverOptions; 4] {
    let sixth = SolverOptions::paper().with_order(Order::Sixth);
    let [central, spline, c2] =
        [Tangents::Central, Tangents::Spline, Tangents::C2].map(|t| sixth.clone().with_tangents(t));
    [SolverOptions::paper(), central, spline, c2]
}

/// [`every_order`] on the wavy chain of `count` curves, then the sixth order
/// with C2 tangents (at the paper's a, as the others) and each patch at the
/// chord-length knots of the uneven chain (see [`Knots::chord`]) on that
/// chain: each configuration with its curves.
pub fn every_configuration(count: usize) -> Vec<(Vec<BoundaryCurve>, SolverOptions)> {
    let wavy = smooth_chain(count, 46, CurveShape::Wavy);
    let uneven = smooth_chain(count, 46, CurveShape::Uneven);
    let sixth = SolverOptions::paper().with_order(Order::Sixth).with_tangents(Tangents::C2);
    let chord = sixth.with_knots(Knots::chord(&uneven));
    every_order().into_iter().map(|o| (wavy.clone(), o)).chain([(uneven, chord)]).collect()
}
