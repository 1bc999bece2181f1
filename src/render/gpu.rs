//! [`Gpu`]: a device with the face's pipelines, shared by every
//! [`Renderer`](super::Renderer) drawing on it, and [`Texture`]s, which
//! renderers on one device may share too.
//!
//! A page with many faces opens one `Gpu` and gives each face a renderer of
//! its own (its mesh, lines, uniforms and targets): the shaders are compiled
//! once, and a texture that several faces show is uploaded once.

use std::num::NonZeroU64;
use std::rc::Rc;

use super::{mip_levels, RenderError, Uniforms, DEPTH_FORMAT};

/// A device and queue with the face's two pipelines (the mesh, the lines
/// over it), for colour targets of one format and sample count.
pub struct Gpu {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) format: wgpu::TextureFormat,
    pub(super) samples: u32,
    pub(super) pipeline: wgpu::RenderPipeline,
    pub(super) line_pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// One white texel: the texture of a renderer given none.
    pub(super) placeholder: Rc<Texture>,
}

/// An uploaded face texture (sRGB, with its mip chain). Destroyed on the
/// GPU when the last renderer showing it lets it go, rather than whenever
/// the JS garbage collector gets to it.
pub struct Texture {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl Drop for Texture {
    fn drop(&mut self) {
        self.texture.destroy();
    }
}

impl Texture {
    /// Width and height of level 0.
    pub fn size(&self) -> (u32, u32) {
        (self.texture.width(), self.texture.height())
    }
}

impl Gpu {
    /// The pipelines for colour targets of `format` (an sRGB format; see
    /// the module docs of [`render`](super)) with `samples` samples per
    /// pixel (1 or 4).
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, format: wgpu::TextureFormat, samples: u32) -> Gpu {
        let shader = device.create_shader_module(wgpu::include_wgsl!("face.wgsl"));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("pde-face bind group layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: NonZeroU64::new(std::mem::size_of::<Uniforms>() as u64),
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("pde-face pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attribute = |location, format| [wgpu::VertexAttribute { format, offset: 0, shader_location: location }];
        let position = attribute(0, wgpu::VertexFormat::Float32x3);
        let normal = attribute(1, wgpu::VertexFormat::Float32x3);
        let uv = attribute(2, wgpu::VertexFormat::Float32x2);
        let buffer = |stride: u64, attributes| {
            Some(wgpu::VertexBufferLayout { array_stride: stride, step_mode: wgpu::VertexStepMode::Vertex, attributes })
        };
        let depth = |write, compare| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            })
        };
        let target = |blend| [Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })];
        let (opaque, blended) = (target(None), target(Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING)));
        let fragment = |entry, targets| {
            Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets,
            })
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("pde-face pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[buffer(12, &position), buffer(12, &normal), buffer(8, &uv)],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                // The face is an open surface: its inside shows at the edges
                // when it turns, so both sides are drawn.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: depth(true, wgpu::CompareFunction::Less),
            multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
            fragment: fragment("fs_main", &opaque),
            multiview_mask: None,
            cache: None,
        });
        let colour = [wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 0, shader_location: 1 }];
        let line_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("pde-face line pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_line"),
                compilation_options: Default::default(),
                buffers: &[
                    buffer(12, &position),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 16,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &colour,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState { topology: wgpu::PrimitiveTopology::LineList, ..Default::default() },
            // Lines are tested against the face's depth but leave it as it is.
            depth_stencil: depth(false, wgpu::CompareFunction::LessEqual),
            multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
            fragment: fragment("fs_line", &blended),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("pde-face sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let placeholder = Rc::new(upload_texture(&device, &queue, 1, 1, &[255, 255, 255, 255]));
        Gpu { device, queue, format, samples, pipeline, line_pipeline, layout, sampler, placeholder }
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The colour format renderers on it draw into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Samples per pixel (4 with multisampling).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Uploads a texture from `width × height` RGBA pixels (sRGB, rows from
    /// the top, i.e. V = 0 at the top as in the model's texture files), with
    /// a full mip chain, for any renderer on this device.
    pub fn texture(&self, width: u32, height: u32, rgba: &[u8]) -> Result<Rc<Texture>, RenderError> {
        let expected = 4 * width as usize * height as usize;
        if rgba.len() != expected || width == 0 || height == 0 {
            return Err(RenderError::TextureBytes { width, height, expected, found: rgba.len() });
        }
        let max = self.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(RenderError::TextureSize { width, height, max });
        }
        Ok(Rc::new(upload_texture(&self.device, &self.queue, width, height, rgba)))
    }

    /// A renderer's bind group: its uniforms, `texture`, the sampler.
    pub(super) fn bind(&self, uniforms: &wgpu::Buffer, texture: &Texture) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pde-face bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&texture.view) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        })
    }
}

/// An `Rgba8UnormSrgb` texture with every mip level, each level the 2 × 2
/// box average of the one above ([`mip_chain`](super::mip_chain)).
fn upload_texture(device: &wgpu::Device, queue: &wgpu::Queue, width: u32, height: u32, rgba: &[u8]) -> Texture {
    let below = mip_levels(width, height, rgba);
    let levels = std::iter::once((width, height, rgba)).chain(below.iter().map(|(w, h, p)| (*w, *h, &p[..])));
    let count = 1 + below.len() as u32;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("pde-face texture"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: count,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, pixels)) in levels.enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            pixels,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(h) },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
    }
    let view = texture.create_view(&Default::default());
    Texture { texture, view }
}
