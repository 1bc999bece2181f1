//! Importing a textured scan as a face model (native only, feature `import`).
//!
//! The steps: read the scan ([`Scan`]) and its landmarks ([`LandmarkSet`]);
//! find the rigid [`Frame`] that puts the face in the conventions' frame
//! (midline at x = 0, +y up, +z forward, centimetres); then lay the 28 curves
//! out so that each feature falls on its curve and point, cut them from the
//! scan, and bake the texture in the (U, V) domain (the next steps of issue 3).

mod index;
mod landmarks;
mod layout;
mod scan;
#[cfg(test)]
pub(crate) mod test_data;

use std::path::PathBuf;

use glam::DVec3;

use crate::face::{self, FaceMesher, FaceModel, ModelMeta};
use crate::pde::{MeshOptions, SolverOptions};

pub use index::{ScanIndex, ScanPoint};
pub use landmarks::{
    FaceLandmarks, Frame, IbugGroups, LandmarkSet, Units, OPTIONAL_NAMES, REQUIRED_NAMES,
};
pub use layout::{climbs_steadily, curve_heights, monotone_cubic, unsteady_patches, HALF_LIP_GAP};
pub use scan::Scan;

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
/// How far behind the rearmost face point the mirror plane is put (cm).
pub const MIRROR_GAP: f64 = 0.5;

/// Options of an import, with their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// The scan's units. Default centimetres.
    pub units: Units,
    /// The angle (degrees) from straight ahead, around the head's vertical
    /// axis, of the face's edges. Default [`DEFAULT_EDGE_DEGREES`].
    pub edge_degrees: f64,
    /// The model's metadata.
    pub meta: ModelMeta,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            units: Units::Centimetres,
            edge_degrees: DEFAULT_EDGE_DEGREES,
            meta: ModelMeta::default(),
        }
    }
}

/// How far the PDE surface lies from the scan (cm), over the mesh points
/// between the face's edge points, at the default solver and mesh options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitReport {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
    pub points: usize,
}

impl std::fmt::Display for FitReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "PDE surface to scan over {} mesh points: mean {:.3} cm, 95th percentile {:.3} cm, max {:.3} cm",
            self.points, self.mean, self.p95, self.max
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
    /// The scan, moved into the model's frame and units.
    pub scan: Scan,
    pub fit: FitReport,
}

/// Makes a face model of `scan` with its `landmarks` (see the module docs).
pub fn import_face(
    scan: &Scan,
    landmarks: &LandmarkSet,
    options: &ImportOptions,
) -> Result<ImportedFace, ImportError> {
    if !(options.edge_degrees > 10.0 && options.edge_degrees < 120.0) {
        return Err(ImportError::Options {
            message: format!(
                "the edge angle {}° is not between 10° and 120°",
                options.edge_degrees
            ),
        });
    }
    let frame = landmarks.frame(options.units)?;
    let lm = landmarks.face_landmarks(&frame)?;
    let scan = scan.map_positions(|p| frame.apply(p));
    let (model, fit) =
        {
            let index = ScanIndex::new(&scan);
            let heights = layout::curve_heights(&lm)?;
            let fronts = heights
                .iter()
                .enumerate()
                .map(|(k, &y)| layout::cut(&index, y, options.edge_degrees, k + 1))
                .collect::<Result<Vec<_>, _>>()?;
            let layouts = layout::layouts(&fronts, &lm)?;
            let curves: Vec<_> = fronts
                .iter()
                .zip(layouts)
                .map(|(front, l)| layout::place_points(front, l))
                .collect();
            let rearmost = curves
                .iter()
                .flatten()
                .map(|p| p.z)
                .fold(f64::INFINITY, f64::min);
            let model = FaceModel::new(options.meta.clone(), rearmost - MIRROR_GAP, curves)
                .map_err(|e| ImportError::Options {
                    message: format!("the cut curves do not make a valid model: {e}"),
                })?;
            let fit = fit_report(&model, &index);
            (model, fit)
        };
    Ok(ImportedFace {
        model,
        landmarks: lm,
        frame,
        scan,
        fit,
    })
}

/// Distances from the default mesh of `model` to the scan, over the points
/// between the edge points (v from point 1's to point 23's), where the
/// surface stands for the scan; outside them it bends towards the mirror.
fn fit_report(model: &FaceModel, index: &ScanIndex) -> FitReport {
    let options = MeshOptions::default();
    let mesh = FaceMesher::new(&SolverOptions::default(), &options)
        .and_then(|mut m| m.mesh(model))
        .expect("the default options are valid");
    let v_edge = std::f64::consts::PI / face::SAMPLES as f64;
    let mut d: Vec<f64> = (0..options.nv)
        .filter(|&j| (v_edge..=std::f64::consts::PI - v_edge).contains(&options.v_at(j)))
        .flat_map(|j| (0..mesh.rows()).map(move |r| r * options.nv + j))
        .map(|k| {
            let p = DVec3::from_array(mesh.positions()[k].map(f64::from));
            (index.nearest(p).position - p).length()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    let n = d.len();
    FitReport {
        mean: d.iter().sum::<f64>() / n as f64,
        p95: d[(n * 95 / 100).min(n - 1)],
        max: d[n - 1],
        points: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::landmarks::tests::ljson;
    use crate::import::test_data::{synthetic_ibug_on_head, synthetic_scan};

    fn imported() -> ImportedFace {
        let landmarks =
            LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        import_face(&synthetic_scan(), &landmarks, &ImportOptions::default()).unwrap()
    }

    #[test]
    fn each_landmark_lands_on_its_layout_index() {
        let f = imported();
        let (m, lm) = (&f.model, &f.landmarks);
        let y = |j: usize| m.point(j, 12).y;
        assert!((y(1) - lm.chin.y).abs() < 1e-9, "chin on curve 1");
        assert!(
            y(7) < lm.lip_line.y && lm.lip_line.y < y(8),
            "lip line between curves 7 and 8"
        );
        assert!(
            (y(8) - y(7) - 0.1).abs() < 1e-9,
            "curve 8 is 1 mm above curve 7"
        );
        assert!(
            (y(11) - lm.subnasale.y).abs() < 1e-9,
            "subnasale on curve 11"
        );
        assert!(
            (y(18) - (lm.lower_lid[0].y + lm.lower_lid[1].y) / 2.0).abs() < 1e-9,
            "lower lids on 18"
        );
        assert!(
            (y(20) - (lm.upper_lid[0].y + lm.upper_lid[1].y) / 2.0).abs() < 1e-9,
            "upper lids on 20"
        );
        // Points: half a point's spacing is the tolerance (±½ index).
        let half_step = |j: usize, i: usize| (m.point(j, i + 1) - m.point(j, i - 1)).length() / 4.0;
        for j in [7, 8] {
            assert!(
                (m.point(j, 6).x - lm.mouth_corners[0].x).abs() < half_step(j, 6),
                "right mouth corner, curve {j}"
            );
            assert!(
                (m.point(j, 18).x - lm.mouth_corners[1].x).abs() < half_step(j, 18),
                "left mouth corner, curve {j}"
            );
        }
        for (i, x) in [
            (5, lm.eye_outer[0].x),
            (10, lm.eye_inner[0].x),
            (14, lm.eye_inner[1].x),
            (19, lm.eye_outer[1].x),
        ] {
            assert!(
                (m.point(19, i).x - x).abs() < half_step(19, i),
                "eye corner on point {i}"
            );
        }
        for (i, x) in [(5, lm.brow_outer[0].x), (19, lm.brow_outer[1].x)] {
            assert!(
                (m.point(23, i).x - x).abs() < half_step(23, i),
                "brow end on point {i}"
            );
        }
        assert!(m.point(15, 12).x.abs() < 1e-9, "point 12 on the midline");
        assert!(unsteady_patches(&std::array::from_fn(|k| y(k + 1))).is_empty());
    }

    #[test]
    fn the_surface_stays_close_to_the_scan() {
        let fit = imported().fit;
        assert!(fit.mean < 0.05 && fit.p95 < 0.15 && fit.max < 0.5, "{fit}");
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
        let short = Scan::new(
            full.positions().to_vec(),
            full.uvs().to_vec(),
            kept,
            None,
            std::path::Path::new("short"),
        )
        .unwrap();
        let landmarks =
            LandmarkSet::from_json(&ljson(&synthetic_ibug_on_head(), None), "synthetic").unwrap();
        let err = import_face(&short, &landmarks, &ImportOptions::default()).unwrap_err();
        assert!(matches!(err, ImportError::Coverage { .. }), "{err}");
    }
}
