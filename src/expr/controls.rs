//! The controls: every displacement of the neutral curves that an
//! expression is made of, one per paper transform, per side of each action
//! unit with a design of its own, and per lower-lip shift.

use std::sync::OnceLock;

use crate::expr::designed::{eye_close, jaw, lip_shift, Bump, Jaw};
use crate::expr::facs::{
    Design, Sides, ACTION_UNITS, JAW_POINT, LIP_ROLL_LOWER, LIP_ROLL_UPPER, LIP_SHRUG_UPPER, MOUTH_CLOSE_UNDOES,
};
use crate::expr::paper::{brow_raise, mouth_open, smile_or_frown, zero, Displacement};
use crate::expr::pose::{Crease, Pose};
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
    Jaw(Jaw, &'static [Bump]),
    JawShift(&'static [Bump]),
    Gaze {
        yaw: f64,
        pitch: f64,
        lids: &'static [Bump],
    },
    Head {
        yaw: f64,
        pitch: f64,
        roll: f64,
        forward: f64,
    },
    /// The lips held together over the jaw `Jaw` opens: its lower lip's
    /// parting undone.
    MouthClose(Jaw),
}

#[derive(Debug)]
struct ControlDef {
    name: String,
    title: String,
    facs: Option<u8>,
    side: Side,
    shape: Shape,
    /// The control whose weight caps this one's (ARKit's mouthClose, a
    /// corrective of jawOpen, is at most the jaw's opening).
    cap: Option<Control>,
    /// The creases it shows (its action unit's).
    creases: &'static [(Crease, f64)],
    /// How far it raises the lower lid (its action unit's).
    lower_lid: f64,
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
            cap: None,
            creases: &[],
            lower_lid: 0.0,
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
                Design::Jaw(j, lips) => Shape::Jaw(j, lips),
                Design::JawShift(bumps) => Shape::JawShift(bumps),
                Design::Gaze { yaw, pitch, lids } => Shape::Gaze { yaw, pitch, lids },
                Design::Head { yaw, pitch, roll, forward } => Shape::Head { yaw, pitch, roll, forward },
                Design::Same(_) => continue,
            };
            let n = unit.number;
            let (creases, lower_lid) = (unit.creases, unit.lower_lid);
            match unit.sides {
                Sides::Middle => {
                    let name = format!("au{n}");
                    t.push(ControlDef { creases, lower_lid, ..def(&name, unit.name, Some(n), Side::Middle, shape) })
                }
                Sides::Each | Sides::Towards => {
                    for side in [Side::Right, Side::Left] {
                        let title = match unit.sides {
                            Sides::Towards => format!("{}, towards the face's {}", unit.name, side.name()),
                            _ => format!("{}, the face's {}", unit.name, side.name()),
                        };
                        let name = format!("au{n}-{}", side.name());
                        t.push(ControlDef { creases, lower_lid, ..def(&name, &title, Some(n), side, shape) });
                    }
                }
            }
        }
        for side in [Side::Right, Side::Left] {
            let title = format!("the lower lip slides towards the face's {}", side.name());
            t.push(def(&format!("lip-shift-{}", side.name()), &title, None, side, Shape::LipShift));
        }
        let middle = Side::Middle;
        let rolls = [
            ("lip-roll-upper", "AU28 (lip suck), the upper lip rolled in", LIP_ROLL_UPPER),
            ("lip-roll-lower", "AU28 (lip suck), the lower lip rolled in", LIP_ROLL_LOWER),
        ];
        for (name, title, bumps) in rolls {
            t.push(def(name, title, Some(28), middle, Shape::Bumps(bumps)));
        }
        let shrug = "the upper lip pushed up, the lower following (ARKit's mouthShrugUpper)";
        t.push(def("lip-shrug-upper", shrug, None, middle, Shape::Bumps(LIP_SHRUG_UPPER)));
        let close = "the lips held together over an open jaw (ARKit's mouthClose), at most as far as au26 opens it";
        t.push(ControlDef {
            cap: t.iter().position(|d| d.name == "au26").map(|k| Control(k as u16)),
            ..def("mouth-close", close, None, middle, Shape::MouthClose(MOUTH_CLOSE_UNDOES))
        });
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

    /// The control whose weight caps this one's in a state, if any.
    pub fn cap(self) -> Option<Control> {
        self.def().cap
    }

    /// Its displacement of `neutral`'s face points at intensity 1.
    pub fn displacement(self, neutral: &FaceModel) -> Displacement {
        self.movement(neutral).0
    }

    /// Its pose at intensity 1 (see [`Pose`]): the neutral pose for a
    /// control that moves only the curves.
    pub fn pose(self, neutral: &FaceModel) -> Pose {
        self.movement(neutral).1
    }

    /// Its displacement and pose at intensity 1 (the pose's `lips_apart`
    /// read off the displacement: curve 8's rise less curve 7's on the
    /// midline).
    pub fn movement(self, neutral: &FaceModel) -> (Displacement, Pose) {
        let (d, mut pose) = self.shaped(neutral);
        let m = crate::face::MIDLINE_POINT - 1;
        pose.lips_apart = d[7][m].y - d[6][m].y;
        let lid = self.def().lower_lid;
        match self.side() {
            Side::Middle => pose.lower_lids = [lid; 2],
            Side::Right => pose.lower_lids[0] = lid,
            Side::Left => pose.lower_lids[1] = lid,
        }
        for &(crease, amount) in self.def().creases {
            let k = crease.index();
            match (crease.sided(), self.side()) {
                (true, Side::Middle) => (pose.creases[k], pose.creases[k + 1]) = (amount, amount),
                (true, Side::Right) => pose.creases[k] = amount,
                (true, Side::Left) => pose.creases[k + 1] = amount,
                (false, Side::Middle) => pose.creases[k] = amount,
                (false, _) => pose.creases[k] = 0.5 * amount,
            }
        }
        (d, pose)
    }

    fn shaped(self, neutral: &FaceModel) -> (Displacement, Pose) {
        let left = self.side() == Side::Left;
        let eye = usize::from(left);
        let bumps = |bumps: &[Bump]| {
            let mut d = zero();
            for b in bumps {
                b.add_to(neutral, left, &mut d);
            }
            d
        };
        let still = Pose::default();
        match self.def().shape {
            Shape::PaperSmile => (smile_or_frown(neutral, true), still),
            Shape::PaperFrown => (smile_or_frown(neutral, false), still),
            Shape::PaperMouthOpen => (mouth_open(neutral), still),
            Shape::PaperBrowRaise => (brow_raise(neutral, left), still),
            Shape::EyeClose => {
                let mut pose = still;
                pose.lids_shut[eye] = 1.0;
                (eye_close(neutral, left), pose)
            }
            Shape::LipShift => (lip_shift(neutral, left), still),
            Shape::Bumps(b) => (bumps(b), still),
            Shape::Jaw(j, lips) => {
                let (mut d, pose) = jaw(neutral, &j);
                crate::expr::add_scaled(&mut d, 1.0, &bumps(lips));
                (d, pose)
            }
            Shape::JawShift(b) => {
                let d = bumps(b);
                let (j, i) = JAW_POINT;
                (d.clone(), Pose { jaw_move: d[j - 1][i - 1], ..still })
            }
            Shape::Gaze { yaw, pitch, lids } => {
                let mut pose = still;
                pose.gaze[eye] = [yaw.to_radians(), pitch.to_radians()];
                (bumps(lids), pose)
            }
            Shape::Head { yaw, pitch, roll, forward } => {
                let head = [yaw, pitch, roll].map(f64::to_radians);
                (zero(), Pose { head, head_forward: forward, ..still })
            }
            Shape::MouthClose(opening) => (crate::expr::designed::mouth_close(neutral, &opening), still),
        }
    }
}
