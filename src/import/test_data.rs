//! Synthetic scans and landmarks with known answers, for the importer's tests.

use glam::{DVec2, DVec3};

use crate::import::Scan;

/// 68 iBUG points of an upright face in the conventions' frame (cm), in
/// iBUG order: jaw 0–16 (face's right to left), brows 17–26, nose 27–35,
/// eyes 36–47, mouth 48–67. The jaw's ends are level with the eyes.
pub fn synthetic_ibug() -> Vec<DVec3> {
    let mut p = Vec::with_capacity(68);
    for k in 0..17 {
        let phi = std::f64::consts::PI * k as f64 / 16.0;
        p.push(DVec3::new(-6.8 * phi.cos(), 1.6 - 12.6 * phi.sin(), 1.0 + 7.0 * phi.sin()));
    }
    for side in [-1.0, 1.0] {
        let xs: Vec<f64> = if side < 0.0 { vec![5.0, 4.0, 3.0, 2.0, 1.2] } else { vec![1.2, 2.0, 3.0, 4.0, 5.0] };
        for x in xs {
            p.push(DVec3::new(side * x, 3.4 + 0.4 * (1.0 - ((x - 3.2) / 2.0).powi(2)), 8.0));
        }
    }
    for k in 0..4 {
        p.push(DVec3::new(0.0, 1.2 - 1.2 * k as f64, 8.5 + 0.65 * k as f64));
    }
    for (x, y) in [(-1.2, -4.3), (-0.6, -4.45), (0.0, -4.6), (0.6, -4.45), (1.2, -4.3)] {
        p.push(DVec3::new(x, y, 9.2));
    }
    for side in [-1.0, 1.0] {
        let eye = [(4.5, 1.6), (3.8, 2.0), (2.6, 2.0), (1.5, 1.6), (2.6, 1.2), (3.8, 1.2)];
        let order: Vec<usize> = if side < 0.0 { vec![0, 1, 2, 3, 4, 5] } else { vec![3, 2, 1, 0, 5, 4] };
        for k in order {
            p.push(DVec3::new(side * eye[k].0, eye[k].1, 7.5));
        }
    }
    let outer = [
        (-2.5, -6.05),
        (-1.6, -5.6),
        (-0.7, -5.35),
        (0.0, -5.3),
        (0.7, -5.35),
        (1.6, -5.6),
        (2.5, -6.05),
        (1.6, -6.6),
        (0.7, -6.85),
        (0.0, -6.9),
        (-0.7, -6.85),
        (-1.6, -6.6),
    ];
    let inner =
        [(-2.2, -6.05), (-1.0, -6.0), (0.0, -6.0), (1.0, -6.0), (2.2, -6.05), (1.0, -6.1), (0.0, -6.1), (-1.0, -6.1)];
    for (x, y) in outer.into_iter().chain(inner) {
        p.push(DVec3::new(x, y, 9.0 - 0.1 * x.abs()));
    }
    assert_eq!(p.len(), 68);
    p
}

/// The synthetic head's surface: a round head of radius 7.5 cm about the
/// axis x = 0, z = 0, with a nose, lips and chin, as `z(x, y)` in front.
pub fn head_z(x: f64, y: f64) -> f64 {
    let g = |dx: f64, sx: f64, dy: f64, sy: f64| (-(dx / sx).powi(2) - (dy / sy).powi(2)).exp();
    let base = (7.5f64 * 7.5 - x * x).max(0.0).sqrt();
    base + 2.0 * g(x, 0.9, y + 2.8, 1.5)
        + 0.5 * g(x, 1.9, y + 5.4, 0.6)
        + 0.4 * g(x, 1.8, y + 6.7, 0.6)
        + 0.8 * g(x, 2.4, y + 9.3, 1.4)
}

/// A textured grid over the synthetic head, from 100° right to 100° left
/// and from y = −16 to 14 cm.
pub fn synthetic_scan() -> Scan {
    let (na, ny) = (161, 121);
    let mut positions = Vec::new();
    let mut uvs = Vec::new();
    for r in 0..ny {
        let y = -16.0 + 30.0 * r as f64 / (ny - 1) as f64;
        for c in 0..na {
            let angle = (-100.0 + 200.0 * c as f64 / (na - 1) as f64).to_radians();
            let (s, co) = angle.sin_cos();
            // On the front, lift the round head by the features along the ray.
            let base = DVec3::new(7.5 * s, y, 7.5 * co);
            let lift = if co > 0.0 { head_z(base.x, y) - (7.5f64 * 7.5 - base.x * base.x).sqrt() } else { 0.0 };
            positions.push(base + DVec3::new(0.0, 0.0, lift));
            uvs.push(DVec2::new(c as f64 / (na - 1) as f64, r as f64 / (ny - 1) as f64));
        }
    }
    let mut triangles = Vec::new();
    for r in 0..ny - 1 {
        for c in 0..na - 1 {
            let a = (r * na + c) as u32;
            let (b, d, e) = (a + 1, a + na as u32, a + na as u32 + 1);
            triangles.extend_from_slice(&[[a, b, e], [a, e, d]]);
        }
    }
    Scan::new(positions, uvs, triangles, None, std::path::Path::new("synthetic")).expect("a valid scan")
}

/// [`synthetic_ibug`] with each point moved onto the synthetic head.
pub fn synthetic_ibug_on_head() -> Vec<DVec3> {
    synthetic_ibug().into_iter().map(|p| DVec3::new(p.x, p.y, head_z(p.x, p.y))).collect()
}
