//! Facial landmarks: reading them, and the rigid frame they define.
//!
//! Two formats are read:
//! - menpo's `.ljson` with the 68 points of the iBUG scheme, in either of
//!   its layouts: version 3's `groups` of named sets (the first of 68
//!   points is read), or version 2's one set, `landmarks` and `labels` at
//!   the top. Its
//!   label groups (`chin`/`jaw`, the two `eye`s, the two `eyebrow`s, `nose`,
//!   `mouth`) say which point is which feature, whatever the order of the
//!   points; without labels the iBUG order is assumed (jaw 0–16, brows
//!   17–26, nose 27–35, eyes 36–47, mouth 48–67). Which eye or brow is the
//!   face's right is decided from the geometry, not from the labels, whose
//!   "left" means the image's left in some files and the face's in others.
//! - a plain JSON object of named points, `{"chin": [x, y, z], …}`, with the
//!   names of [`REQUIRED_NAMES`] (and optionally [`OPTIONAL_NAMES`]).

use std::collections::BTreeMap;

use glam::{DMat3, DVec3};
use serde_json::Value;

use crate::import::ImportError;

/// The named points a plain landmark file must give.
pub const REQUIRED_NAMES: &[&str] = &[
    "chin",
    "ear-right",
    "ear-left",
    "mouth-corner-right",
    "mouth-corner-left",
    "lip-line",
    "subnasale",
    "nose-tip",
    "eye-outer-right",
    "eye-inner-right",
    "eye-inner-left",
    "eye-outer-left",
    "upper-lid-right",
    "upper-lid-left",
    "lower-lid-right",
    "lower-lid-left",
    "brow-outer-right",
    "brow-inner-right",
    "brow-inner-left",
    "brow-outer-left",
];

/// The named points a plain landmark file may give: the brows' highest
/// points (else the higher of each brow's ends) and the top of the forehead
/// (else estimated by the layout).
pub const OPTIONAL_NAMES: &[&str] = &["brow-top-right", "brow-top-left", "forehead-top"];

/// Units of a scan, and their factor to centimetres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Units {
    Millimetres,
    #[default]
    Centimetres,
    Metres,
}

impl Units {
    pub fn to_cm(self) -> f64 {
        match self {
            Units::Millimetres => 0.1,
            Units::Centimetres => 1.0,
            Units::Metres => 100.0,
        }
    }
}

/// The landmarks the layout needs, in the conventions' frame (cm). Pairs are
/// `[face's right, face's left]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceLandmarks {
    pub chin: DVec3,
    /// Where the jaw line meets the ears: the head's centre lies between them.
    pub ears: [DVec3; 2],
    pub mouth_corners: [DVec3; 2],
    /// The midline point between the lips.
    pub lip_line: DVec3,
    pub subnasale: DVec3,
    pub nose_tip: DVec3,
    pub eye_outer: [DVec3; 2],
    pub eye_inner: [DVec3; 2],
    pub upper_lid: [DVec3; 2],
    pub lower_lid: [DVec3; 2],
    pub brow_outer: [DVec3; 2],
    pub brow_inner: [DVec3; 2],
    pub brow_top: [DVec3; 2],
    pub forehead_top: Option<DVec3>,
}

impl FaceLandmarks {
    /// The landmarks as a plain JSON object of named points (the format
    /// [`LandmarkSet::from_json`] reads), one point per line.
    pub fn to_named_json(&self) -> String {
        let mut points: Vec<(String, DVec3)> = vec![
            ("chin".into(), self.chin),
            ("lip-line".into(), self.lip_line),
            ("subnasale".into(), self.subnasale),
            ("nose-tip".into(), self.nose_tip),
        ];
        let pairs = [
            ("ear", self.ears),
            ("mouth-corner", self.mouth_corners),
            ("eye-outer", self.eye_outer),
            ("eye-inner", self.eye_inner),
            ("upper-lid", self.upper_lid),
            ("lower-lid", self.lower_lid),
            ("brow-outer", self.brow_outer),
            ("brow-inner", self.brow_inner),
            ("brow-top", self.brow_top),
        ];
        for (stem, [right, left]) in pairs {
            points.push((format!("{stem}-right"), right));
            points.push((format!("{stem}-left"), left));
        }
        if let Some(top) = self.forehead_top {
            points.push(("forehead-top".into(), top));
        }
        let lines: Vec<String> =
            points.iter().map(|(n, p)| format!("  \"{n}\": [{}, {}, {}]", p.x, p.y, p.z)).collect();
        format!("{{\n{}\n}}\n", lines.join(",\n"))
    }

    /// The landmarks mapped by `f`, pairs kept in order.
    fn map(&self, f: impl Fn(DVec3) -> DVec3) -> Self {
        let pair = |p: [DVec3; 2]| p.map(&f);
        Self {
            chin: f(self.chin),
            ears: pair(self.ears),
            mouth_corners: pair(self.mouth_corners),
            lip_line: f(self.lip_line),
            subnasale: f(self.subnasale),
            nose_tip: f(self.nose_tip),
            eye_outer: pair(self.eye_outer),
            eye_inner: pair(self.eye_inner),
            upper_lid: pair(self.upper_lid),
            lower_lid: pair(self.lower_lid),
            brow_outer: pair(self.brow_outer),
            brow_inner: pair(self.brow_inner),
            brow_top: pair(self.brow_top),
            forehead_top: self.forehead_top.map(&f),
        }
    }
}

/// The 68 iBUG points, grouped by feature, in the scan's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct IbugGroups {
    pub jaw: Vec<DVec3>,
    pub eyes: [Vec<DVec3>; 2],
    pub brows: [Vec<DVec3>; 2],
    pub nose: Vec<DVec3>,
    pub mouth: Vec<DVec3>,
}

/// Landmarks as read, in the scan's own frame and units.
#[derive(Clone, Debug, PartialEq)]
pub enum LandmarkSet {
    Ibug(IbugGroups),
    Named(BTreeMap<String, DVec3>),
}

/// The rigid map from a scan's frame into the conventions' frame:
/// `p ↦ scale · R (p − origin)`, the rows of R being the face's +x (its own
/// left), +y (up) and +z (forward) in scan coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub rotation: DMat3,
    pub origin: DVec3,
    pub scale: f64,
}

impl Frame {
    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.rotation * (p - self.origin) * self.scale
    }
}

const IBUG_SIZES: [(&str, usize); 7] =
    [("jaw", 17), ("eye", 6), ("eye", 6), ("brow", 5), ("brow", 5), ("nose", 9), ("mouth", 20)];

/// The longest landmark file read, in bytes: a few hundred named points
/// fit in a few kilobytes (menpo's 68 in 2 KB); checked before parsing.
pub const MAX_LANDMARK_BYTES: usize = 1 << 20;

impl LandmarkSet {
    /// Reads a landmark file's text (`what` names it in errors): menpo
    /// `.ljson` in either layout (see the module's docs), or an object of
    /// named points.
    pub fn from_json(text: &str, what: &str) -> Result<Self, ImportError> {
        if text.len() > MAX_LANDMARK_BYTES {
            return Err(ImportError::Landmarks {
                path: what.into(),
                message: format!("{} bytes long; a landmark file is at most {MAX_LANDMARK_BYTES} bytes", text.len()),
            });
        }
        let doc: Value = serde_json::from_str(text).map_err(|e| ImportError::Landmarks {
            path: what.into(),
            message: format!("not JSON, at line {}, column {}: {e}", e.line(), e.column()),
        })?;
        let bad = |message: String| ImportError::Landmarks { path: what.into(), message };
        if let Some(groups) = doc.get("groups").and_then(Value::as_object) {
            let group = groups
                .values()
                .find(|g| point_list(&g["landmarks"]["points"]).is_some_and(|p| p.len() == 68))
                .ok_or_else(|| bad("no landmark group of 68 points (the iBUG scheme)".into()))?;
            let points = point_list(&group["landmarks"]["points"]).expect("checked above");
            return ibug_groups(&points, group.get("labels")).map(LandmarkSet::Ibug).map_err(bad);
        }
        if let Some(points) = doc.get("landmarks").and_then(|l| point_list(&l["points"])) {
            // menpo's version 2: one set, its labels beside it.
            if points.len() != 68 {
                return Err(bad(format!("{} landmarks; the iBUG scheme has 68", points.len())));
            }
            return ibug_groups(&points, doc.get("labels")).map(LandmarkSet::Ibug).map_err(bad);
        }
        let object = doc
            .as_object()
            .ok_or_else(|| bad("neither menpo .ljson (with \"groups\") nor an object of named points".into()))?;
        let mut named = BTreeMap::new();
        for (name, value) in object {
            let p =
                point(value).ok_or_else(|| bad(format!("the point {name:?} is not [x, y, z] of finite numbers")))?;
            named.insert(name.clone(), p);
        }
        if let Some(name) = REQUIRED_NAMES.iter().find(|n| !named.contains_key(**n)) {
            return Err(ImportError::MissingLandmark { path: what.into(), name: name.to_string() });
        }
        if let Some(name) =
            named.keys().find(|n| !REQUIRED_NAMES.contains(&n.as_str()) && !OPTIONAL_NAMES.contains(&n.as_str()))
        {
            return Err(bad(format!("unknown landmark name {name:?}; the names are {}", REQUIRED_NAMES.join(", "))));
        }
        Ok(LandmarkSet::Named(named))
    }

    /// Eye centres (in either order), the mouth's centre and the two ears:
    /// what fixes the frame, before right and left are known.
    fn frame_features(&self) -> ([DVec3; 2], DVec3, [DVec3; 2]) {
        match self {
            LandmarkSet::Ibug(g) => (
                [mean(&g.eyes[0]), mean(&g.eyes[1])],
                mean(&g.mouth),
                extremes(&g.jaw, mean(&g.eyes[1]) - mean(&g.eyes[0])),
            ),
            LandmarkSet::Named(n) => {
                let eye = |side: &str| (n[&format!("eye-outer-{side}")] + n[&format!("eye-inner-{side}")]) / 2.0;
                (
                    [eye("right"), eye("left")],
                    (n["mouth-corner-right"] + n["mouth-corner-left"]) / 2.0,
                    [n["ear-right"], n["ear-left"]],
                )
            }
        }
    }

    /// The frame of these landmarks (see [`Frame`]): +x across the eyes
    /// towards the face's left; +z forward, along the line from the ears to
    /// the eyes (a head is upright when that line is level, as the Frankfurt
    /// plane from the tragus to the orbit is); +y up, towards the eyes from
    /// the mouth. The origin is on the midline (halfway between the eyes),
    /// level with the ears and halfway between them.
    pub fn frame(&self, units: Units) -> Result<Frame, ImportError> {
        let ([e0, e1], mouth, ears) = self.frame_features();
        let (eyes_mid, ears_mid) = ((e0 + e1) / 2.0, (ears[0] + ears[1]) / 2.0);
        let degenerate = |message: &str| ImportError::DegenerateLandmarks { message: message.into() };
        let mut x = (e1 - e0).try_normalize().ok_or_else(|| degenerate("the two eyes coincide"))?;
        let ahead = eyes_mid - ears_mid;
        let z = (ahead - x * ahead.dot(x))
            .try_normalize()
            .ok_or_else(|| degenerate("the eyes are not in front of the ears"))?;
        if z.cross(x).dot(eyes_mid - mouth) < 0.0 {
            x = -x;
        }
        let y = z.cross(x);
        let rotation = DMat3::from_cols(x, y, z).transpose();
        let (mid, level) = (rotation * eyes_mid, rotation * ears_mid);
        let origin = rotation.transpose() * DVec3::new(mid.x, level.y, level.z);
        let frame = Frame { rotation, origin, scale: units.to_cm() };
        let eye_distance = frame.scale * (e1 - e0).length();
        if !(4.0..=10.0).contains(&eye_distance) {
            return Err(ImportError::Units {
                message: format!(
                    "the eyes' centres are {eye_distance:.1} cm apart when read as {units:?} (a face's are about 6 cm); \
                     are the units right? (--units mm|cm|m)"
                ),
            });
        }
        Ok(frame)
    }

    /// The landmarks in the conventions' frame.
    pub fn face_landmarks(&self, frame: &Frame) -> Result<FaceLandmarks, ImportError> {
        let f = |p: DVec3| frame.apply(p);
        match self {
            LandmarkSet::Named(n) => {
                let get = |name: &str| n[name];
                let pair = |stem: &str| [get(&format!("{stem}-right")), get(&format!("{stem}-left"))];
                let brow_top = ["right", "left"].map(|side| {
                    // Without a given top, the higher of the brow's ends.
                    n.get(&format!("brow-top-{side}")).copied().unwrap_or_else(|| {
                        let (a, b) = (
                            frame.apply(get(&format!("brow-outer-{side}"))),
                            frame.apply(get(&format!("brow-inner-{side}"))),
                        );
                        if a.y > b.y {
                            get(&format!("brow-outer-{side}"))
                        } else {
                            get(&format!("brow-inner-{side}"))
                        }
                    })
                });
                let raw = FaceLandmarks {
                    chin: get("chin"),
                    ears: pair("ear"),
                    mouth_corners: pair("mouth-corner"),
                    lip_line: get("lip-line"),
                    subnasale: get("subnasale"),
                    nose_tip: get("nose-tip"),
                    eye_outer: pair("eye-outer"),
                    eye_inner: pair("eye-inner"),
                    upper_lid: pair("upper-lid"),
                    lower_lid: pair("lower-lid"),
                    brow_outer: pair("brow-outer"),
                    brow_inner: pair("brow-inner"),
                    brow_top,
                    forehead_top: n.get("forehead-top").copied(),
                };
                let aligned = raw.map(f);
                if aligned.eye_outer[0].x > aligned.eye_outer[1].x {
                    return Err(ImportError::DegenerateLandmarks {
                        message: "the points named \"-right\" lie on the face's left: right and left are swapped \
                                  (the face's own right is the viewer's left)"
                            .into(),
                    });
                }
                Ok(aligned)
            }
            LandmarkSet::Ibug(g) => {
                let pts = |v: &[DVec3]| v.iter().map(|&p| f(p)).collect::<Vec<_>>();
                let (jaw, nose, mouth) = (pts(&g.jaw), pts(&g.nose), pts(&g.mouth));
                let mut eyes = [pts(&g.eyes[0]), pts(&g.eyes[1])];
                let mut brows = [pts(&g.brows[0]), pts(&g.brows[1])];
                // Index 0 is the face's right: the smaller x.
                if mean(&eyes[0]).x > mean(&eyes[1]).x {
                    eyes.swap(0, 1);
                }
                if mean(&brows[0]).x > mean(&brows[1]).x {
                    brows.swap(0, 1);
                }
                let by = |v: &[DVec3], key: fn(&DVec3) -> f64| {
                    let mut v = v.to_vec();
                    v.sort_by(|a, b| key(a).total_cmp(&key(b)));
                    v
                };
                let eye = |e: &[DVec3]| {
                    let across = by(e, |p| p.x.abs());
                    let lids = by(&across[1..5], |p| p.y);
                    (across[5], across[0], (lids[2] + lids[3]) / 2.0, (lids[0] + lids[1]) / 2.0)
                };
                let brow = |b: &[DVec3]| {
                    let across = by(b, |p| p.x.abs());
                    (across[4], across[0], by(b, |p| p.y)[4])
                };
                let [(er_o, er_i, er_u, er_l), (el_o, el_i, el_u, el_l)] = [eye(&eyes[0]), eye(&eyes[1])];
                let [(br_o, br_i, br_t), (bl_o, bl_i, bl_t)] = [brow(&brows[0]), brow(&brows[1])];
                let jaw_by_x = by(&jaw, |p| p.x);
                let mouth_by_x = by(&mouth, |p| p.x);
                let lips = by(&by(&mouth, |p| p.x.abs())[..4], |p| p.y);
                let lowest_nose = by(&nose, |p| p.y);
                Ok(FaceLandmarks {
                    chin: by(&jaw, |p| p.y)[0],
                    ears: [jaw_by_x[0], jaw_by_x[16]],
                    mouth_corners: [mouth_by_x[0], mouth_by_x[19]],
                    lip_line: (lips[1] + lips[2]) / 2.0,
                    subnasale: by(&lowest_nose[..5], |p| p.x.abs())[0],
                    nose_tip: by(&nose, |p| p.z)[8],
                    eye_outer: [er_o, el_o],
                    eye_inner: [er_i, el_i],
                    upper_lid: [er_u, el_u],
                    lower_lid: [er_l, el_l],
                    brow_outer: [br_o, bl_o],
                    brow_inner: [br_i, bl_i],
                    brow_top: [br_t, bl_t],
                    forehead_top: None,
                })
            }
        }
    }
}

fn point(v: &Value) -> Option<DVec3> {
    let a = v.as_array()?;
    let c: Vec<f64> = a.iter().map(Value::as_f64).collect::<Option<_>>()?;
    match c.as_slice() {
        &[x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Some(DVec3::new(x, y, z)),
        _ => None,
    }
}

fn point_list(v: &Value) -> Option<Vec<DVec3>> {
    v.as_array()?.iter().map(point).collect()
}

/// Groups 68 points by the file's labels, or by the iBUG order without them.
fn ibug_groups(points: &[DVec3], labels: Option<&Value>) -> Result<IbugGroups, String> {
    let take = |mask: &[usize]| mask.iter().map(|&i| points[i]).collect::<Vec<_>>();
    let mut found: Vec<(&str, Vec<DVec3>)> = Vec::new();
    match labels.and_then(Value::as_array) {
        Some(labels) => {
            for label in labels {
                let name = label["label"].as_str().unwrap_or("").to_lowercase();
                let mask: Vec<usize> = label["mask"]
                    .as_array()
                    .map(|m| m.iter().filter_map(Value::as_u64).map(|i| i as usize).filter(|&i| i < 68).collect())
                    .unwrap_or_default();
                let kind = if name.contains("brow") {
                    "brow"
                } else if name.contains("eye") {
                    "eye"
                } else if name.contains("jaw") || name.contains("chin") {
                    "jaw"
                } else if name.contains("nose") {
                    "nose"
                } else if name.contains("mouth") || name.contains("lip") {
                    "mouth"
                } else {
                    continue;
                };
                found.push((kind, take(&mask)));
            }
        }
        None => {
            let order = [
                (0..17, "jaw"),
                (17..22, "brow"),
                (22..27, "brow"),
                (27..36, "nose"),
                (36..42, "eye"),
                (42..48, "eye"),
                (48..68, "mouth"),
            ];
            found = order.into_iter().map(|(r, kind)| (kind, points[r].to_vec())).collect();
        }
    }
    let mut sizes: Vec<(&str, usize)> = found.iter().map(|(k, v)| (*k, v.len())).collect();
    sizes.sort();
    let mut want = IBUG_SIZES.to_vec();
    want.sort();
    if sizes != want {
        return Err(format!(
            "the 68 points' labels give the groups {sizes:?}; the iBUG scheme has jaw 17, two eyes of 6, two brows of 5, nose 9, mouth 20"
        ));
    }
    let mut of = |kind: &str| {
        let k = found.iter().position(|(f, _)| *f == kind).expect("sizes matched");
        found.remove(k).1
    };
    Ok(IbugGroups {
        jaw: of("jaw"),
        eyes: [of("eye"), of("eye")],
        brows: [of("brow"), of("brow")],
        nose: of("nose"),
        mouth: of("mouth"),
    })
}

fn mean(points: &[DVec3]) -> DVec3 {
    points.iter().sum::<DVec3>() / points.len() as f64
}

/// The two points of `points` furthest apart along `axis`, lowest first.
fn extremes(points: &[DVec3], axis: DVec3) -> [DVec3; 2] {
    let key = |p: &&DVec3| p.dot(axis);
    let lo = *points.iter().min_by(|a, b| key(a).total_cmp(&key(b))).expect("points");
    let hi = *points.iter().max_by(|a, b| key(a).total_cmp(&key(b))).expect("points");
    [lo, hi]
}

#[cfg(test)]
pub(crate) mod tests {
    use glam::DQuat;
    use serde_json::json;

    use super::*;

    use crate::import::test_data::synthetic_ibug;

    pub(crate) fn ljson(points: &[DVec3], labels: Option<Value>) -> String {
        let mut group = json!({ "landmarks": { "points": points.iter().map(|p| p.to_array()).collect::<Vec<_>>() } });
        if let Some(labels) = labels {
            group["labels"] = labels;
        }
        json!({ "version": 3, "groups": { "LJSON": group } }).to_string()
    }

    /// Issue 17: menpo's version 2 layout, which the README says is read,
    /// failed with 'the point "labels" is not [x, y, z]'. Both layouts now
    /// give the same landmarks; a file over the bound is refused unread.
    #[test]
    fn both_ljson_layouts_are_read_and_a_huge_file_is_refused() {
        let p = synthetic_ibug();
        let groups = [(0..17, "chin"), (17..22, "reyebrow"), (22..27, "leyebrow"), (27..36, "nose"), (36..42, "reye")];
        let groups = groups.into_iter().chain([(42..48, "leye"), (48..68, "mouth")]);
        let labels: Vec<Value> =
            groups.map(|(mask, label)| json!({ "label": label, "mask": mask.collect::<Vec<_>>() })).collect();
        let labels = Value::from(labels);
        let v3 = LandmarkSet::from_json(&ljson(&p, Some(labels.clone())), "v3").unwrap();
        let points: Vec<[f64; 3]> = p.iter().map(|q| q.to_array()).collect();
        let v2 = json!({ "version": 2, "landmarks": { "points": points }, "labels": labels }).to_string();
        let v2 = LandmarkSet::from_json(&v2, "v2").unwrap();
        let frame = Frame { rotation: DMat3::IDENTITY, origin: DVec3::ZERO, scale: 1.0 };
        assert_eq!(v2.face_landmarks(&frame).unwrap(), v3.face_landmarks(&frame).unwrap());
        let short = json!({ "version": 2, "landmarks": { "points": points[..60] } }).to_string();
        let err = LandmarkSet::from_json(&short, "v2").unwrap_err().to_string();
        assert!(err.contains("60 landmarks; the iBUG scheme has 68"), "{err}");
        let huge = " ".repeat(MAX_LANDMARK_BYTES + 1);
        let err = LandmarkSet::from_json(&huge, "huge").unwrap_err().to_string();
        assert!(err.contains("a landmark file is at most 1048576 bytes"), "{err}");
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-9
    }

    #[test]
    fn the_frame_of_an_upright_face_is_the_identity() {
        let set = LandmarkSet::from_json(&ljson(&synthetic_ibug(), None), "synthetic").unwrap();
        let frame = set.frame(Units::Centimetres).unwrap();
        assert!(frame.rotation.abs_diff_eq(DMat3::IDENTITY, 1e-12), "{:?}", frame.rotation);
        assert!(close(frame.origin, DVec3::new(0.0, 1.6, 1.0)), "{}", frame.origin);
    }

    #[test]
    fn the_features_land_where_the_ibug_scheme_puts_them() {
        let p = synthetic_ibug();
        let set = LandmarkSet::from_json(&ljson(&p, None), "synthetic").unwrap();
        let frame = Frame { rotation: DMat3::IDENTITY, origin: DVec3::ZERO, scale: 1.0 };
        let f = set.face_landmarks(&frame).unwrap();
        assert!(close(f.chin, p[8]) && close(f.ears[0], p[0]) && close(f.ears[1], p[16]));
        assert!(close(f.mouth_corners[0], p[48]) && close(f.mouth_corners[1], p[54]));
        assert!(close(f.lip_line, (p[62] + p[66]) / 2.0), "{}", f.lip_line);
        assert!(close(f.subnasale, p[33]) && close(f.nose_tip, p[30]));
        assert!(close(f.eye_outer[0], p[36]) && close(f.eye_inner[0], p[39]));
        assert!(close(f.eye_inner[1], p[42]) && close(f.eye_outer[1], p[45]));
        assert!(close(f.upper_lid[0], (p[37] + p[38]) / 2.0) && close(f.lower_lid[1], (p[46] + p[47]) / 2.0));
        assert!(close(f.brow_outer[0], p[17]) && close(f.brow_inner[0], p[21]));
        assert!(close(f.brow_inner[1], p[22]) && close(f.brow_outer[1], p[26]));
    }

    #[test]
    fn a_moved_turned_scan_in_millimetres_comes_back_to_the_same_landmarks() {
        let p = synthetic_ibug();
        let upright = {
            let set = LandmarkSet::from_json(&ljson(&p, None), "synthetic").unwrap();
            set.face_landmarks(&set.frame(Units::Centimetres).unwrap()).unwrap()
        };
        let turn = DQuat::from_euler(glam::EulerRot::YXZ, 0.7, -0.3, 0.2);
        let moved: Vec<DVec3> = p.iter().map(|&q| turn * (q * 10.0) + DVec3::new(30.0, -120.0, 45.0)).collect();
        let set = LandmarkSet::from_json(&ljson(&moved, None), "moved").unwrap();
        let back = set.face_landmarks(&set.frame(Units::Millimetres).unwrap()).unwrap();
        for (a, b) in
            [(back.chin, upright.chin), (back.nose_tip, upright.nose_tip), (back.eye_outer[1], upright.eye_outer[1])]
        {
            assert!((a - b).length() < 1e-9, "{a} vs {b}");
        }
        assert!(matches!(set.frame(Units::Centimetres), Err(ImportError::Units { .. })), "mm read as cm");
    }

    #[test]
    fn labelled_groups_are_found_whatever_the_point_order() {
        // menpo's james.ljson orders its points chin, leye, reye, leyebrow,
        // nose, reyebrow, mouth: not the iBUG order. The labels say which is which.
        let p = synthetic_ibug();
        let groups = [
            (0..17, "chin"),
            (42..48, "leye"),
            (36..42, "reye"),
            (22..27, "leyebrow"),
            (27..36, "nose"),
            (17..22, "reyebrow"),
            (48..68, "mouth"),
        ];
        let mut points = Vec::new();
        let mut labels = Vec::new();
        for (range, label) in groups {
            let start = points.len();
            points.extend_from_slice(&p[range]);
            labels.push(json!({ "label": label, "mask": (start..points.len()).collect::<Vec<_>>() }));
        }
        let shuffled = LandmarkSet::from_json(&ljson(&points, Some(json!(labels))), "labelled").unwrap();
        let plain = LandmarkSet::from_json(&ljson(&p, None), "plain").unwrap();
        let frame = plain.frame(Units::Centimetres).unwrap();
        assert_eq!(shuffled.frame(Units::Centimetres).unwrap(), frame);
        assert_eq!(shuffled.face_landmarks(&frame).unwrap(), plain.face_landmarks(&frame).unwrap());
    }

    #[test]
    fn named_points_give_the_same_frame_and_name_what_is_missing() {
        let p = synthetic_ibug();
        let mut named = serde_json::Map::new();
        let pts = [
            ("chin", p[8]),
            ("ear-right", p[0]),
            ("ear-left", p[16]),
            ("mouth-corner-right", p[48]),
            ("mouth-corner-left", p[54]),
            ("lip-line", (p[62] + p[66]) / 2.0),
            ("subnasale", p[33]),
            ("nose-tip", p[30]),
            ("eye-outer-right", p[36]),
            ("eye-inner-right", p[39]),
            ("eye-inner-left", p[42]),
            ("eye-outer-left", p[45]),
            ("upper-lid-right", (p[37] + p[38]) / 2.0),
            ("upper-lid-left", (p[43] + p[44]) / 2.0),
            ("lower-lid-right", (p[40] + p[41]) / 2.0),
            ("lower-lid-left", (p[46] + p[47]) / 2.0),
            ("brow-outer-right", p[17]),
            ("brow-inner-right", p[21]),
            ("brow-inner-left", p[22]),
            ("brow-outer-left", p[26]),
        ];
        for (name, q) in pts {
            named.insert(name.into(), json!(q.to_array()));
        }
        let set = LandmarkSet::from_json(&Value::Object(named.clone()).to_string(), "named").unwrap();
        let f = set.face_landmarks(&set.frame(Units::Centimetres).unwrap()).unwrap();
        assert!((f.chin - DVec3::new(0.0, -12.6, 7.0)).length() < 1e-9, "origin between the ears: {}", f.chin);

        let mut missing = named.clone();
        missing.remove("subnasale");
        let err = LandmarkSet::from_json(&Value::Object(missing).to_string(), "named.json").unwrap_err();
        assert!(matches!(&err, ImportError::MissingLandmark { name, .. } if name == "subnasale"), "{err}");

        let mut swapped = named;
        for stem in
            ["ear", "mouth-corner", "eye-outer", "eye-inner", "upper-lid", "lower-lid", "brow-outer", "brow-inner"]
        {
            let (r, l) = (swapped[&format!("{stem}-right")].clone(), swapped[&format!("{stem}-left")].clone());
            swapped.insert(format!("{stem}-right"), l);
            swapped.insert(format!("{stem}-left"), r);
        }
        let set = LandmarkSet::from_json(&Value::Object(swapped).to_string(), "swapped").unwrap();
        let err = set.face_landmarks(&set.frame(Units::Centimetres).unwrap()).unwrap_err();
        assert!(err.to_string().contains("swapped"), "{err}");
    }

    #[test]
    fn aligned_landmarks_round_trip_through_named_json() {
        let set = LandmarkSet::from_json(&ljson(&synthetic_ibug(), None), "synthetic").unwrap();
        let f = set.face_landmarks(&set.frame(Units::Centimetres).unwrap()).unwrap();
        let back = LandmarkSet::from_json(&f.to_named_json(), "round trip").unwrap();
        let identity = Frame { rotation: DMat3::IDENTITY, origin: DVec3::ZERO, scale: 1.0 };
        assert_eq!(back.face_landmarks(&identity).unwrap(), f);
    }

    #[test]
    fn unusable_files_say_why() {
        let cases = [
            ("not json", "not JSON"),
            ("[1, 2]", "neither menpo"),
            (r#"{"groups": {"a": {"landmarks": {"points": [[0, 0, 0]]}}}}"#, "68 points"),
            (r#"{"chin": [0, 1]}"#, "\"chin\""),
        ];
        for (text, want) in cases {
            let err = LandmarkSet::from_json(text, "f.ljson").unwrap_err();
            assert!(err.to_string().contains(want), "{text}: {err}");
        }
    }
}
