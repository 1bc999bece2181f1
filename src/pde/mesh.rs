//! The surface on a tensor grid: positions, exact normals, texture
//! coordinates and triangles, for every patch at once.
//!
//! On the grid `u_i × v_j` of one patch, eq. 2 in cardinal form (see
//! [`Surface::eval`](crate::pde::Surface::eval)) separates into
//! `X(u_i, v_j) = Σ_k B[i][k] H[k][j]`: a table `B` of the u-functions at the
//! `u_i`, the same for every patch and every update, times a table `H` of the
//! v-parts of the patch's four curves at the `v_j`. Summing the modes over
//! the curves first ([`Mesher`]'s coefficient form), one coordinate of one
//! patch is one small dense matrix product of inner dimension `2N + L`, and
//! so are `X_u` (with `B'`) and `X_v` (with the v-derivatives). [`Mesher`]
//! plans the fixed parts of the factors once; [`Mesher::update`] refits the
//! curves and redoes the products, with no allocation.

use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use crate::pde::basis::Cardinal;
use crate::pde::fourier::{validate_curves, CurveFit, SeriesPlan};
use crate::pde::gemm::Gemm;
use crate::pde::grid::plan_bases;
use crate::pde::kernels;
use crate::pde::spline::Stencil;
use crate::pde::surface::CURVES_PER_PATCH;
use crate::pde::tangent::TangentPlan;
use crate::pde::{BoundaryCurve, Knots, MeshOptions, SolveError, SolverOptions};

/// A triangle mesh of a chain of patches, with shared rows welded.
///
/// The vertices form one grid of `rows() × nv`, rows climbing through the
/// patches (patch p's point `(u_i, v_j)` is vertex [`Mesh::vertex`]`(p, i, j)`,
/// and the last row of a patch is the first of the next). Normals there are
/// the normalised sum of both patches' normals, so they are continuous across
/// the join (at sixth order the two are the same normal, to rounding: the
/// patches share `X_u` and `X_v` there). Texture coordinates are
/// `U = (p + u) / P` and `V = v / π` (conventions §3, with p from 0).
/// Triangles wind counter-clockwise seen from the side the normals point to.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    patches: usize,
    nu: usize,
    nv: usize,
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
}

impl Mesh {
    pub fn patches(&self) -> usize {
        self.patches
    }

    pub fn nu(&self) -> usize {
        self.nu
    }

    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Rows of the welded grid: `P (nu − 1) + 1`.
    pub fn rows(&self) -> usize {
        self.patches * (self.nu - 1) + 1
    }

    /// The welded vertex of patch p's grid point (i, j), all from 0.
    pub fn vertex(&self, patch: usize, i: usize, j: usize) -> usize {
        (patch * (self.nu - 1) + i) * self.nv + j
    }

    pub fn positions(&self) -> &[[f32; 3]] {
        &self.positions
    }

    pub fn normals(&self) -> &[[f32; 3]] {
        &self.normals
    }

    pub fn uvs(&self) -> &[[f32; 2]] {
        &self.uvs
    }

    /// Triangle list, three vertex indices per triangle.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Replaces every vertex's position and normal with those given (a mesh
    /// of this shape made elsewhere, by another build's mesher, say); the
    /// triangles and texture coordinates stay.
    ///
    /// # Panics
    /// If either slice is not one entry per vertex.
    pub fn set_vertices(&mut self, positions: &[[f32; 3]], normals: &[[f32; 3]]) {
        assert!(
            positions.len() == self.positions.len() && normals.len() == self.normals.len(),
            "the vertices are not of this mesh's shape"
        );
        self.positions.copy_from_slice(positions);
        self.normals.copy_from_slice(normals);
    }

    /// An iterator over the unwelded points, patch by patch, each patch
    /// u-major then v: `P · nu · nv` welded-vertex indices.
    pub fn unwelded(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.patches)
            .flat_map(move |p| (0..self.nu).flat_map(move |i| (0..self.nv).map(move |j| self.vertex(p, i, j))))
    }
}

impl Mesh {
    /// How sharply the surface folds at each join between patches, from the
    /// positions alone: for each of the `P − 1` joins and each of the `nv`
    /// columns (join by join), the angle in degrees between the grid's
    /// normal just below the join and just above it. Each normal is
    /// `X_v × X_u` of finite differences at the join's vertex: `X_v` from
    /// its neighbours along the row (one-sided at the ends), `X_u` the last
    /// u-step of the lower patch or the first of the upper.
    ///
    /// A C1 surface gives angles of the order of the curvature times one
    /// u-step, a C0 one the angle of its fold.
    pub fn join_creases(&self) -> Vec<f32> {
        let (nu, nv) = (self.nu, self.nv);
        let p = |r: usize, j: usize| Vec3::from(self.positions[r * nv + j]);
        let mut out = Vec::with_capacity((self.patches - 1) * nv);
        for join in 1..self.patches {
            let r = join * (nu - 1);
            for j in 0..nv {
                let along = p(r, (j + 1).min(nv - 1)) - p(r, j.saturating_sub(1));
                let below = along.cross(p(r, j) - p(r - 1, j));
                let above = along.cross(p(r + 1, j) - p(r, j));
                out.push(below.angle_between(above).to_degrees());
            }
        }
        out
    }

    /// How unevenly the surface bends along u, from its normals: at every
    /// vertex off the grid's edges, `|n_{r+1} − 2 n_r + n_{r−1}|` of the
    /// unit normals a row apart, in degrees (column by column, then row by
    /// row). A surface that bends steadily gives small values; a band, where
    /// the bending starts and stops within a few rows, shows as a run of
    /// large ones along its row.
    pub fn bands(&self) -> Vec<f32> {
        let (rows, nv) = (self.rows(), self.nv);
        let n = |r: usize, j: usize| Vec3::from(self.normals[r * nv + j]);
        (1..nv - 1)
            .flat_map(|j| (1..rows - 1).map(move |r| (n(r + 1, j) - 2.0 * n(r, j) + n(r - 1, j)).length().to_degrees()))
            .collect()
    }

    /// Every edge of the grid, along v then along u, as pairs of vertex
    /// indices (a line list): the wireframe.
    pub fn grid_lines(&self) -> Vec<u32> {
        let (rows, nv) = (self.rows(), self.nv);
        let mut out = Vec::with_capacity(4 * rows * nv);
        for r in 0..rows {
            push_run(&mut out, (0..nv).map(|j| r * nv + j));
        }
        for j in 0..nv {
            push_run(&mut out, (0..rows).map(|r| r * nv + j));
        }
        out
    }

    /// The outline of every patch as pairs of vertex indices: the rows where
    /// patches meet (and the first and last), then the grid's two side
    /// columns (v's ends).
    pub fn patch_outlines(&self) -> Vec<u32> {
        let (rows, nv) = (self.rows(), self.nv);
        let mut out = Vec::new();
        for p in 0..=self.patches {
            let r = p * (self.nu - 1);
            push_run(&mut out, (0..nv).map(|j| r * nv + j));
        }
        for j in [0, nv - 1] {
            push_run(&mut out, (0..rows).map(|r| r * nv + j));
        }
        out
    }
}

/// Appends the segments joining consecutive vertices of a polyline.
pub fn push_run(out: &mut Vec<u32>, vertices: impl Iterator<Item = usize>) {
    let mut last = None;
    for k in vertices {
        if let Some(prev) = last {
            out.extend_from_slice(&[prev as u32, k as u32]);
        }
        last = Some(k);
    }
}

/// Appends the triangles of a `rows × nv` vertex grid whose first vertex is
/// `first`: two per quad, counter-clockwise from the side the normals face
/// (along v, then up u).
pub(crate) fn push_grid_triangles(indices: &mut Vec<u32>, first: u32, rows: usize, nv: usize) {
    for r in 0..rows - 1 {
        for j in 0..nv - 1 {
            let a = first + (r * nv + j) as u32;
            let (b, c, d) = (a + 1, a + 1 + nv as u32, a + nv as u32);
            indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
}

/// The plan and working storage for meshing a chain of curves again and
/// again (for example as an expression changes).
///
/// One coordinate of one patch on the grid is `X = Σ_l Σ_g B_{lg}(u_i)
/// H_{lg}(v_j)` over its L conditions (its four curves, and at sixth order
/// the tangents on its first and last curve, whose fit is the
/// [`TangentPlan`]'s combination of the curves' fit) and the exponential
/// groups g: modes 1..N, `H = a_n cos nv + b_n sin nv`, and the remainder,
/// `H = d(v)`. The modes are summed over the conditions first (the
/// "coefficient form"): `A_n(u_i) = Σ_l B_{ln}(u_i) a_{ln}`, and `B_n` alike,
/// so that
///
/// `X(u_i, v_j) = A_0(u_i) + Σ_n (A_n(u_i) cos n v_j + B_n(u_i) sin n v_j)
///               + Σ_l R_l(u_i) d_l(v_j)`,
///
/// one product of `rows × K` by `K × nv` per patch and coordinate with
/// `K = 2N + L` (12 at sixth order), rather than `L (N + 1)` (24): the
/// right factor's first 2N rows (`cos n v_j`, `sin n v_j`) and the left
/// factor's last L columns (the remainder's cardinal functions `R_l(u_i)`)
/// never change. `X_u` takes `B'` for `B`, `X_v` the v-derivatives of the
/// right factor's rows.
///
/// Mode 0 (the polynomial `A_0`) is constant along v, so its part is added
/// row by row rather than through the products. Positions are computed in
/// f64 and rounded to f32 at the end. `X_u` and `X_v` serve only the
/// normals, which need far less than f32's precision, so their products run
/// in f32, at twice the speed; the f64 derivatives are
/// [`Surface::eval`](crate::pde::Surface::eval)'s.
#[derive(Clone, Debug)]
pub struct Mesher {
    options: SolverOptions,
    mesh_options: MeshOptions,
    curves: usize,
    patches: usize,
    plan: SeriesPlan,
    /// Conditions per patch, L: 4, or 6 at sixth order.
    conditions: usize,
    /// At sixth order, the tangents' weights on the curves.
    tangents: Option<TangentPlan>,
    /// Rows of the products: `nu` rounded up to [`kernels::PRODUCT_ROWS`];
    /// the extra rows are zero.
    rows: usize,
    /// Columns of the products: `nv` rounded up to
    /// [`kernels::PRODUCT_COLUMNS`]; the extra columns are zero.
    width: usize,
    /// How many patches' u-functions the tables below hold, one after
    /// another: 1 where every patch has the same ([`Knots::Shared`]),
    /// else P.
    u_tables: usize,
    /// `L_l(u_i)` and `L_l'(u_i)`, the cardinal polynomials of mode 0, at
    /// `[t nu + i]` for table t.
    lagrange: Vec<(Cardinal, Cardinal)>,
    /// The modes' cardinal functions, column by column: `B_{ln}(u_i)` at
    /// `[t L N rows + (l N + n − 1) rows + i]`.
    modes_basis: Vec<f64>,
    /// `B'_{ln}(u_i)`, laid out as `modes_basis`.
    modes_dbasis: Vec<f64>,
    /// The remainder's cardinal functions `R_l(u_i)` and their slopes, at
    /// `[t L rows + l rows + i]`: `lhs`'s fixed columns, which a patch of
    /// its own table writes there before its products.
    remainder: Vec<f64>,
    dremainder: Vec<f64>,
    stencils: Vec<Stencil>,
    /// The fit being meshed.
    fit: CurveFit,
    /// `d(v_j)` of every curve, `nv × 3C`, as [`SeriesPlan::residual_rows`].
    residual: Vec<f64>,
    /// `d'(v_j)`, laid out as `residual`.
    dresidual: Vec<f64>,
    /// At sixth order, the fit of the tangents (as `P + 1` curves), and
    /// their `d(v_j)` and `d'(v_j)` laid out as `residual`.
    tangent_fit: CurveFit,
    tangent_residual: Vec<f64>,
    tangent_dresidual: Vec<f64>,
    /// The left factors of one patch's coordinates, each `rows × K`
    /// column-major: the columns `A_1..A_N(u_i)`, `B_1..B_N(u_i)`, then
    /// `R_0..R_{L−1}(u_i)` (fixed).
    lhs: Vec<f64>,
    /// The modes' coefficients of one patch, coordinate by coordinate:
    /// `a_{ln}` at `[2N (L axis + l) + n − 1]`, `b_{ln}` at
    /// `[2N (L axis + l) + N + n − 1]`.
    coefficients: Vec<f64>,
    /// `lhs` in f32, for `X_v`.
    lhs32: Vec<f32>,
    /// `lhs` with `B'` for `B`, in f64 only as the coefficients' scratch:
    /// `X_u`'s product takes `dlhs32`.
    dlhs: Vec<f64>,
    /// `dlhs` in f32.
    dlhs32: Vec<f32>,
    /// The right factors, one per coordinate, each `K × width`: `cos n v_j`
    /// (n = 1..N), `sin n v_j` (fixed), then the conditions' `d_l(v_j)`.
    rhs: Vec<f64>,
    /// `rhs` in f32, for `X_u`.
    rhs32: Vec<f32>,
    /// Its v-derivative in f32, for `X_v`: `−n sin n v_j`, `n cos n v_j`,
    /// `d_l'(v_j)`.
    vrhs32: Vec<f32>,
    /// One patch's products, `3 × rows × width` (coordinate, then row): `X`
    /// and `X_u` less mode 0, and `X_v`.
    x: Vec<f64>,
    xu: Vec<f32>,
    xv: Vec<f32>,
    /// Unit normals of the row being written, coordinate-major, each
    /// coordinate `width` long.
    normal_row: Vec<f32>,
    /// `normal_row` of the last row of the previous patch.
    seam: Vec<f32>,
    /// At sixth order, the normals of the row next to a join, inside the
    /// patch: where a tangent vanishes, the limit of the normal there.
    inner: Vec<f32>,
}

/// Where a sixth-order tangent is shorter than this fraction of the longest
/// on its row, `X_v × X_u` no longer gives a normal (the tangent vanishes
/// where neighbouring curves meet, as over a closed eye), and the normal
/// is that of the next row into the patch: the limit of the normal as u
/// reaches the join, to one step of the grid.
pub const VANISHING_TANGENT: f32 = 1e-4;

impl Mesher {
    /// Plans meshes of `curves` curves of `samples` samples each.
    pub fn new(
        curves: usize,
        samples: usize,
        options: &SolverOptions,
        mesh_options: &MeshOptions,
    ) -> Result<Self, SolveError> {
        let bases = plan_bases(curves, samples, options, mesh_options)?;
        let (nu, nv, modes) = (mesh_options.nu, mesh_options.nv, options.modes);
        let conditions = options.order.conditions();
        let patches = (curves - 1) / 3;
        let (rows, width) = (nu.next_multiple_of(kernels::PRODUCT_ROWS), nv.next_multiple_of(kernels::PRODUCT_COLUMNS));
        let k = 2 * modes + conditions;
        let tangents = TangentPlan::of(options, &bases);
        let u_tables = if options.knots == Knots::Shared { 1 } else { patches };
        let mut lagrange = Vec::with_capacity(u_tables * nu);
        let per_table = conditions * modes * rows;
        let (mut modes_basis, mut modes_dbasis) = (vec![0.0; u_tables * per_table], vec![0.0; u_tables * per_table]);
        let (mut remainder, mut dremainder) =
            (vec![0.0; u_tables * conditions * rows], vec![0.0; u_tables * conditions * rows]);
        for (t, basis) in bases.iter().take(u_tables).enumerate() {
            for i in 0..nu {
                let u = options.local_u(t, mesh_options.u_at(i));
                lagrange.push(basis.eval(0, u));
                for g in 0..=modes {
                    let (psi, dpsi) = basis.eval(g + 1, u);
                    for l in 0..conditions {
                        if g < modes {
                            let at = t * per_table + (l * modes + g) * rows + i;
                            (modes_basis[at], modes_dbasis[at]) = (psi[l], dpsi[l]);
                        } else {
                            let at = (t * conditions + l) * rows + i;
                            (remainder[at], dremainder[at]) = (psi[l], dpsi[l]);
                        }
                    }
                }
            }
        }
        let (mut lhs, mut dlhs) = (vec![0.0; rows * k], vec![0.0; rows * k]);
        lhs[2 * modes * rows..].copy_from_slice(&remainder[..conditions * rows]);
        dlhs[2 * modes * rows..].copy_from_slice(&dremainder[..conditions * rows]);
        if modes_basis
            .iter()
            .chain(&modes_dbasis)
            .chain(&remainder)
            .chain(&dremainder)
            .any(|b| !b.is_finite() || b.abs() > f32::MAX as f64)
        {
            return Err(SolveError::BasisOverflow { rate: options.w() });
        }
        let vs: Vec<f64> = (0..nv).map(|j| mesh_options.v_at(j)).collect();
        let stencils = vs.iter().map(|&v| Stencil::at(v, samples)).collect();
        let (mut rhs, mut vrhs) = (vec![0.0; k * width], vec![0.0; k * width]);
        for n in 1..=modes {
            for (j, &v) in vs.iter().enumerate() {
                let (s, c) = (n as f64 * v).sin_cos();
                (rhs[(n - 1) * width + j], rhs[(modes + n - 1) * width + j]) = (c, s);
                (vrhs[(n - 1) * width + j], vrhs[(modes + n - 1) * width + j]) = (-(n as f64) * s, n as f64 * c);
            }
        }
        // One copy of each factor per coordinate.
        let (lhs, dlhs, rhs, vrhs) = (lhs.repeat(3), dlhs.repeat(3), rhs.repeat(3), vrhs.repeat(3));
        let to32 = |v: &[f64]| -> Vec<f32> { v.iter().map(|&b| b as f32).collect() };
        let tangent_rows = nv * 3 * tangents.as_ref().map_or(0, TangentPlan::count);
        let products = 3 * rows * width;
        Ok(Self {
            options: options.clone(),
            mesh_options: mesh_options.clone(),
            curves,
            patches,
            plan: SeriesPlan::new(samples, modes),
            conditions,
            tangent_residual: vec![0.0; tangent_rows],
            tangent_dresidual: vec![0.0; tangent_rows],
            tangent_fit: CurveFit::default(),
            tangents,
            rows,
            width,
            u_tables,
            lagrange,
            modes_basis,
            modes_dbasis,
            remainder,
            dremainder,
            stencils,
            fit: CurveFit::default(),
            residual: vec![0.0; nv * 3 * curves],
            dresidual: vec![0.0; nv * 3 * curves],
            coefficients: vec![0.0; 3 * 2 * modes * conditions],
            lhs32: to32(&lhs),
            dlhs32: to32(&dlhs),
            dlhs,
            lhs,
            rhs32: to32(&rhs),
            vrhs32: to32(&vrhs),
            rhs,
            x: vec![0.0; products],
            xu: vec![0.0; products],
            xv: vec![0.0; products],
            normal_row: vec![0.0; 3 * width],
            seam: vec![0.0; 3 * width],
            inner: vec![0.0; 3 * width],
        })
    }

    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    pub fn mesh_options(&self) -> &MeshOptions {
        &self.mesh_options
    }

    /// A mesh of the planned size, with its texture coordinates and triangles
    /// (which never change) filled in and every position at the origin.
    pub fn new_mesh(&self) -> Mesh {
        let (nu, nv, patches) = (self.mesh_options.nu, self.mesh_options.nv, self.patches);
        let rows = patches * (nu - 1) + 1;
        let mut uvs = Vec::with_capacity(rows * nv);
        for r in 0..rows {
            let u_global = r as f64 / (nu - 1) as f64;
            for j in 0..nv {
                uvs.push([(u_global / patches as f64) as f32, (self.mesh_options.v_at(j) / PI) as f32]);
            }
        }
        let mut indices = Vec::with_capacity((rows - 1) * (nv - 1) * 6);
        push_grid_triangles(&mut indices, 0, rows, nv);
        Mesh { patches, nu, nv, positions: vec![[0.0; 3]; rows * nv], normals: vec![[0.0; 3]; rows * nv], uvs, indices }
    }

    /// Solves the surface through `curves` and meshes it.
    pub fn mesh(&mut self, curves: &[BoundaryCurve]) -> Result<Mesh, SolveError> {
        let mut mesh = self.new_mesh();
        self.update(curves, &mut mesh)?;
        Ok(mesh)
    }

    /// Solves the surface through `curves` and writes its positions and
    /// normals into `mesh` (made by [`Mesher::new_mesh`]). On error, `mesh`
    /// is left as it was.
    ///
    /// # Panics
    /// If `mesh` was not made by a mesher of the same plan.
    pub fn update(&mut self, curves: &[BoundaryCurve], mesh: &mut Mesh) -> Result<(), SolveError> {
        self.check(curves)?;
        self.plan.fit_into(curves, &mut self.fit);
        self.draw(mesh);
        Ok(())
    }

    /// The fit of `curves` (the series and residuals that the surface is
    /// made of, linear in the curves), for [`Mesher::update_fitted`].
    pub fn fit(&self, curves: &[BoundaryCurve]) -> Result<CurveFit, SolveError> {
        self.check(curves)?;
        Ok(self.plan.fit(curves))
    }

    /// As [`Mesher::update`], from a fit (for example a blend of fits, see
    /// [`CurveFit::add_scaled`]) rather than from curves.
    ///
    /// # Panics
    /// If `mesh` was not made by a mesher of the same plan.
    pub fn update_fitted(&mut self, fit: &CurveFit, mesh: &mut Mesh) -> Result<(), SolveError> {
        if let Some(err) = self.mismatch(fit.curves(), fit.samples()) {
            return Err(err);
        }
        if fit.modes() != self.options.modes {
            return Err(SolveError::ModesMismatch { expected: self.options.modes, modes: fit.modes() });
        }
        self.fit.assign(fit);
        self.draw(mesh);
        Ok(())
    }

    /// The generating curves of the last mesh as the surface carries them:
    /// point j of curve c is the surface at c's u-knot and the mesh's `v_j`,
    /// which by eq. 2 with the cardinal u-functions (each 1 at its own knot,
    /// 0 at the others) and eq. 6's remainder is the curve's own part,
    /// `a_0 + Σ_{n=1}^{N} (a_n cos n v_j + b_n sin n v_j) + d(v_j)`, its
    /// truncated series plus its Catmull–Rom residual. So the points lie on
    /// the surface, through every sample of the curve that a `v_j` meets.
    /// `out` gets `C · nv` points, curve by curve; before any mesh, every
    /// point is at the origin.
    pub fn curve_points(&self, out: &mut Vec<[f32; 3]>) {
        let (nv, modes, width) = (self.mesh_options.nv, self.options.modes, 3 * self.curves);
        out.clear();
        if self.fit.curves() != self.curves {
            out.resize(self.curves * nv, [0.0; 3]);
            return;
        }
        for c in 0..self.curves {
            let mean = self.fit.mean(c);
            for j in 0..nv {
                let d = &self.residual[j * width + 3 * c..j * width + 3 * c + 3];
                let mut p = mean + DVec3::new(d[0], d[1], d[2]);
                // The right factor's trig rows: cos n v_j, then sin n v_j.
                let trig = |t: usize| self.rhs[t * self.width + j];
                for n in 1..=modes {
                    let (a, b) = self.fit.mode(c, n);
                    p += a * trig(n - 1) + b * trig(modes + n - 1);
                }
                out.push(p.as_vec3().to_array());
            }
        }
    }

    fn check(&self, curves: &[BoundaryCurve]) -> Result<(), SolveError> {
        let samples = validate_curves(curves)?;
        self.mismatch(curves.len(), samples).map_or(Ok(()), Err)
    }

    /// The error for a chain of another shape than planned, if it is one.
    fn mismatch(&self, curves: usize, samples: usize) -> Option<SolveError> {
        ((curves, samples) != (self.curves, self.plan.samples())).then_some(SolveError::PlanMismatch {
            expected_curves: self.curves,
            expected_samples: self.plan.samples(),
            curves,
            samples,
        })
    }

    /// Meshes `self.fit` into `mesh`.
    fn draw(&mut self, mesh: &mut Mesh) {
        let (nu, nv) = (self.mesh_options.nu, self.mesh_options.nv);
        assert!(
            (mesh.patches, mesh.nu, mesh.nv, mesh.positions.len()) == (self.patches, nu, nv, mesh.rows() * nv),
            "the mesh was not made by this mesher"
        );
        if let Some(plan) = &self.tangents {
            plan.fit_into(&self.fit, &mut self.tangent_fit);
        }
        self.interpolate_residuals();
        for p in 0..self.patches {
            self.products(p);
            self.write_patch(p, mesh);
        }
    }

    /// The Catmull–Rom residual `d(v_j)` and its slope, for every curve (and
    /// tangent) at once: each is a combination of four rows of the residual
    /// table.
    fn interpolate_residuals(&mut self) {
        let tables = [
            (&self.fit, &mut self.residual, &mut self.dresidual),
            (&self.tangent_fit, &mut self.tangent_residual, &mut self.tangent_dresidual),
        ];
        for (fit, residual, dresidual) in tables {
            let (width, rows) = (3 * fit.curves(), fit.residual_rows());
            if width == 0 {
                continue;
            }
            for (j, stencil) in self.stencils.iter().enumerate() {
                let span = j * width..(j + 1) * width;
                let four = stencil.indices.map(|m| &rows[m * width..(m + 1) * width]);
                kernels::combine_four(
                    four,
                    stencil.weights,
                    stencil.slopes,
                    &mut residual[span.clone()],
                    &mut dresidual[span],
                );
            }
        }
    }

    /// Patch p's `X`, `X_u` and `X_v`, less mode 0, each coordinate as
    /// three products `lhs · rhs`, `dlhs · rhs` and `lhs · vrhs`. First the
    /// factors' changing parts: the modes' coefficients
    /// `A_n(u_i) = Σ_l B_{ln}(u_i) a_{ln}` and `B_n(u_i) = Σ_l B_{ln}(u_i) b_{ln}`
    /// (and with `B'`) in the left factor, the conditions' residuals
    /// `d_l(v_j)` and `d_l'(v_j)` in the right.
    fn products(&mut self, p: usize) {
        let (nv, modes, rows, width) = (self.mesh_options.nv, self.options.modes, self.rows, self.width);
        let k = 2 * modes + self.conditions;
        let (left, right) = (k * rows, k * width);
        let condition = |l: usize| {
            if l < CURVES_PER_PATCH {
                (&self.fit, 3 * p + l, &self.residual, &self.dresidual)
            } else {
                (&self.tangent_fit, p + l - CURVES_PER_PATCH, &self.tangent_residual, &self.tangent_dresidual)
            }
        };
        let table = p.min(self.u_tables - 1);
        if self.u_tables > 1 {
            // This patch's remainder columns, into every coordinate's factors.
            let span = self.conditions * rows;
            let (value, slope) = (&self.remainder[table * span..][..span], &self.dremainder[table * span..][..span]);
            for axis in 0..3 {
                let at = axis * left + 2 * modes * rows..axis * left + left;
                self.lhs[at.clone()].copy_from_slice(value);
                self.dlhs[at.clone()].copy_from_slice(slope);
                for ((v32, s32), (v, s)) in
                    self.lhs32[at.clone()].iter_mut().zip(&mut self.dlhs32[at]).zip(value.iter().zip(slope))
                {
                    (*v32, *s32) = (*v as f32, *s as f32);
                }
            }
        }
        let coefficients = &mut self.coefficients;
        let per_axis = 2 * modes * self.conditions;
        for l in 0..self.conditions {
            let (fit, c, residual, dresidual) = condition(l);
            let stride = 3 * fit.curves();
            let row = (2 * modes + l) * width;
            for j in 0..nv {
                let (d, dd) = (&residual[j * stride + 3 * c..][..3], &dresidual[j * stride + 3 * c..][..3]);
                for axis in 0..3 {
                    let at = axis * right + row + j;
                    (self.rhs[at], self.rhs32[at], self.vrhs32[at]) = (d[axis], d[axis] as f32, dd[axis] as f32);
                }
            }
            for n in 1..=modes {
                let (a, b) = fit.mode(c, n);
                for axis in 0..3 {
                    let at = axis * per_axis + l * 2 * modes;
                    (coefficients[at + n - 1], coefficients[at + modes + n - 1]) = (a[axis], b[axis]);
                }
            }
        }
        let per_table = self.conditions * modes * rows;
        kernels::coefficient_columns(
            &self.coefficients,
            &self.modes_basis[table * per_table..][..per_table],
            &self.modes_dbasis[table * per_table..][..per_table],
            (modes, rows, left),
            &mut self.lhs,
            &mut self.dlhs,
        );
        for axis in 0..3 {
            let columns = axis * left..axis * left + 2 * modes * rows;
            let (value, slope) = (&self.lhs[columns.clone()], &self.dlhs[columns.clone()]);
            let (v32, s32) = (&mut self.lhs32[columns.clone()], &mut self.dlhs32[columns]);
            for ((value, slope), (v32, s32)) in value.iter().zip(slope).zip(v32.iter_mut().zip(s32.iter_mut())) {
                (*v32, *s32) = (*value as f32, *slope as f32);
            }
        }
        for axis in 0..3 {
            let (l, r, at) = (axis * left..(axis + 1) * left, axis * right..(axis + 1) * right, axis * rows * width);
            let at = at..at + rows * width;
            f64::small_product(k, &self.lhs[l.clone()], &self.rhs[r.clone()], &mut self.x[at.clone()]);
            f32::small_product(k, &self.dlhs32[l.clone()], &self.rhs32[r.clone()], &mut self.xu[at.clone()]);
            f32::small_product(k, &self.lhs32[l], &self.vrhs32[r], &mut self.xv[at]);
        }
    }

    /// Copies patch p's products into the welded mesh, adding mode 0, with
    /// unit normals `X_v × X_u`, averaged with the previous patch's on the
    /// shared row. At sixth order, where a tangent vanishes on a join row
    /// ([`VANISHING_TANGENT`]) the normal there is the next row's, inside
    /// the patch.
    fn write_patch(&mut self, p: usize, mesh: &mut Mesh) {
        let (nu, nv, rows, width) = (self.mesh_options.nu, self.mesh_options.nv, self.rows, self.width);
        let last_patch = p + 1 == self.patches;
        let means: [DVec3; 6] = std::array::from_fn(|l| match l {
            0..4 => self.fit.mean(3 * p + l),
            _ if l < self.conditions => self.tangent_fit.mean(p + l - CURVES_PER_PATCH),
            _ => DVec3::ZERO,
        });
        let mode0_at = |i: usize| {
            let (lagrange, dlagrange) = self.lagrange[p.min(self.u_tables - 1) * nu + i];
            let conditions = 0..self.conditions;
            let mode0 = conditions.clone().fold(DVec3::ZERO, |s, l| s + means[l] * lagrange[l]);
            (mode0, conditions.fold(DVec3::ZERO, |s, l| s + means[l] * dlagrange[l]).as_vec3().to_array())
        };
        let sixth = self.tangents.is_some();
        for i in 0..nu {
            let (mode0, dmode0) = mode0_at(i);
            // Over the padded width (whole vectors; the padding's normals
            // are zero and never written out).
            kernels::unit_normals(
                coordinates(&self.xu, rows, width, width, i),
                dmode0,
                coordinates(&self.xv, rows, width, width, i),
                &mut self.normal_row,
            );
            if sixth && nu > 2 {
                if i == nu - 2 {
                    self.inner.copy_from_slice(&self.normal_row);
                } else if i == 0 || i == nu - 1 {
                    if i == 0 {
                        kernels::unit_normals(
                            coordinates(&self.xu, rows, width, width, 1),
                            mode0_at(1).1,
                            coordinates(&self.xv, rows, width, width, 1),
                            &mut self.inner,
                        );
                    }
                    replace_where_the_tangent_vanishes(
                        coordinates(&self.xu, rows, width, nv, i),
                        dmode0,
                        (&self.inner, &mut self.normal_row, width),
                    );
                }
            }
            if i == nu - 1 && !last_patch {
                // The shared row: written with the next patch's first row.
                self.seam.copy_from_slice(&self.normal_row);
                continue;
            }
            let n = &mut self.normal_row;
            if i == 0 && p > 0 {
                let (seam, w) = (&self.seam, width);
                for j in 0..nv {
                    let sum =
                        Vec3::new(n[j], n[w + j], n[2 * w + j]) + Vec3::new(seam[j], seam[w + j], seam[2 * w + j]);
                    let sum = sum.normalize_or_zero();
                    (n[j], n[w + j], n[2 * w + j]) = (sum.x, sum.y, sum.z);
                }
            }
            let first = mesh.vertex(p, i, 0);
            kernels::write_row(
                coordinates(&self.x, rows, width, nv, i),
                mode0.to_array(),
                n,
                &mut mesh.positions[first..first + nv],
                &mut mesh.normals[first..first + nv],
            );
        }
    }
}

/// Row i of each coordinate of one patch's products (laid out `3 × rows ×
/// width`), its first nv columns.
fn coordinates<T>(products: &[T], rows: usize, width: usize, nv: usize, i: usize) -> [&[T]; 3] {
    std::array::from_fn(|axis| &products[(axis * rows + i) * width..][..nv])
}

/// Where `X_u` (the coordinates `xu` plus `du0`) is shorter than
/// [`VANISHING_TANGENT`] of the row's longest, the normal becomes `inner`'s
/// (both coordinate-major rows, each coordinate `width` long).
fn replace_where_the_tangent_vanishes(
    xu: [&[f32]; 3],
    du0: [f32; 3],
    (inner, normals, width): (&[f32], &mut [f32], usize),
) {
    let [ux, uy, uz] = xu;
    let length2 = |j: usize| (ux[j] + du0[0]).powi(2) + (uy[j] + du0[1]).powi(2) + (uz[j] + du0[2]).powi(2);
    let nv = ux.len();
    let limit = (0..nv).map(length2).fold(0.0f32, f32::max) * VANISHING_TANGENT * VANISHING_TANGENT;
    for j in (0..nv).filter(|&j| length2(j) <= limit) {
        for axis in 0..3 {
            normals[axis * width + j] = inner[axis * width + j];
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::test_curves::{every_configuration, smooth_chain, CurveShape};
    use crate::pde::{Order, Surface, Tangents};

    fn mesh_of(curves: &[BoundaryCurve], mesh_options: &MeshOptions) -> (Mesh, Surface) {
        mesh_with(curves, &SolverOptions::default(), mesh_options)
    }

    fn mesh_with(curves: &[BoundaryCurve], options: &SolverOptions, mesh_options: &MeshOptions) -> (Mesh, Surface) {
        let options = &options.placed(curves);
        let mut mesher = Mesher::new(curves.len(), 46, options, mesh_options).unwrap();
        (mesher.mesh(curves).unwrap(), Surface::new(curves, options).unwrap())
    }

    fn angle(a: [f32; 3], b: DVec3) -> f64 {
        Vec3::from(a).as_dvec3().angle_between(b).to_degrees()
    }

    #[test]
    fn the_grid_products_match_point_evaluation() {
        let mo = MeshOptions::default().with_grid(13, 17);
        for (curves, options) in every_configuration(28) {
            let (mesh, surface) = mesh_with(&curves, &options, &mo);
            assert_eq!(mesh.positions().len(), (9 * 12 + 1) * 17);
            for p in 0..9 {
                for i in 0..13 {
                    for j in 0..17 {
                        // Row i is even in the patch's chart.
                        let point = surface.eval(p, options.local_u(p, mo.u_at(i)), mo.v_at(j));
                        let got = mesh.positions()[mesh.vertex(p, i, j)];
                        let want = point.position.as_vec3().to_array();
                        let err = (0..3).map(|a| (got[a] - want[a]).abs()).fold(0.0, f32::max);
                        assert!(err < 1e-5, "{:?} p{p} ({i},{j}): {got:?} vs {want:?}", options.order);
                        let inner = i != 0 && i != 12;
                        if inner || options.order == Order::Sixth {
                            let n = mesh.normals()[mesh.vertex(p, i, j)];
                            let want = point.normal().as_vec3().to_array();
                            let err = (0..3).map(|a| (n[a] - want[a]).abs()).fold(0.0, f32::max);
                            assert!(err < 1e-5, "{:?} normal p{p} ({i},{j}): {n:?} vs {want:?}", options.order);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn grid_lines_and_patch_outlines_join_neighbours() {
        let mesh =
            Mesher::new(7, 8, &SolverOptions::paper(), &MeshOptions::default().with_grid(4, 3)).unwrap().new_mesh();
        // 2 patches of 4 rows, welded: 7 rows of 3.
        let lines = mesh.grid_lines();
        assert_eq!(lines.len(), 2 * (7 * 2 + 3 * 6));
        assert_eq!(&lines[..4], &[0, 1, 1, 2]);
        assert_eq!(&lines[2 * 14..2 * 14 + 2], &[0, 3]);
        for pair in lines.chunks(2) {
            let (a, b) = (pair[0] as usize, pair[1] as usize);
            let (ra, ja, rb, jb) = (a / 3, a % 3, b / 3, b % 3);
            assert!((ra == rb && jb == ja + 1) || (ja == jb && rb == ra + 1), "{a}–{b} are not neighbours");
        }
        // Rows 0, 3 and 6, then columns 0 and 2.
        let outline = mesh.patch_outlines();
        assert_eq!(&outline[..12], &[0, 1, 1, 2, 9, 10, 10, 11, 18, 19, 19, 20]);
        assert_eq!(&outline[12..14], &[0, 3]);
        assert_eq!(outline.len(), 12 + 2 * 2 * 6);
        assert_eq!(outline.last(), Some(&20));
    }

    #[test]
    fn curve_points_are_the_surface_at_each_curves_knot() {
        let curves = smooth_chain(28, 46, CurveShape::Uneven);
        let options = SolverOptions::default().with_knots(Knots::chord(&curves));
        let mo = MeshOptions::default().with_grid(13, 17);
        let mut mesher = Mesher::new(28, 46, &options, &mo).unwrap();
        let mut points = Vec::new();
        mesher.curve_points(&mut points);
        assert_eq!(points, vec![[0.0; 3]; 28 * 17], "before any mesh");
        let mesh = mesher.mesh(&curves).unwrap();
        let surface = Surface::new(&curves, &options).unwrap();
        mesher.curve_points(&mut points);
        assert_eq!(points.len(), 28 * 17);
        for c in 0..28 {
            // Curve c is knot l of patch p (the last knot of the patch below
            // for a shared curve: the same point).
            let (p, l) = if c == 27 { (8, 3) } else { (c / 3, c % 3) };
            for j in 0..17 {
                let want = surface.eval(p, options.patch_knots(p)[l], mo.v_at(j)).position.as_vec3();
                let got = Vec3::from(points[c * 17 + j]);
                assert!((got - want).abs().max_element() < 1e-5, "curve {c}, v_{j}: {got} vs {want}");
            }
        }
        // Every curve is a row of the mesh (to rounding): the rows are even
        // in the chart, which puts the curves at the thirds.
        for j in 0..17 {
            for (c, p, i) in [(3, 1, 0), (4, 1, 4), (5, 1, 8)] {
                let row = Vec3::from(mesh.positions()[mesh.vertex(p, i, j)]);
                assert!((Vec3::from(points[c * 17 + j]) - row).abs().max_element() < 1e-5, "curve {c}");
            }
        }
    }

    #[test]
    fn normals_are_unit_and_continuous_across_joins() {
        let mo = MeshOptions::default();
        for (curves, options) in every_configuration(28) {
            let (mesh, surface) = mesh_with(&curves, &options, &mo);
            for n in mesh.normals() {
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-5, "normal length {len}");
            }
            // At a join the normal is the normalised sum of the two patches'
            // own; at sixth order the two are one.
            let mut fold = 0.0f64;
            for p in 0..8 {
                for j in [0, 20, 40] {
                    let v = mo.v_at(j);
                    let (below, above) = (surface.eval(p, 1.0, v).normal(), surface.eval(p + 1, 0.0, v).normal());
                    let got = mesh.normals()[mesh.vertex(p + 1, 0, j)];
                    assert_eq!(mesh.vertex(p + 1, 0, j), mesh.vertex(p, 30, j), "the shared row is welded");
                    assert!(angle(got, (below + above).normalize()) < 1e-3, "{options:?} join {p}: {got:?}");
                    fold = fold.max(below.angle_between(above).to_degrees());
                }
            }
            match options.order {
                Order::Fourth => assert!(fold > 5.0, "the wavy chain creases at fourth order ({fold}°)"),
                Order::Sixth => assert!(fold < 1e-6, "{options:?}: the two sides' normals part by {fold}°"),
            }
        }
    }

    #[test]
    fn join_creases_are_the_angle_of_the_fold() {
        let mut mesh =
            Mesher::new(7, 8, &SolverOptions::paper(), &MeshOptions::default().with_grid(3, 3)).unwrap().new_mesh();
        // Hand-worked: a plane does not fold; two planes meeting at a right
        // angle along the join fold by 90°.
        for r in 0..5 {
            for j in 0..3 {
                mesh.positions[r * 3 + j] = [j as f32, r as f32, 0.0];
            }
        }
        assert_eq!(mesh.join_creases(), vec![0.0; 3]);
        let mut bent = mesh;
        for r in 0..5 {
            for j in 0..3 {
                let (y, z) = if r <= 2 { (r as f32, 0.0) } else { (2.0, (r - 2) as f32) };
                bent.positions[r * 3 + j] = [j as f32, y, z];
            }
        }
        assert!(bent.join_creases().iter().all(|&a| (a - 90.0).abs() < 1e-4), "{:?}", bent.join_creases());
    }

    #[test]
    fn where_a_tangent_vanishes_the_normal_is_the_next_rows() {
        // Curves 18 and 20 laid onto 19 (from 1) over a span of samples, as
        // a closed eye lays its lids onto each other: the central tangent on
        // curve 19 vanishes there, and X_v × X_u with it.
        let mut curves = smooth_chain(28, 46, CurveShape::Wavy);
        let on = curves[18].samples().to_vec();
        for c in [17, 19] {
            let mut samples = curves[c].samples().to_vec();
            samples[4..14].copy_from_slice(&on[4..14]);
            curves[c] = BoundaryCurve::new(samples);
        }
        let mo = MeshOptions::default();
        // Central tangents on shared knots vanish where the curves meet
        // (C2's reach further and do not).
        let central = SolverOptions::default().with_knots(Knots::Shared).with_tangents(Tangents::Central);
        let (mesh, surface) = mesh_with(&curves, &central, &mo);
        let (p, nu) = (6, mo.nu);
        let tangents: Vec<f64> = (0..mo.nv).map(|j| surface.eval(p, 0.0, mo.v_at(j)).du.length()).collect();
        let longest = tangents.iter().fold(0.0f64, |a, &b| a.max(b));
        let mut replaced = 0;
        for (j, tangent) in tangents.into_iter().enumerate() {
            let v = mo.v_at(j);
            let n = mesh.normals()[mesh.vertex(p, 0, j)];
            let len = Vec3::from(n).length();
            assert!((len - 1.0).abs() < 1e-5, "column {j}: |n| = {len}");
            if tangent < VANISHING_TANGENT as f64 * longest {
                replaced += 1;
                // The one-sided limits, one grid step in on either side.
                let limit = (surface.eval(p, mo.u_at(1), v).normal()
                    + surface.eval(p - 1, mo.u_at(nu - 2), v).normal())
                .normalize();
                assert!(angle(n, limit) < 1e-3, "column {j}: {n:?} vs {limit}");
            } else {
                // A short X_u carries the f32 products' rounding, which
                // grows as 1 / |X_u|: 0.054° at 1.3e-4 of the longest.
                let own = surface.eval(p, 0.0, v).normal();
                assert!(angle(n, own) < 0.1, "column {j} keeps its own normal: {n:?} vs {own}");
            }
        }
        // The difference vanishes at the laid samples; between them, the
        // series and spline leave a little of it.
        assert!(replaced >= 2, "the test lays curves onto each other over {replaced} columns");
    }

    #[test]
    fn texture_coordinates_come_from_the_parameter_domain() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let (mesh, _) = mesh_of(&curves, &MeshOptions::default());
        let uv = |p, i, j| mesh.uvs()[mesh.vertex(p, i, j)];
        assert_eq!(uv(0, 0, 0), [0.0, 0.0]);
        assert_eq!(uv(8, 30, 40), [1.0, 1.0]);
        let [u, v] = uv(3, 15, 10);
        assert!((u - (3.0 + 0.5) / 9.0).abs() < 1e-6 && (v - 0.25).abs() < 1e-6, "{u} {v}");
    }

    #[test]
    fn triangles_cover_the_grid_once_and_face_the_normals() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let (mesh, _) = mesh_of(&curves, &MeshOptions::default().with_grid(5, 6));
        let rows = mesh.rows();
        assert_eq!(mesh.indices().len(), (rows - 1) * 5 * 6);
        assert!(mesh.indices().iter().all(|&i| (i as usize) < mesh.positions().len()));
        let p = |i: u32| glam::Vec3::from_array(mesh.positions()[i as usize]);
        let n = |i: u32| glam::Vec3::from_array(mesh.normals()[i as usize]);
        for t in mesh.indices().chunks(3) {
            let face = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
            assert!(face.dot(n(t[0]) + n(t[1]) + n(t[2])) > 0.0, "triangle {t:?} winds against its normals");
        }
    }

    #[test]
    fn a_failed_update_leaves_the_mesh_as_it_was() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let mut mesher =
            Mesher::new(28, 46, &SolverOptions::default().placed(&curves), &MeshOptions::default()).unwrap();
        let mut mesh = mesher.mesh(&curves).unwrap();
        let before = mesh.clone();
        let mut bad = curves.clone();
        bad[5] = BoundaryCurve::new(vec![DVec3::NAN; 46]);
        assert!(matches!(mesher.update(&bad, &mut mesh), Err(SolveError::NonFiniteSample { curve: 6, sample: 1, .. })));
        assert!(matches!(mesher.update(&curves[..10], &mut mesh), Err(SolveError::PlanMismatch { .. })));
        assert_eq!(mesh, before);
    }

    #[test]
    fn meshing_a_fit_is_meshing_its_curves_and_other_fits_are_refused() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let mut mesher =
            Mesher::new(28, 46, &SolverOptions::default().placed(&curves), &MeshOptions::default()).unwrap();
        let direct = mesher.mesh(&curves).unwrap();
        let mut mesh = mesher.new_mesh();
        mesher.update_fitted(&mesher.fit(&curves).unwrap(), &mut mesh).unwrap();
        assert_eq!(mesh, direct);
        let five = SolverOptions::default().with_modes(5).placed(&curves);
        let other = Mesher::new(28, 46, &five, &MeshOptions::default()).unwrap();
        let err = mesher.update_fitted(&other.fit(&curves).unwrap(), &mut mesh).unwrap_err();
        assert_eq!(err, SolveError::ModesMismatch { expected: 3, modes: 5 });
        let short =
            Mesher::new(10, 46, &SolverOptions::default().placed(&curves[..10]), &MeshOptions::default()).unwrap();
        let err = mesher.update_fitted(&short.fit(&curves[..10]).unwrap(), &mut mesh).unwrap_err();
        assert!(matches!(err, SolveError::PlanMismatch { curves: 10, .. }));
        assert_eq!(mesh, direct);
    }
}
