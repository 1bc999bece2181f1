//! Lines over the mesh: overlays such as a wireframe, patch outlines or
//! curves on the surface. Each set of lines is a line list (pairs of
//! indices) into the mesh's own vertices, which therefore follow every
//! [`Renderer::update_mesh`](super::Renderer::update_mesh), or into points
//! of its own; it has one colour.
//!
//! Lines are drawn after the mesh, depth-tested against it but not writing
//! depth, each point pulled towards the eye by [`LIFT`] of its distance so
//! that a line lying on the surface is not lost in it (the `vs_line` of
//! `face.wgsl`). They are blended over the face by their alpha.

use super::{srgb_to_linear, RenderError};

/// How far towards the eye a line's point is drawn, as a fraction of its
/// distance from the eye: enough to clear the surface's own triangles for
/// lines that lie on it, too little to show through a nose.
pub const LIFT: f32 = 0.003;

/// One set of lines: segments between pairs of points, in one colour (sRGB
/// with straight alpha).
#[derive(Clone, Copy, Debug)]
pub struct Lines<'a> {
    /// Points of its own, or none for the mesh's vertices as drawn.
    pub points: Option<&'a [[f32; 3]]>,
    /// Pairs of point indices, one pair per segment.
    pub segments: &'a [u32],
    pub colour: [f32; 4],
}

impl Lines<'_> {
    /// Checks the segments pair up, name points that exist (`mesh` of them
    /// when it has none of its own), and that every own point is finite.
    pub fn validate(&self, mesh: usize) -> Result<(), RenderError> {
        if !self.segments.len().is_multiple_of(2) {
            return Err(RenderError::Lines(format!("{} segment ends do not pair up", self.segments.len())));
        }
        let count = match self.points {
            None => mesh,
            Some(points) => {
                super::check_finite(points)?;
                points.len()
            }
        };
        if let Some((at, &value)) = self.segments.iter().enumerate().find(|(_, &i)| i as usize >= count) {
            return Err(RenderError::Lines(format!("segment end {at} is point {value}, past the {count} points")));
        }
        if !self.colour.iter().all(|c| c.is_finite()) {
            return Err(RenderError::Lines("the colour is not finite".into()));
        }
        Ok(())
    }

    /// The colour as the shader takes it: linear, premultiplied by alpha.
    pub(super) fn linear_colour(&self) -> [f32; 4] {
        let [r, g, b, a] = self.colour.map(|c| c.clamp(0.0, 1.0));
        [srgb_to_linear(r) * a, srgb_to_linear(g) * a, srgb_to_linear(b) * a, a]
    }
}

/// A set of lines on the GPU.
pub(super) struct GpuLines {
    /// Its own points, or none to draw from the mesh's positions.
    pub points: Option<(wgpu::Buffer, usize)>,
    pub segments: wgpu::Buffer,
    pub ends: usize,
    /// What `segments` holds, so that an unchanged set is not written again.
    pub written: Vec<u32>,
    /// Its colour, one instance's worth, in a buffer of its own.
    pub colour: wgpu::Buffer,
}

impl Drop for GpuLines {
    /// Frees the buffers at once: WebGPU otherwise keeps them until the JS
    /// garbage collector finds their handles.
    fn drop(&mut self) {
        if let Some((points, _)) = &self.points {
            points.destroy();
        }
        self.segments.destroy();
        self.colour.destroy();
    }
}

impl GpuLines {
    /// Whether `lines` fits these buffers as they are, so that writing them
    /// is enough.
    pub fn fits(&self, lines: &Lines<'_>) -> bool {
        self.points.as_ref().map(|p| p.1) == lines.points.map(<[_]>::len) && self.ends == lines.segments.len()
    }
}
