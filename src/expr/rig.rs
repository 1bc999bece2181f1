//! A face rigged for expressions: its neutral fit and every control's fit
//! delta, solved once, so that an expression costs a blend, not a solve.

use crate::expr::guard::Guard;
use crate::expr::{add_scaled, moved, zero, Control, Displacement, ExprError, Expression, Pose};
use crate::face::{FaceModel, CURVES, SAMPLES};
use crate::pde::{CurveFit, GridPlan, Mesh, MeshOptions, Mesher, SolveError, SolverOptions, SparseFit, SparseTable};

/// A neutral face with, for each control c, its displacement `D_c` and the
/// fit of that displacement `ΔF_c = F(neutral + D_c) − F(neutral)`.
///
/// The fit `F` (the curves' Fourier coefficients and residuals, from which
/// eq. 2's coefficients and the remainder follow linearly) is linear in the
/// curves, so a state with control weights `w_c` has the fit
/// `F(neutral) + Σ_c w_c ΔF_c`: [`Rig::update`] blends it and meshes it,
/// with no Fourier transform of the curves. The moved curves are still
/// summed and checked, so a state that the solver route refuses is refused
/// here too, and the mesh is left as it was.
#[derive(Clone, Debug)]
pub struct Rig {
    neutral: FaceModel,
    /// The options as asked for (the mesher's have the knots placed).
    options: SolverOptions,
    mesher: Mesher,
    neutral_fit: CurveFit,
    displacements: Vec<Displacement>,
    /// Each control's pose (the eyes' and the jaw's turns).
    poses: Vec<Pose>,
    /// Each control's fit, without the curves it leaves at rest.
    deltas: Vec<SparseFit>,
    blend: CurveFit,
    /// The quick pass of [`Rig::check`] (per set of controls, the checks
    /// their states could fail).
    guard: Guard,
}

impl Rig {
    /// Rigs `neutral` for meshes with these options: one fit per control.
    pub fn new(neutral: &FaceModel, options: &SolverOptions, mesh_options: &MeshOptions) -> Result<Self, SolveError> {
        let mesher = Mesher::new(CURVES, SAMPLES, &neutral.solver_options(options), mesh_options)?;
        let neutral_fit = mesher.fit(&neutral.boundary_curves())?;
        let (mut displacements, mut poses, mut deltas) = (Vec::new(), Vec::new(), Vec::new());
        for control in Control::all() {
            let (d, pose) = control.movement(neutral);
            // By linearity, F(neutral + D) − F(neutral) = F(D's own curves);
            // a control that moves no curve (a gaze) has a zero fit.
            let fit = if d.iter().flatten().all(|p| *p == glam::DVec3::ZERO) {
                let mut zero = neutral_fit.clone();
                zero.add_scaled(-1.0, &neutral_fit);
                zero
            } else {
                mesher.fit(&FaceModel::displacement_curves(&d))?
            };
            deltas.push(fit.sparse());
            displacements.push(d);
            poses.push(pose);
        }
        let blend = neutral_fit.clone();
        let guard = Guard::default();
        Ok(Self {
            neutral: neutral.clone(),
            options: options.clone(),
            mesher,
            neutral_fit,
            displacements,
            poses,
            deltas,
            blend,
            guard,
        })
    }

    /// The pose of a checked state: `Σ_c w_c P_c` (as [`Expression::pose`],
    /// from the stored poses).
    pub fn pose(&self, weights: &Weights) -> Pose {
        let mut pose = Pose::default();
        for &(control, w) in &weights.0 {
            pose.add_scaled(w, &self.poses[control.index()]);
        }
        pose
    }

    pub fn neutral(&self) -> &FaceModel {
        &self.neutral
    }

    /// The solver's options as asked for: [`Rig::mesher`]'s, before the
    /// knots were placed by the neutral face ([`FaceModel::solver_options`]).
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    pub fn mesher(&self) -> &Mesher {
        &self.mesher
    }

    /// The neutral face in `state`, checked (as [`Expression::apply`], from
    /// the stored displacements).
    pub fn face(&self, state: &Expression) -> Result<FaceModel, ExprError> {
        self.face_of(&state.weights())
    }

    fn face_of(&self, weights: &[(Control, f64)]) -> Result<FaceModel, ExprError> {
        let mut total = zero();
        for &(control, w) in weights {
            add_scaled(&mut total, w, &self.displacements[control.index()]);
        }
        moved(&self.neutral, &total)
    }

    /// Which of the 28 curves the controls of `state` with a non-zero
    /// weight move: those whose points some such control's displacement
    /// does not leave at rest.
    pub fn moved_curves(&self, state: &Expression) -> [bool; CURVES] {
        let mut moved = [false; CURVES];
        for (control, w) in state.weights() {
            if w == 0.0 {
                continue;
            }
            for (flag, curve) in moved.iter_mut().zip(&self.displacements[control.index()]) {
                *flag |= curve.iter().any(|d| *d != glam::DVec3::ZERO);
            }
        }
        moved
    }

    /// A new mesh of the face in `state`.
    pub fn mesh(&mut self, state: &Expression) -> Result<Mesh, ExprError> {
        let mut mesh = self.mesher.new_mesh();
        self.update(state, &mut mesh)?;
        Ok(mesh)
    }

    /// Rewrites `mesh` (made by [`Rig::mesher`]) with the face in `state`,
    /// by blending fits. On error, `mesh` is left as it was.
    pub fn update(&mut self, state: &Expression, mesh: &mut Mesh) -> Result<(), ExprError> {
        self.fit(state)?;
        self.mesh_fitted(mesh);
        Ok(())
    }

    /// Meshes the fit the last [`Rig::fit`], [`Rig::fit_checked`],
    /// [`Rig::update`] or [`Rig::mesh`] blended (the neutral fit before
    /// any) into `mesh` (one of this rig's shape): a state's mesh made
    /// later than its fit, when it is asked for.
    pub fn mesh_fitted(&mut self, mesh: &mut Mesh) {
        self.mesher.update_fitted(&self.blend, mesh).expect("the rig's fits match its mesher");
    }

    /// The fit of the face in `state`: the neutral fit plus each active
    /// control's fit delta times its weight.
    pub fn fit(&mut self, state: &Expression) -> Result<&CurveFit, ExprError> {
        let weights = self.check(state)?;
        Ok(self.fit_checked(&weights))
    }

    /// The control weights of `state`, once the face in it is checked as
    /// [`Rig::face`] checks it: all that [`Rig::fit_checked`] and
    /// [`TableRig::blend`] need, so a caller may check a state now and
    /// blend later. The same verdict and error as [`Rig::face`], mostly
    /// quicker: the rig keeps, for the last few sets of controls asked
    /// about, the few checks their states could fail (`guard.rs`), and runs
    /// the whole check only where one of those fails or none is known.
    pub fn check(&mut self, state: &Expression) -> Result<Weights, ExprError> {
        let weights = state.weights();
        if !self.guard.passes(&self.neutral, &self.displacements, &weights) {
            self.face_of(&weights)?;
        }
        Ok(Weights(weights))
    }

    /// Whether [`Rig::check`] passes `state` by its quick pass alone.
    #[cfg(test)]
    pub(crate) fn passes_quickly(&mut self, state: &Expression) -> bool {
        self.guard.passes(&self.neutral, &self.displacements, &state.weights())
    }

    /// [`Rig::fit`] of a state already checked.
    pub fn fit_checked(&mut self, weights: &Weights) -> &CurveFit {
        self.blend.assign(&self.neutral_fit);
        for &(control, w) in &weights.0 {
            self.blend.add_sparse(w, &self.deltas[control.index()]);
        }
        &self.blend
    }

    /// The rig's fits as fit tables of `plan`'s grid: what a reader of the
    /// grid (a shader) takes from a state, blended without the fits.
    ///
    /// # Panics
    /// If `plan` is not planned for this rig's chain and options.
    pub fn tables(&self, plan: &mut GridPlan) -> TableRig {
        let mut neutral = Vec::new();
        plan.write_fit(&self.neutral_fit, &mut neutral);
        let deltas = self.deltas.iter().map(|d| plan.sparse_table(&d.dense())).collect();
        TableRig { neutral, deltas }
    }
}

/// A state's control weights, from [`Rig::check`] (so its face was checked).
#[derive(Clone, Debug, PartialEq)]
pub struct Weights(Vec<(Control, f64)>);

/// A [`Rig`] as fit tables of one grid ([`GridPlan::write_fit`]'s layout):
/// the neutral table `T_0` and each control's `T_c`, the table of its fit
/// delta. The table is linear in the fit, so a state's is
/// `T_0 + Σ_c w_c T_c`, which is [`GridPlan::write_fit`] of
/// [`Rig::fit`] to f32 rounding, with no fit blended and no tangents
/// combined.
#[derive(Clone, Debug)]
pub struct TableRig {
    neutral: Vec<f32>,
    deltas: Vec<SparseTable>,
}

impl TableRig {
    /// The fit table of a checked state into `out`, reusing its storage.
    pub fn blend(&self, weights: &Weights, out: &mut Vec<f32>) {
        out.clone_from(&self.neutral);
        for &(control, w) in &weights.0 {
            self.deltas[control.index()].add_to(w as f32, out);
        }
    }
}
