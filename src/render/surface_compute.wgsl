// The surface (surface.wgsl) written out for a readback, each vector a
// vec4 (w unused). Native only: the checks that the shader's sum, and its
// vertices, are the mesher's.

@group(0) @binding(0) var<storage, read_write> evaluated: array<vec4<f32>>;

// Every grid point, patch by patch: position, X_u, X_v.
@compute @workgroup_size(64)
fn cs_evaluate(@builtin(global_invocation_id) id: vec3<u32>) {
    let per_patch = grid.nu * grid.nv;
    if id.x >= grid.patches * per_patch {
        return;
    }
    let p = id.x / per_patch;
    let i = (id.x % per_patch) / grid.nv;
    let j = id.x % grid.nv;
    let point = surface_at(p, i, j);
    evaluated[3u * id.x] = vec4<f32>(point.position, 0.0);
    evaluated[3u * id.x + 1u] = vec4<f32>(point.du, 0.0);
    evaluated[3u * id.x + 2u] = vec4<f32>(point.dv, 0.0);
}

// Every vertex of the welded grid: position, normal, and a third unused vector.
@compute @workgroup_size(64)
fn cs_welded(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= (grid.patches * (grid.nu - 1u) + 1u) * grid.nv {
        return;
    }
    let vertex = welded_vertex(id.x);
    evaluated[3u * id.x] = vec4<f32>(vertex.position, 0.0);
    evaluated[3u * id.x + 1u] = vec4<f32>(vertex.normal, 0.0);
    evaluated[3u * id.x + 2u] = vec4<f32>(0.0);
}
