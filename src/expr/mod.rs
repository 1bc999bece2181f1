//! Expressions: analytic transforms of the generating curves (the paper's
//! section 4), with an intensity, combined into expression states, and the
//! expression string that names them.
//!
//! Every transform reads the neutral curves, so a state's curves are the
//! neutral curves plus the sum of each control's displacement times its
//! intensity (conventions §4).
//!
//! This module knows faces, but nothing of GPUs or JavaScript.

mod animation;
mod controls;
mod designed;
mod facs;
mod guard;
mod names;
mod overlay;
mod paper;
mod pose;
mod rig;

use std::fmt;

use glam::DVec3;

use crate::face::{FaceModel, ModelError, CURVES, POINTS};

pub use animation::{Blinker, Easing, Keyframe, Timeline, BLINK_TIME_LIMIT};
pub use controls::{Control, Side};
pub use designed::{
    eye_close, eye_profile, jaw, jaw_motion, jaw_weight, lip_shift, mouth_close, Bump, Jaw, Span, EYE_CLOSE, JAW_ABOVE,
    JAW_BELOW, JAW_CORNER, LIP_SHIFT, LIP_SHIFT_WIDTH, MOUTH_CLOSE,
};
pub use facs::{facs_letter, ActionUnit, Design, Sides, ACTION_UNITS, FACS_LETTERS, JAW_POINT};
pub use names::{arkit_names, Name, Source};
pub use overlay::{colours, LineSet, Overlay, OverlayOptions};
pub use paper::{brow_raise, mouth_open, smile_or_frown, zero, Displacement};
pub use pose::{Crease, Pose, CREASES};
pub use rig::{Rig, TableRig, Weights};

/// Why an expression string or state was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExprError {
    #[error("the expression is {length} bytes long; the longest read is {max} bytes")]
    TooLong { length: usize, max: usize },
    #[error("unknown expression {name:?}{}", suggest(.suggestions))]
    UnknownControl { name: String, suggestions: Vec<&'static str> },
    #[error("the intensity of {name} is not a number or a FACS letter A to E: {text:?}")]
    BadNumber { name: String, text: String },
    #[error("the intensity of {name} is {value}; intensities run from 0 to 1")]
    OutOfRange { name: String, value: f64 },
    #[error("{name} is given twice")]
    Repeated { name: String },
    #[error("item {item} of the expression is empty (two commas, or a comma at an end)")]
    EmptyItem { item: usize },
    #[error("the expression moves the curves out of order: {0}")]
    Invalid(ModelError),
    #[error("the expression moves curve {curve} down through curve {below} at point {point}; lower some intensities")]
    Crossing { curve: usize, below: usize, point: usize },
    #[error("the expression folds curve {curve} over curve {below} between points {point} and {}, seen from the front; lower some intensities", point + 1)]
    Fold { curve: usize, below: usize, point: usize },
}

/// The longest expression string [`Expression::parse`] reads, in bytes:
/// room for every name at once, each with a three-digit intensity (tested),
/// so that any input is answered at once.
pub const MAX_EXPRESSION_LENGTH: usize = 16 * 1024;

/// How many characters of a bad input an error quotes.
pub const QUOTED_CHARS: usize = 40;

/// `text` as an error quotes it: whole up to [`QUOTED_CHARS`] characters,
/// else its start and how long it is, so that a message stays short
/// whatever it was given.
pub fn quoted(text: &str) -> String {
    match text.char_indices().nth(QUOTED_CHARS) {
        None => format!("{text:?}"),
        Some((end, _)) => format!("{:?} (the first {QUOTED_CHARS} of {} bytes)", &text[..end], text.len()),
    }
}

/// `text` shortened to [`QUOTED_CHARS`] characters and "…", for an error's field.
fn short(text: &str) -> String {
    match text.char_indices().nth(QUOTED_CHARS) {
        None => text.to_string(),
        Some((end, _)) => format!("{}…", &text[..end]),
    }
}

fn suggest(names: &[&'static str]) -> String {
    if names.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", names.join(" or "))
    }
}

/// An expression state: names with intensities in [0, 1]. The empty state
/// is the neutral face.
///
/// The state moves each control by the sum, over its names, of intensity
/// times the control's weight in the name, up to 1 ([`Expression::weights`]):
/// names that share a control add up, but no control goes past its own full
/// movement (`smile:0.6, au12:0.2` pulls the lip corners by 0.8, `smile,
/// au12:0.5` by 1). Ours: overlapping names (a preset and a slider, a
/// tracker's left and right) then never fold the face by doubling a
/// control.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expression {
    items: Vec<(Name, f64)>,
}

impl Expression {
    /// The neutral face.
    pub fn neutral() -> Self {
        Self::default()
    }

    /// This state with `name` at `intensity` (replacing any it had).
    pub fn with(mut self, name: Name, intensity: f64) -> Result<Self, ExprError> {
        self.set(name, intensity)?;
        Ok(self)
    }

    /// Sets `name` to `intensity` (replacing any it had; 0 keeps it, at 0).
    pub fn set(&mut self, name: Name, intensity: f64) -> Result<(), ExprError> {
        check_intensity(name.as_str(), intensity)?;
        match self.items.iter_mut().find(|(n, _)| *n == name) {
            Some(item) => item.1 = intensity,
            None => self.items.push((name, intensity)),
        }
        Ok(())
    }

    /// This state with `control` at `intensity`.
    pub fn with_control(self, control: Control, intensity: f64) -> Result<Self, ExprError> {
        self.with(Name::of(control), intensity)
    }

    pub fn items(&self) -> &[(Name, f64)] {
        &self.items
    }

    /// The intensity of `name` in this state (0 when absent).
    pub fn intensity(&self, name: Name) -> f64 {
        self.items.iter().find(|(n, _)| *n == name).map_or(0.0, |item| item.1)
    }

    /// The names in this state that move nothing on this face (ARKit names
    /// with no counterpart), to report rather than drop.
    pub fn unsupported(&self) -> impl Iterator<Item = Name> + '_ {
        self.items.iter().map(|item| item.0).filter(|n| !n.supported())
    }

    /// Parses an expression string: comma-separated `name` or
    /// `name:intensity` items, e.g. `smile:0.8, au2-left:0.5, blink` (a bare
    /// name means intensity 1; an intensity is a number in [0, 1] or a FACS
    /// letter A–E, see [`FACS_LETTERS`]; names ignore case; spaces are
    /// ignored around names and numbers; an empty string is neutral).
    pub fn parse(text: &str) -> Result<Self, ExprError> {
        let mut state = Expression::neutral();
        if text.len() > MAX_EXPRESSION_LENGTH {
            return Err(ExprError::TooLong { length: text.len(), max: MAX_EXPRESSION_LENGTH });
        }
        if text.trim().is_empty() {
            return Ok(state);
        }
        for (k, item) in text.split(',').enumerate() {
            let item = item.trim();
            if item.is_empty() {
                return Err(ExprError::EmptyItem { item: k + 1 });
            }
            let (name, number) = match item.split_once(':') {
                Some((n, v)) => (n.trim(), Some(v.trim())),
                None => (item, None),
            };
            let name = known(name)?;
            let intensity = match number {
                None => 1.0,
                Some(v) => parse_intensity(v)
                    .ok_or_else(|| ExprError::BadNumber { name: name.as_str().into(), text: short(v) })?,
            };
            check_intensity(name.as_str(), intensity)?;
            state.add(name, intensity)?;
        }
        Ok(state)
    }

    /// The state of a tracker's weights, names with numbers (`[("jawOpen",
    /// 0.4), ("au12", 1.0)]`): [`Expression::parse`]'s names and refusals
    /// without its grammar. A name unknown or given twice, or a number
    /// outside [0, 1] (NaN and the infinities included), is an error naming
    /// it; a weight of 0 is kept, at 0.
    pub fn from_weights<'a>(weights: impl IntoIterator<Item = (&'a str, f64)>) -> Result<Self, ExprError> {
        let mut state = Expression::neutral();
        for (name, intensity) in weights {
            let name = known(name)?;
            if !(0.0..=1.0).contains(&intensity) {
                return Err(ExprError::OutOfRange { name: name.as_str().into(), value: intensity });
            }
            state.add(name, intensity)?;
        }
        Ok(state)
    }

    /// Adds `name` at `intensity` (checked), refusing a name already here.
    fn add(&mut self, name: Name, intensity: f64) -> Result<(), ExprError> {
        if self.items.iter().any(|(n, _)| *n == name) {
            return Err(ExprError::Repeated { name: name.as_str().into() });
        }
        self.items.push((name, intensity));
        Ok(())
    }

    /// The weight of each control in this state,
    /// `w_c = min(1, Σ_names t_n w_{n,c})`, in control order, zeros left
    /// out; a control with a cap ([`Control::cap`]: `mouth-close`, capped
    /// by `au26`) at most its cap's weight.
    pub fn weights(&self) -> Vec<(Control, f64)> {
        let mut weights = Vec::new();
        for &(name, t) in &self.items {
            for &(c, w) in name.meaning() {
                names::merge(&mut weights, c, t * w);
            }
        }
        for w in &mut weights {
            w.1 = w.1.min(1.0);
        }
        let capped: Vec<f64> = weights
            .iter()
            .map(|&(c, w)| match c.cap() {
                Some(cap) => w.min(weights.iter().find(|(d, _)| *d == cap).map_or(0.0, |d| d.1)),
                None => w,
            })
            .collect();
        for (w, capped) in weights.iter_mut().zip(capped) {
            w.1 = capped;
        }
        weights.retain(|&(_, w)| w != 0.0);
        weights
    }

    /// The pose of `neutral` in this state: `Σ_c w_c P_c` over
    /// [`Expression::weights`] (see [`Pose`]).
    pub fn pose(&self, neutral: &FaceModel) -> Pose {
        let mut pose = Pose::default();
        for (control, w) in self.weights() {
            pose.add_scaled(w, &control.pose(neutral));
        }
        pose
    }

    /// The displacement of `neutral`'s face points in this state:
    /// `Σ_c w_c D_c` over [`Expression::weights`].
    pub fn displacement(&self, neutral: &FaceModel) -> Displacement {
        let mut total = zero();
        for (control, t) in self.weights() {
            add_scaled(&mut total, t, &control.displacement(neutral));
        }
        total
    }

    /// `neutral` in this state: its curves plus the displacement, checked as
    /// any model is.
    pub fn apply(&self, neutral: &FaceModel) -> Result<FaceModel, ExprError> {
        moved(neutral, &self.displacement(neutral))
    }

    /// The state `(1 − s) a + s b`: every name of either at the blend of its
    /// intensities (0 where absent). Since displacements are linear in the
    /// intensities, its curves are the same blend of the two states' curves
    /// (wherever no control of either state is at its cap of 1 from
    /// overlapping names).
    pub fn mix(a: &Expression, b: &Expression, s: f64) -> Expression {
        let mut out = Expression::neutral();
        for &(name, _) in a.items.iter().chain(&b.items) {
            if out.items.iter().all(|(n, _)| *n != name) {
                let t = (1.0 - s) * a.intensity(name) + s * b.intensity(name);
                out.items.push((name, t.clamp(0.0, 1.0)));
            }
        }
        out
    }
}

/// `total += t · d`.
pub(crate) fn add_scaled(total: &mut Displacement, t: f64, d: &Displacement) {
    for (row, d) in total.iter_mut().zip(d) {
        for (p, q) in row.iter_mut().zip(d) {
            *p += *q * t;
        }
    }
}

/// `neutral`'s face points moved by `d`, as a checked model. Beyond the
/// model's own rules, no curve may pass down through its lower neighbour at
/// any point where it was above it (the surface would fold there). A rig
/// passes most states without it (`guard.rs`, by bounds, and these same
/// gaps and triangles where the bounds prove too little).
pub(crate) fn moved(neutral: &FaceModel, d: &Displacement) -> Result<FaceModel, ExprError> {
    let curves = neutral.curves().iter().zip(d).map(|(curve, d)| std::array::from_fn(|i| curve[i] + d[i])).collect();
    let face = FaceModel::moved(neutral, curves).map_err(ExprError::Invalid)?;
    for below in 1..CURVES {
        for point in 1..=POINTS {
            let (was, is) = (
                neutral.point(below + 1, point).y - neutral.point(below, point).y,
                face.point(below + 1, point).y - face.point(below, point).y,
            );
            if was > 0.0 && is <= 0.0 {
                return Err(ExprError::Crossing { curve: below + 1, below, point });
            }
        }
    }
    if let Some((below, point)) = folded(neutral, &face) {
        return Err(ExprError::Fold { curve: below + 1, below, point });
    }
    Ok(face)
}

/// The curves whose strips [`folded`] checks: 4 to 11, the mouth's, where
/// the sideways movements are (the lip corners, the jaw's and the lower
/// lip's shifts).
const MOUTH_CURVES: std::ops::RangeInclusive<usize> = 4..=11;

/// A triangle [`folded`] takes faces the viewer when its projection on the
/// (x, y) plane is over this fraction of its area ...
const FACING: f64 = 0.2;
/// ... and folds when that projection turns over and grows past this
/// fraction of its neutral size the other way.
const FOLD: f64 = 0.1;

/// A triangle's area vector's z and its length (twice the projected and
/// the whole area), as [`folded`] and the rig's quick pass take them.
fn facing_area(a: DVec3, b: DVec3, c: DVec3) -> (f64, f64) {
    let n = (b - a).cross(c - a);
    (n.z, n.length())
}

/// Where the strip between two neighbouring curves of the mouth turns over
/// seen from the front, as `(curve below, point)` (from 1), if it does
/// anywhere: a triangle of the quad between points i and i + 1 of curves
/// j and j + 1, projected on the (x, y) plane, has its area change sign
/// from `neutral` to `face` and grow past `FOLD` of its neutral area the
/// other way. Only triangles facing the viewer in the neutral face are
/// taken (their projection over `FACING` of their area): towards the sides
/// the strips turn edge-on, and there a sign means nothing. The midline
/// check above looks along y alone; this finds the lip line's curves
/// crossing sideways (a lip corner pulled one way while the jaw or the
/// lower lip shifts the other), which showed as a kink. Ours: on the mouth
/// alone, since there the face's controls move sideways; elsewhere (the
/// chin's corners of a mask-like scan) a projected flip of a strip that
/// turns away is no fold one sees.
fn folded(neutral: &FaceModel, face: &FaceModel) -> Option<(usize, usize)> {
    for below in *MOUTH_CURVES.start()..*MOUTH_CURVES.end() {
        for point in 1..POINTS {
            let corners = |f: &FaceModel| {
                [
                    f.point(below, point),
                    f.point(below, point + 1),
                    f.point(below + 1, point + 1),
                    f.point(below + 1, point),
                ]
            };
            let (n, m) = (corners(neutral), corners(face));
            for [a, b, c] in [[0, 1, 2], [0, 2, 3]] {
                let (front, whole) = facing_area(n[a], n[b], n[c]);
                if front.abs() <= FACING * whole {
                    continue;
                }
                let (moved, _) = facing_area(m[a], m[b], m[c]);
                if moved / front < -FOLD {
                    return Some((below, point));
                }
            }
        }
    }
    None
}

impl fmt::Display for Expression {
    /// The expression string, which [`Expression::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let items: Vec<String> = self
            .items
            .iter()
            .map(|&(n, t)| if t == 1.0 { n.as_str().to_string() } else { format!("{}:{t}", n.as_str()) })
            .collect();
        f.write_str(&items.join(", "))
    }
}

/// A number, or a FACS letter A–E (either case).
fn parse_intensity(text: &str) -> Option<f64> {
    let mut chars = text.chars();
    if let (Some(c), None) = (chars.next(), chars.next()) {
        if let Some(&(_, t)) = FACS_LETTERS.iter().find(|(l, _)| l.eq_ignore_ascii_case(&c)) {
            return Some(t);
        }
    }
    text.parse::<f64>().ok()
}

/// The name `name` spells (ignoring case), or the error that suggests the nearest.
fn known(name: &str) -> Result<Name, ExprError> {
    Name::by_name(name).ok_or_else(|| ExprError::UnknownControl { name: short(name), suggestions: nearest(name) })
}

fn check_intensity(name: &str, value: f64) -> Result<(), ExprError> {
    if value.is_nan() {
        return Err(ExprError::BadNumber { name: name.into(), text: "NaN".into() });
    }
    if !(0.0..=1.0).contains(&value) {
        return Err(ExprError::OutOfRange { name: name.into(), value });
    }
    Ok(())
}

/// The known names nearest to `name` (Levenshtein distance, ignoring case),
/// at most three, each within half the length of `name` (at least 2). A
/// name over twice as long as the longest known one is nearer none of them
/// than that, and is not compared.
fn nearest(name: &str) -> Vec<&'static str> {
    let longest = Name::all().map(|n| n.as_str().len()).max().unwrap_or(0);
    if name.len() > 2 * longest + 4 {
        return Vec::new();
    }
    let name = name.to_ascii_lowercase();
    let mut scored: Vec<(usize, &'static str)> =
        Name::all().map(|n| (strsim::levenshtein(&name, &n.as_str().to_ascii_lowercase()), n.as_str())).collect();
    scored.sort();
    let best = scored.first().map_or(0, |s| s.0);
    scored.into_iter().filter(|(d, _)| *d <= best + 1 && *d <= name.len().max(4) / 2).take(3).map(|(_, n)| n).collect()
}

#[cfg(test)]
pub(crate) mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use glam::DVec3;

    use super::*;
    use crate::face::{self, ModelMeta, CURVES, SAMPLES};
    use crate::pde::{GridPlan, MeshOptions, SolverOptions};

    /// A face of straight lines: point i of curve j at `((i − 12) + 0.1 j,
    /// j, 10 + 0.02 j)` (tilted back a little: a model is never flat).
    pub(crate) fn grid_face() -> FaceModel {
        let point = |i: f64, j: f64| DVec3::new((i - 12.0) + 0.1 * j, j, 10.0 + 0.02 * j);
        let curves = (1..=CURVES).map(|j| std::array::from_fn(|k| point(k as f64 + 1.0, j as f64))).collect();
        FaceModel::new(ModelMeta::default(), 0.0, curves).unwrap()
    }

    fn name(n: &str) -> Name {
        Name::by_name(n).unwrap()
    }

    #[test]
    fn intensity_zero_is_the_identity_and_intensity_is_linear() {
        let james = face::builtin("james").unwrap();
        for control in Control::all() {
            let zero = Expression::neutral().with_control(control, 0.0).unwrap().apply(&james).unwrap();
            assert_eq!(zero.curves(), james.curves(), "{}", control.name());
            // A capped control (mouth-close) is taken with its cap at 1, whose movement is subtracted.
            let base = control
                .cap()
                .map_or(Expression::neutral(), |cap| Expression::neutral().with_control(cap, 1.0).unwrap());
            let half = base.clone().with_control(control, 0.5).unwrap();
            let (full, pose) = control.movement(&james);
            let mut half_d = half.displacement(&james);
            add_scaled(&mut half_d, -1.0, &base.displacement(&james));
            // A curve point, or the pose (a gaze turns only the eyes).
            let moves = full.iter().flatten().any(|d| d.length() > 1e-3) || pose.is_moved();
            assert!(moves, "{} moves something", control.name());
            for (a, b) in half_d.iter().flatten().zip(full.iter().flatten()) {
                assert!((*a * 2.0 - *b).length() < 1e-12, "{}", control.name());
            }
            // The pose is linear in the intensity too.
            let mut twice = half.pose(&james);
            twice.add_scaled(1.0, &half.pose(&james));
            twice.add_scaled(-2.0, &base.pose(&james));
            assert!((twice.jaw_move - pose.jaw_move).length() < 1e-12, "{}", control.name());
            assert!((twice.jaw_turn - pose.jaw_turn).abs() < 1e-12 && twice.gaze == pose.gaze, "{}", control.name());
        }
    }

    /// `d` mirrored: point 24 − i, x negated.
    fn mirrored(d: &Displacement) -> Displacement {
        d.iter().map(|row| std::array::from_fn(|i| row[POINTS - 1 - i] * DVec3::new(-1.0, 1.0, 1.0))).collect()
    }

    #[test]
    fn a_left_control_mirrors_its_right_one_on_a_symmetric_face() {
        let f = face::analytic_test_face();
        let mut pairs = 0;
        for right in Control::all().filter(|c| c.side() == Side::Right) {
            let left = Control::by_name(&right.name().replace("right", "left")).unwrap();
            let (r, l) = (right.displacement(&f), mirrored(&left.displacement(&f)));
            for (a, b) in r.iter().flatten().zip(l.iter().flatten()) {
                assert!((*a - *b).length() < 1e-12, "{} against {}", right.name(), left.name());
            }
            pairs += 1;
        }
        assert_eq!(pairs, 23);
        // A middle control is its own mirror image.
        for c in Control::all().filter(|c| c.side() == Side::Middle && !c.name().starts_with("paper")) {
            let d = c.displacement(&f);
            for (a, b) in d.iter().flatten().zip(mirrored(&d).iter().flatten()) {
                assert!((*a - *b).length() < 1e-12, "{}", c.name());
            }
        }
    }

    #[test]
    fn one_sided_expressions_join_the_still_side_smoothly() {
        // No kink at the midline: the moving side fades out with zero slope
        // before it (the mouth, the lower brow), or meets the other side's
        // bump as a smooth sum (the inner brow). Eq. 7 applied to one half
        // would bend there by its whole peak.
        let james = face::builtin("james").unwrap();
        for n in ["smile-right", "frown-left", "brow-raise-right", "au12-left", "au15-right", "au10-left"] {
            let d = Expression::parse(n).unwrap().displacement(&james);
            let peak = d.iter().flatten().map(|d| d.length()).fold(0.0, f64::max);
            for (j, row) in d.iter().enumerate() {
                for i in 10..13 {
                    let bend = (row[i - 1] - row[i] * 2.0 + row[i + 1]).length();
                    assert!(bend < 0.3 * peak, "{n}: curve {} bends by {bend} at point {}", j + 1, i + 1);
                }
                if !n.starts_with("brow") && !n.starts_with("au10") {
                    assert!(row[11].length() < 1e-12, "{n}: the midline stays");
                }
            }
        }
    }

    #[test]
    fn every_name_at_full_intensity_keeps_the_faces_valid_but_the_papers_frown() {
        for &model in face::BUILTIN_MODELS {
            let f = face::builtin(model).unwrap();
            for n in Name::all().filter(|n| n.as_str() != "paper-frown" && n.source() != Source::Arkit) {
                let moved = Expression::neutral()
                    .with(n, 1.0)
                    .unwrap()
                    .apply(&f)
                    .unwrap_or_else(|e| panic!("{model} {}: {e}", n.as_str()));
                // No neighbouring curves cross at any point, and all is finite.
                for j in 1..CURVES {
                    for i in 1..=POINTS {
                        let (below, above) = (moved.point(j, i), moved.point(j + 1, i));
                        assert!(below.is_finite() && above.is_finite());
                        assert!(
                            below.y < above.y,
                            "{model} {}: curves {j} and {} cross at point {i}",
                            n.as_str(),
                            j + 1
                        );
                    }
                }
                // Nor do neighbouring points of a curve (where they are apart).
                for j in 1..=CURVES {
                    for i in 1..POINTS {
                        if f.point(j, i + 1).x - f.point(j, i).x > 1e-9 {
                            let gap = moved.point(j, i + 1).x - moved.point(j, i).x;
                            assert!(gap > 0.0, "{model} {}: curve {j}, points {i} and {}", n.as_str(), i + 1);
                        }
                    }
                }
            }
            // As printed, eq. 7's frown moves curve 4 down by 0.55 |c₁₁ − c₄|,
            // several of our gaps: past t ≈ 0.45 it crosses curve 3, and the
            // result is refused, naming the curves.
            let frown = |t: f64| Expression::neutral().with(name("paper-frown"), t).unwrap().apply(&f);
            assert!(frown(0.45).is_ok(), "{model}");
            let err = frown(1.0).unwrap_err();
            assert!(err.to_string().contains("curve 4 is not above curve 3"), "{model}: {err}");
        }
    }

    #[test]
    fn every_control_reads_right_in_its_direction() {
        // Signs of the main movement at the feature, on james.
        let james = face::builtin("james").unwrap();
        let d = |n: &str, j: usize, i: usize| Expression::parse(n).unwrap().displacement(&james)[j - 1][i - 1];
        assert!(d("au12-right", 7, 6).y > 0.4 && d("au12-right", 7, 6).x < 0.0, "the right corner goes up and out");
        assert!(d("au12-left", 7, 18).x > 0.0);
        // A broad smile widens the mouth about as much as it lifts the corners.
        assert!(-d("au12-right", 7, 6).x > 0.7 * d("au12-right", 7, 6).y, "{}", d("au12-right", 7, 6));
        // AU9 draws the upper lip up with the nose's wing (2.8 mm at point 10).
        assert!(d("au9-right", 8, 10).y > 0.2, "{}", d("au9-right", 8, 10));
        assert!(d("au15", 7, 6).y < -0.3, "the corner goes down");
        assert!(d("au1", 24, 10).y > 0.3 && d("au2", 24, 4).y > 0.3 && d("au4", 24, 9).y < -0.2);
        // AU1 and AU2 together raise the brow evenly from its outer part to
        // its inner end (points 2.5 to 10.5), and keep off the edge.
        let both = |i: usize| d("au1, au2", 24, i).y;
        for i in 3..=10 {
            assert!((both(i) - both(7)).abs() < 1e-12, "point {i}: {} against {}", both(i), both(7));
        }
        assert_eq!(d("au2", 24, 1), DVec3::ZERO, "the edge stays");
        assert!(d("au25", 7, 12).y < 0.0 && d("au25", 8, 12).y > 0.0, "the lips part");
        assert_eq!(d("au25", 7, 6), DVec3::ZERO, "not at the corners");
        assert!(d("au30-left", 1, 12).x > 0.5, "the jaw to the face's left");
        assert!(d("au5", 20, 7).y > 0.0 && d("au7", 18, 7).y > 0.0 && d("au43", 20, 7).y < 0.0);
        // The prototypes as FACS describes them. Sadness: the brows' inner
        // ends raised and drawn in, their outer parts not (the oblique brow;
        // AU4 at E cancelled AU1's lift), the corners down.
        let (inner, outer) = (d("sadness", 24, 10), d("sadness", 24, 6));
        assert!(inner.y > 0.25 && inner.x > 0.0 && outer.y < 0.05, "sadness's brow: {inner} {outer}");
        assert!(d("sadness", 7, 6).y < -0.3);
        // Frown: the corners down and the lower lip's middle pushed up by the chin (☹).
        assert!(d("frown", 7, 6).y < -0.3 && d("frown", 5, 12).y > 0.1 && d("frown", 2, 12).z > 0.0);
    }

    #[test]
    fn blending_fits_equals_re_solving_at_both_orders() {
        let james = face::builtin("james").unwrap();
        let mesh_options = MeshOptions::default();
        let size = james.size() as f32;
        for options in [SolverOptions::default(), SolverOptions::paper()] {
            // The tangents, at sixth order, are the same combination of the
            // blended fit as of the moved curves' fit.
            let mut rig = Rig::new(&james, &options, &mesh_options).unwrap();
            let mut solver = face::FaceMesher::new(&options, &mesh_options).unwrap();
            for text in
                ["", "smile:0.8, au2-left:0.5, blink", "surprise", "paper-smile:0.7, lip-shift-left:0.4", "fear"]
            {
                let state = Expression::parse(text).unwrap();
                let blended = rig.mesh(&state).unwrap();
                let solved = solver.mesh(&state.apply(&james).unwrap()).unwrap();
                for (a, b) in blended.positions().iter().zip(solved.positions()) {
                    let miss = (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max);
                    assert!(miss <= 4.0 * f32::EPSILON * size, "{:?} {text:?}: {a:?} against {b:?}", options.order);
                }
                for (a, b) in blended.normals().iter().zip(solved.normals()) {
                    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-5), "{:?} {text:?}", options.order);
                }
            }
        }
        // A state that moves the curves out of order is refused, the mesh kept.
        let mut rig = Rig::new(&james, &SolverOptions::default(), &mesh_options).unwrap();
        let mut mesh = rig.mesh(&Expression::parse("smile").unwrap()).unwrap();
        let before = mesh.clone();
        let err = rig.update(&Expression::parse("paper-frown").unwrap(), &mut mesh).unwrap_err();
        assert!(matches!(err, ExprError::Invalid(_)));
        assert_eq!(mesh, before);
    }

    /// Issue 19: a state's fit table blended from the rig's tables is the
    /// table of the blended fit, to f32 rounding of the face's size, at
    /// both orders (the sixth's tangent sources included).
    #[test]
    fn blending_tables_equals_the_table_of_the_blended_fit() {
        let james = face::builtin("james").unwrap();
        let mesh_options = MeshOptions::default();
        let tolerance = 8.0 * f32::EPSILON * james.size() as f32;
        for options in [SolverOptions::default(), SolverOptions::paper()] {
            let mut rig = Rig::new(&james, &options, &mesh_options).unwrap();
            let mut plan = GridPlan::new(CURVES, SAMPLES, &james.solver_options(&options), &mesh_options).unwrap();
            let tables = rig.tables(&mut plan);
            let (mut want, mut got, mut neutral) = (Vec::new(), Vec::new(), Vec::new());
            tables.blend(&rig.check(&Expression::neutral()).unwrap(), &mut neutral);
            for text in ["", "smile:0.8, au2-left:0.5, blink", "surprise", "paper-mouth-open:0.6", "fear"] {
                let weights = rig.check(&Expression::parse(text).unwrap()).unwrap();
                plan.write_fit(rig.fit_checked(&weights), &mut want);
                tables.blend(&weights, &mut got);
                assert_eq!(got.len(), want.len());
                let miss = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
                assert!(miss <= tolerance, "{:?} {text:?}: off by {miss} (tolerance {tolerance})", options.order);
                if !text.is_empty() {
                    let moved = got.iter().zip(&neutral).filter(|(a, b)| a != b).count();
                    assert!(moved > 0, "{text:?} moves the table");
                }
            }
        }
    }

    /// The rig's quick pass of its check (`guard.rs`) gives the whole
    /// check's verdict and error on states that pass and states that are
    /// refused, on every built-in face; and it is taken: many states pass
    /// by it alone.
    /// A xorshift stream of numbers from a fixed seed: the same states on
    /// every run and every target.
    fn numbers() -> impl FnMut() -> usize {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed as usize
        }
    }

    #[test]
    fn the_rigs_quick_check_is_the_whole_check() {
        let mut next = numbers();
        let controls: Vec<Control> = Control::all().collect();
        for model in face::BUILTIN_MODELS {
            let neutral = face::builtin(model).unwrap();
            let grid = MeshOptions::default().with_grid(5, 7);
            let mut rig = Rig::new(&neutral, &SolverOptions::default(), &grid).unwrap();
            let (mut quick, mut refused, states) = (0, 0, 1000);
            for _ in 0..states {
                let mut picked: Vec<Control> = (0..1 + next() % 5).map(|_| controls[next() % controls.len()]).collect();
                picked.sort();
                picked.dedup();
                let items: Vec<String> = picked
                    .iter()
                    .map(|control| {
                        let w = if next().is_multiple_of(4) { 1.0 } else { (next() % 1001) as f64 / 1000.0 };
                        format!("{}:{w}", control.name())
                    })
                    .collect();
                let state = Expression::parse(&items.join(", ")).unwrap();
                let whole = state.apply(&neutral).map(|_| ()).map_err(|e| e.to_string());
                quick += usize::from(rig.passes_quickly(&state));
                let checked = rig.check(&state).map(|_| ()).map_err(|e| e.to_string());
                assert_eq!(checked, whole, "{model}: {state}");
                refused += usize::from(whole.is_err());
            }
            assert!(refused >= 20 && quick >= 500, "{model}: {refused} refused, {quick} passed quickly, of {states}");
        }
    }

    /// A tracker's frame names every ARKit blendshape, most of them
    /// small: the quick pass takes such frames too, with the whole check's
    /// verdict, and refuses what the whole check refuses.
    #[test]
    fn a_trackers_frames_of_every_name_pass_quickly_as_the_whole_check_does() {
        let mut next = numbers();
        let names: Vec<&str> = names::arkit_names().collect();
        for model in face::BUILTIN_MODELS {
            let neutral = face::builtin(model).unwrap();
            let grid = MeshOptions::default().with_grid(5, 7);
            let mut rig = Rig::new(&neutral, &SolverOptions::default(), &grid).unwrap();
            let (mut quick, mut refused, frames) = (0, 0, 300);
            for frame in 0..frames {
                // Up to a tenth on most names, and up to all of it on a few.
                let scale = [0.1, 0.4, 1.0][frame % 3];
                let weights: Vec<(&str, f64)> = names
                    .iter()
                    .map(|&n| {
                        let high = next().is_multiple_of(8);
                        (n, if high { 1.0 } else { scale } * (next() % 1001) as f64 / 1000.0)
                    })
                    .collect();
                let state = Expression::from_weights(weights.iter().copied()).unwrap();
                let whole = state.apply(&neutral).map(|_| ()).map_err(|e| e.to_string());
                quick += usize::from(rig.passes_quickly(&state));
                let checked = rig.check(&state).map(|_| ()).map_err(|e| e.to_string());
                assert_eq!(checked, whole, "{model}: {state}");
                refused += usize::from(whole.is_err());
            }
            // The analytic test face is no one's face: its bounds with every
            // control at once prove too little, and it takes the whole check.
            let wanted = if *model == "analytic-test-face" { 0 } else { frames * 9 / 10 };
            assert!(refused > 0 && quick >= wanted, "{model}: {refused} refused, {quick} passed quickly, of {frames}");
        }
    }

    #[test]
    fn the_rig_names_the_curves_a_state_moves() {
        let james = face::builtin("james").unwrap();
        let rig = Rig::new(&james, &SolverOptions::default(), &MeshOptions::default()).unwrap();
        let moved = |text: &str| -> Vec<usize> {
            let flags = rig.moved_curves(&Expression::parse(text).unwrap());
            (1..=28).filter(|&j| flags[j - 1]).collect()
        };
        assert_eq!(moved(""), Vec::<usize>::new());
        assert_eq!(moved("au12:0"), Vec::<usize>::new(), "a zero weight moves nothing");
        let brows = moved("au2-left");
        assert!(!brows.is_empty() && brows.iter().all(|&j| j >= 20), "the brow's curves only: {brows:?}");
        let corner = moved("au12-right");
        assert!(corner.contains(&7) && !corner.contains(&28), "{corner:?}");
        // A curve is named exactly when some point of it moves.
        let state = Expression::parse("smile, au2-left:0.5").unwrap();
        let d = state.displacement(&james);
        for (j, flag) in rig.moved_curves(&state).iter().enumerate() {
            assert_eq!(*flag, d[j].iter().any(|p| *p != DVec3::ZERO), "curve {}", j + 1);
        }
    }

    /// Issue 17: the midline check looks along y alone, and let through
    /// lip-line curves 7 and 8 crossing sideways (a kink in the render):
    /// one lip corner pulled (`au12-right`) while the jaw shifts the other
    /// way (`au30-left`), or the lower lip does. Refused now; no control
    /// alone at full intensity folds, on either face.
    #[test]
    fn lip_lines_crossing_seen_from_the_front_are_refused() {
        // The scanned faces (mediapipe-canonical only with its feature).
        for model in face::BUILTIN_MODELS.iter().filter(|&&m| m != "analytic-test-face") {
            let neutral = face::builtin(model).unwrap();
            for text in ["au12-right, au30-left", "au15-left, lip-shift-left", "au12-left, lip-shift-right"] {
                let err = Expression::parse(text).unwrap().apply(&neutral).unwrap_err();
                assert!(matches!(err, ExprError::Fold { curve: 8, below: 7, .. }), "{model}, {text}: {err}");
                assert!(err.to_string().contains("seen from the front"), "{err}");
            }
            // No control alone, and no name (presets, emotions, ARKit) alone.
            let names = Control::all().map(|c| c.name()).chain(Name::all().map(|n| n.as_str()));
            for name in names {
                let state = Expression::parse(name).unwrap();
                let folds = matches!(state.apply(&neutral), Err(ExprError::Fold { .. }));
                assert!(!folds, "{model}: {name} alone folds");
            }
            // The pairs of controls that fold, at full and at half strength:
            // only the mouth's sideways ones, fewer at half.
            let controls: Vec<Control> = Control::all().collect();
            let folding = |t: f64| {
                let mut pairs = Vec::new();
                for (k, a) in controls.iter().enumerate() {
                    for b in &controls[k + 1..] {
                        let state = Expression::parse(&format!("{}:{t}, {}:{t}", a.name(), b.name())).unwrap();
                        if matches!(state.apply(&neutral), Err(ExprError::Fold { .. })) {
                            pairs.push(format!("{}, {}", a.name(), b.name()));
                        }
                    }
                }
                pairs
            };
            let (full, half) = (folding(1.0), folding(0.5));
            let sideways = ["au30", "lip-shift"];
            assert!(full.iter().all(|p| sideways.iter().any(|s| p.contains(s))), "{model}: {full:?}");
            assert!(half.len() < full.len() && half.iter().all(|p| full.contains(p)), "{model}: {half:?}");
            // The same movements, the same way, or at half strength, pass.
            for text in ["au12-right, au30-right", "au12-right:0.5, au30-left:0.5"] {
                Expression::parse(text).unwrap().apply(&neutral).unwrap_or_else(|e| panic!("{model}, {text}: {e}"));
            }
        }
    }

    #[test]
    fn names_that_share_controls_add_up_to_full_movement() {
        let corner = |text: &str| {
            let w = Expression::parse(text).unwrap().weights();
            w.iter().find(|(c, _)| c.name() == "au12-left").unwrap().1
        };
        assert_eq!(corner("smile:0.5, au12:0.25"), 0.75);
        assert_eq!(corner("smile, au12:0.5"), 1.0);
        let james = face::builtin("james").unwrap();
        assert!(Expression::parse("eyes-closed, wink-left, anger, fear").unwrap().apply(&james).is_ok());
        // Some controls still fight: a tightened lower lid under a closed upper one.
        let err = Expression::parse("au7, eyes-closed").unwrap().apply(&james).unwrap_err();
        assert!(matches!(err, ExprError::Crossing { curve: 19, below: 18, .. }), "{err}");
        let tracker = Expression::parse("mouthSmileLeft:0.3, eyeLookUpLeft:0.9, tongueOut:0.1").unwrap();
        assert_eq!(tracker.unsupported().count(), 0, "issue 31: every ARKit name moves the face");
        assert_eq!(tracker.weights().len(), 3);
        assert_eq!(tracker.to_string(), "mouthSmileLeft:0.3, eyeLookUpLeft:0.9, tongueOut:0.1");
    }

    #[test]
    fn expression_strings_parse_forgivingly_and_round_trip() {
        let e = Expression::parse("  Paper-Smile : 0.7 ,paper-brow-raise-left, AU5:b, MOUTHSMILELEFT").unwrap();
        assert_eq!(
            e.items(),
            &[
                (name("paper-smile"), 0.7),
                (name("paper-brow-raise-left"), 1.0),
                (name("au5"), 0.4),
                (name("mouthSmileLeft"), 1.0)
            ]
        );
        assert_eq!(e.to_string(), "paper-smile:0.7, paper-brow-raise-left, au5:0.4, mouthSmileLeft");
        assert_eq!(Expression::parse(&e.to_string()).unwrap(), e);
        assert_eq!(Expression::parse("").unwrap(), Expression::neutral());
        let tiny = Expression::neutral().with(name("paper-frown"), 0.1 + 0.2).unwrap();
        assert_eq!(Expression::parse(&tiny.to_string()).unwrap(), tiny, "floats print exactly");
        for n in Name::all() {
            let one = Expression::neutral().with(n, 0.25).unwrap();
            assert_eq!(Expression::parse(&one.to_string()).unwrap(), one, "{}", n.as_str());
        }
    }

    /// Issue 17: any input is answered at once, and an error quotes at most
    /// a short prefix of it (a megabyte-long name took 10 s and made a 2 MB
    /// message). Every name at once, each with a three-digit intensity, fits
    /// the bound.
    #[test]
    fn an_expression_string_has_a_bound_and_an_error_stays_short() {
        let every: Vec<String> = Name::all().map(|n| format!("{}:0.125", n.as_str())).collect();
        let every = every.join(", ");
        assert!(every.len() <= MAX_EXPRESSION_LENGTH, "every name takes {} bytes", every.len());
        assert_eq!(Expression::parse(&every).unwrap().items().len(), Name::all().count());

        let long = "a".repeat(1 << 20);
        assert_eq!(
            Expression::parse(&long).unwrap_err(),
            ExprError::TooLong { length: 1 << 20, max: MAX_EXPRESSION_LENGTH }
        );
        // At the bound: one name too long to be near any, and its number.
        for text in ["a".repeat(MAX_EXPRESSION_LENGTH), format!("smile:{}", "9".repeat(MAX_EXPRESSION_LENGTH - 6))] {
            let message = Expression::parse(&text).unwrap_err().to_string();
            assert!(message.len() < 200, "{} bytes: {message}", message.len());
        }
        assert!(nearest(&"a".repeat(MAX_EXPRESSION_LENGTH)).is_empty());
        assert_eq!(quoted("smile"), "\"smile\"");
        let q = quoted(&"é".repeat(100));
        assert!(q.starts_with(&format!("\"{}\"", "é".repeat(QUOTED_CHARS))) && q.ends_with("of 200 bytes)"), "{q}");
    }

    #[test]
    fn each_bad_expression_string_has_its_own_error() {
        let err = |s: &str| Expression::parse(s).unwrap_err();
        assert!(
            matches!(err("paper-smlie"), ExprError::UnknownControl { ref suggestions, .. } if suggestions[0] == "paper-smile")
        );
        assert!(err("paper-smlie").to_string().contains("did you mean paper-smile"));
        assert!(err("simle").to_string().contains("did you mean smile"), "{}", err("simle"));
        assert!(err("au13").to_string().contains("au12") || err("au13").to_string().contains("au1"));
        assert!(matches!(err("paper-smile:lots"), ExprError::BadNumber { ref text, .. } if text == "lots"));
        assert!(matches!(err("paper-smile:F"), ExprError::BadNumber { .. }), "letters run A to E");
        assert!(matches!(err("paper-smile:NaN"), ExprError::BadNumber { .. }));
        assert!(matches!(err("paper-smile:1.5"), ExprError::OutOfRange { value, .. } if value == 1.5));
        assert!(matches!(err("paper-smile:-0.1"), ExprError::OutOfRange { .. }));
        assert!(matches!(err("paper-smile:inf"), ExprError::OutOfRange { .. }));
        assert!(matches!(err("paper-smile, Paper-Smile:0.2"), ExprError::Repeated { .. }));
        assert!(matches!(err("paper-smile,,paper-frown"), ExprError::EmptyItem { item: 2 }));
        assert!(matches!(Expression::neutral().with(name("smile"), f64::NAN), Err(ExprError::BadNumber { .. })));
    }

    /// ARKit's mouthClose, a corrective of jawOpen, is held to the jaw's
    /// opening: with none it is nothing.
    #[test]
    fn the_mouths_closing_is_at_most_the_jaws_opening() {
        let close = Control::by_name("mouth-close").unwrap();
        assert_eq!(close.cap(), Control::by_name("au26"));
        let weight = |text: &str| {
            let w = Expression::parse(text).unwrap().weights();
            w.iter().find(|(c, _)| *c == close).map_or(0.0, |&(_, w)| w)
        };
        assert_eq!(weight("mouthClose:0.8, jawOpen:0.3"), 0.3);
        assert_eq!(weight("mouthClose:0.2, jawOpen:0.3"), 0.2);
        assert_eq!(weight("mouthClose:0.8"), 0.0);
    }

    #[test]
    fn a_trackers_weights_are_the_state_their_string_parses_to_with_the_same_refusals() {
        let weights = [("jawOpen", 0.4), ("mouthSmileLeft", 1.0), ("AU2-LEFT", 0.0), ("browInnerUp", 0.25)];
        let state = Expression::from_weights(weights).unwrap();
        assert_eq!(state, Expression::parse("jawOpen:0.4, mouthSmileLeft, au2-left:0, browInnerUp:0.25").unwrap());
        assert_eq!(Expression::from_weights([]).unwrap(), Expression::neutral());
        let err = |name: &str, value: f64| Expression::from_weights([("smile", 0.5), (name, value)]).unwrap_err();
        assert!(err("jawOpne", 0.4).to_string().contains("did you mean jawOpen"), "{}", err("jawOpne", 0.4));
        assert!(matches!(err("", 0.4), ExprError::UnknownControl { .. }));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.01, 1.01] {
            let e = err("jawOpen", bad);
            assert!(matches!(e, ExprError::OutOfRange { ref name, .. } if name == "jawOpen"), "{bad}: {e}");
        }
        assert_eq!(
            err("jawOpen", f64::NAN).to_string(),
            "the intensity of jawOpen is NaN; intensities run from 0 to 1"
        );
        assert!(matches!(err("SMILE", 0.2), ExprError::Repeated { ref name } if name == "smile"));
    }

    #[test]
    fn mixing_states_blends_their_curves() {
        let james = face::builtin("james").unwrap();
        let (a, b) = (Expression::parse("smile, au2-left:0.5").unwrap(), Expression::parse("frown:0.5").unwrap());
        let mid = Expression::mix(&a, &b, 0.25);
        let (da, db, dm) = (a.displacement(&james), b.displacement(&james), mid.displacement(&james));
        for ((x, y), m) in da.iter().flatten().zip(db.iter().flatten()).zip(dm.iter().flatten()) {
            assert!((*x * 0.75 + *y * 0.25 - *m).length() < 1e-12);
        }
    }
}
