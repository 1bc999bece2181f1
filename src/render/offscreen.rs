//! Native rendering with no window: a [`Renderer`] drawing into a texture
//! that is read back as RGBA pixels.
//!
//! The adapter comes from Vulkan or GL, whichever the machine has (on a
//! server, Mesa's lavapipe from Debian's `mesa-vulkan-drivers`, or llvmpipe
//! through EGL from `libegl-mesa0`); `WGPU_BACKEND=vulkan` or `gl` picks one,
//! `WGPU_ADAPTER_NAME` a named adapter, as wgpu reads them.

use super::{required_limits, sample_count, Camera, MeshData, RenderError, Renderer, Style};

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
    /// any) at `width × height` and returns the RGBA pixels, rows from the top.
    pub fn render(
        &mut self,
        mesh: MeshData<'_>,
        width: u32,
        height: u32,
        camera: &Camera,
        style: &Style,
    ) -> Result<Vec<u8>, RenderError> {
        let max = self.renderer.device().limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::TextureSize { width, height, max });
        }
        self.renderer.set_mesh(mesh)?;
        let device = self.renderer.device().clone();
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("pde-face offscreen target"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        self.renderer.draw(&target, camera, style);

        // Rows of a buffer copy are padded to 256 bytes.
        let row = 4 * width;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face readback"),
            size: padded as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            size,
        );
        self.renderer.queue().submit([encoder.finish()]);
        let (sender, receiver) = std::sync::mpsc::channel();
        readback.slice(..).map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mapped = readback.slice(..).get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * height) as usize);
        for y in 0..height as usize {
            let start = y * padded as usize;
            pixels.extend_from_slice(&mapped[start..start + row as usize]);
        }
        Ok(pixels)
    }
}
