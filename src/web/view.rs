//! `View`: the renderer on a canvas, with an orbit camera.
//!
//! Which backend a view gets is fixed when the wasm is built: the `webgpu`
//! variant asks the browser for WebGPU, the `webgl` variant for WebGL2 (the
//! JS entry loads the second only where the first has no adapter). A view
//! draws with a [`Gpu`], its own (`View.create`) or one that many views
//! share (`View.on`); see `gpu.rs`.

use std::rc::Rc;

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;
#[cfg(feature = "webgl")]
use {wasm_bindgen::JsCast, web_sys::CanvasRenderingContext2d};

use super::face::Face;
use super::gpu::{err, Gpu, Stage};
use crate::expr::{Overlay, OverlayOptions};
use crate::render::{Bounds, Camera, Lines, MeshData, Renderer, Style, SurfaceData};
use glam::Vec3;

/// A canvas, the renderer drawing on it, and the camera.
#[wasm_bindgen]
pub struct View {
    stage: Rc<Stage>,
    target: Target,
    /// The drawing size in device pixels.
    size: (u32, u32),
    renderer: Renderer,
    camera: Option<Camera>,
    /// Angles and zoom asked for before the first mesh framed the camera.
    pending: (f32, f32, f32),
    style: Style,
    /// A breath's small lift of the camera target, in units of the face's size.
    breath: f32,
    /// The face versions on the GPU (see [`Face::versions`]).
    uploaded: Option<(u64, u64, u64)>,
    /// The lines over the face, and the face versions they were made for.
    overlay: Overlay,
    overlaid: Option<(u64, u64, u64)>,
    /// The shown state's curves, for the overlay and the framing (scratch).
    curves: Vec<[f32; 3]>,
    path: Path,
    look: Look,
    /// Whether the anatomy on the GPU has the eyes turned by `look`.
    looking: bool,
}

/// What the eyes follow (the element's `look-at`): nothing (the
/// expression's gaze alone), the camera, or a point of the view.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Look {
    Rest,
    Camera,
    /// The view's (x, y), −1 to 1 from the left and bottom edges.
    Point(f32, f32),
}

/// How a view gets the surface's points: evaluated on the GPU
/// from the fit (the default), or from the CPU mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    Gpu,
    Cpu,
}

impl Path {
    fn name(self) -> &'static str {
        match self {
            Path::Gpu => "gpu",
            Path::Cpu => "cpu",
        }
    }
}

/// Where a view's frames go: on WebGPU the canvas's own context,
/// configured on the shared device.
#[cfg(not(feature = "webgl"))]
struct Target {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
}

/// Where a view's frames go: on WebGL2 they are drawn on the `Gpu`'s
/// canvas, then copied into this canvas's 2D context.
#[cfg(feature = "webgl")]
struct Target(CanvasRenderingContext2d);

/// The frame to draw into, or none when the browser skips this one.
fn frame(
    surface: &wgpu::Surface<'static>,
    device: &wgpu::Device,
    config: &wgpu::SurfaceConfiguration,
) -> Result<Option<wgpu::SurfaceTexture>, JsError> {
    match surface.get_current_texture() {
        wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => Ok(Some(frame)),
        wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => Ok(None),
        wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
            surface.configure(device, config);
            Err(JsError::new("context-lost: the canvas's surface was lost; reconfigured"))
        }
        wgpu::CurrentSurfaceTexture::Validation => {
            Err(JsError::new("the canvas's surface reported a validation error"))
        }
    }
}

#[wasm_bindgen]
impl View {
    /// Opens a GPU of its own for `canvas` (see `Gpu.open`, whose errors it
    /// gives) and puts a view on it. Many views on one page should share a
    /// `Gpu` instead (`View.on`): browsers cap WebGL contexts at about 16.
    pub async fn create(canvas: HtmlCanvasElement) -> Result<View, JsError> {
        let gpu = Gpu::open().await?;
        View::on(&gpu, canvas)
    }

    /// A view of `canvas` on a shared `gpu`. The canvas's size in device
    /// pixels is taken as it is; call `resize` when it changes. On WebGL2
    /// the canvas gets a 2D context (the frames are copied into it), so it
    /// must have no other.
    pub fn on(gpu: &Gpu, canvas: HtmlCanvasElement) -> Result<View, JsError> {
        let stage = gpu.stage().clone();
        if let Some(why) = stage.lost() {
            return Err(JsError::new(&why));
        }
        let size = (canvas.width().max(1), canvas.height().max(1));
        #[cfg(feature = "webgl")]
        let target = Target(
            canvas
                .get_context("2d")
                .ok()
                .flatten()
                .and_then(|c| c.dyn_into::<CanvasRenderingContext2d>().ok())
                .ok_or_else(|| JsError::new("the canvas has a context of another kind; a view needs a fresh one"))?,
        );
        #[cfg(not(feature = "webgl"))]
        let target = {
            let canvases = &stage.canvases;
            let surface = canvases
                .instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
                .map_err(|e| err("webgpu-unsupported", e))?;
            let format = canvases.config.format;
            if !surface.get_capabilities(&canvases.adapter).formats.contains(&format) {
                return Err(JsError::new("the canvas does not offer the format the GPU draws in"));
            }
            let config = wgpu::SurfaceConfiguration { width: size.0, height: size.1, ..canvases.config.clone() };
            surface.configure(stage.gpu.device(), &config);
            Target { surface, config }
        };
        Ok(View {
            renderer: Renderer::on(stage.gpu.clone()),
            target,
            size,
            camera: None,
            pending: (0.0, 0.0, 1.0),
            style: Style::default(),
            breath: 0.0,
            uploaded: None,
            overlay: Overlay::default(),
            overlaid: None,
            curves: Vec::new(),
            path: if stage.surface_path { Path::Gpu } else { Path::Cpu },
            look: Look::Rest,
            looking: false,
            stage,
        })
    }

    /// "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.stage.backend.to_string()
    }

    /// Where the surface's points come from: "gpu", evaluated in the vertex
    /// shader from the state's fit (the default: an expression change
    /// uploads the fit table alone), or "cpu", the CPU mesh uploaded whole.
    #[wasm_bindgen(getter)]
    pub fn path(&self) -> String {
        self.path.name().to_string()
    }

    /// Sets [`path`](Self::path): "gpu" or "cpu". The next draw uploads
    /// the face anew; the camera stays. An unknown name is an error and
    /// the path stays. Where the GPU cannot evaluate the surface (WebGL2
    /// without float targets) "gpu" keeps "cpu", and `path` says so.
    #[wasm_bindgen(js_name = setPath)]
    pub fn set_path(&mut self, name: &str) -> Result<(), JsError> {
        let path = match name {
            "gpu" if self.stage.surface_path => Path::Gpu,
            "gpu" => Path::Cpu,
            "cpu" => Path::Cpu,
            _ => return Err(JsError::new(&format!("path: {name:?} is not \"gpu\" or \"cpu\""))),
        };
        if path != self.path {
            self.path = path;
            self.uploaded = None;
            self.overlaid = None;
        }
        Ok(())
    }

    /// The adapter's name, as the browser reports it (may be empty).
    #[wasm_bindgen(getter)]
    pub fn adapter(&self) -> String {
        self.stage.adapter_name.clone()
    }

    /// Samples per pixel: 4 with multisampling, else 1.
    #[wasm_bindgen(getter)]
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }

    /// The drawing size in device pixels (CSS size × devicePixelRatio).
    pub fn resize(&mut self, width: u32, height: u32) {
        let max = self.renderer.device().limits().max_texture_dimension_2d;
        let size = (width.clamp(1, max), height.clamp(1, max));
        if size == self.size {
            return;
        }
        self.size = size;
        #[cfg(not(feature = "webgl"))]
        if self.stage.lost().is_none() {
            let Target { surface, config } = &mut self.target;
            (config.width, config.height) = size;
            surface.configure(self.renderer.device(), config);
        }
    }

    /// Sets the texture: `width × height` RGBA pixels, rows from the top.
    /// Given a `key` (its URL, say), the texture is kept on the `Gpu` under
    /// it for other views to share (`shareTexture`) while any shows it.
    #[wasm_bindgen(js_name = setTexture)]
    pub fn set_texture(&mut self, width: u32, height: u32, rgba: &[u8], key: Option<String>) -> Result<(), JsError> {
        self.usable()?;
        self.renderer.set_texture(width, height, rgba).map_err(|e| err("the texture", e))?;
        if let (Some(key), Some(texture)) = (key, self.renderer.texture()) {
            self.stage.keep_texture(key, texture);
        }
        Ok(())
    }

    /// Shows the texture another view on this `Gpu` set under `key`, if one
    /// still shows it: true then, and no pixels need decoding.
    #[wasm_bindgen(js_name = shareTexture)]
    pub fn share_texture(&mut self, key: &str) -> bool {
        match self.stage.texture(key) {
            Some(texture) if self.stage.lost().is_none() => {
                self.renderer.use_texture(texture);
                true
            }
            _ => false,
        }
    }

    /// The background, sRGB components and straight alpha, each in [0, 1]
    /// (non-finite values are refused).
    #[wasm_bindgen(js_name = setBackground)]
    pub fn set_background(&mut self, r: f32, g: f32, b: f32, a: f32) -> Result<(), JsError> {
        let c = [r, g, b, a];
        if !c.iter().all(|v| v.is_finite()) {
            return Err(JsError::new(&format!("the background {c:?} is not a colour")));
        }
        self.style.background = c.map(|v| v.clamp(0.0, 1.0));
        Ok(())
    }

    /// Texture (true) or plain skin (false).
    #[wasm_bindgen(js_name = setTextured)]
    pub fn set_textured(&mut self, on: bool) {
        self.style.textured = on;
    }

    /// Lines over the face: any of "curves" (the 28 generating curves; those
    /// the expression moves in orange), "patches" (the nine patches'
    /// outlines) and "wireframe", separated by spaces or commas; "" for
    /// none. An unknown name is an error and the overlay stays.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, names: &str) -> Result<(), JsError> {
        let options = OverlayOptions::parse(names).map_err(|e| JsError::new(&format!("overlay: {e}")))?;
        if options != self.overlay.options() {
            self.overlay = Overlay::new(options);
            self.overlaid = None;
        }
        Ok(())
    }

    /// Turns the camera by radians (a drag): yaw about the vertical, pitch up.
    pub fn orbit(&mut self, yaw: f32, pitch: f32) {
        if let (Some(camera), true) = (&mut self.camera, yaw.is_finite() && pitch.is_finite()) {
            camera.orbit(yaw, pitch);
        }
    }

    /// Moves closer (factor < 1) or further, within limits.
    pub fn zoom(&mut self, factor: f32) {
        match &mut self.camera {
            Some(camera) => camera.zoom(factor),
            None if factor.is_finite() && factor > 0.0 => self.pending.2 *= factor,
            None => {}
        }
    }

    /// Sets the camera's angles in degrees (and zoom as a multiple of the
    /// framing distance's inverse: 2 = twice as close).
    #[wasm_bindgen(js_name = setCamera)]
    pub fn set_camera(&mut self, yaw_deg: f32, pitch_deg: f32, zoom: f32) {
        let zoom = if zoom.is_finite() && zoom > 0.0 { zoom } else { 1.0 };
        self.pending = (yaw_deg, pitch_deg, 1.0 / zoom);
        if let Some(camera) = &mut self.camera {
            Self::aim(camera, self.pending);
        }
    }

    /// The camera as `[yaw°, pitch°, zoom]`, for saving a view.
    #[wasm_bindgen(js_name = cameraState)]
    pub fn camera_state(&self) -> Vec<f32> {
        match &self.camera {
            Some(c) => vec![c.yaw.to_degrees(), c.pitch.to_degrees(), c.framing / c.distance],
            None => vec![self.pending.0, self.pending.1, 1.0 / self.pending.2],
        }
    }

    /// What the eyes follow (ours, issue 31): `"none"` (the expression's
    /// gaze alone, the default), `"camera"` (the viewer, wherever the camera
    /// orbits) or `"pointer"`, the view's point `(x, y)`, −1 to 1 from the
    /// left and bottom edges (beyond them too; [`Camera::point_on_view`]).
    /// The eyes turn at most [`MAX_LOOK`](crate::face::MAX_LOOK) from rest,
    /// and the expression's gaze turns them from there; the head stays. An
    /// unknown mode or a coordinate that is not finite is an error, and
    /// the eyes keep what they followed.
    #[wasm_bindgen(js_name = setLookAt)]
    pub fn set_look_at(&mut self, mode: &str, x: f32, y: f32) -> Result<(), JsError> {
        self.look = match mode {
            "none" => Look::Rest,
            "camera" => Look::Camera,
            "pointer" if x.is_finite() && y.is_finite() => Look::Point(x.clamp(-100.0, 100.0), y.clamp(-100.0, 100.0)),
            "pointer" => return Err(JsError::new(&format!("look-at: the pointer's ({x}, {y}) is not finite"))),
            _ => return Err(JsError::new(&format!("look-at: {mode:?} is not \"none\", \"camera\" or \"pointer\""))),
        };
        Ok(())
    }

    /// A breath: lifts the camera's target by `lift` × the face's size
    /// (the element passes a slow sine of about 0.004).
    #[wasm_bindgen(js_name = setBreath)]
    pub fn set_breath(&mut self, lift: f32) {
        self.breath = if lift.is_finite() { lift.clamp(-0.05, 0.05) } else { 0.0 };
    }

    /// Uploads what changed in `face` since the last draw or prepare (its
    /// fit table on the GPU path, its mesh on the CPU path, the overlay)
    /// without drawing: the CPU's share of an expression change, for a
    /// page to spread its work or to measure it. Refuses as `draw` does.
    pub fn prepare(&mut self, face: &mut Face) -> Result<(), JsError> {
        self.usable()?;
        self.upload(face)?;
        self.lay_over(face)
    }

    /// Draws `face` (uploading its mesh, and its overlay, if they changed
    /// since the last draw).
    ///
    /// Once the GPU is lost it refuses, with a message starting
    /// "context-lost:", and touches nothing.
    pub fn draw(&mut self, face: &mut Face) -> Result<(), JsError> {
        self.prepare(face)?;
        let mut camera = self.camera.expect("framed by upload");
        camera.target.y += self.breath * camera.framing * 0.3;
        if self.look != Look::Rest || self.looking {
            self.follow(face, &camera)?;
        }
        let device = self.renderer.device().clone();
        #[cfg(not(feature = "webgl"))]
        {
            let Target { surface, config } = &self.target;
            if let Some(frame) = frame(surface, &device, config)? {
                self.renderer.draw(&frame.texture, &camera, &self.style);
                self.renderer.queue().present(frame);
            }
        }
        #[cfg(feature = "webgl")]
        {
            let canvases = &self.stage.canvases;
            let mut config = canvases.config.borrow_mut();
            if (config.width, config.height) != self.size {
                (config.width, config.height) = self.size;
                canvases.surface.configure(&device, &config);
            }
            if let Some(frame) = frame(&canvases.surface, &device, &config)? {
                self.renderer.draw(&frame.texture, &camera, &self.style);
                self.renderer.queue().present(frame);
                // In the same task, before the browser composites the
                // offscreen canvas's frame away.
                let (w, h) = self.size;
                let Target(context) = &self.target;
                context.clear_rect(0.0, 0.0, w as f64, h as f64);
                context
                    .draw_image_with_offscreen_canvas(&canvases.canvas, 0.0, 0.0)
                    .map_err(|e| err("render: copying the frame", format!("{e:?}")))?;
            }
        }
        match self.stage.take_error() {
            Some(message) => Err(JsError::new(&message)),
            None => Ok(()),
        }
    }
}

impl View {
    /// Refuses when the GPU is lost, so that nothing reaches a dead device.
    fn usable(&self) -> Result<(), JsError> {
        match self.stage.lost() {
            Some(why) => Err(JsError::new(&why)),
            None => Ok(()),
        }
    }

    /// Remakes the overlay's lines for a new face version or new options.
    fn lay_over(&mut self, face: &mut Face) -> Result<(), JsError> {
        let versions = face.versions();
        if self.overlaid == Some(versions) {
            return Ok(());
        }
        if self.overlay.options().curves {
            face.curves_into(self.path == Path::Gpu, &mut self.curves)?;
        }
        self.overlay.update_with(face.rig(), face.shown(), face.mesh_shape(), &self.curves);
        let sets = self.overlay.sets();
        let lines: Vec<Lines> =
            sets.iter().map(|s| Lines { points: s.points, segments: s.segments, colour: s.colour }).collect();
        self.renderer.set_lines(&lines).map_err(|e| err("the overlay", e))?;
        self.overlaid = Some(versions);
        Ok(())
    }

    /// The anatomy with the eyes turned towards what the view's `look`
    /// names, as `camera` sees the face this frame, or back at rest (a few
    /// uniforms: an upload sets them for the rest gaze).
    fn follow(&mut self, face: &Face, camera: &Camera) -> Result<(), JsError> {
        let target = match self.look {
            Look::Rest => None,
            Look::Camera => Some(camera.eye()),
            Look::Point(x, y) => Some(camera.point_on_view(self.size.0 as f32 / self.size.1.max(1) as f32, x, y)),
        };
        let knots = face.rig().mesher().options().u_knots;
        let anatomy =
            crate::drawing::anatomy_looking(face.rig().neutral(), &face.pose(), &knots, target.map(Vec3::as_dvec3));
        self.renderer.set_anatomy(Some(&anatomy)).map_err(|e| err("the anatomy", e))?;
        self.looking = target.is_some();
        Ok(())
    }

    fn aim(camera: &mut Camera, (yaw, pitch, zoom): (f32, f32, f32)) {
        camera.set_angles_deg(yaw, pitch);
        camera.distance = camera.framing;
        camera.zoom(zoom);
    }

    fn upload(&mut self, face: &mut Face) -> Result<(), JsError> {
        let versions = face.versions();
        if self.uploaded == Some(versions) {
            return Ok(());
        }
        let same_shape = self.uploaded.is_some_and(|(id, shape, _)| (id, shape) == (versions.0, versions.1));
        match (self.path, same_shape) {
            (Path::Gpu, shaped) => {
                face.grid_now()?;
                let (tables, fit) = face.grid().expect("made just above");
                let drawn = if shaped {
                    self.renderer.set_fit(fit)
                } else {
                    let mesh = face.mesh_shape();
                    let surface = SurfaceData { grid: tables.into(), fit, uvs: mesh.uvs(), indices: mesh.indices() };
                    self.renderer.set_surface(surface)
                };
                drawn.map_err(|e| err("the surface", e))?;
            }
            (Path::Cpu, true) => {
                let mesh = face.mesh_now()?;
                self.renderer.update_mesh(mesh.positions(), mesh.normals()).map_err(|e| err("the mesh", e))?;
            }
            (Path::Cpu, false) => {
                let mesh = face.mesh_now()?;
                let data = MeshData {
                    positions: mesh.positions(),
                    normals: mesh.normals(),
                    uvs: mesh.uvs(),
                    indices: mesh.indices(),
                };
                self.renderer.set_mesh(data).map_err(|e| err("the mesh", e))?;
            }
        }
        // The eyes and the mouth's interior in the state's pose: a few uniforms.
        let knots = face.rig().mesher().options().u_knots;
        let anatomy = crate::drawing::anatomy(face.rig().neutral(), &face.pose(), &knots);
        self.renderer.set_anatomy(Some(&anatomy)).map_err(|e| err("the anatomy", e))?;
        if !same_shape && (self.camera.is_none() || self.uploaded.is_some_and(|u| u.0 != versions.0)) {
            // Framed by the curves the path draws, so that both paths frame
            // a face alike, and the GPU path's first frame needs no CPU mesh.
            face.curves_into(self.path == Path::Gpu, &mut self.curves)?;
            let bounds = Bounds::of(&self.curves).ok_or_else(|| JsError::new("the curves have no finite points"))?;
            // A new face keeps the angles and zoom the user had.
            let aim = self
                .camera
                .map_or(self.pending, |c| (c.yaw.to_degrees(), c.pitch.to_degrees(), c.distance / c.framing));
            let mut camera = Camera::framing(bounds);
            Self::aim(&mut camera, aim);
            self.camera = Some(camera);
        }
        self.uploaded = Some(versions);
        Ok(())
    }
}
