//! What an expression moves beside the curves (ours, issue 31): the eyes
//! turning in their sockets, the jaw turning about its hinge (carrying the
//! lower teeth and the tongue), the tongue put out, and how far the lids
//! are shut. A few numbers, linear in the controls' weights as the curves'
//! displacement is: a state's pose is `Σ_c w_c P_c`.

use glam::DVec3;

/// A family of creases an expression shows (ours, issue 31): shading in
/// the (U, V) domain, blended by the controls' weights. FACS describes
/// each as part of its units' appearance changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crease {
    /// The forehead's horizontal lines (AU1, AU2).
    Forehead,
    /// The vertical lines between the brows (AU4).
    Brows,
    /// The nose's wrinkles (AU9).
    Nose,
    /// The nasolabial fold, deepening (AU6, AU9, AU10, AU12): one per side.
    Nasolabial,
    /// Crow's feet at the eye's outer corner (AU6): one per side.
    CrowsFeet,
}

/// The crease weights a pose carries: the forehead, the brows, the nose,
/// the nasolabial folds (the face's right, then left), the crow's feet
/// (right, left).
pub const CREASES: usize = 7;

impl Crease {
    /// Whether each side of the face has its own.
    pub fn sided(self) -> bool {
        matches!(self, Crease::Nasolabial | Crease::CrowsFeet)
    }

    /// Where it sits in [`Pose::creases`]: its right side's, for a sided one.
    pub fn index(self) -> usize {
        match self {
            Crease::Forehead => 0,
            Crease::Brows => 1,
            Crease::Nose => 2,
            Crease::Nasolabial => 3,
            Crease::CrowsFeet => 5,
        }
    }
}

/// A pose; [`Pose::default`] is the neutral face's (everything at rest).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Each eye's turn from its rest gaze, the face's right eye first, in
    /// radians: `[towards the face's left (+x), up (+y)]`.
    pub gaze: [[f64; 2]; 2],
    /// The jaw's turn about its hinge (the x axis through the model's
    /// `jaw_hinge`), radians, opening positive: the chin goes down and back.
    pub jaw_turn: f64,
    /// How far the lower incisal edge's midpoint moves (cm): the jaw's
    /// turn, its slide and its shift, as the curves' displacement moves the
    /// chin. The lower teeth go with it, turned by `jaw_turn`.
    pub jaw_move: DVec3,
    /// How far the tongue is put out: 0 in the mouth, 1 out past the lips.
    pub tongue_out: f64,
    /// How far each eye's lids are shut (the face's right first): 0 open,
    /// 1 shut. The lids' curves close the eye; a renderer closes the last
    /// sliver of the opening by this.
    pub lids_shut: [f64; 2],
    /// How far each lower lid rises over the eye past its curve (the
    /// face's right first), 0 none to 1 shut from below: the cheek raiser
    /// and the nose wrinkler push it up (AU6, AU9). The curves cannot: a
    /// closed upper lid must come down onto the lower lid's curve.
    pub lower_lids: [f64; 2],
    /// How much further apart the lips are on the midline than at rest
    /// (cm): curve 8's rise there less curve 7's. A renderer lets light
    /// into the mouth by it (a slit shows dark, parted lips the teeth).
    pub lips_apart: f64,
    /// How deep each family of creases shows (see [`CREASES`]), 0 none,
    /// 1 full (a sum past 1 is drawn as 1).
    pub creases: [f64; CREASES],
}

impl Pose {
    /// `self += w · other`.
    pub fn add_scaled(&mut self, w: f64, other: &Pose) {
        for (a, b) in self.gaze.iter_mut().flatten().zip(other.gaze.iter().flatten()) {
            *a += w * b;
        }
        self.jaw_turn += w * other.jaw_turn;
        self.jaw_move += w * other.jaw_move;
        self.tongue_out += w * other.tongue_out;
        for (a, b) in self.lids_shut.iter_mut().zip(other.lids_shut) {
            *a += w * b;
        }
        self.lips_apart += w * other.lips_apart;
        for (a, b) in self.lower_lids.iter_mut().zip(other.lower_lids) {
            *a += w * b;
        }
        for (a, b) in self.creases.iter_mut().zip(other.creases) {
            *a += w * b;
        }
    }

    /// Whether it differs from the neutral pose.
    pub fn is_moved(&self) -> bool {
        *self != Pose::default()
    }
}
