//! The texture bake: the scan's texture resampled in the surface's (U, V)
//! domain, so that one image serves every expression (the paper's
//! section 3; conventions §3).

use std::f64::consts::PI;

use glam::DVec3;
use image::{Rgb, RgbImage};

use crate::face::{self, FaceModel, Opening, DEFAULT_IRIS_COLOUR, SAMPLES};
use crate::import::{ImportError, ScanIndex};
use crate::pde::{SolverOptions, DEFAULT_U_KNOTS};

/// Default side of a baked texture, in texels.
pub const DEFAULT_TEXTURE_SIZE: u32 = 1024;
/// The colour of the mouth's interior, painted between curves 7 and 8.
pub const MOUTH_INTERIOR: [u8; 3] = [70, 22, 26];

/// Where texel (x, y) of a `size × size` texture lies in the (U, V) domain:
/// `U = 1 − (y + ½) / size`, `V = (x + ½) / size`. So the image shows the
/// face upright as one sees it: the forehead at the top, the face's right
/// on the left. A renderer samples it at `(V, 1 − U)`.
pub fn texel_uv(x: u32, y: u32, size: u32) -> (f64, f64) {
    (1.0 - (y as f64 + 0.5) / size as f64, (x as f64 + 0.5) / size as f64)
}

/// The patch (from 0) and its `(u, v)` at `(U, V)`: `U = (p + u) / 9`, `V = v / π`.
pub fn patch_at(big_u: f64, big_v: f64) -> (usize, f64, f64) {
    let scaled = big_u.clamp(0.0, 1.0) * 9.0;
    let p = (scaled.floor() as usize).min(8);
    (p, scaled - p as f64, big_v.clamp(0.0, 1.0) * PI)
}

/// The strip between curves 7 and 8 and the mouth's corners (points 6 and
/// 18) in the (U, V) domain: `(U₇, U₈, V₆, V₁₈)`.
pub fn mouth_strip() -> (f64, f64, f64, f64) {
    let v_of_point = |i: usize| (i as f64 - 0.5) / (SAMPLES / 2) as f64;
    (2.0 / 9.0, (2.0 + 1.0 / 3.0) / 9.0, v_of_point(6), v_of_point(18))
}

/// The luminance (linear) an iris sampled by [`iris_colours`] is given: a
/// mid iris's. The photograph's eye lies in its lids' shadow (james's
/// texels there are 10 to 40 of 255), so its brightness is not the iris's;
/// its hue is.
pub const IRIS_LUMINANCE: f64 = 0.06;

/// The irises' colours (the face's right eye, then its left), sRGB in
/// [0, 1], sampled from a baked texture (issue 31): the texels of the eye's
/// opening ([`Opening::eye`] at the default knots) within a sixth of its
/// width and height of its centre, the photograph's iris there, less the
/// darkest two fifths (the pupil, the lashes) and the brightest tenth
/// (highlights), averaged in linear light and brought to
/// [`IRIS_LUMINANCE`].
pub fn iris_colours(baked: &RgbImage) -> [[f64; 3]; 2] {
    let (w, h) = baked.dimensions();
    std::array::from_fn(|k| {
        let opening = Opening::eye(k == 1, &DEFAULT_U_KNOTS);
        let mut texels: Vec<[f64; 3]> = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let (big_u, big_v) = texel_uv(x, y, w.max(h));
                let (s, t) = opening.band(big_u, big_v);
                if (s - 0.5).abs() < 1.0 / 6.0 && (t - 0.5).abs() < 1.0 / 6.0 {
                    texels.push(baked.get_pixel(x, y).0.map(|c| srgb_to_linear(c as f64 / 255.0)));
                }
            }
        }
        if texels.is_empty() {
            return DEFAULT_IRIS_COLOUR;
        }
        let luminance = |c: &[f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        texels.sort_by(|a, b| luminance(a).total_cmp(&luminance(b)));
        let n = texels.len();
        let kept = &texels[2 * n / 5..(9 * n / 10).max(2 * n / 5 + 1)];
        let mean: [f64; 3] = std::array::from_fn(|c| kept.iter().map(|t| t[c]).sum::<f64>() / kept.len() as f64);
        let scale = IRIS_LUMINANCE / luminance(&mean).max(1e-6);
        mean.map(|c| linear_to_srgb((c * scale).min(1.0)))
    })
}

/// Paints lid skin over the eyes of a baked (or painted) texture (issue
/// 31): the photograph's eye, half-shut in the scan, showed wherever a lid
/// came down over the eyeball the renderer draws, or a raised lower lid
/// narrowed the opening. Every texel inside an eye's lens ([`Opening::eye`]
/// at the default knots; the lens's margins widened by 0.1 of the band)
/// takes the colour between the skin a little above and below the lens
/// (0.15 to 0.3 of the band past its margins, averaged over 0.12 of the
/// eye across), blended by its height. Sample the irises
/// ([`iris_colours`]) first.
pub fn lids_over_eyes(texture: &mut RgbImage) {
    let (w, h) = texture.dimensions();
    let size = w.max(h);
    for left in [false, true] {
        let opening = Opening::eye(left, &DEFAULT_U_KNOTS);
        // The texel at band coordinates (s, t).
        let texel_at = |s: f64, t: f64| {
            let big_v = opening.v[0] + s * (opening.v[1] - opening.v[0]);
            let [lo, mid, hi] = opening.u;
            let big_u = if t < 0.5 { lo + 2.0 * t * (mid - lo) } else { mid + (2.0 * t - 1.0) * (hi - mid) };
            let x = ((big_v * size as f64).floor() as i64).clamp(0, w as i64 - 1) as u32;
            let y = (((1.0 - big_u) * size as f64).floor() as i64).clamp(0, h as i64 - 1) as u32;
            (x, y)
        };
        let source = texture.clone();
        for y in 0..h {
            for x in 0..w {
                let (big_u, big_v) = texel_uv(x, y, size);
                let (s, t) = opening.band(big_u, big_v);
                if !(0.0..=1.0).contains(&s) {
                    continue;
                }
                let (lower, upper) = opening.margins(s, 1.0);
                let (lower, upper) = (lower - 0.1, upper + 0.1);
                if t <= lower || t >= upper {
                    continue;
                }
                // The skin a little way past each margin, averaged over a
                // stretch across the eye (the lashes at the margins, and the
                // scan's texels one by one, streaked it).
                let mean = |t0: f64, t1: f64| {
                    let mut sum = [0.0; 3];
                    let mut n = 0.0;
                    for k in 0..=8 {
                        for q in 0..=4 {
                            let (x, y) = texel_at(s + 0.12 * (k as f64 / 8.0 - 0.5), t0 + (t1 - t0) * q as f64 / 4.0);
                            let p = source.get_pixel(x, y).0;
                            for c in 0..3 {
                                sum[c] += p[c] as f64;
                            }
                            n += 1.0;
                        }
                    }
                    sum.map(|v| v / n)
                };
                let (below, above) = (mean(lower - 0.35, lower - 0.15), mean(upper + 0.15, upper + 0.3));
                let f = (t - lower) / (upper - lower);
                let colour = std::array::from_fn(|c| (below[c] * (1.0 - f) + above[c] * f).round() as u8);
                texture.put_pixel(x, y, Rgb(colour));
            }
        }
    }
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB transfer function (IEC 61966-2-1).
fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Bakes `texture` (the scan's, addressed by the scan's texture coordinates,
/// OBJ style: t = 0 at the image's bottom) for `model`, whose frame `index`'s
/// scan shares. Each texel takes the colour of the scan point nearest to the
/// neutral surface's point at its (U, V), sampled at the nearest source
/// texel so that nothing blends across the seams of the scan's texture atlas.
/// (Rays along the surface's normal were tried first: the normals turn at
/// the patches' joins, and the texture showed the joins as lines.) The strip
/// between curves 7 and 8 is painted as the mouth's interior, fading out
/// towards the corners.
pub fn bake(model: &FaceModel, index: &ScanIndex, texture: &RgbImage, size: u32) -> Result<RgbImage, ImportError> {
    let (w, h) = texture.dimensions();
    texture_of(model, size, |at| {
        let hit = index.nearest(at);
        let px = ((hit.uv.x * w as f64).floor() as i64).clamp(0, w as i64 - 1) as u32;
        let py = (((1.0 - hit.uv.y) * h as f64).floor() as i64).clamp(0, h as i64 - 1) as u32;
        texture.get_pixel(px, py).0
    })
}

/// A `size × size` texture of `model` whose texel at (U, V) has the colour
/// `colour` gives the neutral surface's point there, with the mouth's
/// interior painted over it (see [`with_mouth_interior`]). What [`bake`] and
/// [`paint`](crate::import::paint) share.
pub fn texture_of(model: &FaceModel, size: u32, colour: impl Fn(DVec3) -> [u8; 3]) -> Result<RgbImage, ImportError> {
    if !(16..=8192).contains(&size) {
        return Err(ImportError::Options { message: format!("the texture size {size} is not between 16 and 8192") });
    }
    let surface = face::surface(model, &SolverOptions::default())
        .map_err(|e| ImportError::Options { message: format!("the model does not solve: {e}") })?;
    Ok(RgbImage::from_fn(size, size, |x, y| {
        let (big_u, big_v) = texel_uv(x, y, size);
        let (p, u, v) = patch_at(big_u, big_v);
        // U is even in each patch's chart, as the mesh's rows are.
        let u = surface.options().local_u(p, u);
        with_mouth_interior(colour(surface.eval(p, u, v).position), big_u, big_v)
    }))
}

/// `skin`, or towards [`MOUTH_INTERIOR`] where `(U, V)` lies in the strip
/// between curves 7 and 8 and the mouth's corners: fully in its middle half,
/// fading out towards the corners.
fn with_mouth_interior(skin: [u8; 3], big_u: f64, big_v: f64) -> Rgb<u8> {
    let (u7, u8, v6, v18) = mouth_strip();
    if big_u > u7 && big_u < u8 && big_v > v6 && big_v < v18 {
        let t = ((big_v - v6).min(v18 - big_v) / (0.25 * (v18 - v6))).min(1.0);
        Rgb(std::array::from_fn(|c| (skin[c] as f64 * (1.0 - t) + MOUTH_INTERIOR[c] as f64 * t).round() as u8))
    } else {
        Rgb(skin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::landmarks::tests::ljson;
    use crate::import::test_data::{synthetic_ibug_on_head, synthetic_scan};
    use crate::import::{import_face, ImportOptions, LandmarkSet};

    #[test]
    fn texel_coordinates_put_the_face_upright() {
        assert_eq!(texel_uv(0, 0, 4), (1.0 - 0.125, 0.125));
        assert_eq!(patch_at(0.0, 0.0), (0, 0.0, 0.0));
        let (p, u, v) = patch_at(1.0, 1.0);
        assert_eq!((p, v), (8, PI));
        assert!((u - 1.0).abs() < 1e-12);
        let (p, u, _) = patch_at(0.5, 0.5);
        assert!(p == 4 && (u - 0.5).abs() < 1e-12);
    }

    #[test]
    fn each_texel_takes_the_colour_of_the_scan_under_it() {
        // The scan's texture encodes its own texture coordinates: red = s, green = t.
        let face = import_face(
            &synthetic_scan(),
            &LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap(),
            &ImportOptions::default(),
        )
        .unwrap();
        let code = RgbImage::from_fn(256, 256, |x, y| Rgb([x as u8, (255 - y) as u8, 128]));
        let index = ScanIndex::new(&face.scan);
        let baked = bake(&face.model, &index, &code, 64).unwrap();
        let surface = face::surface(&face.model, &SolverOptions::default()).unwrap();
        let (u7, u8, v6, v18) = mouth_strip();
        for (x, y) in [(10, 10), (32, 32), (50, 20), (20, 55)] {
            let (big_u, big_v) = texel_uv(x, y, 64);
            if big_u > u7 && big_u < u8 && big_v > v6 && big_v < v18 {
                continue;
            }
            let (p, u, v) = patch_at(big_u, big_v);
            let want = index.nearest(surface.eval(p, surface.options().local_u(p, u), v).position).uv;
            let got = baked.get_pixel(x, y).0;
            assert!(
                (got[0] as f64 - want.x * 256.0).abs() <= 2.0,
                "texel ({x},{y}): red {} for s = {}",
                got[0],
                want.x
            );
            assert!(
                (got[1] as f64 - want.y * 256.0).abs() <= 2.0,
                "texel ({x},{y}): green {} for t = {}",
                got[1],
                want.y
            );
        }
        // The middle of the mouth strip is the mouth's interior.
        let x = 32;
        let y = ((1.0 - (u7 + u8) / 2.0) * 64.0) as u32;
        assert_eq!(baked.get_pixel(x, y).0, MOUTH_INTERIOR);
    }
}
