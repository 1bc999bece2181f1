// The surface (surface.wgsl) evaluated once per state at every vertex of
// the welded grid, into two Rgba32Float targets of nv × rows texels
// (vertex k at column k mod nv, row k div nv): its position and its
// normal, with the mesher's rules (`welded_vertex`). The face's vertex
// shader then reads two texels per vertex (face_surface.wgsl), however
// many times a frame draws it, and frames that change no state evaluate
// nothing.

@vertex
fn vs_evaluate(@builtin(vertex_index) corner: u32) -> @builtin(position) vec4<f32> {
    // One triangle over the whole target.
    let x = f32((corner << 1u) & 2u);
    let y = f32(corner & 2u);
    return vec4<f32>(2.0 * x - 1.0, 1.0 - 2.0 * y, 0.0, 1.0);
}

struct Evaluated {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
}

@fragment
fn fs_evaluate(@builtin(position) at: vec4<f32>) -> Evaluated {
    let vertex = welded_vertex(u32(at.y) * grid.nv + u32(at.x));
    return Evaluated(vec4<f32>(vertex.position, 1.0), vec4<f32>(vertex.normal, 0.0));
}
