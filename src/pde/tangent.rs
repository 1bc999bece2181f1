//! The tangents of the sixth order: `X_u` on each curve that two patches
//! share (and on the chain's first and last curve), estimated from the
//! curves by a linear scheme ([`Tangents`]).
//!
//! A chain of `3 P + 1` curves has `P + 1` such curves, `c = 3q` for
//! q = 0..P. Patch p takes the tangents of curves `3p` and `3p + 3` as its
//! conditions `X_u(0, v)` and `X_u(1, v)`, so two patches that share a
//! curve share its tangent: the surface is C1 across the join.
//!
//! Each tangent is a fixed combination `T_q = Σ_c W_qc C_c` of the curves
//! for each group of u-functions (mode 0, modes 1..N, the remainder;
//! [`UBasis`]): the same combination for every group under
//! [`Tangents::Central`] and [`Tangents::Spline`], one per group under
//! [`Tangents::C2`]. So it is also that combination of the curves' fit
//! (the Fourier coefficients and residuals are linear in the samples,
//! group by group): the tangents' fit is computed from the curves' fit
//! ([`TangentPlan::fit_into`]) and never from samples, and a blend of fits
//! carries its tangents with it.

use crate::pde::basis::UBasis;
use crate::pde::{Combination, CurveFit, Order, SolverOptions, Tangents};

/// Weights below this fraction of a row's largest are dropped: the
/// spline's reach decays by a factor of about 3.7 per curve (the C2
/// scheme's by about 13 per patch), so a long chain's far curves add
/// nothing that f64 could hold.
const NEGLIGIBLE: f64 = 1e-17;

/// Weights on the curves, one row per tangent: `rows[q]` holds the curves
/// (from 0) and weights whose sum is tangent q.
pub type TangentRows = Vec<Vec<(usize, f64)>>;

/// The weights `W_qc` of every tangent, planned once per options.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentPlan {
    scheme: Tangents,
    /// The rows of each group of u-functions: one set shared by every
    /// group, or at [`Tangents::C2`] one per group (`N + 2`).
    groups: Vec<TangentRows>,
    /// The same weights, dense, as [`CurveFit::combine_into`] takes them.
    combination: Combination,
}

impl TangentPlan {
    /// Plans the tangents of the chain whose patches have the sixth-order
    /// `bases` (one per patch, on its knots and with its length: curve
    /// `3p + l` at `t_p + L_p k_{p,l}` of the chain's parameter t, see
    /// [`Knots`](crate::pde::Knots)). The tangents are `X_t`; patch p takes
    /// them as `X_u = L_p X_t` (its bases' ψ_4 and ψ_5 carry `L_p`).
    pub fn new(scheme: Tangents, bases: &[UBasis]) -> Self {
        let curves = 3 * bases.len() + 1;
        let t = chain_parameter(bases);
        let central: TangentRows = (0..curves)
            .step_by(3)
            .map(|c| {
                let first = c.clamp(1, curves - 2) - 1;
                let nodes = [t[first], t[first + 1], t[first + 2]];
                (first..first + 3).zip(lagrange_slopes(nodes, t[c])).collect()
            })
            .collect();
        let groups = match scheme {
            Tangents::Central => vec![central],
            Tangents::Spline => {
                let slopes = SplineSlopes::new(&t);
                vec![(0..curves).step_by(3).map(|c| slopes.row(c)).collect()]
            }
            Tangents::C2 => (0..bases[0].group_count()).map(|g| c2_rows(g, bases, &central)).collect(),
        };
        let combination = Combination::new(curves, &groups);
        Self { scheme, groups, combination }
    }

    /// The plan `options` ask for, for a chain whose patches have `bases`:
    /// none at fourth order, whose patches take no tangents.
    pub fn of(options: &SolverOptions, bases: &[UBasis]) -> Option<Self> {
        match options.order {
            Order::Fourth => None,
            Order::Sixth => Some(Self::new(options.tangents, bases)),
        }
    }

    pub fn scheme(&self) -> Tangents {
        self.scheme
    }

    /// Number of tangents, `P + 1`.
    pub fn count(&self) -> usize {
        self.groups[0].len()
    }

    /// The curves (from 0) and weights whose sum is tangent q in group g
    /// of the u-functions (0: mode 0; n: mode n; N + 1: the remainder).
    pub fn weights(&self, g: usize, q: usize) -> &[(usize, f64)] {
        &self.groups[g.min(self.groups.len() - 1)][q]
    }

    /// The fit of the tangents (as `P + 1` curves) from the fit of the
    /// curves, into `out`, reusing its storage.
    pub fn fit_into(&self, curves: &CurveFit, out: &mut CurveFit) {
        curves.combine_into(&self.combination, out);
    }
}

/// The chain's parameter at each curve: curve `3p + l` at
/// `t_p + L_p k_{p,l}`, with `t_p` the lengths of the patches before p.
fn chain_parameter(bases: &[UBasis]) -> Vec<f64> {
    let mut t = Vec::with_capacity(3 * bases.len() + 1);
    let mut start = 0.0;
    for basis in bases {
        let (knots, length) = (basis.knots(), basis.length());
        t.extend(knots[..3].iter().map(|k| start + length * k));
        start += length;
    }
    t.push(start);
    t
}

/// The C2 tangents of group g: those for which the group's term has the
/// same second derivative in the chain's parameter on both sides of every
/// join.
///
/// With patch p's cardinal functions ψ_l of the group (l = 0..3 the values
/// at its knots, 4 and 5 the slopes at u = 0 and 1, these times its length
/// `L_p`: [`UBasis::eval`]), `α_l = ψ_l''(1)` of patch q − 1 and
/// `β_l = ψ_l''(0)` of patch q, and `X_tt = X_uu / L²`, the two patches
/// have the same `X_tt` on shared curve 3q when
/// `a_4 T_{q−1} + (a_5 − b_4) T_q − b_5 T_{q+1} = Σ_l b_l C_{3q+l} − Σ_l a_l C_{3q−3+l}`
/// (l = 0..3) with `a = α / L_{q−1}²` and `b = β / L_q²`, for q = 1..P−1.
/// The first and last tangents are the `central` ones (one-sided
/// parabolas): the chain's ends are no joins. The system is tridiagonal and
/// diagonally dominant (mode 0 on even knots of equal patches: 26 on the
/// diagonal, 2 beside it), so Thomas's algorithm solves it without
/// pivoting, with the curves' weights as its right-hand sides.
fn c2_rows(g: usize, bases: &[UBasis], central: &TangentRows) -> TangentRows {
    let patches = bases.len();
    let curves = 3 * patches + 1;
    let n = patches + 1;
    // A's three diagonals and R, dense in the curves.
    let (mut lower, mut diagonal, mut upper) = (vec![0.0; n], vec![1.0; n], vec![0.0; n]);
    let mut rhs = vec![vec![0.0; curves]; n];
    for q in [0, patches] {
        for &(c, w) in &central[q] {
            rhs[q][c] = w;
        }
    }
    for q in 1..patches {
        let (before, after) = (&bases[q - 1], &bases[q]);
        let alpha = before.second_derivative(g, 1.0).map(|x| x / (before.length() * before.length()));
        let beta = after.second_derivative(g, 0.0).map(|x| x / (after.length() * after.length()));
        (lower[q], diagonal[q], upper[q]) = (alpha[4], alpha[5] - beta[4], -beta[5]);
        for l in 0..4 {
            rhs[q][3 * q + l] += beta[l];
            rhs[q][3 * q - 3 + l] -= alpha[l];
        }
    }
    // Thomas: forward elimination, then back substitution.
    for q in 1..n {
        let f = lower[q] / diagonal[q - 1];
        diagonal[q] -= f * upper[q - 1];
        let (done, row) = rhs.split_at_mut(q);
        for (x, y) in row[0].iter_mut().zip(&done[q - 1]) {
            *x -= f * y;
        }
    }
    for q in (0..n).rev() {
        if q + 1 < n {
            let (row, next) = rhs.split_at_mut(q + 1);
            for (x, y) in row[q].iter_mut().zip(&next[0]) {
                *x -= upper[q] * y;
            }
        }
        rhs[q].iter_mut().for_each(|x| *x /= diagonal[q]);
    }
    rhs.into_iter().map(sparse).collect()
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
        sparse(w)
    }
}

/// The weights w as `(curve, weight)`, less those below [`NEGLIGIBLE`] of the largest.
fn sparse(w: Vec<f64>) -> Vec<(usize, f64)> {
    let largest = w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    w.into_iter().enumerate().filter(|(_, x)| x.abs() > NEGLIGIBLE * largest).collect()
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::Order;

    const KNOTS: [f64; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

    fn basis(knots: [f64; 4]) -> UBasis {
        UBasis::new(Order::Sixth, 3, 0.5, knots).unwrap()
    }

    fn plan(scheme: Tangents, curves: usize, knots: [f64; 4]) -> TangentPlan {
        TangentPlan::new(scheme, &vec![basis(knots); (curves - 1) / 3])
    }

    /// Four patches of their own knots and lengths.
    fn uneven() -> Vec<UBasis> {
        let knots = [[0.0, 0.3, 0.55, 1.0], [0.0, 0.1, 0.35, 1.0], [0.0, 0.45, 0.8, 1.0], [0.0, 0.2, 0.7, 1.0]];
        let lengths = [1.0, 0.4, 1.7, 0.9];
        knots.iter().zip(lengths).map(|(&k, length)| basis(k).with_length(length)).collect()
    }

    /// Tangent q of the scalar values `y` (one per curve), in group g.
    fn tangent_in(plan: &TangentPlan, g: usize, q: usize, y: &[f64]) -> f64 {
        plan.weights(g, q).iter().map(|&(c, w)| w * y[c]).sum()
    }

    /// Tangent q of mode 0 (every group's, but at C2).
    fn tangent(plan: &TangentPlan, q: usize, y: &[f64]) -> f64 {
        tangent_in(plan, 0, q, y)
    }

    #[test]
    fn central_tangents_are_hand_worked_differences() {
        let plan = plan(Tangents::Central, 10, KNOTS);
        assert_eq!(plan.count(), 4);
        // Inner: (C_{c+1} − C_{c−1}) / (2/3); ends: (−3 C_0 + 4 C_1 − C_2) / (2/3).
        let close = |got: &[(usize, f64)], want: &[(usize, f64)]| {
            got.len() == want.len() && got.iter().zip(want).all(|(a, b)| a.0 == b.0 && (a.1 - b.1).abs() < 1e-12)
        };
        assert!(close(plan.weights(0, 1), &[(2, -1.5), (3, 0.0), (4, 1.5)]), "{:?}", plan.weights(0, 1));
        assert!(close(plan.weights(0, 0), &[(0, -4.5), (1, 6.0), (2, -1.5)]), "{:?}", plan.weights(0, 0));
        assert!(close(plan.weights(0, 3), &[(7, 1.5), (8, -6.0), (9, 4.5)]), "{:?}", plan.weights(0, 3));
        assert_eq!(plan.weights(0, 2), plan.weights(4, 2), "one set for every group");
    }

    #[test]
    fn every_scheme_is_exact_for_quadratics_in_the_chain_parameter() {
        let knots = [0.0, 0.3, 0.55, 1.0];
        for (scheme, bases) in [Tangents::Central, Tangents::Spline, Tangents::C2]
            .into_iter()
            .flat_map(|scheme| [(scheme, vec![basis(knots); 4]), (scheme, uneven())])
        {
            let plan = TangentPlan::new(scheme, &bases);
            let t = chain_parameter(&bases);
            // The spline is exact for lines only (natural ends), the parabola
            // for quadratics, and so C2's mode 0: the quintics then carry the
            // quadratic itself, whose X_uu agrees at every join.
            type Case = (fn(f64) -> f64, fn(f64) -> f64);
            let cases: &[Case] = match scheme {
                Tangents::Central | Tangents::C2 => &[(|t| 2.0 + 3.0 * t - 0.7 * t * t, |t| 3.0 - 1.4 * t)],
                Tangents::Spline => &[(|t| 2.0 + 3.0 * t, |_| 3.0)],
            };
            for (f, df) in cases {
                let y: Vec<f64> = (0..13).map(|c| f(t[c])).collect();
                for q in 0..plan.count() {
                    let (got, want) = (tangent(&plan, q, &y), df(t[3 * q]));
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
        let t = chain_parameter(&[basis(knots), basis(knots)]);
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
        let plan = plan(Tangents::Spline, 7, knots);
        for q in 0..3 {
            assert!((tangent(&plan, q, &y) - m[3 * q]).abs() < 1e-12);
        }
    }

    /// Group g's `X_uu` gap across each inner join of a chain of 13 curves
    /// of values y, under `plan`: from patch q − 1's conditions at u = 1
    /// and patch q's at u = 0.
    fn x_uu_gaps(plan: &TangentPlan, bases: &[UBasis], g: usize, y: &[f64]) -> Vec<f64> {
        // X_tt = X_uu / L² of patch p at u.
        let second = |p: usize, u: f64| {
            let (at, length) = (bases[p].second_derivative(g, u), bases[p].length());
            let t = |q: usize| tangent_in(plan, g, q, y);
            ((0..4).map(|l| at[l] * y[3 * p + l]).sum::<f64>() + at[4] * t(p) + at[5] * t(p + 1)) / (length * length)
        };
        (1..4).map(|q| (second(q - 1, 1.0) - second(q, 0.0)) / (1.0 + second(q, 0.0).abs())).collect()
    }

    #[test]
    fn c2_tangents_give_every_term_the_same_second_derivative_on_both_sides_of_a_join() {
        let knots = [0.0, 0.3, 0.55, 1.0];
        let y: Vec<f64> = (0..13).map(|c| ((c * 7919) % 13) as f64 / 3.0 - 2.0).collect();
        // Shared knots, and every patch its own knots and length.
        for bases in [vec![basis(knots); 4], uneven()] {
            let c2 = TangentPlan::new(Tangents::C2, &bases);
            let central = TangentPlan::new(Tangents::Central, &bases);
            for g in 0..bases[0].group_count() {
                let gaps = x_uu_gaps(&c2, &bases, g, &y);
                assert!(gaps.iter().all(|d| d.abs() < 1e-10), "group {g}: {gaps:?}");
                // Not by accident: the central tangents leave them apart.
                let apart = x_uu_gaps(&central, &bases, g, &y).iter().fold(0.0f64, |a, d| a.max(d.abs()));
                assert!(apart > 1e-2, "group {g}: the central scheme's gap {apart}");
            }
        }
        let c2 = plan(Tangents::C2, 13, knots);
        let central = plan(Tangents::Central, 13, knots);
        // The first and last tangents are the central ones; the rest reach every curve.
        assert_eq!(c2.weights(2, 0), central.weights(0, 0));
        assert_eq!(c2.weights(2, 4), central.weights(0, 4));
        assert_eq!(c2.weights(2, 2).len(), 13);
        assert_ne!(c2.weights(1, 2), c2.weights(4, 2), "one set per group");
    }
}
