//! Native rendering with no window: a [`Renderer`] drawing into a texture
//! that is read back as RGBA pixels.
//!
//! The adapter comes from Vulkan or GL, whichever the machine has (on a
//! server, Mesa's lavapipe from Debian's `mesa-vulkan-drivers`, or llvmpipe
//! through EGL from `libegl-mesa0`); `WGPU_BACKEND=vulkan` or `gl` picks one,
//! `WGPU_ADAPTER_NAME` a named adapter, as wgpu reads them.

use super::{required_limits, sample_count, Camera, Lines, MeshData, RenderError, Renderer, Style, SurfaceData};

/// The offscreen target's format: sRGB, so the bytes read back are the
/// encoded colours a PNG stores.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// What the user can install when no adapter is found.
pub const NO_ADAPTER_HINT: &str = "; install a Vulkan or GL driver (on Debian: `apt-get install mesa-vulkan-drivers` \
     for lavapipe, or `libegl1 libegl-mesa0 libgl1-mesa-dri` for llvmpipe over EGL), \
     or choose one with WGPU_BACKEND=vulkan|gl";

/// An offscreen renderer and the adapter it runs on.
pub struct Offscreen {
    renderer: Renderer,
    adapter: wgpu::AdapterInfo,
}

impl Offscreen {
    /// Finds an adapter and makes a device, blocking until both are ready.
    pub fn new() -> Result<Offscreen, RenderError> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<Offscreen, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
        }
        let instance = wgpu::Instance::new(desc);
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            force_fallback_adapter: false,
            ..Default::default()
        };
        let adapter = instance
            .request_adapter(&options)
            .await
            .map_err(|e| RenderError::NoAdapter(format!(" ({e}){NO_ADAPTER_HINT}")))?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("pde-face offscreen"),
                required_limits: required_limits(&adapter),
                ..Default::default()
            })
            .await
            .map_err(|e| RenderError::Device(e.to_string()))?;
        let samples = sample_count(&adapter, FORMAT);
        Ok(Offscreen { renderer: Renderer::new(device, queue, FORMAT, samples), adapter: adapter.get_info() })
    }

    /// The adapter, for reports: "llvmpipe (LLVM 15.0.6, 256 bits) on Vulkan".
    pub fn adapter(&self) -> String {
        format!("{} on {:?}", self.adapter.name, self.adapter.backend)
    }

    pub fn renderer(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Draws `mesh` (with the texture set on [`Offscreen::renderer`], if
    /// any) and `lines` over it at `width × height` and returns the RGBA
    /// pixels, rows from the top.
    pub fn render(
        &mut self,
        mesh: MeshData<'_>,
        lines: &[Lines<'_>],
        width: u32,
        height: u32,
        camera: &Camera,
        style: &Style,
    ) -> Result<Vec<u8>, RenderError> {
        self.render_with(|r| r.set_mesh(mesh), lines, (width, height), camera, style)
    }

    /// [`Offscreen::render`] of a surface the GPU evaluates from
    /// its tables and fit ([`Renderer::set_surface`]).
    pub fn render_surface(
        &mut self,
        surface: SurfaceData<'_>,
        lines: &[Lines<'_>],
        width: u32,
        height: u32,
        camera: &Camera,
        style: &Style,
    ) -> Result<Vec<u8>, RenderError> {
        self.render_with(|r| r.set_surface(surface), lines, (width, height), camera, style)
    }

    fn render_with(
        &mut self,
        set: impl FnOnce(&mut Renderer) -> Result<(), RenderError>,
        lines: &[Lines<'_>],
        (width, height): (u32, u32),
        camera: &Camera,
        style: &Style,
    ) -> Result<Vec<u8>, RenderError> {
        self.renderer.check_frame_size(width, height)?;
        // What the checks cannot foresee (memory, above all, for a large
        // frame) comes back as an error, not as wgpu's panic.
        let device = self.renderer.device().clone();
        let invalid = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let drawn = set(&mut self.renderer)
            .and_then(|()| self.renderer.set_lines(lines))
            .and_then(|()| self.renderer.draw_for_readback(width, height, camera, style));
        let (memory, invalid) = (pollster::block_on(memory.pop()), pollster::block_on(invalid.pop()));
        if let Some(e) = memory {
            return Err(RenderError::OutOfMemory { width, height, message: e.to_string() });
        }
        if let Some(e) = invalid {
            return Err(RenderError::Readback(e.to_string()));
        }
        let frame = drawn?;
        let (sender, receiver) = std::sync::mpsc::channel();
        frame.map(move |result| {
            let _ = sender.send(result);
        });
        let device = self.renderer.device();
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        receiver.recv().map_err(|e| RenderError::Readback(e.to_string()))??.pixels()
    }
}
