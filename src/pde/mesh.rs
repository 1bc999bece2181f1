//! The surface on a tensor grid: positions, exact normals, texture
//! coordinates and triangles, for every patch at once.
//!
//! On the grid `u_i × v_j` of one patch, eq. 2 in cardinal form (see
//! [`Surface::eval`](crate::pde::Surface::eval)) separates into
//! `X(u_i, v_j) = Σ_k B[i][k] H[k][j]`: a table `B` of the u-functions at the
//! `u_i`, the same for every patch and every update, times a table `H` of the
//! v-parts of the patch's four curves at the `v_j`. So one coordinate of one
//! patch is one small dense matrix product, and so are `X_u` (with `B'`) and
//! `X_v` (with `H_v`). [`Mesher`] plans the tables once; [`Mesher::update`]
//! refits the curves and redoes the products, with no allocation.

use std::f64::consts::PI;

use glam::DVec3;

use crate::pde::basis::UBasis;
use crate::pde::fourier::{validate_curves, CurveSeries, SeriesPlan};
use crate::pde::spline::Stencil;
use crate::pde::surface::CURVES_PER_PATCH;
use crate::pde::{BoundaryCurve, MeshOptions, SolveError, SolverOptions};

/// A triangle mesh of a chain of patches, with shared rows welded.
///
/// The vertices form one grid of `rows() × nv`, rows climbing through the
/// patches (patch p's point `(u_i, v_j)` is vertex [`Mesh::vertex`]`(p, i, j)`,
/// and the last row of a patch is the first of the next). Normals there are
/// the normalised sum of both patches' normals, so they are continuous across
/// the join. Texture coordinates are `U = (p + u) / P` and `V = v / π`
/// (conventions §3, with p from 0). Triangles wind counter-clockwise seen
/// from the side the normals point to.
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

    /// An iterator over the unwelded points, patch by patch, each patch
    /// u-major then v: `P · nu · nv` welded-vertex indices.
    pub fn unwelded(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.patches)
            .flat_map(move |p| (0..self.nu).flat_map(move |i| (0..self.nv).map(move |j| self.vertex(p, i, j))))
    }
}

/// The plan and working storage for meshing a chain of curves again and
/// again (for example as an expression changes).
#[derive(Clone, Debug)]
pub struct Mesher {
    options: SolverOptions,
    mesh_options: MeshOptions,
    curves: usize,
    plan: SeriesPlan,
    /// Groups per curve, `N + 2`.
    groups: usize,
    /// `B` then `B'`: `2 nu` rows of `K = 4 (N + 2)` columns, column `l G + g`
    /// holding group g's cardinal function for curve l at `u_i`.
    basis: Vec<f64>,
    stencils: Vec<Stencil>,
    /// `(cos n v_j, sin n v_j)` at `[j N + n − 1]`.
    trig: Vec<(f64, f64)>,
    series: Vec<CurveSeries>,
    /// `H` of every curve: row `c G + g`, `3 nv` columns `[x_j…, y_j…, z_j…]`.
    h: Vec<f64>,
    /// `H_v`, laid out as `h`.
    hv: Vec<f64>,
    /// `[X; X_u]` of one patch: `2 nu` rows of `3 nv`.
    x_xu: Vec<f64>,
    /// `X_v` of one patch: `nu` rows of `3 nv`.
    xv: Vec<f64>,
    /// Unit normals of the last row of the previous patch.
    seam: Vec<DVec3>,
}

impl Mesher {
    /// Plans meshes of `curves` curves of `samples` samples each.
    pub fn new(
        curves: usize,
        samples: usize,
        options: &SolverOptions,
        mesh_options: &MeshOptions,
    ) -> Result<Self, SolveError> {
        if curves < 4 || (curves - 1) % 3 != 0 {
            return Err(SolveError::CurveCount { count: curves });
        }
        if samples < 4 || samples % 2 != 0 {
            return Err(SolveError::TooFewSamples { curve: 1, found: samples });
        }
        options.validate(samples)?;
        mesh_options.validate()?;
        let ubasis = UBasis::new(options.modes, options.a, options.u_knots)?;
        let (nu, nv, groups) = (mesh_options.nu, mesh_options.nv, ubasis.len());
        let k = CURVES_PER_PATCH * groups;
        let mut basis = vec![0.0; 2 * nu * k];
        for i in 0..nu {
            let u = mesh_options.u_at(i);
            for (g, group) in ubasis.groups().iter().enumerate() {
                let (psi, dpsi) = group.eval(u);
                for l in 0..CURVES_PER_PATCH {
                    basis[i * k + l * groups + g] = psi[l];
                    basis[(nu + i) * k + l * groups + g] = dpsi[l];
                }
            }
        }
        if basis.iter().any(|b| !b.is_finite()) {
            return Err(SolveError::BasisOverflow { rate: options.w() });
        }
        let vs: Vec<f64> = (0..nv).map(|j| mesh_options.v_at(j)).collect();
        let stencils = vs.iter().map(|&v| Stencil::at(v, samples)).collect();
        let trig = vs
            .iter()
            .flat_map(|&v| (1..=options.modes).map(move |n| (n as f64 * v).sin_cos()))
            .map(|(s, c)| (c, s))
            .collect();
        let row = 3 * nv;
        Ok(Self {
            options: options.clone(),
            mesh_options: mesh_options.clone(),
            curves,
            plan: SeriesPlan::new(samples, options.modes),
            groups,
            basis,
            stencils,
            trig,
            series: vec![CurveSeries::default(); curves],
            h: vec![0.0; curves * groups * row],
            hv: vec![0.0; curves * groups * row],
            x_xu: vec![0.0; 2 * nu * row],
            xv: vec![0.0; nu * row],
            seam: vec![DVec3::ZERO; nv],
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
        let (nu, nv) = (self.mesh_options.nu, self.mesh_options.nv);
        let patches = (self.curves - 1) / 3;
        let rows = patches * (nu - 1) + 1;
        let mut uvs = Vec::with_capacity(rows * nv);
        for r in 0..rows {
            let u_global = r as f64 / (nu - 1) as f64;
            for j in 0..nv {
                uvs.push([(u_global / patches as f64) as f32, (self.mesh_options.v_at(j) / PI) as f32]);
            }
        }
        let mut indices = Vec::with_capacity((rows - 1) * (nv - 1) * 6);
        for r in 0..rows - 1 {
            for j in 0..nv - 1 {
                let a = (r * nv + j) as u32;
                let (b, c, d) = (a + 1, a + 1 + nv as u32, a + nv as u32);
                indices.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        Mesh {
            patches,
            nu,
            nv,
            positions: vec![[0.0; 3]; rows * nv],
            normals: vec![[0.0; 3]; rows * nv],
            uvs,
            indices,
        }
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
    pub fn update(&mut self, curves: &[BoundaryCurve], mesh: &mut Mesh) -> Result<(), SolveError> {
        let samples = validate_curves(curves)?;
        if curves.len() != self.curves || samples != self.plan.samples() {
            return Err(SolveError::PlanMismatch {
                expected_curves: self.curves,
                expected_samples: self.plan.samples(),
                curves: curves.len(),
                samples,
            });
        }
        assert_eq!(
            (mesh.nu, mesh.nv, mesh.positions.len()),
            (self.mesh_options.nu, self.mesh_options.nv, self.new_mesh_len()),
            "the mesh was not made by this mesher"
        );
        for (c, curve) in curves.iter().enumerate() {
            self.plan.fit_into(curve, &mut self.series[c]);
            self.fill_v_tables(c);
        }
        for p in 0..mesh.patches {
            self.products(p);
            self.write_patch(p, mesh);
        }
        Ok(())
    }

    fn new_mesh_len(&self) -> usize {
        ((self.curves - 1) / 3 * (self.mesh_options.nu - 1) + 1) * self.mesh_options.nv
    }

    /// Fills the rows of `H` and `H_v` of curve c from its series: group 0
    /// the mean, group n `a_n cos nv + b_n sin nv`, the last group the
    /// Catmull–Rom residual `d(v)`.
    fn fill_v_tables(&mut self, c: usize) {
        let (nv, modes, groups) = (self.mesh_options.nv, self.options.modes, self.groups);
        let row = 3 * nv;
        let series = &self.series[c];
        let base = c * groups * row;
        let (h, hv) = (&mut self.h[base..base + groups * row], &mut self.hv[base..base + groups * row]);
        for j in 0..nv {
            let put = |table: &mut [f64], g: usize, value: DVec3| {
                for (axis, x) in value.to_array().into_iter().enumerate() {
                    table[g * row + axis * nv + j] = x;
                }
            };
            put(h, 0, series.mean);
            put(hv, 0, DVec3::ZERO);
            for n in 1..=modes {
                let (cos, sin) = self.trig[j * modes + n - 1];
                let (a, b) = (series.cos[n - 1], series.sin[n - 1]);
                put(h, n, a * cos + b * sin);
                put(hv, n, (b * cos - a * sin) * n as f64);
            }
            let (d, dd) = self.stencils[j].apply(&series.residual);
            put(h, modes + 1, d);
            put(hv, modes + 1, dd);
        }
    }

    /// `[X; X_u] = [B; B'] H_p` and `X_v = B H_{v,p}` for patch p, whose rows
    /// of `H` are those of curves `3p .. 3p + 3`, contiguous.
    fn products(&mut self, p: usize) {
        let (nu, row) = (self.mesh_options.nu, 3 * self.mesh_options.nv);
        let k = CURVES_PER_PATCH * self.groups;
        let start = 3 * p * self.groups * row;
        let (h, hv) = (&self.h[start..start + k * row], &self.hv[start..start + k * row]);
        assert!(self.basis.len() == 2 * nu * k && self.x_xu.len() == 2 * nu * row && self.xv.len() == nu * row);
        // SAFETY: each matrix is a dense row-major slice whose length was
        // checked just above against the dimensions and strides passed.
        unsafe {
            matrixmultiply::dgemm(
                2 * nu,
                k,
                row,
                1.0,
                self.basis.as_ptr(),
                k as isize,
                1,
                h.as_ptr(),
                row as isize,
                1,
                0.0,
                self.x_xu.as_mut_ptr(),
                row as isize,
                1,
            );
            matrixmultiply::dgemm(
                nu,
                k,
                row,
                1.0,
                self.basis.as_ptr(),
                k as isize,
                1,
                hv.as_ptr(),
                row as isize,
                1,
                0.0,
                self.xv.as_mut_ptr(),
                row as isize,
                1,
            );
        }
    }

    /// Copies patch p's products into the welded mesh, with unit normals
    /// `X_v × X_u`, averaged with the previous patch's on the shared row.
    fn write_patch(&mut self, p: usize, mesh: &mut Mesh) {
        let (nu, nv) = (self.mesh_options.nu, self.mesh_options.nv);
        let row = 3 * nv;
        let last_patch = p + 1 == mesh.patches;
        for i in 0..nu {
            let (x, xu, xv) = (
                &self.x_xu[i * row..(i + 1) * row],
                &self.x_xu[(nu + i) * row..(nu + i + 1) * row],
                &self.xv[i * row..(i + 1) * row],
            );
            let first = mesh.vertex(p, i, 0);
            let joins_previous = i == 0 && p > 0;
            let joins_next = i == nu - 1 && !last_patch;
            for j in 0..nv {
                let du = DVec3::new(xu[j], xu[nv + j], xu[2 * nv + j]);
                let dv = DVec3::new(xv[j], xv[nv + j], xv[2 * nv + j]);
                let mut n = dv.cross(du).normalize_or_zero();
                if joins_next {
                    self.seam[j] = n;
                    continue;
                }
                if joins_previous {
                    n = (n + self.seam[j]).normalize_or_zero();
                }
                let v = first + j;
                mesh.positions[v] = [x[j] as f32, x[nv + j] as f32, x[2 * nv + j] as f32];
                mesh.normals[v] = n.as_vec3().to_array();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::test_curves::{smooth_chain, CurveShape};
    use crate::pde::Surface;

    fn mesh_of(curves: &[BoundaryCurve], mesh_options: &MeshOptions) -> (Mesh, Surface) {
        let options = SolverOptions::default();
        let mut mesher = Mesher::new(curves.len(), 46, &options, mesh_options).unwrap();
        (mesher.mesh(curves).unwrap(), Surface::new(curves, &options).unwrap())
    }

    #[test]
    fn the_grid_products_match_point_evaluation() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let mo = MeshOptions::default().with_grid(13, 17);
        let (mesh, surface) = mesh_of(&curves, &mo);
        assert_eq!(mesh.positions().len(), (9 * 12 + 1) * 17);
        for p in 0..9 {
            for i in 0..13 {
                for j in 0..17 {
                    let point = surface.eval(p, mo.u_at(i), mo.v_at(j));
                    let got = mesh.positions()[mesh.vertex(p, i, j)];
                    let want = point.position.as_vec3().to_array();
                    let err = (0..3).map(|a| (got[a] - want[a]).abs()).fold(0.0, f32::max);
                    assert!(err < 1e-5, "p{p} ({i},{j}): {got:?} vs {want:?}");
                    let inner = i != 0 && i != 12;
                    if inner {
                        let n = mesh.normals()[mesh.vertex(p, i, j)];
                        let want = point.normal().as_vec3().to_array();
                        let err = (0..3).map(|a| (n[a] - want[a]).abs()).fold(0.0, f32::max);
                        assert!(err < 1e-5, "normal p{p} ({i},{j}): {n:?} vs {want:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn normals_are_unit_and_continuous_across_joins() {
        let curves = smooth_chain(28, 46, CurveShape::Wavy);
        let (mesh, surface) = mesh_of(&curves, &MeshOptions::default());
        for n in mesh.normals() {
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-5, "normal length {len}");
        }
        // At a join the normal is the normalised sum of the two patches' own.
        let mo = MeshOptions::default();
        for p in 0..8 {
            for j in [0, 20, 40] {
                let v = mo.v_at(j);
                let want = (surface.eval(p, 1.0, v).normal() + surface.eval(p + 1, 0.0, v).normal()).normalize();
                let got = mesh.normals()[mesh.vertex(p + 1, 0, j)];
                assert_eq!(mesh.vertex(p + 1, 0, j), mesh.vertex(p, 30, j), "the shared row is welded");
                let err = (0..3).map(|a| (got[a] - want.as_vec3()[a]).abs()).fold(0.0, f32::max);
                assert!(err < 1e-5, "join {p}: {got:?} vs {want}");
            }
        }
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
        let mut mesher = Mesher::new(28, 46, &SolverOptions::default(), &MeshOptions::default()).unwrap();
        let mut mesh = mesher.mesh(&curves).unwrap();
        let before = mesh.clone();
        let mut bad = curves.clone();
        bad[5] = BoundaryCurve::new(vec![DVec3::NAN; 46]);
        assert!(matches!(mesher.update(&bad, &mut mesh), Err(SolveError::NonFiniteSample { curve: 6, sample: 1, .. })));
        assert!(matches!(mesher.update(&curves[..10], &mut mesh), Err(SolveError::PlanMismatch { .. })));
        assert_eq!(mesh, before);
    }
}
