//! The surface evaluated on the GPU (issue 19): the solver's grid tables and
//! a state's fit table as textures, and `surface.wgsl`'s `surface_at`,
//! which sums them as `pde::grid` documents. The renderer takes the tables
//! as slices; it never fits or solves.
//!
//! Every table is an `Rgba32Float` texture read by `textureLoad` (no
//! storage buffers, so WebGL2 runs it as WebGPU does). Once per grid the
//! tables go up; per state, only the fit: one buffer write, copied into the
//! fit's texture by the GPU before the state is evaluated (in Chromium a
//! 32 KB `writeBuffer` costs the CPU a third of a `writeTexture`). A state
//! is evaluated once, by a render pass (`surface_evaluate.wgsl`) that writes every welded vertex's
//! position and normal into an [`EvaluatedSurface`], which the face's vertex
//! shader reads: a frame that changes no state evaluates nothing, and the
//! vertex shader does two texel reads per vertex however often a vertex is
//! shaded. (Evaluating in the vertex shader itself made a frame 2.3× slower
//! than the CPU mesh's on SwiftShader, which shades each triangle corner.)

use std::num::NonZeroU64;

use super::RenderError;

/// The tables of a grid (`pde::GridTables`, in its layout), as slices.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceGrid<'a> {
    pub patches: usize,
    pub nu: usize,
    pub nv: usize,
    pub modes: usize,
    pub conditions: usize,
    pub samples: usize,
    /// `u[(((p G + g) L + l) nu + i) 2 + d]`, G = N + 2.
    pub u: &'a [f32],
    /// `v[((j N) + n − 1) 4 + k]`.
    pub v: &'a [f32],
    /// `stencil_samples[4 j + k]`.
    pub stencil_samples: &'a [u32],
    /// `stencil_weights[8 j + k]`, then the slopes at `8 j + 4 + k`.
    pub stencil_weights: &'a [f32],
    /// At sixth order, where `|X_u|` on a join row is at most this fraction
    /// of the row's longest, the normal is the next row's inside the patch
    /// (the mesher's `pde::VANISHING_TANGENT`).
    pub vanishing: f32,
}

impl SurfaceGrid<'_> {
    fn curves(&self) -> usize {
        3 * self.patches + 1
    }

    /// Fit sources: the curves, then at sixth order the tangents.
    pub fn sources(&self) -> usize {
        self.curves() + if self.conditions > 4 { self.patches + 1 } else { 0 }
    }

    /// Rows of the welded grid, each shared row once: `P (nu − 1) + 1`.
    pub fn rows(&self) -> usize {
        self.patches * (self.nu.max(1) - 1) + 1
    }

    /// Entries per source in the fit table: the mean, `a_n`, `b_n`, the residuals.
    pub fn fit_entries(&self) -> usize {
        2 * self.modes + 1 + self.samples
    }

    /// Whether the slices have the lengths their layout gives.
    pub fn validate(&self) -> Result<(), RenderError> {
        let groups = self.modes + 2;
        let wants = [
            ("u", self.u.len(), self.patches * groups * self.conditions * self.nu * 2),
            ("v", self.v.len(), self.nv * self.modes * 4),
            ("stencil samples", self.stencil_samples.len(), 4 * self.nv),
            ("stencil weights", self.stencil_weights.len(), 8 * self.nv),
        ];
        for (name, found, expected) in wants {
            if found != expected || expected == 0 {
                return Err(RenderError::Tables(format!("the {name} table has {found} numbers, not {expected}")));
            }
        }
        if !(self.vanishing >= 0.0 && self.vanishing < 1.0) {
            return Err(RenderError::Tables(format!("the vanishing fraction {} is not in [0, 1)", self.vanishing)));
        }
        if !matches!(self.conditions, 4 | 6) || self.patches == 0 || self.nu < 2 || self.nv == 0 {
            return Err(RenderError::Tables(format!(
                "{} conditions per patch over {} patches of {} × {}",
                self.conditions, self.patches, self.nu, self.nv
            )));
        }
        Ok(())
    }
}

/// What `surface.wgsl`'s `Grid` uniform holds.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GridUniform {
    patches: u32,
    nu: u32,
    nv: u32,
    modes: u32,
    conditions: u32,
    curves: u32,
    vanishing: f32,
    entries: u32,
}

/// Texels per row of the fit's texture, which holds the fit table's entries
/// one after another (entry k of the table at `(k mod W, k div W)`), so
/// that a row is 1 KiB, a whole number of the copy's row alignment.
pub const FIT_WIDTH: u32 = 64;
const _: () = assert!((FIT_WIDTH * 16).is_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT));

/// A grid's tables on the GPU, and the fit texture a state writes: bind
/// group 0 of `surface.wgsl`.
pub struct SurfaceTextures {
    /// The u table, the v table, the stencils and the fit.
    textures: [wgpu::Texture; 4],
    uniform: wgpu::Buffer,
    /// Floats in a fit table, and the fit texture's rows.
    fit_floats: usize,
    fit_rows: u32,
    /// Where a state's fit table goes up, for [`SurfaceTextures::copy_fit`].
    fit_upload: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl SurfaceTextures {
    /// Uploads `grid`'s tables, bound by a [`tables_layout`].
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        grid: &SurfaceGrid<'_>,
        layout: &wgpu::BindGroupLayout,
    ) -> Result<Self, RenderError> {
        grid.validate()?;
        let (nu, nv, modes, groups) = (grid.nu, grid.nv, grid.modes, grid.modes + 2);
        let u: Vec<[f32; 4]> = grid.u.chunks_exact(2).map(|d| [d[0], d[1], 0.0, 0.0]).collect();
        let v: Vec<[f32; 4]> = (0..modes)
            .flat_map(|n| (0..nv).map(move |j| (j * modes + n) * 4))
            .map(|at| std::array::from_fn(|k| grid.v[at + k]))
            .collect();
        let stencils: Vec<[f32; 4]> = [0, 1, 2]
            .into_iter()
            .flat_map(|row| {
                (0..nv).map(move |j| match row {
                    0 => std::array::from_fn(|k| grid.stencil_samples[4 * j + k] as f32),
                    _ => std::array::from_fn(|k| grid.stencil_weights[8 * j + 4 * (row - 1) + k]),
                })
            })
            .collect();
        let u = float_texture(device, queue, "pde-face u table", (nu, grid.patches * groups * grid.conditions), &u)?;
        let v = float_texture(device, queue, "pde-face v table", (nv, modes), &v)?;
        let stencils = float_texture(device, queue, "pde-face stencils", (nv, 3), &stencils)?;
        let fit_entries = grid.fit_entries() * grid.sources();
        let fit_rows = fit_entries.div_ceil(FIT_WIDTH as usize);
        let fit = float_texture(device, queue, "pde-face fit", (FIT_WIDTH as usize, fit_rows), &[])?;
        let fit_upload = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face fit upload"),
            size: fit_rows as u64 * FIT_WIDTH as u64 * 16,
            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let uniform = GridUniform {
            patches: grid.patches as u32,
            nu: nu as u32,
            nv: nv as u32,
            modes: modes as u32,
            conditions: grid.conditions as u32,
            curves: grid.curves() as u32,
            vanishing: grid.vanishing,
            entries: grid.fit_entries() as u32,
        };
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face grid"),
            size: std::mem::size_of::<GridUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&buffer, 0, bytemuck::bytes_of(&uniform));
        let textures = [u, v, stencils, fit];
        let views = textures.each_ref().map(|t| t.create_view(&Default::default()));
        let mut entries = vec![wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }];
        for (k, view) in views.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: k as u32 + 1,
                resource: wgpu::BindingResource::TextureView(view),
            });
        }
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pde-face surface tables"),
            layout,
            entries: &entries,
        });
        let fit_floats = 4 * fit_entries;
        Ok(Self { textures, uniform: buffer, fit_floats, fit_rows: fit_rows as u32, fit_upload, bind_group })
    }

    /// Writes a state's fit table (`pde::GridPlan::write_fit`'s layout:
    /// per source its entries, each x, y, z and a zero) into the upload
    /// buffer; [`SurfaceTextures::copy_fit`] then moves it into the fit's
    /// texture.
    pub fn set_fit(&mut self, queue: &wgpu::Queue, fit: &[f32]) -> Result<(), RenderError> {
        if fit.len() != self.fit_floats {
            let expected = self.fit_floats;
            return Err(RenderError::Tables(format!("the fit table has {} numbers, not {expected}", fit.len())));
        }
        // One pass with no early exit (it vectorises); the place only on an error.
        if !fit.iter().fold(true, |finite, x| finite & x.is_finite()) {
            let at = fit.iter().position(|x| !x.is_finite()).expect("a number is not finite");
            return Err(RenderError::Tables(format!("the fit table's number {at} is not finite")));
        }
        queue.write_buffer(&self.fit_upload, 0, bytemuck::cast_slice(fit));
        Ok(())
    }

    /// Encodes the copy of the last [`SurfaceTextures::set_fit`] into the
    /// fit's texture, before a pass that reads it.
    pub fn copy_fit(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_buffer_to_texture(
            wgpu::TexelCopyBufferInfo {
                buffer: &self.fit_upload,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(16 * FIT_WIDTH),
                    rows_per_image: Some(self.fit_rows),
                },
            },
            self.textures[3].as_image_copy(),
            wgpu::Extent3d { width: FIT_WIDTH, height: self.fit_rows, depth_or_array_layers: 1 },
        );
    }

    pub fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }
}

/// Freed when the Rust owner goes, as every buffer and texture of the
/// renderer is (WebGPU would keep them until the JS collector found them).
impl Drop for SurfaceTextures {
    fn drop(&mut self) {
        self.textures.iter().for_each(wgpu::Texture::destroy);
        self.uniform.destroy();
        self.fit_upload.destroy();
    }
}

/// The layout of the tables' bind group (`surface.wgsl`'s group 1), for
/// shaders of the stages `visibility`.
pub fn tables_layout(device: &wgpu::Device, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayout {
    let texture_entry = |binding| float_texture_entry(binding, visibility);
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("pde-face surface tables"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: NonZeroU64::new(std::mem::size_of::<GridUniform>() as u64),
                },
                count: None,
            },
            texture_entry(1),
            texture_entry(2),
            texture_entry(3),
            texture_entry(4),
        ],
    })
}

/// The layout of the evaluated surface's bind group (`face_surface.wgsl`'s
/// group 1): its positions and normals, read by the vertex stage.
pub fn evaluated_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let entry = |binding| float_texture_entry(binding, wgpu::ShaderStages::VERTEX);
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("pde-face evaluated surface"),
        entries: &[entry(0), entry(1)],
    })
}

/// A 2D float texture read by `textureLoad` (not filterable) at `binding`.
fn float_texture_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// The format of the evaluated surface's targets.
pub const EVALUATED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// Whether `adapter` can evaluate a surface for drawing: render into
/// [`EVALUATED_FORMAT`] (WebGPU always can; WebGL2 with
/// EXT_color_buffer_float).
pub fn evaluates_on(adapter: &wgpu::Adapter) -> bool {
    let features = adapter.get_texture_format_features(EVALUATED_FORMAT);
    features.allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
}

/// The surface evaluated at every vertex of the welded grid: positions and
/// normals, two [`EVALUATED_FORMAT`] targets of `nv × rows` texels (vertex k
/// at column `k mod nv`, row `k div nv`), written by `surface_evaluate.wgsl`
/// once per state and read by the face's vertex shader.
pub struct EvaluatedSurface {
    textures: [wgpu::Texture; 2],
    pub(super) views: [wgpu::TextureView; 2],
    pub(super) bind_group: wgpu::BindGroup,
}

impl EvaluatedSurface {
    /// Targets for `grid`'s welded vertices, bound by an [`evaluated_layout`].
    pub fn new(
        device: &wgpu::Device,
        grid: &SurfaceGrid<'_>,
        layout: &wgpu::BindGroupLayout,
    ) -> Result<Self, RenderError> {
        let (width, height) = (grid.nv as u32, grid.rows() as u32);
        let max = device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(RenderError::TextureSize { width, height, max });
        }
        let textures = ["pde-face evaluated positions", "pde-face evaluated normals"].map(|label| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: EVALUATED_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
        });
        let views = textures.each_ref().map(|t| t.create_view(&Default::default()));
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pde-face evaluated surface"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&views[0]) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&views[1]) },
            ],
        });
        Ok(Self { textures, views, bind_group })
    }
}

impl Drop for EvaluatedSurface {
    fn drop(&mut self) {
        self.textures.iter().for_each(wgpu::Texture::destroy);
    }
}

/// `surface.wgsl`, for a module that reads the surface (its own entry
/// points appended).
pub const SURFACE_WGSL: &str = super::wgsl::wgsl!("surface.wgsl");

/// `surface_evaluate.wgsl`: the pass that fills an [`EvaluatedSurface`].
pub(super) const EVALUATE_WGSL: &str = super::wgsl::wgsl!("surface_evaluate.wgsl");

/// An `Rgba32Float` texture of `size` texels (`texels` row by row, or none
/// to fill later), for `textureLoad`.
fn float_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    (width, height): (usize, usize),
    texels: &[[f32; 4]],
) -> Result<wgpu::Texture, RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    let (width, height) = (width as u32, height as u32);
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError::TextureSize { width, height, max });
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    if !texels.is_empty() {
        write_texels(queue, &texture, (width, height), texels);
    }
    Ok(texture)
}

fn write_texels(queue: &wgpu::Queue, texture: &wgpu::Texture, (width, height): (u32, u32), texels: &[[f32; 4]]) {
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(texels),
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(16 * width), rows_per_image: Some(height) },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
}

/// What [`evaluate`] reads back.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evaluated {
    /// `[X, X_u, X_v]` at every grid point, patch by patch, each patch row
    /// by row (`surface_at`).
    GridPoints,
    /// `[position, normal, 0]` at every vertex of the welded grid
    /// (`welded_vertex`: what the face is drawn with).
    Vertices,
}

/// Natively: the surface of `grid` with the fit table `fit`, evaluated in a
/// compute pass by the shader's own functions and read back. The check
/// that the shader's sum, and its vertices, are the mesher's; `device`
/// needs compute and a storage buffer.
#[cfg(not(target_arch = "wasm32"))]
pub fn evaluate(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    grid: &SurfaceGrid<'_>,
    fit: &[f32],
    what: Evaluated,
) -> Result<Vec<[[f32; 3]; 3]>, RenderError> {
    let tables = tables_layout(device, wgpu::ShaderStages::COMPUTE);
    let mut textures = SurfaceTextures::new(device, queue, grid, &tables)?;
    textures.set_fit(queue, fit)?;
    let (entry, count) = match what {
        Evaluated::GridPoints => ("cs_evaluate", grid.patches * grid.nu * grid.nv),
        Evaluated::Vertices => ("cs_welded", grid.rows() * grid.nv),
    };
    let source = format!("{SURFACE_WGSL}\n{}", super::wgsl::wgsl!("surface_compute.wgsl"));
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("pde-face surface evaluation"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let out_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("pde-face evaluated"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: false },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("pde-face surface evaluation"),
        bind_group_layouts: &[Some(&out_layout), Some(&tables)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("pde-face surface evaluation"),
        layout: Some(&pipeline_layout),
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    });
    let size = (count * 3 * 16) as u64;
    let buffer = |usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pde-face evaluated"),
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    let storage = buffer(wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
    let staging = buffer(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
    let out = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("pde-face evaluated"),
        layout: &out_layout,
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: storage.as_entire_binding() }],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    textures.copy_fit(&mut encoder);
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &out, &[]);
        pass.set_bind_group(1, textures.bind_group(), &[]);
        pass.dispatch_workgroups(count.div_ceil(64) as u32, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&storage, 0, &staging, 0, size);
    queue.submit([encoder.finish()]);
    let (sender, receiver) = std::sync::mpsc::channel();
    staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = sender.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let mapped = staging.slice(..).get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
    let floats: &[f32] = bytemuck::cast_slice(&mapped);
    Ok(floats.chunks_exact(12).map(|p| std::array::from_fn(|k| [p[4 * k], p[4 * k + 1], p[4 * k + 2]])).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shader_packs_the_fit_as_the_renderer_does() {
        assert!(SURFACE_WGSL.contains(&format!("const FIT_WIDTH: u32 = {FIT_WIDTH}u;")));
    }
}
