//! A face as the renderer is handed it: the one place that knows both the
//! face (the solver's grid tables, a model's anatomy, an expression's pose)
//! and the renderer, since neither may import the other. The web layer and
//! the CLI draw through it.

use glam::{DVec3, Mat4, Vec3};

use crate::expr::Pose;
use crate::face::{curve_u, FaceModel, Opening};
use crate::pde::GridTables;
use crate::render::{self, surface::SurfaceGrid};

impl<'a> From<&'a GridTables> for SurfaceGrid<'a> {
    fn from(t: &'a GridTables) -> Self {
        SurfaceGrid {
            patches: t.patches,
            nu: t.nu,
            nv: t.nv,
            modes: t.modes,
            conditions: t.conditions,
            samples: t.samples,
            u: &t.u,
            v: &t.v,
            stencil_samples: &t.stencil_samples,
            stencil_weights: &t.stencil_weights,
            vanishing: crate::pde::VANISHING_TANGENT,
        }
    }
}

fn vec3(p: DVec3) -> Vec3 {
    p.as_vec3()
}

/// `gaze` turned by `[yaw, pitch]` radians: its own yaw (about +y, towards
/// +x) and pitch (up) plus the turn's.
pub fn turned_gaze(gaze: DVec3, [yaw, pitch]: [f64; 2]) -> DVec3 {
    let (yaw, pitch) = (gaze.x.atan2(gaze.z) + yaw, gaze.y.clamp(-1.0, 1.0).asin() + pitch);
    DVec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos())
}

/// The jaw's rigid transform of `pose`: a turn by `jaw_turn` about the x
/// axis through the lower incisal edge's midpoint `edge`, which then moves
/// by `jaw_move`: `p ↦ edge + jaw_move + R(θ) (p − edge)` (the jaw's own
/// turn about its hinge and its slide, expressed at the edge).
pub fn jaw_transform(edge: DVec3, pose: &Pose) -> Mat4 {
    let edge = vec3(edge);
    Mat4::from_translation(edge + vec3(pose.jaw_move))
        * Mat4::from_rotation_x(pose.jaw_turn as f32)
        * Mat4::from_translation(-edge)
}

/// How much light gets into the mouth (ours): with g the lips' gap on the
/// midline (the neutral's between curves 7 and 8, plus the pose's
/// `lips_apart`) and W the mouth's width, `smoothstep(0.01 W, 0.07 W, g)`:
/// on james dark below half a millimetre's gap, full light from 3.4 mm.
pub fn mouth_light(model: &FaceModel, pose: &Pose) -> f64 {
    let m = crate::face::MIDLINE_POINT;
    let gap = model.point(8, m).y - model.point(7, m).y + pose.lips_apart;
    let w = model.anatomy().mouth.width();
    let x = ((gap - 0.01 * w) / (0.06 * w)).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Where `model`'s creases lie, by its layout (conventions §2), and how
/// deep `pose` shows them (ours): the forehead's lines between curve 26
/// (the brow's top) and the hair, points 5 to 19; between the brows,
/// curves 21 to 25, 2.2 mm each side of the midline; the nose's bridge,
/// curves 15 to 18, points 11 to 13; the nasolabial fold from beside the
/// nose's wing (curve 11.3, point 8.7) by curve 9, point 6 to below the
/// mouth's corner (curve 5, point 5); the crow's feet from the eye's outer
/// corner (curve 19, point 4.6). The scale is the face's height per U (its
/// midline, curve 1 to 28) and curve 19's length per V.
pub fn creases(model: &FaceModel, pose: &Pose, u_knots: &[f64; 4]) -> render::Creases {
    let u = |j: f64| {
        let (lo, hi) = (curve_u(j.floor() as usize, u_knots), curve_u(j.ceil() as usize, u_knots));
        (lo + (hi - lo) * j.fract()) as f32
    };
    let v = |i: f64| ((2.0 * i - 1.0) / crate::face::SAMPLES as f64) as f32;
    let m = crate::face::MIDLINE_POINT;
    let height = model.point(crate::face::CURVES, m).y - model.point(1, m).y;
    let along: f64 = (1..crate::face::POINTS).map(|i| model.point(19, i).distance(model.point(19, i + 1))).sum();
    let per_v = along / f64::from(v(crate::face::POINTS as f64) - v(1.0));
    render::Creases {
        weights: pose.creases.map(|w| w.clamp(0.0, 1.0) as f32),
        forehead: [u(26.3), u(27.8), v(5.0), v(19.0)],
        brows: [u(21.0), u(25.0), (0.22 / per_v) as f32],
        nose: [u(15.0), u(18.0), v(11.0), v(13.0)],
        fold: [[u(11.3), v(8.7)], [u(9.0), v(6.0)], [u(5.0), v(5.0)]],
        corner: [u(19.0), v(4.6)],
        scale: [height as f32, per_v as f32],
    }
}

/// `model`'s anatomy in `pose`, with the openings where the solver's knots
/// `u_knots` put the curves, as the renderer takes it.
pub fn anatomy(model: &FaceModel, pose: &Pose, u_knots: &[f64; 4]) -> render::Anatomy {
    let a = model.anatomy();
    let opening = |o: Opening, shut: f64, raise: f64| render::Opening {
        u: o.u.map(|x| x as f32),
        v: o.v.map(|x| x as f32),
        lens: o.lens.map(|x| x as f32),
        shut: shut as f32,
        raise: raise.clamp(0.0, 1.0) as f32,
    };
    let eye = |k: usize| {
        let e = &a.eyes[k];
        render::Eyeball {
            opening: opening(Opening::eye(k == 1, u_knots), pose.lids_shut[k], pose.lower_lids[k]),
            centre: vec3(e.centre),
            radius: e.radius as f32,
            gaze: vec3(turned_gaze(e.gaze, pose.gaze[k])).normalize(),
            iris_radius: e.iris_radius as f32,
            iris_colour: e.iris_colour.map(|c| c as f32),
        }
    };
    let teeth = |t: &crate::face::Arch| render::Teeth {
        edge: vec3(t.edge),
        half_width: t.half_width as f32,
        depth: t.depth as f32,
        height: t.height as f32,
    };
    render::Anatomy {
        eyes: [eye(0), eye(1)],
        mouth: opening(Opening::mouth(u_knots), 0.0, 0.0),
        upper_teeth: teeth(&a.mouth.upper_teeth),
        lower_teeth: teeth(&a.mouth.lower_teeth),
        jaw: jaw_transform(a.mouth.lower_teeth.edge, pose),
        tongue_out: pose.tongue_out.clamp(0.0, 1.0) as f32,
        mouth_light: mouth_light(model, pose) as f32,
        creases: creases(model, pose, u_knots),
        tongue_floor: curve_u(3, u_knots) as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Expression;
    use crate::face;
    use crate::pde::DEFAULT_U_KNOTS;

    #[test]
    fn a_turned_gaze_by_hand() {
        let g = turned_gaze(DVec3::Z, [30f64.to_radians(), 0.0]);
        assert!((g - DVec3::new(0.5, 0.0, 3f64.sqrt() / 2.0)).length() < 1e-12, "towards the face's left: {g}");
        let g = turned_gaze(DVec3::Z, [0.0, -25f64.to_radians()]);
        assert!(g.y < 0.0 && (g.length() - 1.0).abs() < 1e-12);
        assert!(
            (turned_gaze(DVec3::new(0.1, 0.2, 1.0).normalize(), [0.0, 0.0]) - DVec3::new(0.1, 0.2, 1.0).normalize())
                .length()
                < 1e-12
        );
    }

    /// The lower teeth go where the curves' displacement takes the chin's
    /// front: the jaw's transform of the lower incisal edge is the edge
    /// plus the pose's `jaw_move`, and it turns as the pose says.
    #[test]
    fn the_jaw_carries_the_lower_teeth_as_the_pose_says() {
        let james = face::builtin("james").unwrap();
        for text in ["", "au26", "au27:0.5, au26", "au30-left", "jawForward, jawOpen:0.3", "tongueOut"] {
            let state = Expression::parse(text).unwrap();
            let pose = state.pose(&james);
            let a = anatomy(&james, &pose, &DEFAULT_U_KNOTS);
            a.validate().unwrap();
            let edge = james.anatomy().mouth.lower_teeth.edge;
            let moved = a.jaw.transform_point3(edge.as_vec3());
            assert!((moved - (edge + pose.jaw_move).as_vec3()).length() < 1e-5, "{text}");
            let down = a.jaw.transform_vector3(Vec3::Z);
            assert!((down.y + (pose.jaw_turn as f32).sin()).abs() < 1e-6, "{text}: the front turns down by the turn");
        }
        // AU26 at E parts the teeth by most of a centimetre on james, and
        // the lower lip drops further (so the lower teeth's edge shows above it).
        let pose = Expression::parse("au26").unwrap().pose(&james);
        assert!(pose.jaw_move.y < -0.8 && pose.jaw_move.y > -1.6, "{:?}", pose.jaw_move);
        let lip = Expression::parse("au26").unwrap().displacement(&james)[6][11];
        assert!(lip.y < pose.jaw_move.y, "the lower lip drops {} with the teeth {}", lip.y, pose.jaw_move.y);
    }
}
