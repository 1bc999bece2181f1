// Every grid point of the surface (surface.wgsl), written out for a
// readback: position, X_u, X_v, each a vec4 (w unused). Native only: the
// check that the shader's sum is the mesher's.

@group(1) @binding(0) var<storage, read_write> evaluated: array<vec4<f32>>;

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
