//! Transforms the paper shows without formulas, designed in its style: a
//! displacement of the points of a region, with a smooth sine-like profile
//! across the region, scaled by the local spacing between curves.

use std::f64::consts::PI;

use glam::DVec3;

use crate::expr::paper::{zero, Displacement};
use crate::face::{FaceModel, POINTS};

/// A length of the neutral face that a designed transform is measured in,
/// read at the transform's own side (a left transform reads the mirrored
/// point, 24 − i).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Span {
    /// `c_high(y_i) − c_low(y_i)` at point i: the height between two curves.
    Height { low: usize, high: usize, point: usize },
    /// `|c_j(x_{24−i}) − c_j(x_i)|`: the width of curve j between point i
    /// and its mirror image.
    Width { curve: usize, point: usize },
}

impl Span {
    /// The span's length on `neutral`, read on the right (`left = false`) or
    /// the left side.
    pub fn length(self, neutral: &FaceModel, left: bool) -> f64 {
        let side = |i: usize| if left { POINTS + 1 - i } else { i };
        match self {
            Span::Height { low, high, point } => neutral.point(high, side(point)).y - neutral.point(low, side(point)).y,
            Span::Width { curve, point } => {
                (neutral.point(curve, POINTS + 1 - point).x - neutral.point(curve, point).x).abs()
            }
        }
    }
}

/// A smooth bump of motion over a region of the face points, the building
/// block of the action units (ours, in the paper's style).
///
/// For the right side, point i of curve j of `curves` (with weight `w_j`)
/// moves by
/// `Δ = w_j s(i) L (−m_side, m_up, m_forward)`, with
/// `s(i) = cos²(π (i − c) / (2 r))` where `|i − c| < r`, else 0,
/// c the bump's `centre`, r its reach, `inward` for points towards the
/// midline (i > c) and `outward` for the others, L the [`Span`] `unit` on the
/// neutral face and m the `motion`, in units of L: towards the side (the
/// face's right, −x), up (+y) and forward (+z). The left side mirrors it:
/// point 24 − i moves as point i would, with `+m_side` (towards the face's
/// left), reading its own neutral coordinates.
///
/// `s` is 1 at the centre and falls to 0 with zero slope at the reach, so a
/// bump that reaches the midline (c + r ≤ 12) leaves it, and the other half of
/// the face, exactly still and joins it smoothly: a one-sided expression has
/// no step at point 12. Weights may be negative (that part moves the other
/// way).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bump {
    pub curves: &'static [(usize, f64)],
    pub centre: f64,
    pub inward: f64,
    pub outward: f64,
    pub motion: [f64; 3],
    pub unit: Span,
}

impl Bump {
    /// The bump's profile `s(i)` across the right side's points.
    pub fn profile(&self, i: usize) -> f64 {
        let d = i as f64 - self.centre;
        let reach = if d > 0.0 { self.inward } else { self.outward };
        if d.abs() >= reach {
            0.0
        } else {
            (PI * d / (2.0 * reach)).cos().powi(2)
        }
    }

    /// Adds the bump's displacement of `neutral`, on the right or left side, to `d`.
    pub fn add_to(&self, neutral: &FaceModel, left: bool, d: &mut Displacement) {
        let length = self.unit.length(neutral, left);
        let side = if left { 1.0 } else { -1.0 };
        let [m_side, m_up, m_forward] = self.motion;
        let motion = DVec3::new(side * m_side, m_up, m_forward) * length;
        for i in 1..=POINTS {
            let s = self.profile(i);
            if s == 0.0 {
                continue;
            }
            let p = if left { POINTS + 1 - i } else { i };
            for &(j, w) in self.curves {
                d[j - 1][p - 1] += motion * (w * s);
            }
        }
    }
}

/// How far each curve of an eye moves towards the lower lid when the eye
/// closes, as a fraction of its height above the lower lid (curve 18):
/// curves 19 (across the eye) and 20 (the upper lid) by all of it, so that
/// they close in order, and the skin above following, curve 21 by 0.5 and
/// curve 22 by 0.2 of the upper lid's fall.
pub const EYE_CLOSE: [(usize, f64); 4] = [(19, 1.0), (20, 1.0), (21, 0.5), (22, 0.2)];

/// The eye's profile across its points: `sin(π (i − 4) / 7)` for the right
/// eye's points i = 5..10 (zero just outside the corners, at 4 and 11, and
/// largest mid-eye); the left eye mirrors the index, i → 24 − i.
pub fn eye_profile(i: usize) -> f64 {
    if (5..=10).contains(&i) {
        (PI * (i as f64 - 4.0) / 7.0).sin()
    } else {
        0.0
    }
}

/// Eye closing, one eye (ours, after the paper's Figure 7): the upper lid
/// (curve 20) comes down onto the lower lid (curve 18) and the skin above
/// follows. For the right eye, curves j of [`EYE_CLOSE`] with factor f and
/// points i = 5..10:
/// `y −= s(i) f_j (c_j(y_i) − c_18(y_i))` for curves 19 and 20, and
/// `y −= s(i) f_j (c_20(y_i) − c_18(y_i))` for curves 21 and 22, with
/// `s(i) = sin(π (i − 4) / 7)`; x and z unchanged. The left eye: the same
/// with i → 24 − i.
///
/// The eye's picture lies between curves 18 and 20 in the texture, so it
/// closes with them and the upper lid's skin covers it.
pub fn eye_close(neutral: &FaceModel, left: bool) -> Displacement {
    let c = |j: usize, i: usize| neutral.point(j, i);
    let mut d = zero();
    for i in 5..=10 {
        let p = if left { POINTS + 1 - i } else { i };
        let s = eye_profile(i);
        let lid_fall = c(20, p).y - c(18, p).y;
        for (j, f) in EYE_CLOSE {
            let height = if j <= 20 { c(j, p).y - c(18, p).y } else { lid_fall };
            d[j - 1][p - 1] = DVec3::new(0.0, -s * f * height, 0.0);
        }
    }
    d
}

/// How much of the full shift each curve of the lower lip and chin takes in
/// [`lip_shift`], for curves 3..7: the lip's top (curve 7) all of it, fading
/// towards the chin.
pub const LIP_SHIFT: [f64; 5] = [0.3, 0.55, 0.8, 0.95, 1.0];

/// The full sideways shift of the lower lip, as a fraction of the mouth's
/// width (the distance between its corners on curve 7).
pub const LIP_SHIFT_WIDTH: f64 = 0.2;

/// A sideways shift of the lower lip (ours, after the paper's Figure 7): for
/// curves j = 3..7 and points i = 6..18,
/// `x ± = ε(j) sin(π (i − 6) / 12) · 0.2 |c_7(x_18) − c_7(x_6)|`
/// (+ towards the face's left, − its right), with ε of [`LIP_SHIFT`]; y and
/// z unchanged. The mouth's corners and the upper lip (curve 8 up) stay, so
/// the lower lip slides under the upper one.
pub fn lip_shift(neutral: &FaceModel, left: bool) -> Displacement {
    let c = |j: usize, i: usize| neutral.point(j, i);
    let width = (c(7, 18).x - c(7, 6).x).abs();
    let sign = if left { 1.0 } else { -1.0 };
    let mut d = zero();
    for (k, e) in LIP_SHIFT.iter().enumerate() {
        let j = k + 3;
        // The sine is zero at the corners, 6 and 18: they are left exactly where they are.
        for i in 7..=17 {
            let s = (PI * (i as f64 - 6.0) / 12.0).sin();
            d[j - 1][i - 1].x = sign * e * s * LIP_SHIFT_WIDTH * width;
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
    use crate::face;

    #[test]
    fn a_bump_by_hand() {
        // The grid face: curve j at y = j, so the span from curve 7 to 11 is 4.
        let bump = Bump {
            curves: &[(5, 0.8)],
            centre: 6.0,
            inward: 6.0,
            outward: 5.0,
            motion: [0.1, 0.3, -0.1],
            unit: Span::Height { low: 7, high: 11, point: 12 },
        };
        let (mut right, mut left) = (zero(), zero());
        bump.add_to(&grid_face(), false, &mut right);
        bump.add_to(&grid_face(), true, &mut left);
        // Point 9, 3 points in: s = cos²(π 3/12) = ½; Δ = 0.8 · ½ · 4 · (−0.1, 0.3, −0.1).
        assert!((right[4][8] - DVec3::new(-0.16, 0.48, -0.16)).length() < 1e-12, "{}", right[4][8]);
        // Its mirror, point 15, moves towards the face's left.
        assert!((left[4][14] - DVec3::new(0.16, 0.48, -0.16)).length() < 1e-12, "{}", left[4][14]);
        // Point 3, 3 points out of a reach of 5: s = cos²(0.3π).
        let s = (0.3 * PI).cos().powi(2);
        assert!((right[4][2].y - 0.8 * s * 4.0 * 0.3).abs() < 1e-12);
        // Nothing at or past the reach, nothing on other curves, the centre moves fully.
        assert_eq!((right[4][11], right[4][0], right[5][5]), (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO));
        assert!((right[4][5].y - 0.8 * 4.0 * 0.3).abs() < 1e-12);
    }

    #[test]
    fn the_upper_lid_comes_down_onto_the_lower_mid_eye() {
        // The grid face: curve j at y = j, so c20 − c18 = 2.
        let d = eye_close(&grid_face(), false);
        let mid = (PI * 3.0 / 7.0).sin(); // i = 7
        assert!((d[19][6].y + mid * 2.0).abs() < 1e-12, "upper lid at point 7: {}", d[19][6]);
        assert!((d[18][6].y + mid * 1.0).abs() < 1e-12, "curve 19");
        assert!((d[20][6].y + mid * 0.5 * 2.0).abs() < 1e-12, "curve 21 follows by half");
        assert_eq!(d[17], [DVec3::ZERO; POINTS], "the lower lid stays");
        assert_eq!(d[19][3], DVec3::ZERO, "outside the eye nothing moves");
    }

    #[test]
    fn the_lower_lip_shifts_sideways_and_the_corners_stay() {
        // The grid face: mouth width on curve 7 = 12.
        let left = lip_shift(&grid_face(), true);
        assert!((left[6][11].x - 0.2 * 12.0).abs() < 1e-12, "the lip's middle moves by a fifth of the mouth");
        assert!((left[2][11].x - 0.3 * 0.2 * 12.0).abs() < 1e-12, "curve 3 by 0.3 of that");
        assert_eq!((left[6][5], left[6][17]), (DVec3::ZERO, DVec3::ZERO), "the corners stay");
        assert_eq!(left[7], [DVec3::ZERO; POINTS], "the upper lip stays");
        let right = lip_shift(&grid_face(), false);
        assert!((right[6][11].x + left[6][11].x).abs() < 1e-12, "the right shift is the left one reversed");
        // On james, the points of each moved curve stay in order across the face.
        let james = face::builtin("james").unwrap();
        for d in [lip_shift(&james, true), lip_shift(&james, false)] {
            for j in 3..=7 {
                for i in 1..POINTS {
                    let (a, b) = (james.point(j, i).x + d[j - 1][i - 1].x, james.point(j, i + 1).x + d[j - 1][i].x);
                    assert!(a < b, "curve {j}: points {i} and {} cross", i + 1);
                }
            }
        }
    }

    #[test]
    fn a_closed_eye_keeps_its_curves_in_order_and_the_left_mirrors_the_right() {
        let f = face::analytic_test_face();
        let (r, l) = (eye_close(&f, false), eye_close(&f, true));
        for j in 0..28 {
            for i in 0..POINTS {
                assert!((r[j][i] - l[j][POINTS - 1 - i]).length() < 1e-12);
            }
        }
        let james = face::builtin("james").unwrap();
        let d = eye_close(&james, false);
        for i in 5..=10 {
            let y = |j: usize| james.point(j, i).y + d[j - 1][i - 1].y;
            assert!(y(18) < y(19) && y(19) < y(20) && y(20) < y(21) && y(21) < y(22), "point {i}");
            if (6..=9).contains(&i) {
                let open = james.point(20, i).y - james.point(18, i).y;
                assert!(y(20) - y(18) < 0.25 * open, "mid-eye point {i} is closed to a quarter");
            }
        }
    }
}
