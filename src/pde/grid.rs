//! The surface on a mesh's grid as plain arrays: the tables of the grid,
//! fixed per options and density, and the fit of a state, which is all that
//! changes with an expression. Whoever evaluates the product (a shader, a
//! test) needs nothing else; this module knows nothing of who does.
//!
//! At the grid point of patch p, row i (`u_i`) and column j (`v_j`), with
//! patch p's conditions l (its curves `3p + l` for l = 0..3, then at sixth
//! order the tangents on its first and last curve, p and p + 1) and the
//! groups g of u-functions (0: mode 0; n = 1..N: mode n; N + 1: the
//! remainder), the surface of eqs. 2 and 6 in the cardinal form of
//! [`Group::coefficients`](crate::pde::Group::coefficients) is
//!
//! `X = Σ_l [ U_0l(u_i) a_0l + Σ_n U_nl(u_i) (a_nl cos n v_j + b_nl sin n v_j) + U_{N+1,l}(u_i) d_l(v_j) ]`,
//!
//! with `a_0l`, `a_nl`, `b_nl` the Fourier coefficients of condition l and
//! `d_l(v_j) = Σ_k w_jk r_l[m_jk]` its residual carried between samples by
//! the periodic Catmull–Rom spline (four samples `m_jk`, four weights). `X_u`
//! takes the u-functions' derivatives; `X_v` takes `−n sin n v_j`,
//! `n cos n v_j` and the stencil's slope weights. This is the sum
//! [`Mesher`](crate::pde::Mesher) computes (there as products, and with its
//! normal rules at the joins, which a caller keeps: on a shared row the
//! normalised sum of both patches' normals; at sixth order, where `X_u`
//! vanishes on a join row, the next row's normal inside the patch).

use crate::pde::fourier::CurveFit;
use crate::pde::spline::Stencil;
use crate::pde::{MeshOptions, SolveError, SolverOptions, TangentPlan, UBasis, CURVES_PER_PATCH};

/// Floats per entry of a fit table: x, y, z and a zero, so that the table
/// is whole 4-vectors, which a reader may take as they are.
pub const ENTRY_FLOATS: usize = 4;

/// The fixed tables of one grid, f32, each in the layout its field says.
#[derive(Clone, Debug, PartialEq)]
pub struct GridTables {
    pub patches: usize,
    pub nu: usize,
    pub nv: usize,
    /// Fourier modes N.
    pub modes: usize,
    /// Conditions per patch, L: 4, or 6 at sixth order.
    pub conditions: usize,
    /// Samples per curve, S.
    pub samples: usize,
    /// The u-functions of each patch at its rows:
    /// `u[(((p G + g) L + l) nu + i) 2 + d]`, d = 0 the value, 1 the u-derivative; groups g = 0..N + 1
    /// (G = N + 2) as in the module docs. Row i is even in the patch's chart
    /// (`u_i` is [`SolverOptions::local_u`] of it), and at sixth order the
    /// tangents' functions carry the patch's length.
    pub u: Vec<f32>,
    /// The v-side of the modes at the columns: `v[((j N) + n − 1) 4 + k]`,
    /// k = 0..3: `cos n v_j`, `sin n v_j`, `−n sin n v_j`, `n cos n v_j`.
    pub v: Vec<f32>,
    /// The Catmull–Rom stencil of each column: the samples it reads,
    /// `stencil_samples[4 j + k]`, ...
    pub stencil_samples: Vec<u32>,
    /// ... their weights, `stencil_weights[8 j + k]`, and their v-slopes,
    /// `stencil_weights[8 j + 4 + k]`.
    pub stencil_weights: Vec<f32>,
}

impl GridTables {
    /// Fit sources: the chain's curves, then (sixth order) its tangents.
    pub fn sources(&self) -> usize {
        let curves = 3 * self.patches + 1;
        if self.conditions > CURVES_PER_PATCH {
            curves + self.patches + 1
        } else {
            curves
        }
    }

    /// The fit source of condition l of patch p: curve `3p + l`, or tangent
    /// `p + l − 4` after the curves.
    pub fn source(&self, patch: usize, l: usize) -> usize {
        if l < CURVES_PER_PATCH {
            3 * patch + l
        } else {
            3 * self.patches + 1 + patch + l - CURVES_PER_PATCH
        }
    }

    /// Floats per source in a fit table: `2N + 1` coefficients, then `S`
    /// residuals, each an entry of [`ENTRY_FLOATS`] (see
    /// [`GridPlan::write_fit`]).
    pub fn fit_stride(&self) -> usize {
        ENTRY_FLOATS * (2 * self.modes + 1 + self.samples)
    }

    /// The chain's curves as the surface of the fit table `fit` carries
    /// them, into `out` (reusing its storage): `3P + 1` curves of `nv`
    /// points, curve by curve. Point j of curve c is the surface at c's
    /// u-knot and `v_j`, where the cardinal u-functions leave c's own
    /// condition alone (eqs. 2 and 6): `a_0 + Σ_n (a_n cos n v_j + b_n sin n
    /// v_j) + Σ_k w_jk r[m_jk]`, the module's sum with `U = 1` for c and 0
    /// for every other condition. It is
    /// [`Mesher::curve_points`](crate::pde::Mesher::curve_points) read from
    /// the table (in f32), so a reader of the table needs no mesh for
    /// the curves, or for their bounds.
    ///
    /// # Panics
    /// If `fit` is shorter than the curves' sources.
    pub fn curve_points(&self, fit: &[f32], out: &mut Vec<[f32; 3]>) {
        let (stride, modes) = (self.fit_stride(), self.modes);
        out.clear();
        for c in 0..3 * self.patches + 1 {
            let source = &fit[c * stride..][..stride];
            let entry = |k: usize| glam::Vec3::from_slice(&source[ENTRY_FLOATS * k..]);
            for j in 0..self.nv {
                let mut p = entry(0);
                for n in 1..=modes {
                    let trig = &self.v[(j * modes + n - 1) * 4..];
                    p += entry(n) * trig[0] + entry(modes + n) * trig[1];
                }
                for k in 0..4 {
                    let m = self.stencil_samples[4 * j + k] as usize;
                    p += entry(2 * modes + 1 + m) * self.stencil_weights[8 * j + k];
                }
                out.push(p.to_array());
            }
        }
    }
}

/// The tables of a grid, and the fit of a state laid out for them.
#[derive(Clone, Debug)]
pub struct GridPlan {
    tables: GridTables,
    tangents: Option<TangentPlan>,
    tangent_fit: CurveFit,
}

impl GridPlan {
    /// Plans the grid of `mesh_options` for a chain of `curves` curves of
    /// `samples` samples each, solved with `options`; refused where
    /// [`Mesher::new`](crate::pde::Mesher::new) refuses.
    pub fn new(
        curves: usize,
        samples: usize,
        options: &SolverOptions,
        mesh_options: &MeshOptions,
    ) -> Result<Self, SolveError> {
        let bases = plan_bases(curves, samples, options, mesh_options)?;
        let (nu, nv, modes) = (mesh_options.nu, mesh_options.nv, options.modes);
        let conditions = options.order.conditions();
        let groups = modes + 2;
        let mut u = vec![0.0; bases.len() * groups * conditions * nu * 2];
        for (p, basis) in bases.iter().enumerate() {
            for i in 0..nu {
                for g in 0..groups {
                    let (psi, dpsi) = basis.eval(g, options.local_u(p, mesh_options.u_at(i)));
                    for l in 0..conditions {
                        let at = (((p * groups + g) * conditions + l) * nu + i) * 2;
                        (u[at], u[at + 1]) = (psi[l] as f32, dpsi[l] as f32);
                    }
                }
            }
        }
        let (mut v, mut stencil_samples, mut stencil_weights) = (vec![], vec![], vec![]);
        for j in 0..nv {
            let vj = mesh_options.v_at(j);
            for n in 1..=modes {
                let (s, c) = (n as f64 * vj).sin_cos();
                let n = n as f64;
                v.extend([c, s, -n * s, n * c].map(|x| x as f32));
            }
            let stencil = Stencil::at(vj, samples);
            stencil_samples.extend(stencil.indices.map(|m| m as u32));
            stencil_weights.extend(stencil.weights.iter().chain(&stencil.slopes).map(|&w| w as f32));
        }
        let patches = (curves - 1) / 3;
        let tables = GridTables { patches, nu, nv, modes, conditions, samples, u, v, stencil_samples, stencil_weights };
        Ok(Self { tables, tangents: TangentPlan::of(options, &bases), tangent_fit: CurveFit::default() })
    }

    pub fn tables(&self) -> &GridTables {
        &self.tables
    }

    /// The fit table of a state from its curves' `fit` (from
    /// [`Mesher::fit`](crate::pde::Mesher::fit), or a blend of fits), into
    /// `out`, reusing its storage: source s (see [`GridTables::source`]) at
    /// `s · stride` ([`GridTables::fit_stride`]), then its entries of
    /// [`ENTRY_FLOATS`] each (x, y, z and a zero): entry 0 the mean, n
    /// `a_n`, N + n `b_n` and 2N + 1 + m the residual of sample m. At sixth
    /// order the tangents' fit is the [`TangentPlan`]'s combination of the
    /// curves'.
    ///
    /// # Panics
    /// If `fit` is not of the planned chain's shape.
    pub fn write_fit(&mut self, fit: &CurveFit, out: &mut Vec<f32>) {
        let t = &self.tables;
        assert!(
            fit.curves() == 3 * t.patches + 1 && fit.samples() == t.samples && fit.modes() == t.modes,
            "the fit is not of this grid's chain"
        );
        out.clear();
        write_sources(fit, out);
        if let Some(plan) = &self.tangents {
            plan.fit_into(fit, &mut self.tangent_fit);
            write_sources(&self.tangent_fit, out);
        }
    }

    /// The fit table of `fit` as [`GridPlan::write_fit`] writes it, with
    /// its all-zero sources left out: for the fit of a displacement, whose
    /// table a state adds with its weight (the tangents' sources are
    /// combinations of every curve, so they are mostly kept).
    ///
    /// # Panics
    /// As [`GridPlan::write_fit`].
    pub fn sparse_table(&mut self, fit: &CurveFit) -> SparseTable {
        let mut table = Vec::new();
        self.write_fit(fit, &mut table);
        let stride = self.tables.fit_stride();
        let sources: Vec<usize> =
            (0..self.tables.sources()).filter(|&s| table[s * stride..][..stride].iter().any(|&x| x != 0.0)).collect();
        let values = sources.iter().flat_map(|&s| &table[s * stride..][..stride]).copied().collect();
        SparseTable { stride, sources, values }
    }
}

/// A fit table kept only for the sources it does not leave at zero (see
/// [`GridPlan::sparse_table`]): what a rig keeps per control, most of which
/// move a few curves. The table is linear in the fit, so a state's table is
/// the neutral table plus `Σ_c w_c T_c` over its controls' tables `T_c`.
#[derive(Clone, Debug, PartialEq)]
pub struct SparseTable {
    stride: usize,
    /// The sources kept, ascending.
    sources: Vec<usize>,
    /// Their entries, one stride each, in the order of `sources`.
    values: Vec<f32>,
}

impl SparseTable {
    /// `table += t · self`, for a whole table of the same grid.
    ///
    /// # Panics
    /// If `table` is too short for a source this holds.
    pub fn add_to(&self, t: f32, table: &mut [f32]) {
        for (&s, values) in self.sources.iter().zip(self.values.chunks_exact(self.stride)) {
            for (a, b) in table[s * self.stride..][..self.stride].iter_mut().zip(values) {
                *a += t * b;
            }
        }
    }
}

/// Appends each curve of `fit` as a source of the fit table (no allocation
/// once `out` has grown: this runs on every change of a state).
fn write_sources(fit: &CurveFit, out: &mut Vec<f32>) {
    let (modes, width, residual) = (fit.modes(), 3 * fit.curves(), fit.residual_rows());
    for c in 0..fit.curves() {
        let mut push = |p: &[f64]| out.extend([p[0] as f32, p[1] as f32, p[2] as f32, 0.0]);
        push(&fit.mean(c).to_array());
        (1..=modes).for_each(|n| push(&fit.mode(c, n).0.to_array()));
        (1..=modes).for_each(|n| push(&fit.mode(c, n).1.to_array()));
        for m in 0..fit.samples() {
            push(&residual[m * width + 3 * c..][..3]);
        }
    }
}

/// The checks a mesh plan makes of its chain and options, and the
/// u-bases of its patches.
pub(crate) fn plan_bases(
    curves: usize,
    samples: usize,
    options: &SolverOptions,
    mesh_options: &MeshOptions,
) -> Result<Vec<UBasis>, SolveError> {
    if curves < 4 || !(curves - 1).is_multiple_of(3) {
        return Err(SolveError::CurveCount { count: curves });
    }
    if samples < 4 || !samples.is_multiple_of(2) {
        return Err(SolveError::TooFewSamples { curve: 1, found: samples });
    }
    let patches = (curves - 1) / 3;
    options.validate_chain(patches, samples)?;
    mesh_options.validate()?;
    let bases = UBasis::chain(options, patches)?;
    for (p, basis) in bases.iter().enumerate() {
        basis.bound_overshoot((0..mesh_options.nu).map(|i| options.local_u(p, mesh_options.u_at(i))))?;
    }
    Ok(bases)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_tables_have_their_documented_shapes_and_sources() {
        let grid = MeshOptions::default().with_grid(5, 7);
        let sixth = SolverOptions::default().with_knots(crate::pde::Knots::Shared);
        for (options, sources) in [(SolverOptions::paper(), 10), (sixth, 14)] {
            let plan = GridPlan::new(10, 46, &options, &grid).unwrap();
            let t = plan.tables();
            let (groups, l) = (options.modes + 2, options.order.conditions());
            assert_eq!(t.u.len(), 3 * groups * l * 5 * 2);
            assert_eq!((t.v.len(), t.stencil_samples.len(), t.stencil_weights.len()), (7 * 3 * 4, 7 * 4, 7 * 8));
            assert_eq!(t.sources(), sources);
            // Patch 1's conditions: curves 3..6, then (sixth order) tangents 1 and 2.
            let want: &[usize] = if l == 6 { &[3, 4, 5, 6, 11, 12] } else { &[3, 4, 5, 6] };
            assert_eq!((0..l).map(|c| t.source(1, c)).collect::<Vec<_>>(), want);
            // Each u-function is 1 at its own knot: at u = 0 (row 0) only
            // condition 0's value, in every group of every patch.
            for g in 0..3 * groups {
                let at_zero: Vec<f32> = (0..l).map(|c| t.u[((g * l + c) * 5) * 2]).collect();
                assert!(at_zero.iter().enumerate().all(|(c, &b)| (b - f32::from(c == 0)).abs() < 1e-6), "{at_zero:?}");
            }
        }
    }

    #[test]
    fn the_tables_curves_are_the_meshers() {
        use crate::pde::test_curves::every_configuration;
        use crate::pde::Mesher;
        let grid = MeshOptions::default().with_grid(7, 13);
        for (curves, options) in every_configuration(10) {
            let mut mesher = Mesher::new(10, 46, &options, &grid).unwrap();
            mesher.mesh(&curves).unwrap();
            let (mut want, mut got, mut table) = (Vec::new(), Vec::new(), Vec::new());
            mesher.curve_points(&mut want);
            let mut plan = GridPlan::new(10, 46, &options, &grid).unwrap();
            plan.write_fit(&mesher.fit(&curves).unwrap(), &mut table);
            plan.tables().curve_points(&table, &mut got);
            assert_eq!(got.len(), 10 * 13);
            // The chain is about 10 units tall; f32 holds 1e-6 of that.
            let worst = want.iter().zip(&got).map(|(a, b)| (glam::Vec3::from(*a) - glam::Vec3::from(*b)).length());
            let worst = worst.fold(0.0, f32::max);
            assert!(worst < 1e-5, "{options:?}: the table's curves are {worst} from the mesher's");
            // And they do depend on the residuals: without them, points move.
            let mut bare = table.clone();
            let stride = plan.tables().fit_stride();
            for c in 0..10 {
                bare[c * stride + ENTRY_FLOATS * (2 * options.modes + 1)..][..ENTRY_FLOATS * 46].fill(0.0);
            }
            plan.tables().curve_points(&bare, &mut got);
            let moved =
                want.iter().zip(&got).any(|(a, b)| (glam::Vec3::from(*a) - glam::Vec3::from(*b)).length() > 1e-3);
            assert!(moved, "{options:?}: the residuals changed nothing");
        }
    }

    #[test]
    fn a_grid_plan_refuses_what_a_mesher_refuses() {
        let (options, grid) = (SolverOptions::default(), MeshOptions::default());
        assert!(matches!(GridPlan::new(9, 46, &options, &grid), Err(SolveError::CurveCount { count: 9 })));
        assert!(matches!(GridPlan::new(10, 3, &options, &grid), Err(SolveError::TooFewSamples { .. })));
    }
}
