//! The renderer: draws a textured triangle mesh with skin-like shading,
//! through wgpu. It never solves: meshes come in as slices (positions,
//! normals, texture coordinates, triangles) and are drawn as they are.
//!
//! One [`Renderer`] holds a device's pipeline, the mesh's buffers, the
//! texture and the per-size targets (multisampled colour, depth). It draws
//! into any colour view of its [`Renderer::format`]: a canvas's current
//! texture in the browser (the web layer's view), an offscreen texture natively
//! ([`offscreen`]). The shader is `face.wgsl` beside this file.
//!
//! Colour: the texture is uploaded as `Rgba8UnormSrgb`, so sampling decodes
//! it to linear light; shading is linear; the target must be an sRGB format
//! (a canvas that offers only `Rgba8Unorm`/`Bgra8Unorm` is drawn through its
//! sRGB view format), so writing encodes again. Both backends thus give the
//! same pixels.

pub mod camera;
mod lines;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;
mod readback;

use std::num::NonZeroU64;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use wgpu::util::DeviceExt;

pub use camera::{Bounds, Camera};
pub use lines::{Lines, LIFT};
pub use readback::Readback;

use lines::GpuLines;

/// What went wrong in the renderer, or with what it was given.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RenderError {
    #[error("no GPU adapter{0}")]
    NoAdapter(String),
    #[error("the GPU device could not be created: {0}")]
    Device(String),
    #[error("the mesh has {positions} positions, {normals} normals and {uvs} texture coordinates; they must match")]
    MeshShape { positions: usize, normals: usize, uvs: usize },
    #[error("the mesh's index count {0} is not a multiple of 3")]
    IndexCount(usize),
    #[error("index {value} (triangle corner {at}) is past the mesh's {vertices} vertices")]
    IndexRange { at: usize, value: u32, vertices: usize },
    #[error("position {at} is not finite")]
    NonFinite { at: usize },
    #[error("the update has {found} vertices, the mesh being drawn has {expected}")]
    VertexCount { expected: usize, found: usize },
    #[error("a {width}×{height} RGBA texture needs {expected} bytes, got {found}")]
    TextureBytes { width: u32, height: u32, expected: usize, found: usize },
    #[error("a {width}×{height} texture is larger than this GPU's {max}×{max}")]
    TextureSize { width: u32, height: u32, max: u32 },
    #[error("the drawing surface failed: {0}")]
    Surface(String),
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    #[error("the lines: {0}")]
    Lines(String),
}

/// A mesh as the renderer takes it: parallel vertex arrays and a triangle list.
///
/// `uvs` are the surface's (U, V) (conventions §3: U up the face, V from
/// its right to its left); the texture is an upright image of that domain,
/// sampled at (s, t) = (V, 1 − U) with t down the image.
#[derive(Clone, Copy, Debug)]
pub struct MeshData<'a> {
    pub positions: &'a [[f32; 3]],
    pub normals: &'a [[f32; 3]],
    pub uvs: &'a [[f32; 2]],
    pub indices: &'a [u32],
}

impl MeshData<'_> {
    /// Checks the shapes agree, every index is in range and every position
    /// is finite, so that a bad mesh is refused here rather than drawn as
    /// garbage (or lost as a GPU validation error).
    pub fn validate(&self) -> Result<(), RenderError> {
        let n = self.positions.len();
        if self.normals.len() != n || self.uvs.len() != n {
            return Err(RenderError::MeshShape { positions: n, normals: self.normals.len(), uvs: self.uvs.len() });
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(RenderError::IndexCount(self.indices.len()));
        }
        if let Some((at, &value)) = self.indices.iter().enumerate().find(|(_, &i)| i as usize >= n) {
            return Err(RenderError::IndexRange { at, value, vertices: n });
        }
        check_finite(self.positions)
    }
}

fn check_finite(positions: &[[f32; 3]]) -> Result<(), RenderError> {
    match positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(at) => Err(RenderError::NonFinite { at }),
        None => Ok(()),
    }
}

/// How the face is lit and what is behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Behind the face, as sRGB colour with straight alpha; default
    /// transparent (a canvas shows the page through it).
    pub background: [f32; 4],
    /// Show the texture (true, the default) or plain skin ([`Style::base`]).
    pub textured: bool,
    /// The colour without a texture, sRGB. Default a light skin tone.
    pub base: [f32; 3],
    /// Hemisphere ambient light. Default 0.32.
    pub ambient: f32,
    /// The soft specular's strength (0 = none). Default 1.
    pub specular: f32,
    /// Diffuse wrap, 0 (Lambert) to 1. Default 0.4.
    pub wrap: f32,
    /// The key light's intensity, from the viewer's upper left. Default 0.9.
    pub key: f32,
    /// The fill light's intensity, from the viewer's right. Default 0.3.
    pub fill: f32,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            background: [0.0; 4],
            textured: true,
            base: [0.87, 0.70, 0.60],
            ambient: 0.32,
            specular: 1.0,
            wrap: 0.4,
            key: 0.9,
            fill: 0.3,
        }
    }
}

/// The uniform block of `face.wgsl`, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    key: [f32; 4],
    fill: [f32; 4],
    shading: [f32; 4],
    base: [f32; 4],
}

impl Uniforms {
    /// The lights are fixed to the camera, as in a portrait studio: the key
    /// from the viewer's upper left, the fill from the right, both from the
    /// viewer's side, so that any orbit shows a lit face.
    fn new(camera: &Camera, aspect: f32, style: &Style) -> Uniforms {
        let eye = camera.eye();
        let back = (eye - camera.target).normalize_or(Vec3::Z);
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let key = (-0.45 * right + 0.55 * up + 0.7 * back).normalize();
        let fill = (0.7 * right + 0.1 * up + 0.7 * back).normalize();
        let base = style.base.map(srgb_to_linear);
        Uniforms {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            eye: eye.extend(LIFT).to_array(),
            key: key.extend(style.key).to_array(),
            fill: fill.extend(style.fill).to_array(),
            shading: [style.ambient, style.specular, style.wrap, if style.textured { 1.0 } else { 0.0 }],
            base: [base[0], base[1], base[2], 1.0],
        }
    }
}

/// The sRGB transfer function's inverse (IEC 61966-2-1), for colours given
/// as sRGB that the shader needs in linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The depth buffer's format: in WebGL2's downlevel set, and enough for a face.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// The sample count to ask for: 4 where the format allows it, else 1.
pub fn sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    let flags = adapter.get_texture_format_features(format).flags;
    if flags.sample_count_supported(4) {
        4
    } else {
        1
    }
}

/// The limits the renderer asks for: WebGL2's, raised to what the adapter
/// offers for texture size, so one build runs on WebGPU and WebGL2 alike.
pub fn required_limits(adapter: &wgpu::Adapter) -> wgpu::Limits {
    wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
}

struct GpuMesh {
    positions: wgpu::Buffer,
    normals: wgpu::Buffer,
    uvs: wgpu::Buffer,
    indices: wgpu::Buffer,
    vertices: usize,
    index_count: u32,
}

struct Targets {
    size: (u32, u32),
    color: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    staging: Option<(wgpu::Texture, wgpu::TextureView)>,
}

/// Draws one mesh with one texture; see the module docs.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    format: wgpu::TextureFormat,
    samples: u32,
    pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniforms: wgpu::Buffer,
    sampler: wgpu::Sampler,
    bind_group: wgpu::BindGroup,
    has_texture: bool,
    mesh: Option<GpuMesh>,
    lines: Vec<GpuLines>,
    targets: Option<Targets>,
}

impl Renderer {
    /// A renderer for colour targets of `format` (an sRGB format; see the
    /// module docs) with `samples` samples per pixel (1 or 4).
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, format: wgpu::TextureFormat, samples: u32) -> Renderer {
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
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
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
        let placeholder = upload_texture(&device, &queue, 1, 1, &[255, 255, 255, 255]);
        let bind_group = bind(&device, &layout, &uniforms, &placeholder, &sampler);
        Renderer {
            device,
            queue,
            format,
            samples,
            pipeline,
            line_pipeline,
            layout,
            uniforms,
            sampler,
            bind_group,
            has_texture: false,
            mesh: None,
            lines: Vec::new(),
            targets: None,
        }
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The colour format it draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Samples per pixel (4 with multisampling).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Whether a texture was given (else [`Style::base`] is shown).
    pub fn has_texture(&self) -> bool {
        self.has_texture
    }

    /// Vertices of the mesh being drawn, 0 before [`Renderer::set_mesh`].
    pub fn vertices(&self) -> usize {
        self.mesh.as_ref().map_or(0, |m| m.vertices)
    }

    /// Replaces the mesh (new buffers), after [`MeshData::validate`], and
    /// clears the lines (which may name its vertices). On an error the mesh
    /// drawn so far stays, with its lines.
    pub fn set_mesh(&mut self, mesh: MeshData<'_>) -> Result<(), RenderError> {
        mesh.validate()?;
        let buffer = |label, contents: &[u8], usage| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
        };
        let vertex = wgpu::BufferUsages::VERTEX;
        self.mesh = Some(GpuMesh {
            positions: buffer("pde-face positions", bytemuck::cast_slice(mesh.positions), vertex),
            normals: buffer("pde-face normals", bytemuck::cast_slice(mesh.normals), vertex),
            uvs: buffer("pde-face uvs", bytemuck::cast_slice(mesh.uvs), vertex),
            indices: buffer("pde-face indices", bytemuck::cast_slice(mesh.indices), wgpu::BufferUsages::INDEX),
            vertices: mesh.positions.len(),
            index_count: mesh.indices.len() as u32,
        });
        self.lines.clear();
        Ok(())
    }

    /// Sets the lines drawn over the mesh (see [`Lines`]), after checking
    /// every set against the mesh being drawn. Sets of the same sizes as the
    /// last call's, in the same places, are written into the buffers they
    /// had; an animation's overlay allocates nothing. On an error the lines
    /// drawn so far stay.
    pub fn set_lines(&mut self, sets: &[Lines<'_>]) -> Result<(), RenderError> {
        let vertices = self.vertices();
        for (k, set) in sets.iter().enumerate() {
            set.validate(vertices).map_err(|e| RenderError::Lines(format!("set {k}: {e}")))?;
        }
        let device = &self.device;
        let buffer = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
        };
        self.lines.truncate(sets.len());
        for (k, set) in sets.iter().enumerate() {
            let colour = set.linear_colour();
            let own = set.points;
            match self.lines.get_mut(k).filter(|gpu| gpu.fits(set)) {
                Some(gpu) => {
                    if let (Some((points, _)), Some(own)) = (&gpu.points, own) {
                        self.queue.write_buffer(points, 0, bytemuck::cast_slice(own));
                    }
                    if gpu.written != set.segments {
                        self.queue.write_buffer(&gpu.segments, 0, bytemuck::cast_slice(set.segments));
                        gpu.written.copy_from_slice(set.segments);
                    }
                    self.queue.write_buffer(&gpu.colour, 0, bytemuck::bytes_of(&colour));
                }
                None => {
                    let vertex = wgpu::BufferUsages::VERTEX;
                    // A buffer may not be empty: an empty set keeps one unused index.
                    let segments: &[u32] = if set.segments.is_empty() { &[0] } else { set.segments };
                    let gpu = GpuLines {
                        points: own.map(|p| (buffer("pde-face line points", bytemuck::cast_slice(p), vertex), p.len())),
                        segments: buffer(
                            "pde-face line segments",
                            bytemuck::cast_slice(segments),
                            wgpu::BufferUsages::INDEX,
                        ),
                        ends: set.segments.len(),
                        written: set.segments.to_vec(),
                        colour: buffer("pde-face line colour", bytemuck::bytes_of(&colour), vertex),
                    };
                    if k < self.lines.len() {
                        self.lines[k] = gpu;
                    } else {
                        self.lines.push(gpu);
                    }
                }
            }
        }
        Ok(())
    }

    /// New positions and normals for the mesh being drawn (an expression
    /// changed; the triangles and texture coordinates did not): two buffer
    /// writes, nothing allocated on the GPU.
    pub fn update_mesh(&mut self, positions: &[[f32; 3]], normals: &[[f32; 3]]) -> Result<(), RenderError> {
        let expected = self.vertices();
        for found in [positions.len(), normals.len()] {
            if found != expected {
                return Err(RenderError::VertexCount { expected, found });
            }
        }
        check_finite(positions)?;
        if let Some(mesh) = &self.mesh {
            self.queue.write_buffer(&mesh.positions, 0, bytemuck::cast_slice(positions));
            self.queue.write_buffer(&mesh.normals, 0, bytemuck::cast_slice(normals));
        }
        Ok(())
    }

    /// Sets the texture from `width × height` RGBA pixels (sRGB, rows from
    /// the top, i.e. V = 0 at the top as in the model's texture files), with
    /// a full mip chain. On an error the texture shown so far stays.
    pub fn set_texture(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
        let expected = 4 * width as usize * height as usize;
        if rgba.len() != expected || width == 0 || height == 0 {
            return Err(RenderError::TextureBytes { width, height, expected, found: rgba.len() });
        }
        let max = self.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(RenderError::TextureSize { width, height, max });
        }
        let texture = upload_texture(&self.device, &self.queue, width, height, rgba);
        self.bind_group = bind(&self.device, &self.layout, &self.uniforms, &texture, &self.sampler);
        self.has_texture = true;
        Ok(())
    }

    /// Draws the mesh (or only the background, before a mesh is set) into
    /// `target` and submits the work. The target's format is
    /// [`Renderer::format`], or its plain (non-sRGB) twin, as a WebGPU
    /// canvas's is: then the frame is drawn into an sRGB texture of the
    /// renderer's own and copied over, bytes as they are. (Resolving
    /// multisamples straight into a canvas's sRGB view loses the encoding on
    /// some stacks, Chromium's SwiftShader among them; a copy is exact
    /// everywhere.) The target needs `COPY_DST` usage then.
    pub fn draw(&mut self, target: &wgpu::Texture, camera: &Camera, style: &Style) {
        let (width, height) = (target.width(), target.height());
        let copy = target.format() != self.format;
        self.ensure_targets(width, height, copy);
        let uniforms = Uniforms::new(camera, width as f32 / height as f32, style);
        self.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let targets = self.targets.as_ref().expect("made just above");
        let [r, g, b, a] = style.background;
        // Linear, and premultiplied, as canvases composite.
        let clear = wgpu::Color {
            r: (srgb_to_linear(r) * a) as f64,
            g: (srgb_to_linear(g) * a) as f64,
            b: (srgb_to_linear(b) * a) as f64,
            a: a as f64,
        };
        let direct;
        let staging = targets.staging.as_ref().filter(|_| copy);
        let output = match staging {
            Some((_, view)) => view,
            None => {
                direct = target.create_view(&Default::default());
                &direct
            }
        };
        let (view, resolve_target) = match &targets.color {
            Some(msaa) => (msaa, Some(output)),
            None => (output, None),
        };
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pde-face frame") });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("pde-face pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some(mesh) = &self.mesh {
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, mesh.positions.slice(..));
                pass.set_vertex_buffer(1, mesh.normals.slice(..));
                pass.set_vertex_buffer(2, mesh.uvs.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
                let mut sets = self.lines.iter().filter(|set| set.ends > 0).peekable();
                if sets.peek().is_some() {
                    pass.set_pipeline(&self.line_pipeline);
                }
                for set in sets {
                    let points = set.points.as_ref().map_or(&mesh.positions, |p| &p.0);
                    pass.set_vertex_buffer(0, points.slice(..));
                    pass.set_vertex_buffer(1, set.colour.slice(..));
                    pass.set_index_buffer(set.segments.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..set.ends as u32, 0, 0..1);
                }
            }
        }
        if let Some((staging, _)) = staging {
            let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
            encoder.copy_texture_to_texture(staging.as_image_copy(), target.as_image_copy(), size);
        }
        self.queue.submit([encoder.finish()]);
    }

    /// The multisampled colour, depth and (for a plain target) staging
    /// textures, remade when the size changes or staging is first needed.
    fn ensure_targets(&mut self, width: u32, height: u32, staged: bool) {
        // A staging texture, once made, stays: a frame read back (which needs
        // none) between canvas frames must not make the canvas's anew.
        if self.targets.as_ref().is_some_and(|t| t.size == (width, height) && (t.staging.is_some() || !staged)) {
            return;
        }
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let make = |label, format, samples, usage| {
            let texture = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            (texture, view)
        };
        let none = wgpu::TextureUsages::empty();
        let color = (self.samples > 1).then(|| make("pde-face msaa colour", self.format, self.samples, none).1);
        let depth = make("pde-face depth", DEPTH_FORMAT, self.samples, none).1;
        let staging = staged.then(|| make("pde-face staging", self.format, 1, wgpu::TextureUsages::COPY_SRC));
        self.targets = Some(Targets { size: (width, height), color, depth, staging });
    }
}

fn bind(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniforms: &wgpu::Buffer,
    texture: &wgpu::Texture,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    let view = texture.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("pde-face bind group"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&view) },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(sampler) },
        ],
    })
}

/// An `Rgba8UnormSrgb` texture with every mip level, each level the 2 × 2
/// box average of the one above ([`mip_chain`]).
fn upload_texture(device: &wgpu::Device, queue: &wgpu::Queue, width: u32, height: u32, rgba: &[u8]) -> wgpu::Texture {
    let levels = mip_chain(width, height, rgba);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("pde-face texture"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, pixels)) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            pixels,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(*h) },
            wgpu::Extent3d { width: *w, height: *h, depth_or_array_layers: 1 },
        );
    }
    texture
}

/// The mip chain of an RGBA image, level 0 first, down to 1 × 1: level k+1
/// is `max(1, w/2) × max(1, h/2)`, each texel the mean of the (up to) 2 × 2
/// texels above it, averaged in linear light so that the small levels do
/// not darken.
pub fn mip_chain(width: u32, height: u32, rgba: &[u8]) -> Vec<(u32, u32, Vec<u8>)> {
    let to_linear: Vec<f32> = (0..256).map(|v| srgb_to_linear(v as f32 / 255.0)).collect();
    let mut levels = vec![(width, height, rgba.to_vec())];
    while let Some((w, h, above)) = levels.last().filter(|(w, h, _)| *w > 1 || *h > 1) {
        let (w, h) = (*w as usize, *h as usize);
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut out = vec![0u8; 4 * nw * nh];
        for y in 0..nh {
            for x in 0..nw {
                let rows = [2 * y, (2 * y + 1).min(h - 1)];
                let cols = [2 * x, (2 * x + 1).min(w - 1)];
                for c in 0..4 {
                    let mut sum = 0.0;
                    for &r in &rows {
                        for &q in &cols {
                            let v = above[4 * (r * w + q) + c];
                            sum += if c == 3 { v as f32 / 255.0 } else { to_linear[v as usize] };
                        }
                    }
                    let mean = sum / 4.0;
                    let encoded = if c == 3 { mean } else { linear_to_srgb(mean) };
                    out[4 * (y * nw + x) + c] = (encoded * 255.0).round() as u8;
                }
            }
        }
        levels.push((nw as u32, nh as u32, out));
    }
    levels
}

/// The sRGB transfer function (IEC 61966-2-1), linear in, encoded out.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_transfer_round_trips_and_matches_known_values() {
        // sRGB 0.5 is 21.4 % linear; 18 % grey is about sRGB 0.461.
        assert!((srgb_to_linear(0.5) - 0.21404).abs() < 1e-4);
        assert!((linear_to_srgb(0.18) - 0.46135).abs() < 1e-4);
        for i in 0..=255 {
            let c = i as f32 / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-5, "{c}");
        }
    }

    #[test]
    fn mip_chain_goes_down_to_one_texel_and_averages_in_linear_light() {
        // 3 × 2: odd widths clamp to the last column.
        let black_white = [0, 0, 0, 255, 255, 255, 255, 255, 0, 0, 0, 255];
        let rgba: Vec<u8> = black_white.iter().chain(black_white.iter()).copied().collect();
        let levels = mip_chain(3, 2, &rgba);
        let sizes: Vec<_> = levels.iter().map(|(w, h, p)| (*w, *h, p.len())).collect();
        assert_eq!(sizes, vec![(3, 2, 24), (1, 1, 4)]);
        // Half black, half white in linear light is sRGB 188, not 128.
        assert_eq!(levels[1].2, vec![188, 188, 188, 255]);
        assert_eq!(mip_chain(8, 1, &[7; 32]).last().unwrap().2, vec![7, 7, 7, 7]);
    }

    #[test]
    fn bad_meshes_are_refused_with_where() {
        let p = [[0.0; 3]; 3];
        let uv = [[0.0; 2]; 3];
        let ok = MeshData { positions: &p, normals: &p, uvs: &uv, indices: &[0, 1, 2] };
        assert_eq!(ok.validate(), Ok(()));
        let short = MeshData { uvs: &uv[..2], ..ok };
        assert_eq!(short.validate(), Err(RenderError::MeshShape { positions: 3, normals: 3, uvs: 2 }));
        let past = MeshData { indices: &[0, 1, 3], ..ok };
        assert_eq!(past.validate(), Err(RenderError::IndexRange { at: 2, value: 3, vertices: 3 }));
        assert_eq!(MeshData { indices: &[0, 1], ..ok }.validate(), Err(RenderError::IndexCount(2)));
        let nan = [[0.0; 3], [f32::NAN, 0.0, 0.0], [0.0; 3]];
        assert_eq!(MeshData { positions: &nan, ..ok }.validate(), Err(RenderError::NonFinite { at: 1 }));
    }
}
