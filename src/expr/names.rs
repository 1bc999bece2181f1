//! Every name an expression string may use, and what each means as
//! weighted controls: the controls' own names, both sides of the action
//! units (`au12`) and their FACS names (`lip-corner-puller-left`), everyday
//! names, presets, and the names that ARKit / MediaPipe, VRM and EMFACS use.
//!
//! A name means a sum of controls with weights; at intensity t each control
//! moves by t times its weight. Names that share controls add up.

use std::sync::OnceLock;

use crate::expr::controls::{Control, Side};
use crate::expr::facs::{Design, Sides, ACTION_UNITS};

/// Where a name comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Source {
    /// A control's own name (`au12-left`, `paper-smile`).
    Control,
    /// An action unit on both sides (`au12`), or its FACS name (`lip-corner-puller`).
    Facs,
    /// An everyday name (`smile`, `frown-left`).
    Everyday,
    /// One of the paper's combinations (Figure 7).
    Paper,
    /// An EMFACS emotion prototype (`happiness`).
    Emfacs,
    /// An ARKit / MediaPipe Face Landmarker blendshape (`mouthSmileLeft`).
    Arkit,
    /// A VRM expression preset (`happy`, `aa`, `blinkLeft`).
    Vrm,
}

impl Source {
    pub fn name(self) -> &'static str {
        match self {
            Source::Control => "control",
            Source::Facs => "facs",
            Source::Everyday => "everyday",
            Source::Paper => "paper",
            Source::Emfacs => "emfacs",
            Source::Arkit => "arkit",
            Source::Vrm => "vrm",
        }
    }
}

/// A name of an expression string: cheap to copy; see [`Name::all`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Name(u16);

#[derive(Debug)]
struct NameDef {
    name: String,
    source: Source,
    /// Empty for an accepted name with no counterpart on the face (or
    /// for [`NEUTRAL`]).
    meaning: Vec<(Control, f64)>,
    note: &'static str,
}

/// Names in terms of earlier names: `(name, source, [(name, weight)], note)`.
/// An empty meaning is a name we accept and report as unsupported.
type Entry = (&'static str, Source, &'static [(&'static str, f64)], &'static str);

use Source::{Arkit, Emfacs, Everyday, Paper, Vrm};

const NAMED: &[Entry] = &[
    ("smile", Everyday, &[("au6", 1.0), ("au12", 1.0)], "AU6+12"),
    ("smile-right", Everyday, &[("au6-right", 1.0), ("au12-right", 1.0)], "AU6+12 on the face's right"),
    ("smile-left", Everyday, &[("au6-left", 1.0), ("au12-left", 1.0)], "AU6+12 on the face's left"),
    // The chin raised (AU17) under the lowered corners arches the lower lip,
    // the frown's ☹: the corners alone read faintly.
    ("frown", Everyday, &[("au15", 1.0), ("au17", 1.0), ("au4", 0.4)], "AU15+17 with AU4 at 0.4"),
    ("frown-right", Everyday, &[("au15-right", 1.0), ("au4-right", 0.4)], "AU15+4 on the face's right"),
    ("frown-left", Everyday, &[("au15-left", 1.0), ("au4-left", 0.4)], "AU15+4 on the face's left"),
    ("mouth-open", Everyday, &[("au25", 1.0), ("au26", 1.0)], "AU25+26"),
    ("brow-raise", Everyday, &[("au1", 1.0), ("au2", 1.0)], "AU1+2"),
    ("brow-raise-right", Everyday, &[("au1-right", 1.0), ("au2-right", 1.0)], "AU1+2 on the face's right"),
    ("brow-raise-left", Everyday, &[("au1-left", 1.0), ("au2-left", 1.0)], "AU1+2 on the face's left"),
    ("brow-raise-smile", Paper, &[("brow-raise", 1.0), ("smile", 1.0)], "the paper's Figure 7"),
    ("brow-raise-frown", Paper, &[("brow-raise", 1.0), ("frown", 1.0)], "the paper's Figure 7"),
    ("happiness", Emfacs, &[("au6", 1.0), ("au12", 1.0)], "AU6+12"),
    // AU4 at B: in FACS, 1+4 raises the brows' inner corners and draws them
    // together (the oblique, sad brow); our bumps sum, and AU4 at E cancelled
    // AU1's lift at the inner end and lowered the rest, which read as anger.
    ("sadness", Emfacs, &[("au1", 1.0), ("au4", 0.4), ("au15", 1.0)], "AU1+4B+15"),
    // EMFACS's variant with the mouth stretched (1+2+5B+27), at D: with
    // AU26, the designed jaw drop, the mouth read as talking, not agape.
    ("surprise", Emfacs, &[("au1", 1.0), ("au2", 1.0), ("au5", 0.4), ("au27", 0.8)], "AU1+2+5B+27D"),
    // EMFACS's 1+2+4+5+20+25,27: the inner brows raised more than the
    // outer (AU2 at A-B) and drawn together (AU4 at B), the lids wide, the
    // lips stretched back over a mouth opened wide. With AU2 and AU4 at E
    // the brows went flat and high, which reads as surprise, or knotted,
    // which reads as anger.
    (
        "fear",
        Emfacs,
        &[("au1", 1.0), ("au2", 0.3), ("au4", 0.4), ("au5", 1.0), ("au20", 1.0), ("au25", 1.0), ("au27", 0.7)],
        "AU1+2A+4B+5+20+25+27C",
    ),
    // EMFACS's 4+5+7+10+23+25: the brows down and knotted, the lids
    // glaring, the lips pressed thin and drawn up off the teeth, parted.
    // The lid raised at C, not E: AU4 at E already folds the lid-to-brow
    // skin to about half its height, and with AU5 at E too the brow sat on
    // the lid (on mediapipe-canonical, curve 21 met curve 20).
    (
        "anger",
        Emfacs,
        &[("au4", 1.0), ("au5", 0.6), ("au7", 1.0), ("au10", 1.0), ("au23", 1.0), ("au25", 0.6)],
        "AU4+5C+7+10+23+25C",
    ),
    ("disgust", Emfacs, &[("au9", 1.0), ("au15", 1.0), ("au16", 1.0)], "AU9+15+16"),
    // ARKit's 52 blendshapes (also MediaPipe Face Landmarker's). Left and
    // right are the face's own, as in Apple's documentation.
    ("browDownLeft", Arkit, &[("au4-left", 1.0)], ""),
    ("browDownRight", Arkit, &[("au4-right", 1.0)], ""),
    ("browInnerUp", Arkit, &[("au1", 1.0)], ""),
    ("browOuterUpLeft", Arkit, &[("au2-left", 1.0)], ""),
    ("browOuterUpRight", Arkit, &[("au2-right", 1.0)], ""),
    ("cheekPuff", Arkit, &[("au34", 1.0)], ""),
    ("cheekSquintLeft", Arkit, &[("au6-left", 1.0)], ""),
    ("cheekSquintRight", Arkit, &[("au6-right", 1.0)], ""),
    ("eyeBlinkLeft", Arkit, &[("au43-left", 1.0)], ""),
    ("eyeBlinkRight", Arkit, &[("au43-right", 1.0)], ""),
    // In is towards the nose, out towards the ear: the left eye looks out
    // towards the face's left (AU61), the right eye in towards it.
    ("eyeLookDownLeft", Arkit, &[("au64-left", 1.0)], ""),
    ("eyeLookDownRight", Arkit, &[("au64-right", 1.0)], ""),
    ("eyeLookInLeft", Arkit, &[("au62-left", 1.0)], "the left eye towards the nose"),
    ("eyeLookInRight", Arkit, &[("au61-right", 1.0)], "the right eye towards the nose"),
    ("eyeLookOutLeft", Arkit, &[("au61-left", 1.0)], "the left eye towards its ear"),
    ("eyeLookOutRight", Arkit, &[("au62-right", 1.0)], "the right eye towards its ear"),
    ("eyeLookUpLeft", Arkit, &[("au63-left", 1.0)], ""),
    ("eyeLookUpRight", Arkit, &[("au63-right", 1.0)], ""),
    ("eyeSquintLeft", Arkit, &[("au7-left", 1.0)], ""),
    ("eyeSquintRight", Arkit, &[("au7-right", 1.0)], ""),
    ("eyeWideLeft", Arkit, &[("au5-left", 1.0)], ""),
    ("eyeWideRight", Arkit, &[("au5-right", 1.0)], ""),
    ("jawForward", Arkit, &[("au29", 1.0)], ""),
    ("jawLeft", Arkit, &[("au30-left", 1.0)], ""),
    ("jawOpen", Arkit, &[("au26", 1.0)], ""),
    ("jawRight", Arkit, &[("au30-right", 1.0)], ""),
    ("mouthClose", Arkit, &[("mouth-close", 1.0)], "at most as far as jawOpen opens the jaw"),
    ("mouthDimpleLeft", Arkit, &[("au14-left", 1.0)], ""),
    ("mouthDimpleRight", Arkit, &[("au14-right", 1.0)], ""),
    ("mouthFrownLeft", Arkit, &[("au15-left", 1.0)], ""),
    ("mouthFrownRight", Arkit, &[("au15-right", 1.0)], ""),
    ("mouthFunnel", Arkit, &[("au22", 1.0)], ""),
    ("mouthLeft", Arkit, &[("lip-shift-left", 1.0)], "the lower lip only"),
    ("mouthLowerDownLeft", Arkit, &[("au16", 0.5)], "half of AU16, which is not sided"),
    ("mouthLowerDownRight", Arkit, &[("au16", 0.5)], "half of AU16, which is not sided"),
    ("mouthPressLeft", Arkit, &[("au24", 0.5)], "half of AU24, which is not sided"),
    ("mouthPressRight", Arkit, &[("au24", 0.5)], "half of AU24, which is not sided"),
    ("mouthPucker", Arkit, &[("au18", 1.0)], ""),
    ("mouthRight", Arkit, &[("lip-shift-right", 1.0)], "the lower lip only"),
    ("mouthRollLower", Arkit, &[("lip-roll-lower", 1.0)], "AU28 on the lower lip"),
    ("mouthRollUpper", Arkit, &[("lip-roll-upper", 1.0)], "AU28 on the upper lip"),
    ("mouthShrugLower", Arkit, &[("au17", 1.0)], ""),
    ("mouthShrugUpper", Arkit, &[("lip-shrug-upper", 1.0)], ""),
    ("mouthSmileLeft", Arkit, &[("au12-left", 1.0)], ""),
    ("mouthSmileRight", Arkit, &[("au12-right", 1.0)], ""),
    ("mouthStretchLeft", Arkit, &[("au20-left", 1.0)], ""),
    ("mouthStretchRight", Arkit, &[("au20-right", 1.0)], ""),
    ("mouthUpperUpLeft", Arkit, &[("au10-left", 1.0)], ""),
    ("mouthUpperUpRight", Arkit, &[("au10-right", 1.0)], ""),
    ("noseSneerLeft", Arkit, &[("au9-left", 1.0)], ""),
    ("noseSneerRight", Arkit, &[("au9-right", 1.0)], ""),
    ("tongueOut", Arkit, &[("au19", 1.0)], ""),
    // VRM's expression presets ("blink" is AU45's own name).
    ("happy", Vrm, &[("smile", 1.0)], ""),
    ("angry", Vrm, &[("anger", 1.0)], ""),
    ("sad", Vrm, &[("sadness", 1.0)], ""),
    ("relaxed", Vrm, &[("au12", 0.5), ("au6", 0.4), ("au43", 0.25)], "a soft smile, lids lowered"),
    ("surprised", Vrm, &[("surprise", 1.0)], ""),
    ("aa", Vrm, &[("au25", 1.0), ("au26", 1.0), ("au27", 0.4)], "mouth open wide"),
    ("ih", Vrm, &[("au25", 0.5), ("au20", 0.5), ("au12", 0.2)], "lips parted and spread"),
    ("ou", Vrm, &[("au25", 0.4), ("au23", 0.8), ("au26", 0.3)], "lips parted and narrowed (no pucker)"),
    ("ee", Vrm, &[("au25", 0.35), ("au20", 0.8)], "lips parted and stretched"),
    ("oh", Vrm, &[("au25", 0.7), ("au26", 0.7), ("au23", 0.4)], "mouth open, lips narrowed"),
    ("blinkLeft", Vrm, &[("au43-left", 1.0)], ""),
    ("blinkRight", Vrm, &[("au43-right", 1.0)], ""),
    ("lookUp", Vrm, &[("au63", 1.0)], ""),
    ("lookDown", Vrm, &[("au64", 1.0)], ""),
    ("lookLeft", Vrm, &[("au61", 1.0)], "towards the face's own left"),
    ("lookRight", Vrm, &[("au62", 1.0)], "towards the face's own right"),
    // The face at rest: a name that moves nothing, and is no gap.
    ("neutral", Vrm, &[], "the face at rest"),
    // AU28 on both lips (each lip is a control of its own).
    ("au28", Source::Facs, &[("lip-roll-upper", 1.0), ("lip-roll-lower", 1.0)], "both lips"),
    ("lip-suck", Source::Facs, &[("au28", 1.0)], ""),
];

/// The one name with no controls that is not a gap: VRM's neutral.
const NEUTRAL: &str = "neutral";

/// The ARKit / MediaPipe blendshape names, all 52 of them, accepted.
pub fn arkit_names() -> impl Iterator<Item = &'static str> {
    NAMED.iter().filter(|e| e.1 == Arkit).map(|e| e.0)
}

/// The names, and an index by lower-case name.
#[derive(Default)]
struct Table {
    defs: Vec<NameDef>,
    /// Each name lowered, and its entry: sorted, for a binary search (a
    /// few hundred names: as quick as a hash map's SipHash, and no hash
    /// map's code in the wasm).
    index: Vec<(String, Name)>,
}

impl Table {
    fn add(&mut self, name: String, source: Source, meaning: Vec<(Control, f64)>, note: &'static str) {
        let key = name.to_ascii_lowercase();
        let Err(at) = self.search(&key) else { panic!("the name {name} is defined twice") };
        self.index.insert(at, (key, Name(self.defs.len() as u16)));
        self.defs.push(NameDef { name, source, meaning, note });
    }

    /// Where a lowered name is in the index, or would go.
    fn search(&self, key: &str) -> Result<usize, usize> {
        self.index.binary_search_by(|(k, _)| k.as_str().cmp(key))
    }

    /// The entry of a lowered name.
    fn find(&self, key: &str) -> Option<Name> {
        Some(self.index[self.search(key).ok()?].1)
    }
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = Table::default();
        for c in Control::all() {
            t.add(c.name().to_string(), Source::Control, vec![(c, 1.0)], "");
        }
        let control = |name: &str| Control::by_name(name).expect("a control of the action units");
        for unit in ACTION_UNITS {
            let (n, title) = (unit.number, unit.name.replace(' ', "-"));
            let sided = |side: Side| match unit.design {
                Design::Same(m) => control(&format!("au{m}-{}", side.name())),
                _ => control(&format!("au{n}-{}", side.name())),
            };
            let both = || vec![(sided(Side::Right), 1.0), (sided(Side::Left), 1.0)];
            // Both sides' (or the middle's) meaning, added as `au<n>` where it
            // is not a control's own name; a wink has one side only.
            let own_design = !matches!(unit.design, Design::Same(_));
            let own = match unit.sides {
                Sides::Middle if own_design => vec![(control(&format!("au{n}")), 1.0)],
                Sides::Middle | Sides::Each => both(),
                Sides::Towards => Vec::new(),
            };
            let one_sided_only = !own_design && unit.sides == Sides::Each;
            // A middle unit with its own control already has `au<n>` as the control's name.
            let named_by_control = unit.sides == Sides::Middle && own_design;
            if one_sided_only {
                for side in [Side::Right, Side::Left] {
                    t.add(format!("au{n}-{}", side.name()), Source::Facs, vec![(sided(side), 1.0)], "");
                }
            } else if !own.is_empty() && !named_by_control {
                let note = if unit.sides == Sides::Each { "both sides" } else { "" };
                t.add(format!("au{n}"), Source::Facs, own.clone(), note);
            }
            // The FACS name: both sides (not for a wink), and each side.
            if !own.is_empty() && !one_sided_only {
                t.add(title.clone(), Source::Facs, own, "");
            }
            if unit.sides != Sides::Middle {
                for side in [Side::Right, Side::Left] {
                    t.add(format!("{title}-{}", side.name()), Source::Facs, vec![(sided(side), 1.0)], "");
                }
            }
        }
        for &(name, source, parts, note) in NAMED {
            let mut meaning: Vec<(Control, f64)> = Vec::new();
            for &(part, weight) in parts {
                let part = t.find(part).unwrap_or_else(|| panic!("{name} refers to the unknown name {part}"));
                for &(c, w) in &t.defs[part.0 as usize].meaning {
                    merge(&mut meaning, c, w * weight);
                }
            }
            t.add(name.to_string(), source, meaning, note);
        }
        t
    })
}

/// Adds `weight` of `control` to a list of weighted controls, kept in order.
pub(crate) fn merge(meaning: &mut Vec<(Control, f64)>, control: Control, weight: f64) {
    match meaning.binary_search_by_key(&control, |&(c, _)| c) {
        Ok(k) => meaning[k].1 += weight,
        Err(k) => meaning.insert(k, (control, weight)),
    }
}

/// The longest a name may be, in bytes (a test holds every name to it).
const LONGEST: usize = 64;

impl Name {
    /// Every name, controls first, then the action units' names, then the
    /// rest in the order of the table above.
    pub fn all() -> impl Iterator<Item = Name> {
        (0..table().defs.len() as u16).map(Name)
    }

    /// The name, ignoring case.
    pub fn by_name(name: &str) -> Option<Name> {
        // Lowered on the stack (a tracker looks up every name of every
        // frame); a name longer than any known one is none of them.
        let mut lowered = [0; LONGEST];
        let lowered = lowered.get_mut(..name.len())?;
        lowered.copy_from_slice(name.as_bytes());
        lowered.make_ascii_lowercase();
        table().find(std::str::from_utf8(lowered).ok()?)
    }

    /// The name of a control.
    pub fn of(control: Control) -> Name {
        Name::by_name(control.name()).expect("every control has its name")
    }

    fn def(self) -> &'static NameDef {
        &table().defs[self.0 as usize]
    }

    pub fn as_str(self) -> &'static str {
        &self.def().name
    }

    pub fn source(self) -> Source {
        self.def().source
    }

    /// What the name moves: controls with weights, in control order.
    pub fn meaning(self) -> &'static [(Control, f64)] {
        &self.def().meaning
    }

    /// Whether the name has a counterpart on this face: it moves something,
    /// or it is VRM's `neutral`, the face at rest. (A name with none would
    /// be accepted and reported; since issue 31 every ARKit and VRM name
    /// has one.)
    pub fn supported(self) -> bool {
        !self.def().meaning.is_empty() || self.def().name == NEUTRAL
    }

    /// A line on the name: why it is unsupported, or what it is made of.
    pub fn note(self) -> &'static str {
        self.def().note
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn meaning(name: &str) -> Vec<(&'static str, f64)> {
        Name::by_name(name).unwrap().meaning().iter().map(|&(c, w)| (c.name(), w)).collect()
    }

    #[test]
    fn names_resolve_to_weighted_controls() {
        assert_eq!(meaning("AU12"), [("au12-right", 1.0), ("au12-left", 1.0)]);
        assert_eq!(meaning("lip-corner-puller-left"), [("au12-left", 1.0)]);
        assert_eq!(meaning("smile-left"), [("au6-left", 1.0), ("au12-left", 1.0)]);
        assert_eq!(meaning("wink-right"), [("au43-right", 1.0)]);
        assert_eq!(meaning("blink"), [("au43-right", 1.0), ("au43-left", 1.0)]);
        assert_eq!(meaning("au26"), [("au26", 1.0)]);
        assert_eq!(meaning("eyeLookInRight"), [("au61-right", 1.0)], "the right eye towards the nose");
        assert_eq!(meaning("lookLeft"), [("au61-right", 1.0), ("au61-left", 1.0)]);
        assert_eq!(meaning("au28"), [("lip-roll-upper", 1.0), ("lip-roll-lower", 1.0)]);
        assert!(meaning("neutral").is_empty() && Name::by_name("neutral").unwrap().supported());
        assert_eq!(meaning("jaw-sideways-left"), [("au30-left", 1.0)]);
        assert_eq!(Name::by_name("au30"), None, "the jaw goes one way");
        assert_eq!(Name::by_name("au46"), None, "a wink has one side");
        assert_eq!(meaning("surprise").iter().find(|m| m.0 == "au5-left").unwrap().1, 0.4, "5B");
        assert_eq!(meaning("noseSneerLeft"), [("au9-left", 1.0)]);
        assert_eq!(meaning("brow-raise-smile").len(), 8);
    }

    #[test]
    fn every_name_is_found_by_itself_in_any_case() {
        for name in Name::all() {
            let text = name.as_str();
            assert!(text.len() <= LONGEST, "{text}");
            assert_eq!(Name::by_name(text), Some(name));
            assert_eq!(Name::by_name(&text.to_ascii_uppercase()), Some(name));
        }
        assert_eq!(Name::by_name(&"a".repeat(LONGEST + 1)), None);
        assert_eq!(Name::by_name(""), None);
    }

    #[test]
    fn every_arkit_and_vrm_name_is_known() {
        assert_eq!(arkit_names().count(), 52);
        let unsupported: Vec<_> = Name::all().filter(|n| !n.supported()).map(|n| n.as_str()).collect();
        assert_eq!(unsupported, Vec::<&str>::new(), "issue 31: every name has a counterpart");
        let vrm = ["happy", "angry", "sad", "relaxed", "surprised", "aa", "ih", "ou", "ee", "oh", "blink", "neutral"];
        for n in vrm.into_iter().chain(["lookUp", "lookDown", "lookLeft", "lookRight"]) {
            assert!(Name::by_name(n).unwrap().supported(), "{n}");
        }
        assert_eq!(meaning("blinkLeft"), [("au43-left", 1.0)]);
        assert!(Name::all().all(|n| Name::by_name(n.as_str()) == Some(n)));
    }
}
