//! Expressions: analytic transforms of the generating curves (the paper's
//! section 4), with an intensity, combined into expression states, and the
//! expression string that names them.
//!
//! Every transform reads the neutral curves, so a state's curves are the
//! neutral curves plus the sum of each control's displacement times its
//! intensity (conventions §4).
//!
//! This module knows faces, but nothing of GPUs or JavaScript.

mod designed;
mod paper;

use std::fmt;

use crate::face::{FaceModel, ModelError};

pub use designed::{eye_close, eye_profile, lip_shift, EYE_CLOSE, LIP_SHIFT, LIP_SHIFT_WIDTH};
pub use paper::{brow_raise, mouth_open, smile_or_frown, zero, Displacement};

/// An expression control: a named transform of the curves at intensity 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Control {
    /// `paper-smile`: eq. 7 with the smile's factors, as printed.
    PaperSmile,
    /// `paper-frown`: eq. 7 with the frown's factors and sign, as printed.
    PaperFrown,
    /// `paper-mouth-open`: section 4.2, as printed (the seventh factor ours).
    PaperMouthOpen,
    /// `paper-brow-raise-right`: eq. 8, as printed.
    PaperBrowRaiseRight,
    /// `paper-brow-raise-left`: eq. 8 with the point index mirrored.
    PaperBrowRaiseLeft,
    /// `eye-close-right`: the face's right eye closes (ours, [`eye_close`]).
    EyeCloseRight,
    /// `eye-close-left`: the face's left eye closes.
    EyeCloseLeft,
    /// `lip-shift-right`: the lower lip slides towards the face's right ([`lip_shift`]).
    LipShiftRight,
    /// `lip-shift-left`: the lower lip slides towards the face's left.
    LipShiftLeft,
}

impl Control {
    /// Every control, in the order `pdeface expressions` lists them.
    pub const ALL: [Control; 9] = [
        Control::PaperSmile,
        Control::PaperFrown,
        Control::PaperMouthOpen,
        Control::PaperBrowRaiseRight,
        Control::PaperBrowRaiseLeft,
        Control::EyeCloseRight,
        Control::EyeCloseLeft,
        Control::LipShiftRight,
        Control::LipShiftLeft,
    ];

    /// The control's name in expression strings.
    pub fn name(self) -> &'static str {
        match self {
            Control::PaperSmile => "paper-smile",
            Control::PaperFrown => "paper-frown",
            Control::PaperMouthOpen => "paper-mouth-open",
            Control::PaperBrowRaiseRight => "paper-brow-raise-right",
            Control::PaperBrowRaiseLeft => "paper-brow-raise-left",
            Control::EyeCloseRight => "eye-close-right",
            Control::EyeCloseLeft => "eye-close-left",
            Control::LipShiftRight => "lip-shift-right",
            Control::LipShiftLeft => "lip-shift-left",
        }
    }

    /// A line on what the control does.
    pub fn description(self) -> &'static str {
        match self {
            Control::PaperSmile => "the paper's smile (eq. 7), as printed",
            Control::PaperFrown => "the paper's frown (eq. 7), as printed",
            Control::PaperMouthOpen => "the paper's mouth opening (section 4.2), as printed",
            Control::PaperBrowRaiseRight => "the paper's right eyebrow raise (eq. 8), as printed",
            Control::PaperBrowRaiseLeft => "the paper's left eyebrow raise (eq. 8, mirrored), as printed",
            Control::EyeCloseRight => {
                "the face's right eye closes: the upper lid onto the lower, the skin above following"
            }
            Control::EyeCloseLeft => {
                "the face's left eye closes: the upper lid onto the lower, the skin above following"
            }
            Control::LipShiftRight => "the lower lip slides towards the face's right",
            Control::LipShiftLeft => "the lower lip slides towards the face's left",
        }
    }

    /// The control by name, ignoring case.
    pub fn by_name(name: &str) -> Option<Control> {
        let name = name.to_ascii_lowercase();
        Control::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The control's displacement of `neutral`'s face points at intensity 1.
    pub fn displacement(self, neutral: &FaceModel) -> Displacement {
        match self {
            Control::PaperSmile => smile_or_frown(neutral, true),
            Control::PaperFrown => smile_or_frown(neutral, false),
            Control::PaperMouthOpen => mouth_open(neutral),
            Control::PaperBrowRaiseRight => brow_raise(neutral, false),
            Control::PaperBrowRaiseLeft => brow_raise(neutral, true),
            Control::EyeCloseRight => eye_close(neutral, false),
            Control::EyeCloseLeft => eye_close(neutral, true),
            Control::LipShiftRight => lip_shift(neutral, false),
            Control::LipShiftLeft => lip_shift(neutral, true),
        }
    }
}

/// Why an expression string or state was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExprError {
    #[error("unknown expression {name:?}{}", suggest(.suggestions))]
    UnknownControl { name: String, suggestions: Vec<&'static str> },
    #[error("the intensity of {name} is not a number: {text:?}")]
    BadNumber { name: String, text: String },
    #[error("the intensity of {name} is {value}; intensities run from 0 to 1")]
    OutOfRange { name: String, value: f64 },
    #[error("{name} is given twice")]
    Repeated { name: String },
    #[error("item {item} of the expression is empty (two commas, or a comma at an end)")]
    EmptyItem { item: usize },
    #[error("the expression moves the curves out of order: {0}")]
    Invalid(ModelError),
}

fn suggest(names: &[&'static str]) -> String {
    if names.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", names.join(" or "))
    }
}

/// An expression state: controls with intensities in [0, 1]. The empty
/// state is the neutral face.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expression {
    items: Vec<(Control, f64)>,
}

impl Expression {
    /// The neutral face.
    pub fn neutral() -> Self {
        Self::default()
    }

    /// This state with `control` at `intensity` (replacing any it had).
    pub fn with(mut self, control: Control, intensity: f64) -> Result<Self, ExprError> {
        check_intensity(control.name(), intensity)?;
        self.items.retain(|(c, _)| *c != control);
        self.items.push((control, intensity));
        Ok(self)
    }

    pub fn items(&self) -> &[(Control, f64)] {
        &self.items
    }

    /// Parses an expression string: comma-separated `name` or
    /// `name:intensity` items, e.g. `paper-smile:0.7, paper-brow-raise-left`
    /// (a bare name means intensity 1; names ignore case; spaces are
    /// ignored around names and numbers; an empty string is neutral).
    pub fn parse(text: &str) -> Result<Self, ExprError> {
        let mut state = Expression::neutral();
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
            let control = Control::by_name(name)
                .ok_or_else(|| ExprError::UnknownControl { name: name.to_string(), suggestions: nearest(name) })?;
            let intensity = match number {
                None => 1.0,
                Some(v) => v
                    .parse::<f64>()
                    .map_err(|_| ExprError::BadNumber { name: control.name().into(), text: v.to_string() })?,
            };
            check_intensity(control.name(), intensity)?;
            if state.items.iter().any(|(c, _)| *c == control) {
                return Err(ExprError::Repeated { name: control.name().into() });
            }
            state.items.push((control, intensity));
        }
        Ok(state)
    }

    /// The displacement of `neutral`'s face points in this state:
    /// `Σ t_c D_c`.
    pub fn displacement(&self, neutral: &FaceModel) -> Displacement {
        let mut total = zero();
        for &(control, t) in &self.items {
            for (row, d) in total.iter_mut().zip(control.displacement(neutral)) {
                for (p, q) in row.iter_mut().zip(d) {
                    *p += q * t;
                }
            }
        }
        total
    }

    /// `neutral` in this state: its curves plus the displacement, checked as
    /// any model is.
    pub fn apply(&self, neutral: &FaceModel) -> Result<FaceModel, ExprError> {
        let moved = neutral
            .curves()
            .iter()
            .zip(self.displacement(neutral))
            .map(|(curve, d)| std::array::from_fn(|i| curve[i] + d[i]))
            .collect();
        FaceModel::new(neutral.meta().clone(), neutral.z_mirror(), moved).map_err(ExprError::Invalid)
    }
}

impl fmt::Display for Expression {
    /// The expression string, which [`Expression::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let items: Vec<String> = self
            .items
            .iter()
            .map(|&(c, t)| if t == 1.0 { c.name().to_string() } else { format!("{}:{t}", c.name()) })
            .collect();
        f.write_str(&items.join(", "))
    }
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

/// The known names nearest to `name` (Levenshtein distance), at most three.
fn nearest(name: &str) -> Vec<&'static str> {
    let name = name.to_ascii_lowercase();
    let mut scored: Vec<(usize, &'static str)> =
        Control::ALL.iter().map(|c| (strsim::levenshtein(&name, c.name()), c.name())).collect();
    scored.sort();
    let best = scored.first().map_or(0, |s| s.0);
    scored.into_iter().filter(|(d, _)| *d <= best + 2 && *d <= name.len().max(4)).take(3).map(|(_, n)| n).collect()
}

#[cfg(test)]
pub(crate) mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use glam::DVec3;

    use super::*;
    use crate::face::{self, ModelMeta, CURVES, POINTS};

    /// A face of straight lines: point i of curve j at `((i − 12) + 0.1 j, j, 10)`.
    pub(crate) fn grid_face() -> FaceModel {
        let curves = (1..=CURVES)
            .map(|j| std::array::from_fn(|k| DVec3::new((k as f64 + 1.0 - 12.0) + 0.1 * j as f64, j as f64, 10.0)))
            .collect();
        FaceModel::new(ModelMeta::default(), 0.0, curves).unwrap()
    }

    #[test]
    fn intensity_zero_is_the_identity_and_intensity_is_linear() {
        let james = face::builtin("james").unwrap();
        for control in Control::ALL {
            let zero = Expression::neutral().with(control, 0.0).unwrap().apply(&james).unwrap();
            assert_eq!(zero.curves(), james.curves(), "{}", control.name());
            let half = Expression::neutral().with(control, 0.5).unwrap().displacement(&james);
            let full = control.displacement(&james);
            for (a, b) in half.iter().flatten().zip(full.iter().flatten()) {
                assert!((*a * 2.0 - *b).length() < 1e-12, "{}", control.name());
            }
        }
    }

    #[test]
    fn the_left_brow_raise_mirrors_the_right_on_a_symmetric_face() {
        let f = face::analytic_test_face();
        let (r, l) = (brow_raise(&f, false), brow_raise(&f, true));
        for j in 0..CURVES {
            for i in 0..POINTS {
                let (a, b) = (r[j][i], l[j][POINTS - 1 - i]);
                assert!((a.x + b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn every_control_at_full_intensity_keeps_the_faces_valid_but_the_papers_frown() {
        for model in ["james", "mediapipe-canonical", "analytic-test-face"] {
            let f = face::builtin(model).unwrap();
            for control in Control::ALL.into_iter().filter(|&c| c != Control::PaperFrown) {
                let moved = Expression::neutral().with(control, 1.0).unwrap().apply(&f).unwrap();
                // No neighbouring curves cross at any point.
                for j in 1..CURVES {
                    for i in 1..=POINTS {
                        let (below, above) = (moved.point(j, i).y, moved.point(j + 1, i).y);
                        assert!(
                            below < above,
                            "{model} {}: curves {j} and {} cross at point {i}",
                            control.name(),
                            j + 1
                        );
                    }
                }
            }
            // As printed, eq. 7's frown moves curve 4 down by 0.55 |c₁₁ − c₄|,
            // several of our gaps: past t ≈ 0.45 it crosses curve 3, and the
            // result is refused, naming the curves.
            let frown = |t: f64| Expression::neutral().with(Control::PaperFrown, t).unwrap().apply(&f);
            assert!(frown(0.45).is_ok(), "{model}");
            let err = frown(1.0).unwrap_err();
            assert!(err.to_string().contains("curve 4 is not above curve 3"), "{model}: {err}");
        }
    }

    #[test]
    fn expression_strings_parse_forgivingly_and_round_trip() {
        let e = Expression::parse("  Paper-Smile : 0.7 ,paper-brow-raise-left").unwrap();
        assert_eq!(e.items(), &[(Control::PaperSmile, 0.7), (Control::PaperBrowRaiseLeft, 1.0)]);
        assert_eq!(e.to_string(), "paper-smile:0.7, paper-brow-raise-left");
        assert_eq!(Expression::parse(&e.to_string()).unwrap(), e);
        assert_eq!(Expression::parse("").unwrap(), Expression::neutral());
        let tiny = Expression::neutral().with(Control::PaperFrown, 0.1 + 0.2).unwrap();
        assert_eq!(Expression::parse(&tiny.to_string()).unwrap(), tiny, "floats print exactly");
    }

    #[test]
    fn each_bad_expression_string_has_its_own_error() {
        let err = |s: &str| Expression::parse(s).unwrap_err();
        assert!(
            matches!(err("paper-smlie"), ExprError::UnknownControl { ref suggestions, .. } if suggestions[0] == "paper-smile")
        );
        assert!(err("paper-smlie").to_string().contains("did you mean paper-smile"));
        assert!(matches!(err("paper-smile:lots"), ExprError::BadNumber { ref text, .. } if text == "lots"));
        assert!(matches!(err("paper-smile:NaN"), ExprError::BadNumber { .. }));
        assert!(matches!(err("paper-smile:1.5"), ExprError::OutOfRange { value, .. } if value == 1.5));
        assert!(matches!(err("paper-smile:-0.1"), ExprError::OutOfRange { .. }));
        assert!(matches!(err("paper-smile:inf"), ExprError::OutOfRange { .. }));
        assert!(matches!(err("paper-smile, paper-smile:0.2"), ExprError::Repeated { .. }));
        assert!(matches!(err("paper-smile,,paper-frown"), ExprError::EmptyItem { item: 2 }));
        assert!(matches!(Expression::neutral().with(Control::PaperSmile, f64::NAN), Err(ExprError::BadNumber { .. })));
    }
}
