//! Closed boundary curves and their truncated Fourier series (eq. 2).

use std::f64::consts::TAU;

use glam::DVec3;

use crate::pde::gemm::Gemm;
use crate::pde::kernels;
use crate::pde::SolveError;

/// A closed boundary curve given by `S` samples at the parameters
/// `v_m = 2π (m + ½) / S`, m = 0..S−1 (conventions §2: half a step off
/// zero, so that `[0, π]` holds exactly the first `S / 2` samples).
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryCurve {
    samples: Vec<DVec3>,
}

impl BoundaryCurve {
    /// A curve through `samples`, taken at `v_m` in order.
    pub fn new(samples: Vec<DVec3>) -> Self {
        Self { samples }
    }

    pub fn samples(&self) -> &[DVec3] {
        &self.samples
    }

    /// Replaces the samples, reusing the storage.
    pub fn assign(&mut self, samples: impl IntoIterator<Item = DVec3>) {
        self.samples.clear();
        self.samples.extend(samples);
    }

    /// The curve moved by `offset`.
    pub fn translated(&self, offset: DVec3) -> Self {
        Self::new(self.samples.iter().map(|&p| p + offset).collect())
    }
}

impl AsRef<[DVec3]> for BoundaryCurve {
    fn as_ref(&self) -> &[DVec3] {
        &self.samples
    }
}

/// The parameter of sample m of S: `v_m = 2π (m + ½) / S`.
pub fn sample_parameter(m: usize, samples: usize) -> f64 {
    TAU * (m as f64 + 0.5) / samples as f64
}

/// The largest coordinate a sample may have, in absolute value. Within it,
/// and within [`MAX_OVERSHOOT`](crate::pde::MAX_OVERSHOOT), every sum the
/// solver forms and every f32 of its mesh (positions, and normals from
/// products of derivatives) stays finite: samples of 1e38 gave a mesh of
/// infinities. In a face's centimetres it is 10 km.
pub const MAX_SAMPLE: f64 = 1e6;
const _: () = assert!(MAX_SAMPLE == 1e6, "SolveError::SampleOutOfRange's message names the bound");

/// The least size a chain of curves may have (the diagonal of its samples'
/// bounding box): below it the normals' products of derivatives (size⁴)
/// underflow f32, and a face scaled to 1e-20 meshed with every normal zero.
pub const MIN_EXTENT: f64 = 1e-6;
const _: () = assert!(MIN_EXTENT == 1e-6, "SolveError::Unresolved's message names the bound");

/// The least size a chain of curves may have against its reach, the
/// largest coordinate of any sample in absolute value: the mesh's f32
/// positions then hold at least 1.6 × 10⁴ steps across it (a face of
/// 2 × 10⁻⁸ cm, 8 cm from the origin, meshed to one f32 point and drew
/// nothing).
pub const MIN_EXTENT_TO_REACH: f64 = 1e-3;
const _: () = assert!(MIN_EXTENT_TO_REACH == 1e-3, "SolveError::Unresolved's message names the bound");

/// Whether a chain (or a face) of this size and reach can be meshed in f32
/// (see [`MIN_EXTENT`] and [`MIN_EXTENT_TO_REACH`]).
pub fn resolvable(size: f64, reach: f64) -> bool {
    size >= MIN_EXTENT && size >= MIN_EXTENT_TO_REACH * reach
}

/// Checks a chain of curves: `3 P + 1` of them, all with the same even number
/// (at least 4) of finite samples within [`MAX_SAMPLE`] of the origin,
/// spanning enough that f32 resolves them ([`resolvable`]).
/// Returns the sample count.
pub fn validate_curves(curves: &[BoundaryCurve]) -> Result<usize, SolveError> {
    if curves.len() < 4 || !(curves.len() - 1).is_multiple_of(3) {
        return Err(SolveError::CurveCount { count: curves.len() });
    }
    let expected = curves[0].samples.len();
    if expected < 4 || !expected.is_multiple_of(2) {
        return Err(SolveError::TooFewSamples { curve: 1, found: expected });
    }
    // One pass over the samples (this runs on every update): the chain's
    // bounding box, and whether every sample is finite; a bad sample is
    // looked for only once its curve is known to hold one.
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for (c, curve) in curves.iter().enumerate() {
        if curve.samples.len() != expected {
            return Err(SolveError::SampleCount { curve: c + 1, found: curve.samples.len(), expected });
        }
        let (curve_lo, curve_hi, finite) =
            curve.samples.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY, true), |(lo, hi, finite), &p| {
                (lo.min(p), hi.max(p), finite && p.is_finite())
            });
        if !finite {
            let m = curve.samples.iter().position(|p| !p.is_finite()).expect("a sample is not finite");
            let value = curve.samples[m].to_array();
            return Err(SolveError::NonFiniteSample { curve: c + 1, sample: m + 1, value });
        }
        if curve_lo.abs().max(curve_hi.abs()).max_element() > MAX_SAMPLE {
            let m = curve.samples.iter().position(|p| p.abs().max_element() > MAX_SAMPLE).expect("a sample is out");
            let value = curve.samples[m].to_array();
            return Err(SolveError::SampleOutOfRange { curve: c + 1, sample: m + 1, value });
        }
        (lo, hi) = (lo.min(curve_lo), hi.max(curve_hi));
    }
    let (size, reach) = ((hi - lo).length(), lo.abs().max(hi.abs()).max_element());
    if !resolvable(size, reach) {
        return Err(SolveError::Unresolved { size, reach });
    }
    Ok(expected)
}

/// A curve's truncated series `F(v) = a_0 + Σ_{n=1}^{N} (a_n cos nv + b_n sin nv)`
/// and its residual `d_m = c(v_m) − F(v_m)` at every sample, which the
/// remainder term of eq. 6 takes up.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurveSeries {
    /// `a_0`, the mean of the samples.
    pub mean: DVec3,
    /// `a_n` for n = 1..N (index n − 1).
    pub cos: Vec<DVec3>,
    /// `b_n` for n = 1..N (index n − 1).
    pub sin: Vec<DVec3>,
    /// `d_m` for m = 0..S−1.
    pub residual: Vec<DVec3>,
}

impl CurveSeries {
    /// The truncated series at v, and its v-derivative.
    pub fn eval(&self, v: f64) -> (DVec3, DVec3) {
        let mut value = self.mean;
        let mut deriv = DVec3::ZERO;
        for (k, (a, b)) in self.cos.iter().zip(&self.sin).enumerate() {
            let n = (k + 1) as f64;
            let (s, c) = (n * v).sin_cos();
            value += *a * c + *b * s;
            deriv += (*b * c - *a * s) * n;
        }
        (value, deriv)
    }
}

/// Weights that make new curves from a chain's, `Σ_c w_qc c` for each
/// output q, dense, for [`CurveFit::combine_into`]: one set per group of
/// u-functions ([`UBasis`](crate::pde::UBasis)), group 0 for mode 0, n for
/// mode n and N + 1 for the remainder; where fewer sets are given, the last
/// serves the rest. Each set is stored `C × lanes`, transposed and padded
/// with zeros to a whole number of the kernel's lanes.
#[derive(Clone, Debug, PartialEq)]
pub struct Combination {
    curves: usize,
    count: usize,
    lanes: usize,
    groups: Vec<Vec<f64>>,
}

impl Combination {
    /// From sparse rows: `groups[g][q]` lists the curves (from 0) and
    /// weights of output q in group g.
    ///
    /// # Panics
    /// If `groups` is empty, its sets differ in length, or a row names a
    /// curve past `curves`.
    pub fn new(curves: usize, groups: &[Vec<Vec<(usize, f64)>>]) -> Self {
        let count = groups[0].len();
        assert!(groups.iter().all(|g| g.len() == count), "every group combines as many rows");
        let lanes = count.div_ceil(kernels::COMBINE_LANES) * kernels::COMBINE_LANES;
        let groups = groups
            .iter()
            .map(|rows| {
                let mut dense = vec![0.0; curves * lanes];
                for (q, row) in rows.iter().enumerate() {
                    for &(c, w) in row {
                        assert!(c < curves, "a combination names curve {c} of {curves}");
                        dense[c * lanes + q] += w;
                    }
                }
                dense
            })
            .collect();
        Self { curves, count, lanes, groups }
    }

    fn group(&self, g: usize) -> &[f64] {
        &self.groups[g.min(self.groups.len() - 1)]
    }
}

/// The fitted series of a chain of C closed curves of S samples each: the
/// coefficients `A` of the truncated series (`(2N + 1) × 3C`: the means, then
/// `a_n`, then `b_n`) and the residuals `d_m` (`S × 3C`), each row holding
/// `[x, y, z]` of curve 0, then curve 1, ….
///
/// Both tables are linear in the samples, so the fit of `Σ t_k Y_k` is
/// `Σ t_k` times their fits: [`CurveFit::add_scaled`] blends fits without
/// refitting.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurveFit {
    curves: usize,
    samples: usize,
    modes: usize,
    coefficients: Vec<f64>,
    residual: Vec<f64>,
}

impl CurveFit {
    pub fn curves(&self) -> usize {
        self.curves
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    pub fn modes(&self) -> usize {
        self.modes
    }

    fn at(table: &[f64], width: usize, row: usize, c: usize) -> DVec3 {
        DVec3::from_slice(&table[row * width + 3 * c..])
    }

    /// `a_0` of curve c.
    pub fn mean(&self, c: usize) -> DVec3 {
        Self::at(&self.coefficients, 3 * self.curves, 0, c)
    }

    /// `(a_n, b_n)` of curve c, n = 1..N.
    pub fn mode(&self, c: usize, n: usize) -> (DVec3, DVec3) {
        let width = 3 * self.curves;
        (Self::at(&self.coefficients, width, n, c), Self::at(&self.coefficients, width, self.modes + n, c))
    }

    /// The residual table, `S × 3C`.
    pub fn residual_rows(&self) -> &[f64] {
        &self.residual
    }

    /// Curve c's series, as [`CurveSeries`].
    pub fn series(&self, c: usize) -> CurveSeries {
        CurveSeries {
            mean: self.mean(c),
            cos: (1..=self.modes).map(|n| self.mode(c, n).0).collect(),
            sin: (1..=self.modes).map(|n| self.mode(c, n).1).collect(),
            residual: (0..self.samples).map(|m| Self::at(&self.residual, 3 * self.curves, m, c)).collect(),
        }
    }

    /// Whether `other` fits as many curves of as many samples to as many modes.
    pub fn same_shape(&self, other: &CurveFit) -> bool {
        (self.curves, self.samples, self.modes) == (other.curves, other.samples, other.modes)
    }

    /// `self += t · other`: the fit of the curves `self`'s plus t times
    /// `other`'s, by linearity.
    ///
    /// # Panics
    /// If the fits differ in shape ([`CurveFit::same_shape`]).
    pub fn add_scaled(&mut self, t: f64, other: &CurveFit) {
        assert!(self.same_shape(other), "blending fits of different shapes");
        for (a, b) in self.coefficients.iter_mut().zip(&other.coefficients) {
            *a += t * b;
        }
        for (a, b) in self.residual.iter_mut().zip(&other.residual) {
            *a += t * b;
        }
    }

    /// Into `out`, the fit of the curves `Σ_c w c` for each row of weights
    /// of `combination` (by linearity, the same sums of this fit's
    /// columns), reusing `out`'s storage: mode 0's coefficients are
    /// combined by its group 0, mode n's `a_n` and `b_n` by group n, the
    /// residual by group N + 1 (see [`Combination`]).
    ///
    /// # Panics
    /// If `combination` was made for another number of curves.
    pub fn combine_into(&self, combination: &Combination, out: &mut CurveFit) {
        assert_eq!(combination.curves, self.curves, "a combination of as many curves");
        let count = combination.count;
        (out.curves, out.samples, out.modes) = (count, self.samples, self.modes);
        let (width, out_width, modes) = (3 * self.curves, 3 * count, self.modes);
        let group = |r: usize| if r > modes { r - modes } else { r };
        for (table, to, residual) in
            [(&self.coefficients, &mut out.coefficients, false), (&self.residual, &mut out.residual, true)]
        {
            to.clear();
            to.resize(table.len() / width.max(1) * out_width, 0.0);
            for (r, (from, to)) in table.chunks_exact(width).zip(to.chunks_exact_mut(out_width)).enumerate() {
                let weights = combination.group(if residual { modes + 1 } else { group(r) });
                kernels::combine_row(from, weights, combination.lanes, to);
            }
        }
    }

    /// Makes `self` a copy of `other`, reusing its storage.
    pub fn assign(&mut self, other: &CurveFit) {
        (self.curves, self.samples, self.modes) = (other.curves, other.samples, other.modes);
        self.coefficients.clone_from(&other.coefficients);
        self.residual.clone_from(&other.residual);
    }

    /// The fit with its all-zero curves left out (a displacement that moves
    /// a few curves fits to zero on the others): [`SparseFit`].
    pub fn sparse(&self) -> SparseFit {
        let width = 3 * self.curves;
        let tables = [&self.coefficients, &self.residual];
        let moved =
            |c: usize| tables.iter().any(|t| t.chunks_exact(width).any(|row| row[3 * c..3 * c + 3] != [0.0; 3]));
        let curves: Vec<usize> = (0..self.curves).filter(|&c| moved(c)).collect();
        let [coefficients, residual] = tables.map(|table| {
            let mut kept = Vec::with_capacity(table.len() / width * 3 * curves.len());
            for row in table.chunks_exact(width) {
                for &c in &curves {
                    kept.extend_from_slice(&row[3 * c..3 * c + 3]);
                }
            }
            kept
        });
        SparseFit { shape: (self.curves, self.samples, self.modes), curves, coefficients, residual }
    }

    /// `self += t · other`, as [`CurveFit::add_scaled`] with the fit
    /// `other` was made from (the same sums: the curves it leaves out would
    /// add `t · 0`).
    ///
    /// # Panics
    /// If the fits differ in shape.
    pub fn add_sparse(&mut self, t: f64, other: &SparseFit) {
        assert_eq!((self.curves, self.samples, self.modes), other.shape, "blending fits of different shapes");
        let (width, kept) = (3 * self.curves, 3 * other.curves.len());
        if kept == 0 {
            return;
        }
        for (table, theirs) in [(&mut self.coefficients, &other.coefficients), (&mut self.residual, &other.residual)] {
            for (row, their_row) in table.chunks_exact_mut(width).zip(theirs.chunks_exact(kept)) {
                for (&c, b) in other.curves.iter().zip(their_row.chunks_exact(3)) {
                    for (a, b) in row[3 * c..3 * c + 3].iter_mut().zip(b) {
                        *a += t * b;
                    }
                }
            }
        }
    }
}

/// A [`CurveFit`] stored only for the curves it does not leave at zero:
/// what an expression rig keeps per control, most of which move a few of a
/// face's curves (a face's rig is a tenth of the memory so).
#[derive(Clone, Debug, PartialEq)]
pub struct SparseFit {
    /// `(curves, samples, modes)` of the whole fit.
    shape: (usize, usize, usize),
    /// The curves kept, ascending.
    curves: Vec<usize>,
    /// The kept curves' columns of the coefficients, `(2N + 1) × 3K`.
    coefficients: Vec<f64>,
    /// The kept curves' columns of the residual, `S × 3K`.
    residual: Vec<f64>,
}

impl SparseFit {
    /// The curves it holds (the others are zero).
    pub fn curves(&self) -> &[usize] {
        &self.curves
    }

    /// The whole fit it was made from (its left-out curves zero).
    pub fn dense(&self) -> CurveFit {
        let (curves, samples, modes) = self.shape;
        let width = 3 * curves;
        let mut fit = CurveFit {
            curves,
            samples,
            modes,
            coefficients: vec![0.0; (2 * modes + 1) * width],
            residual: vec![0.0; samples * width],
        };
        fit.add_sparse(1.0, self);
        fit
    }
}

/// The discrete Fourier transform of closed curves of `S` samples, truncated
/// to N modes, done for many curves at once as two matrix products.
///
/// With the samples of C curves as the columns of `Y` (`S × 3C`, one column
/// per curve and axis), the coefficients are `A = T Y` (`(2N + 1) × 3C`),
/// where row 0 of T is `1/S`, row n is `(2/S) cos(n v_m)` and row `N + n` is
/// `(2/S) sin(n v_m)` (conventions §3: the mean, then `a_n`, `b_n` for
/// n = 1..N < S/2). The residual is `Y − E A`, where E (`S × (2N + 1)`)
/// evaluates the series at the samples: `1, cos(n v_m), sin(n v_m)`.
#[derive(Clone, Debug)]
pub struct SeriesPlan {
    samples: usize,
    modes: usize,
    /// T, `(2N + 1) × S`.
    transform: Vec<f64>,
    /// E, `S × (2N + 1)`.
    synthesis: Vec<f64>,
}

impl SeriesPlan {
    pub fn new(samples: usize, modes: usize) -> Self {
        let terms = 2 * modes + 1;
        let mut transform = vec![0.0; terms * samples];
        let mut synthesis = vec![0.0; samples * terms];
        let scale = 2.0 / samples as f64;
        for m in 0..samples {
            let v = sample_parameter(m, samples);
            transform[m] = 1.0 / samples as f64;
            synthesis[m * terms] = 1.0;
            for n in 1..=modes {
                let (sin, cos) = (n as f64 * v).sin_cos();
                transform[n * samples + m] = scale * cos;
                transform[(modes + n) * samples + m] = scale * sin;
                synthesis[m * terms + n] = cos;
                synthesis[m * terms + modes + n] = sin;
            }
        }
        Self { samples, modes, transform, synthesis }
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Fits every curve (each of `S` samples) into `fit`, reusing its storage.
    pub fn fit_into(&self, curves: &[BoundaryCurve], fit: &mut CurveFit) {
        let (s, terms, width) = (self.samples, 2 * self.modes + 1, 3 * curves.len());
        (fit.curves, fit.samples, fit.modes) = (curves.len(), s, self.modes);
        fit.residual.resize(s * width, 0.0);
        fit.coefficients.resize(terms * width, 0.0);
        for (c, curve) in curves.iter().enumerate() {
            debug_assert_eq!(curve.samples.len(), s);
            for (m, p) in curve.samples.iter().enumerate() {
                fit.residual[m * width + 3 * c..m * width + 3 * c + 3].copy_from_slice(&p.to_array());
            }
        }
        f64::gemm(terms, s, width, &self.transform, &fit.residual, &mut fit.coefficients);
        f64::gemm_into(s, terms, width, -1.0, &self.synthesis, &fit.coefficients, 1.0, &mut fit.residual);
    }

    /// Fits a chain of curves.
    pub fn fit(&self, curves: &[BoundaryCurve]) -> CurveFit {
        let mut fit = CurveFit::default();
        self.fit_into(curves, &mut fit);
        fit
    }

    /// Fits a series to every curve.
    pub fn fit_all(&self, curves: &[BoundaryCurve]) -> Vec<CurveSeries> {
        let fit = self.fit(curves);
        (0..curves.len()).map(|c| fit.series(c)).collect()
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn curve(f: impl Fn(f64) -> DVec3, samples: usize) -> BoundaryCurve {
        BoundaryCurve::new((0..samples).map(|m| f(sample_parameter(m, samples))).collect())
    }

    fn fit_one(c: &BoundaryCurve) -> CurveSeries {
        SeriesPlan::new(46, 3).fit_all(std::slice::from_ref(c)).remove(0)
    }

    #[test]
    fn fits_blend_linearly() {
        let a = curve(|v| DVec3::new(v.cos(), (3.0 * v).sin().abs(), v.sin()), 46);
        let b = curve(|v| DVec3::new((5.0 * v).cos(), 1.0, (2.0 * v).sin().powi(3)), 46);
        let plan = SeriesPlan::new(46, 3);
        let both = BoundaryCurve::new(a.samples().iter().zip(b.samples()).map(|(p, q)| *p + 0.3 * *q).collect());
        let mut blend = plan.fit(std::slice::from_ref(&a));
        blend.add_scaled(0.3, &plan.fit(std::slice::from_ref(&b)));
        let direct = plan.fit(std::slice::from_ref(&both));
        for (x, y) in
            blend.coefficients.iter().chain(&blend.residual).zip(direct.coefficients.iter().chain(&direct.residual))
        {
            assert!((x - y).abs() < 1e-14);
        }
    }

    #[test]
    fn a_combination_is_the_fit_of_the_combined_curves() {
        // Eleven outputs (more than one block of lanes, not a whole one) of
        // five curves, one set of rows for mode 0 and another for the rest.
        let curves: Vec<BoundaryCurve> = (0..5)
            .map(|c| {
                let c = c as f64;
                curve(move |v| DVec3::new((v + c).cos(), (c * v).sin() + c, (2.0 * v).sin() * c), 46)
            })
            .collect();
        let rows = |g: usize| -> Vec<Vec<(usize, f64)>> {
            (0..11).map(|q| vec![(q % 5, 1.0 + q as f64), ((q + g + 2) % 5, 0.5 - g as f64), (q % 5, 0.25)]).collect()
        };
        let groups = [rows(0), rows(1)];
        let plan = SeriesPlan::new(46, 3);
        let mut combined = plan.fit(&curves[..1]);
        plan.fit(&curves).combine_into(&Combination::new(5, &groups), &mut combined);
        assert_eq!((combined.curves(), combined.samples(), combined.modes()), (11, 46, 3));
        for (g, rows) in groups.iter().enumerate() {
            let sums: Vec<BoundaryCurve> = rows
                .iter()
                .map(|row| {
                    let sum = |m: usize| row.iter().map(|&(c, w)| w * curves[c].samples()[m]).sum();
                    BoundaryCurve::new((0..46).map(sum).collect())
                })
                .collect();
            let direct = plan.fit(&sums);
            for q in 0..11 {
                let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-12;
                if g == 0 {
                    assert!(close(combined.mean(q), direct.mean(q)), "output {q}'s mode 0");
                } else {
                    let (ours, theirs) = (combined.series(q), direct.series(q));
                    assert!(ours
                        .cos
                        .iter()
                        .chain(&ours.sin)
                        .zip(theirs.cos.iter().chain(&theirs.sin))
                        .all(|(a, b)| close(*a, *b)));
                    assert!(
                        ours.residual.iter().zip(&theirs.residual).all(|(a, b)| close(*a, *b)),
                        "output {q}'s residual"
                    );
                }
            }
        }
    }

    #[test]
    fn a_sparse_fit_keeps_the_moved_curves_and_blends_as_the_whole_fit() {
        let still = curve(|_| DVec3::ZERO, 46);
        let a = curve(|v| DVec3::new(v.cos(), (3.0 * v).sin().abs(), v.sin()), 46);
        let b = curve(|v| DVec3::new((5.0 * v).cos(), 1.0, (2.0 * v).sin().powi(3)), 46);
        let plan = SeriesPlan::new(46, 3);
        let delta = plan.fit(&[still.clone(), a.clone(), still.clone(), b.clone(), still.clone()]);
        let sparse = delta.sparse();
        assert_eq!(sparse.curves(), &[1, 3]);
        let base = plan.fit(&[b.clone(), b.clone(), a.clone(), a.clone(), b.clone()]);
        let (mut dense_blend, mut sparse_blend) = (base.clone(), base.clone());
        dense_blend.add_scaled(-0.7, &delta);
        sparse_blend.add_sparse(-0.7, &sparse);
        assert_eq!(sparse_blend, dense_blend, "the same sums");
        assert_ne!(sparse_blend, base);
        // A fit of nothing but still curves keeps none, and adds nothing.
        let none = plan.fit(&[still.clone(), still]).sparse();
        assert!(none.curves().is_empty());
        let mut unmoved = plan.fit(&[a, b]);
        let copy = unmoved.clone();
        unmoved.add_sparse(2.0, &none);
        assert_eq!(unmoved, copy);
    }

    #[test]
    fn sample_parameters_follow_the_convention() {
        // Point 12 of a face curve (m = 11) sits at π/2; the first at π/46.
        let pi = std::f64::consts::PI;
        assert!((sample_parameter(11, 46) - pi / 2.0).abs() < 1e-15);
        assert!((sample_parameter(0, 46) - pi / 46.0).abs() < 1e-15);
        assert!((sample_parameter(22, 46) + sample_parameter(0, 46) - pi).abs() < 1e-15);
    }

    #[test]
    fn a_trigonometric_polynomial_is_recovered_exactly_with_no_residual() {
        let f = |v: f64| DVec3::new(1.0 + 2.0 * v.cos() - 0.5 * (3.0 * v).sin(), 4.0, 0.25 * (2.0 * v).cos() + v.sin());
        let series = fit_one(&curve(f, 46));
        let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-13;
        assert!(close(series.mean, DVec3::new(1.0, 4.0, 0.0)));
        assert!(close(series.cos[0], DVec3::new(2.0, 0.0, 0.0)) && close(series.sin[0], DVec3::new(0.0, 0.0, 1.0)));
        assert!(close(series.cos[1], DVec3::new(0.0, 0.0, 0.25)) && close(series.sin[1], DVec3::ZERO));
        assert!(close(series.sin[2], DVec3::new(-0.5, 0.0, 0.0)));
        assert!(series.residual.iter().all(|d| d.length() < 1e-13));
        for v in [0.0, 0.7, 2.0, 5.5] {
            assert!(close(series.eval(v).0, f(v)), "F({v})");
        }
    }

    #[test]
    fn series_plus_residual_gives_back_every_sample() {
        let f = |v: f64| DVec3::new((5.0 * v).sin().abs(), (v * 7.0).cos(), v.sin().powi(3));
        let c = curve(f, 46);
        let series = fit_one(&c);
        for (m, &p) in c.samples().iter().enumerate() {
            let (value, _) = series.eval(sample_parameter(m, 46));
            assert!((value + series.residual[m] - p).length() < 1e-13, "sample {m}");
        }
    }

    #[test]
    fn the_series_derivative_matches_finite_differences() {
        let c = curve(|v| DVec3::new(v.cos() + (2.0 * v).sin(), (3.0 * v).cos(), 0.0), 46);
        let series = fit_one(&c);
        let h = 1e-6;
        for v in [0.3, 1.9] {
            let fd = (series.eval(v + h).0 - series.eval(v - h).0) / (2.0 * h);
            assert!((fd - series.eval(v).1).length() < 1e-7);
        }
    }

    #[test]
    fn bad_chains_are_refused_with_their_own_error() {
        let ok = curve(|v| DVec3::new(v.cos(), 0.0, v.sin()), 46);
        assert!(matches!(validate_curves(&vec![ok.clone(); 3]), Err(SolveError::CurveCount { count: 3 })));
        assert!(matches!(validate_curves(&vec![ok.clone(); 5]), Err(SolveError::CurveCount { count: 5 })));
        assert_eq!(validate_curves(&vec![ok.clone(); 28]), Ok(46));
        let mut bad = vec![ok.clone(); 7];
        bad[4] = curve(DVec3::splat, 44);
        assert!(matches!(validate_curves(&bad), Err(SolveError::SampleCount { curve: 5, found: 44, expected: 46 })));
        let mut bad = vec![ok.clone(); 7];
        bad[2].samples[9].y = f64::NAN;
        assert!(matches!(validate_curves(&bad), Err(SolveError::NonFiniteSample { curve: 3, sample: 10, .. })));
        // Finite but past the bound: 1e38 gave a mesh of f32 infinities.
        for (x, refused) in [(MAX_SAMPLE, false), (-MAX_SAMPLE, false), (1.000001 * MAX_SAMPLE, true), (-1e38, true)] {
            let mut far = vec![ok.clone(); 28];
            far[26].samples[45].z = x;
            match validate_curves(&far) {
                Err(e @ SolveError::SampleOutOfRange { curve: 27, sample: 46, .. }) if refused => {
                    assert!(e.to_string().contains("curve 27, sample 46") && e.to_string().contains("±1e6"), "{e}")
                }
                Ok(46) if !refused => {}
                other => panic!("{x}: {other:?}"),
            }
        }
        // Too small to mesh in f32, absolutely or against the distance from
        // the origin: a face scaled to 1e-20 meshed with every normal zero,
        // one of 2e-8 cm 8 cm out meshed to one point.
        // The chain's box: x and z in [-1/8, 1/8], y in [0, 6/8], times scale.
        let size = 44f64.sqrt() / 8.0;
        let at = |size_wanted: f64| size_wanted / size;
        for (scale, offset, refused) in [
            (1.0, 0.0, false),
            (at(1.001 * MIN_EXTENT), 0.0, false),
            (at(0.999 * MIN_EXTENT), 0.0, true),
            (1e-20, 0.0, true),
            (1.0, 800.0, false),
            (1.0, 850.0, true),
            (1e-8, 8.0, true),
        ] {
            let chain: Vec<_> = vec![ok.clone(); 7]
                .into_iter()
                .enumerate()
                .map(|(c, mut curve)| {
                    for p in &mut curve.samples {
                        *p = (*p + DVec3::Y * c as f64) * scale / 8.0 + DVec3::Z * offset;
                    }
                    curve
                })
                .collect();
            match validate_curves(&chain) {
                Err(e @ SolveError::Unresolved { .. }) if refused => {
                    assert!(e.to_string().contains("under 1e-6 or under 1e-3 of their largest coordinate"), "{e}")
                }
                Ok(46) if !refused => {}
                other => panic!("{scale} at {offset}: {other:?}"),
            }
        }
        let odd = curve(DVec3::splat, 5);
        assert!(matches!(validate_curves(&vec![odd; 4]), Err(SolveError::TooFewSamples { curve: 1, found: 5 })));
    }
}
