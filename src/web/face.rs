//! `Face`: a face model, its expression state and its animation, with the
//! mesh kept in wasm memory. JS reads the mesh as typed arrays, never one
//! vertex at a time.

use js_sys::{Array, Float32Array, Uint32Array};
#[cfg(feature = "cpu-mesh")]
use js_sys::{Object, Reflect};
use wasm_bindgen::prelude::*;

use crate::expr::{
    quoted, Blinker, Easing, ExprError, Expression, Pose, Rig, TableRig, Timeline, Weights, BLINK_TIME_LIMIT,
    MAX_EXPRESSION_LENGTH, QUOTED_CHARS,
};
#[cfg(feature = "cpu-mesh")]
use crate::face::FaceMesher;
use crate::face::{self, FaceModel};
use crate::face::{CURVES, SAMPLES};
#[cfg(feature = "gltf-export")]
use crate::pde::{write_glb, write_glb_parts, GlbTexture, MeshArrays};
#[cfg(feature = "cpu-mesh")]
use crate::pde::{write_obj, write_obj_parts};
use crate::pde::{
    GridPlan, GridTables, Knots, Mesh, MeshOptions, Order, SolverOptions, DEFAULT_ORDER, DEFAULT_TANGENTS,
};

/// A distinct number for each face made, so that a view can tell faces apart.
fn next_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// A grid's tables ([`GridPlan`]), the rig as fit tables of that grid, and
/// the fit table of generation `written`.
struct Grid {
    plan: GridPlan,
    rig: TableRig,
    table: Vec<f32>,
    written: u64,
}

/// A morph under way: the timeline and the time (s) it started.
struct Morph {
    timeline: Timeline,
    start: f64,
}

/// A face: the neutral model, the expression asked for, what is shown now
/// (the same, or a frame of a morph, with a blink on top), and its mesh.
///
/// A change of state costs only the rig's check of the moved curves. The
/// fits are blended and the mesh is made when it is asked for (by the JS
/// API's arrays and exports, a view that draws the CPU mesh); a view that
/// evaluates the surface on the GPU asks for the fit table instead,
/// blended from the rig's tables, and reads the curves it frames and
/// overlays from it, so that it never needs the mesh. A new face makes none.
#[wasm_bindgen]
pub struct Face {
    id: u64,
    rig: Rig,
    /// The mesh of generation `meshed` (behind `generation` until asked for).
    mesh: Mesh,
    meshed: u64,
    /// The generation the rig's mesher last meshed (`solve` meshes apart).
    rig_meshed: u64,
    /// The grid's tables and the shown state's fit table, for a view that
    /// evaluates the surface, made when one first asks.
    grid: Option<Grid>,
    /// The expression asked for: what `expression()` returns.
    target: Expression,
    /// The expression on the mesh now, and its checked weights.
    shown: Expression,
    weights: Weights,
    morph: Option<Morph>,
    blinker: Option<Blinker>,
    /// Bumped whenever the mesh's positions change.
    generation: u64,
    /// Bumped whenever the mesh's shape (vertex count, triangles) changes.
    topology: u64,
    /// The solver route of [`Face::solve`], made on first use.
    #[cfg(feature = "cpu-mesh")]
    solver: Option<FaceMesher>,
}

fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// The largest whole number the JS API takes where it takes one: 2²⁴, up
/// to which every whole number is exact in f32 and f64 alike (the options'
/// own checks then bound each one further).
const MAX_WHOLE: f64 = 16_777_216.0;

/// `value`, given to the JS API as `name`, as the whole number it must be.
/// A JS number is a double, and wasm-bindgen's own conversion to an
/// integer would wrap 2³² + 2 to 2 and cut 31.5 to 31; this refuses both.
fn whole(name: &str, value: f64) -> Result<u32, JsError> {
    if value.is_finite() && value.fract() == 0.0 && (0.0..=MAX_WHOLE).contains(&value) {
        Ok(value as u32)
    } else {
        Err(JsError::new(&format!("{name} must be a whole number from 0 to {MAX_WHOLE}, not {value}")))
    }
}

/// `now`, the animation clock given to the JS API, as the time it must be:
/// finite seconds within [`BLINK_TIME_LIMIT`] (1e12) of 0 (a NaN clock
/// started a morph that never ended, and showed no blink).
fn clock(now: f64) -> Result<f64, JsError> {
    const _: () = assert!(BLINK_TIME_LIMIT == 1e12, "the message below names the limit");
    if now.is_finite() && now.abs() <= BLINK_TIME_LIMIT {
        Ok(now)
    } else {
        Err(JsError::new(&format!("the clock `now` must be a finite number of seconds within ±1e12, not {now}")))
    }
}

/// The text of an expression given from JS, its length checked before the
/// string is copied into wasm memory (a megabyte's copy alone took 37 ms).
fn expression_text(spec: &js_sys::JsString) -> Result<String, JsError> {
    if !spec.is_string() {
        return Err(JsError::new("the expression must be a string"));
    }
    let length = spec.length() as usize;
    if length > MAX_EXPRESSION_LENGTH {
        let start = String::from(spec.slice(0, QUOTED_CHARS as u32));
        return Err(JsError::new(&format!(
            "the expression starting {start:?} is {length} characters long; the longest read is {MAX_EXPRESSION_LENGTH} bytes"
        )));
    }
    Ok(String::from(spec))
}

/// The most weights [`Face::set_weights`] takes: one of each name there is
/// is fewer, so more is a mistake, answered before anything is read.
const MAX_WEIGHTS: u32 = 1024;

/// The state of a tracker's `names` and `values` (see [`Face::set_weights`]).
fn weights(names: &JsValue, values: &JsValue) -> Result<Expression, String> {
    let (Some(names), Some(values)) = (names.dyn_ref::<Array>(), values.dyn_ref::<Array>()) else {
        return Err("names and values must be arrays (of strings, and of numbers)".into());
    };
    let n = names.length();
    if n != values.length() || n > MAX_WEIGHTS {
        return Err(format!("{n} names and {} values: as many of each, at most {MAX_WEIGHTS}", values.length()));
    }
    let mut weights = Vec::with_capacity(n as usize);
    for k in 0..n {
        match (names.get(k).as_string(), values.get(k).as_f64()) {
            (Some(name), Some(value)) => weights.push((name, value)),
            _ => return Err(format!("names[{k}] must be a string and values[{k}] a number")),
        }
    }
    Expression::from_weights(weights.iter().map(|(n, v)| (n.as_str(), *v))).map_err(|e| e.to_string())
}

/// The expression in `spec`, with where it went wrong.
fn parse(spec: &str) -> Result<Expression, JsError> {
    Expression::parse(spec).map_err(|e| JsError::new(&format!("the expression {}: {e}", quoted(spec))))
}

#[wasm_bindgen]
impl Face {
    /// The built-in model `name` ("james" when absent), neutral.
    #[wasm_bindgen(constructor)]
    pub fn new(name: Option<String>) -> Result<Face, JsError> {
        let name = name.unwrap_or_else(|| face::BUILTIN_MODELS[0].to_string());
        let model = face::builtin(&name).ok_or_else(|| {
            JsError::new(&format!("no built-in model {name:?} (built-in: {})", face::BUILTIN_MODELS.join(", ")))
        })?;
        Face::of(model)
    }

    /// A face from a model file's text (the JSON of `src/face/FORMAT.md`).
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: js_sys::JsString) -> Result<Face, JsError> {
        if !text.is_string() {
            return Err(JsError::new("the model is invalid: it must be given as a string of JSON"));
        }
        // Measured before the text is copied into wasm memory: each UTF-16
        // unit is a byte or more of UTF-8.
        if text.length() as usize > face::MAX_MODEL_BYTES {
            return Err(JsError::new(&format!(
                "the model is invalid: it is {} characters long; a model file is at most {} bytes",
                text.length(),
                face::MAX_MODEL_BYTES
            )));
        }
        let text = String::from(text);
        let model = FaceModel::from_json(&text).map_err(|e| JsError::new(&format!("the model is invalid: {e}")))?;
        Face::of(model)
    }

    /// The names of the built-in models, the default first.
    #[wasm_bindgen(js_name = builtinModels)]
    pub fn builtin_models() -> Vec<String> {
        face::BUILTIN_MODELS.iter().map(|s| s.to_string()).collect()
    }

    /// The model's name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.rig.neutral().meta().name.clone()
    }

    /// The model's texture, as its file names it (relative to the model
    /// file, or a URL), or undefined.
    #[wasm_bindgen(getter)]
    pub fn texture(&self) -> Option<String> {
        self.rig.neutral().meta().texture.clone()
    }

    /// The expression asked for, written out in full (`smile:0.8, au2-left:0.5`).
    #[wasm_bindgen(getter)]
    pub fn expression(&self) -> String {
        self.target.to_string()
    }

    /// Sets the expression at once (stopping a morph). On an error (a bad
    /// string, or a state whose curves would cross) nothing changes.
    #[wasm_bindgen(js_name = setExpression)]
    pub fn set_expression(&mut self, spec: js_sys::JsString) -> Result<(), JsError> {
        let spec = expression_text(&spec)?;
        let state = parse(&spec)?;
        self.set_state(state).map_err(|e| JsError::new(&format!("the expression {}: {e}", quoted(&spec))))
    }

    /// Sets the expression at once from a tracker's weights (stopping a
    /// morph): `names[k]` (ARKit, FACS, VRM or everyday names) at
    /// `values[k]` in [0, 1], two arrays of the same length (at most 1024),
    /// with `setExpression`'s checks and no string to write or parse. On an
    /// error (an unknown or repeated name, a value that is not a number in
    /// [0, 1], a state whose curves would cross) nothing changes.
    #[wasm_bindgen(js_name = setWeights)]
    pub fn set_weights(&mut self, names: &JsValue, values: &JsValue) -> Result<(), JsError> {
        let set = weights(names, values).and_then(|state| self.set_state(state).map_err(|e| e.to_string()));
        set.map_err(|e| JsError::new(&format!("the weights: {e}")))
    }

    /// Starts a morph from what is shown now to `spec`, over `duration`
    /// seconds with a CSS easing ("ease", "linear", "cubic-bezier(…)"),
    /// starting at `now` (seconds within ±1e12, the clock later given to
    /// `tick`). The target is checked first; on an error nothing changes.
    #[wasm_bindgen(js_name = animateTo)]
    pub fn animate_to(&mut self, spec: js_sys::JsString, duration: f64, easing: &str, now: f64) -> Result<(), JsError> {
        let now = clock(now)?;
        let spec = expression_text(&spec)?;
        let to = parse(&spec)?;
        let easing: Easing = easing.parse().map_err(js_error)?;
        self.rig.face(&to).map_err(|e| JsError::new(&format!("the expression {}: {e}", quoted(&spec))))?;
        let from = self.current(now);
        let timeline = Timeline::morph(from, to.clone(), duration, easing).map_err(js_error)?;
        self.target = to;
        self.morph = Some(Morph { timeline, start: now });
        Ok(())
    }

    /// Idle blinking on or off (seeded, so a page reloads the same blinks).
    #[wasm_bindgen(js_name = setBlinking)]
    pub fn set_blinking(&mut self, on: bool, seed: u32) {
        self.blinker = on.then(|| Blinker::new(seed as u64));
    }

    /// Whether a morph is under way.
    #[wasm_bindgen(getter)]
    pub fn animating(&self) -> bool {
        self.morph.is_some()
    }

    /// Moves the animation to time `now` (seconds): the morph's frame and
    /// any blink. Returns whether the mesh changed. A clock that is not a
    /// finite time within ±1e12 s is refused and changes nothing; on a frame
    /// that cannot be shown the morph stops at the last good frame.
    pub fn tick(&mut self, now: f64) -> Result<bool, JsError> {
        let now = clock(now)?;
        let mut state = self.current(now);
        if self.morph.as_ref().is_some_and(|m| now - m.start >= m.timeline.duration()) {
            self.morph = None;
        }
        if let Some(blinker) = &mut self.blinker {
            state = blinker.apply(&state, now);
        }
        if state == self.shown {
            return Ok(false);
        }
        if let Err(e) = self.show(&state) {
            self.morph = None;
            return Err(js_error(e));
        }
        Ok(true)
    }

    /// Re-rigs the face for other solver and mesh parameters (Fourier modes
    /// N, the PDE's a, points per patch nu × nv, and the PDE's order, 4 or
    /// 6, default 6, with at order 6 its tangent scheme, "c2" by default,
    /// "central" or "spline"; and where each patch meets its inner curves,
    /// "centripetal" by default, "chord" or "shared"), keeping the
    /// expression. On an error nothing changes.
    // The JS API's positional parameters, each optional after nv.
    #[allow(clippy::too_many_arguments)]
    #[wasm_bindgen(js_name = setParameters)]
    pub fn set_parameters(
        &mut self,
        modes: f64,
        a: f64,
        nu: f64,
        nv: f64,
        order: Option<f64>,
        tangents: Option<String>,
        knots: Option<String>,
    ) -> Result<(), JsError> {
        let (modes, nu, nv) = (whole("modes", modes)? as usize, whole("nu", nu)? as usize, whole("nv", nv)? as usize);
        let order = match order {
            None => DEFAULT_ORDER,
            Some(n) => Order::try_from(whole("order", n)?).map_err(js_error)?,
        };
        let tangents = tangents.map_or(Ok(DEFAULT_TANGENTS), |name| name.parse()).map_err(js_error)?;
        let knots = knots.map_or(Ok(Knots::default()), |name| name.parse()).map_err(js_error)?;
        let options = SolverOptions::default().with_order(order).with_tangents(tangents).with_knots(knots);
        let options = options.with_modes(modes).with_a(a);
        self.rerig(&options, &MeshOptions::default().with_grid(nu, nv))
    }

    /// Re-rigs the face at order 4 or 6 with that order's configuration:
    /// at 4 the paper's (eq. 1 as printed, a = 1), at 6 the default (a =
    /// 0.5, C2 tangents); keeping N, nu × nv and the expression. On an
    /// error nothing changes.
    #[wasm_bindgen(js_name = setOrder)]
    pub fn set_order(&mut self, order: f64) -> Result<(), JsError> {
        let order = whole("order", order)?;
        let (modes, mesh_options) = (self.rig.mesher().options().modes, self.rig.mesher().mesh_options().clone());
        let options = match Order::try_from(order).map_err(js_error)? {
            Order::Fourth => SolverOptions::paper(),
            Order::Sixth => SolverOptions::default().with_order(Order::Sixth),
        };
        self.rerig(&options.with_modes(modes), &mesh_options)
    }

    /// The PDE's order: 4 or 6.
    #[wasm_bindgen(getter)]
    pub fn order(&self) -> u32 {
        self.rig.mesher().options().order.number()
    }

    /// At order 6, how the tangents are estimated: "c2", "central" or "spline".
    #[wasm_bindgen(getter)]
    pub fn tangents(&self) -> String {
        self.rig.mesher().options().tangents.name().to_string()
    }

    /// Where each patch meets its inner curves: "centripetal", "chord" or "shared".
    #[wasm_bindgen(getter)]
    pub fn knots(&self) -> String {
        self.rig.options().knots.name().to_string()
    }

    /// Fourier modes N.
    #[wasm_bindgen(getter)]
    pub fn modes(&self) -> usize {
        self.rig.mesher().options().modes
    }

    /// The PDE's parameter a.
    #[wasm_bindgen(getter)]
    pub fn a(&self) -> f64 {
        self.rig.mesher().options().a
    }

    /// Mesh points per patch along u.
    #[wasm_bindgen(getter)]
    pub fn nu(&self) -> usize {
        self.rig.mesher().mesh_options().nu
    }

    /// Mesh points per patch along v.
    #[wasm_bindgen(getter)]
    pub fn nv(&self) -> usize {
        self.rig.mesher().mesh_options().nv
    }

    /// Re-solves the mesh the long way, for comparison and benchmarks: the
    /// shown expression's curves are moved, refitted (Fourier coefficients
    /// and remainders, eqs. 2–6) and meshed, instead of blending the rig's
    /// fits. The mesh is the same to rounding.
    #[cfg(feature = "cpu-mesh")]
    pub fn solve(&mut self) -> Result<(), JsError> {
        let model = self.shown.apply(self.rig.neutral()).map_err(js_error)?;
        let solver = match &mut self.solver {
            Some(solver) => solver,
            None => self.solver.insert(
                FaceMesher::new(self.rig.mesher().options(), self.rig.mesher().mesh_options()).map_err(js_error)?,
            ),
        };
        solver.update(&model, &mut self.mesh).map_err(js_error)?;
        self.generation += 1;
        self.meshed = self.generation;
        Ok(())
    }

    /// Vertices of the mesh.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> usize {
        self.mesh.positions().len()
    }

    /// The mesh's positions, x y z per vertex (a copy).
    #[cfg(feature = "cpu-mesh")]
    pub fn positions(&mut self) -> Float32Array {
        Float32Array::from(self.remeshed().positions().as_flattened())
    }

    /// The mesh's unit normals, x y z per vertex (a copy).
    #[cfg(feature = "cpu-mesh")]
    pub fn normals(&mut self) -> Float32Array {
        Float32Array::from(self.remeshed().normals().as_flattened())
    }

    /// The expression on the surface now: what is asked for, or a frame of
    /// a morph, with any blink (written out in full, as `expression`).
    #[wasm_bindgen(getter, js_name = shownExpression)]
    pub fn shown_expression(&self) -> String {
        self.shown.to_string()
    }

    /// Whether the CPU mesh of the state shown now is made (or, in a build
    /// without the CPU mesher, was given by [`adoptMesh`](Self::adopt_mesh)).
    #[wasm_bindgen(getter)]
    pub fn meshed(&self) -> bool {
        self.meshed == self.generation
    }

    /// Takes `positions` and `normals` (x y z per vertex, as
    /// `positions()` and `normals()` of a solver-build face in the state
    /// shown now give them) as this state's CPU mesh, for a view on the
    /// CPU path: the WebGPU widget build has no CPU mesher of its own (the
    /// element gets the mesh from the solver build). Refused, changing
    /// nothing, where the lengths are not this face's or a number is not finite.
    #[cfg(not(feature = "cpu-mesh"))]
    #[wasm_bindgen(js_name = adoptMesh)]
    pub fn adopt_mesh(&mut self, positions: &[f32], normals: &[f32]) -> Result<(), JsError> {
        let want = 3 * self.mesh.positions().len();
        if positions.len() != want || normals.len() != want {
            return Err(JsError::new(&format!(
                "adoptMesh: {} positions and {} normals given; this face's mesh takes {want} numbers each",
                positions.len(),
                normals.len()
            )));
        }
        if let Some(k) = positions.iter().chain(normals).position(|x| !x.is_finite()) {
            let (what, k) = if k < want { ("positions", k) } else { ("normals", k - want) };
            return Err(JsError::new(&format!("adoptMesh: {what}[{k}] is not a finite number")));
        }
        self.mesh.set_vertices(positions.as_chunks::<3>().0, normals.as_chunks::<3>().0);
        self.meshed = self.generation;
        Ok(())
    }

    /// The surface's (U, V) per vertex (conventions §3; a copy).
    pub fn uvs(&self) -> Float32Array {
        Float32Array::from(self.mesh.uvs().as_flattened())
    }

    /// Triangles, three vertex indices each, counter-clockwise seen from
    /// the side the normals point to (a copy).
    pub fn indices(&self) -> Uint32Array {
        Uint32Array::from(self.mesh.indices())
    }

    /// `{positions, normals, uvs, indices}` in one object.
    #[cfg(feature = "cpu-mesh")]
    pub fn mesh(&mut self) -> Result<Object, JsError> {
        let out = Object::new();
        let set = |key: &str, value: JsValue| Reflect::set(&out, &key.into(), &value).map(|_| ());
        set("positions", self.positions().into())
            .and_then(|_| set("normals", self.normals().into()))
            .and_then(|_| set("uvs", self.uvs().into()))
            .and_then(|_| set("indices", self.indices().into()))
            .map_err(|_| JsError::new("could not build the mesh object"))?;
        Ok(out)
    }

    /// The mesh as Wavefront OBJ (welded, with normals and texture
    /// coordinates; material `face` of `face.mtl`), with the eyes and the
    /// mouth's interior as objects of their own, each in its material, and
    /// the surface's openings left out where they are open; with
    /// `surface_only`, the PDE surface alone.
    #[cfg(feature = "cpu-mesh")]
    #[wasm_bindgen(js_name = toObj)]
    pub fn to_obj(&mut self, surface_only: Option<bool>) -> String {
        let header = format!("pde-face mesh of model {:?}, expression {:?}", self.name(), self.shown_expression());
        let export = (!surface_only.unwrap_or(false)).then(|| self.export());
        let mesh = self.remeshed();
        let mut out = Vec::new();
        match &export {
            Some(export) => write_obj_parts(&export.obj(mesh.into()), &header, &mut out),
            None => write_obj(mesh, &header, &mut out),
        }
        .expect("writing to memory cannot fail");
        String::from_utf8(out).expect("OBJ text is UTF-8")
    }

    /// The material library `face.mtl` that [`to_obj`](Self::to_obj)'s
    /// file names (`pde::mtl`): white and matte, with `texture` (a
    /// file name, relative to the `.mtl`) as its diffuse map. Undefined
    /// names the model's own texture (`james.jpg` for the default face: the
    /// package's `assets/james.jpg`), the empty string none.
    /// Only in the solver build, with glTF export: the widget has no use
    /// for it, and it would cost each widget build about 0.8 KB gzipped.
    /// With the eyes and the mouth's interior (as `toObj` writes them),
    /// their materials too (sclera, iris, pupil, teeth, gums, tongue,
    /// mouth); with `surface_only`, `face` alone.
    #[cfg(feature = "gltf-export")]
    #[wasm_bindgen(js_name = toMtl)]
    pub fn to_mtl(&self, texture: Option<String>, surface_only: Option<bool>) -> Result<String, JsError> {
        let texture = match texture {
            None => self.texture(),
            Some(name) if name.is_empty() => None,
            Some(name) => Some(name),
        };
        let library = if surface_only.unwrap_or(false) {
            crate::pde::mtl(texture.as_deref())
        } else {
            crate::pde::mtl_parts(&self.export().obj_materials(texture.as_deref()))
        };
        library.map_err(|e| JsError::new(&e.to_string()))
    }

    /// The mesh as binary glTF 2.0 (`.glb`, in metres; see
    /// `pde::write_glb`), with `texture`'s file bytes (`mimeType`
    /// "image/jpeg" or "image/png") as its base colour when given.
    /// With the eyes and the mouth's interior as meshes (nodes) of their
    /// own, each with its material, and the surface's openings left out
    /// where they are open; with `surface_only`, the PDE surface alone.
    #[cfg(all(feature = "gltf-export", feature = "cpu-mesh"))]
    #[wasm_bindgen(js_name = toGlb)]
    pub fn to_glb(
        &mut self,
        texture: Option<Vec<u8>>,
        mime_type: Option<String>,
        surface_only: Option<bool>,
    ) -> Result<Vec<u8>, JsError> {
        let name = self.name();
        if surface_only.unwrap_or(false) {
            return glb(self.remeshed().into(), &name, texture, mime_type);
        }
        let export = self.export();
        let mesh = self.remeshed();
        let mime_type = mime_type.unwrap_or_default();
        let texture = texture.as_deref().map(|bytes| GlbTexture { bytes, mime_type: &mime_type });
        let (colour, textured) = if texture.is_some() { ([1.0; 4], true) } else { (crate::pde::PLAIN_SKIN, false) };
        write_glb_parts(&export.glb(mesh.into(), &name, colour, textured), &name, texture).map_err(js_error)
    }

    /// The names in the expression that move nothing on this face (tracker
    /// names with no counterpart), to report rather than drop.
    #[wasm_bindgen(js_name = unsupportedNames)]
    pub fn unsupported_names(&self) -> Vec<String> {
        self.target.unsupported().map(|n| n.as_str().to_string()).collect()
    }
}

/// A glTF of `mesh` with the texture file `texture` of `mime_type`.
#[cfg(feature = "gltf-export")]
fn glb(
    mesh: MeshArrays<'_>,
    name: &str,
    texture: Option<Vec<u8>>,
    mime_type: Option<String>,
) -> Result<Vec<u8>, JsError> {
    let mime_type = mime_type.unwrap_or_default();
    let texture = texture.as_deref().map(|bytes| GlbTexture { bytes, mime_type: &mime_type });
    write_glb(mesh, name, texture).map_err(js_error)
}

/// A mesh's arrays as `Face.mesh()` gives them (x y z, x y z, U V per
/// vertex, three indices per triangle) as binary glTF 2.0, named `name`,
/// with a texture file as its base colour when given: the widget's
/// `toGlb()` hands its face's mesh to the solver build through this.
#[cfg(feature = "gltf-export")]
#[wasm_bindgen(js_name = meshToGlb)]
pub fn mesh_to_glb(
    positions: &[f32],
    normals: &[f32],
    uvs: &[f32],
    indices: &[u32],
    name: &str,
    texture: Option<Vec<u8>>,
    mime_type: Option<String>,
) -> Result<Vec<u8>, JsError> {
    let (positions, p_rest) = positions.as_chunks::<3>();
    let (normals, n_rest) = normals.as_chunks::<3>();
    let (uvs, t_rest) = uvs.as_chunks::<2>();
    if !(p_rest.is_empty() && n_rest.is_empty() && t_rest.is_empty()) {
        return Err(JsError::new("meshToGlb: positions and normals come in threes, uvs in twos"));
    }
    glb(MeshArrays { positions, normals, uvs, indices }, name, texture, mime_type)
}

/// `state` checked on a new `rig`, and the rig's mesh shape (its
/// triangles and texture coordinates; the positions are made when first
/// asked for): what a face shows first. A view on the GPU path draws its
/// first frame, framed by the curves of the fit table, without a CPU mesh.
fn shown_on(rig: &mut Rig, state: &Expression) -> Result<(Mesh, Weights), JsError> {
    let weights = rig.check(state).map_err(js_error)?;
    Ok((rig.mesher().new_mesh(), weights))
}

/// The generation a new rig's mesh and mesher are at: before any, so that
/// the first that asks for a mesh makes it.
const UNMESHED: u64 = 0;

/// Rust-side helpers, for the view and the tests.
impl Face {
    /// Rigs the face again with these options, keeping the expression; on
    /// an error nothing changes.
    fn rerig(&mut self, options: &SolverOptions, mesh_options: &MeshOptions) -> Result<(), JsError> {
        let mut rig = Rig::new(self.rig.neutral(), options, mesh_options).map_err(js_error)?;
        let (mesh, weights) = shown_on(&mut rig, &self.shown)?;
        self.weights = weights;
        self.rig = rig;
        self.mesh = mesh;
        self.grid = None;
        #[cfg(feature = "cpu-mesh")]
        {
            self.solver = None;
        }
        self.generation += 1;
        self.topology += 1;
        (self.meshed, self.rig_meshed) = (UNMESHED, UNMESHED);
        Ok(())
    }

    fn of(model: FaceModel) -> Result<Face, JsError> {
        let mut rig = Rig::new(&model, &SolverOptions::default(), &MeshOptions::default()).map_err(js_error)?;
        let (mesh, weights) = shown_on(&mut rig, &Expression::neutral())?;
        Ok(Face {
            id: next_id(),
            rig,
            mesh,
            meshed: UNMESHED,
            rig_meshed: UNMESHED,
            grid: None,
            target: Expression::neutral(),
            shown: Expression::neutral(),
            weights,
            morph: None,
            blinker: None,
            generation: 1,
            topology: 1,
            #[cfg(feature = "cpu-mesh")]
            solver: None,
        })
    }

    /// The morph's frame at `now`, or the target when none runs (no blink).
    fn current(&self, now: f64) -> Expression {
        match &self.morph {
            Some(m) => m.timeline.sample(now - m.start),
            None => self.target.clone(),
        }
    }

    /// Shows `state`: the rig checks it (its fit, table or mesh follow when
    /// asked for). On an error nothing changes.
    /// Makes `state` the expression asked for and shows it at once, ending
    /// a morph; on an error nothing changes.
    fn set_state(&mut self, state: Expression) -> Result<(), ExprError> {
        self.show(&state)?;
        self.target = state;
        self.morph = None;
        Ok(())
    }

    fn show(&mut self, state: &Expression) -> Result<(), ExprError> {
        self.weights = self.rig.check(state)?;
        self.shown = state.clone();
        self.generation += 1;
        Ok(())
    }

    /// The mesh of the shown state: made now if it is behind, or, in a
    /// build without the CPU mesher, as [`adoptMesh`](Self::adopt_mesh) gave
    /// it (an error where it gave none for this state).
    pub fn mesh_now(&mut self) -> Result<&Mesh, JsError> {
        #[cfg(feature = "cpu-mesh")]
        return Ok(self.remeshed());
        #[cfg(not(feature = "cpu-mesh"))]
        match self.meshed() {
            true => Ok(&self.mesh),
            false => Err(JsError::new(
                "the CPU mesh of the state shown now was not given: this build (webgpu) has no CPU mesher, \
                 so a view on the CPU path draws the mesh that Face.adoptMesh takes from the solver build",
            )),
        }
    }

    /// The mesh of the shown state, made now if it is behind.
    #[cfg(feature = "cpu-mesh")]
    fn remeshed(&mut self) -> &Mesh {
        if self.meshed != self.generation {
            self.remesh();
        }
        &self.mesh
    }

    /// The rig, its mesher holding the shown state's mesh (whose curves
    /// the overlays draw), and the mesh with it.
    #[cfg(feature = "cpu-mesh")]
    pub fn rig_now(&mut self) -> &Rig {
        if self.rig_meshed != self.generation {
            self.remesh();
        }
        &self.rig
    }

    #[cfg(feature = "cpu-mesh")]
    fn remesh(&mut self) {
        self.rig.fit_checked(&self.weights);
        self.rig.mesh_fitted(&mut self.mesh);
        (self.meshed, self.rig_meshed) = (self.generation, self.generation);
    }

    /// The mesh as last made: its triangles, texture coordinates and
    /// shape are those of every state (only positions and normals follow
    /// [`Face::mesh_now`]).
    pub fn mesh_shape(&self) -> &Mesh {
        &self.mesh
    }

    /// Brings the grid's tables, and the shown state's fit table in their
    /// layout (`pde::grid`), up to date, for a view that evaluates the
    /// surface on the GPU; [`Face::grid`] reads them.
    pub fn grid_now(&mut self) -> Result<(), JsError> {
        let grid = match &mut self.grid {
            Some(grid) => grid,
            None => {
                let mesher = self.rig.mesher();
                let mut plan =
                    GridPlan::new(CURVES, SAMPLES, mesher.options(), mesher.mesh_options()).map_err(js_error)?;
                let rig = self.rig.tables(&mut plan);
                self.grid.insert(Grid { plan, rig, table: Vec::new(), written: 0 })
            }
        };
        if grid.written != self.generation {
            grid.rig.blend(&self.weights, &mut grid.table);
            grid.written = self.generation;
        }
        Ok(())
    }

    /// The shown state's generating curves as the surface carries them,
    /// into `out` (see `pde::Mesher::curve_points`): read from the fit
    /// table where `from_table` (a view on the GPU path, which then needs
    /// no CPU mesh), else from the rig's mesh; always from the table in a
    /// build without the CPU mesher.
    pub fn curves_into(&mut self, from_table: bool, out: &mut Vec<[f32; 3]>) -> Result<(), JsError> {
        #[cfg(feature = "cpu-mesh")]
        if !from_table {
            self.rig_now().mesher().curve_points(out);
            return Ok(());
        }
        // Without the CPU mesher every curve comes from the table.
        #[cfg(not(feature = "cpu-mesh"))]
        let _ = from_table;
        self.grid_now()?;
        let (tables, fit) = self.grid().expect("made just above");
        tables.curve_points(fit, out);
        Ok(())
    }

    /// The grid's tables and the fit table as [`Face::grid_now`] left them.
    pub fn grid(&self) -> Option<(&GridTables, &[f32])> {
        self.grid.as_ref().map(|g| (g.plan.tables(), &g.table[..]))
    }

    /// The rig, whose mesher made the mesh (for the overlays).
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The expression on the mesh now.
    pub fn shown(&self) -> &Expression {
        &self.shown
    }

    /// The pose of the state on the mesh now: the eyes' and the jaw's turns.
    pub fn pose(&self) -> Pose {
        self.rig.pose(&self.weights)
    }

    /// The state shown as a file holds it: the openings left out of the
    /// surface, the eyes and the mouth's interior as parts.
    #[cfg(any(feature = "cpu-mesh", feature = "gltf-export"))]
    fn export(&self) -> crate::face::Export {
        let anatomy = self.rig.neutral().anatomy();
        let mesh = &self.mesh;
        let knots = self.rig.mesher().options().u_knots;
        crate::face::Export::new(anatomy, &self.pose().parts(anatomy), mesh.uvs(), mesh.indices(), &knots)
    }

    /// (face, shape, positions) versions: a view re-uploads what changed.
    pub fn versions(&self) -> (u64, u64, u64) {
        (self.id, self.topology, self.generation)
    }
}

#[cfg(all(test, target_arch = "wasm32", feature = "cpu-mesh"))]
mod tests {
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// A JS array of `items`.
    fn array<T: Copy>(items: &[T], js: impl Fn(T) -> JsValue) -> JsValue {
        JsValue::from(items.iter().map(|&x| js(x)).collect::<Array>())
    }

    fn message(e: JsError) -> String {
        js_sys::Error::from(JsValue::from(e)).message().into()
    }

    #[test]
    fn a_trackers_weights_set_the_state_and_bad_ones_change_nothing() {
        let mut face = Face::new(None).unwrap_or_else(|_| panic!("james loads"));
        let names = array(&["jawOpen", "mouthSmileLeft", "AU2-left"], JsValue::from_str);
        let values = array(&[0.4, 1.0, 0.0], JsValue::from_f64);
        face.set_weights(&names, &values).unwrap_or_else(|e| panic!("{}", message(e)));
        let asked = Expression::parse("jawOpen:0.4, mouthSmileLeft, au2-left:0").unwrap();
        assert_eq!(face.expression(), asked.to_string());
        assert_eq!(face.shown(), &asked);
        // Again, with a generation moved for the view.
        let generation = face.versions().2;
        face.set_weights(&names, &array(&[0.5, 0.25, 1.0], JsValue::from_f64))
            .unwrap_or_else(|e| panic!("{}", message(e)));
        assert_eq!(face.expression(), "jawOpen:0.5, mouthSmileLeft:0.25, au2-left");
        assert!(face.versions().2 > generation);
        let good = face.expression();
        let one = array(&["jawOpen"], JsValue::from_str);
        let many = array(&vec!["jawOpen"; 2000], JsValue::from_str);
        let bad: &[(JsValue, JsValue, &str)] = &[
            (JsValue::from_str("jawOpen"), array(&[0.4], JsValue::from_f64), "names and values must be arrays"),
            (one.clone(), JsValue::from_str("0.4"), "names and values must be arrays"),
            (one.clone(), JsValue::from(Float32Array::from(&[0.4f32][..])), "names and values must be arrays"),
            (one.clone(), array(&[0.1, 0.2], JsValue::from_f64), "1 names and 2 values: as many of each"),
            (array(&[1.0], JsValue::from_f64), array(&[0.4], JsValue::from_f64), "names[0] must be a string"),
            (one.clone(), array(&["0.4"], JsValue::from_str), "values[0] a number"),
            (one.clone(), array(&[f64::NAN], JsValue::from_f64), "the intensity of jawOpen is NaN"),
            (one.clone(), array(&[f64::INFINITY], JsValue::from_f64), "the intensity of jawOpen is inf"),
            (one.clone(), array(&[1.5], JsValue::from_f64), "intensities run from 0 to 1"),
            (array(&["jawOpne"], JsValue::from_str), array(&[0.4], JsValue::from_f64), "did you mean jawOpen"),
            (
                array(&["smile", "SMILE"], JsValue::from_str),
                array(&[0.4, 0.5], JsValue::from_f64),
                "smile is given twice",
            ),
            (
                many.clone(),
                array(&vec![0.0; 2000], JsValue::from_f64),
                "2000 names and 2000 values: as many of each, at most 1024",
            ),
        ];
        for (names, values, says) in bad {
            let e = message(face.set_weights(names, values).expect_err(says));
            assert!(e.starts_with("the weights: ") && e.contains(says), "{e}");
            assert_eq!(face.expression(), good, "{says}: the state changed");
        }
    }

    #[test]
    fn a_face_drawn_from_its_fit_table_is_never_meshed() {
        let mut face = Face::new(None).unwrap_or_else(|_| panic!("james loads"));
        face.set_expression(js_sys::JsString::from("smile:0.8, blink:0.3")).unwrap_or_else(|_| panic!("a good state"));
        let mut curves = Vec::new();
        face.curves_into(true, &mut curves).unwrap_or_else(|_| panic!("the grid is made"));
        assert!(!face.meshed(), "the curves of the fit table made a mesh");
        // They are the mesh's rows at the curves' knots (every knot is a
        // row at the default 31 rows per patch).
        let (nu, nv) = (face.nu(), face.nv());
        assert_eq!((nu - 1) % 3, 0);
        let tolerance = 1e-5 * face.rig().neutral().size() as f32;
        let mesh = face.mesh_now().unwrap_or_else(|_| panic!("meshed"));
        assert_eq!(curves.len(), CURVES * nv);
        for (c, curve) in curves.chunks(nv).enumerate() {
            let row = c / 3 * (nu - 1) + c % 3 * (nu - 1) / 3;
            for (j, p) in curve.iter().enumerate() {
                let q = mesh.positions()[row * nv + j];
                assert!((0..3).all(|k| (p[k] - q[k]).abs() < tolerance), "curve {c}, point {j}: {p:?} against {q:?}");
            }
        }
        assert!(face.meshed());
    }
}
