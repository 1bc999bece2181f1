//! The uniform periodic Catmull–Rom spline that carries the remainder's
//! `r_k(v)` between the samples (conventions §3, ours).

use std::f64::consts::TAU;

/// The four weights that give a periodic Catmull–Rom spline, and its
/// v-derivative, at one v from the samples `d_{m−1}, …, d_{m+2}` (indices
/// taken mod S).
///
/// With the samples at `v_m = 2π (m + ½) / S`, spacing `h = 2π / S`, and
/// `v = v_m + s h`, `s ∈ [0, 1)`, the spline through `P0..P3 = d_{m−1}..d_{m+2}` is
/// `p(s) = ½ [2 P1 + (P2 − P0) s + (2 P0 − 5 P1 + 4 P2 − P3) s² + (3 P1 − P0 − 3 P2 + P3) s³]`,
/// so it passes through every sample and is C¹ with `p'(v_m) = (d_{m+1} − d_{m−1}) / 2h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stencil {
    /// The sample indices that the weights apply to: `m − 1 .. m + 2` mod S.
    pub indices: [usize; 4],
    pub weights: [f64; 4],
    pub slopes: [f64; 4],
}

impl Stencil {
    /// The stencil at v for S samples.
    pub fn at(v: f64, samples: usize) -> Self {
        let h = TAU / samples as f64;
        let t = (v / h - 0.5).rem_euclid(samples as f64);
        let m = (t.floor() as usize).min(samples - 1);
        let s = t - m as f64;
        let (s2, s3) = (s * s, s * s * s);
        let weights = [
            0.5 * (-s3 + 2.0 * s2 - s),
            0.5 * (3.0 * s3 - 5.0 * s2 + 2.0),
            0.5 * (-3.0 * s3 + 4.0 * s2 + s),
            0.5 * (s3 - s2),
        ];
        let slopes = [
            0.5 * (-3.0 * s2 + 4.0 * s - 1.0) / h,
            0.5 * (9.0 * s2 - 10.0 * s) / h,
            0.5 * (-9.0 * s2 + 8.0 * s + 1.0) / h,
            0.5 * (3.0 * s2 - 2.0 * s) / h,
        ];
        let indices = std::array::from_fn(|k| (m + samples - 1 + k) % samples);
        Self { indices, weights, slopes }
    }

    /// The spline and its derivative from `values` (one per sample, as many
    /// as the stencil was made for).
    pub fn apply<T>(&self, values: &[T]) -> (T, T)
    where
        T: Copy + Default + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        let idx = self.indices;
        let mut value = T::default();
        let mut slope = T::default();
        for k in 0..4 {
            value = value + values[idx[k]] * self.weights[k];
            slope = slope + values[idx[k]] * self.slopes[k];
        }
        (value, slope)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::sample_parameter;

    #[test]
    fn passes_through_every_sample() {
        let values: Vec<f64> = (0..46).map(|m| ((m * 7) % 11) as f64 - 3.0).collect();
        for m in 0..46 {
            let (v, _) = Stencil::at(sample_parameter(m, 46), 46).apply(&values);
            assert!((v - values[m]).abs() < 1e-12, "sample {m}: {v} vs {}", values[m]);
        }
    }

    #[test]
    fn wraps_around_the_closed_curve() {
        // Between the last sample and the first, across v = 0 ≡ 2π.
        let values: Vec<f64> = (0..8).map(|m| m as f64).collect();
        let at_zero = Stencil::at(0.0, 8);
        assert_eq!(at_zero.indices, [6, 7, 0, 1]);
        let at_tau = Stencil::at(TAU, 8);
        let (a, b) = (at_zero.apply(&values), at_tau.apply(&values));
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-9, "{a:?} vs {b:?}");
        // Hand-worked: at s = ½ the weights are (−1, 9, 9, −1)/16.
        assert_eq!(at_zero.weights, [-1.0 / 16.0, 9.0 / 16.0, 9.0 / 16.0, -1.0 / 16.0]);
    }

    #[test]
    fn reproduces_a_straight_line_between_inner_samples() {
        // Catmull–Rom reproduces linear data exactly.
        let values: Vec<f64> = (0..46).map(|m| 2.0 * m as f64 + 1.0).collect();
        let h = TAU / 46.0;
        for v in [0.3, 1.0, 3.3] {
            let t = v / h - 0.5;
            let (value, slope) = Stencil::at(v, 46).apply(&values);
            assert!((value - (2.0 * t + 1.0)).abs() < 1e-12);
            assert!((slope - 2.0 / h).abs() < 1e-9);
        }
    }

    #[test]
    fn slope_matches_finite_differences_and_is_continuous_at_samples() {
        let values: Vec<f64> = (0..46).map(|m| (m as f64 * 0.9).sin() * 3.0).collect();
        let eps = 1e-7;
        for v in [0.05, 1.234, 4.0] {
            let fd =
                (Stencil::at(v + eps, 46).apply(&values).0 - Stencil::at(v - eps, 46).apply(&values).0) / (2.0 * eps);
            assert!((fd - Stencil::at(v, 46).apply(&values).1).abs() < 1e-5);
        }
        let vm = sample_parameter(10, 46);
        let left = Stencil::at(vm - 1e-12, 46).apply(&values).1;
        let right = Stencil::at(vm, 46).apply(&values).1;
        assert!((left - right).abs() < 1e-6, "C¹ at a sample: {left} vs {right}");
    }
}
