#![doc = include_str!("FORMAT.md")]

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::face::anatomy::{Anatomy, AnatomyError, Arch, Eye, Mouth};
use crate::pde::{chain_gaps, BoundaryCurve, Knots, SolverOptions, MIN_EXTENT, MIN_EXTENT_TO_REACH};

/// Generating curves of a face model.
pub const CURVES: usize = 28;
/// Face points per curve.
pub const POINTS: usize = 23;
/// The point on the midline (1-based).
pub const MIDLINE_POINT: usize = 12;
/// Samples of each closed curve: the 23 face points and their 23 mirror images.
pub const SAMPLES: usize = 2 * POINTS;
/// The `format` field of a model document.
pub const FORMAT: &str = "pde-face-model";
/// The version of the model document that this library writes (version 2:
/// the curves with the eyes and the mouth). It reads it and version 1 (the
/// curves alone; the anatomy is then placed from them).
pub const FORMAT_VERSION: u32 = 2;

/// One generating curve: its 23 face points, right edge to left edge.
pub type FaceCurve = [DVec3; POINTS];

/// What a model says about itself.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModelMeta {
    /// A short name, e.g. `james`.
    pub name: String,
    /// Who made the data the model derives from.
    pub attribution: String,
    /// The data's licence, an SPDX expression where there is one.
    pub license: String,
    /// The texture image baked in the (U, V) domain, relative to the model
    /// file or a URL.
    pub texture: Option<String>,
}

/// Why a face model was refused. Curves and points are numbered from 1.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error(
        "the model is {bytes} bytes long; a model file is at most {MAX_MODEL_BYTES} bytes (a face's is about 40 KB)"
    )]
    DocumentTooLarge { bytes: usize },
    #[error("the model is not valid JSON of the expected shape, at line {line}, column {column}: {message}")]
    Json { line: usize, column: usize, message: String },
    #[error("the model's \"format\" is {found:?}; a face model says \"{FORMAT}\"")]
    Format { found: String },
    #[error("the model is format version {found}; this library reads versions 1 and {FORMAT_VERSION}")]
    Version { found: u32 },
    #[error("the model is format version 1, which has no \"{field}\" (version 2 has)")]
    FieldOfLaterVersion { field: &'static str },
    #[error("the model has {found} eyes; a face has 2 (its right, then its left)")]
    EyeCount { found: usize },
    #[error("the model's anatomy: {0}")]
    Anatomy(AnatomyError),
    #[error("the model has {found} curves; a face has {CURVES}")]
    CurveCount { found: usize },
    #[error("curve {curve} has {found} points; each curve has {POINTS}")]
    PointCount { curve: usize, found: usize },
    #[error("curve {curve}, point {point} has {found} coordinates; a point is [x, y, z]")]
    CoordinateCount { curve: usize, point: usize, found: usize },
    #[error("curve {curve}, point {point}: coordinate {axis} is not finite ({value})")]
    NonFinite { curve: usize, point: usize, axis: char, value: f64 },
    #[error("curve {curve}, point {point}: coordinate {axis} is {value:?}, beyond ±{MAX_COORDINATE:?} (a face is tens of centimetres)")]
    TooLarge { curve: usize, point: usize, axis: char, value: f64 },
    #[error("z_mirror is not finite ({z_mirror})")]
    NonFiniteMirror { z_mirror: f64 },
    #[error("z_mirror is {z_mirror:?}, beyond ±{MAX_COORDINATE:?}")]
    MirrorTooLarge { z_mirror: f64 },
    #[error("the face is flat along {axis}: its points span {extent} there, under {FLAT_TOLERANCE} of the face's size {size}")]
    Flat { axis: char, extent: f64, size: f64 },
    #[error("the face spans {size:?} (its points' bounding box, corner to corner), under {MIN_EXTENT:?} or under {MIN_EXTENT_TO_REACH:?} of its farthest coordinate {reach:?} (a mirror image's included): a mesh in f32 cannot resolve it")]
    Unresolved { size: f64, reach: f64 },
    #[error("curve {curve} coincides with curve {below}: no point of one is {gap} or more from the same point of the other, under {COINCIDENT_TOLERANCE} of the face's size {size}")]
    Coincident { curve: usize, below: usize, gap: f64, size: f64 },
    #[error("curve {curve}, point {point} lies at z = {z}, not in front of the mirror plane z_mirror = {z_mirror}; the plane must lie behind every face point")]
    MirrorNotBehind { curve: usize, point: usize, z: f64, z_mirror: f64 },
    #[error("curve {curve} is not above curve {below} on the midline (point {MIDLINE_POINT}: y = {y} after y = {below_y}); curves run from the chin (1) up to the forehead ({CURVES})")]
    NotAscending { curve: usize, below: usize, y: f64, below_y: f64 },
}

/// The longest model document read, in bytes: 25 times a face's (about
/// 40 KB), checked before it is parsed (a 200 MB file of empty curves took
/// 1.9 GB to refuse, and trapped the widget's wasm at 450 MB).
pub const MAX_MODEL_BYTES: usize = 1 << 20;

/// The largest coordinate (and `z_mirror`) a model may have, in absolute
/// value: 2.5 km in the model's centimetres, far past any face, and small
/// enough that every product the solver forms stays finite (a model with a
/// coordinate of 1e308, valid JSON, gave a mesh of infinities). A quarter
/// of the solver's [`MAX_SAMPLE`](crate::pde::MAX_SAMPLE), since a mirror
/// image `2 z_mirror − z` reaches three times this, and an expression moves
/// points by lengths of the face; checked here, so that an error names the
/// model's curve, point and axis.
pub const MAX_COORDINATE: f64 = crate::pde::MAX_SAMPLE / 4.0;
const _: () = assert!(3.0 * MAX_COORDINATE < crate::pde::MAX_SAMPLE, "a mirror image stays within the solver's bound");

/// A face whose points span less than this fraction of its size (the
/// diagonal of their bounding box) along an axis is flat there: a face of
/// zero width or depth, which would draw as nothing.
pub const FLAT_TOLERANCE: f64 = 0.01;

/// Two neighbouring curves whose points all lie within this fraction of
/// the face's size of each other coincide: one curve given twice, where
/// the patch between them would fold to nothing. (Curves may meet at some
/// points, as closed lids and lips do; not at every point.)
pub const COINCIDENT_TOLERANCE: f64 = 1e-4;

/// A face: 28 generating curves, a mirror plane, its anatomy (the eyes and
/// the mouth behind the surface) and metadata. Always valid: every
/// constructor checks it (see the format's "Validation").
#[derive(Clone, Debug, PartialEq)]
pub struct FaceModel {
    meta: ModelMeta,
    z_mirror: f64,
    curves: Vec<FaceCurve>,
    anatomy: Anatomy,
    /// The distances between the neutral face's neighbouring curves, which
    /// place its patches' knots (see [`FaceModel::solver_options`]).
    gaps: Vec<f64>,
}

/// An eye as the document writes it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EyeDocument {
    centre: [f64; 3],
    radius: f64,
    gaze: [f64; 3],
    iris_radius: f64,
    iris_colour: [f64; 3],
}

/// A row of teeth as the document writes it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArchDocument {
    edge: [f64; 3],
    half_width: f64,
    depth: f64,
    height: f64,
}

/// The mouth as the document writes it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MouthDocument {
    upper_teeth: ArchDocument,
    lower_teeth: ArchDocument,
    jaw_hinge: [f64; 3],
}

impl From<&ArchDocument> for Arch {
    fn from(a: &ArchDocument) -> Arch {
        Arch { edge: DVec3::from_array(a.edge), half_width: a.half_width, depth: a.depth, height: a.height }
    }
}

/// The document as read, before validation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    format: String,
    version: u32,
    #[serde(default)]
    name: String,
    #[serde(default)]
    attribution: String,
    #[serde(default)]
    license: String,
    #[serde(default)]
    texture: Option<String>,
    z_mirror: f64,
    curves: Vec<Vec<Vec<f64>>>,
    #[serde(default)]
    eyes: Option<Vec<EyeDocument>>,
    #[serde(default)]
    mouth: Option<MouthDocument>,
}

impl FaceModel {
    /// A model from its parts, validated, with its anatomy placed from its
    /// curves ([`Anatomy::placed`]).
    pub fn new(meta: ModelMeta, z_mirror: f64, curves: Vec<FaceCurve>) -> Result<Self, ModelError> {
        let mut model = Self::unplaced(meta, z_mirror, curves)?;
        model.anatomy = Anatomy::placed(&model);
        // The face's points give their closed curves' gaps: the mirror half
        // repeats the face's.
        model.gaps = chain_gaps(&model.curves);
        Ok(model)
    }

    /// `neutral` with its face points at `curves`, validated: a moved face
    /// keeps its neutral face's anatomy (the eyes and teeth are fixed to the
    /// skull and jaw, which expressions turn by a pose) and knots (so that
    /// every state is solved on the same ones).
    pub(crate) fn moved(neutral: &FaceModel, curves: Vec<FaceCurve>) -> Result<Self, ModelError> {
        let mut model = Self::unplaced(neutral.meta.clone(), neutral.z_mirror, curves)?;
        model.anatomy = neutral.anatomy;
        model.gaps = neutral.gaps.clone();
        Ok(model)
    }

    /// The curves validated, the anatomy still to be set.
    fn unplaced(meta: ModelMeta, z_mirror: f64, curves: Vec<FaceCurve>) -> Result<Self, ModelError> {
        let placeholder = Anatomy {
            eyes: [Eye { centre: DVec3::ZERO, radius: 0.0, gaze: DVec3::Z, iris_radius: 0.0, iris_colour: [0.0; 3] };
                2],
            mouth: Mouth {
                upper_teeth: Arch { edge: DVec3::ZERO, half_width: 0.0, depth: 0.0, height: 0.0 },
                lower_teeth: Arch { edge: DVec3::ZERO, half_width: 0.0, depth: 0.0, height: 0.0 },
                jaw_hinge: DVec3::ZERO,
            },
        };
        let model = Self { meta, z_mirror, curves, anatomy: placeholder, gaps: Vec::new() };
        model.validate()?;
        Ok(model)
    }

    /// This model with `anatomy`, checked against it ([`Anatomy::check`]).
    pub fn with_anatomy(mut self, anatomy: Anatomy) -> Result<Self, ModelError> {
        anatomy.check(&self).map_err(ModelError::Anatomy)?;
        self.anatomy = anatomy;
        Ok(self)
    }

    /// The knots of its patches at `placement` (centripetal or chord):
    /// those of its neutral face's curves, whatever its expression; `None`
    /// for knots shared or given.
    pub fn knots(&self, placement: &Knots) -> Option<Knots> {
        placement.place(&self.gaps)
    }

    /// `options` for the surfaces of this face and of its every state: the
    /// knots placed by its neutral face's curves ([`FaceModel::knots`]).
    pub fn solver_options(&self, options: &SolverOptions) -> SolverOptions {
        match self.knots(&options.knots) {
            Some(knots) => options.clone().with_knots(knots),
            None => options.clone(),
        }
    }

    /// The eyes and the mouth behind the surface.
    pub fn anatomy(&self) -> &Anatomy {
        &self.anatomy
    }

    /// Reads a model document (see the format above). With the feature
    /// `exact-json` (on by default, and in the solver's wasm) its numbers are
    /// read correctly rounded, so a document from [`FaceModel::to_json`]
    /// reads back bit for bit; without it (the widget's wasm, 10 KB gzipped
    /// smaller) serde_json's faster parse can miss by a unit or two in the
    /// last place (at most 2 over the test's sweep of 200 000 numbers).
    pub fn from_json(text: &str) -> Result<Self, ModelError> {
        if text.len() > MAX_MODEL_BYTES {
            return Err(ModelError::DocumentTooLarge { bytes: text.len() });
        }
        let doc: Document = serde_json::from_str(text).map_err(|e| ModelError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        if doc.format != FORMAT {
            return Err(ModelError::Format { found: doc.format });
        }
        if doc.version != 1 && doc.version != FORMAT_VERSION {
            return Err(ModelError::Version { found: doc.version });
        }
        if doc.version == 1 {
            if doc.eyes.is_some() {
                return Err(ModelError::FieldOfLaterVersion { field: "eyes" });
            }
            if doc.mouth.is_some() {
                return Err(ModelError::FieldOfLaterVersion { field: "mouth" });
            }
        }
        if let Some(eyes) = &doc.eyes {
            if eyes.len() != 2 {
                return Err(ModelError::EyeCount { found: eyes.len() });
            }
        }
        if doc.curves.len() != CURVES {
            return Err(ModelError::CurveCount { found: doc.curves.len() });
        }
        let mut curves = Vec::with_capacity(CURVES);
        for (j, raw) in doc.curves.iter().enumerate() {
            if raw.len() != POINTS {
                return Err(ModelError::PointCount { curve: j + 1, found: raw.len() });
            }
            let mut curve = [DVec3::ZERO; POINTS];
            for (i, p) in raw.iter().enumerate() {
                match p.as_slice() {
                    &[x, y, z] => curve[i] = DVec3::new(x, y, z),
                    _ => return Err(ModelError::CoordinateCount { curve: j + 1, point: i + 1, found: p.len() }),
                }
            }
            curves.push(curve);
        }
        let meta =
            ModelMeta { name: doc.name, attribution: doc.attribution, license: doc.license, texture: doc.texture };
        let model = Self::new(meta, doc.z_mirror, curves)?;
        if doc.eyes.is_none() && doc.mouth.is_none() {
            return Ok(model);
        }
        let mut anatomy = *model.anatomy();
        if let Some(eyes) = &doc.eyes {
            for (eye, e) in anatomy.eyes.iter_mut().zip(eyes) {
                // A gaze is a direction: any length but zero is taken.
                let gaze = DVec3::from_array(e.gaze);
                *eye = Eye {
                    centre: DVec3::from_array(e.centre),
                    radius: e.radius,
                    gaze: gaze / gaze.length(),
                    iris_radius: e.iris_radius,
                    iris_colour: e.iris_colour,
                };
            }
        }
        if let Some(m) = &doc.mouth {
            anatomy.mouth = Mouth {
                upper_teeth: (&m.upper_teeth).into(),
                lower_teeth: (&m.lower_teeth).into(),
                jaw_hinge: DVec3::from_array(m.jaw_hinge),
            };
        }
        model.with_anatomy(anatomy)
    }

    /// Writes the model document (the latest version, with its anatomy),
    /// one curve per line.
    pub fn to_json(&self) -> String {
        let s = |x: &str| serde_json::to_string(x).expect("a string serialises");
        let texture = self.meta.texture.as_deref().map_or("null".to_string(), s);
        let curves: Vec<String> = self
            .curves
            .iter()
            .map(|c| {
                let points: Vec<String> = c.iter().map(|p| format!("[{}, {}, {}]", p.x, p.y, p.z)).collect();
                format!("    [{}]", points.join(", "))
            })
            .collect();
        let v = |p: DVec3| format!("[{}, {}, {}]", p.x, p.y, p.z);
        let eyes: Vec<String> = self
            .anatomy
            .eyes
            .iter()
            .map(|e| {
                let [r, g, b] = e.iris_colour;
                format!(
                    "    {{\"centre\": {}, \"radius\": {}, \"gaze\": {}, \"iris_radius\": {}, \"iris_colour\": [{r}, {g}, {b}]}}",
                    v(e.centre),
                    e.radius,
                    v(e.gaze),
                    e.iris_radius
                )
            })
            .collect();
        let arch = |a: &Arch| {
            format!(
                "{{\"edge\": {}, \"half_width\": {}, \"depth\": {}, \"height\": {}}}",
                v(a.edge),
                a.half_width,
                a.depth,
                a.height
            )
        };
        let m = &self.anatomy.mouth;
        format!(
            "{{\n  \"format\": \"{FORMAT}\",\n  \"version\": {FORMAT_VERSION},\n  \"name\": {},\n  \"attribution\": {},\n  \"license\": {},\n  \"texture\": {texture},\n  \"z_mirror\": {},\n  \"eyes\": [\n{}\n  ],\n  \"mouth\": {{\n    \"upper_teeth\": {},\n    \"lower_teeth\": {},\n    \"jaw_hinge\": {}\n  }},\n  \"curves\": [\n{}\n  ]\n}}\n",
            s(&self.meta.name),
            s(&self.meta.attribution),
            s(&self.meta.license),
            self.z_mirror,
            eyes.join(",\n"),
            arch(&m.upper_teeth),
            arch(&m.lower_teeth),
            v(m.jaw_hinge),
            curves.join(",\n")
        )
    }

    /// The model's rules. `expr::guard` bounds them (all but the midline's
    /// order) for a rig's states: a rule added here needs its bound there.
    fn validate(&self) -> Result<(), ModelError> {
        if self.curves.len() != CURVES {
            return Err(ModelError::CurveCount { found: self.curves.len() });
        }
        if !self.z_mirror.is_finite() {
            return Err(ModelError::NonFiniteMirror { z_mirror: self.z_mirror });
        }
        if self.z_mirror.abs() > MAX_COORDINATE {
            return Err(ModelError::MirrorTooLarge { z_mirror: self.z_mirror });
        }
        for (j, curve) in self.curves.iter().enumerate() {
            for (i, p) in curve.iter().enumerate() {
                let (curve, point) = (j + 1, i + 1);
                for (axis, value) in ['x', 'y', 'z'].into_iter().zip(p.to_array()) {
                    if !value.is_finite() {
                        return Err(ModelError::NonFinite { curve, point, axis, value });
                    }
                    if value.abs() > MAX_COORDINATE {
                        return Err(ModelError::TooLarge { curve, point, axis, value });
                    }
                }
                if p.z <= self.z_mirror {
                    return Err(ModelError::MirrorNotBehind { curve, point, z: p.z, z_mirror: self.z_mirror });
                }
            }
        }
        for j in 1..CURVES {
            let (y, below_y) = (self.curves[j][MIDLINE_POINT - 1].y, self.curves[j - 1][MIDLINE_POINT - 1].y);
            if y <= below_y {
                return Err(ModelError::NotAscending { curve: j + 1, below: j, y, below_y });
            }
        }
        let (lo, hi) = self.bounds();
        let (extent, mirror) = (hi - lo, 2.0 * self.z_mirror);
        let size = extent.length();
        // The farthest coordinate, of a point or of a mirror image (whose
        // z runs from 2 z_mirror − hi.z to 2 z_mirror − lo.z).
        let reach = lo.abs().max(hi.abs()).max_element().max((mirror - lo.z).abs()).max((mirror - hi.z).abs());
        if !crate::pde::resolvable(size, reach) {
            return Err(ModelError::Unresolved { size, reach });
        }
        for (axis, extent) in ['x', 'y', 'z'].into_iter().zip(extent.to_array()) {
            if extent < FLAT_TOLERANCE * size {
                return Err(ModelError::Flat { axis, extent, size });
            }
        }
        for j in 1..CURVES {
            let gap = self.curves[j].iter().zip(&self.curves[j - 1]).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max);
            if gap < COINCIDENT_TOLERANCE * size {
                return Err(ModelError::Coincident { curve: j + 1, below: j, gap, size });
            }
        }
        Ok(())
    }

    pub fn meta(&self) -> &ModelMeta {
        &self.meta
    }

    pub fn z_mirror(&self) -> f64 {
        self.z_mirror
    }

    /// The 28 curves, chin to forehead.
    pub fn curves(&self) -> &[FaceCurve] {
        &self.curves
    }

    /// Curve j, point i, both from 1 as in the paper.
    pub fn point(&self, curve: usize, point: usize) -> DVec3 {
        self.curves[curve - 1][point - 1]
    }

    /// The mirror image of a point in the plane `z = z_mirror`.
    pub fn mirror(&self, p: DVec3) -> DVec3 {
        DVec3::new(p.x, p.y, 2.0 * self.z_mirror - p.z)
    }

    /// The closed curves the solver takes (conventions §2): for each curve,
    /// the 46 samples `p1 … p23` then the mirror images of `p23 … p1`, which
    /// sit at `v_m = 2π (m + ½) / 46`, so that `v ∈ [0, π]` is the face.
    pub fn boundary_curves(&self) -> Vec<BoundaryCurve> {
        let mut out = Vec::with_capacity(CURVES);
        self.boundary_curves_into(&mut out);
        out
    }

    /// As [`FaceModel::boundary_curves`], reusing `out`'s storage.
    pub fn boundary_curves_into(&self, out: &mut Vec<BoundaryCurve>) {
        closed_curves_into(&self.curves, |p| self.mirror(p), out);
    }

    /// The closed curves of a displacement of the face points (`[curve][point]`):
    /// the change of [`FaceModel::boundary_curves`] when every point moves by
    /// its displacement, its mirror image by the mirrored displacement
    /// `(dx, dy, −dz)`.
    pub fn displacement_curves(displacement: &[FaceCurve]) -> Vec<BoundaryCurve> {
        let mut out = Vec::with_capacity(displacement.len());
        closed_curves_into(displacement, |d| DVec3::new(d.x, d.y, -d.z), &mut out);
        out
    }

    /// The size of the face: the diagonal of the face points' bounding box.
    pub fn size(&self) -> f64 {
        self.extent().length()
    }

    /// The sides of the face points' bounding box.
    pub fn extent(&self) -> DVec3 {
        let (lo, hi) = self.bounds();
        hi - lo
    }

    /// The corners of the face points' bounding box, lowest and highest.
    pub(crate) fn bounds(&self) -> (DVec3, DVec3) {
        let points = self.curves.iter().flatten();
        points.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)))
    }
}

/// `p1 … p23` then `mirror(p23) … mirror(p1)` of each curve (conventions §2).
fn closed_curves_into(curves: &[FaceCurve], mirror: impl Fn(DVec3) -> DVec3, out: &mut Vec<BoundaryCurve>) {
    out.resize_with(curves.len(), || BoundaryCurve::new(Vec::with_capacity(SAMPLES)));
    for (curve, c) in out.iter_mut().zip(curves) {
        curve.assign(c.iter().copied().chain(c.iter().rev().map(|&p| mirror(p))));
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::face::{analytic_test_face, AnatomyError};

    fn edit(f: impl FnOnce(&mut serde_json::Value)) -> Result<FaceModel, ModelError> {
        let mut doc: serde_json::Value = serde_json::from_str(&analytic_test_face().to_json()).unwrap();
        f(&mut doc);
        FaceModel::from_json(&doc.to_string())
    }

    /// Units in the last place between two numbers of one sign.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    /// Whether a number read back `ulps` from the one written is as close as
    /// promised: exactly with `exact-json`; else within what serde_json's
    /// faster parse was measured to miss by, 2 ULP.
    fn as_promised(ulps: u64) -> bool {
        let most: u64 = if cfg!(feature = "exact-json") { 0 } else { 2 };
        ulps.saturating_sub(most) == 0
    }

    #[test]
    fn json_round_trips_exactly_or_within_two_ulps() {
        let face = analytic_test_face();
        let back = FaceModel::from_json(&face.to_json()).unwrap();
        if cfg!(feature = "exact-json") {
            assert_eq!(back, face);
        }
        assert!(as_promised(ulps(back.z_mirror(), face.z_mirror())));
        for c in 1..=CURVES {
            for i in 1..=POINTS {
                let (a, b) = (back.point(c, i).to_array(), face.point(c, i).to_array());
                assert!((0..3).all(|k| as_promised(ulps(a[k], b[k]))), "curve {c}, point {i}: {a:?} {b:?}");
            }
        }
    }

    /// The claim of [`FaceModel::from_json`] over numbers the fast path finds
    /// hard: 17 significant digits, mantissas past 2^53, every decade a face
    /// uses, written as `to_json` writes them (shortest round trip).
    #[test]
    fn numbers_read_back_as_the_feature_promises() {
        let mut rng = fastrand::Rng::with_seed(17);
        let mut worst = 0;
        for _ in 0..200_000 {
            let x = (rng.f64() - 0.5) * 10f64.powi(rng.i32(-6..4));
            let back: f64 = serde_json::from_str(&format!("{x}")).unwrap();
            worst = worst.max(ulps(back, x));
        }
        assert!(as_promised(worst), "{worst} ULP");
    }

    /// Issue 31: version 2 carries the eyes and the mouth, and reads back
    /// as written; a version 1 file (the curves alone) still reads, with
    /// its anatomy placed from its curves; a version 2 file may leave
    /// either out, which is placed then.
    #[test]
    fn the_anatomy_round_trips_and_older_files_place_it() {
        let face = analytic_test_face();
        let mut anatomy = *face.anatomy();
        anatomy.eyes[0].iris_colour = [0.2, 0.4, 0.6];
        anatomy.eyes[1].gaze = DVec3::new(0.1, 0.0, 1.0).normalize();
        anatomy.mouth.jaw_hinge.y -= 0.5;
        let face = face.with_anatomy(anatomy).unwrap();
        let text = face.to_json();
        assert!(text.contains("\"version\": 2") && text.contains("\"iris_colour\": [0.2, 0.4, 0.6]"), "{text}");
        let back = FaceModel::from_json(&text).unwrap();
        if cfg!(feature = "exact-json") {
            assert_eq!(back, face);
        }
        assert!((back.anatomy().mouth.jaw_hinge - anatomy.mouth.jaw_hinge).length() < 1e-12);

        let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        let object = doc.as_object_mut().unwrap();
        object.remove("eyes");
        object.remove("mouth");
        let placed = *analytic_test_face().anatomy();
        let without = FaceModel::from_json(&doc.to_string()).unwrap();
        assert_eq!(*without.anatomy(), placed, "version 2 without an anatomy places it");
        doc["version"] = serde_json::json!(1);
        let old = FaceModel::from_json(&doc.to_string()).unwrap();
        assert_eq!(*old.anatomy(), placed, "version 1 places it");
        assert_eq!(old.curves(), without.curves());
        // A gaze of any length is a direction.
        let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        doc["eyes"][0]["gaze"] = serde_json::json!([0.0, 0.0, 3.0]);
        assert_eq!(FaceModel::from_json(&doc.to_string()).unwrap().anatomy().eyes[0].gaze, DVec3::Z);
    }

    #[test]
    fn closed_curves_mirror_the_face_half() {
        let face = analytic_test_face();
        let curves = face.boundary_curves();
        assert_eq!(curves.len(), 28);
        let c = curves[9].samples();
        assert_eq!(c.len(), 46);
        assert_eq!(c[0], face.point(10, 1));
        assert_eq!(c[11], face.point(10, 12));
        assert_eq!(c[22], face.point(10, 23));
        assert_eq!(c[23], face.mirror(face.point(10, 23)));
        assert_eq!(c[45], face.mirror(face.point(10, 1)));
    }

    #[test]
    fn each_bad_model_names_what_is_wrong() {
        use serde_json::json;
        type Case = (Box<dyn FnOnce(&mut serde_json::Value)>, fn(&ModelError) -> bool);
        let cases: Vec<Case> = vec![
            (Box::new(|d| d["format"] = json!("obj")), |e| matches!(e, ModelError::Format { .. })),
            (Box::new(|d| d["version"] = json!(3)), |e| matches!(e, ModelError::Version { found: 3 })),
            (Box::new(|d| d["eyes"].as_array_mut().unwrap().truncate(1)), |e| {
                matches!(e, ModelError::EyeCount { found: 1 })
            }),
            (Box::new(|d| d["eyes"][1]["radius"] = json!(0.0)), |e| {
                matches!(e, ModelError::Anatomy(AnatomyError::Length { what: "eyes[1].radius", .. }))
            }),
            (Box::new(|d| d["eyes"][0]["gaze"] = json!([0.0, 0.0, 0.0])), |e| {
                matches!(e, ModelError::Anatomy(AnatomyError::Gaze { .. }))
            }),
            (Box::new(|d| d["mouth"]["jaw_hinge"] = json!([0.0, 1.0])), |e| matches!(e, ModelError::Json { .. })),
            (Box::new(|d| d["mouth"]["upper_teeth"]["colour"] = json!(1)), |e| matches!(e, ModelError::Json { .. })),
            (Box::new(|d| d["version"] = json!(1)), |e| matches!(e, ModelError::FieldOfLaterVersion { field: "eyes" })),
            (Box::new(|d| d["curves"].as_array_mut().unwrap().truncate(27)), |e| {
                matches!(e, ModelError::CurveCount { found: 27 })
            }),
            (Box::new(|d| d["curves"][4].as_array_mut().unwrap().pop().map(drop).unwrap()), |e| {
                matches!(e, ModelError::PointCount { curve: 5, found: 22 })
            }),
            (Box::new(|d| d["curves"][2][7] = json!([1.0, 2.0])), |e| {
                matches!(e, ModelError::CoordinateCount { curve: 3, point: 8, found: 2 })
            }),
            (Box::new(|d| d["z_mirror"] = json!(5.0)), |e| matches!(e, ModelError::MirrorNotBehind { .. })),
            (Box::new(|d| d["curves"][13][11][1] = json!(-20.0)), |e| {
                matches!(e, ModelError::NotAscending { curve: 14, below: 13, .. })
            }),
            (Box::new(|d| d["colour"] = json!("red")), |e| matches!(e, ModelError::Json { .. })),
            (
                Box::new(|d| d.as_object_mut().unwrap().remove("z_mirror").map(drop).unwrap()),
                |e| matches!(e, ModelError::Json { message, .. } if message.contains("z_mirror")),
            ),
        ];
        for (k, (change, expected)) in cases.into_iter().enumerate() {
            let err = edit(change).expect_err("a bad model was accepted");
            assert!(expected(&err), "case {k}: unexpected error {err}");
        }
        let not_json = FaceModel::from_json("{\"format\": ").unwrap_err();
        assert!(matches!(not_json, ModelError::Json { line: 1, .. }), "{not_json}");
    }

    #[test]
    fn non_finite_points_are_named() {
        let face = analytic_test_face();
        let mut curves = face.curves().to_vec();
        curves[20][3].z = f64::NAN;
        let err = FaceModel::new(face.meta().clone(), face.z_mirror(), curves).unwrap_err();
        assert!(matches!(err, ModelError::NonFinite { curve: 21, point: 4, axis: 'z', .. }), "{err}");
        assert!(err.to_string().contains("curve 21, point 4"), "{err}");
        let err = FaceModel::new(face.meta().clone(), f64::INFINITY, face.curves().to_vec()).unwrap_err();
        assert!(matches!(err, ModelError::NonFiniteMirror { .. }));
    }

    /// Issue 17: with `a` large the u-functions overshoot so far that a
    /// mesh reached 1e20 and its normals overflowed (NaN at order 4, N = 3,
    /// a = 40 on james). At the largest a each order and N take (found by
    /// bisection), james's curves scaled out to the solver's `MAX_SAMPLE`
    /// mesh finite with unit normals, and the point-by-point `Surface`
    /// evaluates finite; just above, both refuse the options, naming a and N.
    #[test]
    fn at_the_largest_a_taken_the_largest_curves_mesh_finite() {
        use crate::pde::{MeshOptions, Mesher, Order, SolveError, SolverOptions, Surface, MAX_SAMPLE};
        let curves = crate::face::builtin("james").unwrap().boundary_curves();
        let far = curves.iter().flat_map(|c| c.samples()).map(|p| p.abs().max_element()).fold(0.0, f64::max);
        let curves: Vec<_> = curves
            .iter()
            .map(|c| BoundaryCurve::new(c.samples().iter().map(|&p| p * (MAX_SAMPLE / far)).collect()))
            .collect();
        let mesh_options = MeshOptions::default();
        let mesher = |options: &SolverOptions| {
            Mesher::new(curves.len(), curves[0].samples().len(), &options.placed(&curves), &mesh_options)
        };
        let largest = |taken: &dyn Fn(f64) -> bool| {
            let (mut good, mut bad) = (1e-3, 100.0);
            for _ in 0..40 {
                let a = 0.5 * (good + bad);
                *if taken(a) { &mut good } else { &mut bad } = a;
            }
            (good, bad)
        };
        let says_why = |err: SolveError, a: f64, modes: usize| {
            assert!(matches!(err, SolveError::Overshoot { .. }), "a = {a}, N = {modes}: {err}");
            assert!(err.to_string().contains(&format!("a = {a} and N = {modes}")), "{err}");
        };
        for order in [Order::Fourth, Order::Sixth] {
            for modes in [1, 3, 6, 12, 22] {
                let options = |a: f64| SolverOptions::default().with_order(order).with_modes(modes).with_a(a);
                let (good, bad) = largest(&|a| mesher(&options(a)).is_ok());
                let mesh = mesher(&options(good)).unwrap().mesh(&curves).unwrap();
                assert!(mesh.positions().iter().flatten().all(|x| x.is_finite()), "{order:?} N = {modes} a = {good}");
                for n in mesh.normals() {
                    let length = n.iter().map(|x| x * x).sum::<f32>().sqrt();
                    assert!((length - 1.0).abs() < 1e-3, "{order:?} N = {modes} a = {good}: normal {n:?}");
                }
                says_why(mesher(&options(bad)).unwrap_err(), bad, modes);
                // The surface is bounded on a finer grid of u, which holds
                // the default mesh's rows: what it takes, the mesher takes.
                let (good, bad) = largest(&|a| Surface::new(&curves, &options(a)).is_ok());
                let surface = Surface::new(&curves, &options(good)).unwrap();
                for (patch, i, j) in (0..9).flat_map(|p| (0..=24).flat_map(move |i| (0..=12).map(move |j| (p, i, j)))) {
                    let point = surface.eval(patch, i as f64 / 24.0, j as f64 * 0.5);
                    assert!(
                        point.position.is_finite() && point.normal().is_normalized(),
                        "{order:?} N = {modes} a = {good}"
                    );
                }
                says_why(Surface::new(&curves, &options(bad)).unwrap_err(), bad, modes);
                assert!(mesher(&options(good)).is_ok(), "{order:?} N = {modes}: the mesher refuses a = {good}");
            }
        }
        // The defaults are far inside the bound.
        assert!(mesher(&SolverOptions::default().with_a(3.0 * SolverOptions::default().a)).is_ok());
    }

    /// Issue 17: a coordinate of 1e308 is finite, valid JSON, and gave a
    /// mesh of infinities; a face of 28 nearly identical curves, of zero
    /// width, or too small for f32, drew a blank picture. Each is refused,
    /// naming where.
    #[test]
    fn models_too_large_flat_or_of_coinciding_curves_are_refused() {
        let face = analytic_test_face();
        let with = |edit: &dyn Fn(&mut Vec<FaceCurve>)| {
            let mut curves = face.curves().to_vec();
            edit(&mut curves);
            FaceModel::new(face.meta().clone(), face.z_mirror(), curves)
        };
        let err = with(&|c| c[6][2].x = 1e308).unwrap_err();
        assert!(matches!(err, ModelError::TooLarge { curve: 7, point: 3, axis: 'x', .. }), "{err}");
        let err = FaceModel::new(face.meta().clone(), -2e6, face.curves().to_vec()).unwrap_err();
        assert!(matches!(err, ModelError::MirrorTooLarge { .. }), "{err}");
        // Through the JSON, as the CLI and the JS API read it.
        let mut doc: serde_json::Value = serde_json::from_str(&face.to_json()).unwrap();
        doc["curves"][0][0][1] = serde_json::json!(1e308);
        let err = FaceModel::from_json(&doc.to_string()).unwrap_err();
        assert!(err.to_string().contains("curve 1, point 1: coordinate y is 1e308"), "{err}");

        // A face too small for f32, or too small for its distance from the
        // origin: james's shape scaled to 1e-20 meshed with zero normals,
        // and at 1e-9, 8 cm out, to a single point.
        let scaled = |scale: f64, offset: f64| {
            let curves = face.curves().iter().map(|c| c.map(|p| p * scale + DVec3::Z * offset)).collect();
            FaceModel::new(face.meta().clone(), face.z_mirror() * scale + offset, curves)
        };
        for (scale, offset) in [(1e-20, 0.0), (1e-9, 8.0), (1.0, 1e5)] {
            let err = scaled(scale, offset).unwrap_err();
            assert!(matches!(err, ModelError::Unresolved { .. }), "{scale} at {offset}: {err}");
        }
        for (scale, offset) in [(1e-5, 0.0), (1.0, 1e3)] {
            scaled(scale, offset).unwrap_or_else(|e| panic!("{scale} at {offset}: {e}"));
        }

        // 28 copies of the midline curve, each 1e-9 above the last.
        let first = face.curves()[0];
        let err = with(&|c| {
            for (j, curve) in c.iter_mut().enumerate() {
                *curve = first.map(|p| p + DVec3::Y * (j as f64 * 1e-9));
            }
        })
        .unwrap_err();
        assert!(matches!(err, ModelError::Flat { axis: 'y', .. }), "{err}");
        // Two neighbours one curve: the rest of the face keeps its size.
        let err = with(&|c| c[9] = c[8].map(|p| p + DVec3::Y * 1e-6)).unwrap_err();
        assert!(matches!(err, ModelError::Coincident { curve: 10, below: 9, .. }), "{err}");
        // Curves that meet at some points, as closed lids do, are a face.
        with(&|c| {
            let below = c[8];
            for (p, q) in c[9].iter_mut().zip(&below).take(12) {
                *p = *q + DVec3::Y * 1e-6;
            }
        })
        .unwrap();
        // No width, or no depth.
        for (axis, flatten) in [('x', 0), ('z', 2)] {
            let err = with(&|c| {
                for p in c.iter_mut().flatten() {
                    p[flatten] = 1.0 + if flatten == 2 { face.z_mirror() } else { 0.0 };
                }
            })
            .unwrap_err();
            assert!(matches!(err, ModelError::Flat { axis: a, .. } if a == axis), "{axis}: {err}");
        }
    }
}
