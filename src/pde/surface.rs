//! A chain of Bloor–Wilson patches through boundary curves, evaluated point
//! by point with exact partial derivatives.

use glam::DVec3;

use crate::pde::basis::{GroupKind, UBasis};
use crate::pde::fourier::{validate_curves, CurveFit, CurveSeries, SeriesPlan};
use crate::pde::spline::Stencil;
use crate::pde::tangent::TangentPlan;
use crate::pde::{sample_parameter, BoundaryCurve, SolveError, SolverOptions};

/// Curves per patch: each patch meets four consecutive curves.
pub const CURVES_PER_PATCH: usize = 4;

/// A [`Surface`] bounds its overshoot ([`MAX_OVERSHOOT`](crate::pde::MAX_OVERSHOOT))
/// at this many even steps of u: a multiple of 30 and of 40, so that the
/// rows of meshes of 31 and 41 points are among them.
const OVERSHOOT_STEPS: usize = 240;

/// A surface point with its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// `X(u, v)`.
    pub position: DVec3,
    /// `∂X/∂u`.
    pub du: DVec3,
    /// `∂X/∂v`.
    pub dv: DVec3,
}

impl SurfacePoint {
    /// The unit normal `X_v × X_u / |X_v × X_u|`, or zero where the surface is
    /// singular. For curves that run across a face from its right to its left
    /// (v) and patches that climb from chin to forehead (u), it points out of
    /// the face.
    pub fn normal(&self) -> DVec3 {
        self.dv.cross(self.du).normalize_or_zero()
    }
}

/// The paper's coefficients of one patch, as solved from its conditions.
///
/// Each coefficient is a vector in x, y, z; each term has four (order 4)
/// or six (order 6). See [`Surface::coefficients`].
#[derive(Clone, Debug, PartialEq)]
pub struct PatchCoefficients {
    /// `a00, a01, a02, a03` of eq. 3 (at sixth order, the quintic's `a00..a05`).
    pub a0: Vec<DVec3>,
    /// For n = 1..N (index n − 1), the scaled `(c1, c2, c3, c4[, c5, c6])` of `A_n` (eq. 4).
    pub a: Vec<Vec<DVec3>>,
    /// For n = 1..N, the scaled coefficients of `B_n` (eq. 5).
    pub b: Vec<Vec<DVec3>>,
    /// At each sample `v_m`, the scaled `r_1..r_4(v_m)` of eq. 6 (at sixth order `r_1..r_6`).
    pub r: Vec<Vec<DVec3>>,
    /// The decay rates `a n` for n = 1..N, then `w`.
    pub rates: Vec<f64>,
}

/// The Bloor–Wilson surface through a chain of `3 P + 1` closed curves: P
/// patches, patch p (from 0) meeting curves `3p .. 3p + 3` at the u-knots, so
/// that neighbours share a curve (conventions §3).
///
/// Every patch is eq. 2, `X(u, v) = A_0(u) + Σ_{n=1}^{N} [A_n(u) cos nv + B_n(u) sin nv] + R(u, v)`,
/// with each u-function fixed by its values at the four knots (all positional
/// conditions: the paper's modified formulation), and the remainder
/// `R = r_1 e^{wu} + r_2 e^{−wu} + r_3 u e^{wu} + r_4 u e^{−wu}` (eq. 6) solved at
/// each sample so that the surface meets every sample of every curve.
///
/// At [`Order::Sixth`](crate::pde::Order::Sixth) each u-function has two
/// more terms (see [`UBasis`](crate::pde::UBasis)) and two more conditions,
/// `X_u(0, v)` and `X_u(1, v)`: the tangents of the patch's first and last
/// curve ([`TangentPlan`]), each a series with a residual like a curve's.
/// The neighbour that shares the curve takes the same tangent, so the
/// surface is C1 across every join, and still meets every sample.
#[derive(Clone, Debug)]
pub struct Surface {
    options: SolverOptions,
    samples: usize,
    /// Each patch's u-functions, on its knots.
    bases: Vec<UBasis>,
    series: Vec<CurveSeries>,
    /// At sixth order, the tangent on curve 3q (q = 0..P), as a series with
    /// its residual; empty at fourth order.
    tangents: Vec<CurveSeries>,
}

impl Surface {
    /// Solves the surface through `curves` (validated: see [`SolveError`]; a
    /// and N such that the surface would overshoot its curves a hundredfold
    /// are refused as a mesher refuses them). Centripetal knots not yet
    /// placed are placed from `curves` themselves ([`SolverOptions::placed`]).
    pub fn new(curves: &[BoundaryCurve], options: &SolverOptions) -> Result<Self, SolveError> {
        let samples = validate_curves(curves)?;
        let options = &options.placed(curves);
        let patches = (curves.len() - 1) / 3;
        options.validate_chain(patches, samples)?;
        let bases = UBasis::chain(options, patches)?;
        for basis in &bases {
            basis.bound_overshoot((0..=OVERSHOOT_STEPS).map(|i| i as f64 / OVERSHOOT_STEPS as f64))?;
        }
        let fit = SeriesPlan::new(samples, options.modes).fit(curves);
        let series = (0..curves.len()).map(|c| fit.series(c)).collect();
        let tangents = match TangentPlan::of(options, &bases) {
            None => Vec::new(),
            Some(plan) => {
                let mut tangents = CurveFit::default();
                plan.fit_into(&fit, &mut tangents);
                (0..plan.count()).map(|q| tangents.series(q)).collect()
            }
        };
        Ok(Self { options: options.clone(), samples, bases, series, tangents })
    }

    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// Number of patches, P.
    pub fn patch_count(&self) -> usize {
        (self.series.len() - 1) / 3
    }

    /// Samples per curve, S.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// At sixth order, the tangent on curve 3q (q = 0..P) as a series with
    /// its residual: `X_t` in the chain's parameter, which patch p takes
    /// as `X_u = L_p X_t` (at [`Knots::Shared`](crate::pde::Knots), `L_p = 1`);
    /// `None` at fourth order or past the chain.
    pub fn tangent(&self, q: usize) -> Option<&CurveSeries> {
        self.tangents.get(q)
    }

    /// `X(u, v)` of patch `patch` (from 0) with its exact partial derivatives,
    /// at the patch's own u (its curves at its knots; a mesh's chart is
    /// [`SolverOptions::local_u`]).
    ///
    /// Writing each u-function in the cardinal basis of its group (see
    /// [`basis`](crate::pde::basis)), eq. 2 becomes
    /// `X(u, v) = Σ_l [ψ_{0,l}(u) a_{0,l} + Σ_n ψ_{n,l}(u) (a_{n,l} cos nv + b_{n,l} sin nv) + ψ_{w,l}(u) d_l(v)]`
    /// over the patch's conditions l: its four curves, and at sixth order
    /// the tangents on its first and last curve. `a_{n,l}, b_{n,l}` are the
    /// condition's Fourier coefficients and `d_l(v)` its residual, carried
    /// between samples by the periodic Catmull–Rom spline. `X_u` and `X_v`
    /// differentiate this term by term.
    ///
    /// # Panics
    /// If `patch >= self.patch_count()`.
    pub fn eval(&self, patch: usize, u: f64, v: f64) -> SurfacePoint {
        assert!(patch < self.patch_count(), "patch {patch} of {}", self.patch_count());
        let stencil = Stencil::at(v, self.samples);
        let mut point = SurfacePoint { position: DVec3::ZERO, du: DVec3::ZERO, dv: DVec3::ZERO };
        let basis = &self.bases[patch];
        for g in 0..basis.group_count() {
            let (psi, dpsi) = basis.eval(g, u);
            for l in 0..self.options.order.conditions() {
                let (h, hv) = self.v_term(self.condition(patch, l), g, v, &stencil);
                point.position += h * psi[l];
                point.du += h * dpsi[l];
                point.dv += hv * psi[l];
            }
        }
        point
    }

    /// The series of condition l of patch p: curve `3p + l` for l < 4, then
    /// the tangents on curves 3p and 3p + 3.
    fn condition(&self, patch: usize, l: usize) -> &CurveSeries {
        if l < CURVES_PER_PATCH {
            &self.series[3 * patch + l]
        } else {
            &self.tangents[patch + l - CURVES_PER_PATCH]
        }
    }

    /// The v-part of group g of a series at v, and its v-derivative.
    fn v_term(&self, s: &CurveSeries, g: usize, v: f64, stencil: &Stencil) -> (DVec3, DVec3) {
        let modes = self.options.modes;
        if g == 0 {
            (s.mean, DVec3::ZERO)
        } else if g <= modes {
            let n = g as f64;
            let (sin, cos) = (n * v).sin_cos();
            let (a, b) = (s.cos[g - 1], s.sin[g - 1]);
            (a * cos + b * sin, (b * cos - a * sin) * n)
        } else {
            stencil.apply(&s.residual)
        }
    }

    /// The paper's coefficients of patch `patch`: the solutions of its 4×4
    /// systems (6×6 at sixth order) for `A_0` (eq. 3), `A_n`, `B_n`
    /// (eqs. 4–5) and, at every sample, `r_k` (eq. 6), with the exponential
    /// ones in the scaled form of
    /// [`Group::coefficients`](crate::pde::basis::Group::coefficients).
    ///
    /// # Panics
    /// If `patch >= self.patch_count()`.
    pub fn coefficients(&self, patch: usize) -> PatchCoefficients {
        assert!(patch < self.patch_count(), "patch {patch} of {}", self.patch_count());
        let conditions = self.options.order.conditions();
        // The tangent conditions are X_u = L T: the chain's tangents times
        // the patch's length.
        let length = self.bases[patch].length();
        let values = |f: &dyn Fn(&CurveSeries) -> DVec3| -> Vec<DVec3> {
            let scale = |l: usize| if l < CURVES_PER_PATCH { 1.0 } else { length };
            (0..conditions).map(|l| f(self.condition(patch, l)) * scale(l)).collect()
        };
        let groups = self.bases[patch].groups();
        let modes = self.options.modes;
        let a0 = groups[0].coefficients(&values(&|s| s.mean));
        let a = (1..=modes).map(|n| groups[n].coefficients(&values(&|s| s.cos[n - 1]))).collect();
        let b = (1..=modes).map(|n| groups[n].coefficients(&values(&|s| s.sin[n - 1]))).collect();
        let r = (0..self.samples).map(|m| groups[modes + 1].coefficients(&values(&|s| s.residual[m]))).collect();
        let rates = groups[1..]
            .iter()
            .map(|g| match g.kind() {
                GroupKind::Exponential { rate } => rate,
                GroupKind::Polynomial => unreachable!("only group 0 is polynomial"),
            })
            .collect();
        PatchCoefficients { a0, a, b, r, rates }
    }

    /// The parameter of sample m: `v_m = 2π (m + ½) / S`.
    pub fn sample_parameter(&self, m: usize) -> f64 {
        sample_parameter(m, self.samples)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::test_curves::{every_configuration, every_order, smooth_chain, CurveShape};
    use crate::pde::{Knots, Order, Tangents};

    #[test]
    fn with_c2_tangents_the_second_u_derivative_agrees_across_every_join() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let h = 1e-5;
        // X_uu from one-sided differences of X_u at the join.
        let gap = |s: &Surface, p: usize, v: f64| {
            let below = (s.eval(p, 1.0, v).du - s.eval(p, 1.0 - h, v).du) / h;
            let above = (s.eval(p + 1, h, v).du - s.eval(p + 1, 0.0, v).du) / h;
            (below - above).length() / (1.0 + above.length())
        };
        for tangents in [Tangents::C2, Tangents::Central] {
            let shared = SolverOptions::default().with_knots(Knots::Shared);
            let s = Surface::new(&curves, &shared.with_tangents(tangents)).unwrap();
            let worst = (0..8)
                .flat_map(|p| (0..=40).map(move |k| (p, std::f64::consts::TAU * k as f64 / 40.0)))
                .map(|(p, v)| gap(&s, p, v))
                .fold(0.0f64, f64::max);
            match tangents {
                Tangents::C2 => assert!(worst < 1e-3, "C2: X_uu differs by {worst} (relative)"),
                _ => assert!(worst > 1e-2, "the central scheme is not C2 ({worst}), so the test can tell them apart"),
            }
        }
    }

    #[test]
    fn meets_every_sample_of_every_curve() {
        for (curves, options) in every_configuration(28) {
            let s = Surface::new(&curves, &options).unwrap();
            for (c, curve) in curves.iter().enumerate() {
                let (patch, l) = if c == 27 { (8, 3) } else { (c / 3, c % 3) };
                let u = options.patch_knots(patch)[l];
                for (m, &p) in curve.samples().iter().enumerate() {
                    let got = s.eval(patch, u, s.sample_parameter(m)).position;
                    assert!((got - p).length() < 1e-12, "{options:?} curve {} sample {m}: {got} vs {p}", c + 1);
                }
            }
        }
    }

    #[test]
    fn the_papers_formula_with_the_solved_coefficients_gives_the_same_surface() {
        // Evaluate eq. 2 literally (at sixth order its six-term form), with
        // the coefficients from `coefficients`, and compare with the
        // cardinal-basis evaluation.
        let curves = smooth_chain(7, 46, CurveShape::Wavy);
        for order in [Order::Fourth, Order::Sixth] {
            let options = SolverOptions::paper().with_order(order).with_modes(4).with_a(1.3);
            let s = Surface::new(&curves, &options).unwrap();
            for patch in 0..2 {
                let k = s.coefficients(patch);
                assert_eq!(k.a0.len(), order.conditions());
                for (u, m) in [(0.1, 3), (0.5, 20), (0.9, 40)] {
                    let v = s.sample_parameter(m);
                    let a0 = k.a0.iter().rev().fold(DVec3::ZERO, |sum, c| sum * u + *c);
                    let exp_term = |c: &[DVec3], rate: f64| {
                        // Scaled form: (c1 + c3 u + c5 u²) e^{λ(u−1)} + (c2 + c4 u + c6 u²) e^{−λu}.
                        let (mut p, mut q) = (c[0] + c[2] * u, c[1] + c[3] * u);
                        if c.len() == 6 {
                            (p, q) = (p + c[4] * u * u, q + c[5] * u * u);
                        }
                        p * (rate * (u - 1.0)).exp() + q * (-rate * u).exp()
                    };
                    let mut x = a0;
                    for n in 1..=4 {
                        let nv = n as f64 * v;
                        x += exp_term(&k.a[n - 1], k.rates[n - 1]) * nv.cos()
                            + exp_term(&k.b[n - 1], k.rates[n - 1]) * nv.sin();
                    }
                    x += exp_term(&k.r[m], k.rates[4]);
                    let got = s.eval(patch, u, v).position;
                    assert!((x - got).length() < 1e-10, "{order:?} patch {patch} u {u} m {m}: {x} vs {got}");
                }
            }
            let rates = s.coefficients(0).rates;
            let want = [1.3, 2.6, 3.9, 5.2, 6.5];
            assert!(rates.iter().zip(want).all(|(r, want)| (r - want).abs() < 1e-12), "{rates:?}");
        }
    }

    #[test]
    fn partial_derivatives_match_finite_differences() {
        for (curves, options) in every_configuration(28) {
            let s = Surface::new(&curves, &options).unwrap();
            let h = 1e-6;
            for patch in [0, 4, 8] {
                for (u, v) in [(0.05, 0.3), (0.5, 1.57), (0.77, 2.9), (0.33, 4.4)] {
                    let p = s.eval(patch, u, v);
                    let fu = (s.eval(patch, u + h, v).position - s.eval(patch, u - h, v).position) / (2.0 * h);
                    let fv = (s.eval(patch, u, v + h).position - s.eval(patch, u, v - h).position) / (2.0 * h);
                    let scale = 1.0 + p.du.length() + p.dv.length();
                    assert!((fu - p.du).length() < 1e-6 * scale, "X_u at p{patch} ({u},{v}): {fu} vs {}", p.du);
                    assert!((fv - p.dv).length() < 1e-6 * scale, "X_v at p{patch} ({u},{v}): {fv} vs {}", p.dv);
                }
            }
        }
    }

    #[test]
    fn neighbouring_patches_agree_on_their_shared_curve() {
        for (curves, options) in every_configuration(28) {
            let s = Surface::new(&curves, &options).unwrap();
            for p in 0..8 {
                for k in 0..=60 {
                    let v = std::f64::consts::TAU * k as f64 / 60.0;
                    let (a, b) = (s.eval(p, 1.0, v), s.eval(p + 1, 0.0, v));
                    assert!((a.position - b.position).length() < 1e-12, "join {p}/{} at v {v}", p + 1);
                    assert!((a.dv - b.dv).length() < 1e-10, "X_v along the shared curve at join {p}");
                }
            }
        }
    }

    #[test]
    fn at_sixth_order_the_joins_are_tangent_continuous_and_the_tangent_is_the_schemes() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        // (Central: one set of weights for every group; C2's per group are tangent.rs's.)
        let (paper, sixth) =
            (SolverOptions::paper(), SolverOptions::paper().with_order(Order::Sixth).with_tangents(Tangents::Central));
        let (four, six) = (Surface::new(&curves, &paper).unwrap(), Surface::new(&curves, &sixth).unwrap());
        let bases = UBasis::chain(&sixth, 9).unwrap();
        let plan = TangentPlan::new(sixth.tangents, &bases);
        let mut worst_four = 0.0f64;
        for p in 0..8 {
            for k in 0..=60 {
                let v = std::f64::consts::TAU * k as f64 / 60.0;
                let (a, b) = (six.eval(p, 1.0, v), six.eval(p + 1, 0.0, v));
                assert!((a.du - b.du).length() < 1e-12, "X_u at join {p}/{} at v {v}: {} vs {}", p + 1, a.du, b.du);
                worst_four = worst_four.max((four.eval(p, 1.0, v).du - four.eval(p + 1, 0.0, v).du).length());
                // And it is the scheme's combination of the curves' own series, at v.
                let series = |c: usize| {
                    let s = &four.series[c];
                    s.eval(v).0 + Stencil::at(v, 46).apply(&s.residual).0
                };
                let want = plan.weights(0, p + 1).iter().fold(DVec3::ZERO, |sum, &(c, w)| sum + series(c) * w);
                assert!((a.du - want).length() < 1e-10, "tangent {} at v {v}: {} vs {want}", p + 1, a.du);
            }
        }
        assert!(worst_four > 0.1, "the fourth order is not C1 ({worst_four}), so the test can tell them apart");
        assert!(four.tangent(0).is_none() && six.tangent(9).is_some() && six.tangent(10).is_none());
    }

    #[test]
    fn identical_circles_give_a_cylinder() {
        // Circles of radius 2 at heights spaced evenly in u: the residual is
        // zero (a circle is mode 1 exactly), so every ring of the surface is an
        // exact circle about the axis. Its radius is eq. 4's interpolant of the
        // constant 2, which the exponential basis reproduces only to its
        // interpolation error, about 2 · 5e-4 at a = 1. At sixth order the
        // tangents of the heights are exact (1 per unit of u) and those of
        // the radius zero.
        let radius = 2.0;
        let curves: Vec<BoundaryCurve> = (0..10)
            .map(|k| {
                let y = k as f64;
                BoundaryCurve::new(
                    (0..46)
                        .map(|m| {
                            let v = sample_parameter(m, 46);
                            DVec3::new(radius * v.cos(), y, radius * v.sin())
                        })
                        .collect(),
                )
            })
            .collect();
        for options in every_order() {
            let s = Surface::new(&curves, &options).unwrap();
            for p in 0..3 {
                for u in [0.0, 0.1, 0.25, 0.5, 0.9] {
                    let ring: Vec<DVec3> = (0..24).map(|k| s.eval(p, u, k as f64 * 0.26).position).collect();
                    let r0 = ring[0].x.hypot(ring[0].z);
                    for q in &ring {
                        let r = q.x.hypot(q.z);
                        assert!((r - r0).abs() < 1e-12, "ring p{p} u {u} is not round: {r} vs {r0}");
                        assert!((q.y - (3 * p) as f64 - 3.0 * u).abs() < 1e-12, "height is linear in u");
                    }
                    assert!((r0 - radius).abs() < 2e-3 * radius, "{options:?}: radius {r0} at p{p} u {u}");
                }
            }
        }
    }

    #[test]
    fn translating_the_curves_translates_the_surface() {
        let curves = smooth_chain(10, 46, CurveShape::Wavy);
        let offset = DVec3::new(3.0, -7.5, 0.25);
        let moved: Vec<_> = curves.iter().map(|c| c.translated(offset)).collect();
        let chord = SolverOptions::default().with_knots(Knots::chord(&smooth_chain(10, 46, CurveShape::Uneven)));
        for options in every_order().into_iter().chain([chord]) {
            let (a, b) = (Surface::new(&curves, &options).unwrap(), Surface::new(&moved, &options).unwrap());
            for (p, u, v) in [(0, 0.2, 0.4), (1, 0.6, 2.0), (2, 0.95, 5.0)] {
                let (pa, pb) = (a.eval(p, u, v), b.eval(p, u, v));
                assert!((pb.position - pa.position - offset).length() < 1e-12);
                assert!((pb.du - pa.du).length() < 1e-11 && (pb.dv - pa.dv).length() < 1e-11);
            }
        }
    }

    /// Circles of radius 2 at the heights `ys`.
    fn rings(ys: &[f64]) -> Vec<BoundaryCurve> {
        let ring =
            |y: f64| (0..46).map(|m| sample_parameter(m, 46)).map(move |v| DVec3::new(2.0 * v.cos(), y, 2.0 * v.sin()));
        ys.iter().map(|&y| BoundaryCurve::new(ring(y).collect())).collect()
    }

    #[test]
    fn chord_knots_are_the_curves_cumulative_gaps() {
        // Gaps 1, 2, 3 | 1, 0.5, 2: patches 6 and 3.5 long, 4.75 on average.
        let Knots::PerPatch { knots, lengths } = Knots::chord(&rings(&[0.0, 1.0, 3.0, 6.0, 7.0, 7.5, 9.5])) else {
            panic!("chord knots are per patch");
        };
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-12);
        assert!(close(&knots[0], &[0.0, 1.0 / 6.0, 0.5, 1.0]) && close(&knots[1], &[0.0, 1.0 / 3.5, 1.5 / 3.5, 1.0]));
        assert!(close(&lengths, &[6.0 / 4.75, 3.5 / 4.75]), "{lengths:?}");
        // Curves that touch still get distinct knots.
        let Knots::PerPatch { knots, .. } = Knots::chord(&rings(&[0.0, 1.0, 1.0, 2.0])) else { unreachable!() };
        assert!(knots[0][1] < knots[0][2], "{knots:?}");
        // A ring of rings evenly apart: the height is the chain's parameter
        // times the patches' mean length, so linear in each patch's u.
        let ys = [0.0, 1.0, 3.0, 6.0, 7.0, 7.5, 9.5];
        let options = SolverOptions::default().with_knots(Knots::chord(&rings(&ys)));
        let s = Surface::new(&rings(&ys), &options).unwrap();
        for (p, u, want) in [(0, 0.25, 1.5), (1, 0.5, 7.75), (1, 0.9, 9.15)] {
            let y = s.eval(p, u, 1.0).position.y;
            assert!((y - want).abs() < 1e-9, "p{p} u {u}: height {y}, not {want}");
        }
    }

    #[test]
    fn with_knots_of_their_own_the_patches_join_with_one_normal() {
        let curves = smooth_chain(28, 46, CurveShape::Uneven);
        let options = SolverOptions::default().with_knots(Knots::chord(&curves));
        let Knots::PerPatch { knots, lengths } = &options.knots else { unreachable!() };
        // Not the thirds: the test means something.
        let off = knots.iter().flat_map(|k| [(k[1] - 1.0 / 3.0).abs(), (k[2] - 2.0 / 3.0).abs()]).fold(0.0, f64::max);
        assert!(off > 0.1 && lengths.iter().any(|l| (l - 1.0).abs() > 0.1), "{knots:?} {lengths:?}");
        let h = 1e-5;
        for tangents in [Tangents::C2, Tangents::Central, Tangents::Spline] {
            let s = Surface::new(&curves, &options.clone().with_tangents(tangents)).unwrap();
            let (mut worst_angle, mut worst_xtt) = (0.0f64, 0.0f64);
            for p in 0..8 {
                for k in 0..=60 {
                    let v = std::f64::consts::TAU * k as f64 / 60.0;
                    let (a, b) = (s.eval(p, 1.0, v), s.eval(p + 1, 0.0, v));
                    assert!((a.position - b.position).length() < 1e-12, "join {p}/{} at v {v}", p + 1);
                    // X_u = L X_t on both sides: parallel, in the ratio of the lengths.
                    let (ta, tb) = (a.du / lengths[p], b.du / lengths[p + 1]);
                    assert!(
                        (ta - tb).length() < 1e-12 * (1.0 + ta.length()),
                        "{tangents:?} X_t at join {p}: {ta} vs {tb}"
                    );
                    // (atan2 of the cross and dot products: acos of the dot
                    // product cannot resolve angles below about 2e-8.)
                    let (na, nb) = (a.normal(), b.normal());
                    worst_angle = worst_angle.max(na.cross(nb).length().atan2(na.dot(nb)));
                    // X_tt = X_uu / L² from one-sided differences.
                    let below = (s.eval(p, 1.0, v).du - s.eval(p, 1.0 - h, v).du) / h / (lengths[p] * lengths[p]);
                    let above =
                        (s.eval(p + 1, h, v).du - s.eval(p + 1, 0.0, v).du) / h / (lengths[p + 1] * lengths[p + 1]);
                    worst_xtt = worst_xtt.max((below - above).length() / (1.0 + above.length()));
                }
            }
            assert!(worst_angle < 1e-9, "{tangents:?}: the normals at the joins differ by {worst_angle} rad");
            match tangents {
                Tangents::C2 => assert!(worst_xtt < 1e-3, "C2: X_tt differs by {worst_xtt}"),
                _ => assert!(worst_xtt > 1e-2, "{tangents:?}: X_tt agrees ({worst_xtt}): the test cannot tell"),
            }
        }
    }
}
