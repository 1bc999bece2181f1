//! A texture painted from the landmark layout, for faces that come with no
//! photograph (such as MediaPipe's canonical face): skin, lips, brows, and
//! eyes with whites, irises and pupils, in the (U, V) domain.
//!
//! Each texel is painted by where the neutral surface's point at its (U, V)
//! lies seen from the front, `(x, y)`, against shapes drawn through the
//! landmarks. Edges are softened over [`SOFT`] so that nothing aliases.

use glam::{DVec2, DVec3};
use image::RgbImage;

use crate::face::FaceModel;
use crate::import::bake::texture_of;
use crate::import::{FaceLandmarks, ImportError};

/// The colours of a painted face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    pub skin: [f64; 3],
    pub cheeks: [f64; 3],
    pub lips: [f64; 3],
    pub brows: [f64; 3],
    pub sclera: [f64; 3],
    pub iris: [f64; 3],
    pub pupil: [f64; 3],
}

/// A light skin tone with brown brows and blue-grey eyes.
pub const DEFAULT_PALETTE: Palette = Palette {
    skin: [226.0, 186.0, 162.0],
    cheeks: [222.0, 160.0, 146.0],
    lips: [184.0, 98.0, 98.0],
    brows: [96.0, 70.0, 52.0],
    sclera: [238.0, 236.0, 230.0],
    iris: [84.0, 112.0, 138.0],
    pupil: [22.0, 20.0, 22.0],
};

/// Width (cm) over which a painted edge blends.
pub const SOFT: f64 = 0.08;

/// Paints a `size × size` texture for `model` from its landmarks `lm` (both
/// in the model's frame).
pub fn paint(model: &FaceModel, lm: &FaceLandmarks, palette: &Palette, size: u32) -> Result<RgbImage, ImportError> {
    let shapes = Shapes::new(lm);
    texture_of(model, size, |at| {
        shapes.colour(DVec2::new(at.x, at.y), palette).map(|c| c.round().clamp(0.0, 255.0) as u8)
    })
}

/// The painted shapes, in the front view `(x, y)`.
struct Shapes {
    lip_corners: [DVec2; 2],
    lip_line: f64,
    upper_lip: f64,
    lower_lip: f64,
    cheeks: [DVec2; 2],
    /// Per eye: outer corner, inner corner, upper lid height, lower lid height.
    eyes: [(DVec2, DVec2, f64, f64); 2],
    /// Per brow: inner end, top, outer end.
    brows: [(DVec2, DVec2, DVec2); 2],
}

fn xy(p: DVec3) -> DVec2 {
    DVec2::new(p.x, p.y)
}

/// 1 inside (`d < 0`), 0 outside, softened over [`SOFT`] across the edge.
fn inside(d: f64) -> f64 {
    (0.5 - d / SOFT).clamp(0.0, 1.0)
}

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t)
}

impl Shapes {
    fn new(lm: &FaceLandmarks) -> Self {
        let lip_height = lm.subnasale.y - lm.lip_line.y;
        let eye = |s: usize| (xy(lm.eye_outer[s]), xy(lm.eye_inner[s]), lm.upper_lid[s].y, lm.lower_lid[s].y);
        let brow = |s: usize| (xy(lm.brow_inner[s]), xy(lm.brow_top[s]), xy(lm.brow_outer[s]));
        let cheek = |s: usize| DVec2::new(lm.eye_outer[s].x * 0.85, (lm.lip_line.y + lm.lower_lid[s].y) / 2.0);
        Self {
            lip_corners: [xy(lm.mouth_corners[0]), xy(lm.mouth_corners[1])],
            lip_line: lm.lip_line.y,
            upper_lip: 0.38 * lip_height,
            lower_lip: 0.5 * lip_height,
            cheeks: [cheek(0), cheek(1)],
            eyes: [eye(0), eye(1)],
            brows: [brow(0), brow(1)],
        }
    }

    fn colour(&self, p: DVec2, pal: &Palette) -> [f64; 3] {
        let mut c = pal.skin;
        for cheek in self.cheeks {
            let r = (p - cheek).length() / 2.2;
            c = mix(c, pal.cheeks, 0.55 * (-r * r).exp());
        }
        c = mix(c, pal.lips, self.lips(p));
        for brow in self.brows {
            c = mix(c, pal.brows, 0.9 * self.brow(p, brow));
        }
        for eye in self.eyes {
            c = self.eye(p, eye, c, pal);
        }
        c
    }

    /// The lips: above the lip line up to `upper_lip`, below it down to
    /// `lower_lip`, both thinning as `√(1 − t²)` towards the corners.
    fn lips(&self, p: DVec2) -> f64 {
        let [a, b] = self.lip_corners;
        let half = (b.x - a.x) / 2.0;
        let t = (p.x - (a.x + b.x) / 2.0) / half;
        if t.abs() >= 1.0 {
            return 0.0;
        }
        let shape = (1.0 - t * t).sqrt();
        let dy = p.y - self.lip_line;
        let reach = if dy > 0.0 { self.upper_lip } else { self.lower_lip } * shape;
        inside(dy.abs() - reach)
    }

    /// A brow: a band along the parabola through its inner end, top and outer
    /// end, 0.55 cm thick at the inner end thinning to 0.2 cm at the outer.
    fn brow(&self, p: DVec2, (inner, top, outer): (DVec2, DVec2, DVec2)) -> f64 {
        let (x0, x1) = (inner.x.min(outer.x), inner.x.max(outer.x));
        if p.x < x0 - SOFT || p.x > x1 + SOFT {
            return 0.0;
        }
        let t = ((p.x - inner.x) / (outer.x - inner.x)).clamp(0.0, 1.0);
        let centre = lagrange3([inner, top, outer], p.x) - 0.2;
        let thick = 0.55 + (0.2 - 0.55) * t;
        inside((p.y - centre).abs() - thick / 2.0)
    }

    /// An eye: an almond between the corners up to the upper lid and down to
    /// the lower; inside, white, an iris of 0.55 the almond's height about
    /// its middle, and a pupil; a dark lash line along its edge.
    fn eye(
        &self,
        p: DVec2,
        (outer, inner, upper, lower): (DVec2, DVec2, f64, f64),
        c: [f64; 3],
        pal: &Palette,
    ) -> [f64; 3] {
        let mid = (outer + inner) / 2.0;
        let half = (inner.x - outer.x).abs() / 2.0;
        let t = (p.x - mid.x) / half;
        if t.abs() >= 1.0 + SOFT / half {
            return c;
        }
        let shape = (1.0 - t * t).max(0.0).sqrt();
        let corner_y = mid.y;
        let (top, bottom) = (corner_y + (upper - corner_y) * shape, corner_y - (corner_y - lower) * shape);
        let d = (p.y - top).max(bottom - p.y);
        let opening = inside(d);
        let height = (upper - lower).max(0.2);
        let iris_r = 0.55 * height.max(0.5 * half);
        let r = (p - DVec2::new(mid.x, (upper + lower) / 2.0)).length();
        let eyeball = mix(pal.sclera, pal.iris, inside(r - iris_r));
        let eyeball = mix(eyeball, pal.pupil, inside(r - 0.42 * iris_r));
        let lashes = inside(d.abs() - 0.04) * 0.7;
        mix(mix(c, eyeball, opening), pal.pupil, lashes)
    }
}

/// The parabola through three points, at x.
fn lagrange3(p: [DVec2; 3], x: f64) -> f64 {
    let [a, b, c] = p;
    let l = |xi: f64, xj: f64, xk: f64| (x - xj) * (x - xk) / ((xi - xj) * (xi - xk));
    if (a.x - b.x).abs() < 1e-9 || (b.x - c.x).abs() < 1e-9 || (a.x - c.x).abs() < 1e-9 {
        return (a.y + c.y) / 2.0;
    }
    a.y * l(a.x, b.x, c.x) + b.y * l(b.x, a.x, c.x) + c.y * l(c.x, a.x, b.x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::landmarks::tests::ljson;
    use crate::import::test_data::{synthetic_ibug_on_head, synthetic_scan};
    use crate::import::{import_face, ImportOptions, LandmarkSet};

    #[test]
    fn features_are_painted_where_their_landmarks_are() {
        let landmarks = LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        let f = import_face(&synthetic_scan(), &landmarks, &ImportOptions::default()).unwrap();
        let shapes = Shapes::new(&f.landmarks);
        let pal = DEFAULT_PALETTE;
        let lm = &f.landmarks;
        // Just above the lip line in the middle: lips. At the pupil: pupil.
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 0.5);
        let lip = shapes.colour(DVec2::new(0.0, lm.lip_line.y + 0.1), &pal);
        assert!(close(lip, pal.lips), "{lip:?}");
        let pupil_at = (xy(lm.eye_outer[1]) + xy(lm.eye_inner[1])) / 2.0;
        let pupil = shapes.colour(DVec2::new(pupil_at.x, (lm.upper_lid[1].y + lm.lower_lid[1].y) / 2.0), &pal);
        assert!(close(pupil, pal.pupil), "{pupil:?}");
        // On the forehead: skin.
        let forehead = shapes.colour(DVec2::new(0.0, lm.brow_top[0].y + 2.0), &pal);
        assert!(close(forehead, pal.skin), "{forehead:?}");
        // And the painted texture is there, with the mouth's interior.
        let image = paint(&f.model, lm, &pal, 64).unwrap();
        assert_eq!(image.dimensions(), (64, 64));
        assert!(image.pixels().any(|p| p.0 == crate::import::MOUTH_INTERIOR));
    }

    #[test]
    fn the_parabola_passes_through_its_points() {
        let p = [DVec2::new(1.0, 2.0), DVec2::new(2.0, 3.0), DVec2::new(4.0, 1.0)];
        for q in p {
            assert!((lagrange3(p, q.x) - q.y).abs() < 1e-12);
        }
    }
}
