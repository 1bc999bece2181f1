//! [`Gpu`]: a device with the face's pipelines, shared by every
//! [`Renderer`](super::Renderer) drawing on it, and [`Texture`]s, which
//! renderers on one device may share too.
//!
//! A page with many faces opens one `Gpu` and gives each face a renderer of
//! its own (its mesh, lines, uniforms and targets): the shaders are compiled
//! once, and a texture that several faces show is uploaded once.

use std::cell::OnceCell;
use std::num::NonZeroU64;
use std::rc::Rc;

use super::anatomy::AnatomyUniforms;
use super::{mip_levels, surface, RenderError, Uniforms, DEPTH_FORMAT};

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
    surface: OnceCell<SurfacePipelines>,
}

/// The face's shader: `face.wgsl`, the creases on it, `creases.wgsl`,
/// and what lies behind its openings, `anatomy.wgsl`.
const FACE_WGSL: &str = super::wgsl::wgsl!("face.wgsl", "creases.wgsl", "anatomy.wgsl");

/// The pipelines of a surface evaluated on the GPU, and the layouts of its
/// tables and of the evaluated surface (each bind group 1: group 0 is the
/// face's).
pub(super) struct SurfacePipelines {
    pub(super) evaluate: wgpu::RenderPipeline,
    pub(super) face: wgpu::RenderPipeline,
    pub(super) lines: wgpu::RenderPipeline,
    pub(super) tables: wgpu::BindGroupLayout,
    pub(super) evaluated: wgpu::BindGroupLayout,
}

/// One vertex attribute at offset 0.
fn attribute(location: u32, format: wgpu::VertexFormat) -> [wgpu::VertexAttribute; 1] {
    [wgpu::VertexAttribute { format, offset: 0, shader_location: location }]
}

/// A buffer of one attribute per vertex.
fn vertices(stride: u64, attributes: &[wgpu::VertexAttribute]) -> Option<wgpu::VertexBufferLayout<'_>> {
    Some(wgpu::VertexBufferLayout { array_stride: stride, step_mode: wgpu::VertexStepMode::Vertex, attributes })
}

/// A line set's colour: one per draw (an instance attribute of one instance).
fn per_line(colour: &[wgpu::VertexAttribute]) -> Option<wgpu::VertexBufferLayout<'_>> {
    Some(wgpu::VertexBufferLayout { array_stride: 16, step_mode: wgpu::VertexStepMode::Instance, attributes: colour })
}

/// What the face's pipelines share: the device, bind group layouts, target
/// format and sample count.
struct Pipelines<'a> {
    device: &'a wgpu::Device,
    layouts: &'a [&'a wgpu::BindGroupLayout],
    format: wgpu::TextureFormat,
    samples: u32,
}

impl Pipelines<'_> {
    fn make(
        &self,
        shader: &wgpu::ShaderModule,
        (vertex, fragment): (&str, &str),
        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
        (topology, blend): (wgpu::PrimitiveTopology, Option<wgpu::BlendState>),
        depth: (bool, wgpu::CompareFunction),
    ) -> wgpu::RenderPipeline {
        let layouts: Vec<_> = self.layouts.iter().map(|&l| Some(l)).collect();
        let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("pde-face pipeline layout"),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(vertex),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: shader,
                entry_point: Some(vertex),
                compilation_options: Default::default(),
                buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology,
                front_face: wgpu::FrontFace::Ccw,
                // The face is an open surface: its inside shows at the edges
                // when it turns, so both sides are drawn.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(depth.0),
                depth_compare: Some(depth.1),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState { count: self.samples, ..Default::default() },
            fragment: Some(wgpu::FragmentState {
                module: shader,
                entry_point: Some(fragment),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// The face: opaque triangles that write depth.
    fn face(
        &self,
        shader: &wgpu::ShaderModule,
        entry: &str,
        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    ) -> wgpu::RenderPipeline {
        let triangles = (wgpu::PrimitiveTopology::TriangleList, None);
        self.make(shader, (entry, "fs_main"), buffers, triangles, (true, wgpu::CompareFunction::Less))
    }

    /// Lines over it, premultiplied, tested against its depth but leaving it as it is.
    fn lines(
        &self,
        shader: &wgpu::ShaderModule,
        entry: &str,
        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    ) -> wgpu::RenderPipeline {
        let lines = (wgpu::PrimitiveTopology::LineList, Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING));
        self.make(shader, (entry, "fs_line"), buffers, lines, (false, wgpu::CompareFunction::LessEqual))
    }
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
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("pde-face shader"),
            source: wgpu::ShaderSource::Wgsl(FACE_WGSL.into()),
        });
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
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: NonZeroU64::new(std::mem::size_of::<AnatomyUniforms>() as u64),
                    },
                    count: None,
                },
            ],
        });
        let position = attribute(0, wgpu::VertexFormat::Float32x3);
        let normal = attribute(1, wgpu::VertexFormat::Float32x3);
        let uv = attribute(2, wgpu::VertexFormat::Float32x2);
        let colour = attribute(1, wgpu::VertexFormat::Float32x4);
        let plan = Pipelines { device: &device, layouts: &[&layout], format, samples };
        let pipeline =
            plan.face(&shader, "vs_main", &[vertices(12, &position), vertices(12, &normal), vertices(8, &uv)]);
        let line_pipeline = plan.lines(&shader, "vs_line", &[vertices(12, &position), per_line(&colour)]);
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
        Gpu {
            device,
            queue,
            format,
            samples,
            pipeline,
            line_pipeline,
            layout,
            sampler,
            placeholder,
            surface: OnceCell::new(),
        }
    }

    /// The pipelines of a surface evaluated on the GPU (the pass that
    /// evaluates it, `surface_evaluate.wgsl`, and the face and lines that
    /// read it, `face_surface.wgsl`), made when a renderer first draws one.
    pub(super) fn surface(&self) -> &SurfacePipelines {
        self.surface.get_or_init(|| {
            let module = |label, source: String| {
                self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            };
            let evaluation =
                module("pde-face surface evaluation", format!("{}\n{}", surface::SURFACE_WGSL, surface::EVALUATE_WGSL));
            let shader =
                module("pde-face surface shader", format!("{FACE_WGSL}\n{}", super::wgsl::wgsl!("face_surface.wgsl")));
            let tables = surface::tables_layout(&self.device, wgpu::ShaderStages::FRAGMENT);
            let evaluated = surface::evaluated_layout(&self.device);
            let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("pde-face surface evaluation"),
                bind_group_layouts: &[None, Some(&tables)],
                immediate_size: 0,
            });
            let target = Some(wgpu::ColorTargetState {
                format: surface::EVALUATED_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            });
            let evaluate = self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("pde-face surface evaluation"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &evaluation,
                    entry_point: Some("vs_evaluate"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &evaluation,
                    entry_point: Some("fs_evaluate"),
                    compilation_options: Default::default(),
                    targets: &[target.clone(), target],
                }),
                multiview_mask: None,
                cache: None,
            });
            let plan = Pipelines {
                device: &self.device,
                layouts: &[&self.layout, &evaluated],
                format: self.format,
                samples: self.samples,
            };
            let uv = attribute(2, wgpu::VertexFormat::Float32x2);
            let colour = attribute(1, wgpu::VertexFormat::Float32x4);
            SurfacePipelines {
                evaluate,
                face: plan.face(&shader, "vs_surface", &[vertices(8, &uv)]),
                lines: plan.lines(&shader, "vs_surface_line", &[per_line(&colour)]),
                tables,
                evaluated,
            }
        })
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

    /// A renderer's bind group: its uniforms, `texture`, the sampler, its
    /// anatomy's uniforms.
    pub(super) fn bind(&self, uniforms: &wgpu::Buffer, anatomy: &wgpu::Buffer, texture: &Texture) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pde-face bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&texture.view) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                wgpu::BindGroupEntry { binding: 3, resource: anatomy.as_entire_binding() },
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
