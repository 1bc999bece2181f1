//! The landmark layout (conventions §2): where the 28 curves lie on a scan,
//! and where their 23 points lie along them.

use glam::DVec3;

use crate::face::{FaceCurve, CURVES, POINTS};
use crate::import::index::ScanIndex;
use crate::import::{FaceLandmarks, ImportError};

/// Half the gap between curves 7 and 8, which straddle the lip line: the
/// conventions put curve 8 about 1 mm above curve 7.
pub const HALF_LIP_GAP: f64 = 0.05;

/// The heights (cm) of the 28 curves: a monotone cubic (Fritsch–Carlson)
/// through the landmark curves of the layout, so that the curves between
/// are spaced smoothly and in order:
///
/// | curve | height |
/// |---|---|
/// | 1 | the bottom of the chin |
/// | 7, 8 | the lip line ∓ [`HALF_LIP_GAP`]; curves 9 and 10 then follow with gaps growing geometrically (ours) |
/// | 11 | the base of the nose |
/// | 18, 19, 20 | lower lids, midway between the lids, upper lids (means of both eyes) |
/// | 23, 26 | the brows' ends, the brows' tops |
/// | 28 | the top of the forehead, given or estimated |
///
/// Curve 19, across the eyes, is ours to place (the conventions name only
/// the eyes' curves): midway between the lids, not at the eyes' corners as
/// it was. A curve is level all round, so its gaps to 18 and 20 hold
/// across the bridge of the nose and the temples too, and uneven gaps bend
/// the surface there: on mediapipe-canonical the corners lie 4.1 mm above
/// the lower lids and 1.9 mm below the upper, and a sharp line of shading
/// ran across the whole face along curve 19. Midway, the gaps are 3.0 mm
/// each (james: 3.2 mm each, from 4.4 and 2.6), and the largest turn of
/// the normals from one mesh row to the next there fell from 7.9° to 5.5°
/// beside the eyes and from 3.6° to 2.6° across them; across the bridge of
/// the nose, where the canonical mesh bends at the nasion, it stays (7.6°
/// to 7.2°).
///
/// The estimate (ours): the facial thirds put the top of the forehead as
/// far above the brows' inner ends as they lie above the base of the nose;
/// but patch 9 then holds the brows' narrow gaps and the forehead's wide
/// ones, and its cubic `A_0` (eq. 3) through the four heights turns back, so
/// that the surface folds over itself above the brows. So curves 27 and 28
/// follow the brows' last gap growing geometrically, by at most
/// [`MAX_GROWTH`] a gap, which may put the estimated top below the thirds'
/// (see [`climbs_steadily`]). A given forehead top is kept as it is.
pub fn curve_heights(lm: &FaceLandmarks) -> Result<[f64; CURVES], ImportError> {
    let mean_y = |p: &[DVec3]| p.iter().map(|q| q.y).sum::<f64>() / p.len() as f64;
    let glabella = mean_y(&lm.brow_inner);
    let brow_tops = mean_y(&lm.brow_top);
    let thirds = glabella + (glabella - lm.subnasale.y);
    let heights = |forehead: f64| -> Result<[f64; CURVES], ImportError> {
        let anchors: [(usize, f64, &str); 10] = [
            (1, lm.chin.y, "the bottom of the chin"),
            (7, lm.lip_line.y - HALF_LIP_GAP, "the lip line"),
            (8, lm.lip_line.y + HALF_LIP_GAP, "the lip line"),
            (11, lm.subnasale.y, "the base of the nose"),
            (18, mean_y(&lm.lower_lid), "the lower lids"),
            (19, (mean_y(&lm.lower_lid) + mean_y(&lm.upper_lid)) / 2.0, "the middle of the eyes"),
            (20, mean_y(&lm.upper_lid), "the upper lids"),
            (23, mean_y(&[lm.brow_outer[0], lm.brow_outer[1], lm.brow_inner[0], lm.brow_inner[1]]), "the brows' ends"),
            (26, brow_tops, "the brows' tops"),
            (28, forehead, "the top of the forehead"),
        ];
        for w in anchors.windows(2) {
            if w[1].1 <= w[0].1 {
                return Err(ImportError::DegenerateLandmarks {
                    message: format!(
                        "{} (y = {:.2} cm) is not above {} (y = {:.2} cm), so curves {} and {} cannot climb the face",
                        w[1].2, w[1].1, w[0].2, w[0].1, w[0].0, w[1].0
                    ),
                });
            }
        }
        let xs: Vec<f64> = anchors.iter().map(|a| a.0 as f64).collect();
        let ys: Vec<f64> = anchors.iter().map(|a| a.1).collect();
        let mut h: [f64; CURVES] = std::array::from_fn(|k| monotone_cubic(&xs, &ys, (k + 1) as f64));
        // Above the lip line the gaps grow geometrically from the lip gap, so
        // that patch 3, which starts with the 1 mm gap, does not fold.
        let (y8, y11) = (h[7], h[10]);
        let r = growth_ratio(2.0 * HALF_LIP_GAP, 3, y11 - y8);
        let mut y = y8;
        for (k, gap) in (1..=2).map(|t| 2.0 * HALF_LIP_GAP * r.powi(t)).enumerate() {
            y += gap;
            h[8 + k] = y;
        }
        Ok(h)
    };
    let mut h = heights(lm.forehead_top.map_or(thirds, |p| p.y))?;
    // Above the brows, curves 27 and 28 follow with gaps growing
    // geometrically from the brows' last gap; without a given top, at most
    // by MAX_GROWTH per gap (so that patch 9 climbs steadily).
    let last = h[25] - h[24];
    let mut r = growth_ratio(last, 2, h[27] - h[25]);
    if lm.forehead_top.is_none() {
        r = r.min(MAX_GROWTH);
    }
    h[26] = h[25] + last * r;
    h[27] = h[26] + last * r * r;
    Ok(h)
}

/// The curves that leave the mouth's layout for the cheeks' beyond the
/// mouth's corners (see [`CurveHeights`]): 5 to 10, between the chin's
/// curve 4 and the nose's curve 11.
pub const CHEEK_CURVES: std::ops::RangeInclusive<usize> = 5..=10;
/// Over how many degrees, from the mouth's corner outwards, the curves
/// pass from the mouth's heights to the cheeks' (ours).
pub const CHEEK_BLEND_DEGREES: f64 = 25.0;

/// The height of every curve at every angle around the head's axis.
///
/// At the mouth the layout needs curves 7 and 8 about 1 mm apart on either
/// side of the lip line ([`curve_heights`]), with the gaps growing from it
/// above and below. Beyond the mouth's corners nothing on the face needs
/// that crowding, and the surface showed it: with the four curves of a
/// patch met at even steps of u, gaps of 4, 1 and 2 mm in a row bend it
/// sharply along the lip line out to the cheeks. So outside the corners
/// curves 5 to 10 ([`CHEEK_CURVES`]) pass to even steps between curves 4
/// and 11, over [`CHEEK_BLEND_DEGREES`] by a smoothstep (ours). Both
/// spacings climb, so every blend of them does: the curves stay in order.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveHeights {
    /// The heights at the mouth, [`curve_heights`].
    pub mouth: [f64; CURVES],
    /// The heights at the cheeks: curves 5 to 10 evenly between 4 and 11.
    pub cheeks: [f64; CURVES],
    /// The angles (degrees from straight ahead) of the mouth's right and left corners.
    pub corners: [f64; 2],
}

impl CurveHeights {
    pub fn new(lm: &FaceLandmarks) -> Result<Self, ImportError> {
        let mouth = curve_heights(lm)?;
        let (first, last) = (*CHEEK_CURVES.start() - 1, *CHEEK_CURVES.end() + 1);
        let mut cheeks = mouth;
        for j in CHEEK_CURVES {
            let t = (j - first) as f64 / (last - first) as f64;
            cheeks[j - 1] = mouth[first - 1] + t * (mouth[last - 1] - mouth[first - 1]);
        }
        Ok(Self { mouth, cheeks, corners: lm.mouth_corners.map(angle_of) })
    }

    /// The height of curve j (from 1) at `angle` degrees from straight
    /// ahead (negative towards the face's right, as `cut` turns).
    pub fn at(&self, j: usize, angle: f64) -> f64 {
        let t = beyond(angle, self.corners, CHEEK_BLEND_DEGREES);
        let blend = t * t * (3.0 - 2.0 * t);
        self.mouth[j - 1] + blend * (self.cheeks[j - 1] - self.mouth[j - 1])
    }
}

/// A landmark's angle around the head's vertical axis, in degrees from
/// straight ahead (either side positive).
pub fn angle_of(p: DVec3) -> f64 {
    p.x.abs().atan2(p.z).to_degrees()
}

/// How far `angle` (degrees, negative towards the face's right) lies
/// beyond its side's corner of `corners` (right, left), as a fraction of
/// `degrees`: 0 in front of the corner, 1 from `degrees` beyond it.
fn beyond(angle: f64, corners: [f64; 2], degrees: f64) -> f64 {
    let corner = corners[usize::from(angle > 0.0)];
    ((angle.abs() - corner) / degrees).clamp(0.0, 1.0)
}

/// The largest ratio of consecutive gaps that the layout uses where it may
/// choose: gaps `g, 2.5 g, 6.25 g` still climb steadily.
pub const MAX_GROWTH: f64 = 2.5;

/// The ratio r > 0 with `first (r + r² + … + r^n) = span`: the growth of
/// n gaps that follow a gap `first` geometrically and add up to `span`.
pub fn growth_ratio(first: f64, n: i32, span: f64) -> f64 {
    let sum = |r: f64| (1..=n).map(|t| first * r.powi(t)).sum::<f64>();
    let (mut lo, mut hi) = (1e-3_f64, 1e3_f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if sum(mid) < span {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// Whether the cubic through heights `y` at the u-knots 0, 1/3, 2/3, 1 (a
/// patch's `A_0`, eq. 3, along the midline) climbs all the way: its slope
/// on [0, 1] stays above a tenth of its mean slope, so that the patch
/// neither folds nor creases.
pub fn climbs_steadily(y: [f64; 4]) -> bool {
    // Newton's form in s = 3u: y = y0 + d1 s + d2 s(s−1)/2 + d3 s(s−1)(s−2)/6.
    let d1 = y[1] - y[0];
    let d2 = y[2] - 2.0 * y[1] + y[0];
    let d3 = y[3] - 3.0 * y[2] + 3.0 * y[1] - y[0];
    let slope = |s: f64| d1 + d2 * (2.0 * s - 1.0) / 2.0 + d3 * (3.0 * s * s - 6.0 * s + 2.0) / 6.0;
    let mut lowest = slope(0.0).min(slope(3.0));
    if d3 != 0.0 {
        let turn = 1.0 - d2 / d3;
        if (0.0..=3.0).contains(&turn) {
            lowest = lowest.min(slope(turn));
        }
    }
    lowest > 0.1 * (y[3] - y[0]) / 3.0
}

/// Which patches (from 1) of a face with these curve heights do not climb
/// steadily along the midline (see [`climbs_steadily`]): where its surface
/// may fold.
pub fn unsteady_patches(heights: &[f64; CURVES]) -> Vec<usize> {
    (0..9).filter(|&p| !climbs_steadily(std::array::from_fn(|k| heights[3 * p + k]))).map(|p| p + 1).collect()
}

/// The monotone piecewise cubic Hermite interpolant of Fritsch and Carlson
/// (1980) through `(xs, ys)`, at x: slopes are the harmonic means of the
/// neighbouring secants where those agree in sign, zero where they do not,
/// so that monotone data give a monotone curve.
pub fn monotone_cubic(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let secant = |k: usize| (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]);
    let slope = |k: usize| {
        if k == 0 {
            secant(0)
        } else if k == n - 1 {
            secant(n - 2)
        } else {
            let (a, b) = (secant(k - 1), secant(k));
            if a * b <= 0.0 {
                0.0
            } else {
                let (h0, h1) = (xs[k] - xs[k - 1], xs[k + 1] - xs[k]);
                let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                (w0 + w1) / (w0 / a + w1 / b)
            }
        }
    };
    let k = xs.windows(2).position(|w| x <= w[1]).unwrap_or(n - 2);
    let h = xs[k + 1] - xs[k];
    let t = (x - xs[k]) / h;
    let (t2, t3) = (t * t, t * t * t);
    ys[k] * (2.0 * t3 - 3.0 * t2 + 1.0)
        + slope(k) * h * (t3 - 2.0 * t2 + t)
        + ys[k + 1] * (-2.0 * t3 + 3.0 * t2)
        + slope(k + 1) * h * (t3 - t2)
}

/// Rays per degree when a curve is cut from the scan.
const RAYS_PER_DEGREE: usize = 4;

/// A curve's front as cut from the scan: each half from the midline point
/// outwards, the face's right half and its left half.
#[derive(Clone, Debug, PartialEq)]
pub struct Front {
    pub halves: [Vec<DVec3>; 2],
}

/// The front of the scan at height `y(angle)`: the outermost scan points on
/// rays from the vertical axis x = 0, z = 0, level at that height, at angles
/// (degrees) from straight ahead out to `edge_degrees` on each side (towards
/// the face's right, −x, negative, and its left). Where a ray misses the
/// scan, the curve cannot be cut: an error, unless `follow_mesh_edge`, when
/// the half ends at the last ray that hit (for scans that are masks of the
/// face, with no neck or sides).
pub fn cut(
    index: &ScanIndex,
    y: impl Fn(f64) -> f64,
    edge_degrees: f64,
    follow_mesh_edge: bool,
    curve: usize,
) -> Result<Front, ImportError> {
    let steps = (edge_degrees * RAYS_PER_DEGREE as f64).round() as usize;
    let far = 1000.0;
    let ray = |angle: f64| {
        let y = y(angle);
        let (s, c) = angle.to_radians().sin_cos();
        let outward = DVec3::new(s, 0.0, c);
        // A ray that grazes a shared edge can slip between its two
        // triangles; a nudge far below the scan's detail, up or sideways,
        // finds the surface.
        let side = DVec3::new(c, 0.0, -s);
        [(0.0, 0.0), (1e-7, 0.0), (-1e-7, 0.0), (0.0, 1e-7), (0.0, -1e-7), (1e-5, 0.0), (-1e-5, 0.0), (0.0, 1e-5)]
            .iter()
            .find_map(|&(dy, dx)| {
                index.first_hit(DVec3::new(0.0, y + dy, 0.0) + side * dx + outward * far, -outward, far)
            })
            .map(|hit| DVec3::new(hit.position.x, y, hit.position.z))
    };
    let half = |sign: f64| -> Result<Vec<DVec3>, ImportError> {
        let mut points = Vec::with_capacity(steps + 1);
        for k in 0..=steps {
            let angle = sign * k as f64 / RAYS_PER_DEGREE as f64;
            match ray(angle) {
                Some(p) => points.push(p),
                None if follow_mesh_edge && k > 0 => break,
                None => return Err(ImportError::Coverage { curve, y: y(angle), angle }),
            }
        }
        Ok(points)
    };
    Ok(Front { halves: [half(-1.0)?, half(1.0)?] })
}

impl Front {
    /// The front with x and z smoothed along it, through the midline from
    /// one half into the other, by a Gaussian in arc length whose standard
    /// deviation (cm) is `sigma(angle)` at each point (degrees from straight
    /// ahead, negative towards the face's right, as [`cut`] turns), but at
    /// most a third of the way to the nearer end, so that the window stays
    /// symmetric and the ends stay where they are (a one-sided window would
    /// pull them in). Where it is 0 the point is kept; y, the cut's height,
    /// is kept everywhere.
    pub fn smoothed(&self, sigma: impl Fn(f64) -> f64) -> Front {
        let [right, left] = &self.halves;
        let line: Vec<DVec3> = right.iter().rev().chain(&left[1..]).copied().collect();
        let s = arc_lengths(&line);
        let length = *s.last().expect("a front has points");
        let smooth: Vec<DVec3> = line
            .iter()
            .zip(&s)
            .map(|(&p, &at)| {
                let sigma = sigma(p.x.atan2(p.z).to_degrees()).min(at.min(length - at) / 3.0);
                if sigma <= 0.0 {
                    return p;
                }
                let (from, to) =
                    (s.partition_point(|&x| x < at - 3.0 * sigma), s.partition_point(|&x| x <= at + 3.0 * sigma));
                let (sum, weight) = (from..to).fold((DVec3::ZERO, 0.0), |(sum, weight), m| {
                    let w = (-0.5 * ((s[m] - at) / sigma).powi(2)).exp();
                    (sum + line[m] * w, weight + w)
                });
                let mean = sum / weight;
                DVec3::new(mean.x, p.y, mean.z)
            })
            .collect();
        let mid = right.len() - 1;
        Front { halves: [smooth[..=mid].iter().rev().copied().collect(), smooth[mid..].to_vec()] }
    }
}

/// How far the sides of the face are smoothed along each curve (cm, the
/// Gaussian's standard deviation; ours, by measurement on james and
/// mediapipe-canonical, see [`side_sigma`] and
/// [`ImportOptions::side_smoothing`](crate::import::ImportOptions::side_smoothing)).
pub const DEFAULT_SIDE_SMOOTHING: f64 = 1.0;
/// Over how many degrees beyond each eye's outer corner the side smoothing
/// grows from none to full.
pub const SIDE_BLEND_DEGREES: f64 = 15.0;

/// The side smoothing's standard deviation at `angle` (degrees, negative
/// towards the face's right): none in front of the eyes' outer corners (at
/// `corners`, degrees from straight ahead, right and left), `full` from
/// [`SIDE_BLEND_DEGREES`] beyond them, and linear between.
///
/// Beyond the eyes the points of a curve lie about 1.3 cm apart (the
/// layout spends points 5 to 19 on the eyes and the nose between), but the
/// head turns there from the face to its side within a few millimetres at
/// the temples: the curve between its points, a series in v, cuts up to
/// 2.6 mm inside or outside the scan, and by a different amount on each
/// curve, so the sides showed a band at every curve. Smoothed at the
/// points' own spacing, the turn is one the points can follow.
pub fn side_sigma(angle: f64, corners: [f64; 2], full: f64) -> f64 {
    full * beyond(angle, corners, SIDE_BLEND_DEGREES)
}

/// Where the points of one half of a curve lie along it: `tau[i − 1]` is
/// the arc-length fraction from the midline (0) to the edge (1) of point i
/// (i = 1..12 counted from the edge; point 12 is the midline).
pub type HalfLayout = [f64; 12];

/// The layout of a half through its anchors `(point i, |x|)`: each anchor's
/// point where the half first reaches that distance from the midline, and
/// evenly spaced in arc length between anchors, the midline and the edge.
pub fn half_layout(half: &[DVec3], anchors: &[(usize, f64)], curve: usize) -> Result<HalfLayout, ImportError> {
    let lengths = arc_lengths(half);
    let total = *lengths.last().expect("a half has points");
    let mut knots: Vec<(usize, f64)> = vec![(12, 0.0)];
    for &(i, x) in anchors {
        let k = half.iter().position(|p| p.x.abs() >= x).ok_or(ImportError::Coverage {
            curve,
            y: half[0].y,
            angle: f64::NAN,
        })?;
        let fraction = if k == 0 {
            0.0
        } else {
            let (a, b) = (half[k - 1].x.abs(), half[k].x.abs());
            let t = if b > a { (x - a) / (b - a) } else { 0.0 };
            (lengths[k - 1] + t * (lengths[k] - lengths[k - 1])) / total
        };
        knots.push((i, fraction));
    }
    knots.push((1, 1.0));
    knots.sort_by_key(|k| std::cmp::Reverse(k.0));
    // In the steps from the midline, 12 − i, both climb.
    let (steps, fractions): (Vec<f64>, Vec<f64>) = knots.iter().map(|&(i, f)| ((12 - i) as f64, f)).unzip();
    Ok(std::array::from_fn(|k| monotone_cubic(&steps, &fractions, (11 - k) as f64)))
}

/// The 23 points of a curve cut as `front`, laid out by its two halves'
/// layouts.
pub fn place_points(front: &Front, layout: [HalfLayout; 2]) -> FaceCurve {
    let [right, left] = &front.halves;
    let at = |half: &[DVec3], fraction: f64| {
        if half.len() < 2 {
            return half[0];
        }
        let lengths = arc_lengths(half);
        let target = fraction * lengths.last().expect("points");
        let k = lengths.partition_point(|&s| s < target).clamp(1, half.len() - 1);
        let t = (target - lengths[k - 1]) / (lengths[k] - lengths[k - 1]).max(f64::MIN_POSITIVE);
        half[k - 1].lerp(half[k], t.clamp(0.0, 1.0))
    };
    std::array::from_fn(|k| {
        let i = k + 1;
        if i <= 12 {
            at(right, layout[0][i - 1])
        } else {
            at(left, layout[1][POINTS - i])
        }
    })
}

/// Cumulative arc length along a polyline, starting at 0.
fn arc_lengths(points: &[DVec3]) -> Vec<f64> {
    let mut s = 0.0;
    std::iter::once(0.0)
        .chain(points.windows(2).map(|w| {
            s += (w[1] - w[0]).length();
            s
        }))
        .collect()
}

/// A band of curves whose point layout landmarks fix: `(first curve, last
/// curve, anchors `(point i, |x|)` of the face's right half, of its left half)`.
pub type Band = (usize, usize, [Vec<(usize, f64)>; 2]);

/// Where the brow band (curves 23–26) puts its points 5 and 10 (14 and 19
/// on the left): the conventions (§2) put the brows on points 5..10 and say
/// no more, so this is ours, and an option of the import.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BrowLayout {
    /// At the eyes' corners, as on the eye band (18–20): every point climbs
    /// from the eyes to the forehead straight, and points 5..10 lie on the
    /// brow, which reaches beyond them (on james the brow runs from point
    /// 3.4 to 10.8). The default, by measurement: with the brows' ends on 5
    /// and 10 instead, the brow reaches 1.7 cm further out than the eye on
    /// james, so within the 1.2 cm between the upper lid (20) and the brow
    /// (23) every point of the temple slid sideways up to 3.3 times as far
    /// as it climbed (at most 1.5 anywhere else), and the surface wrinkled
    /// across the temples and above the brows. Here the largest slide there
    /// is 1.5, the temples' wrinkles and the double groove above the brows
    /// are gone from the renders, and the fit to the scan is a little closer (normals' 95th percentile 23.0° → 22.3°,
    /// largest distance 3.5 → 2.9 mm).
    #[default]
    Eyes,
    /// At the brows' ends, the reading of the layout before this option.
    Ends,
}

impl BrowLayout {
    /// The landmarks the brow band's points 5 and 10 (19 and 14 on the
    /// left) are laid at, outer and inner, each `[right, left]`, and what
    /// they are.
    pub fn anchors(self, lm: &FaceLandmarks) -> ([DVec3; 2], [DVec3; 2], [&'static str; 2]) {
        match self {
            BrowLayout::Eyes => (lm.eye_outer, lm.eye_inner, ["eye's outer corner", "eye's inner corner"]),
            BrowLayout::Ends => (lm.brow_outer, lm.brow_inner, ["brow's outer end", "brow's inner end"]),
        }
    }
}

/// The bands of the layout: the mouth (curves 3–11, its corners on points
/// 6 and 18), the eyes (18–20, corners on 5, 10, 14, 19) and the brows
/// (23–26, on 5, 10, 14, 19 the eyes' corners or the brows' ends, as
/// `brows` says).
pub fn bands(lm: &FaceLandmarks, brows: BrowLayout) -> Vec<Band> {
    let pair = |f: &dyn Fn(usize) -> Vec<(usize, f64)>| [f(0), f(1)];
    let (outer, inner, _) = brows.anchors(lm);
    vec![
        (3, 11, pair(&|s| vec![(6, lm.mouth_corners[s].x.abs())])),
        (18, 20, pair(&|s| vec![(5, lm.eye_outer[s].x.abs()), (10, lm.eye_inner[s].x.abs())])),
        (23, 26, pair(&|s| vec![(5, outer[s].x.abs()), (10, inner[s].x.abs())])),
    ]
}

/// The layouts of all 28 curves: each band curve's own, and for the curves
/// between bands a blend of the nearest band curves' layouts, by a
/// smoothstep in the curve number (ours; beyond the outer bands, the
/// nearest band curve's). One weight for every point, so the points stay
/// in order.
pub fn layouts(fronts: &[Front], lm: &FaceLandmarks, brows: BrowLayout) -> Result<Vec<[HalfLayout; 2]>, ImportError> {
    let mut own: Vec<Option<[HalfLayout; 2]>> = vec![None; CURVES];
    for (first, last, anchors) in bands(lm, brows) {
        for j in first..=last {
            let [right, left] = &fronts[j - 1].halves;
            own[j - 1] = Some([half_layout(right, &anchors[0], j)?, half_layout(left, &anchors[1], j)?]);
        }
    }
    Ok((0..CURVES)
        .map(|k| {
            if let Some(layout) = own[k] {
                return layout;
            }
            let below = (0..k).rev().find(|&b| own[b].is_some());
            let above = (k + 1..CURVES).find(|&a| own[a].is_some());
            match (below, above) {
                (Some(b), Some(a)) => {
                    // A smoothstep, not a straight line, in the curve number:
                    // the points' places along the curves then change at
                    // no rate where a band begins or ends, so the lines of
                    // constant v do not kink there (a kink showed as a line
                    // across the face at curves 11, 18, 20 and 23).
                    let t = (k - b) as f64 / (a - b) as f64;
                    let t = t * t * (3.0 - 2.0 * t);
                    let (lb, la) = (own[b].expect("found"), own[a].expect("found"));
                    std::array::from_fn(|s| std::array::from_fn(|i| lb[s][i] + (la[s][i] - lb[s][i]) * t))
                }
                (Some(n), None) | (None, Some(n)) => own[n].expect("found"),
                (None, None) => unreachable!("the bands are not empty"),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::landmarks::tests::ljson;
    use crate::import::test_data::synthetic_ibug_on_head;
    use crate::import::LandmarkSet;

    fn landmarks() -> FaceLandmarks {
        let set = LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        set.face_landmarks(&set.frame(crate::import::Units::Centimetres).unwrap()).unwrap()
    }

    #[test]
    fn beyond_the_mouths_corners_curves_5_to_10_part_evenly_and_stay_in_order() {
        let h = CurveHeights::new(&landmarks()).unwrap();
        let [right, left] = h.corners;
        assert!(right > 5.0 && left > 5.0 && right < 60.0, "corner angles {:?}", h.corners);
        for j in 1..=CURVES {
            // At the mouth (and at its corners) the landmark heights.
            assert_eq!(h.at(j, 0.0), h.mouth[j - 1]);
            assert_eq!((h.at(j, -right), h.at(j, left)), (h.mouth[j - 1], h.mouth[j - 1]), "curve {j} at a corner");
            // Out on the cheeks, even steps from curve 4 to 11.
            let cheek = h.at(j, left + CHEEK_BLEND_DEGREES + 1.0);
            assert_eq!(cheek, h.cheeks[j - 1]);
            if !CHEEK_CURVES.contains(&j) {
                assert_eq!(cheek, h.mouth[j - 1], "curve {j} is level all round");
            }
        }
        let steps: Vec<f64> = (4..=10).map(|j| h.cheeks[j] - h.cheeks[j - 1]).collect();
        assert!(steps.iter().all(|s| (s - steps[0]).abs() < 1e-12), "even steps: {steps:?}");
        // In order at every angle, on either side.
        for k in -80..=80 {
            let angle = k as f64;
            for j in 2..=CURVES {
                assert!(h.at(j, angle) > h.at(j - 1, angle), "curves {} and {j} at {angle}°", j - 1);
            }
        }
        // The lip gap stays 1 mm at the mouth and opens on the cheeks.
        let gap = |angle: f64| h.at(8, angle) - h.at(7, angle);
        assert!((gap(0.0) - 2.0 * HALF_LIP_GAP).abs() < 1e-12 && gap(70.0) > 3.0 * gap(0.0));
    }

    #[test]
    fn the_monotone_cubic_passes_through_its_data_and_stays_in_order() {
        let xs = [1.0, 7.0, 8.0, 11.0, 28.0];
        let ys = [-12.0, -6.05, -5.95, -4.5, 8.0];
        for (x, y) in xs.iter().zip(ys) {
            assert!((monotone_cubic(&xs, &ys, *x) - y).abs() < 1e-12);
        }
        let mut last = f64::NEG_INFINITY;
        for k in 0..=270 {
            let y = monotone_cubic(&xs, &ys, 1.0 + k as f64 / 10.0);
            assert!(y > last, "not increasing at {}", 1.0 + k as f64 / 10.0);
            last = y;
        }
        // Hand-worked: halfway between two points with equal secants the
        // curve is the straight line.
        assert!((monotone_cubic(&[0.0, 1.0, 2.0], &[0.0, 2.0, 4.0], 0.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn growth_ratios_add_up() {
        let r = growth_ratio(0.1, 3, 1.96);
        assert!((0.1 * (r + r * r + r * r * r) - 1.96).abs() < 1e-9, "{r}");
        assert!((growth_ratio(1.0, 2, 2.0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn steady_climbs_and_folds_are_told_apart() {
        assert!(climbs_steadily([0.0, 1.0, 2.0, 3.0]));
        assert!(climbs_steadily([0.0, 0.1, 0.25, 0.45]), "gently growing gaps");
        // Hand-worked: (0, 0.38, 2.71, 6.25) has slope d1 − d2/2 − d3/3 =
        // 0.38 − 0.975 + 0.247 < 0 at u = 0: the surface turns back.
        assert!(!climbs_steadily([0.0, 0.38, 2.71, 6.25]));
        assert!(!climbs_steadily([0.0, 1.0, 1.0, 2.0]), "a flat step creases");
    }

    #[test]
    fn a_half_layout_puts_its_anchor_where_the_half_reaches_its_distance() {
        // A straight half from the midline out to x = 6, in 61 steps.
        let half: Vec<DVec3> = (0..=60).map(|k| DVec3::new(-0.1 * k as f64, 0.0, 5.0)).collect();
        let tau = half_layout(&half, &[(6, 2.5)], 5).unwrap();
        assert!((tau[5] - 2.5 / 6.0).abs() < 1e-12, "point 6 at x = 2.5: {}", tau[5]);
        assert_eq!((tau[11], tau[0]), (0.0, 1.0));
        // Between the anchors, the monotone cubic through (steps from the
        // midline, fraction) = (0, 0), (6, 2.5/6), (11, 1): at 3 steps (point
        // 9), by hand, 6 (m0 / 8 − m1 / 8) + (2.5/6) / 2 with the slopes
        // m0 = 0.069444 (the first secant) and m1 = 33 / (16 / 0.069444 + 17 / 0.116667).
        assert!((tau[8] - 0.194612).abs() < 1e-6, "point 9: {}", tau[8]);
        // The gaps change gradually, not at once at the anchor.
        let gaps: Vec<f64> = tau.windows(2).map(|w| w[0] - w[1]).collect();
        assert!(gaps.iter().all(|&g| g > 0.0), "{gaps:?}");
        assert!(gaps.windows(2).all(|g| (g[0] / g[1]).max(g[1] / g[0]) < 1.35), "{gaps:?}");
        assert!(matches!(half_layout(&half, &[(6, 7.0)], 5), Err(ImportError::Coverage { curve: 5, .. })));
    }
}
