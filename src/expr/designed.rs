//! Transforms the paper shows without formulas, designed in its style: a
//! displacement of the points of a region, with a smooth sine-like profile
//! across the region, scaled by the local spacing between curves.

use std::f64::consts::PI;

use glam::DVec3;

use crate::expr::paper::{zero, Displacement};
use crate::expr::pose::Pose;
use crate::face::{FaceModel, CURVES, MIDLINE_POINT, POINTS};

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

/// A turn of the jaw about its hinge (ours, issue 31): the jaw drop
/// (AU26), the mouth stretch (AU27) and the tongue's show (AU19) are
/// each one, at intensity 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jaw {
    /// The turn, radians (opening positive).
    pub turn: f64,
    /// The slide down and forward with it, each per mouth width: as the
    /// jaw opens wide its condyles glide down and forward onto their
    /// eminences, so that the chin drops more than it swings back (pure
    /// rotation about the joints took the lower lip back as far as down).
    pub slide: [f64; 2],
    /// How far it puts the tongue out ([`Pose::tongue_out`]).
    pub tongue: f64,
}

/// The share of the jaw's movement that the mouth's corners, and the
/// cheeks beside and above them, take (the rest of the lower face takes
/// all of it, the upper lip's middle none).
pub const JAW_CORNER: f64 = 0.4;
/// Over what height above the lip line the cheeks' share falls to
/// nothing, per lip-to-nose height ([`facs::MOUTH`](crate::expr::facs::MOUTH)):
/// gently enough that at AU27 no curve meets the one above (the curves
/// beside the corners are 1 to 2 mm apart).
pub const JAW_ABOVE: f64 = 1.4;
/// Over what height below the lip line the lower face's share beside the
/// mouth rises from the corners' to all of it, per lip-to-nose height.
pub const JAW_BELOW: f64 = 1.0;

/// How far across the mouth a point lies, `q = |x| / (half the mouth's
/// width)`, as the jaw's weights take it: 1 up to `q = 0.4`, falling as
/// `cos²` to 0 at the corners (`q = 1`), 0 beyond.
fn inside_mouth(q: f64) -> f64 {
    if q <= 0.4 {
        1.0
    } else if q >= 1.0 {
        0.0
    } else {
        (0.5 * PI * (q - 0.4) / 0.6).cos().powi(2)
    }
}

/// `smoothstep(0, 1, x)`: 0 below 0, 1 above 1, `3x² − 2x³` between.
fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The share `w` of the jaw's movement that face point `(j, i)` takes
/// (ours): with `m` [`inside_mouth`] of the point's neutral x, `k`
/// [`JAW_CORNER`], `h` its height above the lip line (the midline's mean
/// of curves 7 and 8) and H the lip-to-nose height,
/// - on curves 1–7 (the jaw's side of the lips):
///   `w = m + (1 − m) (k + (1 − k) smoothstep(−h / (JAW_BELOW H)))`;
/// - on curves 8 and up: `w = (1 − m) k (1 − smoothstep(h / (JAW_ABOVE H)))`.
///
/// So the lower lip's middle and the chin move wholly with the jaw and the
/// upper lip's middle stays, which parts the lips as a lens between the
/// corners, and the corners and the cheeks take a share that fades with
/// height, so that each curve there keeps above the one below.
pub fn jaw_weight(neutral: &FaceModel, j: usize, i: usize) -> f64 {
    let m = MIDLINE_POINT;
    let lip = 0.5 * (neutral.point(7, m).y + neutral.point(8, m).y);
    let height = crate::expr::facs::MOUTH.length(neutral, false);
    let half_width = 0.5 * (neutral.point(7, 18).x - neutral.point(7, 6).x).abs();
    let p = neutral.point(j, i);
    let inside = inside_mouth(p.x.abs() / half_width);
    let h = p.y - lip;
    if j <= 7 {
        inside + (1.0 - inside) * (JAW_CORNER + (1.0 - JAW_CORNER) * smoothstep(-h / (JAW_BELOW * height)))
    } else {
        (1.0 - inside) * JAW_CORNER * (1.0 - smoothstep(h / (JAW_ABOVE * height)))
    }
}

/// The jaw's rigid movement at intensity 1 (ours), which the lower teeth
/// take: a point p goes to `h + R(θ) (p − h) + W (0, −s_down, s_forward)`,
/// with h the model's `jaw_hinge`, R the turn by θ about the x axis
/// (`y' = y cos θ − z sin θ`, `z' = y sin θ + z cos θ`, so θ > 0 drops the
/// chin and takes it back), s the slide and W the mouth's width (the
/// anatomy's). Returned as the movement, `p' − p`.
pub fn jaw_motion(neutral: &FaceModel, jaw: &Jaw, p: DVec3) -> DVec3 {
    let mouth = &neutral.anatomy().mouth;
    let r = p - mouth.jaw_hinge;
    let (sin, cos) = jaw.turn.sin_cos();
    let turned = DVec3::new(r.x, r.y * cos - r.z * sin, r.y * sin + r.z * cos);
    turned - r + mouth.width() * DVec3::new(0.0, -jaw.slide[0], jaw.slide[1])
}

/// How much of the jaw's movement the points i of every curve take, by
/// the depth z of point i of the lip line (curve 7):
/// `clamp((z − z_h) / (z_e − z_h), 0, 1)`, with `z_h` the hinge's depth and
/// `z_e` the lower incisal edge's. The face's sides, near the hinge, are a
/// mask's edge, which the jaw's turn barely moves. (Taken per point across
/// the face, not per face point: the chin's underside lies behind the
/// curve above it, and took less of the drop than it, and crossed it.)
fn depth_share(neutral: &FaceModel, i: usize) -> f64 {
    let mouth = &neutral.anatomy().mouth;
    let (hinge, edge) = (mouth.jaw_hinge.z, mouth.lower_teeth.edge.z);
    ((neutral.point(7, i).z - hinge) / (edge - hinge)).clamp(0.0, 1.0)
}

/// How much of the jaw's drop the face's sides take, where its depth share
/// is 0 (they take none of its swing back): dropping by the depth share
/// too, the sides sheared so steeply across points 19 to 23 that seen
/// from the front their strips turned over at AU26 + AU27.
pub const JAW_SIDE_DROP: f64 = 0.4;

/// How much further than the lower teeth a point below them goes as the
/// jaw opens, at the chin's bottom (curve 1), per the teeth's movement: the
/// chin lies about half as far again from the hinge as the incisors.
pub const JAW_REACH: f64 = 0.5;

/// The jaw's movement of face point p at intensity 1 (ours): the lower
/// incisal edge's rigid movement M ([`jaw_motion`] at the edge), scaled by
/// the point's [`jaw_weight`] w, its depth share g ([`depth_share`]) and its
/// reach below the teeth,
/// `Δ = w g (1 + JAW_REACH · clamp((y_e − y) / (y_e − y_chin), 0, 1)) M`.
/// So the lower face drops and swings back with the teeth, the chin
/// furthest, and every curve there keeps above the one below (a rigid turn
/// of each point about the hinge turned the chin's underside up past the
/// curve above it at AU26 + AU27, and swung the jaw's angle back through
/// the mirror plane).
fn jaw_share(neutral: &FaceModel, j: usize, i: usize, motion: DVec3) -> DVec3 {
    let p = neutral.point(j, i);
    let edge = neutral.anatomy().mouth.lower_teeth.edge;
    let chin = neutral.point(1, MIDLINE_POINT).y;
    let reach = ((edge.y - p.y) / (edge.y - chin)).clamp(0.0, 1.0);
    let g = depth_share(neutral, i);
    // Back no further than the point's depth allows: its share of the
    // swing back falls as the square of its depth in front of the mirror
    // plane, per the lower teeth's (the chin's underside curves back
    // towards the plane, and every jaw unit at once took it through).
    let z_mirror = neutral.z_mirror();
    let front = ((p.z - z_mirror) / (edge.z - z_mirror)).clamp(0.0, 1.0);
    let share = jaw_weight(neutral, j, i) * (1.0 + JAW_REACH * reach);
    share * DVec3::new(motion.x, (JAW_SIDE_DROP + (1.0 - JAW_SIDE_DROP) * g) * motion.y, g * front * front * motion.z)
}

/// A turn of the jaw (ours, issue 31): each face point moves by its
/// [`jaw_share`] of the lower incisal edge's rigid movement. The pose
/// carries the turn and that movement, which the lower teeth follow
/// rigidly (turned about the hinge), and the tongue.
pub fn jaw(neutral: &FaceModel, jaw: &Jaw) -> (Displacement, Pose) {
    let edge = neutral.anatomy().mouth.lower_teeth.edge;
    let motion = jaw_motion(neutral, jaw, edge);
    let mut d = zero();
    for (j, row) in d.iter_mut().enumerate().take(CURVES) {
        for (i, point) in row.iter_mut().enumerate() {
            *point = jaw_share(neutral, j + 1, i + 1, motion);
        }
    }
    let pose = Pose { jaw_turn: jaw.turn, jaw_move: motion, tongue_out: jaw.tongue, ..Pose::default() };
    (d, pose)
}

/// How much of the lower lip's parting under an open jaw each curve of it
/// takes back in [`mouth_close`], for curves 4..7: the lip's top all of
/// it, fading towards the chin.
pub const MOUTH_CLOSE: [f64; 4] = [0.25, 0.55, 0.85, 1.0];

/// The lips held together over an open jaw (ours, after ARKit's
/// mouthClose): for curves j = 4..7, every point moves by `−c_j m(q) Δ`,
/// with Δ the jaw `opening`'s movement of the point ([`jaw_share`]), m
/// [`inside_mouth`] of its neutral x, and `c_j` of [`MOUTH_CLOSE`]: so with the jaw open by
/// `opening` at the same weight, the lower lip's middle is back at the
/// upper, the chin still down. Its weight in a state is at most the jaw's
/// (alone it moves nothing).
pub fn mouth_close(neutral: &FaceModel, opening: &Jaw) -> Displacement {
    let half_width = 0.5 * (neutral.point(7, 18).x - neutral.point(7, 6).x).abs();
    let motion = jaw_motion(neutral, opening, neutral.anatomy().mouth.lower_teeth.edge);
    let mut d = zero();
    for (k, c) in MOUTH_CLOSE.iter().enumerate() {
        let j = k + 4;
        for i in 1..=POINTS {
            let p = neutral.point(j, i);
            let inside = inside_mouth(p.x.abs() / half_width);
            d[j - 1][i - 1] = -c * inside * jaw_share(neutral, j, i, motion);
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
