//! The solver's errors: each names the input that was wrong.

/// Why a solve or a mesh could not be made. Curves and samples are numbered
/// from 1, as in the paper.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// `modes` is at or past the Nyquist limit of the samples.
    #[error("modes N = {modes} is out of range: curves of {samples} samples resolve at most N = {max}")]
    ModesOutOfRange { modes: usize, max: usize, samples: usize },
    /// The order of the PDE is neither 4 nor 6 (as given: a number or text).
    #[error("{given:?} is not an order of the PDE: it is 4 (eq. 1 as printed) or 6 (tangent-continuous joins)")]
    UnknownOrder { given: String },
    /// No tangent scheme has this name.
    #[error("{given:?} is not a tangent scheme: it is \"c2\", \"central\" or \"spline\"")]
    UnknownTangents { given: String },
    /// `a` is not a finite positive number.
    #[error("the PDE parameter a = {a} is invalid: it must be a finite number greater than 0")]
    InvalidA { a: f64 },
    /// The u-positions of the four curves are not `0 < u1 < u2 < 1` with the ends at 0 and 1.
    #[error("the u-positions {u_knots:?} are invalid: they must be [0, u1, u2, 1] with 0 < u1 < u2 < 1, so that neighbouring patches meet on their shared curve")]
    InvalidUKnots { u_knots: [f64; 4] },
    /// A patch's own knots or length (see [`crate::pde::Knots`]) are invalid.
    #[error("patch {patch}'s u-positions {u_knots:?} or length {length} are invalid: [0, u1, u2, 1] with 0 < u1 < u2 < 1, and a length > 0")]
    InvalidPatchKnots { patch: usize, u_knots: [f64; 4], length: f64 },
    /// Per-patch knots given for another number of patches.
    #[error("{knots} patches' knots and {lengths} lengths were given for a chain of {patches} patches")]
    PatchKnotsCount { knots: usize, lengths: usize, patches: usize },
    /// A plan was asked for at [`crate::pde::Knots::Centripetal`] or `Chord` before the knots were placed.
    #[error("the knots are not yet placed by the chain's neutral curves: see SolverOptions::placed")]
    UnplacedKnots,
    /// No knot placement has this name.
    #[error("{given:?} is not a placement of the knots: it is \"centripetal\", \"chord\" or \"shared\"")]
    UnknownKnots { given: String },
    /// `nu` or `nv` is below 2 or above the bound, or `nu × nv` is.
    #[error("the mesh grid {nu} × {nv} is invalid: each side must be between 2 and {max}, and nu × nv at most {points} points per patch (512 × 512)")]
    InvalidGrid { nu: usize, nv: usize, max: usize, points: usize },
    /// The v-range is not finite and increasing, or is longer than 2π.
    #[error("the v-range {v_range:?} is invalid: it must be finite, increasing and at most 2π long")]
    InvalidVRange { v_range: [f64; 2] },
    /// The number of curves is not `3 P + 1` for some P ≥ 1.
    #[error("{count} curves cannot form patches: a chain of P patches needs 3 P + 1 curves (4, 7, 10, …, 28, …)")]
    CurveCount { count: usize },
    /// A curve has too few samples for a Fourier series.
    #[error("curve {curve} has {found} samples: at least 4, and an even number, are needed")]
    TooFewSamples { curve: usize, found: usize },
    /// The curves do not all have the same number of samples.
    #[error("curve {curve} has {found} samples, but curve 1 has {expected}: all curves need the same count")]
    SampleCount { curve: usize, found: usize, expected: usize },
    /// A sample is NaN or infinite.
    #[error("curve {curve}, sample {sample} is not finite: {value:?}")]
    NonFiniteSample { curve: usize, sample: usize, value: [f64; 3] },
    /// A sample lies farther than [`crate::pde::MAX_SAMPLE`] from the origin
    /// along some axis.
    #[error("curve {curve}, sample {sample} is {value:?}, beyond ±1e6 on some axis: past that the surface's sums may overflow")]
    SampleOutOfRange { curve: usize, sample: usize, value: [f64; 3] },
    /// The curves span too little, absolutely or against their distance
    /// from the origin, for the mesh's f32 (see [`crate::pde::resolvable`]).
    #[error("the curves span {size:?} (their samples' bounding box, corner to corner), under 1e-6 or under 1e-3 of their largest coordinate {reach:?}: a mesh in f32 cannot resolve them")]
    Unresolved { size: f64, reach: f64 },
    /// The exponential basis could not be represented: `a n` is so large that
    /// the interpolating functions overflow between the curves.
    #[error("the exponential basis with decay rate {rate} cannot be represented in f64; lower a or N")]
    BasisOverflow { rate: f64 },
    /// One group's u-functions sum to more than [`crate::pde::MAX_OVERSHOOT`]
    /// on some row of the mesh (for a [`crate::pde::Surface`], anywhere in
    /// u): the surface would balloon far past its curves.
    #[error("with a = {a} and N = {modes} the surface would reach {} times its curves' size between them (at most 100 is taken); lower a or N", times(*.factor))]
    Overshoot { a: f64, modes: usize, factor: f64 },
    /// The solver was planned for other curves than those it was given.
    #[error("this mesher was planned for {expected_curves} curves of {expected_samples} samples, but got {curves} curves of {samples} samples")]
    PlanMismatch { expected_curves: usize, expected_samples: usize, curves: usize, samples: usize },
    /// A fit was made with another number of Fourier modes than the mesher's.
    #[error("this mesher was planned for {expected} Fourier modes, but the fit has {modes}")]
    ModesMismatch { expected: usize, modes: usize },
}

/// A large factor in words: whole up to a billion, then "over a billion".
fn times(factor: f64) -> String {
    if factor < 1e9 {
        format!("{}", factor.round() as u64)
    } else {
        "over a billion".to_string()
    }
}
