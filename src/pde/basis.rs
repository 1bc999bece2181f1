//! The u-direction functions of eqs. 3–6, in cardinal form, for eq. 1 as
//! printed (fourth order) and for its sixth-order form.
//!
//! Each term of eq. 2 is a function of u from a space of dimension four
//! (eq. 1 as printed) or six (its sixth-order form,
//! `(∂²/∂u² + a² ∂²/∂v²)³ X = 0`, conventions §3 "Smooth joins"):
//!
//! | group | fourth order (eqs. 3–6) | sixth order |
//! |---|---|---|
//! | mode 0 | cubics | quintics |
//! | mode n, rate `λ = a n` | `(c1 + c3 u) e^{λu} + (c2 + c4 u) e^{−λu}` | `(c1 + c3 u + c5 u²) e^{λu} + (c2 + c4 u + c6 u²) e^{−λu}` |
//! | remainder, rate `λ = w = a (N + 1)` | as mode n | as mode n |
//!
//! The coefficients of a term are fixed by its conditions: its values at
//! the four u-knots, and at sixth order also its u-derivatives at u = 0 and
//! u = 1. That is a 4×4 or 6×6 system whose matrix depends only on λ, the
//! order and the knots, not on the curves. So we factor it once and fold
//! its inverse into the basis: the *cardinal* functions `ψ_l(u)`, one per
//! condition, each 1 for its own condition and 0 for the others, give the
//! term as `Σ_l ψ_l(u) f_l` directly from the condition values `f_l`
//! (l = 0..3 the values at the knots; l = 4, 5 the derivatives at 0 and 1).
//! [`Group::coefficients`] recovers the paper's coefficients when wanted.

use glam::{DMat4, DVec4};

use crate::pde::{Knots, Order, SolveError, SolverOptions};

/// The most conditions (so cardinal functions) a group has: six, at sixth order.
pub const MAX_CONDITIONS: usize = 6;

/// Values of the cardinal functions (or their derivatives) at one u; the
/// first [`Order::conditions`] entries are used, the rest are zero.
pub type Cardinal = [f64; MAX_CONDITIONS];

/// The kind of a group of u-functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroupKind {
    /// `A_0(u)`: a cubic `a00 + a01 u + a02 u² + a03 u³` (eq. 3), or at
    /// sixth order a quintic.
    Polynomial,
    /// `(c1 + c3 u) e^{λu} + (c2 + c4 u) e^{−λu}` (eqs. 4–6), at sixth
    /// order with `c5 u² e^{λu} + c6 u² e^{−λu}` added; decay rate λ.
    Exponential { rate: f64 },
}

/// The cardinal functions of one group on the knots, with the inverse of
/// their system.
#[derive(Clone, Debug)]
pub struct Group {
    kind: GroupKind,
    order: Order,
    knots: [f64; 4],
    /// `inverse[l]` holds the coefficients of `ψ_l` in the raw basis, so
    /// that `ψ_l(u) = Σ_c raw_c(u) inverse[l][c]`.
    inverse: [Cardinal; MAX_CONDITIONS],
}

impl Group {
    /// Plans a group on `knots` (validated by the caller: distinct, in
    /// order, from 0 to 1).
    ///
    /// The system matrix (row k: the raw basis at knot `u_k`, and at sixth
    /// order two more rows, its u-derivative at 0 and at 1) is
    /// row-equilibrated before it is inverted: for large λ its rows differ
    /// in scale by `e^{λ/3}`, but the scaled rows tend to a regular matrix,
    /// so this stays well conditioned.
    pub fn new(kind: GroupKind, order: Order, knots: [f64; 4]) -> Result<Self, SolveError> {
        let inverse = match order {
            Order::Fourth => inverse4(kind, knots),
            Order::Sixth => inverse6(kind, knots),
        };
        inverse.map(|inverse| Self { kind, order, knots, inverse }).ok_or(SolveError::BasisOverflow {
            rate: match kind {
                GroupKind::Exponential { rate } => rate,
                GroupKind::Polynomial => 0.0,
            },
        })
    }

    pub fn kind(&self) -> GroupKind {
        self.kind
    }

    pub fn order(&self) -> Order {
        self.order
    }

    /// The cardinal functions and their u-derivatives at u: `(ψ(u), ψ'(u))`.
    ///
    /// At a knot the values are exactly the conditions (`δ_lk`), whatever
    /// rounding the inverse carries, so that the surface meets its curves
    /// to the last bit there; at sixth order the derivatives at u = 0 and
    /// u = 1 are exactly theirs too, so that two patches that share a curve
    /// have the same `X_u` on it to the last bit.
    pub fn eval(&self, u: f64) -> (Cardinal, Cardinal) {
        let (r, dr) = raw(self.kind, self.order, u);
        let (mut value, mut deriv) = ([0.0; MAX_CONDITIONS], [0.0; MAX_CONDITIONS]);
        let n = self.order.conditions();
        for l in 0..n {
            value[l] = dot(&r[..n], &self.inverse[l][..n]);
            deriv[l] = dot(&dr[..n], &self.inverse[l][..n]);
        }
        if let Some(k) = self.knots.iter().position(|&x| x == u) {
            value = [0.0; MAX_CONDITIONS];
            value[k] = 1.0;
            if self.order == Order::Sixth && (k == 0 || k == 3) {
                deriv = [0.0; MAX_CONDITIONS];
                deriv[if k == 0 { 4 } else { 5 }] = 1.0;
            }
        }
        (value, deriv)
    }

    /// The cardinal functions' second u-derivatives at u, `ψ''(u)`: what
    /// [`Tangents::C2`](crate::pde::Tangents::C2) matches across a join.
    pub fn second_derivative(&self, u: f64) -> Cardinal {
        let r = raw_second(self.kind, self.order, u);
        let n = self.order.conditions();
        std::array::from_fn(|l| if l < n { dot(&r[..n], &self.inverse[l][..n]) } else { 0.0 })
    }

    /// The coefficients, in the raw basis, of the term with condition
    /// values `f` (four or six, as the order has): the solution `c = M⁻¹ f`
    /// of the paper's 4×4 system, or of the sixth order's 6×6.
    ///
    /// For [`GroupKind::Polynomial`] these are `a00..a03` of eq. 3 (at
    /// sixth order `a00..a05`). For [`GroupKind::Exponential`] they are the
    /// *scaled* coefficients `(c1, c2, c3, c4)` of
    /// `(c1 + c3 u) e^{λ(u−1)} + (c2 + c4 u) e^{−λu}` (at sixth order with
    /// `c5 u² e^{λ(u−1)} + c6 u² e^{−λu}`): the paper's `a_n1 = c1 e^{−λ}`,
    /// `a_n3 = c3 e^{−λ}`, `a_n2 = c2`, `a_n4 = c4` (eqs. 4–6). The scaled
    /// form keeps every exponential at most 1 on [0, 1], so no value
    /// overflows where the unscaled `e^{λu}` would.
    ///
    /// # Panics
    /// If `f` does not hold one value per condition.
    pub fn coefficients<T>(&self, f: &[T]) -> Vec<T>
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        let n = self.order.conditions();
        assert_eq!(f.len(), n, "one value per condition");
        (0..n).map(|c| (1..n).fold(f[0] * self.inverse[0][c], |sum, l| sum + f[l] * self.inverse[l][c])).collect()
    }
}

/// `Σ a_k b_k`, summed in order from the first (as glam's `DVec4::dot`).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).skip(1).fold(a[0] * b[0], |s, (x, y)| s + x * y)
}

/// The fourth order's inverse, through glam's 4×4 inverse: the system of
/// the four knot values.
fn inverse4(kind: GroupKind, knots: [f64; 4]) -> Option<[Cardinal; MAX_CONDITIONS]> {
    let rows: [DVec4; 4] = knots.map(|u| DVec4::from_slice(&raw(kind, Order::Fourth, u).0[..4]));
    let scale: [f64; 4] = rows.map(|r| 1.0 / r.abs().max_element());
    let scaled =
        DMat4::from_cols(rows[0] * scale[0], rows[1] * scale[1], rows[2] * scale[2], rows[3] * scale[3]).transpose();
    let inv = scaled.inverse();
    // (D M)^{-1} D: scale column l of the inverse by D_l.
    let inverse =
        DMat4::from_cols(inv.col(0) * scale[0], inv.col(1) * scale[1], inv.col(2) * scale[2], inv.col(3) * scale[3]);
    if !inverse.is_finite() || scaled.determinant().abs() < 1e-300 {
        return None;
    }
    let mut out = [[0.0; MAX_CONDITIONS]; MAX_CONDITIONS];
    for (l, row) in out.iter_mut().enumerate().take(4) {
        row[..4].copy_from_slice(&inverse.col(l).to_array());
    }
    Some(out)
}

/// The sixth order's inverse: the system of the four knot values and the
/// u-derivatives at 0 and 1, row-equilibrated and solved by Gauss–Jordan
/// elimination with partial pivoting.
fn inverse6(kind: GroupKind, knots: [f64; 4]) -> Option<[Cardinal; MAX_CONDITIONS]> {
    const N: usize = MAX_CONDITIONS;
    let mut m = [[0.0; N]; N];
    for (k, &u) in knots.iter().enumerate() {
        m[k] = raw(kind, Order::Sixth, u).0;
    }
    m[4] = raw(kind, Order::Sixth, 0.0).1;
    m[5] = raw(kind, Order::Sixth, 1.0).1;
    let scale: [f64; N] = m.map(|row| 1.0 / row.iter().fold(0.0, |a: f64, x| a.max(x.abs())));
    for (row, s) in m.iter_mut().zip(scale) {
        row.iter_mut().for_each(|x| *x *= s);
    }
    // [S | I] → [I | S⁻¹], with S = D M.
    let mut inv = [[0.0; N]; N];
    for (k, row) in inv.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    for col in 0..N {
        let pivot = (col..N).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        // Also refuses a NaN pivot.
        if m[pivot][col].abs().partial_cmp(&1e-300) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        m.swap(col, pivot);
        inv.swap(col, pivot);
        let p = 1.0 / m[col][col];
        m[col].iter_mut().for_each(|x| *x *= p);
        inv[col].iter_mut().for_each(|x| *x *= p);
        for r in (0..N).filter(|&r| r != col) {
            let f = m[r][col];
            if f != 0.0 {
                for c in 0..N {
                    m[r][c] -= f * m[col][c];
                    inv[r][c] -= f * inv[col][c];
                }
            }
        }
    }
    // M⁻¹ = S⁻¹ D: ψ_l's coefficients are column l of S⁻¹ times D_l.
    let mut out = [[0.0; N]; N];
    for (l, psi) in out.iter_mut().enumerate() {
        for c in 0..N {
            psi[c] = inv[c][l] * scale[l];
        }
    }
    out.iter().flatten().all(|x| x.is_finite()).then_some(out)
}

/// The raw basis of a group and its u-derivative at u (the first
/// [`Order::conditions`] entries; the rest zero).
///
/// Polynomial: `(1, u, u², u³)`, at sixth order with `u⁴, u⁵`. Exponential
/// with rate λ, in scaled form: `(e^{λ(u−1)}, e^{−λu}, u e^{λ(u−1)}, u e^{−λu})`,
/// at sixth order with `u² e^{λ(u−1)}, u² e^{−λu}`, each at most 1 on [0, 1].
pub fn raw(kind: GroupKind, order: Order, u: f64) -> (Cardinal, Cardinal) {
    let sixth = order == Order::Sixth;
    match kind {
        GroupKind::Polynomial => {
            let (u2, u3) = (u * u, u * u * u);
            let mut value = [1.0, u, u2, u3, 0.0, 0.0];
            let mut deriv = [0.0, 1.0, 2.0 * u, 3.0 * u * u, 0.0, 0.0];
            if sixth {
                (value[4], value[5]) = (u3 * u, u3 * u2);
                (deriv[4], deriv[5]) = (4.0 * u3, 5.0 * u3 * u);
            }
            (value, deriv)
        }
        GroupKind::Exponential { rate: l } => {
            let ep = (l * (u - 1.0)).exp();
            let em = (-l * u).exp();
            let mut value = [ep, em, u * ep, u * em, 0.0, 0.0];
            let mut deriv = [l * ep, -l * em, ep * (1.0 + l * u), em * (1.0 - l * u), 0.0, 0.0];
            if sixth {
                (value[4], value[5]) = (u * u * ep, u * u * em);
                (deriv[4], deriv[5]) = (u * ep * (2.0 + l * u), u * em * (2.0 - l * u));
            }
            (value, deriv)
        }
    }
}

/// The raw basis's second u-derivative at u, as [`raw`] lays it out:
/// polynomial `(0, 0, 2, 6u, 12u², 20u³)`; exponential
/// `(λ² e⁺, λ² e⁻, (2λ + λ²u) e⁺, (−2λ + λ²u) e⁻, (2 + 4λu + λ²u²) e⁺, (2 − 4λu + λ²u²) e⁻)`
/// with `e⁺ = e^{λ(u−1)}`, `e⁻ = e^{−λu}`.
fn raw_second(kind: GroupKind, order: Order, u: f64) -> Cardinal {
    let sixth = order == Order::Sixth;
    let mut out = [0.0; MAX_CONDITIONS];
    match kind {
        GroupKind::Polynomial => {
            (out[2], out[3]) = (2.0, 6.0 * u);
            if sixth {
                (out[4], out[5]) = (12.0 * u * u, 20.0 * u * u * u);
            }
        }
        GroupKind::Exponential { rate: l } => {
            let (ep, em) = ((l * (u - 1.0)).exp(), (-l * u).exp());
            (out[0], out[1]) = (l * l * ep, l * l * em);
            (out[2], out[3]) = ((2.0 * l + l * l * u) * ep, (-2.0 * l + l * l * u) * em);
            if sixth {
                out[4] = (2.0 + 4.0 * l * u + l * l * u * u) * ep;
                out[5] = (2.0 - 4.0 * l * u + l * l * u * u) * em;
            }
        }
    }
    out
}

/// The groups of one patch, in the order of eq. 2: mode 0 (polynomial),
/// modes 1..N (rate `a n`), then the remainder (rate `w`), on the patch's
/// knots, with its length `L` in the chain's parameter (see
/// [`Knots`](crate::pde::Knots)): at sixth order the patch's tangent
/// conditions are `X_u = L T` for the chain's tangents T, so its cardinal
/// functions of the tangents, ψ_4 and ψ_5, are taken times L
/// ([`UBasis::eval`]).
#[derive(Clone, Debug)]
pub struct UBasis {
    order: Order,
    a: f64,
    knots: [f64; 4],
    length: f64,
    groups: Vec<Group>,
}

/// The most the cardinal functions of one group may sum to in magnitude at
/// a point of u, `Σ_l |ψ_l(u)|` (the basis's Lebesgue function): how many
/// times its conditions' size (curves and tangents) the surface may reach
/// there. Each group's functions are exact (eqs. 3–6 in the cardinal form),
/// but at large rates `a n` they overshoot by about `e^{a n / 3} / (a n)`
/// between knots a third of u apart: at order 4, N = 3, a = 6 james's mesh
/// reached 17 times the size of its curves, at a = 15 a million times, and
/// at larger rates its normals overflowed f32 (zeros, then NaN). Within this
/// bound every surface of samples within [`MAX_SAMPLE`](crate::pde::MAX_SAMPLE)
/// of the origin is finite (tested on the faces scaled out to it).
pub const MAX_OVERSHOOT: f64 = 100.0;
const _: () = assert!(MAX_OVERSHOOT == 100.0, "SolveError::Overshoot's message names the bound");

impl UBasis {
    /// Plans the basis for validated options.
    pub fn new(order: Order, modes: usize, a: f64, knots: [f64; 4]) -> Result<Self, SolveError> {
        let rates = (1..=modes + 1).map(|n| a * n as f64);
        let groups = std::iter::once(Group::new(GroupKind::Polynomial, order, knots))
            .chain(rates.map(|rate| Group::new(GroupKind::Exponential { rate }, order, knots)))
            .collect::<Result<_, _>>()?;
        Ok(Self { order, a, knots, length: 1.0, groups })
    }

    /// The bases of the `patches` patches of a chain under `options`
    /// (validated for the chain): one per patch, on its knots and with its
    /// length.
    pub fn chain(options: &SolverOptions, patches: usize) -> Result<Vec<Self>, SolveError> {
        let mut bases: Vec<Self> = Vec::with_capacity(patches);
        for p in 0..patches {
            bases.push(match options.knots {
                Knots::Shared if p > 0 => bases[0].clone(),
                Knots::Shared => Self::new(options.order, options.modes, options.a, options.u_knots)?,
                Knots::Centripetal | Knots::Chord => return Err(SolveError::UnplacedKnots),
                Knots::PerPatch { .. } => Self::new(options.order, options.modes, options.a, options.patch_knots(p))?
                    .with_length(options.patch_length(p)),
            });
        }
        Ok(bases)
    }

    /// This basis for a patch `length` long in the chain's parameter.
    pub fn with_length(self, length: f64) -> Self {
        Self { length, ..self }
    }

    /// The knots the patch meets its curves at.
    pub fn knots(&self) -> [f64; 4] {
        self.knots
    }

    /// The patch's length L in the chain's parameter.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Group g's cardinal functions and their u-derivatives at u, as
    /// [`Group::eval`], with ψ_4 and ψ_5 times the patch's length: the
    /// functions by which the patch's curves and the chain's tangents enter.
    pub fn eval(&self, g: usize, u: f64) -> (Cardinal, Cardinal) {
        let (mut value, mut deriv) = self.groups[g].eval(u);
        self.scale_tangents(&mut value);
        self.scale_tangents(&mut deriv);
        (value, deriv)
    }

    /// Group g's second u-derivatives at u, scaled as [`UBasis::eval`]'s.
    pub fn second_derivative(&self, g: usize, u: f64) -> Cardinal {
        let mut value = self.groups[g].second_derivative(u);
        self.scale_tangents(&mut value);
        value
    }

    fn scale_tangents(&self, c: &mut Cardinal) {
        if self.length != 1.0 {
            c[4] *= self.length;
            c[5] *= self.length;
        }
    }

    /// The largest `Σ_l |ψ_{g,l}(u)|` over the groups g and the points `us`
    /// (see [`MAX_OVERSHOOT`]); refused as [`SolveError::Overshoot`] above
    /// that bound. A NaN is left to the caller's finite checks.
    pub fn bound_overshoot(&self, us: impl IntoIterator<Item = f64>) -> Result<f64, SolveError> {
        let conditions = self.order.conditions();
        let mut factor: f64 = 0.0;
        for u in us {
            for g in 0..self.groups.len() {
                factor = factor.max(self.eval(g, u).0[..conditions].iter().map(|p| p.abs()).sum());
            }
        }
        if factor > MAX_OVERSHOOT {
            return Err(SolveError::Overshoot { a: self.a, modes: self.groups.len() - 2, factor });
        }
        Ok(factor)
    }

    pub fn order(&self) -> Order {
        self.order
    }

    /// Number of groups, `N + 2`.
    pub fn group_count(&self) -> usize {
        self.groups.len()
    }

    pub fn group(&self, g: usize) -> &Group {
        &self.groups[g]
    }

    pub fn groups(&self) -> &[Group] {
        &self.groups
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    const KNOTS: [f64; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
    const ORDERS: [Order; 2] = [Order::Fourth, Order::Sixth];

    fn kinds() -> [GroupKind; 3] {
        [GroupKind::Polynomial, GroupKind::Exponential { rate: 1.0 }, GroupKind::Exponential { rate: 40.0 }]
    }

    /// `ψ_l` and `ψ_l'` at u through the raw basis, without the exact-knot shortcut.
    fn through_raw(g: &Group, u: f64, l: usize) -> (f64, f64) {
        let n = g.order.conditions();
        let (r, dr) = raw(g.kind, g.order, u);
        (dot(&r[..n], &g.inverse[l][..n]), dot(&dr[..n], &g.inverse[l][..n]))
    }

    #[test]
    fn cardinal_functions_meet_their_own_condition_and_no_other() {
        for order in ORDERS {
            for kind in kinds() {
                let g = Group::new(kind, order, KNOTS).unwrap();
                let n = order.conditions();
                for l in 0..n {
                    for (k, &u) in KNOTS.iter().enumerate() {
                        let psi = through_raw(&g, u, l).0;
                        let want = if k == l { 1.0 } else { 0.0 };
                        assert!((psi - want).abs() < 1e-9, "{order:?} {kind:?}: ψ_{l}({u}) = {psi}");
                    }
                    if order == Order::Sixth {
                        // A slope sums terms of size λ times the coefficients,
                        // which grow as e^{λ/3}: its rounding grows with λ.
                        let rate = if let GroupKind::Exponential { rate } = kind { rate } else { 0.0 };
                        for (k, u) in [(4, 0.0), (5, 1.0)] {
                            let dpsi = through_raw(&g, u, l).1;
                            let want = if k == l { 1.0 } else { 0.0 };
                            assert!((dpsi - want).abs() < 1e-9 * (1.0 + rate), "{kind:?}: ψ_{l}'({u}) = {dpsi}");
                        }
                    }
                }
                let (value, deriv) = g.eval(0.4);
                assert!(value[n..].iter().chain(&deriv[n..]).all(|&x| x == 0.0), "unused entries are zero");
            }
        }
    }

    #[test]
    fn the_shortcut_at_the_knots_is_exact() {
        let g = Group::new(GroupKind::Exponential { rate: 2.0 }, Order::Sixth, KNOTS).unwrap();
        assert_eq!(g.eval(0.0), ([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]));
        assert_eq!(g.eval(1.0), ([0.0, 0.0, 0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
        let (value, _) = g.eval(KNOTS[2]);
        assert_eq!(value, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for order in ORDERS {
            for kind in [GroupKind::Polynomial, GroupKind::Exponential { rate: 2.5 }] {
                let g = Group::new(kind, order, KNOTS).unwrap();
                for u in [0.1, 0.45, 0.8] {
                    let h = 1e-6;
                    let (p, _) = g.eval(u + h);
                    let (m, _) = g.eval(u - h);
                    let (_, d) = g.eval(u);
                    for l in 0..order.conditions() {
                        let fd = (p[l] - m[l]) / (2.0 * h);
                        assert!((fd - d[l]).abs() < 1e-6, "{order:?} {kind:?} ψ'_{l}({u}): {fd} vs {}", d[l]);
                    }
                }
                // Second derivatives, also at the ends (one-sided), where C2 tangents use them.
                let h = 1e-5;
                let slope = |x: f64| g.eval(x).1;
                for (u, lo, hi) in [(0.0, 0.0, h), (0.45, 0.45 - h, 0.45 + h), (1.0, 1.0 - h, 1.0)] {
                    let (second, a, b) = (g.second_derivative(u), slope(lo), slope(hi));
                    for l in 0..order.conditions() {
                        let fd = (b[l] - a[l]) / (hi - lo);
                        assert!(
                            (fd - second[l]).abs() < 1e-3 * (1.0 + second[l].abs()),
                            "{order:?} {kind:?} ψ''_{l}({u}): {fd} vs {}",
                            second[l]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_cubic_reproduces_cubics_and_the_lagrange_basis_sums_to_one() {
        let g = Group::new(GroupKind::Polynomial, Order::Fourth, KNOTS).unwrap();
        let f = |u: f64| 2.0 - u + 3.0 * u * u - 0.5 * u * u * u;
        let c = g.coefficients(&KNOTS.map(f));
        for (got, want) in c.iter().zip([2.0, -1.0, 3.0, -0.5]) {
            assert!((got - want).abs() < 1e-12, "{c:?}");
        }
        let (psi, dpsi) = g.eval(0.27);
        assert!((psi.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(dpsi.iter().sum::<f64>().abs() < 1e-13);
    }

    #[test]
    fn a_quintic_reproduces_quintics_from_four_values_and_two_slopes() {
        let g = Group::new(GroupKind::Polynomial, Order::Sixth, KNOTS).unwrap();
        let want = [2.0, -1.0, 3.0, -0.5, 4.0, -2.5];
        let f = |u: f64| want.iter().rev().fold(0.0, |s, c| s * u + c);
        let df = |u: f64| (1..6).rev().fold(0.0, |s, k| s * u + k as f64 * want[k]);
        let conditions = [f(KNOTS[0]), f(KNOTS[1]), f(KNOTS[2]), f(KNOTS[3]), df(0.0), df(1.0)];
        let c = g.coefficients(&conditions);
        for (got, want) in c.iter().zip(want) {
            assert!((got - want).abs() < 1e-11, "{c:?}");
        }
        // A constant is met by the four value functions alone.
        let (psi, dpsi) = g.eval(0.61);
        assert!((psi[..4].iter().sum::<f64>() - 1.0).abs() < 1e-13 && dpsi[..4].iter().sum::<f64>().abs() < 1e-12);
    }

    #[test]
    fn hand_worked_mode_one_systems() {
        // For rate 1 and conditions (1, 0, 0, 0[, 0, 0]), c = M⁻¹ f must
        // satisfy the conditions of eq. 4 (and its sixth-order form)
        // written out by hand.
        let g = Group::new(GroupKind::Exponential { rate: 1.0 }, Order::Fourth, KNOTS).unwrap();
        let c = g.coefficients(&[1.0, 0.0, 0.0, 0.0]);
        let a_n = |u: f64| (c[0] + c[2] * u) * (u - 1.0).exp() + (c[1] + c[3] * u) * (-u).exp();
        for (u, want) in KNOTS.iter().zip([1.0, 0.0, 0.0, 0.0]) {
            assert!((a_n(*u) - want).abs() < 1e-12, "A(u={u}) = {}", a_n(*u));
        }
        let g = Group::new(GroupKind::Exponential { rate: 1.0 }, Order::Sixth, KNOTS).unwrap();
        for f in [[0.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]] {
            let c = g.coefficients(&f);
            let a_n = |u: f64| {
                (c[0] + c[2] * u + c[4] * u * u) * (u - 1.0).exp() + (c[1] + c[3] * u + c[5] * u * u) * (-u).exp()
            };
            // (p e^{u−1})' = (p + p') e^{u−1}; (q e^{−u})' = (q' − q) e^{−u}.
            let da_n = |u: f64| {
                let (p, dp) = (c[0] + c[2] * u + c[4] * u * u, c[2] + 2.0 * c[4] * u);
                let (q, dq) = (c[1] + c[3] * u + c[5] * u * u, c[3] + 2.0 * c[5] * u);
                (p + dp) * (u - 1.0).exp() + (dq - q) * (-u).exp()
            };
            let got = [a_n(KNOTS[0]), a_n(KNOTS[1]), a_n(KNOTS[2]), a_n(KNOTS[3]), da_n(0.0), da_n(1.0)];
            for (k, (g, w)) in got.iter().zip(f).enumerate() {
                assert!((g - w).abs() < 1e-11, "condition {k} of {f:?}: {g}");
            }
        }
    }

    #[test]
    fn small_rates_lose_digits_so_the_default_a_keeps_them() {
        // As λ → 0 the exponentials of a group merge (their span tends to
        // the quintics), so the system's inverse grows and its conditions,
        // met through the raw basis, lose digits: measured at λ = 0.1, 0.25,
        // 0.5, 1 (mode 1 at a = λ): 6e-8, 4e-10, 2e-11, 9e-13. The default
        // a keeps every group of the default options within 1e-10.
        let miss = |rate: f64| {
            let g = Group::new(GroupKind::Exponential { rate }, Order::Sixth, KNOTS).unwrap();
            let mut worst = 0.0f64;
            for l in 0..6 {
                for (k, &u) in KNOTS.iter().enumerate() {
                    let (psi, dpsi) = through_raw(&g, u, l);
                    worst = worst.max((psi - if k == l { 1.0 } else { 0.0 }).abs());
                    let slope_condition = match k {
                        0 => Some(4),
                        3 => Some(5),
                        _ => None,
                    };
                    if let Some(c) = slope_condition {
                        worst = worst.max((dpsi - if c == l { 1.0 } else { 0.0 }).abs());
                    }
                }
            }
            worst
        };
        assert!(miss(0.1) > 1e-8, "the test tells conditioning apart: {:e}", miss(0.1));
        let defaults = crate::pde::SolverOptions::default();
        for n in 1..=defaults.modes + 1 {
            let m = miss(defaults.a * n as f64);
            assert!(m < 1e-10, "mode {n} at the default a = {}: conditions missed by {m:e}", defaults.a);
        }
    }

    #[test]
    fn huge_rates_stay_finite_and_exact_at_the_knots() {
        // e^{a n u} alone overflows f64 at a n > 709; the scaled form does not.
        for order in ORDERS {
            let g = Group::new(GroupKind::Exponential { rate: 900.0 }, order, KNOTS).unwrap();
            for &u in &KNOTS {
                let (v, d) = g.eval(u);
                assert!(v.iter().chain(&d).all(|x| x.is_finite()), "{order:?} u = {u}: {v:?} {d:?}");
            }
            let (v, _) = g.eval(0.5);
            assert!(v.iter().all(|x| x.is_finite()));
        }
    }
}
