//! Options of the solve and of the mesh, with their documented defaults.

use std::f64::consts::PI;

use glam::DVec3;

use crate::pde::SolveError;

/// Default order of the PDE: the sixth, whose joins are tangent-continuous
/// (chosen by measurement: README, "Choosing the method's options"). The
/// paper's fourth order is [`SolverOptions::paper`].
pub const DEFAULT_ORDER: Order = Order::Sixth;
/// Default way of estimating the tangents of the sixth order: those that
/// make the joins C2 (chosen by measurement, as [`DEFAULT_ORDER`]: the
/// fewest creases and bands on both built-in faces).
pub const DEFAULT_TANGENTS: Tangents = Tangents::C2;
/// Default number of Fourier modes N in eq. 2 (the paper's N = 3).
pub const DEFAULT_MODES: usize = 3;
/// Default smoothing parameter a of eq. 1: 0.5 (chosen by measurement, as
/// [`DEFAULT_ORDER`]; the paper uses a ≥ 1, and its configuration a = 1).
pub const DEFAULT_A: f64 = 0.5;
/// Default u-positions at which a patch meets its four curves (conventions §3).
pub const DEFAULT_U_KNOTS: [f64; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
/// Default mesh points per patch along u (the paper's 31).
pub const DEFAULT_NU: usize = 31;
/// Default mesh points per patch along v (the paper's 41).
pub const DEFAULT_NV: usize = 41;
/// Default v-range of the mesh: the face half of the closed curves.
pub const DEFAULT_V_RANGE: [f64; 2] = [0.0, PI];
/// Largest accepted `nu` or `nv`. A bound, so that a typo cannot ask for
/// gigabytes; 4097 points along a patch is already far past any display.
pub const MAX_GRID: usize = 4097;
/// Largest accepted `nu × nv`, points per patch: 512 × 512. The nine
/// patches' mesh then has 2.36 million vertices, about 130 MB with its
/// triangles (56 bytes a vertex); `pdeface mesh` writes it in about 2 s
/// and 250 MB (a 320 MB JSON or 550 MB OBJ file), and the widget's wasm
/// holds it well within its 4 GB. (4097² points per patch, the old bound,
/// took over 20 s and 9 GB, and trapped the widget.)
pub const MAX_GRID_POINTS: usize = 512 * 512;

/// The order of the PDE of every patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Order {
    /// Eq. 1 as printed, `(∂²/∂u² + a² ∂²/∂v²)² X = 0`: four conditions
    /// per patch, its four curves as positions. Neighbouring patches share
    /// a curve, so the surface is continuous (C0), but nothing ties the
    /// slope of one patch to the next: it creases at every join.
    Fourth,
    /// The sixth-order form `(∂²/∂u² + a² ∂²/∂v²)³ X = 0` (conventions §3,
    /// "Smooth joins"; Zhang & You 2004, cited by the paper): six
    /// conditions per patch, its four curves as positions and `X_u` at
    /// u = 0 and u = 1 from one tangent per shared curve ([`Tangents`]),
    /// so that neighbouring patches have the same `X_u` on their shared
    /// curve: tangent-continuous (C1) joins.
    Sixth,
}

impl Order {
    /// The order as a number: 4 or 6.
    pub fn number(self) -> u32 {
        match self {
            Order::Fourth => 4,
            Order::Sixth => 6,
        }
    }

    /// The order of number `n`, if it is 4 or 6.
    pub fn from_number(n: u32) -> Option<Self> {
        match n {
            4 => Some(Order::Fourth),
            6 => Some(Order::Sixth),
            _ => None,
        }
    }

    /// Conditions per patch, which is the number of u-functions per term
    /// of eq. 2: four or six.
    pub fn conditions(self) -> usize {
        self.number() as usize
    }
}

impl std::fmt::Display for Order {
    /// The order's number, as [`Order::from_str`](std::str::FromStr) reads it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.number())
    }
}

impl TryFrom<u32> for Order {
    type Error = SolveError;

    /// The order of number `n`, or [`SolveError::UnknownOrder`].
    fn try_from(n: u32) -> Result<Self, SolveError> {
        Order::from_number(n).ok_or_else(|| SolveError::UnknownOrder { given: n.to_string() })
    }
}

impl std::str::FromStr for Order {
    type Err = SolveError;

    /// "4" or "6"; anything else is [`SolveError::UnknownOrder`].
    fn from_str(text: &str) -> Result<Self, SolveError> {
        text.parse().ok().and_then(Order::from_number).ok_or_else(|| SolveError::UnknownOrder { given: text.into() })
    }
}

/// How the sixth order's tangent `X_u` at each shared curve is estimated
/// from the curves (ours: the paper's method has no tangents). Every
/// scheme is linear in the curves, so the fit of a blend of faces is
/// still the blend of their fits. The tangent is taken in the chain's
/// parameter, in which curve c of patch p sits at `t = p + u_k` (so it is
/// `X_u` in the u of either patch that shares the curve).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tangents {
    /// The derivative of the parabola through the curve and its two
    /// neighbours (a central difference for even knots), and at the first
    /// and last curve through the curve and the next two inwards.
    Central,
    /// The derivative of the natural C2 cubic spline, in t, through all
    /// the curves of the chain.
    Spline,
    /// The tangents for which the surface is C2 across every join: each
    /// group of u-functions (mode 0, each mode n, the remainder) takes the
    /// tangents that give its term the same `X_uu` on both sides of each
    /// shared curve, a tridiagonal system in the tangents like the
    /// spline's; the first and last as [`Tangents::Central`]'s.
    C2,
}

impl Tangents {
    /// The scheme's name, as the CLI and the JS API spell it.
    pub fn name(self) -> &'static str {
        match self {
            Tangents::Central => "central",
            Tangents::Spline => "spline",
            Tangents::C2 => "c2",
        }
    }

    /// The scheme called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        [Tangents::Central, Tangents::Spline, Tangents::C2].into_iter().find(|t| t.name() == name)
    }
}

impl std::fmt::Display for Tangents {
    /// The scheme's name, as [`Tangents::from_str`](std::str::FromStr) reads it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Tangents {
    type Err = SolveError;

    /// The scheme called `text` exactly, or [`SolveError::UnknownTangents`].
    fn from_str(text: &str) -> Result<Self, SolveError> {
        Tangents::from_name(text).ok_or_else(|| SolveError::UnknownTangents { given: text.into() })
    }
}

/// Options of the Bloor–Wilson solve (conventions §3, eqs. 1–6).
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// The order of the PDE: [`Order::Fourth`] (eq. 1 as printed) or
    /// [`Order::Sixth`] (tangent-continuous joins). Default [`DEFAULT_ORDER`]
    /// (sixth).
    pub order: Order,
    /// At sixth order, how the tangent at each shared curve is estimated.
    /// Default [`DEFAULT_TANGENTS`] (C2). The fourth order has no
    /// tangents and ignores it.
    pub tangents: Tangents,
    /// Fourier modes N of eq. 2. Default [`DEFAULT_MODES`] (3). Must satisfy
    /// `N < S / 2` for curves of `S` samples, so that every mode is resolved
    /// below the Nyquist frequency of the samples.
    pub modes: usize,
    /// The parameter a of eq. 1, which sets the decay rate `a n` of mode n in
    /// eqs. 4–5 and `w = a (N + 1)` of eq. 6. Default [`DEFAULT_A`] (0.5). Any
    /// finite a > 0 is valid here; a mesher takes a up to where the surface
    /// would overshoot its curves a hundredfold (see
    /// [`MAX_OVERSHOOT`](crate::pde::MAX_OVERSHOOT): a ≤ 5.75 at N = 3, order 4;
    /// 7.33 at order 6). The paper uses a ≥ 1. Small a costs
    /// digits: as `a n → 0` a group's exponentials merge and its system
    /// grows ill-conditioned (at sixth order its conditions are met to 2e-11
    /// at `a n` = 0.5, 4e-10 at 0.25, 6e-8 at 0.1).
    pub a: f64,
    /// The u-positions at which a patch meets its four curves. Default
    /// [`DEFAULT_U_KNOTS`] (0, 1/3, 2/3, 1). The first must be 0 and the last 1,
    /// so that neighbouring patches meet on their shared curve; the inner two
    /// must lie strictly between, in order.
    pub u_knots: [f64; 4],
    /// Whether every patch meets its curves at `u_knots` and shares `X_u`
    /// with its neighbours ([`Knots::Shared`], the default), or each patch
    /// has knots and a length of its own ([`Knots::PerPatch`]).
    pub knots: Knots,
}

/// Where each patch of a chain meets its four curves, and how much of the
/// chain's parameter it spans (conventions §3: the project's to choose per
/// patch, fixed per model).
///
/// The chain's parameter t runs through the patches, patch p from
/// `t_p = Σ_{q<p} L_q` to `t_p + L_p`, with its curves at
/// `t_p + L_p k_{p,l}`; a patch's own parameter is `u = (t − t_p) / L_p`.
/// At sixth order the tangent `T = X_t` of each shared curve is estimated
/// in t, and each patch takes it as `X_u = L_p T`: the two patches' `X_u`
/// point the same way at a join with lengths in the ratio of theirs (G1).
/// Both stay fixed as the curves move, so the surface stays linear in them.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Knots {
    /// Every patch at the options' `u_knots`, one unit of t long: the
    /// patches share `X_u` (C1 in t). The paper's configuration.
    Shared,
    /// By the centripetal parameter of the chain's reference curves (for a
    /// face, its neutral face: [`Knots::centripetal`]), placed by
    /// [`SolverOptions::placed`] before a plan is made. The default (chosen
    /// by measurement: README, "Choosing the method's options").
    #[default]
    Centripetal,
    /// By the chord lengths of the chain's reference curves
    /// ([`Knots::chord`]), placed as [`Knots::Centripetal`] is.
    Chord,
    /// Patch p at `knots[p]`, `lengths[p]` long.
    PerPatch { knots: Vec<[f64; 4]>, lengths: Vec<f64> },
}

impl Knots {
    /// The knots of a chain by its chord lengths: the length between
    /// neighbouring curves is the mean distance between their samples
    /// ([`chain_gaps`]; each at least a thousandth of the chain's mean, so
    /// that curves that touch still get distinct knots); patch p's knots
    /// are its curves' cumulative lengths over its own, and its length is
    /// its own over the patches' mean (so that t has the size of the
    /// patches' count). For `3 P + 1` curves of equal sample counts (see
    /// [`validate_curves`](crate::pde::validate_curves)).
    pub fn chord(curves: &[crate::pde::BoundaryCurve]) -> Knots {
        Knots::from_gaps(&chain_gaps(curves), |g| g)
    }

    /// As [`Knots::chord`], by the square root of each length: the
    /// centripetal parameter of spline interpolation.
    pub fn centripetal(curves: &[crate::pde::BoundaryCurve]) -> Knots {
        Knots::from_gaps(&chain_gaps(curves), f64::sqrt)
    }

    /// The knots this placement ([`Knots::Centripetal`] or [`Knots::Chord`])
    /// gives a chain whose neighbouring curves are `gaps` apart
    /// ([`chain_gaps`]); `None` for knots shared or given.
    pub fn place(&self, gaps: &[f64]) -> Option<Knots> {
        match self {
            Knots::Centripetal => Some(Knots::from_gaps(gaps, f64::sqrt)),
            Knots::Chord => Some(Knots::from_gaps(gaps, |g| g)),
            Knots::Shared | Knots::PerPatch { .. } => None,
        }
    }

    /// The knots by the lengths `measure` makes of `gaps` (`3 P` of them).
    fn from_gaps(gaps: &[f64], measure: fn(f64) -> f64) -> Knots {
        let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
        let gaps: Vec<f64> = gaps.iter().map(|g| measure(g.max(1e-3 * mean))).collect();
        let totals: Vec<f64> = gaps.chunks_exact(3).map(|g| g.iter().sum()).collect();
        let patch_mean = totals.iter().sum::<f64>() / totals.len().max(1) as f64;
        let knots = gaps.chunks_exact(3).zip(&totals).map(|(g, t)| [0.0, g[0] / t, (g[0] + g[1]) / t, 1.0]).collect();
        Knots::PerPatch { knots, lengths: totals.iter().map(|t| t / patch_mean).collect() }
    }
}

impl Knots {
    /// The placements by name, as the CLI and the JS API take them.
    pub const NAMES: [&'static str; 3] = ["centripetal", "chord", "shared"];

    /// The placement called `name` exactly: "centripetal", "chord" or "shared".
    pub fn from_name(name: &str) -> Option<Knots> {
        match name {
            "centripetal" => Some(Knots::Centripetal),
            "chord" => Some(Knots::Chord),
            "shared" => Some(Knots::Shared),
            _ => None,
        }
    }

    /// The placement's name: "centripetal", "chord", "shared", or "given"
    /// for knots given patch by patch.
    pub fn name(&self) -> &'static str {
        match self {
            Knots::Centripetal => "centripetal",
            Knots::Chord => "chord",
            Knots::Shared => "shared",
            Knots::PerPatch { .. } => "given",
        }
    }
}

impl std::str::FromStr for Knots {
    type Err = SolveError;

    /// The placement called `text` exactly, or [`SolveError::UnknownKnots`].
    fn from_str(text: &str) -> Result<Self, SolveError> {
        Knots::from_name(text).ok_or_else(|| SolveError::UnknownKnots { given: text.into() })
    }
}

/// The distance between each pair of neighbouring curves of a chain: the
/// mean distance between their samples of the same index. Curves are
/// anything that is a slice of samples (a [`BoundaryCurve`](crate::pde::BoundaryCurve),
/// an array of points).
pub fn chain_gaps<C: AsRef<[DVec3]>>(curves: &[C]) -> Vec<f64> {
    curves
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].as_ref(), w[1].as_ref());
            a.iter().zip(b).map(|(a, b)| (*b - *a).length()).sum::<f64>() / a.len().max(1) as f64
        })
        .collect()
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            order: DEFAULT_ORDER,
            tangents: DEFAULT_TANGENTS,
            modes: DEFAULT_MODES,
            a: DEFAULT_A,
            u_knots: DEFAULT_U_KNOTS,
            knots: Knots::Centripetal,
        }
    }
}

impl SolverOptions {
    /// The paper's configuration (conventions §3): eq. 1 as printed, at
    /// order 4, with a = 1, N = 3 and the default knots. Always reachable,
    /// whatever the defaults are.
    pub fn paper() -> Self {
        Self { order: Order::Fourth, a: 1.0, knots: Knots::Shared, ..Self::default() }
    }

    /// These options with the knots placed for the chain whose reference
    /// curves are `reference` (for a face, its neutral face): at
    /// [`Knots::Centripetal`] or [`Knots::Chord`] theirs, otherwise as
    /// they are. Every state of the chain is then solved on the same knots,
    /// so the surface stays linear in its curves.
    pub fn placed(&self, reference: &[crate::pde::BoundaryCurve]) -> Self {
        match self.knots.place(&chain_gaps(reference)) {
            Some(knots) => self.clone().with_knots(knots),
            None => self.clone(),
        }
    }

    /// These options at `order`.
    pub fn with_order(mut self, order: Order) -> Self {
        self.order = order;
        self
    }

    /// These options with the sixth order's tangents estimated by `tangents`.
    pub fn with_tangents(mut self, tangents: Tangents) -> Self {
        self.tangents = tangents;
        self
    }

    /// These options with `modes` Fourier modes.
    pub fn with_modes(mut self, modes: usize) -> Self {
        self.modes = modes;
        self
    }

    /// These options with the PDE parameter `a`.
    pub fn with_a(mut self, a: f64) -> Self {
        self.a = a;
        self
    }

    /// These options with the given u-positions of the four curves.
    pub fn with_u_knots(mut self, u_knots: [f64; 4]) -> Self {
        self.u_knots = u_knots;
        self
    }

    /// These options with each patch's knots and length `knots`.
    pub fn with_knots(mut self, knots: Knots) -> Self {
        self.knots = knots;
        self
    }

    /// Patch p's own knots and length, `None` at [`Knots::Shared`].
    ///
    /// # Panics
    /// At [`Knots::Centripetal`] or [`Knots::Chord`], not yet
    /// [`placed`](SolverOptions::placed).
    fn own(&self, p: usize) -> Option<([f64; 4], f64)> {
        match &self.knots {
            Knots::Shared => None,
            Knots::Centripetal | Knots::Chord => panic!("the knots are not placed"),
            Knots::PerPatch { knots, lengths } => Some((knots[p], lengths[p])),
        }
    }

    /// Patch p's knots, `[0, u1, u2, 1]`.
    ///
    /// # Panics
    /// At knots not yet [`placed`](SolverOptions::placed).
    pub fn patch_knots(&self, p: usize) -> [f64; 4] {
        self.own(p).map_or(self.u_knots, |(knots, _)| knots)
    }

    /// Patch p's length `L_p` in the chain's parameter.
    pub fn patch_length(&self, p: usize) -> f64 {
        self.own(p).map_or(1.0, |(_, length)| length)
    }

    /// Patch p's own u at its chart's `chart_u`: the map, linear between
    /// knots, that takes the options' `u_knots` to the patch's knots. A
    /// mesh's rows and texture coordinates are even in the chart (so the
    /// texture and every feature placed in (U, V) keep their places on the
    /// curves whatever the knots); the PDE is solved in u. The identity at
    /// [`Knots::Shared`].
    pub fn local_u(&self, p: usize, chart_u: f64) -> f64 {
        self.own(p).map_or(chart_u, |(knots, _)| piecewise(&self.u_knots, &knots, chart_u))
    }

    /// The chart's u of patch p's own `u`: [`SolverOptions::local_u`]'s inverse.
    pub fn chart_u(&self, p: usize, u: f64) -> f64 {
        self.own(p).map_or(u, |(knots, _)| piecewise(&knots, &self.u_knots, u))
    }

    /// The decay rate of the remainder term, `w = a (N + 1)` (below eq. 6).
    pub fn w(&self) -> f64 {
        self.a * (self.modes as f64 + 1.0)
    }

    /// Checks the options for curves of `samples` samples each.
    pub fn validate(&self, samples: usize) -> Result<(), SolveError> {
        let max = (samples / 2).saturating_sub(1);
        if self.modes > max {
            return Err(SolveError::ModesOutOfRange { modes: self.modes, max, samples });
        }
        if !(self.a.is_finite() && self.a > 0.0) {
            return Err(SolveError::InvalidA { a: self.a });
        }
        if !valid_knots(self.u_knots) {
            return Err(SolveError::InvalidUKnots { u_knots: self.u_knots });
        }
        if let Knots::PerPatch { knots, lengths } = &self.knots {
            for (p, (&k, &length)) in knots.iter().zip(lengths).enumerate() {
                if !(valid_knots(k) && length.is_finite() && length > 0.0) {
                    return Err(SolveError::InvalidPatchKnots { patch: p + 1, u_knots: k, length });
                }
            }
        }
        Ok(())
    }

    /// Checks the options for a chain of `patches` patches of curves of
    /// `samples` samples each.
    pub fn validate_chain(&self, patches: usize, samples: usize) -> Result<(), SolveError> {
        self.validate(samples)?;
        match &self.knots {
            Knots::PerPatch { knots, lengths } if knots.len() != patches || lengths.len() != patches => {
                Err(SolveError::PatchKnotsCount { knots: knots.len(), lengths: lengths.len(), patches })
            }
            Knots::Centripetal | Knots::Chord => Err(SolveError::UnplacedKnots),
            _ => Ok(()),
        }
    }
}

/// `[0, u1, u2, 1]` with `0 < u1 < u2 < 1`.
fn valid_knots(k: [f64; 4]) -> bool {
    let ordered = k.iter().all(|x| x.is_finite()) && k[0] < k[1] && k[1] < k[2] && k[2] < k[3];
    ordered && k[0] == 0.0 && k[3] == 1.0
}

/// x mapped by the function, linear between knots, that takes `from[l]` to
/// `to[l]` (both valid knots); exact at the knots.
fn piecewise(from: &[f64; 4], to: &[f64; 4], x: f64) -> f64 {
    if let Some(k) = from.iter().position(|&f| f == x) {
        return to[k];
    }
    let l = (1..3).take_while(|&l| x >= from[l]).count();
    to[l] + (x - from[l]) * (to[l + 1] - to[l]) / (from[l + 1] - from[l])
}

/// Options of the mesh drawn on a solved surface (conventions §3, "Mesh").
#[derive(Clone, Debug, PartialEq)]
pub struct MeshOptions {
    /// Points per patch along u, evenly spaced on [0, 1], ends included.
    /// Default [`DEFAULT_NU`] (31); at least 2, at most [`MAX_GRID`], and
    /// `nu × nv` at most [`MAX_GRID_POINTS`].
    pub nu: usize,
    /// Points per patch along v, evenly spaced on `v_range`, ends included.
    /// Default [`DEFAULT_NV`] (41); at least 2, at most [`MAX_GRID`].
    pub nv: usize,
    /// The range of v that is meshed. Default [`DEFAULT_V_RANGE`] ([0, π]),
    /// the face half of each closed curve. Finite, increasing, and at most
    /// 2π long. The texture coordinate stays `V = v / π` whatever the range,
    /// so a texture baked for the face keeps its place.
    pub v_range: [f64; 2],
}

impl Default for MeshOptions {
    fn default() -> Self {
        Self { nu: DEFAULT_NU, nv: DEFAULT_NV, v_range: DEFAULT_V_RANGE }
    }
}

impl MeshOptions {
    /// These options with an `nu × nv` grid per patch.
    pub fn with_grid(mut self, nu: usize, nv: usize) -> Self {
        self.nu = nu;
        self.nv = nv;
        self
    }

    /// These options with the given v-range.
    pub fn with_v_range(mut self, v_range: [f64; 2]) -> Self {
        self.v_range = v_range;
        self
    }

    /// Checks the options.
    pub fn validate(&self) -> Result<(), SolveError> {
        let ok = |n: usize| (2..=MAX_GRID).contains(&n);
        if !ok(self.nu) || !ok(self.nv) || self.nu * self.nv > MAX_GRID_POINTS {
            return Err(SolveError::InvalidGrid { nu: self.nu, nv: self.nv, max: MAX_GRID, points: MAX_GRID_POINTS });
        }
        let [v0, v1] = self.v_range;
        if !(v0.is_finite() && v1.is_finite() && v0 < v1 && v1 - v0 <= 2.0 * PI + 1e-12) {
            return Err(SolveError::InvalidVRange { v_range: self.v_range });
        }
        Ok(())
    }

    /// The i-th of `nu` evenly spaced u-values on [0, 1].
    pub fn u_at(&self, i: usize) -> f64 {
        i as f64 / (self.nu - 1) as f64
    }

    /// The j-th of `nv` evenly spaced v-values on `v_range`.
    pub fn v_at(&self, j: usize) -> f64 {
        let [v0, v1] = self.v_range;
        v0 + (v1 - v0) * j as f64 / (self.nv - 1) as f64
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_defaults_and_the_papers_configuration() {
        let o = SolverOptions::default();
        assert_eq!((o.order, o.tangents, o.modes, o.a), (Order::Sixth, Tangents::C2, 3, 0.5));
        assert_eq!(o.u_knots, [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
        assert_eq!(o.w(), 2.0);
        let paper = SolverOptions::paper();
        assert_eq!((paper.order, paper.modes, paper.a, paper.u_knots), (Order::Fourth, 3, 1.0, o.u_knots));
        assert_eq!(paper.w(), 4.0);
        let m = MeshOptions::default();
        assert_eq!((m.nu, m.nv, m.v_range), (31, 41, [0.0, PI]));
        assert!(o.validate(46).is_ok() && paper.validate(46).is_ok() && m.validate().is_ok());
    }

    #[test]
    fn orders_and_tangent_schemes_have_names() {
        assert_eq!([Order::Fourth, Order::Sixth].map(Order::number), [4, 6]);
        assert_eq!((Order::from_number(6), Order::from_number(5)), (Some(Order::Sixth), None));
        assert_eq!(Order::Fourth.conditions(), 4);
        for t in [Tangents::Central, Tangents::Spline, Tangents::C2] {
            assert_eq!(Tangents::from_name(t.name()), Some(t));
        }
        assert_eq!(Tangents::from_name("Central"), None, "names are exact");
        // Read and written back as the CLI and the JS API spell them.
        assert_eq!(("6".parse::<Order>(), Order::Fourth.to_string()), (Ok(Order::Sixth), "4".into()));
        assert_eq!("5".parse::<Order>(), Err(SolveError::UnknownOrder { given: "5".into() }));
        assert_eq!(Order::try_from(7), Err(SolveError::UnknownOrder { given: "7".into() }));
        assert_eq!("spline".parse::<Tangents>().map(|t| t.to_string()), Ok("spline".into()));
        assert_eq!("linear".parse::<Tangents>(), Err(SolveError::UnknownTangents { given: "linear".into() }));
    }

    #[test]
    fn each_bad_option_has_its_own_error() {
        let o = SolverOptions::default();
        assert!(matches!(
            o.clone().with_modes(23).validate(46),
            Err(SolveError::ModesOutOfRange { modes: 23, max: 22, samples: 46 })
        ));
        assert!(o.clone().with_modes(22).validate(46).is_ok());
        for a in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(o.clone().with_a(a).validate(46), Err(SolveError::InvalidA { .. })), "a = {a}");
        }
        for k in [[0.0, 0.5, 0.5, 1.0], [0.1, 0.3, 0.6, 1.0], [0.0, 0.3, 0.6, 0.9], [0.0, f64::NAN, 0.6, 1.0]] {
            assert!(
                matches!(o.clone().with_u_knots(k).validate(46), Err(SolveError::InvalidUKnots { .. })),
                "knots {k:?}"
            );
        }
        let bad = |knots: [f64; 4], length: f64| Knots::PerPatch {
            knots: vec![DEFAULT_U_KNOTS, knots],
            lengths: vec![1.0, length],
        };
        for (k, length) in [([0.0, 0.5, 0.4, 1.0], 1.0), (DEFAULT_U_KNOTS, 0.0), (DEFAULT_U_KNOTS, f64::NAN)] {
            assert!(
                matches!(
                    o.clone().with_knots(bad(k, length)).validate(46),
                    Err(SolveError::InvalidPatchKnots { patch: 2, .. })
                ),
                "knots {k:?}, length {length}"
            );
        }
        let two = o.clone().with_knots(bad([0.0, 0.1, 0.35, 1.0], 1.6));
        assert!(two.validate_chain(2, 46).is_ok());
        assert_eq!(two.validate_chain(3, 46), Err(SolveError::PatchKnotsCount { knots: 2, lengths: 2, patches: 3 }));
        let m = MeshOptions::default();
        for (nu, nv) in [(1, 41), (31, 0), (MAX_GRID + 1, 2), (MAX_GRID, MAX_GRID), (513, 512)] {
            assert!(matches!(m.clone().with_grid(nu, nv).validate(), Err(SolveError::InvalidGrid { .. })));
        }
        for r in [[1.0, 1.0], [0.0, 7.0], [f64::NAN, 1.0], [2.0, 1.0]] {
            assert!(matches!(m.clone().with_v_range(r).validate(), Err(SolveError::InvalidVRange { .. })));
        }
    }

    #[test]
    fn the_chart_takes_the_thirds_to_each_patchs_knots() {
        let o = SolverOptions::default().with_knots(Knots::PerPatch {
            knots: vec![DEFAULT_U_KNOTS, [0.0, 0.1, 0.35, 1.0]],
            lengths: vec![1.0, 1.6],
        });
        for (chart, want) in
            [(0.0, 0.0), (1.0 / 3.0, 0.1), (0.5, 0.225), (2.0 / 3.0, 0.35), (5.0 / 6.0, 0.675), (1.0, 1.0)]
        {
            let u = o.local_u(1, chart);
            assert!((u - want).abs() < 1e-15, "chart {chart}: u {u}, not {want}");
            assert!((o.chart_u(1, u) - chart).abs() < 1e-15);
        }
        assert_eq!((o.local_u(1, 1.0 / 3.0), o.local_u(1, 1.0)), (0.1, 1.0), "exact at the knots");
        assert_eq!((o.local_u(0, 0.3), o.patch_length(1), o.patch_knots(1)[2]), (0.3, 1.6, 0.35));
        let shared = SolverOptions::default().with_knots(Knots::Shared).with_u_knots([0.0, 0.2, 0.5, 1.0]);
        assert_eq!((shared.local_u(4, 0.3), shared.chart_u(4, 0.3), shared.patch_length(4)), (0.3, 0.3, 1.0));
    }

    #[test]
    fn grid_ends_are_exact() {
        let m = MeshOptions::default();
        assert_eq!((m.u_at(0), m.u_at(30)), (0.0, 1.0));
        assert_eq!((m.v_at(0), m.v_at(40)), (0.0, PI));
    }
}
