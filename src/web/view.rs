//! `View`: the renderer on a canvas, with an orbit camera.
//!
//! Which backend a view gets is fixed when the wasm is built: the `webgpu`
//! variant asks the browser for WebGPU, the `webgl` variant for WebGL2 (the
//! JS entry loads the second only where the first has no adapter). Either
//! way the device is asked for WebGL2's limits ([`render::required_limits`]).

use std::sync::{Arc, Mutex};

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::face::Face;
use crate::expr::{Overlay, OverlayOptions};
use crate::render::{self, Bounds, Camera, Lines, MeshData, Renderer, Style};

/// A canvas, the renderer drawing on it, and the camera.
#[wasm_bindgen]
pub struct View {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    backend: &'static str,
    adapter: String,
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
    /// The first GPU error or device loss since the last draw, reported by
    /// wgpu's callbacks (whose default would panic, aborting the wasm).
    gpu_error: Arc<Mutex<Option<String>>>,
}

fn backends() -> wgpu::Backends {
    if cfg!(feature = "webgl") {
        wgpu::Backends::GL
    } else {
        wgpu::Backends::BROWSER_WEBGPU
    }
}

fn err(what: &str, e: impl std::fmt::Display) -> JsError {
    JsError::new(&format!("{what}: {e}"))
}

#[wasm_bindgen]
impl View {
    /// Opens the GPU on `canvas` (its size in device pixels is taken as it
    /// is; call `resize` when it changes). Rejects with an `Error` whose
    /// message starts "webgl-unsupported:" or "webgpu-unsupported:" when the
    /// browser has no such adapter.
    pub async fn create(canvas: HtmlCanvasElement) -> Result<View, JsError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: backends(),
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let (width, height) = (canvas.width().max(1), canvas.height().max(1));
        let unsupported = if cfg!(feature = "webgl") { "webgl-unsupported" } else { "webgpu-unsupported" };
        let surface = instance.create_surface(wgpu::SurfaceTarget::Canvas(canvas)).map_err(|e| err(unsupported, e))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions { compatible_surface: Some(&surface), ..Default::default() })
            .await
            .map_err(|e| err(unsupported, e))?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("pde-face"),
                required_limits: render::required_limits(&adapter),
                ..Default::default()
            })
            .await
            .map_err(|e| err("the GPU device could not be created", e))?;
        let gpu_error = Arc::new(Mutex::new(None));
        let record = |slot: &Arc<Mutex<Option<String>>>, message: String| {
            let mut slot = slot.lock().unwrap_or_else(|e| e.into_inner());
            slot.get_or_insert(message);
        };
        let slot = gpu_error.clone();
        device.on_uncaptured_error(Arc::new(move |e| record(&slot, format!("render: the GPU reported: {e}"))));
        let slot = gpu_error.clone();
        device.set_device_lost_callback(move |reason, message| {
            record(&slot, format!("context-lost: the GPU device was lost ({reason:?}): {message}"))
        });
        let caps = surface.get_capabilities(&adapter);
        // The renderer draws in sRGB: WebGL2 offers an sRGB canvas, a WebGPU
        // canvas only plain formats, into which the renderer copies its
        // sRGB frame (so the canvas needs COPY_DST).
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| JsError::new("the canvas offers no format to draw in"))?;
        let srgb = format.add_srgb_suffix();
        let usage = if srgb == format {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        } else if caps.usages.contains(wgpu::TextureUsages::COPY_DST)
            // A WebGPU canvas takes any copy usage (GPUCanvasConfiguration),
            // though wgpu 30 reports only RENDER_ATTACHMENT for it.
            || adapter.get_info().backend == wgpu::Backend::BrowserWebGpu
        {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
        } else {
            return Err(JsError::new("the canvas offers neither an sRGB format nor copies into it"));
        };
        // Premultiplied, so a transparent background shows the page.
        let alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::PreMultiplied) {
            wgpu::CompositeAlphaMode::PreMultiplied
        } else {
            caps.alpha_modes[0]
        };
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            color_space: Default::default(),
            width,
            height,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            view_formats: vec![],
        };
        surface.configure(&device, &config);
        let samples = render::sample_count(&adapter, srgb);
        let info = adapter.get_info();
        let backend = if info.backend == wgpu::Backend::BrowserWebGpu { "webgpu" } else { "webgl2" };
        Ok(View {
            surface,
            config,
            renderer: Renderer::new(device, queue, srgb, samples),
            backend,
            adapter: info.name,
            camera: None,
            pending: (0.0, 0.0, 1.0),
            style: Style::default(),
            breath: 0.0,
            uploaded: None,
            overlay: Overlay::default(),
            overlaid: None,
            gpu_error,
        })
    }

    /// "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.backend.to_string()
    }

    /// The adapter's name, as the browser reports it (may be empty).
    #[wasm_bindgen(getter)]
    pub fn adapter(&self) -> String {
        self.adapter.clone()
    }

    /// Samples per pixel: 4 with multisampling, else 1.
    #[wasm_bindgen(getter)]
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }

    /// The drawing size in device pixels (CSS size × devicePixelRatio).
    pub fn resize(&mut self, width: u32, height: u32) {
        let max = self.renderer.device().limits().max_texture_dimension_2d;
        let (width, height) = (width.clamp(1, max), height.clamp(1, max));
        if (width, height) != (self.config.width, self.config.height) {
            self.config.width = width;
            self.config.height = height;
            self.surface.configure(self.renderer.device(), &self.config);
        }
    }

    /// Sets the texture: `width × height` RGBA pixels, rows from the top.
    #[wasm_bindgen(js_name = setTexture)]
    pub fn set_texture(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), JsError> {
        self.renderer.set_texture(width, height, rgba).map_err(|e| err("the texture", e))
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

    /// A breath: lifts the camera's target by `lift` × the face's size
    /// (the element passes a slow sine of about 0.004).
    #[wasm_bindgen(js_name = setBreath)]
    pub fn set_breath(&mut self, lift: f32) {
        self.breath = if lift.is_finite() { lift.clamp(-0.05, 0.05) } else { 0.0 };
    }

    /// Draws `face` (uploading its mesh, and its overlay, if they changed
    /// since the last draw).
    pub fn draw(&mut self, face: &Face) -> Result<(), JsError> {
        self.upload(face)?;
        self.lay_over(face)?;
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(self.renderer.device(), &self.config);
                return Err(JsError::new("context-lost: the canvas's surface was lost; reconfigured"));
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(JsError::new("the canvas's surface reported a validation error"))
            }
        };
        let mut camera = self.camera.expect("framed by upload");
        camera.target.y += self.breath * camera.framing * 0.3;
        self.renderer.draw(&frame.texture, &camera, &self.style);
        self.renderer.queue().present(frame);
        let error = self.gpu_error.lock().unwrap_or_else(|e| e.into_inner()).take();
        match error {
            Some(message) => Err(JsError::new(&message)),
            None => Ok(()),
        }
    }
}

impl View {
    /// Remakes the overlay's lines for a new face version or new options.
    fn lay_over(&mut self, face: &Face) -> Result<(), JsError> {
        let versions = face.versions();
        if self.overlaid == Some(versions) {
            return Ok(());
        }
        self.overlay.update(face.rig(), face.shown(), face.mesh_ref());
        let sets = self.overlay.sets();
        let lines: Vec<Lines> =
            sets.iter().map(|s| Lines { points: s.points, segments: s.segments, colour: s.colour }).collect();
        self.renderer.set_lines(&lines).map_err(|e| err("the overlay", e))?;
        self.overlaid = Some(versions);
        Ok(())
    }

    fn aim(camera: &mut Camera, (yaw, pitch, zoom): (f32, f32, f32)) {
        camera.set_angles_deg(yaw, pitch);
        camera.distance = camera.framing;
        camera.zoom(zoom);
    }

    fn upload(&mut self, face: &Face) -> Result<(), JsError> {
        let versions = face.versions();
        if self.uploaded == Some(versions) {
            return Ok(());
        }
        let mesh = face.mesh_ref();
        let same_shape = self.uploaded.is_some_and(|(id, shape, _)| (id, shape) == (versions.0, versions.1));
        if same_shape {
            self.renderer.update_mesh(mesh.positions(), mesh.normals()).map_err(|e| err("the mesh", e))?;
        } else {
            let data = MeshData {
                positions: mesh.positions(),
                normals: mesh.normals(),
                uvs: mesh.uvs(),
                indices: mesh.indices(),
            };
            self.renderer.set_mesh(data).map_err(|e| err("the mesh", e))?;
            if self.camera.is_none() || self.uploaded.is_some_and(|u| u.0 != versions.0) {
                let bounds =
                    Bounds::of(mesh.positions()).ok_or_else(|| JsError::new("the mesh has no finite points"))?;
                // A new face keeps the angles and zoom the user had.
                let aim = self
                    .camera
                    .map_or(self.pending, |c| (c.yaw.to_degrees(), c.pitch.to_degrees(), c.distance / c.framing));
                let mut camera = Camera::framing(bounds);
                Self::aim(&mut camera, aim);
                self.camera = Some(camera);
            }
        }
        self.uploaded = Some(versions);
        Ok(())
    }
}
