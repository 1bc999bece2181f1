//! The paper's expression transforms (section 4), as printed.
//!
//! Each is a displacement of the 23 face points of some curves, computed
//! from the **neutral** curves (conventions §4), at intensity t = 1; an
//! intensity t multiplies every ε, so a transform at t is t times its
//! displacement. `c_j(x_i)` is coordinate x of point i of curve j (both from
//! 1), `|·|` an absolute difference of neutral coordinates.

use std::f64::consts::PI;

use glam::DVec3;

use crate::face::{FaceModel, CURVES, POINTS};

/// A displacement of every face point: `[curve][point]`, from 0.
pub type Displacement = Vec<[DVec3; POINTS]>;

/// A zero displacement.
pub fn zero() -> Displacement {
    vec![[DVec3::ZERO; POINTS]; CURVES]
}

/// Smile or frown, eq. 7: for curves j = 4..10 and points i = 6..18, with
/// `s = sin(π (18 − i) / 12)`,
/// `x += εx(j) s |c_{j+1}(x_i) − c_j(x_i)|`,
/// `y ±= εy(j) s |c_11(y_i) − c_j(y_i)|` (+ smile, − frown),
/// `z += εz |12 − i| / 6 · c_j(z_i)`.
/// Smile: εz = 0.1, εx = εy = (0.2, 0.25, 0.35, 0.40, 0.45, 0.60, 0.75);
/// frown: εz = −0.05, εx = εy = (0.55, 0.50, 0.45, 0.40, 0.35, 0.25, 0.20).
///
/// As printed, the sine peaks at point 12, the midline, and is zero at the
/// mouth's corners (points 6 and 18): it lifts the middle of the mouth
/// region, not its corners.
pub fn smile_or_frown(neutral: &FaceModel, smile: bool) -> Displacement {
    const SMILE: [f64; 7] = [0.2, 0.25, 0.35, 0.40, 0.45, 0.60, 0.75];
    const FROWN: [f64; 7] = [0.55, 0.50, 0.45, 0.40, 0.35, 0.25, 0.20];
    let (eps, eps_z, sign) = if smile { (SMILE, 0.1, 1.0) } else { (FROWN, -0.05, -1.0) };
    let c = |j: usize, i: usize| neutral.point(j, i);
    let mut d = zero();
    for j in 4..=10 {
        let e = eps[j - 4];
        for i in 6..=18 {
            let s = (PI * (18.0 - i as f64) / 12.0).sin();
            d[j - 1][i - 1] = DVec3::new(
                e * s * (c(j + 1, i).x - c(j, i).x).abs(),
                sign * e * s * (c(11, i).y - c(j, i).y).abs(),
                eps_z * (12.0 - i as f64).abs() / 6.0 * c(j, i).z,
            );
        }
    }
    d
}

/// Mouth opening (section 4.2): for curves j = 1..7 and points i = 1..23,
/// `y −= εy(j) sin(π (23 − i) / 22) |c_{j+1}(y_i) − c_j(y_i)|`, x and z
/// unchanged, εy = (0.95, 0.90, 0.85, 0.80, 0.75, 0.70, 0.65). The paper
/// lists six factors for seven curves; the seventh, 0.65, continues its step
/// (conventions §4, ours).
pub fn mouth_open(neutral: &FaceModel) -> Displacement {
    const EPS: [f64; 7] = [0.95, 0.90, 0.85, 0.80, 0.75, 0.70, 0.65];
    let c = |j: usize, i: usize| neutral.point(j, i);
    let mut d = zero();
    for j in 1..=7 {
        for i in 1..=POINTS {
            let s = (PI * (23.0 - i as f64) / 22.0).sin();
            d[j - 1][i - 1].y = -EPS[j - 1] * s * (c(j + 1, i).y - c(j, i).y).abs();
        }
    }
    d
}

/// Eyebrow raising, eq. 8: for curves j = 23..26 and points i = 5..10 (the
/// right brow), `y += 0.85 sin(π (10 − i) / 5) |c_{j+1}(y_i) − c_j(y_i)|` and
/// `z += 0.01 (10 − i) / 5 · c_j(z_i)`. The left brow: the same with the
/// point index mirrored, i → 24 − i (so point 24 − i moves as point i of the
/// right brow would, reading its own neutral coordinates).
pub fn brow_raise(neutral: &FaceModel, left: bool) -> Displacement {
    let c = |j: usize, i: usize| neutral.point(j, i);
    let mut d = zero();
    for j in 23..=26 {
        for i in 5..=10 {
            let p = if left { POINTS + 1 - i } else { i };
            let s = (PI * (10.0 - i as f64) / 5.0).sin();
            d[j - 1][p - 1] = DVec3::new(
                0.0,
                0.85 * s * (c(j + 1, p).y - c(j, p).y).abs(),
                0.01 * (10.0 - i as f64) / 5.0 * c(j, p).z,
            );
        }
    }
    d
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::expr::tests::grid_face;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn smile_and_frown_by_hand() {
        // The grid face: x = (i − 12) + 0.1 j, y = j, z = 10 + 0.02 j.
        let f = grid_face();
        let smile = smile_or_frown(&f, true);
        // j = 4, i = 12: s = 1; x: 0.2 · 0.1; y: 0.2 · |11 − 4|; z: |12 − 12| = 0.
        let d = smile[3][11];
        assert!(close(d.x, 0.02) && close(d.y, 1.4) && close(d.z, 0.0), "{d}");
        // j = 10, i = 9: s = sin(3π/4); y: 0.75 s · 1; z: 0.1 · 3/6 · 10.2.
        let s = (3.0 * PI / 4.0).sin();
        let d = smile[9][8];
        assert!(close(d.y, 0.75 * s) && close(d.z, 0.1 * 0.5 * 10.2), "{d}");
        // At the mouth's corners the sine is zero: only z moves (j = 6: z = 10.12).
        let d = smile[5][5];
        assert!(close(d.x, 0.0) && close(d.y, 0.0) && close(d.z, 0.1 * 10.12), "{d}");
        // The frown pulls y down, with its own factors, and pushes z back.
        let frown = smile_or_frown(&f, false);
        let d = frown[3][11];
        assert!(close(d.y, -0.55 * 7.0) && close(d.z, 0.0), "{d}");
        assert!(close(frown[9][8].z, -0.05 * 3.0 / 6.0 * 10.2));
        // Only curves 4..10 and points 6..18 move.
        assert_eq!(smile[2], [DVec3::ZERO; POINTS]);
        assert_eq!(smile[10], [DVec3::ZERO; POINTS]);
        assert_eq!(smile[5][4], DVec3::ZERO);
    }

    #[test]
    fn mouth_open_by_hand() {
        let d = mouth_open(&grid_face());
        // j = 1, i = 12: sin(π 11/22) = 1, gap 1: y −= 0.95.
        assert!(close(d[0][11].y, -0.95) && close(d[0][11].x, 0.0) && close(d[0][11].z, 0.0));
        // j = 7 uses the seventh factor, 0.65; i = 23 does not move.
        assert!(close(d[6][11].y, -0.65) && close(d[6][22].y, 0.0));
        assert!(close(d[3][0].y, -0.80 * (PI * 22.0 / 22.0).sin()));
        assert_eq!(d[7], [DVec3::ZERO; POINTS]);
    }

    #[test]
    fn brow_raise_by_hand_and_the_left_mirrors_the_right() {
        let f = grid_face();
        let right = brow_raise(&f, false);
        // j = 23, i = 7: sin(3π/5) · 0.85 · 1; z: 0.01 · 3/5 · 10.46.
        let d = right[22][6];
        assert!(close(d.y, 0.85 * (3.0 * PI / 5.0).sin()) && close(d.z, 0.01 * 0.6 * 10.46), "{d}");
        assert!(close(right[22][9].y, 0.0), "i = 10: sin 0");
        let left = brow_raise(&f, true);
        for j in 22..26 {
            for i in 0..POINTS {
                assert_eq!(left[j][i], right[j][POINTS - 1 - i], "curve {} point {}", j + 1, i + 1);
            }
        }
    }
}
