//! FACS-like action units (ours), each a sum of [`Bump`]s in the paper's
//! style, with the reason for its design beside it.
//!
//! Curves and points follow the landmark layout (conventions §2): the lips
//! meet between curves 7 and 8, the mouth's corners are points 6 and 18, the
//! nose's base is curve 11, the eyes lie on curves 18–20 (right eye points
//! 5–10) and the brows on 23–26. Every length is a [`Span`] of the neutral
//! face, so a design scales with the face it moves.
//!
//! Each design keeps neighbouring curves in order at intensity 1 on every
//! built-in face (tested): where a bump lifts a curve, the curve above lifts
//! at least nearly as much, by less than their gap.

use crate::expr::designed::{Bump, Jaw, Span};
use crate::expr::pose::Crease;

/// Lip line to the base of the nose on the midline (james: 2.1 cm).
pub const MOUTH: Span = Span::Height { low: 7, high: 11, point: 12 };
/// Corner to corner of the mouth (james: 4.9 cm).
pub const MOUTH_WIDTH: Span = Span::Width { curve: 7, point: 6 };
/// The open eye, lower lid to upper lid, mid-eye (james: 0.64 cm).
pub const EYE: Span = Span::Height { low: 18, high: 20, point: 7 };
/// Upper lid to the middle of the brow (james: 1.2 cm).
pub const BROW: Span = Span::Height { low: 20, high: 24, point: 8 };
/// Base of the nose to the lower lid, under the eye (james: 5.0 cm).
pub const CHEEK: Span = Span::Height { low: 11, high: 18, point: 6 };

/// How an action unit acts on the two halves of the face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    /// Scored left and right (`au12-left`, `au12-right`; `au12` is both).
    Each,
    /// One movement about the midline (`au17`).
    Middle,
    /// Sided by direction: `au30-left` moves the jaw towards the face's left.
    Towards,
}

/// What an action unit moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Design {
    Bumps(&'static [Bump]),
    /// The eye closing of [`eye_close`](crate::expr::eye_close).
    EyeClose,
    /// Another unit's movement (for example AU45, a blink, is AU43 briefly).
    Same(u8),
    /// A turn of the jaw ([`jaw`](crate::expr::jaw)), with bumps beside it.
    Jaw(Jaw, &'static [Bump]),
    /// The jaw moved by bumps: the lower teeth go as the chin does (curve
    /// 3, point 12, where [`JAW_POINT`] says).
    JawShift(&'static [Bump]),
    /// The eye turned, `yaw` degrees towards the face's left and `pitch`
    /// up, the lids following by bumps.
    Gaze {
        yaw: f64,
        pitch: f64,
        lids: &'static [Bump],
    },
    /// The head turned as a whole ([`Pose::head`](crate::expr::Pose::head)):
    /// `yaw` degrees towards the face's left, `pitch` up, `roll` the crown
    /// towards the face's left, and `forward` cm towards the viewer. The
    /// curves stay as they are: a renderer carries the face.
    Head {
        yaw: f64,
        pitch: f64,
        roll: f64,
        forward: f64,
    },
}

/// The face point whose movement a [`Design::JawShift`] gives the lower
/// teeth: curve 3 on the midline, the chin's front just below the lower
/// teeth's roots, which every jaw bump moves wholly.
pub const JAW_POINT: (usize, usize) = (3, 12);

/// A FACS action unit: number, name, sides and design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActionUnit {
    pub number: u8,
    pub name: &'static str,
    pub sides: Sides,
    pub design: Design,
    /// The creases it shows at intensity 1: on its own side for a sided
    /// crease, half of a crease of the middle per side.
    pub creases: &'static [(Crease, f64)],
    /// How far it raises the lower lid over the eye (its side's, or both
    /// for a unit of the middle): see `Pose::lower_lids`.
    pub lower_lid: f64,
}

/// The brow, from the skin above the lid (21) to the forehead (28): the
/// brow curves 23–26 move whole, the skin around them follows, the
/// forehead most of the way (at AU1's 8 mm, curve 27 taking 0.6 met curve
/// 26 on mediapipe-canonical, whose forehead starts close above the brow).
const BROW_CURVES: &[(usize, f64)] =
    &[(21, 0.25), (22, 0.6), (23, 1.0), (24, 1.0), (25, 1.0), (26, 1.0), (27, 0.85), (28, 0.45)];

/// Lip corner region, chin to cheek: the lip curves 7–8 at full weight.
const CORNER_CURVES: &[(usize, f64)] = &[
    (2, 0.1),
    (3, 0.3),
    (4, 0.55),
    (5, 0.8),
    (6, 0.95),
    (7, 1.0),
    (8, 1.0),
    (9, 0.95),
    (10, 0.8),
    (11, 0.55),
    (12, 0.3),
    (13, 0.1),
];

/// A corner bump: centred on the right mouth corner (point 6), reaching to
/// the midline and five points out.
const fn corner(curves: &'static [(usize, f64)], motion: [f64; 3]) -> Bump {
    Bump { curves, centre: 6.0, inward: 6.0, outward: 5.0, motion, unit: MOUTH }
}

/// A bump on the midline of the lips, reaching the mouth's corners.
const fn lips(curves: &'static [(usize, f64)], reach: f64, motion: [f64; 3]) -> Bump {
    Bump { curves, centre: 12.0, inward: reach, outward: reach, motion, unit: MOUTH }
}

/// AU1, inner brow raiser: the brow's inner end (point 10.5: the brow
/// band keeps the eyes' corners on points 5 and 10, and the brow reaches
/// past them, to about 10.7 inside and 3 to 3.8 outside on the built-in
/// faces) up by 0.7 of the lid-to-brow height (8.4 mm on james: FACS at E
/// raises the brows' inner corners high and bows their middle up; 0.45
/// read as a mild lift), reaching over the midline (to point 14), where
/// both sides' bumps meet smoothly, and out to 6.5.
const AU1: &[Bump] =
    &[Bump { curves: BROW_CURVES, centre: 10.5, inward: 3.5, outward: 4.0, motion: [-0.05, 0.7, 0.03], unit: BROW }];

/// AU2, outer brow raiser: the brow's outer part, points 2.5 to 6.5, up as
/// much as AU1 raises the inner end, falling to nothing at point 10.5 and at the edge (point 1). Bumps
/// whose reach is their centres' distance sum to one between the centres
/// (cos² + sin² = 1), so AU2's two make it flat across the brow's outer
/// part, and with AU1 they raise the whole brow evenly from 2.5 to 10.5
/// (eq. 8 raises the middle of the brow; its profile is zero at both ends).
const AU2: &[Bump] = &[
    Bump { curves: BROW_CURVES, centre: 6.5, inward: 4.0, outward: 4.0, motion: [0.0, 0.7, 0.0], unit: BROW },
    Bump { curves: BROW_CURVES, centre: 2.5, inward: 4.0, outward: 1.5, motion: [0.0, 0.7, 0.0], unit: BROW },
];

/// AU4, brow lowerer: the brow down and towards the midline, most at point
/// 9; the skin between the upper lid (20, still) and the brow (23) follows
/// by about its height there (curve 21 by 0.3, 22 by 0.65), so that it
/// folds evenly: pushed down by nearly as much as the brow, the skin just
/// above the lid took the whole fold, and with AU5 (anger) curve 21 met the
/// lid on mediapipe-canonical. The midline stays, so that one side lowers
/// alone. FACS at E: the brows low and drawn together, the skin between
/// them bunched; at 0.3 of the lid-to-brow height (3.6 mm on james) it read
/// only faintly beside a smile, and 0.45 (5.4 mm) as a frown, so 0.5
/// (6 mm) down and 0.25 (3 mm) in, a little forward (the brows' bulge).
/// With AU5 at E on the same side the lid-to-brow skin (9.6 mm on james)
/// takes both, 6 + 4.2 mm: more of either crossed its curves.
const AU4: &[Bump] = &[Bump {
    curves: &[(21, 0.35), (22, 0.7), (23, 1.0), (24, 1.0), (25, 1.0), (26, 1.0), (27, 0.5), (28, 0.1)],
    centre: 9.0,
    inward: 3.0,
    outward: 4.0,
    motion: [-0.25, -0.5, 0.05],
    unit: BROW,
}];

/// AU5, upper lid raiser: the upper lid (20) up by 0.65 of the open eye
/// (4.2 mm on james), the skin above it following, the line across the
/// eye (19) by 0.4.
/// FACS at E: the upper lid pulled up so that the white shows above the
/// iris (a 12.6 mm iris on a 6.4 mm fissure: 0.45, 2.9 mm, left the lid on
/// the iris; 0.8 showed more white, but with AU4 at E crossed the curves
/// of the skin between the lid and the brow).
const AU5: &[Bump] = &[Bump {
    curves: &[(19, 0.4), (20, 1.0), (21, 0.75), (22, 0.4)],
    centre: 7.5,
    inward: 3.5,
    outward: 3.5,
    motion: [0.0, 0.65, 0.0],
    unit: EYE,
}];

/// AU6, cheek raiser: the cheek under the eye (curves 12–17 about point 5)
/// up by 0.12 of the nose-to-lid height (6 mm on james) and forward. It
/// stops below the lower lid (18), so that it combines with a closed eye
/// (AU43) without the lids crossing. FACS at E: the cheeks lifted, the
/// skin below the eye bagged, crow's feet (its creases).
const AU6: &[Bump] = &[Bump {
    curves: &[(10, 0.2), (11, 0.4), (12, 0.7), (13, 0.9), (14, 1.0), (15, 1.0), (16, 0.8), (17, 0.4)],
    centre: 5.0,
    inward: 4.0,
    outward: 4.0,
    motion: [0.0, 0.12, 0.06],
    unit: CHEEK,
}];

/// AU7, lid tightener: the lower lid (18) up by a third of the open eye
/// (FACS at E: the lower lid raised and straightened, the eye narrowed; a
/// quarter read faintly).
const AU7: &[Bump] = &[Bump {
    curves: &[(16, 0.2), (17, 0.5), (18, 1.0), (19, 0.5)],
    centre: 7.5,
    inward: 3.5,
    outward: 3.5,
    motion: [0.0, 0.33, 0.0],
    unit: EYE,
}];

/// AU9, nose wrinkler (each side; FACS scores it on one side too, and
/// ARKit's noseSneerLeft and noseSneerRight are its sides): the nose's
/// wing and the skin beside it (curves 10–15 about point 10) up by 0.3 of
/// the lip-to-nose height (6.3 mm on james), most at the wing, the upper
/// lip with them by about half (curve 8 at 0.45: at 0.2 the lip stayed put
/// and the face read as a glare, not a sneer); both sides' bumps meet over
/// the midline. FACS at
/// E: the nose wrinkled along its sides and root (its creases), the
/// nostril wings raised, the upper lip drawn up, the infraorbital triangle
/// pushed up and the brows' inner ends pulled down, which narrows the eye:
/// here the cheek below the lower lid (curves 13–17; not the lid itself,
/// so that a closed eye over it stays shut) up by 0.1 of the nose-to-lid
/// height, and the brow's inner end down by 0.3 of the lid-to-brow
/// height (short of the midline: both sides' reaching over it pinched the
/// skin between the brows into a notch). At 0.12 of the lip-to-nose height, symmetric about the midline,
/// no one read it as anything.
const AU9: &[Bump] = &[
    Bump {
        curves: &[(8, 0.45), (9, 0.6), (10, 0.75), (11, 0.9), (12, 1.0), (13, 0.9), (14, 0.7), (15, 0.4), (16, 0.15)],
        centre: 10.0,
        inward: 3.0,
        outward: 4.0,
        motion: [0.02, 0.3, 0.03],
        unit: MOUTH,
    },
    Bump {
        curves: &[(21, 0.5), (22, 0.85), (23, 1.0), (24, 1.0), (25, 0.9), (26, 0.7), (27, 0.35), (28, 0.1)],
        centre: 10.5,
        inward: 1.5,
        outward: 3.5,
        motion: [-0.05, -0.3, 0.0],
        unit: BROW,
    },
    Bump {
        curves: &[(13, 0.3), (14, 0.6), (15, 0.9), (16, 1.0), (17, 0.5)],
        centre: 8.5,
        inward: 3.5,
        outward: 4.5,
        motion: [0.0, 0.1, 0.03],
        unit: CHEEK,
    },
];

/// AU10, upper lip raiser: the upper lip (8–10) drawn up by 0.22 of the
/// lip-to-nose height (4.6 mm on james at E; more folded the lip line
/// over a lower lip slid sideways on mediapipe-canonical) over its middle (each side's
/// bump peaks at point 10 and reaches two points past the midline, so
/// that both sum to one flat lift from point 10 to 14), less towards the
/// corners, so that the lip bends up and bares the upper teeth, the
/// nose's wing lifted a little with it (FACS at E; its creases deepen the
/// nasolabial fold). Peaking at 11, past the midline by 3.5, its one side
/// folded the lip line over a lower lip slid the other way.
const AU10: &[Bump] = &[Bump {
    curves: &[(8, 0.75), (9, 1.0), (10, 0.8), (11, 0.45), (12, 0.2), (13, 0.05)],
    centre: 10.0,
    inward: 4.0,
    outward: 5.0,
    motion: [0.0, 0.22, 0.03],
    unit: MOUTH,
}];

/// AU12, lip corner puller: the mouth's corner up, out and back, with the
/// cheek above and the chin below following. Eq. 7 does not serve: its sine
/// peaks at the midline and is zero at the corners, so it lifts the middle
/// of the mouth (a pout); here the bump is centred on the corner and falls to
/// zero at the midline, so the lip line curves up into a smile.
/// At E the corner goes 0.45 of the lip-to-nose height up (9.5 mm on
/// james), 0.35 out (7.4 mm: a broad smile widens the mouth about as much
/// as it lifts the corners; at 0.2 the smile read as a smirk, narrow and
/// curled) and 0.2 back.
const AU12: &[Bump] = &[corner(CORNER_CURVES, [0.35, 0.45, -0.2])];

/// AU14, dimpler: the corner pulled back and a little in, the lips
/// tightened there.
const AU14: &[Bump] = &[Bump {
    curves: &[(5, 0.4), (6, 0.8), (7, 1.0), (8, 1.0), (9, 0.8), (10, 0.4)],
    centre: 6.0,
    inward: 3.0,
    outward: 3.0,
    motion: [0.05, 0.02, -0.12],
    unit: MOUTH,
}];

/// AU15, lip corner depressor: the mouth's corner down, the chin below it
/// with it. Eq. 7's frown pulls the middle of the mouth region down by more
/// than the gaps between our curves (and at full intensity crosses them);
/// this moves the corners, which is what reads as sad. FACS at E: the
/// corners well down, the lower lip stretched and the chin below them
/// bulged: 0.35 of the lip-to-nose height (7.4 mm on james; 0.2 read faintly).
const AU15: &[Bump] = &[corner(
    &[
        (2, 0.2),
        (3, 0.45),
        (4, 0.7),
        (5, 0.9),
        (6, 1.0),
        (7, 1.0),
        (8, 1.0),
        (9, 0.85),
        (10, 0.55),
        (11, 0.25),
        (12, 0.05),
    ],
    [0.03, -0.35, 0.0],
)];

/// AU16, lower lip depressor: the lower lip (4–7) down in the middle,
/// parting the lips, and turned out a little.
const AU16: &[Bump] = &[lips(&[(3, 0.3), (4, 0.6), (5, 0.85), (6, 1.0), (7, 1.0)], 6.0, [0.0, -0.15, 0.03])];

/// AU17, chin raiser: the chin boss (curves 1–4) up by 0.17 of the
/// lip-to-nose height and forward, pushing the lower lip up below the lip
/// line (FACS at E: the chin boss wrinkled up, the lower lip pouted).
const AU17: &[Bump] = &[lips(&[(1, 0.3), (2, 0.7), (3, 1.0), (4, 0.8), (5, 0.5), (6, 0.15)], 7.0, [0.0, 0.17, 0.1])];

/// AU20, lip stretcher: the corners out towards the ears by 0.3 of the
/// lip-to-nose height (6.3 mm on james), a little down and back (FACS at
/// E: the mouth elongated, the lips flattened).
const AU20: &[Bump] = &[corner(CORNER_CURVES, [0.3, -0.05, -0.06])];

/// The lips' red, lower (4–6, up) and upper (9–11, down): a negative weight
/// moves the other way, so one bump narrows both lips towards the lip line,
/// which stays.
const LIP_SQUEEZE: &[(usize, f64)] = &[(4, 0.3), (5, 0.8), (6, 0.4), (9, -0.4), (10, -0.8), (11, -0.3)];

/// AU23, lip tightener: both lips narrowed towards the lip line (FACS at
/// E: the red of the lips thin, the lips tight: 0.14 of the lip-to-nose
/// height; 0.08 read faintly).
const AU23: &[Bump] = &[lips(LIP_SQUEEZE, 7.0, [0.0, 0.14, 0.0])];

/// AU24, lip pressor: the lips narrowed less and pressed back.
const AU24: &[Bump] = &[
    lips(LIP_SQUEEZE, 7.0, [0.0, 0.05, 0.0]),
    lips(&[(5, 0.5), (6, 1.0), (7, 1.0), (8, 1.0), (9, 1.0), (10, 0.5)], 7.0, [0.0, 0.0, -0.08]),
];

/// AU25, lips part: the lower lip down and the upper up, most in the middle
/// and nothing at the corners, so the mouth opens as a lens between them.
const AU25: &[Bump] = &[
    lips(&[(4, 0.3), (5, 0.6), (6, 0.85), (7, 1.0)], 6.0, [0.0, -0.25, 0.0]),
    lips(&[(8, 1.0), (9, 0.8), (10, 0.4), (11, 0.1)], 6.0, [0.0, 0.06, 0.0]),
];

/// AU26, jaw drop: the jaw turned 11.5° about its hinge and slid down and
/// forward with it, so that on james the lower lip drops about 1.5 cm and
/// the lower teeth part from the upper by about a centimetre. FACS at E:
/// the jaw lowered, the lips parted and the teeth apart. (The paper's
/// mouth opening, which AU26 was, parts the lips by under a millimetre.)
const AU26: Jaw = Jaw { turn: 0.2, slide: [0.065, 0.137], tongue: 0.0 };

/// AU27, mouth stretch: the jaw turned 29° and slid well down and forward
/// (the condyles onto their eminences), the lips stretched open, the
/// upper a little up: on james the lower teeth drop about 3 cm.
const AU27: Jaw = Jaw { turn: 0.5, slide: [0.163, 0.34], tongue: 0.0 };
const AU27_LIPS: &[Bump] = &[lips(&[(8, 1.0), (9, 0.7), (10, 0.3)], 6.0, [0.0, 0.08, 0.0])];

/// AU19, tongue show: the tongue out past the lips, over the lower lip,
/// the jaw a little open (7°) to let it through.
const AU19: Jaw = Jaw { turn: 0.1, slide: [0.033, 0.07], tongue: 1.0 };

/// AU18, lip pucker: the corners drawn towards the midline by 0.15 of the
/// mouth's width and the lips pushed forward, most in the middle (half of
/// that per side: both sides' bumps meet there).
const AU18: &[Bump] = &[
    corner(&[(4, 0.4), (5, 0.7), (6, 0.9), (7, 1.0), (8, 1.0), (9, 0.9), (10, 0.7), (11, 0.4)], [-0.36, 0.0, 0.1]),
    lips(&[(4, 0.3), (5, 0.6), (6, 0.9), (7, 1.0), (8, 1.0), (9, 0.9), (10, 0.6), (11, 0.3)], 6.0, [0.0, 0.0, 0.12]),
];

/// AU22, lip funneler: the lips turned out and pushed forward in a round
/// opening, the corners a little in: the lower lip down and the upper up
/// in the middle (half per side).
const AU22: &[Bump] = &[
    corner(&[(5, 0.5), (6, 0.8), (7, 1.0), (8, 1.0), (9, 0.8), (10, 0.5)], [-0.2, 0.0, 0.08]),
    lips(&[(4, 0.4), (5, 0.7), (6, 0.9), (7, 1.0)], 5.0, [0.0, -0.07, 0.1]),
    lips(&[(8, 1.0), (9, 0.9), (10, 0.6), (11, 0.3)], 5.0, [0.0, 0.04, 0.1]),
];

/// AU29, jaw thrust: the jaw, chin to lower lip, forward by 0.1 of the
/// mouth's width (5 mm on james), the lower lip a little less.
const AU29: &[Bump] = &[Bump {
    curves: &[(1, 1.0), (2, 1.0), (3, 1.0), (4, 0.95), (5, 0.9), (6, 0.8), (7, 0.7)],
    centre: 12.0,
    inward: 14.0,
    outward: 14.0,
    motion: [0.0, 0.0, 0.1],
    unit: MOUTH_WIDTH,
}];

/// AU34, cheek puff: the cheek beside the mouth out and forward, the lips
/// pressed a little forward with it.
const AU34: &[Bump] = &[
    Bump {
        curves: &[(4, 0.3), (5, 0.6), (6, 0.85), (7, 1.0), (8, 1.0), (9, 1.0), (10, 0.85), (11, 0.6), (12, 0.3)],
        centre: 4.0,
        inward: 4.0,
        outward: 3.0,
        motion: [0.03, 0.0, 0.1],
        unit: MOUTH_WIDTH,
    },
    lips(&[(6, 0.5), (7, 1.0), (8, 1.0), (9, 0.5)], 6.0, [0.0, 0.0, 0.02]),
];

/// The eye's band, lids and the skin about them, for a gaze's lids.
const EYE_BAND: &[(usize, f64)] = &[(16, 0.3), (17, 0.6), (18, 1.0), (19, 1.0), (20, 1.0), (21, 0.6), (22, 0.3)];

/// AU63, eyes up: the lids go up with the gaze, by 0.2 of the open eye
/// (the whole band, so that the lids keep their gap: a blink over it still
/// shuts the eye).
const GAZE_UP: &[Bump] =
    &[Bump { curves: EYE_BAND, centre: 7.5, inward: 4.0, outward: 4.0, motion: [0.0, 0.2, 0.0], unit: EYE }];

/// AU64, eyes down: the lids go down with the gaze, as AU63's go up.
const GAZE_DOWN: &[Bump] =
    &[Bump { curves: EYE_BAND, centre: 7.5, inward: 4.0, outward: 4.0, motion: [0.0, -0.2, 0.0], unit: EYE }];

/// The lip rolls of AU28 (lip suck), each lip on its own (ARKit's
/// mouthRollUpper and mouthRollLower): the lip's red rolled in over the
/// teeth, back and narrowed towards the lip line.
/// The lip line itself (curve 7 or 8) moves by 0.2 of it, so that both
/// rolled at once keep the lips apart.
pub const LIP_ROLL_UPPER: &[Bump] = &[lips(&[(8, 0.2), (9, 1.0), (10, 0.8), (11, 0.3)], 6.5, [0.0, -0.05, -0.18])];
pub const LIP_ROLL_LOWER: &[Bump] = &[lips(&[(4, 0.3), (5, 0.8), (6, 1.0), (7, 0.2)], 6.5, [0.0, 0.05, -0.18])];

/// The jaw whose lip parting ARKit's mouthClose undoes: AU26's, which
/// jawOpen is.
pub const MOUTH_CLOSE_UNDOES: Jaw = AU26;

/// ARKit's mouthShrugUpper: the upper lip pushed up and a little forward,
/// the lower lip following (as the chin raiser pushes both).
pub const LIP_SHRUG_UPPER: &[Bump] =
    &[lips(&[(6, 0.4), (7, 0.9), (8, 1.0), (9, 1.0), (10, 0.7), (11, 0.3)], 7.0, [0.0, 0.08, 0.03])];

/// AU30, jaw sideways: the jaw, chin to lower lip, towards one side by a
/// tenth of the mouth's width, the lower lip a little less. The bump reaches
/// past the face's edges, so that it changes slowly from point to point:
/// the chin's points are close together (james: 0.8 mm at the closest).
const AU30: &[Bump] = &[Bump {
    curves: &[(1, 1.0), (2, 1.0), (3, 1.0), (4, 0.95), (5, 0.9), (6, 0.8), (7, 0.7)],
    centre: 12.0,
    inward: 14.0,
    outward: 14.0,
    motion: [0.1, 0.0, 0.0],
    unit: MOUTH_WIDTH,
}];

/// AU61–64, eye movements: 30° sideways, 25° up or down.
const GAZE_SIDEWAYS: f64 = 30.0;
const GAZE_VERTICAL: f64 = 25.0;

/// AU51–58, head movements, at E (ours: FACS scores them by how far from
/// the camera's straight-on view, with no degrees): a turn of 40° (20° is
/// AU51 at C−), 25° up or down, a tilt of 25°, and 2.5 cm forward or back,
/// near what a person does at ease without turning the shoulders.
const HEAD_TURN: f64 = 40.0;
const HEAD_NOD: f64 = 25.0;
const HEAD_TILT: f64 = 25.0;
const HEAD_FORWARD: f64 = 2.5;

const fn head(yaw: f64, pitch: f64, roll: f64, forward: f64) -> Design {
    Design::Head { yaw, pitch, roll, forward }
}

/// The action units, by number.
pub const ACTION_UNITS: &[ActionUnit] = &[
    // FACS: AU1+2 wrinkle the forehead across, AU4 between the brows,
    // AU9 the nose; AU6 makes crow's feet; AU6, 9, 10 and 12 deepen the
    // nasolabial fold.
    au(1, "inner brow raiser", Sides::Each, Design::Bumps(AU1)).creasing(&[(Crease::Forehead, 0.6)]),
    au(2, "outer brow raiser", Sides::Each, Design::Bumps(AU2)).creasing(&[(Crease::Forehead, 0.5)]),
    au(4, "brow lowerer", Sides::Each, Design::Bumps(AU4)).creasing(&[(Crease::Brows, 1.0)]),
    au(5, "upper lid raiser", Sides::Each, Design::Bumps(AU5)),
    // FACS: AU6 and AU9 push the lower lid up and narrow the eye from below;
    // AU9 deepens the nasolabial furrow as much as AU12 does or more.
    au(6, "cheek raiser", Sides::Each, Design::Bumps(AU6))
        .creasing(&[(Crease::CrowsFeet, 1.0), (Crease::Nasolabial, 0.4)])
        .narrowing(0.3),
    au(7, "lid tightener", Sides::Each, Design::Bumps(AU7)),
    au(9, "nose wrinkler", Sides::Each, Design::Bumps(AU9))
        .creasing(&[(Crease::Nose, 1.0), (Crease::Nasolabial, 1.0)])
        .narrowing(0.6),
    au(10, "upper lip raiser", Sides::Each, Design::Bumps(AU10)).creasing(&[(Crease::Nasolabial, 0.6)]),
    au(12, "lip corner puller", Sides::Each, Design::Bumps(AU12)).creasing(&[(Crease::Nasolabial, 0.7)]),
    au(14, "dimpler", Sides::Each, Design::Bumps(AU14)).creasing(&[(Crease::Nasolabial, 0.2)]),
    au(15, "lip corner depressor", Sides::Each, Design::Bumps(AU15)),
    au(16, "lower lip depressor", Sides::Middle, Design::Bumps(AU16)),
    au(17, "chin raiser", Sides::Middle, Design::Bumps(AU17)),
    au(18, "lip pucker", Sides::Each, Design::Bumps(AU18)),
    au(19, "tongue show", Sides::Middle, Design::Jaw(AU19, &[])),
    au(20, "lip stretcher", Sides::Each, Design::Bumps(AU20)),
    au(22, "lip funneler", Sides::Each, Design::Bumps(AU22)),
    au(23, "lip tightener", Sides::Middle, Design::Bumps(AU23)),
    au(24, "lip pressor", Sides::Middle, Design::Bumps(AU24)),
    au(25, "lips part", Sides::Middle, Design::Bumps(AU25)),
    au(26, "jaw drop", Sides::Middle, Design::Jaw(AU26, &[])),
    au(27, "mouth stretch", Sides::Middle, Design::Jaw(AU27, AU27_LIPS)),
    au(29, "jaw thrust", Sides::Middle, Design::JawShift(AU29)),
    au(30, "jaw sideways", Sides::Towards, Design::JawShift(AU30)),
    au(34, "cheek puff", Sides::Each, Design::Bumps(AU34)),
    au(43, "eyes closed", Sides::Each, Design::EyeClose),
    // A blink is AU43 held briefly; FACS scores it apart by its timing.
    au(45, "blink", Sides::Middle, Design::Same(43)),
    // A wink is AU43 on one side.
    au(46, "wink", Sides::Each, Design::Same(43)),
    // The head as a whole, about its pivot in the neck: left and right are
    // the face's own (AU51 turns the nose towards the face's left).
    au(51, "head turn left", Sides::Middle, head(HEAD_TURN, 0.0, 0.0, 0.0)),
    au(52, "head turn right", Sides::Middle, head(-HEAD_TURN, 0.0, 0.0, 0.0)),
    au(53, "head up", Sides::Middle, head(0.0, HEAD_NOD, 0.0, 0.0)),
    au(54, "head down", Sides::Middle, head(0.0, -HEAD_NOD, 0.0, 0.0)),
    au(55, "head tilt left", Sides::Middle, head(0.0, 0.0, HEAD_TILT, 0.0)),
    au(56, "head tilt right", Sides::Middle, head(0.0, 0.0, -HEAD_TILT, 0.0)),
    au(57, "head forward", Sides::Middle, head(0.0, 0.0, 0.0, HEAD_FORWARD)),
    au(58, "head back", Sides::Middle, head(0.0, 0.0, 0.0, -HEAD_FORWARD)),
    // Each eye on its own side: `au61-right` turns the face's right eye
    // towards the face's left.
    au(61, "eyes turn left", Sides::Each, Design::Gaze { yaw: GAZE_SIDEWAYS, pitch: 0.0, lids: &[] }),
    au(62, "eyes turn right", Sides::Each, Design::Gaze { yaw: -GAZE_SIDEWAYS, pitch: 0.0, lids: &[] }),
    au(63, "eyes up", Sides::Each, Design::Gaze { yaw: 0.0, pitch: GAZE_VERTICAL, lids: GAZE_UP }),
    au(64, "eyes down", Sides::Each, Design::Gaze { yaw: 0.0, pitch: -GAZE_VERTICAL, lids: GAZE_DOWN }),
];

const fn au(number: u8, name: &'static str, sides: Sides, design: Design) -> ActionUnit {
    ActionUnit { number, name, sides, design, creases: &[], lower_lid: 0.0 }
}

impl ActionUnit {
    /// This unit, showing `creases` (see [`ActionUnit::creases`]).
    const fn creasing(self, creases: &'static [(Crease, f64)]) -> ActionUnit {
        ActionUnit { creases, ..self }
    }

    /// This unit, raising the lower lid over the eye by `lower_lid`.
    const fn narrowing(self, lower_lid: f64) -> ActionUnit {
        ActionUnit { lower_lid, ..self }
    }
}

/// The FACS intensity letters and the intensity each stands for: A trace
/// 0.2, B slight 0.4, C marked 0.6, D severe 0.8, E maximum 1.0 (ours: the
/// five letters evenly over (0, 1], as the 1–5 scale that tools such as
/// OpenFace report, divided by 5).
pub const FACS_LETTERS: [(char, f64); 5] = [('A', 0.2), ('B', 0.4), ('C', 0.6), ('D', 0.8), ('E', 1.0)];

/// The FACS letter nearest an intensity (none for 0): A below 0.3, B below
/// 0.5, C below 0.7, D below 0.9, else E.
pub fn facs_letter(intensity: f64) -> Option<char> {
    if intensity <= 0.0 || intensity.is_nan() {
        return None;
    }
    let band = ((intensity - 0.1) / 0.2).floor().clamp(0.0, 4.0) as usize;
    Some(FACS_LETTERS[band].0)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn letters_map_onto_intensities_and_back() {
        for (letter, t) in FACS_LETTERS {
            assert_eq!(facs_letter(t), Some(letter));
        }
        assert_eq!(facs_letter(0.0), None);
        assert_eq!(facs_letter(0.05), Some('A'));
        assert_eq!(facs_letter(0.29), Some('A'));
        assert_eq!(facs_letter(0.31), Some('B'));
        assert_eq!(facs_letter(0.95), Some('E'));
    }
}
