// The surface of `pde::grid`'s sum (see src/pde/grid.rs), evaluated from
// its tables and a state's fit, every table a texture read by textureLoad
// alone, so that a vertex shader can read them on WebGL2 too (no storage
// buffers there). At grid point (patch p, row i, column j), over patch p's
// conditions l and the groups g of u-functions (0 mode 0, n = 1..N mode n,
// N + 1 the remainder):
//
//   X = Σ_l [ U_0l a_0l + Σ_n U_nl (a_nl cos n v_j + b_nl sin n v_j) + U_{N+1,l} d_l(v_j) ]
//
// (eqs. 2 and 6 in the cardinal form), with d_l the Catmull–Rom residual.

struct Grid {
    patches: u32,
    nu: u32,
    nv: u32,
    modes: u32,
    conditions: u32,
    curves: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(0) var<uniform> grid: Grid;
// x: row i, y: g L + l; (U, U_u).
@group(0) @binding(1) var u_table: texture_2d<f32>;
// x: column j, y: n − 1; (cos n v, sin n v, −n sin n v, n cos n v).
@group(0) @binding(2) var v_table: texture_2d<f32>;
// x: column j, y: 0 the four samples it reads (as floats), 1 their weights, 2 their v-slopes.
@group(0) @binding(3) var stencils: texture_2d<f32>;
// x: 0 the mean, n a_n, N + n b_n, 2N + 1 + m the residual of sample m; y: the source.
@group(0) @binding(4) var fit: texture_2d<f32>;

struct SurfacePoint {
    position: vec3<f32>,
    du: vec3<f32>,
    dv: vec3<f32>,
}

// The fit source of condition l of patch p: curve 3p + l, or a tangent after the curves.
fn condition_source(p: u32, l: u32) -> u32 {
    if l < 4u {
        return 3u * p + l;
    }
    return grid.curves + p + l - 4u;
}

fn fit_entry(x: u32, source: u32) -> vec3<f32> {
    return textureLoad(fit, vec2<u32>(x, source), 0).xyz;
}

fn surface_at(p: u32, i: u32, j: u32) -> SurfacePoint {
    var out = SurfacePoint(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    let n_modes = grid.modes;
    let samples = textureLoad(stencils, vec2<u32>(j, 0u), 0);
    let weights = textureLoad(stencils, vec2<u32>(j, 1u), 0);
    let slopes = textureLoad(stencils, vec2<u32>(j, 2u), 0);
    for (var l = 0u; l < grid.conditions; l++) {
        let s = condition_source(p, l);
        for (var g = 0u; g < n_modes + 2u; g++) {
            let b = textureLoad(u_table, vec2<u32>(i, g * grid.conditions + l), 0).xy;
            var h = vec3<f32>(0.0);
            var hv = vec3<f32>(0.0);
            if g == 0u {
                h = fit_entry(0u, s);
            } else if g <= n_modes {
                let t = textureLoad(v_table, vec2<u32>(j, g - 1u), 0);
                let a = fit_entry(g, s);
                let bn = fit_entry(n_modes + g, s);
                h = a * t.x + bn * t.y;
                hv = a * t.z + bn * t.w;
            } else {
                for (var k = 0u; k < 4u; k++) {
                    let r = fit_entry(2u * n_modes + 1u + u32(samples[k]), s);
                    h += r * weights[k];
                    hv += r * slopes[k];
                }
            }
            out.position += h * b.x;
            out.du += h * b.y;
            out.dv += hv * b.x;
        }
    }
    return out;
}
