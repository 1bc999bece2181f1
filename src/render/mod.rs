//! The renderer: draws a textured triangle mesh with skin-like shading,
//! through wgpu. It never solves: meshes come in as slices (positions,
//! normals, texture coordinates, triangles) and are drawn as they are.
//!
//! A [`Gpu`] holds a device with the pipelines, compiled once; any number
//! of [`Renderer`]s draw on it, each with its mesh's buffers, its uniforms,
//! the [`Texture`] it shows (which renderers may share) and its per-size
//! targets (multisampled colour, depth). A renderer draws into any colour
//! view of its [`Renderer::format`]: a canvas's current texture in the
//! browser (the web layer's views), an offscreen texture natively
//! ([`offscreen`]). The shader is `face.wgsl` beside this file.
//!
//! Colour: the texture is uploaded as `Rgba8UnormSrgb`, so sampling decodes
//! it to linear light; shading is linear; the target must be an sRGB format
//! (a canvas that offers only `Rgba8Unorm`/`Bgra8Unorm` is drawn through its
//! sRGB view format), so writing encodes again. Both backends thus give the
//! same pixels.

mod anatomy;
pub mod camera;
mod creases;
mod gpu;
mod lines;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;
mod readback;
pub mod surface;
mod wgsl;

use std::rc::Rc;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

pub use anatomy::{Anatomy, Eyeball, Opening, Teeth, PUPIL};
pub use camera::{Bounds, Camera};
pub use creases::Creases;
pub use gpu::{Gpu, Texture};
pub use lines::{Lines, LIFT};
pub use readback::Readback;

use anatomy::AnatomyUniforms;
use lines::GpuLines;
use surface::{EvaluatedSurface, SurfaceGrid, SurfaceTextures};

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
    #[error("a frame must be at least 1×1 pixel, not {width}×{height}")]
    EmptyFrame { width: u32, height: u32 },
    #[error(
        "a {width}×{height} frame needs a {bytes}-byte readback buffer, more than this GPU's largest ({max} bytes)"
    )]
    FrameBuffer { width: u32, height: u32, bytes: u64, max: u64 },
    #[error("the GPU ran out of memory for a {width}×{height} frame: {message}")]
    OutOfMemory { width: u32, height: u32, message: String },
    #[error("the drawing surface failed: {0}")]
    Surface(String),
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    #[error("the lines: {0}")]
    Lines(String),
    #[error("the surface's tables: {0}")]
    Tables(String),
    #[error("the renderer is drawing {drawing}, so {call} does not apply")]
    Drawing { drawing: &'static str, call: &'static str },
    #[error("the anatomy: {0}")]
    Anatomy(String),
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
        check_triangles(self.indices, n)?;
        check_finite(self.positions)
    }
}

/// A surface as the renderer takes it (see [`surface`]): the grid's
/// tables, a state's fit table, and the welded grid's texture coordinates
/// and triangles, as for a [`MeshData`] of the same grid. Its vertex k is
/// the welded grid's: `P (nu − 1) + 1` rows of `nv`.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceData<'a> {
    pub grid: SurfaceGrid<'a>,
    pub fit: &'a [f32],
    pub uvs: &'a [[f32; 2]],
    pub indices: &'a [u32],
}

impl SurfaceData<'_> {
    /// Vertices of the welded grid.
    pub fn vertices(&self) -> usize {
        self.grid.rows() * self.grid.nv
    }

    /// Checks the tables' shapes, one texture coordinate per vertex and the
    /// triangles (the fit is checked as it is written).
    pub fn validate(&self) -> Result<(), RenderError> {
        self.grid.validate()?;
        let n = self.vertices();
        if self.uvs.len() != n {
            return Err(RenderError::MeshShape { positions: n, normals: n, uvs: self.uvs.len() });
        }
        check_triangles(self.indices, n)
    }
}

/// Encodes the copy of `surface`'s fit into its texture and the pass that
/// evaluates it at every vertex into its targets (`surface_evaluate.wgsl`).
fn evaluate(encoder: &mut wgpu::CommandEncoder, pipelines: &gpu::SurfacePipelines, surface: &GpuSurface) {
    let target = |view| {
        Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
        })
    };
    surface.tables.copy_fit(encoder);
    let [positions, normals] = &surface.evaluated.views;
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("pde-face surface evaluation"),
        color_attachments: &[target(positions), target(normals)],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(&pipelines.evaluate);
    pass.set_bind_group(1, surface.tables.bind_group(), &[]);
    pass.draw(0..3, 0..1);
}

/// A buffer made with `contents`, for `usage` and later writes.
fn buffer(device: &wgpu::Device, label: &str, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage: usage | wgpu::BufferUsages::COPY_DST,
    })
}

fn check_triangles(indices: &[u32], vertices: usize) -> Result<(), RenderError> {
    if !indices.len().is_multiple_of(3) {
        return Err(RenderError::IndexCount(indices.len()));
    }
    if let Some((at, &value)) = indices.iter().enumerate().find(|(_, &i)| i as usize >= vertices) {
        return Err(RenderError::IndexRange { at, value, vertices });
    }
    Ok(())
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
    sky: [f32; 4],
}

impl Uniforms {
    /// The lights are fixed to the camera, as in a portrait studio: the key
    /// from the viewer's upper left, the fill from the right, both from the
    /// viewer's side, so that any orbit shows a lit face.
    ///
    /// `head` carries the model's frame into the viewer's, and back (the
    /// head's pose, [`Anatomy::head`]). The shaders work in the model's
    /// frame, so the camera, the lights and the sky come into it by the
    /// inverse, and the projection takes the head's transform first: a
    /// rigid map keeps every dot product, so this draws exactly the face
    /// carried by `head`.
    fn new(camera: &Camera, aspect: f32, style: &Style, [head, back_to_model]: [Mat4; 2]) -> Uniforms {
        let eye = camera.eye();
        let back = (eye - camera.target).normalize_or(Vec3::Z);
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let key = (-0.45 * right + 0.55 * up + 0.7 * back).normalize();
        let fill = (0.7 * right + 0.1 * up + 0.7 * back).normalize();
        let base = style.base.map(srgb_to_linear);
        let into = |v: Vec3| back_to_model.transform_vector3(v).normalize_or(v);
        Uniforms {
            view_proj: (camera.view_proj(aspect) * head).to_cols_array_2d(),
            eye: back_to_model.transform_point3(eye).extend(LIFT).to_array(),
            key: into(key).extend(style.key).to_array(),
            fill: into(fill).extend(style.fill).to_array(),
            shading: [style.ambient, style.specular, style.wrap, if style.textured { 1.0 } else { 0.0 }],
            base: [base[0], base[1], base[2], 1.0],
            sky: into(Vec3::Y).extend(0.0).to_array(),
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
    source: Source,
    uvs: wgpu::Buffer,
    indices: wgpu::Buffer,
    vertices: usize,
    index_count: u32,
}

/// Freeing GPU memory when the Rust handle goes: WebGPU (through wgpu)
/// otherwise keeps a buffer or texture until the JS garbage collector finds
/// its handle, which a page making and removing faces may outrun.
impl Drop for GpuMesh {
    fn drop(&mut self) {
        if let Source::Buffers { positions, normals } = &self.source {
            positions.destroy();
            normals.destroy();
        }
        self.uvs.destroy();
        self.indices.destroy();
    }
}

/// Where a mesh's positions and normals come from: buffers the CPU wrote,
/// or the surface evaluated on the GPU from its tables and fit.
enum Source {
    Buffers { positions: wgpu::Buffer, normals: wgpu::Buffer },
    Surface(Box<GpuSurface>),
}

/// A surface on the GPU: its tables and fit, the targets they are
/// evaluated into, and whether those are behind the fit.
struct GpuSurface {
    tables: SurfaceTextures,
    evaluated: EvaluatedSurface,
    stale: bool,
}

impl Source {
    fn name(&self) -> &'static str {
        match self {
            Source::Buffers { .. } => "a mesh",
            Source::Surface(_) => "a surface from its fit",
        }
    }
}

/// A texture and its default view.
type Target = (wgpu::Texture, wgpu::TextureView);

struct Targets {
    size: (u32, u32),
    color: Option<Target>,
    depth: Target,
    staging: Option<Target>,
}

impl Drop for Targets {
    fn drop(&mut self) {
        for (texture, _) in self.color.iter().chain([&self.depth]).chain(&self.staging) {
            texture.destroy();
        }
    }
}

/// Draws one mesh with one texture on a shared [`Gpu`]; see the module docs.
pub struct Renderer {
    gpu: Rc<Gpu>,
    uniforms: wgpu::Buffer,
    /// The anatomy's uniforms (`anatomy.wgsl`), and what they were written from.
    anatomy: wgpu::Buffer,
    anatomy_shown: Option<Anatomy>,
    bind_group: wgpu::BindGroup,
    texture: Option<Rc<Texture>>,
    mesh: Option<GpuMesh>,
    lines: Vec<GpuLines>,
    targets: Option<Targets>,
}

impl Drop for Renderer {
    fn drop(&mut self) {
        self.uniforms.destroy();
        self.anatomy.destroy();
    }
}

impl Renderer {
    /// A renderer on a device of its own, for colour targets of `format`
    /// (an sRGB format; see the module docs) with `samples` samples per
    /// pixel (1 or 4).
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, format: wgpu::TextureFormat, samples: u32) -> Renderer {
        Renderer::on(Rc::new(Gpu::new(device, queue, format, samples)))
    }

    /// A renderer on `gpu`, which any number of renderers share: each has
    /// its own mesh, lines, texture binding and targets.
    pub fn on(gpu: Rc<Gpu>) -> Renderer {
        let uniforms = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let anatomy = buffer(
            &gpu.device,
            "pde-face anatomy",
            bytemuck::bytes_of(&AnatomyUniforms::new(None)),
            wgpu::BufferUsages::UNIFORM,
        );
        let bind_group = gpu.bind(&uniforms, &anatomy, &gpu.placeholder);
        Renderer {
            gpu,
            uniforms,
            anatomy,
            anatomy_shown: None,
            bind_group,
            texture: None,
            mesh: None,
            lines: Vec::new(),
            targets: None,
        }
    }

    /// What lies behind the surface's openings ([`Anatomy`]), or none (the
    /// surface alone, its texture showing there). Written only when it
    /// changes: a state's few uniforms. On an error the anatomy drawn so
    /// far stays.
    pub fn set_anatomy(&mut self, anatomy: Option<&Anatomy>) -> Result<(), RenderError> {
        if let Some(a) = anatomy {
            a.validate()?;
        }
        if self.anatomy_shown.as_ref() != anatomy {
            self.gpu.queue.write_buffer(&self.anatomy, 0, bytemuck::bytes_of(&AnatomyUniforms::new(anatomy)));
            self.anatomy_shown = anatomy.copied();
        }
        Ok(())
    }

    /// The anatomy drawn, if any.
    pub fn anatomy(&self) -> Option<&Anatomy> {
        self.anatomy_shown.as_ref()
    }

    /// The device and pipelines this renderer draws with.
    pub fn gpu(&self) -> &Rc<Gpu> {
        &self.gpu
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.gpu.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.gpu.queue
    }

    /// The colour format it draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.gpu.format
    }

    /// Samples per pixel (4 with multisampling).
    pub fn samples(&self) -> u32 {
        self.gpu.samples
    }

    /// Whether a texture was given (else [`Style::base`] is shown).
    pub fn has_texture(&self) -> bool {
        self.texture.is_some()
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
        let buffer = |label, contents: &[u8], usage| buffer(&self.gpu.device, label, contents, usage);
        let vertex = wgpu::BufferUsages::VERTEX;
        let source = Source::Buffers {
            positions: buffer("pde-face positions", bytemuck::cast_slice(mesh.positions), vertex),
            normals: buffer("pde-face normals", bytemuck::cast_slice(mesh.normals), vertex),
        };
        self.set_geometry(source, mesh.uvs, mesh.indices);
        Ok(())
    }

    /// Replaces the mesh with a surface that the GPU evaluates
    /// from its tables and fit (see [`surface`]), after
    /// [`SurfaceData::validate`], and clears the lines. Each state after
    /// this is one [`Renderer::set_fit`]. On an error the mesh drawn so far
    /// stays, with its lines.
    pub fn set_surface(&mut self, surface: SurfaceData<'_>) -> Result<(), RenderError> {
        surface.validate()?;
        let pipelines = self.gpu.surface();
        let mut tables = SurfaceTextures::new(&self.gpu.device, &self.gpu.queue, &surface.grid, &pipelines.tables)?;
        tables.set_fit(&self.gpu.queue, surface.fit)?;
        let evaluated = EvaluatedSurface::new(&self.gpu.device, &surface.grid, &pipelines.evaluated)?;
        let surface_on_gpu = GpuSurface { tables, evaluated, stale: true };
        self.set_geometry(Source::Surface(Box::new(surface_on_gpu)), surface.uvs, surface.indices);
        Ok(())
    }

    /// A new state of the surface being drawn: its fit table, in the
    /// layout of the [`SurfaceGrid`] it was set with (one texture write).
    /// On an error the state drawn so far stays.
    pub fn set_fit(&mut self, fit: &[f32]) -> Result<(), RenderError> {
        match self.mesh.as_mut().map(|m| &mut m.source) {
            Some(Source::Surface(surface)) => {
                surface.tables.set_fit(&self.gpu.queue, fit)?;
                surface.stale = true;
                Ok(())
            }
            other => {
                let drawing = other.map_or("nothing", |s| s.name());
                Err(RenderError::Drawing { drawing, call: "set_fit" })
            }
        }
    }

    fn set_geometry(&mut self, source: Source, uvs: &[[f32; 2]], indices: &[u32]) {
        let buffer = |label, contents: &[u8], usage| buffer(&self.gpu.device, label, contents, usage);
        self.mesh = Some(GpuMesh {
            source,
            uvs: buffer("pde-face uvs", bytemuck::cast_slice(uvs), wgpu::BufferUsages::VERTEX),
            indices: buffer("pde-face indices", bytemuck::cast_slice(indices), wgpu::BufferUsages::INDEX),
            vertices: uvs.len(),
            index_count: indices.len() as u32,
        });
        self.lines.clear();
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
        let device = &self.gpu.device;
        let buffer = |label, contents: &[u8], usage| buffer(device, label, contents, usage);
        self.lines.truncate(sets.len());
        for (k, set) in sets.iter().enumerate() {
            let colour = set.linear_colour();
            let own = set.points;
            match self.lines.get_mut(k).filter(|gpu| gpu.fits(set)) {
                Some(gpu) => {
                    if let (Some((points, _)), Some(own)) = (&gpu.points, own) {
                        self.gpu.queue.write_buffer(points, 0, bytemuck::cast_slice(own));
                    }
                    if gpu.written != set.segments {
                        self.gpu.queue.write_buffer(&gpu.segments, 0, bytemuck::cast_slice(set.segments));
                        gpu.written.copy_from_slice(set.segments);
                    }
                    self.gpu.queue.write_buffer(&gpu.colour, 0, bytemuck::bytes_of(&colour));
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
        match self.mesh.as_ref().map(|m| &m.source) {
            Some(Source::Buffers { positions: p, normals: n }) => {
                self.gpu.queue.write_buffer(p, 0, bytemuck::cast_slice(positions));
                self.gpu.queue.write_buffer(n, 0, bytemuck::cast_slice(normals));
            }
            Some(surface) => return Err(RenderError::Drawing { drawing: surface.name(), call: "update_mesh" }),
            None => {}
        }
        Ok(())
    }

    /// Sets the texture from `width × height` RGBA pixels (see
    /// [`Gpu::texture`]). On an error the texture shown so far stays.
    pub fn set_texture(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
        let texture = self.gpu.texture(width, height, rgba)?;
        self.use_texture(texture);
        Ok(())
    }

    /// Shows `texture`, uploaded on this renderer's [`Gpu`] (perhaps shown
    /// by other renderers too).
    pub fn use_texture(&mut self, texture: Rc<Texture>) {
        self.bind_group = self.gpu.bind(&self.uniforms, &self.anatomy, &texture);
        self.texture = Some(texture);
    }

    /// The texture shown, if one was given.
    pub fn texture(&self) -> Option<&Rc<Texture>> {
        self.texture.as_ref()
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
        let copy = target.format() != self.gpu.format;
        self.ensure_targets(width, height, copy);
        let head = self.anatomy_shown.map_or([Mat4::IDENTITY; 2], |a| [a.head, a.head_inverse]);
        let uniforms = Uniforms::new(camera, width as f32 / height as f32, style, head);
        self.gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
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
            Some((_, msaa)) => (msaa, Some(output)),
            None => (output, None),
        };
        let mut encoder =
            self.gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pde-face frame") });
        if let Some(Source::Surface(surface)) = self.mesh.as_mut().map(|m| &mut m.source) {
            if surface.stale {
                evaluate(&mut encoder, self.gpu.surface(), surface);
                surface.stale = false;
            }
        }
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
                    view: &targets.depth.1,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some(mesh) = &self.mesh {
                pass.set_bind_group(0, &self.bind_group, &[]);
                match &mesh.source {
                    Source::Buffers { positions, normals } => {
                        pass.set_pipeline(&self.gpu.pipeline);
                        pass.set_vertex_buffer(0, positions.slice(..));
                        pass.set_vertex_buffer(1, normals.slice(..));
                        pass.set_vertex_buffer(2, mesh.uvs.slice(..));
                    }
                    Source::Surface(surface) => {
                        pass.set_pipeline(&self.gpu.surface().face);
                        pass.set_bind_group(1, &surface.evaluated.bind_group, &[]);
                        pass.set_vertex_buffer(0, mesh.uvs.slice(..));
                    }
                }
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
                for set in self.lines.iter().filter(|set| set.ends > 0) {
                    // A set of its own points, or of the mesh's vertices: from
                    // the buffers, or evaluated again from the surface.
                    match (&set.points, &mesh.source) {
                        (Some((points, _)), _) | (None, Source::Buffers { positions: points, .. }) => {
                            pass.set_pipeline(&self.gpu.line_pipeline);
                            pass.set_vertex_buffer(0, points.slice(..));
                            pass.set_vertex_buffer(1, set.colour.slice(..));
                        }
                        (None, Source::Surface(surface)) => {
                            pass.set_pipeline(&self.gpu.surface().lines);
                            pass.set_bind_group(1, &surface.evaluated.bind_group, &[]);
                            pass.set_vertex_buffer(0, set.colour.slice(..));
                        }
                    }
                    pass.set_index_buffer(set.segments.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..set.ends as u32, 0, 0..1);
                }
            }
        }
        if let Some((staging, _)) = staging {
            let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
            encoder.copy_texture_to_texture(staging.as_image_copy(), target.as_image_copy(), size);
        }
        self.gpu.queue.submit([encoder.finish()]);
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
            let texture = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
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
        let color =
            (self.gpu.samples > 1).then(|| make("pde-face msaa colour", self.gpu.format, self.gpu.samples, none));
        let depth = make("pde-face depth", DEPTH_FORMAT, self.gpu.samples, none);
        let staging = staged.then(|| make("pde-face staging", self.gpu.format, 1, wgpu::TextureUsages::COPY_SRC));
        self.targets = Some(Targets { size: (width, height), color, depth, staging });
    }
}

/// The mip chain of an RGBA image, level 0 first, down to 1 × 1: level k+1
/// is `max(1, w/2) × max(1, h/2)`, each texel the mean of the (up to) 2 × 2
/// texels above it, averaged in linear light so that the small levels do
/// not darken.
pub fn mip_chain(width: u32, height: u32, rgba: &[u8]) -> Vec<(u32, u32, Vec<u8>)> {
    let mut levels = vec![(width, height, rgba.to_vec())];
    levels.extend(mip_levels(width, height, rgba));
    levels
}

/// The levels of [`mip_chain`] below level 0 (which is `rgba` itself).
pub(crate) fn mip_levels(width: u32, height: u32, rgba: &[u8]) -> Vec<(u32, u32, Vec<u8>)> {
    let to_linear: Vec<f32> = (0..256).map(|v| srgb_to_linear(v as f32 / 255.0)).collect();
    let encode = SrgbEncoder::new();
    let mut levels: Vec<(u32, u32, Vec<u8>)> = Vec::new();
    let (mut w, mut h) = (width as usize, height as usize);
    while w > 1 || h > 1 {
        let above = levels.last().map_or(rgba, |l| &l.2);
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
                    out[4 * (y * nw + x) + c] = if c == 3 { (mean * 255.0).round() as u8 } else { encode.byte(mean) };
                }
            }
        }
        levels.push((nw as u32, nh as u32, out));
        (w, h) = (nw, nh);
    }
    levels
}

/// Linear light to an sRGB byte, `round(255 · linear_to_srgb(c))`, by
/// looking the answer up among the 255 values of `c` where it steps up (a
/// binary search), not by a `powf` per channel: a mip chain of a 1024²
/// texture encodes a million values.
struct SrgbEncoder {
    /// `steps[v]`: the least `c` whose byte is more than `v`.
    steps: [f32; 255],
}

impl SrgbEncoder {
    fn new() -> SrgbEncoder {
        let exact = |c: f32| (linear_to_srgb(c) * 255.0).round();
        let mut steps = [0.0; 255];
        for (v, step) in steps.iter_mut().enumerate() {
            // The least f32 in [0, 1] whose byte exceeds v: a bisection on
            // the bit patterns, which for non-negative floats order as the
            // values do.
            let (mut lo, mut hi) = (0u32, 1f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if exact(f32::from_bits(mid)) > v as f32 {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *step = f32::from_bits(lo);
        }
        SrgbEncoder { steps }
    }

    fn byte(&self, c: f32) -> u8 {
        self.steps.partition_point(|&step| step <= c) as u8
    }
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

    /// A head's pose in the uniforms draws the face it carries: a model
    /// point projects where its carried point does, and its distance to
    /// the eye, its normal's angles to the lights and to the sky are those
    /// of the carried point and normal.
    #[test]
    fn the_uniforms_of_a_turned_head_shade_the_carried_face() {
        let mut camera = Camera::framing(Bounds { centre: Vec3::new(0.0, 0.0, 4.0), radius: 12.0 });
        camera.set_angles_deg(15.0, -10.0);
        let head = Mat4::from_translation(Vec3::new(0.0, -4.0, 2.0))
            * Mat4::from_euler(glam::EulerRot::YXZ, 0.35, -0.2, 0.1)
            * Mat4::from_translation(Vec3::new(0.0, 4.0, 0.0));
        let style = Style::default();
        let (rest, turned) = (
            Uniforms::new(&camera, 1.5, &style, [Mat4::IDENTITY; 2]),
            Uniforms::new(&camera, 1.5, &style, [head, head.inverse()]),
        );
        let v = |a: [f32; 4]| Vec3::new(a[0], a[1], a[2]);
        let (p, n) = (Vec3::new(1.0, 2.0, 9.0), Vec3::new(0.3, -0.4, 0.8).normalize());
        let (hp, hn) = (head.transform_point3(p), head.transform_vector3(n));
        let clip = |u: &Uniforms, q: Vec3| Mat4::from_cols_array_2d(&u.view_proj) * q.extend(1.0);
        assert!((clip(&turned, p) - clip(&rest, hp)).length() < 1e-4);
        assert!(((v(turned.eye) - p).length() - (v(rest.eye) - hp).length()).abs() < 1e-4);
        for (a, b) in [(turned.key, rest.key), (turned.fill, rest.fill), (turned.sky, rest.sky)] {
            assert!((n.dot(v(a)) - hn.dot(v(b))).abs() < 1e-5, "{a:?} {b:?}");
            assert_eq!(a[3], b[3]);
        }
        assert_eq!(v(rest.sky), Vec3::Y);
    }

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
    fn the_srgb_encoder_gives_the_bytes_the_formula_gives() {
        let encode = SrgbEncoder::new();
        let exact = |c: f32| (linear_to_srgb(c) * 255.0).round() as u8;
        // A dense sweep, and each step's two neighbouring floats.
        for i in 0..=200_000 {
            let c = i as f32 / 200_000.0;
            assert_eq!(encode.byte(c), exact(c), "{c}");
        }
        for &step in &encode.steps {
            for c in [f32::from_bits(step.to_bits() - 1), step] {
                assert_eq!(encode.byte(c), exact(c), "{c}");
            }
        }
        assert_eq!((encode.byte(0.0), encode.byte(0.5), encode.byte(1.0)), (0, 188, 255));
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
