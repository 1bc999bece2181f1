//! The tangents of the sixth order: `X_u` on each curve that two patches
//! share (and on the chain's first and last curve), estimated from the
//! curves by a linear scheme ([`Tangents`]).
//!
//! A chain of `3 P + 1` curves has `P + 1` such curves, `c = 3q` for
//! q = 0..P. Patch p takes the tangents of curves `3p` and `3p + 3` as its
//! conditions `X_u(0, v)` and `X_u(1, v)`, so two patches that share a
//! curve share its tangent: the surface is C1 across the join.
//!
//! Each tangent is a fixed combination `T_q = Σ_c W_qc C_c` of the curves,
//! the same at every v. So it is also that combination of the curves' fits
//! (the Fourier coefficients and residuals are linear in the samples): the
//! tangents' fit is computed from the curves' fit ([`TangentPlan::fit_into`])
//! and never from samples, and a blend of fits carries its tangents with it.

use crate::pde::{CurveFit, Tangents};

/// Weights below this fraction of a row's largest are dropped: the
/// spline's reach decays by a factor of about 3.7 per curve, so a long
/// chain's far curves add nothing that f64 could hold.
const NEGLIGIBLE: f64 = 1e-17;

/// The weights `W_qc` of every tangent, planned once per options.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentPlan {
    scheme: Tangents,
    /// For each shared curve q = 0..P, the curves and weights of its tangent.
    rows: Vec<Vec<(usize, f64)>>,
}

impl TangentPlan {
    /// Plans the tangents of a chain of `curves` curves (`3 P + 1`, checked
    /// by the caller) met at the (validated) u-knots.
    pub fn new(scheme: Tangents, curves: usize, knots: [f64; 4]) -> Self {
        // The chain's parameter: curve 3p + l at p + u_l.
        let t: Vec<f64> = (0..curves).map(|c| (c / 3) as f64 + knots[c % 3]).collect();
        let shared = (0..curves).step_by(3);
        let rows = match scheme {
            Tangents::Central => shared
                .map(|c| {
                    let first = c.clamp(1, curves - 2) - 1;
                    let nodes = [t[first], t[first + 1], t[first + 2]];
                    (first..first + 3).zip(lagrange_slopes(nodes, t[c])).collect()
                })
                .collect(),
            Tangents::Spline => {
                let slopes = SplineSlopes::new(&t);
                shared.map(|c| slopes.row(c)).collect()
            }
        };
        Self { scheme, rows }
    }

    pub fn scheme(&self) -> Tangents {
        self.scheme
    }

    /// Number of tangents, `P + 1`.
    pub fn count(&self) -> usize {
        self.rows.len()
    }

    /// The curves (from 0) and weights whose sum is tangent q.
    pub fn weights(&self, q: usize) -> &[(usize, f64)] {
        &self.rows[q]
    }

    /// The fit of the tangents (as `P + 1` curves) from the fit of the
    /// curves, into `out`, reusing its storage.
    pub fn fit_into(&self, curves: &CurveFit, out: &mut CurveFit) {
        curves.combine_into(&self.rows, out);
    }
}

/// The derivatives at `at` of the three Lagrange polynomials on `nodes`:
/// `L_i'(x) = Σ_{j≠i} Π_{k≠i,j} (x − x_k) / Π_{k≠i} (x_i − x_k)`.
fn lagrange_slopes(nodes: [f64; 3], at: f64) -> [f64; 3] {
    std::array::from_fn(|i| {
        let others: Vec<f64> = (0..3).filter(|&k| k != i).map(|k| nodes[k]).collect();
        let denominator: f64 = others.iter().map(|x| nodes[i] - x).product();
        ((at - others[1]) + (at - others[0])) / denominator
    })
}

/// The slopes `m = A⁻¹ R y` of the natural cubic spline through values y
/// at the knots t, as rows of weights on y.
///
/// With `h_i = t_{i+1} − t_i` and `δ_i = (y_{i+1} − y_i) / h_i²`, C2
/// continuity at an inner knot is
/// `m_{i−1} / h_{i−1} + 2 (1/h_{i−1} + 1/h_i) m_i + m_{i+1} / h_i = 3 (δ_{i−1} + δ_i)`,
/// and a natural end (no second derivative) is `2 m_0 / h_0 + m_1 / h_0 = 3 δ_0`
/// (likewise at the last knot). A is symmetric and tridiagonal, so row c
/// of `A⁻¹ R` is `zᵀ R` with `A z = e_c`, one Thomas solve per row.
struct SplineSlopes {
    /// A's diagonal and its off-diagonal (`off[i] = A[i][i+1] = 1 / h_i`).
    diagonal: Vec<f64>,
    off: Vec<f64>,
}

impl SplineSlopes {
    fn new(t: &[f64]) -> Self {
        let n = t.len();
        let off: Vec<f64> = t.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let diagonal = (0..n)
            .map(|i| 2.0 * (if i > 0 { off[i - 1] } else { 0.0 } + if i + 1 < n { off[i] } else { 0.0 }))
            .collect();
        Self { diagonal, off }
    }

    /// Slope c's weights on the values.
    fn row(&self, c: usize) -> Vec<(usize, f64)> {
        let (n, off) = (self.diagonal.len(), &self.off);
        // Thomas: forward elimination, then back substitution, of A z = e_c.
        let (mut d, mut rhs) = (self.diagonal.clone(), vec![0.0; n]);
        rhs[c] = 1.0;
        for i in 1..n {
            let f = off[i - 1] / d[i - 1];
            d[i] -= f * off[i - 1];
            rhs[i] -= f * rhs[i - 1];
        }
        let mut z = vec![0.0; n];
        z[n - 1] = rhs[n - 1] / d[n - 1];
        for i in (0..n - 1).rev() {
            z[i] = (rhs[i] - off[i] * z[i + 1]) / d[i];
        }
        // (zᵀ R)_k: R's row i is 3 (δ_{i−1} + δ_i) as weights on y.
        let mut w = vec![0.0; n];
        for i in 0..n {
            if i > 0 {
                let s = 3.0 * z[i] * off[i - 1] * off[i - 1];
                (w[i], w[i - 1]) = (w[i] + s, w[i - 1] - s);
            }
            if i + 1 < n {
                let s = 3.0 * z[i] * off[i] * off[i];
                (w[i + 1], w[i]) = (w[i + 1] + s, w[i] - s);
            }
        }
        let largest = w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        w.into_iter().enumerate().filter(|(_, x)| x.abs() > NEGLIGIBLE * largest).collect()
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    const KNOTS: [f64; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

    /// Tangent q of the scalar values `y` (one per curve).
    fn tangent(plan: &TangentPlan, q: usize, y: &[f64]) -> f64 {
        plan.weights(q).iter().map(|&(c, w)| w * y[c]).sum()
    }

    fn chain_parameter(c: usize, knots: [f64; 4]) -> f64 {
        (c / 3) as f64 + knots[c % 3]
    }

    #[test]
    fn central_tangents_are_hand_worked_differences() {
        let plan = TangentPlan::new(Tangents::Central, 10, KNOTS);
        assert_eq!(plan.count(), 4);
        // Inner: (C_{c+1} − C_{c−1}) / (2/3); ends: (−3 C_0 + 4 C_1 − C_2) / (2/3).
        let close = |got: &[(usize, f64)], want: &[(usize, f64)]| {
            got.len() == want.len() && got.iter().zip(want).all(|(a, b)| a.0 == b.0 && (a.1 - b.1).abs() < 1e-12)
        };
        assert!(close(plan.weights(1), &[(2, -1.5), (3, 0.0), (4, 1.5)]), "{:?}", plan.weights(1));
        assert!(close(plan.weights(0), &[(0, -4.5), (1, 6.0), (2, -1.5)]), "{:?}", plan.weights(0));
        assert!(close(plan.weights(3), &[(7, 1.5), (8, -6.0), (9, 4.5)]), "{:?}", plan.weights(3));
    }

    #[test]
    fn every_scheme_is_exact_for_quadratics_in_the_chain_parameter() {
        let knots = [0.0, 0.3, 0.55, 1.0];
        for scheme in [Tangents::Central, Tangents::Spline] {
            let plan = TangentPlan::new(scheme, 13, knots);
            // The spline is exact for lines only (natural ends), the parabola for quadratics.
            type Case = (fn(f64) -> f64, fn(f64) -> f64);
            let cases: &[Case] = match scheme {
                Tangents::Central => &[(|t| 2.0 + 3.0 * t - 0.7 * t * t, |t| 3.0 - 1.4 * t)],
                Tangents::Spline => &[(|t| 2.0 + 3.0 * t, |_| 3.0)],
            };
            for (f, df) in cases {
                let y: Vec<f64> = (0..13).map(|c| f(chain_parameter(c, knots))).collect();
                for q in 0..plan.count() {
                    let (got, want) = (tangent(&plan, q, &y), df(chain_parameter(3 * q, knots)));
                    assert!((got - want).abs() < 1e-11, "{scheme:?} tangent {q}: {got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn spline_tangents_make_a_c2_natural_spline() {
        // Build the Hermite cubics from the slopes and check the second
        // derivative matches at an inner knot and vanishes at the ends.
        let knots = [0.0, 0.3, 0.55, 1.0];
        let t: Vec<f64> = (0..7).map(|c| chain_parameter(c, knots)).collect();
        let y = [0.3, -1.0, 2.0, 0.5, 0.25, 1.5, -0.75];
        let slopes = SplineSlopes::new(&t);
        let m: Vec<f64> = (0..7).map(|c| slopes.row(c).iter().map(|&(k, w)| w * y[k]).sum()).collect();
        // Second derivative of the Hermite cubic on [t_i, t_{i+1}] at its ends.
        let second = |i: usize, at_end: bool| {
            let h = t[i + 1] - t[i];
            let d = (y[i + 1] - y[i]) / h;
            if at_end {
                (2.0 * m[i] + 4.0 * m[i + 1] - 6.0 * d) / h
            } else {
                (6.0 * d - 4.0 * m[i] - 2.0 * m[i + 1]) / h
            }
        };
        for i in 1..6 {
            let (left, right) = (second(i - 1, true), second(i, false));
            assert!((left - right).abs() < 1e-10, "C2 at knot {i}: {left} vs {right}");
        }
        assert!(second(0, false).abs() < 1e-10 && second(5, true).abs() < 1e-10, "natural ends");
        let plan = TangentPlan::new(Tangents::Spline, 7, knots);
        for q in 0..3 {
            assert!((tangent(&plan, q, &y) - m[3 * q]).abs() < 1e-12);
        }
    }
}
