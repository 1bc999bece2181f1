// The surface of `pde::grid`'s sum (see src/pde/grid.rs), evaluated from
// its tables and a state's fit, every table a texture read by textureLoad
// alone (no storage buffers, so WebGL2 runs it as WebGPU does; the
// evaluation pass reads them in its fragment stage). At grid point (patch p, row i, column j), over patch p's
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
    // At sixth order, where |X_u| on a join row is at most this fraction of
    // the row's longest, the normal is the next row's (pde::VANISHING_TANGENT).
    vanishing: f32,
    // Entries per source in the fit: 2N + 1 coefficients, then the residuals.
    entries: u32,
}

@group(1) @binding(0) var<uniform> grid: Grid;
// x: row i, y: (p G + g) L + l with G = N + 2 groups; (U, U_u): each patch's own.
@group(1) @binding(1) var u_table: texture_2d<f32>;
// x: column j, y: n − 1; (cos n v, sin n v, −n sin n v, n cos n v).
@group(1) @binding(2) var v_table: texture_2d<f32>;
// x: column j, y: 0 the four samples it reads (as floats), 1 their weights, 2 their v-slopes.
@group(1) @binding(3) var stencils: texture_2d<f32>;
// The fit table's entries one after another, FIT_WIDTH to a row: entry x of
// source s is entry k = s entries + x, at (k mod FIT_WIDTH, k div FIT_WIDTH);
// x: 0 the mean, n a_n, N + n b_n, 2N + 1 + m the residual of sample m.
@group(1) @binding(4) var fit: texture_2d<f32>;
const FIT_WIDTH: u32 = 64u;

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
    let k = source * grid.entries + x;
    return textureLoad(fit, vec2<u32>(k % FIT_WIDTH, k / FIT_WIDTH), 0).xyz;
}

struct Stencil {
    samples: vec4<f32>,
    weights: vec4<f32>,
    slopes: vec4<f32>,
}

fn stencil_at(j: u32) -> Stencil {
    return Stencil(
        textureLoad(stencils, vec2<u32>(j, 0u), 0),
        textureLoad(stencils, vec2<u32>(j, 1u), 0),
        textureLoad(stencils, vec2<u32>(j, 2u), 0),
    );
}

// Group g's part of source s at column j, and its v-derivative: the mean
// (g = 0), a_g cos g v + b_g sin g v (g = 1..N), or the residual d(v_j).
struct Term {
    h: vec3<f32>,
    hv: vec3<f32>,
}

fn term(s: u32, g: u32, j: u32, stencil: Stencil) -> Term {
    let n_modes = grid.modes;
    var out = Term(vec3<f32>(0.0), vec3<f32>(0.0));
    if g == 0u {
        out.h = fit_entry(0u, s);
    } else if g <= n_modes {
        let t = textureLoad(v_table, vec2<u32>(j, g - 1u), 0);
        let a = fit_entry(g, s);
        let b = fit_entry(n_modes + g, s);
        out.h = a * t.x + b * t.y;
        out.hv = a * t.z + b * t.w;
    } else {
        for (var k = 0u; k < 4u; k++) {
            let r = fit_entry(2u * n_modes + 1u + u32(stencil.samples[k]), s);
            out.h += r * stencil.weights[k];
            out.hv += r * stencil.slopes[k];
        }
    }
    return out;
}

// Source s (a curve or a tangent) at column j: the series and residual
// with no u-function, Σ_g h_g.
fn source_at(s: u32, j: u32) -> vec3<f32> {
    let stencil = stencil_at(j);
    var sum = vec3<f32>(0.0);
    for (var g = 0u; g < grid.modes + 2u; g++) {
        sum += term(s, g, j, stencil).h;
    }
    return sum;
}

fn surface_at(p: u32, i: u32, j: u32) -> SurfacePoint {
    var out = SurfacePoint(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    let stencil = stencil_at(j);
    for (var l = 0u; l < grid.conditions; l++) {
        let s = condition_source(p, l);
        for (var g = 0u; g < grid.modes + 2u; g++) {
            let b = textureLoad(u_table, vec2<u32>(i, (p * (grid.modes + 2u) + g) * grid.conditions + l), 0).xy;
            let t = term(s, g, j, stencil);
            out.position += t.h * b.x;
            out.du += t.h * b.y;
            out.dv += t.hv * b.x;
        }
    }
    return out;
}

// Vertex k of the welded grid (rows climbing through the patches, nv
// columns; the last row of a patch is the next one's first) is grid point
// (p, i, j), and its normal follows the mesher's rules
// (pde::Mesher::write_patch):
// - X_v × X_u, normalised;
// - at sixth order, on a join row where |X_u| is at most `grid.vanishing`
//   of the row's longest, the normal of the next row inside the patch;
// - on a row two patches share, the normalised sum of both patches'
//   normals, and the upper patch's position.

fn unit(c: vec3<f32>) -> vec3<f32> {
    let length2 = dot(c, c);
    if length2 > 0.0 {
        return c * inverseSqrt(length2);
    }
    return vec3<f32>(0.0);
}

// On a join row X_u is the tangent there (its u-function's derivative is 1
// and every other's 0): the row's longest |X_u|² is the tangent's longest.
fn longest_tangent2(s: u32) -> f32 {
    var longest = 0.0;
    for (var j = 0u; j < grid.nv; j++) {
        let t = source_at(s, j);
        longest = max(longest, dot(t, t));
    }
    return longest;
}

// An upper bound of |T(v)| over every v for source s, from its fit alone:
// |a_0| + Σ_n (|a_n| + |b_n|) + 1.25 max_m |r_m| (a uniform Catmull–Rom
// stencil's weights sum, in absolute value, to 1 + s − s², at most 1.25),
// with a margin for f32 rounding: so that a join row's X_u needs the row's
// longest tangent (`longest_tangent2`, a loop over the row) only where it
// is short against this bound.
fn tangent_bound(s: u32) -> f32 {
    var bound = length(fit_entry(0u, s));
    for (var n = 1u; n <= 2u * grid.modes; n++) {
        bound += length(fit_entry(n, s));
    }
    var residual = 0.0;
    let samples = grid.entries - 2u * grid.modes - 1u;
    for (var m = 0u; m < samples; m++) {
        residual = max(residual, length(fit_entry(2u * grid.modes + 1u + m, s)));
    }
    return (bound + 1.25 * residual) * 1.001;
}

// Patch p's unit normal at its grid point (i, j), `point` being surface_at(p, i, j).
fn patch_normal(p: u32, i: u32, j: u32, point: SurfacePoint) -> vec3<f32> {
    let last = grid.nu - 1u;
    if grid.conditions > 4u && grid.nu > 2u && (i == 0u || i == last) {
        let tangent = grid.curves + p + select(0u, 1u, i == last);
        let du2 = dot(point.du, point.du);
        let fraction2 = grid.vanishing * grid.vanishing;
        let bound = tangent_bound(tangent);
        if du2 <= bound * bound * fraction2 && du2 <= longest_tangent2(tangent) * fraction2 {
            let inner = surface_at(p, select(1u, last - 1u, i == last), j);
            return unit(cross(inner.dv, inner.du));
        }
    }
    return unit(cross(point.dv, point.du));
}

struct Vertex {
    position: vec3<f32>,
    normal: vec3<f32>,
}

// Vertex k of the welded grid.
fn welded_vertex(k: u32) -> Vertex {
    let row = k / grid.nv;
    let j = k % grid.nv;
    let steps = grid.nu - 1u;
    // Row r > 0 is row i ≥ 1 of patch p: the shared rows belong to the lower patch here.
    var p = 0u;
    var i = 0u;
    if row > 0u {
        p = (row - 1u) / steps;
        i = row - p * steps;
    }
    let point = surface_at(p, i, j);
    var normal = patch_normal(p, i, j, point);
    var position = point.position;
    if i == steps && p + 1u < grid.patches {
        let above = surface_at(p + 1u, 0u, j);
        normal = unit(normal + patch_normal(p + 1u, 0u, j, above));
        position = above.position;
    }
    return Vertex(position, normal);
}
