//! An orbit camera: it circles a target at a distance, always upright.
//!
//! Frame: the model's (conventions §1): +y up, +z towards the viewer of a
//! face that looks ahead. Yaw 0, pitch 0 looks at the face from the front;
//! positive yaw swings the camera towards +x (the face's left, the viewer's
//! right), positive pitch raises it. Projection: right-handed, depth 0..1
//! (wgpu's clip space on every backend).

use glam::{Mat4, Vec3};

/// Vertical field of view by default, in degrees: a portrait lens.
pub const DEFAULT_FOV_DEG: f32 = 25.0;
/// The pitch is kept within this many degrees of level, so the camera never
/// flips over the poles.
pub const MAX_PITCH_DEG: f32 = 80.0;
/// Zoom limits, as multiples of the framing distance.
pub const ZOOM_RANGE: (f32, f32) = (0.35, 4.0);

/// A bounding sphere, enough to frame a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub centre: Vec3,
    pub radius: f32,
}

impl Bounds {
    /// The sphere around the box of the points; `None` for no points or a
    /// non-finite one.
    pub fn of(points: &[[f32; 3]]) -> Option<Bounds> {
        let first = Vec3::from(*points.first()?);
        let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| {
            let p = Vec3::from(*p);
            (lo.min(p), hi.max(p))
        });
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        (centre.is_finite() && radius.is_finite()).then_some(Bounds { centre, radius: radius.max(1e-6) })
    }
}

/// Where the camera is and what it sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point it circles and looks at.
    pub target: Vec3,
    /// Radians about +y, in [−π, π); 0 = in front.
    pub yaw: f32,
    /// Radians above level, within ±[`MAX_PITCH_DEG`].
    pub pitch: f32,
    /// From the target to the eye.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// The distance at which the framed bounds just fill the view; zoom is
    /// limited relative to it.
    pub framing: f32,
    radius: f32,
}

impl Camera {
    /// A front view of the sphere `bounds`, close enough that the sphere
    /// overfills the view's height a little (its top lands at 1.06 of the
    /// half-height): a face fills its box, not its bounding sphere, so
    /// this frames the face itself with a small margin.
    pub fn framing(bounds: Bounds) -> Camera {
        let fov_y = DEFAULT_FOV_DEG.to_radians();
        let framing = bounds.radius / (fov_y * 0.5).sin() * 0.92;
        Camera { target: bounds.centre, yaw: 0.0, pitch: 0.0, distance: framing, fov_y, framing, radius: bounds.radius }
    }

    /// Turns by `yaw` and `pitch` radians (a drag), keeping the pitch in
    /// range and the yaw in [−π, π) (so that a turn to the right reads as
    /// a negative angle, not as nearly a full turn).
    pub fn orbit(&mut self, yaw: f32, pitch: f32) {
        use std::f32::consts::{PI, TAU};
        let max = MAX_PITCH_DEG.to_radians();
        self.yaw = (self.yaw + yaw + PI).rem_euclid(TAU) - PI;
        self.pitch = (self.pitch + pitch).clamp(-max, max);
    }

    /// Moves closer (`factor` < 1) or further, within [`ZOOM_RANGE`] of the
    /// framing distance. Non-finite or non-positive factors are ignored.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            let (near, far) = ZOOM_RANGE;
            self.distance = (self.distance * factor).clamp(self.framing * near, self.framing * far);
        }
    }

    /// Sets the orbit angles in degrees, as the CLI and the element's
    /// attributes give them.
    pub fn set_angles_deg(&mut self, yaw: f32, pitch: f32) {
        self.yaw = 0.0;
        self.pitch = 0.0;
        self.orbit(yaw.to_radians(), pitch.to_radians());
    }

    /// The eye's position: `target + distance (cos p sin y, sin p, cos p cos y)`.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// The vertical field of view for a view `aspect` = width / height: a
    /// wide canvas keeps `fov_y`; a tall one keeps the horizontal field
    /// `fov_y` gives a square, so the face never spills off the sides.
    fn fov(&self, aspect: f32) -> f32 {
        if aspect >= 1.0 {
            self.fov_y
        } else {
            2.0 * ((self.fov_y * 0.5).tan() / aspect).atan()
        }
    }

    /// What a face at the target looks at when it follows the view's
    /// `(x, y)` (−1 to 1 from the left and the bottom edge, 0 the centre;
    /// ours, issue 31, the element's `look-at="pointer"`): the point that
    /// `(x, y)` covers on the plane through the target facing the eye,
    /// brought halfway to the eye. With `d` the distance and φ the vertical
    /// field, `h = d tan(φ / 2)`, it is `(target + eye) / 2 + x h aspect
    /// right + y h up`, so that the face turns by `atan(2 tan(φ / 2))`
    /// (24° at the default field) to a square view's edge. (The point under
    /// the pointer on the canvas's own glass would be half as far aside,
    /// and the eyes' turn too small to read.)
    pub fn point_on_view(&self, aspect: f32, x: f32, y: f32) -> Vec3 {
        let eye = self.eye();
        let forward = (self.target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let h = self.distance * (0.5 * self.fov(aspect)).tan();
        0.5 * (self.target + eye) + x * h * aspect * right + y * h * up
    }

    /// Clip from world for a view `aspect` = width / height. The near and
    /// far planes hug the framed sphere, for depth precision.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let near = (self.distance - 2.0 * self.radius).max(self.distance * 0.05);
        let far = self.distance + 2.0 * self.radius;
        let fov = self.fov(aspect);
        let proj = glam::camera::rh::proj::directx::perspective(fov, aspect.max(1e-3), near, far);
        proj * glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Camera {
        Camera::framing(Bounds { centre: Vec3::new(0.0, 1.0, 0.0), radius: 1.0 })
    }

    #[test]
    fn bounds_are_the_sphere_around_the_box() {
        let b = Bounds::of(&[[-1.0, 0.0, 0.0], [1.0, 2.0, 0.0]]).unwrap();
        assert_eq!(b.centre, Vec3::new(0.0, 1.0, 0.0));
        assert!((b.radius - 2f32.sqrt()).abs() < 1e-6, "{}", b.radius);
        assert_eq!(Bounds::of(&[]), None);
        assert_eq!(Bounds::of(&[[f32::NAN, 0.0, 0.0]]), None);
    }

    #[test]
    fn the_front_view_looks_down_minus_z_at_the_target() {
        let cam = unit();
        let eye = cam.eye();
        assert!((eye.x).abs() < 1e-6 && (eye.y - 1.0).abs() < 1e-6 && eye.z > 0.0, "{eye}");
        // The target lands in the middle of the view, at a depth in (0, 1).
        let c = cam.view_proj(1.0).project_point3(cam.target);
        assert!(c.x.abs() < 1e-5 && c.y.abs() < 1e-5 && c.z > 0.0 && c.z < 1.0, "{c}");
        // The sphere's top just past the view's top edge, at cos(fov / 2) / 0.92 = 1.061.
        let top = cam.view_proj(1.0).project_point3(cam.target + Vec3::Y);
        assert!((top.y - (DEFAULT_FOV_DEG.to_radians() / 2.0).cos() / 0.92).abs() < 1e-4, "{top}");
    }

    #[test]
    fn a_point_on_the_view_lies_under_it_halfway_to_the_eye() {
        let mut cam = unit();
        for (yaw, pitch, aspect) in [(0.0, 0.0, 1.0), (30.0, 10.0, 1.6), (-50.0, -20.0, 0.7)] {
            cam.set_angles_deg(yaw, pitch);
            let eye = cam.eye();
            let centre = cam.point_on_view(aspect, 0.0, 0.0);
            assert!((centre - 0.5 * (cam.target + eye)).length() < 1e-5, "the centre is halfway");
            // Its offset is the view's (x, y) at the target's plane; halfway
            // to the eye the same offset spans twice the view: (2x, 2y).
            let vp = cam.view_proj(aspect);
            let p = vp.project_point3(cam.point_on_view(aspect, 0.5, -0.25));
            assert!((p.x - 1.0).abs() < 1e-4 && (p.y + 0.5).abs() < 1e-4, "{p}");
        }
        // A square view's edge: 2 tan(φ / 2) across, seen from the target.
        cam.set_angles_deg(0.0, 0.0);
        let edge = cam.point_on_view(1.0, 1.0, 0.0) - cam.target;
        let want = (2.0 * (0.5 * DEFAULT_FOV_DEG.to_radians()).tan()).atan();
        assert!((edge.x.atan2(edge.z) - want).abs() < 1e-5, "{edge}");
    }

    #[test]
    fn positive_yaw_swings_the_eye_towards_plus_x_and_pitch_is_clamped() {
        let mut cam = unit();
        cam.orbit(0.3, 0.0);
        assert!(cam.eye().x > 0.0);
        cam.orbit(0.0, 10.0);
        assert!((cam.pitch - MAX_PITCH_DEG.to_radians()).abs() < 1e-6);
        cam.set_angles_deg(-30.0, 0.0);
        assert!((cam.yaw - (-30f32).to_radians()).abs() < 1e-5 && cam.eye().x < 0.0);
        cam.set_angles_deg(200.0, 0.0);
        assert!((cam.yaw - (-160f32).to_radians()).abs() < 1e-5);
    }

    #[test]
    fn zoom_stays_within_its_range_and_ignores_nonsense() {
        let mut cam = unit();
        cam.zoom(0.01);
        assert!((cam.distance - cam.framing * ZOOM_RANGE.0).abs() < 1e-5);
        cam.zoom(1e6);
        assert!((cam.distance - cam.framing * ZOOM_RANGE.1).abs() < 1e-4);
        let before = cam.distance;
        cam.zoom(f32::NAN);
        cam.zoom(-2.0);
        assert_eq!(cam.distance, before);
    }
}
