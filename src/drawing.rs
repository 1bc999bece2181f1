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

/// `model`'s anatomy in `pose`, with the openings where the solver's knots
/// `u_knots` put the curves, as the renderer takes it.
pub fn anatomy(model: &FaceModel, pose: &Pose, u_knots: &[f64; 4]) -> render::Anatomy {
    let a = model.anatomy();
    let opening = |o: Opening, shut: f64| render::Opening {
        u: o.u.map(|x| x as f32),
        v: o.v.map(|x| x as f32),
        lens: o.lens.map(|x| x as f32),
        shut: shut as f32,
    };
    let eye = |k: usize| {
        let e = &a.eyes[k];
        render::Eyeball {
            opening: opening(Opening::eye(k == 1, u_knots), pose.lids_shut[k]),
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
        mouth: opening(Opening::mouth(u_knots), 0.0),
        upper_teeth: teeth(&a.mouth.upper_teeth),
        lower_teeth: teeth(&a.mouth.lower_teeth),
        jaw: jaw_transform(a.mouth.lower_teeth.edge, pose),
        tongue_out: pose.tongue_out.clamp(0.0, 1.0) as f32,
        mouth_light: mouth_light(model, pose) as f32,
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
