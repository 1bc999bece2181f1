//! `Gpu`: one device that any number of views draw with.
//!
//! Browsers cap a page's live WebGL contexts (Chromium at 16, evicting the
//! oldest), and every device costs memory. So a page opens one `Gpu` and
//! puts every view on it:
//!
//! - on WebGPU, each view configures its own canvas on the shared device;
//! - on WebGL2, a context belongs to one canvas, so the `Gpu` keeps one
//!   offscreen canvas that each view draws on in turn and copies out of,
//!   into its own canvas's 2D context, in the same task.
//!
//! Either way the shaders are compiled once (one [`render::Gpu`]), and a
//! texture several views show by the same key is uploaded once.
//!
//! A lost device (a GPU reset, `device.destroy()`, a lost WebGL context) is
//! told through the `lost` promise; every view on it then refuses to draw,
//! with an error whose message starts "context-lost:". Its views are dead:
//! the caller opens a new `Gpu` and makes them again.

use std::cell::RefCell;
use std::rc::{Rc, Weak};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use futures_channel::oneshot;
use wasm_bindgen::prelude::*;
#[cfg(feature = "webgl")]
use wasm_bindgen::JsCast;
use web_sys::OffscreenCanvas;

use crate::render;

/// A device and its pipelines, shared by views (see the module docs).
#[wasm_bindgen]
pub struct Gpu {
    stage: Rc<Stage>,
    lost: js_sys::Promise,
}

/// What a `Gpu` shares with its views.
pub(super) struct Stage {
    pub(super) gpu: Rc<render::Gpu>,
    pub(super) backend: &'static str,
    pub(super) adapter_name: String,
    /// Whether the surface can be evaluated on the GPU (float targets:
    /// WebGL2 needs EXT_color_buffer_float); views fall back to the CPU
    /// mesh where not.
    pub(super) surface_path: bool,
    /// Textures by key, while a view shows them (a page has a few).
    textures: RefCell<Vec<(String, Weak<render::Texture>)>>,
    /// The first GPU error since a view last drew, from wgpu's callback
    /// (whose default would panic, aborting the wasm).
    errors: Arc<Mutex<Option<String>>>,
    loss: Arc<Loss>,
    /// Last, so that it is dropped after the device.
    pub(super) canvases: Canvases,
}

/// WebGPU: what a view needs to configure its own canvas on the device.
#[cfg(not(feature = "webgl"))]
pub(super) struct Canvases {
    pub(super) instance: wgpu::Instance,
    pub(super) adapter: wgpu::Adapter,
    /// The canvases' configuration but for the size: the plain twin of the
    /// renderer's sRGB format (the renderer copies its frame in).
    pub(super) config: wgpu::SurfaceConfiguration,
}

/// WebGL2: the one canvas (a context belongs to one) that every view draws
/// on in turn and copies out of.
#[cfg(feature = "webgl")]
pub(super) struct Canvases {
    pub(super) canvas: OffscreenCanvas,
    pub(super) surface: wgpu::Surface<'static>,
    pub(super) config: RefCell<wgpu::SurfaceConfiguration>,
    on_context_lost: Closure<dyn FnMut(web_sys::Event)>,
    /// Last, so that it is dropped after the surface.
    gl: Context,
}

/// The WebGL2 context, lost on purpose when dropped, so that it stops
/// counting against the page's cap at once rather than when the collector
/// finds it.
#[cfg(feature = "webgl")]
struct Context(web_sys::WebGl2RenderingContext);

#[cfg(feature = "webgl")]
impl Drop for Context {
    fn drop(&mut self) {
        if let Some(ext) = self.0.get_extension("WEBGL_lose_context").ok().flatten() {
            ext.unchecked_into::<web_sys::WebglLoseContext>().lose_context();
        }
    }
}

/// Whether, and why, the device was lost; and who to tell.
#[derive(Default)]
struct Loss {
    why: Mutex<Option<String>>,
    /// Set while the `Gpu` is dropped: its own `destroy()` is no loss.
    closing: AtomicBool,
    tell: Mutex<Option<oneshot::Sender<String>>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Loss {
    fn lose(&self, why: String) {
        if self.closing.load(Ordering::Relaxed) {
            return;
        }
        let mut slot = lock(&self.why);
        if slot.is_none() {
            *slot = Some(why.clone());
            if let Some(tell) = lock(&self.tell).take() {
                let _ = tell.send(why);
            }
        }
    }
}

fn backends() -> wgpu::Backends {
    if cfg!(feature = "webgl") {
        wgpu::Backends::GL
    } else {
        wgpu::Backends::BROWSER_WEBGPU
    }
}

pub(super) fn err(what: &str, e: impl std::fmt::Display) -> JsError {
    JsError::new(&format!("{what}: {e}"))
}

#[wasm_bindgen]
impl Gpu {
    /// Opens the GPU: an adapter and a device with WebGL2's limits
    /// ([`render::required_limits`]). Rejects with an `Error` whose message
    /// starts "webgl-unsupported:" or "webgpu-unsupported:" when the browser
    /// has no such adapter.
    pub async fn open() -> Result<Gpu, JsError> {
        let unsupported = if cfg!(feature = "webgl") { "webgl-unsupported" } else { "webgpu-unsupported" };
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: backends(),
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let canvas = OffscreenCanvas::new(1, 1).map_err(|e| err(unsupported, format!("{e:?}")))?;
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::OffscreenCanvas(canvas.clone()))
            .map_err(|e| err(unsupported, e))?;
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
        let errors = Arc::new(Mutex::new(None));
        let slot = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e| {
            lock(&slot).get_or_insert(format!("render: the GPU reported: {e}"));
        }));
        let loss = Arc::new(Loss::default());
        let (tell, told) = oneshot::channel();
        *lock(&loss.tell) = Some(tell);
        let lost = loss.clone();
        device.set_device_lost_callback(move |reason, message| {
            lost.lose(format!("context-lost: the GPU device was lost ({reason:?}): {message}"))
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
        let info = adapter.get_info();
        let webgpu = info.backend == wgpu::Backend::BrowserWebGpu;
        let usage = if srgb == format {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        } else if caps.usages.contains(wgpu::TextureUsages::COPY_DST)
            // A WebGPU canvas takes any copy usage (GPUCanvasConfiguration),
            // though wgpu 30 reports only RENDER_ATTACHMENT for it.
            || webgpu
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
        let samples = render::sample_count(&adapter, srgb);
        let surface_path = render::surface::evaluates_on(&adapter);
        let gpu = Rc::new(render::Gpu::new(device, queue, srgb, samples));
        let config = surface_config(format, usage, alpha_mode, (1, 1));
        #[cfg(not(feature = "webgl"))]
        let canvases = Canvases { instance, adapter, config };
        #[cfg(feature = "webgl")]
        let canvases = {
            surface.configure(gpu.device(), &config);
            let gl = canvas
                .get_context("webgl2")
                .ok()
                .flatten()
                .and_then(|c| c.dyn_into::<web_sys::WebGl2RenderingContext>().ok())
                .ok_or_else(|| JsError::new("webgl-unsupported: the WebGL2 context went missing"))?;
            // Without preventDefault the browser never gives the context back.
            let lost = loss.clone();
            let on_context_lost = Closure::<dyn FnMut(web_sys::Event)>::new(move |event: web_sys::Event| {
                event.prevent_default();
                lost.lose("context-lost: the WebGL2 context was lost".into());
            });
            canvas
                .add_event_listener_with_callback("webglcontextlost", on_context_lost.as_ref().unchecked_ref())
                .map_err(|e| err("webgl-unsupported", format!("{e:?}")))?;
            Canvases { canvas, surface, config: RefCell::new(config), on_context_lost, gl: Context(gl) }
        };
        let stage = Stage {
            gpu,
            backend: if webgpu { "webgpu" } else { "webgl2" },
            adapter_name: info.name,
            surface_path,
            textures: RefCell::new(Vec::new()),
            errors,
            loss,
            canvases,
        };
        let lost = wasm_bindgen_futures::future_to_promise(async move {
            // A dropped sender (the Gpu went first) leaves the promise pending.
            match told.await {
                Ok(why) => Ok(JsValue::from_str(&why)),
                Err(_) => std::future::pending().await,
            }
        });
        Ok(Gpu { stage: Rc::new(stage), lost })
    }

    /// "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.stage.backend.to_string()
    }

    /// The adapter's name, as the browser reports it (may be empty).
    #[wasm_bindgen(getter)]
    pub fn adapter(&self) -> String {
        self.stage.adapter_name.clone()
    }

    /// Samples per pixel: 4 with multisampling, else 1.
    #[wasm_bindgen(getter)]
    pub fn samples(&self) -> u32 {
        self.stage.gpu.samples()
    }

    /// Resolves, with a message starting "context-lost:", when the device
    /// or context is lost. Its views are dead then: open a new `Gpu`.
    #[wasm_bindgen(getter)]
    pub fn lost(&self) -> js_sys::Promise {
        self.lost.clone()
    }

    /// Whether the device or context is lost (at once, where the `lost`
    /// promise waits for the browser's event).
    #[wasm_bindgen(getter, js_name = isLost)]
    pub fn is_lost(&self) -> bool {
        self.stage.lost().is_some()
    }

    /// Frees what views let go of and the GPU has finished with, and says
    /// whether the GPU has finished everything submitted (so that nothing
    /// let go of is left to free). wgpu frees a WebGL2 buffer or texture
    /// that a submitted frame may still read at its next poll, and each
    /// frame polls; a page whose last face went would otherwise keep them.
    /// (WebGPU frees them itself, and this is always `true` there.) A lost
    /// GPU has nothing left to free: `true`.
    pub fn collect(&self) -> bool {
        self.stage.lost().is_some()
            || self.stage.gpu.device().poll(wgpu::PollType::Poll).is_ok_and(|s| s.is_queue_empty())
    }

    /// Faces' textures alive on this device, for tests and diagnostics.
    #[wasm_bindgen(getter, js_name = textureCount)]
    pub fn texture_count(&self) -> usize {
        self.stage.textures.borrow().iter().filter(|(_, t)| t.strong_count() > 0).count()
    }
}

impl Gpu {
    pub(super) fn stage(&self) -> &Rc<Stage> {
        &self.stage
    }
}

fn surface_config(
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    alpha_mode: wgpu::CompositeAlphaMode,
    (width, height): (u32, u32),
) -> wgpu::SurfaceConfiguration {
    wgpu::SurfaceConfiguration {
        usage,
        format,
        color_space: Default::default(),
        width,
        height,
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode,
        view_formats: vec![],
    }
}

impl Stage {
    /// Why the device is lost, if it is. A lost WebGL2 context is seen at
    /// once, before the browser's event: no call may reach a lost context.
    pub(super) fn lost(&self) -> Option<String> {
        #[cfg(feature = "webgl")]
        if self.canvases.gl.0.is_context_lost() {
            self.loss.lose("context-lost: the WebGL2 context was lost".into());
        }
        lock(&self.loss.why).clone()
    }

    /// The first GPU error since the last call.
    pub(super) fn take_error(&self) -> Option<String> {
        lock(&self.errors).take()
    }

    /// The texture uploaded under `key`, while a view still shows it.
    pub(super) fn texture(&self, key: &str) -> Option<Rc<render::Texture>> {
        self.textures.borrow().iter().find(|(k, _)| k == key).and_then(|(_, t)| t.upgrade())
    }

    /// Keeps `texture` findable under `key` (for as long as a view shows it).
    pub(super) fn keep_texture(&self, key: String, texture: &Rc<render::Texture>) {
        let mut textures = self.textures.borrow_mut();
        textures.retain(|(k, t)| t.strong_count() > 0 && *k != key);
        textures.push((key, Rc::downgrade(texture)));
    }
}

impl Drop for Stage {
    /// Gives the device back at once: a WebGPU device is destroyed here, a
    /// WebGL2 context lost once the fields are gone (`Context`). Neither is
    /// reported as a loss.
    fn drop(&mut self) {
        self.loss.closing.store(true, Ordering::Relaxed);
        #[cfg(feature = "webgl")]
        let _ = self.canvases.canvas.remove_event_listener_with_callback(
            "webglcontextlost",
            self.canvases.on_context_lost.as_ref().unchecked_ref(),
        );
        #[cfg(not(feature = "webgl"))]
        self.gpu.device().destroy();
    }
}
