//! What lies behind the face's surface: the eyeballs behind the lids and
//! the mouth's interior (teeth on their arches, the jaw's hinge), and where
//! the surface opens onto them.
//!
//! The PDE surface stays one closed surface (ours, issue 31): between an
//! eye's corners the band of the (U, V) domain between the lids' curves
//! (18 and 20), and between the mouth's corners the band between the lips'
//! curves (7 and 8), is an **opening**, a lens-shaped region whose image on
//! the surface is the eye's fissure or the parted lips. A renderer shades
//! an opening's fragments from a ray cast onto what lies behind it (the
//! eyeball, the teeth and tongue), so that nothing behind the surface can
//! poke through it or show through a gap: where the lids close, the band's
//! image closes with them. The anatomy is fixed to the skull (the eyes) or
//! to the jaw (the lower teeth); expressions move it by a pose (gaze, the
//! jaw's turn), not by moving these numbers.
//!
//! Every model has an anatomy: its file's, or one placed from its curves
//! ([`Anatomy::placed`]) for a file that gives none (version 1).

use std::f64::consts::PI;

use glam::DVec3;

use crate::face::{FaceModel, MIDLINE_POINT, POINTS, SAMPLES};

/// An eyeball behind the lids (centimetres, the model's frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    /// The eyeball's centre.
    pub centre: DVec3,
    /// The eyeball's (the sclera's) radius: about 1.2 cm in an adult.
    pub radius: f64,
    /// Where the eye looks at rest: a unit vector, +z straight ahead.
    pub gaze: DVec3,
    /// The iris's radius, as the radius of the limbus's circle on the
    /// eyeball: about 0.59 cm (an 11.7 mm iris).
    pub iris_radius: f64,
    /// The iris's colour, sRGB, each in [0, 1].
    pub iris_colour: [f64; 3],
}

/// A row of teeth on an elliptic arch, seen from above: the front of the
/// teeth runs along `x = a sin φ`, `z = z_edge − b (1 − cos φ)` for
/// `|φ| < MAX_ARCH_ANGLE`, with a the arch's half-width and b its depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arch {
    /// The incisal edge's point on the midline, at the teeth's front.
    pub edge: DVec3,
    /// The arch's half-width a (cm).
    pub half_width: f64,
    /// The arch's depth b, from the incisors back to its centre (cm).
    pub depth: f64,
    /// The crowns' height, from the incisal edge to the gums (cm).
    pub height: f64,
}

/// The half-angle of an arch that carries teeth: the incisors to the
/// second molars.
pub const MAX_ARCH_ANGLE: f64 = 75.0 * PI / 180.0;

/// The mouth's interior: the upper teeth (fixed to the skull), the lower
/// teeth (carried by the jaw), and the axis the jaw turns about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mouth {
    pub upper_teeth: Arch,
    pub lower_teeth: Arch,
    /// A point on the jaw's hinge axis, which runs along x (the
    /// temporomandibular joints, just in front of the ears); its x is 0.
    pub jaw_hinge: DVec3,
}

/// The eyes (the face's right, then its left) and the mouth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anatomy {
    pub eyes: [Eye; 2],
    pub mouth: Mouth,
}

/// The iris colour of an eye placed with no photograph to sample: a
/// mid brown.
pub const DEFAULT_IRIS_COLOUR: [f64; 3] = [0.36, 0.25, 0.16];

/// Ratios of the placement (ours, from adult anatomy: a fissure of about
/// 2.8 cm, an eyeball of 2.4 cm, an iris of 1.17 cm; a mouth of about 5 cm
/// between its corners, the incisors about 1 cm behind the upper lip's
/// front, an arch about 5 cm wide and 3.5 cm deep, crowns about 1 cm).
mod ratio {
    /// The eyeball's radius per fissure width (corner to corner).
    pub const EYE_RADIUS: f64 = 0.43;
    /// The iris's radius per eyeball radius.
    pub const IRIS: f64 = 0.49;
    /// How far the eyeball's front lies behind the surface at the
    /// opening's centre, per eyeball radius (1 mm on james).
    pub const EYE_BEHIND: f64 = 0.08;
    /// Per mouth width (corner to corner): the incisors' front behind the
    /// upper lip's front; the upper incisal edge below the lip line; the
    /// arches' half-widths and depths; the crowns' heights.
    pub const TEETH_BEHIND: f64 = 0.22;
    pub const EDGE_BELOW: f64 = 0.03;
    pub const UPPER_HALF_WIDTH: f64 = 0.53;
    pub const UPPER_DEPTH: f64 = 0.72;
    pub const UPPER_HEIGHT: f64 = 0.21;
    pub const LOWER_HALF_WIDTH: f64 = 0.50;
    pub const LOWER_DEPTH: f64 = 0.70;
    pub const LOWER_HEIGHT: f64 = 0.19;
    /// The overbite (the lower edge above the upper) and the overjet (the
    /// lower teeth behind the upper), per mouth width.
    pub const OVERBITE: f64 = 0.035;
    pub const OVERJET: f64 = 0.05;
    /// The jaw's hinge below the eyes, per eye-to-chin height: the
    /// condyles sit at about the ear canals' height, 1.5 cm below the eyes
    /// (the Frankfort plane runs from the ear canal to the orbit's floor).
    pub const HINGE_BELOW_EYES: f64 = 0.12;
}

/// The farthest an eye turns from its rest gaze to follow a point (ours,
/// issue 31: the element's `look-at`), as yaw and pitch in radians: eyes
/// move comfortably about ±25° across and ±15° up and down before the head
/// turns with them, and the lids, which a point does not move, still frame
/// the iris there.
pub const MAX_LOOK: [f64; 2] = [25.0 * PI / 180.0, 15.0 * PI / 180.0];

impl Eye {
    /// The eye's gaze turned towards `target`, a point in the model's frame
    /// (ours): with `d = target − centre`, the yaw `ψ = atan2(d_x, d_z)` and
    /// the pitch `θ = atan2(d_y, |(d_x, d_z)|)`, each held within
    /// [`MAX_LOOK`] of the rest gaze's own, give `(sin ψ cos θ, sin θ,
    /// cos ψ cos θ)`. A target at the eye's centre, or not finite, leaves
    /// the rest gaze.
    pub fn towards(&self, target: DVec3) -> DVec3 {
        let d = target - self.centre;
        if !d.is_finite() || d == DVec3::ZERO {
            return self.gaze;
        }
        let (rest_yaw, rest_pitch) = (self.gaze.x.atan2(self.gaze.z), self.gaze.y.clamp(-1.0, 1.0).asin());
        let yaw = d.x.atan2(d.z).clamp(rest_yaw - MAX_LOOK[0], rest_yaw + MAX_LOOK[0]);
        let pitch = d.y.atan2(d.x.hypot(d.z)).clamp(rest_pitch - MAX_LOOK[1], rest_pitch + MAX_LOOK[1]);
        DVec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos())
    }

    /// The eyeballs' radius for fissures (corner to corner) of `right` and
    /// `left` widths: [`ratio::EYE_RADIUS`] of their mean (both eyeballs
    /// are one size, though fissures, and landmarks, differ).
    pub fn radius_for(right: f64, left: f64) -> f64 {
        ratio::EYE_RADIUS * 0.5 * (right + left)
    }

    /// An eye of `radius` placed from its opening: its corners `outer` and
    /// `inner`, and `front`, the surface's point at the opening's centre.
    /// Its centre lies midway between the corners across and at `front`'s
    /// height, its front [`ratio::EYE_BEHIND`] of the radius behind
    /// `front`; it looks straight ahead (+z).
    pub fn placed(outer: DVec3, inner: DVec3, front: DVec3, radius: f64, iris_colour: [f64; 3]) -> Eye {
        let apex = front.z - ratio::EYE_BEHIND * radius;
        Eye {
            centre: DVec3::new(0.5 * (outer.x + inner.x), front.y, apex - radius),
            radius,
            gaze: DVec3::Z,
            iris_radius: ratio::IRIS * radius,
            iris_colour,
        }
    }
}

impl Mouth {
    /// The mouth placed from its `corners` (the face's right, then left),
    /// the midline's `lip_line` and `upper_lip` (the upper lip's front on
    /// the midline), and the face's `eyes` and `chin` heights. The teeth
    /// and arches scale with the mouth's width W (see [`ratio`]); the jaw's
    /// hinge lies [`ratio::HINGE_BELOW_EYES`] of the eyes-to-chin height
    /// below the eyes, at `hinge_z` (the face's edge there: in front of the
    /// ears).
    pub fn placed(corners: [DVec3; 2], lip_line: DVec3, upper_lip: DVec3, eyes: f64, chin: f64, hinge_z: f64) -> Mouth {
        let w = (corners[1].x - corners[0].x).abs();
        let upper_edge = DVec3::new(0.0, lip_line.y - ratio::EDGE_BELOW * w, upper_lip.z - ratio::TEETH_BEHIND * w);
        let lower_edge = upper_edge + DVec3::new(0.0, ratio::OVERBITE * w, -ratio::OVERJET * w);
        Mouth {
            upper_teeth: Arch {
                edge: upper_edge,
                half_width: ratio::UPPER_HALF_WIDTH * w,
                depth: ratio::UPPER_DEPTH * w,
                height: ratio::UPPER_HEIGHT * w,
            },
            lower_teeth: Arch {
                edge: lower_edge,
                half_width: ratio::LOWER_HALF_WIDTH * w,
                depth: ratio::LOWER_DEPTH * w,
                height: ratio::LOWER_HEIGHT * w,
            },
            jaw_hinge: DVec3::new(0.0, eyes - ratio::HINGE_BELOW_EYES * (eyes - chin), hinge_z),
        }
    }

    /// The mouth's width, corner to corner, as placed (the upper arch's
    /// half-width over its ratio).
    pub fn width(&self) -> f64 {
        self.upper_teeth.half_width / ratio::UPPER_HALF_WIDTH
    }
}

impl Anatomy {
    /// The irises' colour in linear light, both eyes' mean (one material
    /// in an export).
    pub fn iris_linear(&self) -> [f32; 3] {
        let linear = |c: f64| if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) };
        std::array::from_fn(|k| {
            (0.5 * (linear(self.eyes[0].iris_colour[k]) + linear(self.eyes[1].iris_colour[k]))) as f32
        })
    }

    /// The anatomy placed from a model's curves, by the landmark layout
    /// (conventions §2): each eye's corners are points 5 and 10 (14 and 19)
    /// of curve 19, its centre's front the surface between them
    /// (interpolated on curve 19 at point 7.5, 16.5), its iris
    /// [`DEFAULT_IRIS_COLOUR`]; the mouth's corners are points 6 and 18
    /// between curves 7 and 8, the lip line between them on the midline,
    /// the upper lip's front curve 8's point 12; the jaw's hinge at the
    /// face's edge (point 1's and 23's mean z) on the curve nearest its
    /// height. What a model file with no anatomy (version 1) gets.
    pub fn placed(model: &FaceModel) -> Anatomy {
        let p = |j: usize, i: usize| model.point(j, i);
        let between = |a: DVec3, b: DVec3| 0.5 * (a + b);
        let side = |left: bool, i: usize| if left { POINTS + 1 - i } else { i };
        let width = |left: bool| p(19, side(left, 5)).distance(p(19, side(left, 10)));
        let radius = Eye::radius_for(width(false), width(true));
        let eye = |left: bool| {
            let front = between(p(19, side(left, 7)), p(19, side(left, 8)));
            Eye::placed(p(19, side(left, 5)), p(19, side(left, 10)), front, radius, DEFAULT_IRIS_COLOUR)
        };
        let corners = [between(p(7, 6), p(8, 6)), between(p(7, 18), p(8, 18))];
        let m = MIDLINE_POINT;
        let lip_line = between(p(7, m), p(8, m));
        let (eyes, chin) = (p(19, m).y, p(1, m).y);
        let hinge_y = eyes - ratio::HINGE_BELOW_EYES * (eyes - chin);
        let nearest = (1..=model.curves().len())
            .min_by(|&a, &b| (p(a, m).y - hinge_y).abs().total_cmp(&(p(b, m).y - hinge_y).abs()))
            .expect("a model has curves");
        let hinge_z = between(p(nearest, 1), p(nearest, POINTS)).z;
        Anatomy { eyes: [eye(false), eye(true)], mouth: Mouth::placed(corners, lip_line, p(8, m), eyes, chin, hinge_z) }
    }

    /// Checks the anatomy against `model`: every number finite; the
    /// eyeballs and teeth of positive size and smaller than the face; each
    /// iris smaller than its eyeball; gazes of unit length (within 1e-6)
    /// looking forward; colours in [0, 1]; the right eye on the face's
    /// right (x < 0), the left on its left; every point within the face's
    /// box, grown by half its size.
    pub fn check(&self, model: &FaceModel) -> Result<(), AnatomyError> {
        let size = model.size();
        let (lo, hi) = model.bounds();
        let margin = DVec3::splat(0.5 * size);
        let point = |what: &'static str, p: DVec3| {
            if !p.is_finite() {
                return Err(AnatomyError::NonFinite { what });
            }
            if p.cmplt(lo - margin).any() || p.cmpgt(hi + margin).any() {
                return Err(AnatomyError::OutsideFace { what, at: p.to_array() });
            }
            Ok(())
        };
        let length = |what: &'static str, l: f64, most: f64| {
            if l.is_finite() && l > 0.0 && l <= most {
                Ok(())
            } else {
                Err(AnatomyError::Length { what, value: l, most })
            }
        };
        for (k, eye) in self.eyes.iter().enumerate() {
            let [centre, radius, gaze, iris, colour] = EYE_FIELDS[k];
            point(centre, eye.centre)?;
            length(radius, eye.radius, 0.25 * size)?;
            length(iris, eye.iris_radius, eye.radius)?;
            if !(eye.gaze.is_finite() && (eye.gaze.length() - 1.0).abs() <= 1e-6 && eye.gaze.z > 0.0) {
                return Err(AnatomyError::Gaze { what: gaze, gaze: eye.gaze.to_array() });
            }
            if !eye.iris_colour.iter().all(|c| (0.0..=1.0).contains(c)) {
                return Err(AnatomyError::Colour { what: colour, colour: eye.iris_colour });
            }
        }
        if !(self.eyes[0].centre.x < 0.0 && self.eyes[1].centre.x > 0.0) {
            return Err(AnatomyError::Sides { right: self.eyes[0].centre.x, left: self.eyes[1].centre.x });
        }
        let mouth = &self.mouth;
        for (arch, [edge, half_width, depth, height]) in
            [(&mouth.upper_teeth, ARCH_FIELDS[0]), (&mouth.lower_teeth, ARCH_FIELDS[1])]
        {
            point(edge, arch.edge)?;
            length(half_width, arch.half_width, 0.5 * size)?;
            length(depth, arch.depth, 0.5 * size)?;
            length(height, arch.height, 0.25 * size)?;
        }
        point("mouth.jaw_hinge", mouth.jaw_hinge)
    }
}

/// The fields of each eye, as errors name them.
const EYE_FIELDS: [[&str; 5]; 2] = [
    ["eyes[0].centre", "eyes[0].radius", "eyes[0].gaze", "eyes[0].iris_radius", "eyes[0].iris_colour"],
    ["eyes[1].centre", "eyes[1].radius", "eyes[1].gaze", "eyes[1].iris_radius", "eyes[1].iris_colour"],
];
/// The fields of each arch, as errors name them.
const ARCH_FIELDS: [[&str; 4]; 2] = [
    ["mouth.upper_teeth.edge", "mouth.upper_teeth.half_width", "mouth.upper_teeth.depth", "mouth.upper_teeth.height"],
    ["mouth.lower_teeth.edge", "mouth.lower_teeth.half_width", "mouth.lower_teeth.depth", "mouth.lower_teeth.height"],
];

/// Why a model's anatomy was refused, naming the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnatomyError {
    #[error("{what} is not finite")]
    NonFinite { what: &'static str },
    #[error("{what} is {at:?}, outside the face (its points' box, grown by half its size)")]
    OutsideFace { what: &'static str, at: [f64; 3] },
    #[error("{what} is {value}; it must be more than 0 and at most {most}")]
    Length { what: &'static str, value: f64, most: f64 },
    #[error("{what} is {gaze:?}; a gaze is a unit vector looking forward (z > 0)")]
    Gaze { what: &'static str, gaze: [f64; 3] },
    #[error("{what} is {colour:?}; a colour's components run from 0 to 1")]
    Colour { what: &'static str, colour: [f64; 3] },
    #[error("the eyes are on the wrong sides: eyes[0] (the face's right) is at x = {right}, eyes[1] at x = {left}; the face's right is −x")]
    Sides { right: f64, left: f64 },
}

/// An opening of the surface, in the (U, V) domain (conventions §3): the
/// band between three curves' rows `u = [U_lower, U_middle, U_upper]` and
/// two points' columns `v = [V_a, V_b]`, with the lens inside it that
/// opens ([`Opening::inside`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opening {
    pub u: [f64; 3],
    pub v: [f64; 2],
    /// The lens's exponents: its upper margin's, its lower margin's.
    pub lens: [f64; 2],
}

/// The eyes' lens: the upper lid arched fuller than the lower.
pub const EYE_LENS: [f64; 2] = [0.35, 0.55];
/// The mouth's lens: nearly the whole band between the lips, pinched at
/// the corners.
pub const MOUTH_LENS: [f64; 2] = [0.25, 0.25];

/// V of face point i (from 1): `V = v / π` at `v = 2π (i − ½) / 46`.
pub fn point_v(i: usize) -> f64 {
    (2.0 * i as f64 - 1.0) / SAMPLES as f64
}

/// U of curve j (from 1) for knots `u_knots` (the solver's): curve j is
/// knot k of patch p, `j = 3 (p − 1) + k + 1` (the last curve is knot 3
/// of patch 9), at `U = (p − 1 + u_k) / 9`.
pub fn curve_u(j: usize, u_knots: &[f64; 4]) -> f64 {
    let patches = 9;
    let (p, k) = if j == 3 * patches + 1 { (patches, 3) } else { ((j - 1) / 3 + 1, (j - 1) % 3) };
    (p as f64 - 1.0 + u_knots[k]) / patches as f64
}

impl Opening {
    /// The eye's opening: curves 18, 19 and 20, from point 5 to point 10
    /// (the right eye) or 19 to 14 (the left, mirrored: `s` runs from the
    /// outer corner in both).
    pub fn eye(left: bool, u_knots: &[f64; 4]) -> Opening {
        let v = if left { [point_v(19), point_v(14)] } else { [point_v(5), point_v(10)] };
        Opening { u: [18, 19, 20].map(|j| curve_u(j, u_knots)), v, lens: EYE_LENS }
    }

    /// The mouth's opening: between curves 7 and 8 (its middle row midway
    /// between them), from point 6 to point 18.
    pub fn mouth(u_knots: &[f64; 4]) -> Opening {
        let (u7, u8) = (curve_u(7, u_knots), curve_u(8, u_knots));
        Opening { u: [u7, 0.5 * (u7 + u8), u8], v: [point_v(6), point_v(18)], lens: MOUTH_LENS }
    }

    /// Where `(U, V)` lies in the band: `s` from corner a (0) to corner b
    /// (1), and `t`, piecewise linear in U from the lower curve (0) through
    /// the middle one (½) to the upper (1).
    pub fn band(&self, big_u: f64, big_v: f64) -> (f64, f64) {
        let s = (big_v - self.v[0]) / (self.v[1] - self.v[0]);
        let [lo, mid, hi] = self.u;
        let t = if big_u < mid { 0.5 * (big_u - lo) / (mid - lo) } else { 0.5 + 0.5 * (big_u - mid) / (hi - mid) };
        (s, t)
    }

    /// The lens's margins at `s`: `½ − ½ sin(π s)^k_lower` and
    /// `½ + ½ sin(π s)^k_upper`, times `open` (1 open, 0 shut to the
    /// middle row). Ours: the corners sit on the middle row.
    pub fn margins(&self, s: f64, open: f64) -> (f64, f64) {
        self.margins_raised(s, open, 0.0)
    }

    /// [`Opening::margins`] with the lower margin raised towards the middle
    /// row by `raise` (0 none, 1 all the way): `½ − ½ open (1 − raise)
    /// sin(π s)^k_lower` (a lower lid pushed up over the eye).
    pub fn margins_raised(&self, s: f64, open: f64, raise: f64) -> (f64, f64) {
        let sine = (PI * s.clamp(0.0, 1.0)).sin().max(0.0);
        let lower = 0.5 - 0.5 * open * (1.0 - raise) * sine.powf(self.lens[1]);
        (lower, 0.5 + 0.5 * open * sine.powf(self.lens[0]))
    }

    /// Whether `(U, V)` lies inside the lens (with `open` as in
    /// [`Opening::margins`]): `0 < s < 1` and between the margins. The
    /// renderer's `opening_cover` is this, with its edge softened over a
    /// pixel.
    pub fn inside(&self, big_u: f64, big_v: f64, open: f64) -> bool {
        self.inside_raised(big_u, big_v, open, 0.0)
    }

    /// [`Opening::inside`] with the lower margin raised by `raise`.
    pub fn inside_raised(&self, big_u: f64, big_v: f64, open: f64, raise: f64) -> bool {
        let (s, t) = self.band(big_u, big_v);
        let (lower, upper) = self.margins_raised(s, open, raise);
        s > 0.0 && s < 1.0 && t > lower && t < upper
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::face;
    use crate::pde::{SolverOptions, DEFAULT_U_KNOTS};

    #[test]
    fn curves_and_points_sit_where_the_conventions_put_them() {
        let k = DEFAULT_U_KNOTS;
        assert_eq!(curve_u(1, &k), 0.0);
        assert!((curve_u(7, &k) - 2.0 / 9.0).abs() < 1e-15, "curve 7 starts patch 3");
        assert!((curve_u(8, &k) - (2.0 + 1.0 / 3.0) / 9.0).abs() < 1e-15);
        assert!((curve_u(19, &k) - 6.0 / 9.0).abs() < 1e-15, "curve 19 starts patch 7");
        assert_eq!(curve_u(28, &k), 1.0);
        assert_eq!(point_v(12), 0.5, "point 12 on the midline");
        assert!((point_v(1) - 1.0 / 46.0).abs() < 1e-15 && (point_v(23) - 45.0 / 46.0).abs() < 1e-15);
        // Uneven knots move the inner curves only.
        let uneven = [0.0, 0.25, 0.6, 1.0];
        assert!((curve_u(8, &uneven) - 2.25 / 9.0).abs() < 1e-15 && curve_u(10, &uneven) == curve_u(10, &k));
    }

    #[test]
    fn a_lens_by_hand() {
        let eye = Opening::eye(false, &DEFAULT_U_KNOTS);
        // Mid-eye (s = ½) the margins are the lids' curves; curve 19 is t = ½.
        assert_eq!(eye.margins(0.5, 1.0), (0.0, 1.0));
        let (s, t) = eye.band(curve_u(19, &DEFAULT_U_KNOTS), 0.5 * (point_v(5) + point_v(10)));
        assert!((s - 0.5).abs() < 1e-12 && (t - 0.5).abs() < 1e-12);
        // At s = 1/6, sin = ½: the upper margin ½ + ½ · 0.5^0.35.
        let (lower, upper) = eye.margins(1.0 / 6.0, 1.0);
        assert!((upper - (0.5 + 0.5 * 0.5f64.powf(0.35))).abs() < 1e-12);
        assert!((lower - (0.5 - 0.5 * 0.5f64.powf(0.55))).abs() < 1e-12);
        // Closed, the lens is the middle row alone: nothing is inside.
        assert_eq!(eye.margins(0.3, 0.0), (0.5, 0.5));
        let middle = curve_u(19, &DEFAULT_U_KNOTS);
        assert!(eye.inside(middle, 0.5 * (point_v(5) + point_v(10)), 1.0));
        assert!(!eye.inside(middle, 0.5 * (point_v(5) + point_v(10)), 0.0));
        assert!(!eye.inside(middle, point_v(4), 1.0), "outside the corners");
        // The left eye mirrors the right: s runs from its outer corner too.
        let left = Opening::eye(true, &DEFAULT_U_KNOTS);
        let (s, _) = left.band(middle, point_v(19));
        assert_eq!(s, 0.0);
    }

    #[test]
    fn every_built_in_face_places_an_anatomy_that_it_passes() {
        for name in face::BUILTIN_MODELS {
            let model = face::builtin(name).unwrap();
            let anatomy = Anatomy::placed(&model);
            anatomy.check(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
            let surface = face::surface(&model, &SolverOptions::default()).unwrap();
            for (k, eye) in anatomy.eyes.iter().enumerate() {
                // Behind the lids: the eyeball's front lies behind the
                // surface at the opening's centre (curve 19, mid-eye), by
                // 0.05 to 0.15 of its radius, and between the corners.
                let opening = Opening::eye(k == 1, &DEFAULT_U_KNOTS);
                let v = 0.5 * (opening.v[0] + opening.v[1]) * PI;
                let front = surface.eval(6, 0.0, v).position;
                let behind = front.z - (eye.centre.z + eye.radius);
                assert!(behind > 0.05 * eye.radius && behind < 0.15 * eye.radius, "{name} eye {k}: {behind}");
                assert!((front.x - eye.centre.x).abs() < 0.15 * eye.radius, "{name} eye {k}: {front} {}", eye.centre);
                let (a, b) = if k == 0 { (5, 10) } else { (14, 19) };
                let (x0, x1) = (model.point(19, a).x, model.point(19, b).x);
                assert!(eye.centre.x > x0.min(x1) && eye.centre.x < x0.max(x1), "{name} eye {k}");
            }
            let mouth = anatomy.mouth;
            // The teeth behind the lips on the midline, the lower edge above
            // the upper one (the overbite), the hinge behind the teeth.
            assert!(mouth.upper_teeth.edge.z < model.point(8, 12).z - 0.5, "{name}");
            assert!(mouth.lower_teeth.edge.y > mouth.upper_teeth.edge.y, "{name}");
            assert!(mouth.jaw_hinge.z < mouth.lower_teeth.edge.z - 2.0, "{name}");
            assert!(mouth.jaw_hinge.y > model.point(7, 12).y && mouth.jaw_hinge.y < model.point(19, 12).y, "{name}");
        }
        // james, by hand: fissures of about 2.9 cm give eyeballs of about 1.25 cm.
        let james = face::builtin("james").unwrap();
        let eyes = Anatomy::placed(&james).eyes;
        let width = |a: usize, b: usize| james.point(19, a).distance(james.point(19, b));
        let mean = 0.5 * (width(5, 10) + width(14, 19));
        assert!((eyes[0].radius - 0.43 * mean).abs() < 1e-12 && (eyes[0].radius - 1.25).abs() < 0.1, "{eyes:?}");
        assert_eq!(eyes[0].radius, eyes[1].radius, "one size");
    }

    #[test]
    fn a_bad_anatomy_is_named() {
        let model = face::builtin("james").unwrap();
        let good = Anatomy::placed(&model);
        let check = |f: &dyn Fn(&mut Anatomy)| {
            let mut a = good;
            f(&mut a);
            a.check(&model).unwrap_err().to_string()
        };
        assert!(check(&|a| a.eyes[1].radius = -1.0).contains("eyes[1].radius"));
        assert!(check(&|a| a.eyes[0].iris_radius = 5.0).contains("eyes[0].iris_radius"));
        assert!(check(&|a| a.eyes[0].centre.x = f64::NAN).contains("eyes[0].centre is not finite"));
        assert!(check(&|a| a.eyes[0].gaze = DVec3::new(0.0, 0.0, 2.0)).contains("unit vector"));
        assert!(check(&|a| a.eyes[1].iris_colour = [0.5, 1.5, 0.0]).contains("eyes[1].iris_colour"));
        assert!(check(&|a| a.eyes.swap(0, 1)).contains("wrong sides"));
        assert!(check(&|a| a.mouth.lower_teeth.height = 0.0).contains("mouth.lower_teeth.height"));
        assert!(check(&|a| a.mouth.jaw_hinge.z = 1e4).contains("mouth.jaw_hinge"));
    }
}
