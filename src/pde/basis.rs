//! The u-direction functions of eqs. 3–6, in cardinal form.
//!
//! Each term of eq. 2 is a function of u from a four-dimensional space:
//! cubics for mode 0 (eq. 3), `{e^{λu}, e^{−λu}, u e^{λu}, u e^{−λu}}` with
//! `λ = a n` for mode n (eqs. 4–5), and the same with `λ = w = a (N + 1)` for
//! the remainder (eq. 6). The four coefficients of a term are fixed by its
//! values at the four u-knots: a 4×4 system whose matrix depends only on λ and
//! the knots, not on the curves. So we factor it once and fold its inverse into
//! the basis: the *cardinal* functions `ψ_l(u)`, with `ψ_l(u_k) = δ_lk`, give
//! the term as `Σ_l ψ_l(u) f_l` directly from the four knot values `f_l`.
//! [`Group::coefficients`] recovers the paper's coefficients when wanted.

use glam::{DMat4, DVec4};

use crate::pde::SolveError;

/// The kind of a group of four u-functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroupKind {
    /// `A_0(u) = a00 + a01 u + a02 u² + a03 u³` (eq. 3).
    Cubic,
    /// `(c1 + c3 u) e^{λu} + (c2 + c4 u) e^{−λu}` (eqs. 4–6), with decay rate λ.
    Exponential { rate: f64 },
}

/// Four cardinal functions on the knots, with the inverse of their 4×4 system.
#[derive(Clone, Debug)]
pub struct Group {
    kind: GroupKind,
    knots: [f64; 4],
    /// `inverse.col(l)` holds the coefficients of `ψ_l` in the raw basis, so
    /// that `ψ_l(u) = raw(u) · inverse.col(l)`.
    inverse: DMat4,
}

impl Group {
    /// Plans a group on `knots` (validated by the caller: distinct, in order).
    ///
    /// The system matrix `M[k][c] = raw_c(u_k)` is row-equilibrated before it
    /// is inverted: for large λ its rows differ in scale by `e^{λ/3}`, but the
    /// scaled rows tend to a regular matrix, so this stays well conditioned.
    pub fn new(kind: GroupKind, knots: [f64; 4]) -> Result<Self, SolveError> {
        let rows: [DVec4; 4] = knots.map(|u| raw(kind, u).0);
        let scale: [f64; 4] = rows.map(|r| 1.0 / r.abs().max_element());
        let scaled = DMat4::from_cols(rows[0] * scale[0], rows[1] * scale[1], rows[2] * scale[2], rows[3] * scale[3])
            .transpose();
        let inv = scaled.inverse();
        // (D M)^{-1} D: scale column l of the inverse by D_l.
        let inverse = DMat4::from_cols(
            inv.col(0) * scale[0],
            inv.col(1) * scale[1],
            inv.col(2) * scale[2],
            inv.col(3) * scale[3],
        );
        if !inverse.is_finite() || scaled.determinant().abs() < 1e-300 {
            let rate = match kind {
                GroupKind::Exponential { rate } => rate,
                GroupKind::Cubic => 0.0,
            };
            return Err(SolveError::BasisOverflow { rate });
        }
        Ok(Self { kind, knots, inverse })
    }

    pub fn kind(&self) -> GroupKind {
        self.kind
    }

    /// The cardinal functions and their u-derivatives at u: `(ψ(u), ψ'(u))`.
    ///
    /// At a knot the values are exactly `δ_lk`, whatever rounding the inverse
    /// carries, so that the surface meets its curves to the last bit there.
    pub fn eval(&self, u: f64) -> ([f64; 4], [f64; 4]) {
        let (r, dr) = raw(self.kind, u);
        let mut value = [0.0; 4];
        let mut deriv = [0.0; 4];
        for l in 0..4 {
            let c = self.inverse.col(l);
            value[l] = r.dot(c);
            deriv[l] = dr.dot(c);
        }
        if let Some(k) = self.knots.iter().position(|&x| x == u) {
            value = [0.0; 4];
            value[k] = 1.0;
        }
        (value, deriv)
    }

    /// The coefficients, in the raw basis, of the term with knot values `f`:
    /// the solution `c = M⁻¹ f` of the paper's 4×4 system.
    ///
    /// For [`GroupKind::Cubic`] these are `a00..a03` of eq. 3. For
    /// [`GroupKind::Exponential`] they are the *scaled* coefficients
    /// `(c1, c2, c3, c4)` of `(c1 + c3 u) e^{λ(u−1)} + (c2 + c4 u) e^{−λu}`:
    /// the paper's `a_n1 = c1 e^{−λ}`, `a_n3 = c3 e^{−λ}`, `a_n2 = c2`,
    /// `a_n4 = c4` (eqs. 4–6). The scaled form keeps every exponential at most
    /// 1 on [0, 1], so no value overflows where the unscaled `e^{λu}` would.
    pub fn coefficients<T>(&self, f: [T; 4]) -> [T; 4]
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        std::array::from_fn(|c| {
            let row = self.inverse.row(c);
            f[0] * row.x + f[1] * row.y + f[2] * row.z + f[3] * row.w
        })
    }
}

/// The raw basis of a group and its u-derivative at u.
///
/// Cubic: `(1, u, u², u³)`. Exponential with rate λ, in scaled form:
/// `(e^{λ(u−1)}, e^{−λu}, u e^{λ(u−1)}, u e^{−λu})`, each at most 1 on [0, 1].
pub fn raw(kind: GroupKind, u: f64) -> (DVec4, DVec4) {
    match kind {
        GroupKind::Cubic => (DVec4::new(1.0, u, u * u, u * u * u), DVec4::new(0.0, 1.0, 2.0 * u, 3.0 * u * u)),
        GroupKind::Exponential { rate: l } => {
            let ep = (l * (u - 1.0)).exp();
            let em = (-l * u).exp();
            (DVec4::new(ep, em, u * ep, u * em), DVec4::new(l * ep, -l * em, ep * (1.0 + l * u), em * (1.0 - l * u)))
        }
    }
}

/// The groups of one patch, in the order of eq. 2: mode 0 (cubic), modes
/// 1..N (rate `a n`), then the remainder (rate `w`).
#[derive(Clone, Debug)]
pub struct UBasis {
    groups: Vec<Group>,
}

impl UBasis {
    /// Plans the basis for validated options.
    pub fn new(modes: usize, a: f64, knots: [f64; 4]) -> Result<Self, SolveError> {
        let rates = (1..=modes + 1).map(|n| a * n as f64);
        let groups = std::iter::once(Group::new(GroupKind::Cubic, knots))
            .chain(rates.map(|rate| Group::new(GroupKind::Exponential { rate }, knots)))
            .collect::<Result<_, _>>()?;
        Ok(Self { groups })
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

    #[test]
    fn cardinal_functions_are_one_at_their_knot_and_zero_at_the_others() {
        for kind in [GroupKind::Cubic, GroupKind::Exponential { rate: 1.0 }, GroupKind::Exponential { rate: 40.0 }] {
            let g = Group::new(kind, KNOTS).unwrap();
            for (k, &u) in KNOTS.iter().enumerate() {
                // Through the raw basis, without the exact-knot shortcut.
                let (r, _) = raw(kind, u);
                for l in 0..4 {
                    let psi = r.dot(g.inverse.col(l));
                    let want = if k == l { 1.0 } else { 0.0 };
                    assert!((psi - want).abs() < 1e-9, "{kind:?}: ψ_{l}({u}) = {psi}");
                }
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for kind in [GroupKind::Cubic, GroupKind::Exponential { rate: 2.5 }] {
            let g = Group::new(kind, KNOTS).unwrap();
            for u in [0.1, 0.45, 0.8] {
                let h = 1e-6;
                let (p, _) = g.eval(u + h);
                let (m, _) = g.eval(u - h);
                let (_, d) = g.eval(u);
                for l in 0..4 {
                    let fd = (p[l] - m[l]) / (2.0 * h);
                    assert!((fd - d[l]).abs() < 1e-6, "{kind:?} ψ'_{l}({u}): {fd} vs {}", d[l]);
                }
            }
        }
    }

    #[test]
    fn a_cubic_reproduces_cubics_and_the_lagrange_basis_sums_to_one() {
        let g = Group::new(GroupKind::Cubic, KNOTS).unwrap();
        let f = |u: f64| 2.0 - u + 3.0 * u * u - 0.5 * u * u * u;
        let c = g.coefficients(KNOTS.map(f));
        for (got, want) in c.iter().zip([2.0, -1.0, 3.0, -0.5]) {
            assert!((got - want).abs() < 1e-12, "{c:?}");
        }
        let (psi, dpsi) = g.eval(0.27);
        assert!((psi.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(dpsi.iter().sum::<f64>().abs() < 1e-13);
    }

    #[test]
    fn hand_worked_mode_one_system() {
        // For rate 1 and knot values f = (1, 0, 0, 0), c = M⁻¹ f must satisfy
        // the four interpolation conditions of eq. 4 written out by hand.
        let g = Group::new(GroupKind::Exponential { rate: 1.0 }, KNOTS).unwrap();
        let c = g.coefficients([1.0, 0.0, 0.0, 0.0]);
        let a_n = |u: f64| (c[0] + c[2] * u) * (u - 1.0).exp() + (c[1] + c[3] * u) * (-u).exp();
        for (u, want) in KNOTS.iter().zip([1.0, 0.0, 0.0, 0.0]) {
            assert!((a_n(*u) - want).abs() < 1e-12, "A(u={u}) = {}", a_n(*u));
        }
    }

    #[test]
    fn huge_rates_stay_finite_and_exact_at_the_knots() {
        // e^{a n u} alone overflows f64 at a n > 709; the scaled form does not.
        let g = Group::new(GroupKind::Exponential { rate: 900.0 }, KNOTS).unwrap();
        for &u in &KNOTS {
            let (v, d) = g.eval(u);
            assert!(v.iter().chain(&d).all(|x| x.is_finite()), "u = {u}: {v:?} {d:?}");
        }
        let (v, _) = g.eval(0.5);
        assert!(v.iter().all(|x| x.is_finite()));
    }
}
