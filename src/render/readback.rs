//! Frames read back through the GPU: drawn into a texture of the renderer's
//! own, copied into a buffer, mapped (native offscreen rendering waits for
//! the map), and turned into straight-alpha RGBA.

use super::{linear_to_srgb, srgb_to_linear, Camera, RenderError, Renderer, Style};

/// A frame on its way back: [`Renderer::draw_for_readback`] queues it,
/// [`Readback::map`] asks for it, [`Readback::pixels`] reads it once mapped.
pub struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    /// Bytes per row in the buffer: a copy pads rows to 256 bytes.
    padded: u32,
    /// Whether the texture's bytes are B, G, R, A (a canvas's usual order).
    bgra: bool,
}

/// Bytes per row of a `width`-pixel RGBA frame in a readback buffer: a
/// copy pads rows to [`wgpu::COPY_BYTES_PER_ROW_ALIGNMENT`].
fn padded_row(width: u32) -> u32 {
    (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

impl Renderer {
    /// Whether this device can draw a `width × height` frame and read it
    /// back: at least 1 × 1, no side over the device's largest texture, and
    /// the padded rows within its largest buffer (its limits, as the
    /// adapter gave them).
    pub fn check_frame_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let limits = self.gpu.device.limits();
        let max = limits.max_texture_dimension_2d;
        if width == 0 || height == 0 {
            return Err(RenderError::EmptyFrame { width, height });
        }
        if width > max || height > max {
            return Err(RenderError::TextureSize { width, height, max });
        }
        let bytes = padded_row(width) as u64 * height as u64;
        if bytes > limits.max_buffer_size {
            return Err(RenderError::FrameBuffer { width, height, bytes, max: limits.max_buffer_size });
        }
        Ok(())
    }

    /// Draws a `width × height` frame into a texture of the renderer's
    /// format and queues its copy into a mappable buffer.
    pub fn draw_for_readback(
        &mut self,
        width: u32,
        height: u32,
        camera: &Camera,
        style: &Style,
    ) -> Result<Readback, RenderError> {
        self.check_frame_size(width, height)?;
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let target = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("pde-face readback target"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.gpu.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        self.draw(&target, camera, style);
        let padded = padded_row(width);
        let buffer = self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face readback"),
            size: padded as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pde-face readback") });
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            size,
        );
        self.gpu.queue.submit([encoder.finish()]);
        // Freed once the copy is done, not when the JS collector finds it.
        target.destroy();
        let bgra = matches!(self.gpu.format, wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb);
        Ok(Readback { buffer, width, height, padded, bgra })
    }
}

impl Drop for Readback {
    fn drop(&mut self) {
        self.buffer.destroy();
    }
}

impl Readback {
    /// Asks for the buffer; `done` gets the frame back once it is mapped,
    /// ready for [`Readback::pixels`], or the error. Natively, and on
    /// WebGL2, the device must be polled for that to happen.
    pub fn map(self, done: impl FnOnce(Result<Readback, RenderError>) + wgpu::WasmNotSend + 'static) {
        let buffer = self.buffer.clone();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| {
            done(result.map(|()| self).map_err(|e| RenderError::Readback(e.to_string())))
        });
    }

    /// The mapped frame as RGBA bytes, rows from the top: sRGB with straight
    /// alpha, as PNG files and `ImageData` hold them. The renderer draws
    /// premultiplied in linear light (canvases composite so), so a partly
    /// transparent pixel is divided by its alpha in linear light and
    /// encoded again; opaque pixels come out as drawn.
    pub fn pixels(&self) -> Result<Vec<u8>, RenderError> {
        let mapped = self.buffer.slice(..).get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
        let row = 4 * self.width as usize;
        let mut pixels = Vec::with_capacity(row * self.height as usize);
        for y in 0..self.height as usize {
            let start = y * self.padded as usize;
            pixels.extend_from_slice(&mapped[start..start + row]);
        }
        for px in pixels.chunks_exact_mut(4) {
            if self.bgra {
                px.swap(0, 2);
            }
            unpremultiply(px);
        }
        Ok(pixels)
    }
}

/// One sRGB pixel from premultiplied (in linear light) to straight alpha.
fn unpremultiply(px: &mut [u8]) {
    let alpha = px[3];
    if alpha == 0 || alpha == 255 {
        return;
    }
    let a = alpha as f32 / 255.0;
    for c in &mut px[..3] {
        let straight = (srgb_to_linear(*c as f32 / 255.0) / a).min(1.0);
        *c = (linear_to_srgb(straight) * 255.0).round() as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unpremultiplying_divides_by_alpha_in_linear_light() {
        // Opaque and fully transparent pixels are as drawn.
        for px in [[10, 20, 30, 255], [0, 0, 0, 0]] {
            let mut p = px;
            unpremultiply(&mut p);
            assert_eq!(p, px);
        }
        // Mid-grey (sRGB 128, linear 0.2158) at half coverage was stored as
        // linear 0.1079, encoded as sRGB 92.
        let mut p = [92, 92, 92, 128];
        unpremultiply(&mut p);
        assert!(p[..3].iter().all(|&c| c.abs_diff(128) <= 2), "{p:?}");
        assert_eq!(p[3], 128);
    }
}
