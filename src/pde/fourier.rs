//! Closed boundary curves and their truncated Fourier series (eq. 2).

use std::f64::consts::TAU;

use glam::DVec3;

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

    /// The curve moved by `offset`.
    pub fn translated(&self, offset: DVec3) -> Self {
        Self::new(self.samples.iter().map(|&p| p + offset).collect())
    }
}

/// The parameter of sample m of S: `v_m = 2π (m + ½) / S`.
pub fn sample_parameter(m: usize, samples: usize) -> f64 {
    TAU * (m as f64 + 0.5) / samples as f64
}

/// Checks a chain of curves: `3 P + 1` of them, all with the same even number
/// (at least 4) of finite samples. Returns the sample count.
pub fn validate_curves(curves: &[BoundaryCurve]) -> Result<usize, SolveError> {
    if curves.len() < 4 || (curves.len() - 1) % 3 != 0 {
        return Err(SolveError::CurveCount { count: curves.len() });
    }
    let expected = curves[0].samples.len();
    if expected < 4 || expected % 2 != 0 {
        return Err(SolveError::TooFewSamples { curve: 1, found: expected });
    }
    for (c, curve) in curves.iter().enumerate() {
        if curve.samples.len() != expected {
            return Err(SolveError::SampleCount { curve: c + 1, found: curve.samples.len(), expected });
        }
        if let Some(m) = curve.samples.iter().position(|p| !p.is_finite()) {
            let value = curve.samples[m].to_array();
            return Err(SolveError::NonFiniteSample { curve: c + 1, sample: m + 1, value });
        }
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

/// The discrete Fourier transform of closed curves of `S` samples, truncated
/// to N modes, with its cosine and sine tables precomputed.
#[derive(Clone, Debug)]
pub struct SeriesPlan {
    samples: usize,
    modes: usize,
    /// `cos(n v_m)` at `[m * modes + (n − 1)]`.
    cos: Vec<f64>,
    /// `sin(n v_m)`, laid out as `cos`.
    sin: Vec<f64>,
}

impl SeriesPlan {
    pub fn new(samples: usize, modes: usize) -> Self {
        let mut cos = Vec::with_capacity(samples * modes);
        let mut sin = Vec::with_capacity(samples * modes);
        for m in 0..samples {
            let v = sample_parameter(m, samples);
            for n in 1..=modes {
                let (s, c) = (n as f64 * v).sin_cos();
                cos.push(c);
                sin.push(s);
            }
        }
        Self { samples, modes, cos, sin }
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Fits `series` to `curve` (which must have `S` samples), reusing its storage.
    ///
    /// The coefficients are the DFT of the samples (conventions §3):
    /// `a_0 = (1/S) Σ c(v_m)`, `a_n = (2/S) Σ c(v_m) cos(n v_m)`,
    /// `b_n = (2/S) Σ c(v_m) sin(n v_m)`, for n = 1..N < S/2. The residual is
    /// then `d_m = c(v_m) − F(v_m)`.
    pub fn fit_into(&self, curve: &BoundaryCurve, series: &mut CurveSeries) {
        let (s, n) = (self.samples, self.modes);
        debug_assert_eq!(curve.samples.len(), s);
        series.cos.clear();
        series.cos.resize(n, DVec3::ZERO);
        series.sin.clear();
        series.sin.resize(n, DVec3::ZERO);
        let mut sum = DVec3::ZERO;
        for (m, &p) in curve.samples.iter().enumerate() {
            sum += p;
            let (cos, sin) = (&self.cos[m * n..(m + 1) * n], &self.sin[m * n..(m + 1) * n]);
            for k in 0..n {
                series.cos[k] += p * cos[k];
                series.sin[k] += p * sin[k];
            }
        }
        let scale = 2.0 / s as f64;
        series.mean = sum / s as f64;
        series.cos.iter_mut().chain(series.sin.iter_mut()).for_each(|c| *c *= scale);
        series.residual.clear();
        series.residual.extend(curve.samples.iter().enumerate().map(|(m, &p)| {
            let (cos, sin) = (&self.cos[m * n..(m + 1) * n], &self.sin[m * n..(m + 1) * n]);
            let mut f = series.mean;
            for k in 0..n {
                f += series.cos[k] * cos[k] + series.sin[k] * sin[k];
            }
            p - f
        }));
    }

    /// Fits a new series to `curve`.
    pub fn fit(&self, curve: &BoundaryCurve) -> CurveSeries {
        let mut series = CurveSeries::default();
        self.fit_into(curve, &mut series);
        series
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
        let f = |v: f64| {
            DVec3::new(1.0 + 2.0 * v.cos() - 0.5 * (3.0 * v).sin(), 4.0, 0.25 * (2.0 * v).cos() + v.sin())
        };
        let series = SeriesPlan::new(46, 3).fit(&curve(f, 46));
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
        let series = SeriesPlan::new(46, 3).fit(&c);
        for (m, &p) in c.samples().iter().enumerate() {
            let (value, _) = series.eval(sample_parameter(m, 46));
            assert!((value + series.residual[m] - p).length() < 1e-13, "sample {m}");
        }
    }

    #[test]
    fn the_series_derivative_matches_finite_differences() {
        let c = curve(|v| DVec3::new(v.cos() + (2.0 * v).sin(), (3.0 * v).cos(), 0.0), 46);
        let series = SeriesPlan::new(46, 3).fit(&c);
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
        bad[4] = curve(|v| DVec3::splat(v), 44);
        assert!(matches!(validate_curves(&bad), Err(SolveError::SampleCount { curve: 5, found: 44, expected: 46 })));
        let mut bad = vec![ok.clone(); 7];
        bad[2].samples[9].y = f64::NAN;
        assert!(matches!(validate_curves(&bad), Err(SolveError::NonFiniteSample { curve: 3, sample: 10, .. })));
        let odd = curve(|v| DVec3::splat(v), 5);
        assert!(matches!(validate_curves(&vec![odd; 4]), Err(SolveError::TooFewSamples { curve: 1, found: 5 })));
    }
}
