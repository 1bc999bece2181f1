//! A small analytic face, generated in code, for tests and examples.

use std::f64::consts::FRAC_PI_2;

use glam::DVec3;

use crate::face::{FaceCurve, FaceModel, ModelMeta, CURVES, POINTS};

/// Height of curve 1, the bottom of the chin (cm).
const CHIN: f64 = -11.0;
/// The gaps (cm) between consecutive curves, three per patch. Within a patch
/// they change gently, so that the cubic `A_0` of eq. 3 through the curve
/// heights stays monotone and the surface does not fold; the lip line (curves
/// 7–8) is 1 mm, as the conventions ask. The landmarks land where the layout
/// wants them: lips at curves 7–8, the base of the nose on 11, lids on
/// 18 and 20, brows over 23..26, the forehead's top on 28.
const GAPS: [f64; CURVES - 1] = [
    1.1, 1.0, 0.9, // patch 1: the chin
    0.8, 0.65, 0.5, // patch 2: up to the lower lip
    0.1, 0.25, 0.45, // patch 3: the lip line, the upper lip
    0.6, 0.7, 0.8, // patch 4: the base of the nose and its tip
    0.8, 0.8, 0.75, // patch 5: the nose
    0.6, 0.45, 0.4, // patch 6: up to the eyes
    0.4, 0.45, 0.5, // patch 7: the eyes
    0.45, 0.35, 0.35, // patch 8: the brows
    0.9, 1.4, 2.0, // patch 9: the forehead
];

/// Height of curve j (1-based).
fn curve_height(j: usize) -> f64 {
    CHIN + GAPS[..j - 1].iter().sum::<f64>()
}

/// The angle around the head of each point, in two layouts: one for the
/// mouth curves (corners at points 6 and 18, 2.5 cm off the midline), one for
/// the eye curves (eyes across points 5..10 and 14..19). Given as
/// `(point i, x)` anchors on the right half; the left half mirrors it.
const MOUTH_ANCHORS: [(usize, f64); 2] = [(6, 2.5), (12, 0.0)];
const EYE_ANCHORS: [(usize, f64); 3] = [(5, 4.6), (10, 1.4), (12, 0.0)];
/// The angle of the face's edge points (1 and 23) from the midline.
const EDGE_ANGLE: f64 = 85.0 * std::f64::consts::PI / 180.0;

/// Half-widths of the head's cross-section at height y: an ellipsoid.
fn radii(y: f64) -> (f64, f64) {
    let t = 1.0 - (y / 15.5).powi(2);
    (7.0 * t.sqrt(), 8.6 * t.sqrt())
}

/// Angles of points 1..=12 (right half) for anchors at the half-width rx.
fn angles(anchors: &[(usize, f64)], rx: f64) -> [f64; 12] {
    let mut knots = vec![(1usize, -EDGE_ANGLE)];
    knots.extend(anchors.iter().map(|&(i, x)| (i, -(x / rx).clamp(-1.0, 1.0).asin())));
    std::array::from_fn(|k| {
        let i = k + 1;
        let s = knots.windows(2).find(|w| w[0].0 <= i && i <= w[1].0).expect("anchors cover 1..=12");
        let t = (i - s[0].0) as f64 / (s[1].0 - s[0].0) as f64;
        s[0].1 + (s[1].1 - s[0].1) * t
    })
}

/// Raised features on the ellipsoid, as a z-offset at (x, y).
fn relief(x: f64, y: f64) -> f64 {
    let g = |dx: f64, sx: f64, dy: f64, sy: f64| (-(dx / sx).powi(2) - (dy / sy).powi(2)).exp();
    let nose = 2.3 * g(x, 0.9, y + 3.0, 1.5) + 0.6 * g(x, 1.3, y + 0.8, 2.2);
    let upper_lip = 0.55 * g(x, 1.9, y + 5.4, 0.6);
    let lower_lip = 0.45 * g(x, 1.8, y + 6.7, 0.6);
    let chin = 0.9 * g(x, 2.4, y + 9.3, 1.4);
    let brows = 0.45 * g(x.abs() - 2.8, 2.2, y - 3.0, 0.7);
    let sockets = -0.7 * g(x.abs() - 3.0, 1.3, y - 0.65, 0.9);
    nose + upper_lip + lower_lip + chin + brows + sockets
}

/// An analytic face: an ellipsoid head with a nose, lips, chin, brow ridges
/// and eye sockets, laid out as the conventions require (landmarks on their
/// curves and points), mirror-symmetric about x = 0. Its `z_mirror` is 0.5 cm
/// behind its rearmost point.
pub fn analytic_test_face() -> FaceModel {
    let curves: Vec<FaceCurve> = (1..=CURVES)
        .map(|j| {
            let y = curve_height(j);
            let (rx, rz) = radii(y);
            let (mouth, eyes) = (angles(&MOUTH_ANCHORS, rx), angles(&EYE_ANCHORS, rx));
            // Blend from the mouth layout to the eye layout over curves 12..17.
            let b = ((j as f64 - 12.0) / 5.0).clamp(0.0, 1.0);
            let b = b * b * (3.0 - 2.0 * b);
            std::array::from_fn(|k| {
                let i = k + 1;
                let half = i.min(POINTS + 1 - i) - 1;
                let sign = if i > 12 { -1.0 } else { 1.0 };
                let theta = sign * ((1.0 - b) * mouth[half] + b * eyes[half]);
                let x = rx * theta.sin();
                let z = rz * (theta.abs().min(FRAC_PI_2)).cos() + relief(x, y);
                DVec3::new(x, y, z)
            })
        })
        .collect();
    let rearmost = curves.iter().flatten().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let meta = ModelMeta {
        name: "analytic-test-face".into(),
        attribution: "Generated in code by pde-face".into(),
        license: "MIT".into(),
        texture: None,
    };
    FaceModel::new(meta, rearmost - 0.5, curves).expect("the analytic face is valid")
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_test_face_follows_the_layout() {
        let f = analytic_test_face();
        assert_eq!(f.point(1, 12).y, -11.0);
        assert!((f.point(8, 12).y - f.point(7, 12).y - 0.1).abs() < 1e-12, "the lip line is 1 mm");
        assert!((f.point(7, 6).x + 2.5).abs() < 1e-12 && (f.point(8, 18).x - 2.5).abs() < 1e-12, "mouth corners");
        assert!((f.point(19, 5).x + 4.6).abs() < 1e-12 && (f.point(19, 19).x - 4.6).abs() < 1e-12, "eye corners");
        assert_eq!(f.point(15, 12).x, 0.0);
        // Mirror-symmetric: point i and point 24 − i swap x.
        for j in 1..=28 {
            for i in 1..=11 {
                let (a, b) = (f.point(j, i), f.point(j, 24 - i));
                assert_eq!((a.x, a.y, a.z), (-b.x, b.y, b.z), "curve {j} point {i}");
            }
        }
        // The nose tip stands out of the face.
        assert!(f.point(13, 12).z > f.point(13, 9).z + 1.0);
    }
}
