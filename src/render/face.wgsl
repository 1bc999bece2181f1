// The face: a textured mesh with skin-like shading.
//
// Lighting (all in linear light; the albedo texture is sRGB and is decoded
// by the sampler, the target is an sRGB view and encodes on write):
// - a key and a fill light with wrapped diffuse, `(n·l + w) / (1 + w)`,
//   whose wrapped part (where light would creep under the surface) is
//   tinted warm, a cheap stand-in for skin's subsurface scattering;
// - a soft specular, Blinn–Phong with a low exponent, weighted by Schlick's
//   Fresnel for skin's F0 ≈ 0.028, so it shows as a sheen and at grazing
//   angles rather than as a plastic highlight;
// - hemisphere ambient, sky above and a warmer bounce below.

struct Uniforms {
    view_proj: mat4x4<f32>,
    // xyz: the camera's position; w: how far lines are drawn towards it (lines.rs).
    eye: vec4<f32>,
    // xyz: towards the key light; w: its intensity.
    key: vec4<f32>,
    // xyz: towards the fill light; w: its intensity.
    fill: vec4<f32>,
    // x: ambient, y: specular, z: wrap, w: 1 to show the texture, 0 for plain skin.
    shading: vec4<f32>,
    // rgb: the colour used without a texture (linear).
    base: vec4<f32>,
    // xyz: the world's up, in the model's frame (the head may be turned).
    sky: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var albedo_map: texture_2d<f32>;
@group(0) @binding(2) var albedo_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) uv: vec2<f32>) -> VertexOut {
    return face_vertex(position, normal, uv);
}

fn face_vertex(position: vec3<f32>, normal: vec3<f32>, uv: vec2<f32>) -> VertexOut {
    var out: VertexOut;
    out.clip = u.view_proj * vec4<f32>(position, 1.0);
    out.world = position;
    out.normal = normal;
    // The mesh's (U, V) (U chin 0 → forehead 1, V face's right 0 → left 1)
    // on an image baked upright: s = V across, t = 1 − U down.
    out.uv = vec2<f32>(uv.y, 1.0 - uv.x);
    return out;
}

fn wrapped(n: vec3<f32>, l: vec3<f32>, wrap: f32) -> vec3<f32> {
    let d = dot(n, l);
    let lit = max(d, 0.0);
    let soft = max((d + wrap) / (1.0 + wrap), 0.0);
    // The part that only the wrap lights, tinted towards blood red.
    return vec3<f32>(lit) + (soft - lit) * vec3<f32>(1.0, 0.45, 0.35);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let v = normalize(u.eye.xyz - in.world);
    var albedo = u.base.rgb;
    if (u.shading.w > 0.5) {
        albedo = textureSample(albedo_map, albedo_sampler, in.uv).rgb;
    }
    // The fragment's (U, V) and their screen derivatives, and the
    // position's, taken here, where control flow is uniform, for the
    // creases and the openings.
    let big = vec2<f32>(1.0 - in.uv.y, in.uv.x);
    let step = fwidth(big);
    let dpx = dpdx(in.world);
    let dpy = dpdy(in.world);
    let dbx = dpdx(big);
    let dby = dpdy(big);
    let creases = anatomy.creases;
    if (anatomy.flags.x > 0.5 && (any(creases.weights > vec4<f32>(0.0)) || any(creases.weights_2 > vec4<f32>(0.0)))) {
        let crease = creased(creases, big, step);
        albedo = albedo * crease.x;
        // The skin's tangents dP/dU and dP/dV from the screen derivatives,
        // and its height's gradient on the surface: the normal tilts by it.
        let det = dbx.x * dby.y - dbx.y * dby.x;
        if (abs(det) > 1e-14) {
            let tu = (dby.y * dpx - dbx.y * dpy) / det;
            let tv = (dbx.x * dpy - dby.x * dpx) / det;
            let gradient = crease.y * tu / max(dot(tu, tu), 1e-12) + crease.z * tv / max(dot(tv, tv), 1e-12);
            n = normalize(n - gradient);
        }
    }
    let wrap = u.shading.z;
    let key_l = normalize(u.key.xyz);
    let fill_l = normalize(u.fill.xyz);
    let diffuse = wrapped(n, key_l, wrap) * u.key.w + wrapped(n, fill_l, wrap) * u.fill.w;
    let sky = vec3<f32>(0.92, 0.95, 1.0);
    let ground = vec3<f32>(0.55, 0.42, 0.36);
    let ambient = mix(ground, sky, 0.5 + 0.5 * dot(n, u.sky.xyz)) * u.shading.x;

    let h = normalize(key_l + v);
    let n_dot_h = max(dot(n, h), 0.0);
    let fresnel = 0.028 + (1.0 - 0.028) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    let sheen = pow(n_dot_h, 24.0) * max(dot(n, key_l), 0.0) * u.key.w;
    let specular = vec3<f32>(u.shading.y * fresnel * (6.0 * sheen + 0.05));

    var color = albedo * (diffuse + ambient) + specular;
    // The openings (anatomy.wgsl).
    if (anatomy.flags.x > 0.5) {
        color = with_anatomy(color, in.world, big, step);
    }
    return vec4<f32>(color, 1.0);
}

// Lines over the face (see lines.rs): one colour per set, linear and
// premultiplied, each point drawn a little towards the eye so that a line
// on the surface stays in front of it.

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

@vertex
fn vs_line(@location(0) position: vec3<f32>, @location(1) colour: vec4<f32>) -> LineOut {
    return line_vertex(position, colour);
}

fn line_vertex(position: vec3<f32>, colour: vec4<f32>) -> LineOut {
    var out: LineOut;
    let lifted = mix(position, u.eye.xyz, u.eye.w);
    out.clip = u.view_proj * vec4<f32>(lifted, 1.0);
    out.colour = colour;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return in.colour;
}
