//! Importing a textured scan as a face model (native only, feature `import`).
//!
//! The steps: read the scan ([`Scan`]) and its landmarks ([`LandmarkSet`]);
//! find the rigid [`Frame`] that puts the face in the conventions' frame
//! (midline at x = 0, +y up, +z forward, centimetres); smooth the scan
//! ([`Scan::smoothed`]); then lay the 28 curves out so that each feature
//! falls on its curve and point, cut them from the scan, smooth the face's
//! sides along them ([`side_sigma`]), place their points, and bake the
//! texture in the (U, V) domain. The fit is measured against the scan as
//! given.

mod bake;
mod index;
mod landmarks;
mod layout;
mod paint;
mod scan;
#[cfg(test)]
pub(crate) mod test_data;

use std::path::PathBuf;

use glam::DVec3;

use crate::face::{self, Anatomy, Eye, FaceMesher, FaceModel, ModelMeta};
use crate::pde::{MeshOptions, SolveError, SolverOptions};

pub use bake::{
    bake, iris_colours, lids_over_eyes, mouth_strip, patch_at, texel_uv, DEFAULT_TEXTURE_SIZE, MOUTH_INTERIOR,
};
pub use index::{ScanIndex, ScanPoint};
pub use landmarks::{
    FaceLandmarks, Frame, IbugGroups, LandmarkSet, Units, MAX_LANDMARK_BYTES, OPTIONAL_NAMES, REQUIRED_NAMES,
};
pub use layout::{
    climbs_steadily, curve_heights, monotone_cubic, side_sigma, unsteady_patches, BrowLayout, CurveHeights,
    CHEEK_BLEND_DEGREES, CHEEK_CURVES, DEFAULT_SIDE_SMOOTHING, HALF_LIP_GAP, SIDE_BLEND_DEGREES,
};
pub use paint::{paint, Palette, DEFAULT_PALETTE, SOFT};
pub use scan::{Scan, TAUBIN_LAMBDA, TAUBIN_MU};

/// Why an import failed. Each names the input at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ImportError {
    #[error("cannot read the mesh {}: {message}", path.display())]
    Mesh { path: PathBuf, message: String },
    #[error("the mesh {} has no texture coordinates (vt); a scan needs them to carry its texture", path.display())]
    NoTextureCoordinates { path: PathBuf },
    #[error("the mesh {} has no triangles", path.display())]
    EmptyMesh { path: PathBuf },
    #[error("the landmarks {} are unusable: {message}", path.display())]
    Landmarks { path: PathBuf, message: String },
    #[error("the landmarks {} lack the point {name:?}", path.display())]
    MissingLandmark { path: PathBuf, name: String },
    #[error("the landmarks do not fix a frame: {message}")]
    DegenerateLandmarks { message: String },
    #[error("{message}")]
    Units { message: String },
    #[error("the scan does not cover curve {curve} (y = {y:.2} cm) at {angle}° from straight ahead: the mesh must cover the face from chin to forehead and out to the edge angle")]
    Coverage { curve: usize, y: f64, angle: f64 },
    #[error("{message}")]
    Options { message: String },
}

/// Default angle, from straight ahead, of the face's edge points (1 and 23).
pub const DEFAULT_EDGE_DEGREES: f64 = 80.0;
/// Default rounds of Taubin smoothing of a scan before the curves are cut
/// from it (ours, by measurement). james is a mesh of 6 393 vertices with
/// edges of 4.4 mm (median): coarser than the curves' 2.6 to 4 mm spacing
/// about the eyes, so a curve cut through its flat facets kinks at every
/// edge it crosses, and neighbouring curves kink differently; the surface
/// through them showed it as bands. 20 rounds take the facets out: the
/// bands' measure (`Mesh::bands`, 95th percentile) falls from 2.7° to 2.0°
/// on james, for 0.1 mm more mean distance to the scan as given.
/// (mediapipe-canonical, 468 vertices, whose lips are a few triangles
/// tall, is rebuilt with 5: 20 flatten its lips.)
pub const DEFAULT_SCAN_SMOOTHING: usize = 20;
/// The most rounds of scan smoothing an import takes: by then a scan's
/// shape, not only its facets, is going.
pub const MAX_SCAN_SMOOTHING: usize = 1000;
/// The most side smoothing an import takes (cm).
pub const MAX_SIDE_SMOOTHING: f64 = 5.0;
/// How far behind the rearmost face point the mirror plane is put (cm).
pub const MIRROR_GAP: f64 = 0.5;
/// Steps per centimetre that every number of an imported model is rounded
/// to: 10 µm, ten times finer than a structured-light scan resolves
/// (about 0.1 mm), so that a model file writes each coordinate in a few
/// digits (james's file: 39 KB at 17 digits, 20 KB at 0.1 µm, 16 KB at
/// 10 µm; the built-in model is in the widget's first load, where 10 µm
/// saved 1.7 KB gzipped against 0.1 µm).
pub const MODEL_STEPS_PER_CM: f64 = 1e3;

/// `x` rounded to a whole number of [`MODEL_STEPS_PER_CM`]: the f64
/// nearest `n / 10³` (a division by an exact 10³, so that it writes as
/// its short decimal).
pub fn rounded(x: f64) -> f64 {
    (x * MODEL_STEPS_PER_CM).round() / MODEL_STEPS_PER_CM
}

/// `p` rounded to [`MODEL_STEPS_PER_CM`].
fn rounded_point(p: DVec3) -> DVec3 {
    DVec3::new(rounded(p.x), rounded(p.y), rounded(p.z))
}

/// The anatomy of an imported face (issue 31): placed from its curves,
/// which follow the landmark layout ([`Anatomy::placed`]), then each eye
/// placed from its own landmarks: its corners, and its front where the scan
/// lies nearest the centre of its corners and lids. Every number rounded
/// to [`MODEL_STEPS_PER_CM`]; the irises keep the placed colour until
/// [`iris_colours`] samples the photograph.
pub fn anatomy_of(model: &FaceModel, lm: &FaceLandmarks, index: &ScanIndex) -> Anatomy {
    let mut anatomy = Anatomy::placed(model);
    let radius = Eye::radius_for(lm.eye_outer[0].distance(lm.eye_inner[0]), lm.eye_outer[1].distance(lm.eye_inner[1]));
    for (k, eye) in anatomy.eyes.iter_mut().enumerate() {
        let centre = (lm.eye_outer[k] + lm.eye_inner[k] + lm.upper_lid[k] + lm.lower_lid[k]) / 4.0;
        let front = index.nearest(centre).position;
        *eye = Eye::placed(lm.eye_outer[k], lm.eye_inner[k], front, radius, eye.iris_colour);
    }
    round_anatomy(&mut anatomy);
    anatomy
}

/// Every length and place of `anatomy` rounded to [`MODEL_STEPS_PER_CM`] (a
/// gaze kept a unit vector; colours to 0.001).
pub fn round_anatomy(anatomy: &mut Anatomy) {
    for eye in &mut anatomy.eyes {
        eye.centre = rounded_point(eye.centre);
        eye.radius = rounded(eye.radius);
        eye.iris_radius = rounded(eye.iris_radius);
        eye.iris_colour = eye.iris_colour.map(|c| (c * 1000.0).round() / 1000.0);
    }
    let m = &mut anatomy.mouth;
    for arch in [&mut m.upper_teeth, &mut m.lower_teeth] {
        arch.edge = rounded_point(arch.edge);
        (arch.half_width, arch.depth, arch.height) =
            (rounded(arch.half_width), rounded(arch.depth), rounded(arch.height));
    }
    m.jaw_hinge = rounded_point(m.jaw_hinge);
}

/// Options of an import, with their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// The scan's units. Default centimetres.
    pub units: Units,
    /// The angle (degrees) from straight ahead, around the head's vertical
    /// axis, of the face's edges. Default [`DEFAULT_EDGE_DEGREES`].
    pub edge_degrees: f64,
    /// Whether a curve may end where the scan does, short of the edge angle
    /// (for scans that are masks of the face). Default false: such a scan is
    /// refused, since the face would then lose its sides.
    pub follow_mesh_edge: bool,
    /// Rounds of Taubin smoothing of the scan before the curves are cut
    /// from it ([`Scan::smoothed`]). Default [`DEFAULT_SCAN_SMOOTHING`]; 0
    /// cuts the scan as given.
    pub scan_smoothing: usize,
    /// How far the face's sides, beyond the eyes' outer corners, are
    /// smoothed along each curve before its points are placed (cm; see
    /// [`side_sigma`]). Default [`DEFAULT_SIDE_SMOOTHING`]; 0 keeps
    /// them as cut.
    pub side_smoothing: f64,
    /// Where the brow curves (23–26) put their points 5 and 10: at the
    /// eyes' corners or the brows' ends. Default [`BrowLayout::Eyes`].
    pub brow_layout: BrowLayout,
    /// The model's metadata.
    pub meta: ModelMeta,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            units: Units::Centimetres,
            edge_degrees: DEFAULT_EDGE_DEGREES,
            follow_mesh_edge: false,
            scan_smoothing: DEFAULT_SCAN_SMOOTHING,
            side_smoothing: DEFAULT_SIDE_SMOOTHING,
            brow_layout: BrowLayout::default(),
            meta: ModelMeta::default(),
        }
    }
}

/// How far the PDE surface lies from the scan (cm), and how far its normals
/// turn from the scan's own at the nearest scan point (degrees), over the
/// mesh points between the face's edge points, at the default mesh options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitReport {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
    /// The median angle between the mesh's normal and the scan's.
    pub normal_p50: f64,
    /// Its 95th percentile.
    pub normal_p95: f64,
    pub points: usize,
}

impl std::fmt::Display for FitReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "PDE surface to scan over {} mesh points: mean {:.3} cm, 95th percentile {:.3} cm, max {:.3} cm; \
             normals to the scan's: median {:.1}°, 95th percentile {:.1}°",
            self.points, self.mean, self.p95, self.max, self.normal_p50, self.normal_p95
        )
    }
}

/// A scan made into a face model.
#[derive(Clone, Debug)]
pub struct ImportedFace {
    pub model: FaceModel,
    /// The landmarks in the model's frame.
    pub landmarks: FaceLandmarks,
    /// The frame the scan was moved into.
    pub frame: Frame,
    /// The scan as the curves were cut from it: moved into the model's
    /// frame and units, and smoothed ([`ImportOptions::scan_smoothing`]);
    /// the texture is baked from it, so that the texels follow the surface
    /// the curves were cut from.
    pub scan: Scan,
    pub fit: FitReport,
}

/// Makes a face model of `scan` with its `landmarks` (see the module docs).
pub fn import_face(scan: &Scan, landmarks: &LandmarkSet, options: &ImportOptions) -> Result<ImportedFace, ImportError> {
    if !(options.edge_degrees > 10.0 && options.edge_degrees < 120.0) {
        return Err(ImportError::Options {
            message: format!("the edge angle {}° is not between 10° and 120°", options.edge_degrees),
        });
    }
    if !(0.0..=MAX_SIDE_SMOOTHING).contains(&options.side_smoothing) {
        return Err(ImportError::Options {
            message: format!(
                "the side smoothing {} cm is not between 0 and {MAX_SIDE_SMOOTHING} cm",
                options.side_smoothing
            ),
        });
    }
    if options.scan_smoothing > MAX_SCAN_SMOOTHING {
        return Err(ImportError::Options {
            message: format!("{} rounds of scan smoothing are more than {MAX_SCAN_SMOOTHING}", options.scan_smoothing),
        });
    }
    let frame = landmarks.frame(options.units)?;
    let lm = landmarks.face_landmarks(&frame)?;
    let scan = scan.map_positions(|p| frame.apply(p));
    let cut_scan = scan.smoothed(options.scan_smoothing);
    let (model, fit) = {
        let index = ScanIndex::new(&scan);
        // Unsmoothed, the scan the curves are cut from is the scan as given.
        let smoothed_index = (options.scan_smoothing > 0).then(|| ScanIndex::new(&cut_scan));
        let cut_index = smoothed_index.as_ref().unwrap_or(&index);
        let heights = layout::CurveHeights::new(&lm)?;
        let fronts = (1..=face::CURVES)
            .map(|j| layout::cut(cut_index, |a| heights.at(j, a), options.edge_degrees, options.follow_mesh_edge, j))
            .collect::<Result<Vec<_>, _>>()?;
        let corners = lm.eye_outer.map(layout::angle_of);
        let fronts: Vec<_> =
            fronts.iter().map(|f| f.smoothed(|a| layout::side_sigma(a, corners, options.side_smoothing))).collect();
        let layouts = layout::layouts(&fronts, &lm, options.brow_layout)?;
        let curves: Vec<face::FaceCurve> =
            fronts.iter().zip(layouts).map(|(front, l)| layout::place_points(front, l).map(rounded_point)).collect();
        let rearmost = curves.iter().flatten().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let invalid = |e| ImportError::Options { message: format!("the cut curves do not make a valid model: {e}") };
        let model = FaceModel::new(options.meta.clone(), rounded(rearmost - MIRROR_GAP), curves).map_err(invalid)?;
        let anatomy = anatomy_of(&model, &lm, &index);
        let model = model.with_anatomy(anatomy).map_err(invalid)?;
        let fit = fit_report(&model, &index, &SolverOptions::default()).expect("the default options are valid");
        (model, fit)
    };
    Ok(ImportedFace { model, landmarks: lm, frame, scan: cut_scan, fit })
}

/// Where `model` departs from the landmark layout (conventions §2) of `lm`
/// (both in the model's frame): one message per feature that is not on its
/// curve (heights to half a step of [`MODEL_STEPS_PER_CM`], to which an
/// import rounds; the lip line strictly between curves 7 and 8)
/// or not on its point (within half the spacing of the points beside it,
/// the ±½ index of the conventions), the brows' points as `brows` lays them
/// out (with [`BrowLayout::Eyes`], points 5 and 10 of curve 23 at the eyes'
/// corners and on the brow, between its ends). Empty when the model follows
/// it.
pub fn layout_check(model: &FaceModel, lm: &FaceLandmarks, brows: BrowLayout) -> Vec<String> {
    let mut found = Vec::new();
    let y = |j: usize| model.point(j, face::MIDLINE_POINT).y;
    let mean_y = |p: [DVec3; 2]| (p[0].y + p[1].y) / 2.0;
    for (j, want, what) in [
        (1, lm.chin.y, "the bottom of the chin"),
        (11, lm.subnasale.y, "the base of the nose"),
        (18, mean_y(lm.lower_lid), "the lower lids"),
        (20, mean_y(lm.upper_lid), "the upper lids"),
    ] {
        if (y(j) - want).abs() > 0.5 / MODEL_STEPS_PER_CM + 1e-9 {
            found.push(format!("{what} (y = {want:.3}) is not on curve {j} (y = {:.3})", y(j)));
        }
    }
    if !(y(7) < lm.lip_line.y && lm.lip_line.y < y(8)) {
        found.push(format!("the lip line (y = {:.3}) is not between curves 7 and 8", lm.lip_line.y));
    }
    let half_step = |j: usize, i: usize| (model.point(j, i + 1) - model.point(j, i - 1)).length() / 4.0;
    let mut on_point = |j: usize, i: usize, x: f64, what: &str| {
        let got = model.point(j, i).x;
        if (got - x).abs() > half_step(j, i) {
            found.push(format!("{what} (x = {x:.3}) is not at point {i} of curve {j} (x = {got:.3})"));
        }
    };
    for j in [7, 8] {
        on_point(j, 6, lm.mouth_corners[0].x, "the right mouth corner");
        on_point(j, 18, lm.mouth_corners[1].x, "the left mouth corner");
    }
    for (j, i, x, what) in [
        (19, 5, lm.eye_outer[0].x, "the right eye's outer corner"),
        (19, 10, lm.eye_inner[0].x, "the right eye's inner corner"),
        (19, 14, lm.eye_inner[1].x, "the left eye's inner corner"),
        (19, 19, lm.eye_outer[1].x, "the left eye's outer corner"),
    ] {
        on_point(j, i, x, what);
    }
    // The brow band's points where its layout puts them (layout::bands).
    let (outer, inner, [outer_is, inner_is]) = brows.anchors(lm);
    for (i, x, side, what) in [
        (5, outer[0].x, "right", outer_is),
        (10, inner[0].x, "right", inner_is),
        (14, inner[1].x, "left", inner_is),
        (19, outer[1].x, "left", outer_is),
    ] {
        on_point(23, i, x, &format!("the {side} {what}"));
    }
    // Points 5..10 (14..19) on the brow: within its ends, to the half step.
    for (s, points) in [(0, [5, 10]), (1, [19, 14])] {
        let (outer, inner) = (lm.brow_outer[s].x.abs(), lm.brow_inner[s].x.abs());
        for i in points {
            let x = model.point(23, i).x.abs();
            if x > outer + half_step(23, i) || x < inner - half_step(23, i) {
                found.push(format!(
                    "point {i} of curve 23 (|x| = {x:.3}) is not on the brow, between |x| = {inner:.3} and {outer:.3}"
                ));
            }
        }
    }
    found
}

/// Distances from the mesh of `model` (these solver options, the default
/// mesh options) to the scan, and the angles between its normals and the
/// scan's at the nearest scan point, over the points between the edge
/// points (v from point 1's to point 23's), where the surface stands for
/// the scan; outside them it bends towards the mirror. The scan's normals
/// take the sign that agrees with most of the mesh's (a scan may wind its
/// triangles either way).
pub fn fit_report(model: &FaceModel, index: &ScanIndex, options: &SolverOptions) -> Result<FitReport, SolveError> {
    let grid = MeshOptions::default();
    let mesh = FaceMesher::new(options, &grid)?.mesh(model)?;
    let v_edge = std::f64::consts::PI / face::SAMPLES as f64;
    let (mut d, mut cosines): (Vec<f64>, Vec<f64>) = (0..grid.nv)
        .filter(|&j| (v_edge..=std::f64::consts::PI - v_edge).contains(&grid.v_at(j)))
        .flat_map(|j| (0..mesh.rows()).map(move |r| r * grid.nv + j))
        .map(|k| {
            let p = DVec3::from_array(mesh.positions()[k].map(f64::from));
            let n = DVec3::from_array(mesh.normals()[k].map(f64::from));
            let near = index.nearest(p);
            ((near.position - p).length(), near.normal.dot(n))
        })
        .unzip();
    let sign = if cosines.iter().sum::<f64>() < 0.0 { -1.0 } else { 1.0 };
    let mut angles: Vec<f64> = cosines.drain(..).map(|c| (sign * c).clamp(-1.0, 1.0).acos().to_degrees()).collect();
    d.sort_by(f64::total_cmp);
    angles.sort_by(f64::total_cmp);
    let n = d.len();
    let at = |v: &[f64], q: usize| v[(n * q / 100).min(n - 1)];
    Ok(FitReport {
        mean: d.iter().sum::<f64>() / n as f64,
        p95: at(&d, 95),
        max: d[n - 1],
        normal_p50: at(&angles, 50),
        normal_p95: at(&angles, 95),
        points: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::landmarks::tests::ljson;
    use crate::import::test_data::{synthetic_ibug_on_head, synthetic_scan};

    fn imported() -> ImportedFace {
        let landmarks = LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        import_face(&synthetic_scan(), &landmarks, &ImportOptions::default()).unwrap()
    }

    #[test]
    fn each_landmark_lands_on_its_layout_index() {
        let f = imported();
        assert_eq!(layout_check(&f.model, &f.landmarks, BrowLayout::Eyes), Vec::<String>::new());
        assert!(f.model.point(15, 12).x.abs() < 1e-9, "point 12 on the midline");
    }

    #[test]
    fn the_brow_band_lays_out_as_asked() {
        let landmarks = LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        for (brows, other) in [(BrowLayout::Eyes, BrowLayout::Ends), (BrowLayout::Ends, BrowLayout::Eyes)] {
            let options = ImportOptions { brow_layout: brows, ..ImportOptions::default() };
            let f = import_face(&synthetic_scan(), &landmarks, &options).unwrap();
            assert_eq!(layout_check(&f.model, &f.landmarks, brows), Vec::<String>::new(), "{brows:?}");
            // The synthetic brows reach 5 mm past the eyes' outer corners
            // (their inner ends are within half a step of the eyes'), so the
            // other layout's check finds both outer points off.
            let found = layout_check(&f.model, &f.landmarks, other);
            assert_eq!(found.iter().filter(|m| m.contains("outer")).count(), 2, "{brows:?} as {other:?}: {found:?}");
            if brows == BrowLayout::Eyes {
                // Points 5 and 10 of every brow curve straight above the
                // eye's corners, as on the upper lid (curve 20).
                for j in 23..=26 {
                    for i in [5, 10, 14, 19] {
                        let (x, lid) = (f.model.point(j, i).x, f.model.point(20, i).x);
                        assert!((x - lid).abs() < 0.02, "curve {j} point {i}: x = {x}, on the lid {lid}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_layout_check_finds_a_misplaced_feature() {
        let f = imported();
        let mut lm = f.landmarks.clone();
        lm.mouth_corners[0].x -= 1.0;
        lm.subnasale.y += 0.5;
        let found = layout_check(&f.model, &lm, BrowLayout::Eyes);
        assert_eq!(found.len(), 3, "{found:?}");
        assert!(found.iter().any(|m| m.contains("base of the nose")), "{found:?}");
    }

    #[test]
    fn the_surface_stays_close_to_the_scan() {
        let fit = imported().fit;
        assert!(fit.mean < 0.05 && fit.p95 < 0.15 && fit.max < 0.5, "{fit}");
        assert!(fit.normal_p50 < 5.0 && fit.normal_p95 < 20.0, "{fit}");
    }

    #[test]
    fn a_scan_that_does_not_reach_the_forehead_is_refused() {
        let full = synthetic_scan();
        // Keep only the triangles below y = 0: the eyes and up are missing.
        let kept: Vec<[u32; 3]> = full
            .triangles()
            .iter()
            .copied()
            .filter(|t| t.iter().all(|&i| full.positions()[i as usize].y < 0.0))
            .collect();
        let short =
            Scan::new(full.positions().to_vec(), full.uvs().to_vec(), kept, None, std::path::Path::new("short"))
                .unwrap();
        let landmarks = LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        let err = import_face(&short, &landmarks, &ImportOptions::default()).unwrap_err();
        assert!(matches!(err, ImportError::Coverage { .. }), "{err}");
    }
}
