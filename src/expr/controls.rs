//! The controls: every displacement of the neutral curves that an
//! expression is made of, one per paper transform, per side of each action
//! unit with a design of its own, and per lower-lip shift.

use std::sync::OnceLock;

use crate::expr::designed::{eye_close, lip_shift, Bump};
use crate::expr::facs::{Design, Sides, ACTION_UNITS};
use crate::expr::paper::{brow_raise, mouth_open, smile_or_frown, zero, Displacement};
use crate::face::FaceModel;

/// Which half of the face a control moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Both halves, symmetrically about the midline.
    Middle,
    /// The face's own right (the viewer's left).
    Right,
    /// The face's own left.
    Left,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Middle => "middle",
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

/// A control: one displacement of the neutral face points, scaled by its
/// intensity. Cheap to copy and compare; [`Control::all`] lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Control(u16);

#[derive(Clone, Copy, Debug)]
enum Shape {
    PaperSmile,
    PaperFrown,
    PaperMouthOpen,
    PaperBrowRaise,
    EyeClose,
    LipShift,
    Bumps(&'static [Bump]),
}

#[derive(Debug)]
struct ControlDef {
    name: String,
    title: String,
    facs: Option<u8>,
    side: Side,
    shape: Shape,
}

fn table() -> &'static [ControlDef] {
    static TABLE: OnceLock<Vec<ControlDef>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let def = |name: &str, title: &str, facs, side, shape| ControlDef {
            name: name.to_string(),
            title: title.to_string(),
            facs,
            side,
            shape,
        };
        let mut t = vec![
            def("paper-smile", "the paper's smile (eq. 7), as printed", None, Side::Middle, Shape::PaperSmile),
            def("paper-frown", "the paper's frown (eq. 7), as printed", None, Side::Middle, Shape::PaperFrown),
            def(
                "paper-mouth-open",
                "the paper's mouth opening (section 4.2), as printed",
                None,
                Side::Middle,
                Shape::PaperMouthOpen,
            ),
            def(
                "paper-brow-raise-right",
                "the paper's right eyebrow raise (eq. 8), as printed",
                None,
                Side::Right,
                Shape::PaperBrowRaise,
            ),
            def(
                "paper-brow-raise-left",
                "the paper's left eyebrow raise (eq. 8, mirrored), as printed",
                None,
                Side::Left,
                Shape::PaperBrowRaise,
            ),
        ];
        for unit in ACTION_UNITS {
            let shape = match unit.design {
                Design::Bumps(bumps) => Shape::Bumps(bumps),
                Design::EyeClose => Shape::EyeClose,
                Design::Same(_) | Design::Paper(_) => continue,
            };
            let n = unit.number;
            match unit.sides {
                Sides::Middle => t.push(def(&format!("au{n}"), unit.name, Some(n), Side::Middle, shape)),
                Sides::Each | Sides::Towards => {
                    for side in [Side::Right, Side::Left] {
                        let title = match unit.sides {
                            Sides::Towards => format!("{}, towards the face's {}", unit.name, side.name()),
                            _ => format!("{}, the face's {}", unit.name, side.name()),
                        };
                        t.push(def(&format!("au{n}-{}", side.name()), &title, Some(n), side, shape));
                    }
                }
            }
        }
        for side in [Side::Right, Side::Left] {
            let title = format!("the lower lip slides towards the face's {}", side.name());
            t.push(def(&format!("lip-shift-{}", side.name()), &title, None, side, Shape::LipShift));
        }
        t
    })
}

impl Control {
    /// Every control: the paper's five, the action units by number (right
    /// before left), the lower-lip shifts.
    pub fn all() -> impl Iterator<Item = Control> {
        (0..table().len() as u16).map(Control)
    }

    /// The control by its name, ignoring case.
    pub fn by_name(name: &str) -> Option<Control> {
        Control::all().find(|c| c.name().eq_ignore_ascii_case(name))
    }

    /// The position of the control in [`Control::all`].
    pub fn index(self) -> usize {
        self.0 as usize
    }

    fn def(self) -> &'static ControlDef {
        &table()[self.index()]
    }

    /// Its name in expression strings, for example `au12-left`.
    pub fn name(self) -> &'static str {
        &self.def().name
    }

    /// A line on what it does.
    pub fn title(self) -> &'static str {
        &self.def().title
    }

    /// Its FACS action unit, if it is one.
    pub fn facs(self) -> Option<u8> {
        self.def().facs
    }

    pub fn side(self) -> Side {
        self.def().side
    }

    /// Its displacement of `neutral`'s face points at intensity 1.
    pub fn displacement(self, neutral: &FaceModel) -> Displacement {
        let left = self.side() == Side::Left;
        match self.def().shape {
            Shape::PaperSmile => smile_or_frown(neutral, true),
            Shape::PaperFrown => smile_or_frown(neutral, false),
            Shape::PaperMouthOpen => mouth_open(neutral),
            Shape::PaperBrowRaise => brow_raise(neutral, left),
            Shape::EyeClose => eye_close(neutral, left),
            Shape::LipShift => lip_shift(neutral, left),
            Shape::Bumps(bumps) => {
                let mut d = zero();
                for b in bumps {
                    b.add_to(neutral, left, &mut d);
                }
                d
            }
        }
    }
}
