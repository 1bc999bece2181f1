// The face's vertices read from the surface evaluated for the state shown
// (surface_evaluate.wgsl) rather than from vertex buffers: appended to
// face.wgsl. Vertex k is texel (k mod nv, k div nv) of each target.

@group(1) @binding(0) var evaluated_positions: texture_2d<f32>;
@group(1) @binding(1) var evaluated_normals: texture_2d<f32>;

fn evaluated_texel(k: u32) -> vec2<u32> {
    let nv = textureDimensions(evaluated_positions).x;
    return vec2<u32>(k % nv, k / nv);
}

@vertex
fn vs_surface(@builtin(vertex_index) k: u32, @location(2) uv: vec2<f32>) -> VertexOut {
    let at = evaluated_texel(k);
    let position = textureLoad(evaluated_positions, at, 0).xyz;
    let normal = textureLoad(evaluated_normals, at, 0).xyz;
    return face_vertex(position, normal, uv);
}

// Lines that name the mesh's vertices (the wireframe, the patch outlines).
@vertex
fn vs_surface_line(@builtin(vertex_index) k: u32, @location(1) colour: vec4<f32>) -> LineOut {
    return line_vertex(textureLoad(evaluated_positions, evaluated_texel(k), 0).xyz, colour);
}
