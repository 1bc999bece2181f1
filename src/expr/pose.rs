//! What an expression moves beside the curves (ours, issue 31): the eyes
//! turning in their sockets, the jaw turning about its hinge (carrying the
//! lower teeth and the tongue), the tongue put out, how far the lids are
//! shut, and the head's own turn about its pivot in the neck (issue 32).
//! A few numbers, linear in the controls' weights as the curves'
//! displacement is: a state's pose is `Σ_c w_c P_c`.

use glam::{DMat4, DVec3};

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
    /// The head's turn, radians, `[yaw, pitch, roll]`: yaw turns the nose
    /// towards the face's left (+x), pitch lifts it (+y), roll tips the
    /// crown towards the face's left. See [`Pose::head_transform`].
    pub head: [f64; 3],
    /// How far the head moves forward (+z, towards the viewer), cm.
    pub head_forward: f64,
}

/// Where the head turns, from the jaw's hinge (ours: FACS and the paper
/// place no pivot), in heights from the eyes' centres down to the lower
/// teeth's edge: the top of the neck, below the hinge by 0.4 of it and
/// behind it by 0.15 (james: 2.9 cm down, 1.1 cm back, level with the
/// base of the nose), near the joints of the skull with the spine, about
/// which a head nods and turns.
const PIVOT_BELOW: f64 = 0.4;
const PIVOT_BEHIND: f64 = 0.15;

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
        for (a, b) in self.head.iter_mut().zip(other.head) {
            *a += w * b;
        }
        self.head_forward += w * other.head_forward;
    }

    /// The point the head turns about (see [`PIVOT_BELOW`]): on the
    /// midline, below and behind the jaw's hinge by fractions of the
    /// height `h` from the eyes' centres down to the lower incisal edge.
    pub fn head_pivot(anatomy: &crate::face::Anatomy) -> DVec3 {
        let hinge = anatomy.mouth.jaw_hinge;
        let eyes = 0.5 * (anatomy.eyes[0].centre.y + anatomy.eyes[1].centre.y);
        let h = eyes - anatomy.mouth.lower_teeth.edge.y;
        DVec3::new(0.0, hinge.y - PIVOT_BELOW * h, hinge.z - PIVOT_BEHIND * h)
    }

    /// The head's rigid transform, which carries the whole face (skin,
    /// eyes, teeth) from the model's frame to the viewer's: a turn about
    /// the pivot `c` ([`Pose::head_pivot`]), then the forward move `f`:
    /// `p ↦ c + f ẑ + R_y(ψ) R_x(−θ) R_z(−φ) (p − c)` for yaw ψ, pitch θ,
    /// roll φ (the order of a yaw-pitch-roll head pose: the roll about the
    /// face's own axis, the yaw last, about the vertical).
    pub fn head_transform(&self, anatomy: &crate::face::Anatomy) -> DMat4 {
        let c = Pose::head_pivot(anatomy);
        let [yaw, pitch, roll] = self.head;
        DMat4::from_translation(c + DVec3::Z * self.head_forward)
            * DMat4::from_rotation_y(yaw)
            * DMat4::from_rotation_x(-pitch)
            * DMat4::from_rotation_z(-roll)
            * DMat4::from_translation(-c)
    }

    /// [`Pose::head_transform`]'s inverse (a rigid transform's, so no
    /// general inverse): `p ↦ c + R_z(φ) R_x(θ) R_y(−ψ) (p − c − f ẑ)`.
    pub fn head_transform_inverse(&self, anatomy: &crate::face::Anatomy) -> DMat4 {
        let c = Pose::head_pivot(anatomy);
        let [yaw, pitch, roll] = self.head;
        DMat4::from_translation(c)
            * DMat4::from_rotation_z(roll)
            * DMat4::from_rotation_x(pitch)
            * DMat4::from_rotation_y(-yaw)
            * DMat4::from_translation(-c - DVec3::Z * self.head_forward)
    }

    /// Whether it differs from the neutral pose.
    pub fn is_moved(&self) -> bool {
        *self != Pose::default()
    }

    /// Where eye `eye` (0 the face's right) looks, from its `rest` gaze:
    /// the rest's own yaw (about +y, towards +x) and pitch (up) plus the
    /// pose's turn, `(sin ψ cos θ, sin θ, cos ψ cos θ)`.
    pub fn gaze_of(&self, eye: usize, rest: DVec3) -> DVec3 {
        let [yaw, pitch] = self.gaze[eye];
        let (yaw, pitch) = (rest.x.atan2(rest.z) + yaw, rest.y.clamp(-1.0, 1.0).asin() + pitch);
        DVec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos())
    }

    /// The pose of `anatomy`'s parts (for export: `face::Export`).
    pub fn parts(&self, anatomy: &crate::face::Anatomy) -> crate::face::PartPose {
        crate::face::PartPose {
            gazes: [0, 1].map(|k| self.gaze_of(k, anatomy.eyes[k].gaze)),
            jaw: self.jaw_transform(anatomy.mouth.lower_teeth.edge),
            tongue_out: self.tongue_out,
            shut: self.lids_shut,
            raise: self.lower_lids.map(|r| r.clamp(0.0, 0.9)),
        }
    }

    /// The jaw's rigid transform, which carries the lower teeth and the
    /// tongue: a turn by `jaw_turn` about the x axis through the lower
    /// incisal edge's midpoint `edge`, which then moves by `jaw_move`:
    /// `p ↦ edge + jaw_move + R(θ) (p − edge)` (the jaw's own turn about its
    /// hinge and its slide, expressed at the edge).
    pub fn jaw_transform(&self, edge: DVec3) -> DMat4 {
        DMat4::from_translation(edge + self.jaw_move)
            * DMat4::from_rotation_x(self.jaw_turn)
            * DMat4::from_translation(-edge)
    }

    /// [`Pose::jaw_transform`]'s inverse (a rigid transform's, so no
    /// general inverse): `p ↦ edge + R(−θ) (p − edge − jaw_move)`.
    pub fn jaw_transform_inverse(&self, edge: DVec3) -> DMat4 {
        DMat4::from_translation(edge)
            * DMat4::from_rotation_x(-self.jaw_turn)
            * DMat4::from_translation(-edge - self.jaw_move)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn a_turned_gaze_by_hand() {
        let turned = |gaze: [f64; 2]| Pose { gaze: [gaze, [0.0; 2]], ..Pose::default() };
        let g = turned([30f64.to_radians(), 0.0]).gaze_of(0, DVec3::Z);
        assert!((g - DVec3::new(0.5, 0.0, 3f64.sqrt() / 2.0)).length() < 1e-12, "towards the face's left: {g}");
        let g = turned([0.0, -25f64.to_radians()]).gaze_of(0, DVec3::Z);
        assert!(g.y < 0.0 && (g.length() - 1.0).abs() < 1e-12);
        let rest = DVec3::new(0.1, 0.2, 1.0).normalize();
        assert!((Pose::default().gaze_of(1, rest) - rest).length() < 1e-12);
    }

    #[test]
    fn the_jaw_turns_about_the_edge_and_moves_it() {
        let pose = Pose { jaw_turn: 0.3, jaw_move: DVec3::new(0.1, -1.0, -0.5), ..Pose::default() };
        let edge = DVec3::new(0.0, -7.0, 6.0);
        let m = pose.jaw_transform(edge);
        assert!((m.transform_point3(edge) - (edge + pose.jaw_move)).length() < 1e-12);
        // A point 1 cm in front of the edge goes down by sin 0.3 as it turns.
        let ahead = m.transform_point3(edge + DVec3::Z) - m.transform_point3(edge);
        assert!((ahead - DVec3::new(0.0, -(0.3f64).sin(), 0.3f64.cos())).length() < 1e-12);
        let back = pose.jaw_transform_inverse(edge) * m;
        assert!(back.abs_diff_eq(DMat4::IDENTITY, 1e-12), "{back}");
    }

    /// The head's turn by hand: a point 1 cm in front of the pivot goes
    /// to (sin ψ, 0, cos ψ) for a yaw, up by sin θ for a pitch, and a point
    /// above it towards +x for a roll; the pivot moves only forward.
    #[test]
    fn the_head_turns_about_its_pivot_by_hand() {
        let james = crate::face::builtin("james").unwrap();
        let a = james.anatomy();
        let c = Pose::head_pivot(a);
        assert!(c.y < a.mouth.jaw_hinge.y && c.z < a.mouth.jaw_hinge.z && c.x == 0.0, "{c}");
        let head =
            |head: [f64; 3], forward: f64| Pose { head, head_forward: forward, ..Pose::default() }.head_transform(a);
        let at = |m: DMat4, d: DVec3| m.transform_point3(c + d) - c;
        let (yaw, pitch, roll) = (0.4f64, 0.3f64, 0.2f64);
        assert!((at(head([yaw, 0.0, 0.0], 0.0), DVec3::Z) - DVec3::new(yaw.sin(), 0.0, yaw.cos())).length() < 1e-12);
        assert!(
            (at(head([0.0, pitch, 0.0], 0.0), DVec3::Z) - DVec3::new(0.0, pitch.sin(), pitch.cos())).length() < 1e-12
        );
        assert!((at(head([0.0, 0.0, roll], 0.0), DVec3::Y) - DVec3::new(roll.sin(), roll.cos(), 0.0)).length() < 1e-12);
        assert!((at(head([yaw, pitch, roll], 2.0), DVec3::ZERO) - DVec3::new(0.0, 0.0, 2.0)).length() < 1e-12);
        // Rigid: lengths and handedness kept.
        let m = head([yaw, pitch, roll], 2.0);
        assert!((m.determinant() - 1.0).abs() < 1e-12);
        assert!((m.transform_vector3(DVec3::new(1.0, 2.0, 3.0)).length() - 14f64.sqrt()).abs() < 1e-12);
        let back =
            Pose { head: [yaw, pitch, roll], head_forward: 2.0, ..Pose::default() }.head_transform_inverse(a) * m;
        assert!(back.abs_diff_eq(DMat4::IDENTITY, 1e-12), "{back}");
        assert_eq!(Pose::default().head_transform(a), DMat4::IDENTITY);
    }
}
