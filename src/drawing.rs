//! A face as the renderer is handed it: the one place that knows both the
//! face (the solver's grid tables, a model's anatomy, an expression's pose)
//! and the renderer, since neither may import the other. The web layer and
//! the CLI draw through it.

use glam::{DVec3, Vec3};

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
    anatomy_looking(model, pose, u_knots, None)
}

/// [`anatomy`], with the eyes' rest gaze turned towards `look`, a point in
/// the viewer's frame (the model's, before the head's pose carries it),
/// where there is one ([`Eye::towards`](crate::face::Eye::towards)); the
/// pose's gaze turns them from there.
pub fn anatomy_looking(model: &FaceModel, pose: &Pose, u_knots: &[f64; 4], look: Option<DVec3>) -> render::Anatomy {
    let a = model.anatomy();
    let (head, head_inverse) = (pose.head_transform(a), pose.head_transform_inverse(a));
    let look = look.map(|t| head_inverse.transform_point3(t));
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
            gaze: vec3(pose.gaze_of(k, look.map_or(e.gaze, |t| e.towards(t)))).normalize(),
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
        jaw: pose.jaw_transform(a.mouth.lower_teeth.edge).as_mat4(),
        jaw_inverse: pose.jaw_transform_inverse(a.mouth.lower_teeth.edge).as_mat4(),
        tongue_out: pose.tongue_out.clamp(0.0, 1.0) as f32,
        mouth_light: mouth_light(model, pose) as f32,
        creases: creases(model, pose, u_knots),
        tongue_floor: curve_u(3, u_knots) as f32,
        head: head.as_mat4(),
        head_inverse: head_inverse.as_mat4(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Expression;
    use crate::face;
    use crate::pde::DEFAULT_U_KNOTS;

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

    /// Looking at a point: both eyes converge on a near point straight
    /// ahead, follow one to the side and above, stop at the limit for one
    /// far aside, and the expression's gaze turns them from there.
    #[test]
    fn the_eyes_look_at_a_point_within_their_range() {
        let james = face::builtin("james").unwrap();
        let rest = Pose::default();
        let look = |target: DVec3, pose: &Pose| {
            anatomy_looking(&james, pose, &DEFAULT_U_KNOTS, Some(target)).eyes.map(|e| e.gaze.as_dvec3())
        };
        let eyes = &james.anatomy().eyes;
        let mid = 0.5 * (eyes[0].centre + eyes[1].centre);
        // 30 cm ahead: each eye points at it (its right eye inwards, +x).
        let near = mid + DVec3::new(0.0, 0.0, 30.0);
        for (k, g) in look(near, &rest).into_iter().enumerate() {
            let want = (near - eyes[k].centre).normalize();
            assert!(g.angle_between(want) < 1e-6, "eye {k}: {g} against {want}");
        }
        assert!(look(near, &rest)[0].x > 0.0 && look(near, &rest)[1].x < 0.0, "they converge");
        // Up and to the face's left, within range: followed exactly.
        let aside = mid + DVec3::new(8.0, 5.0, 40.0);
        for (k, g) in look(aside, &rest).into_iter().enumerate() {
            assert!(g.angle_between((aside - eyes[k].centre).normalize()) < 1e-6, "eye {k}");
        }
        // Far aside and below: held at the limit.
        let g = look(mid + DVec3::new(-100.0, -100.0, 1.0), &rest)[0];
        assert!((g.x.atan2(g.z) + face::MAX_LOOK[0]).abs() < 1e-6, "{g}");
        assert!((g.y.asin() + face::MAX_LOOK[1]).abs() < 1e-6, "{g}");
        // The point at an eye's centre leaves its rest gaze.
        assert!(look(eyes[0].centre, &rest)[0].angle_between(eyes[0].gaze) < 1e-6);
        // With no point, the rest gaze; an expression's gaze adds to a point's.
        let ahead = anatomy(&james, &rest, &DEFAULT_U_KNOTS).eyes.map(|e| e.gaze.as_dvec3());
        assert!(ahead[0].angle_between(eyes[0].gaze) < 1e-6);
        let left = Expression::parse("eyeLookOutLeft").unwrap().pose(&james);
        let far = mid + DVec3::new(0.0, 0.0, 1e4);
        let (still, turned) = (look(far, &rest)[1], look(far, &left)[1]);
        let turn = turned.x.atan2(turned.z) - still.x.atan2(still.z);
        assert!((turn - left.gaze[1][0]).abs() < 1e-6 && turn.abs() > 0.1, "turned by {turn}");
    }

    /// The point looked at is the viewer's: a turned head's eyes, carried
    /// by its transform, still point at it; the anatomy carries the pose's
    /// head transform.
    #[test]
    fn a_turned_heads_eyes_look_at_the_viewers_point() {
        let james = face::builtin("james").unwrap();
        let pose = Expression::parse("au51:0.4, au54:0.3, au55:0.2").unwrap().pose(&james);
        let head = pose.head_transform(james.anatomy());
        let eyes = &james.anatomy().eyes;
        let target = DVec3::new(3.0, 2.0, 45.0);
        let a = anatomy_looking(&james, &pose, &DEFAULT_U_KNOTS, Some(target));
        assert!(a.head.abs_diff_eq(head.as_mat4(), 1e-6) && head != glam::DMat4::IDENTITY);
        for (k, e) in a.eyes.iter().enumerate() {
            let (centre, gaze) = (head.transform_point3(eyes[k].centre), head.transform_vector3(e.gaze.as_dvec3()));
            let want = (target - centre).normalize();
            assert!(gaze.angle_between(want) < 1e-5, "eye {k}: {gaze} against {want}");
        }
    }
}
