// What lies behind the surface's openings (anatomy.rs): a fragment inside
// an opening's lens is shaded from the ray from the eye through it, cast
// onto an eyeball (a sphere), the rows of teeth (elliptic cylinders), the
// tongue (an ellipsoid) or the dark throat beyond. Lengths in cm.

struct Opening {
    // xyz: U of the lower, middle and upper rows; w: how far shut.
    u: vec4<f32>,
    // xy: V of corners a and b; zw: the lens's exponents (upper, lower margin).
    v: vec4<f32>,
};

struct Eyeball {
    opening: Opening,
    // xyz: centre; w: radius.
    ball: vec4<f32>,
    // xyz: the gaze (unit); w: the iris's radius.
    gaze: vec4<f32>,
    // rgb: the iris's colour (linear); w: the pupil's radius per the iris's.
    iris: vec4<f32>,
    // x: how far the lower lid rises over it (0..0.9).
    raise: vec4<f32>,
};

struct Arch {
    // xyz: the incisal edge's midline point; w: the crowns' height.
    edge: vec4<f32>,
    // x: half-width; y: depth; z: 1 for crowns up from the edge, -1 down.
    shape: vec4<f32>,
};

struct Anatomy {
    // x: 1 to draw it; y: the tongue out (0..1); z: U of the lowest row it
    // shows over; w: the light into the mouth (0..1).
    flags: vec4<f32>,
    eyes: array<Eyeball, 2>,
    mouth: Opening,
    upper: Arch,
    lower: Arch,
    // The jaw's rest frame to the face's, and back.
    jaw: mat4x4<f32>,
    jaw_inverse: mat4x4<f32>,
    creases: Creases,
};

@group(0) @binding(3) var<uniform> anatomy: Anatomy;

const PI: f32 = 3.14159265;
// The arch's half-angle that carries teeth (anatomy.rs: 75°).
const MAX_ARCH: f32 = 1.309;
// The light that reaches into the mouth falls off over this depth past the lips.
const MOUTH_DEPTH: f32 = 1.0;
// The lips' thickness in front of the teeth, which light passes freely.
const MOUTH_LIPS: f32 = 0.5;

// Where (U, V) lies in an opening's band and how much of the pixel its lens
// covers: x the coverage (its edge softened over about a pixel, from the
// screen derivatives `step` of (U, V)); y s; z t; w t across the lens
// (0 its lower margin, 1 its upper).
fn opening_cover(o: Opening, big: vec2<f32>, step: vec2<f32>, raise: f32) -> vec4<f32> {
    let s = (big.y - o.v.x) / (o.v.y - o.v.x);
    let below = big.x < o.u.y;
    let span = select(o.u.z - o.u.y, o.u.y - o.u.x, below);
    let t = select(0.5 + 0.5 * (big.x - o.u.y) / (o.u.z - o.u.y), 0.5 * (big.x - o.u.x) / (o.u.y - o.u.x), below);
    let ds = max(step.y / abs(o.v.y - o.v.x), 1e-7);
    let dt = max(0.5 * step.x / span, 1e-7);
    let open = 1.0 - smoothstep(0.85, 1.0, o.u.w);
    // sin(π) is a little below 0 in f32, whose power is NaN.
    let sine = max(sin(PI * clamp(s, 0.0, 1.0)), 0.0);
    let lower = 0.5 - 0.5 * open * (1.0 - raise) * pow(sine, o.v.w);
    let upper = 0.5 + 0.5 * open * pow(sine, o.v.z);
    let inside = min(min(t - lower, upper - t) / dt, min(s, 1.0 - s) / ds);
    return vec4<f32>(clamp(inside + 0.5, 0.0, 1.0), s, t, (t - lower) / max(upper - lower, 1e-6));
}

struct Hit {
    t: f32,
    albedo: vec3<f32>,
    normal: vec3<f32>,
    // How wet it is: the strength of a sharp highlight.
    wet: f32,
};

fn no_hit() -> Hit {
    return Hit(1e9, vec3<f32>(0.0), vec3<f32>(0.0, 0.0, 1.0), 0.0);
}

// Light on a surface behind an opening: the key and fill wrapped a little,
// and the hemisphere's ambient.
fn lit(n: vec3<f32>) -> vec3<f32> {
    let key_l = normalize(u.key.xyz);
    let fill_l = normalize(u.fill.xyz);
    let diffuse = wrapped(n, key_l, 0.3) * u.key.w + wrapped(n, fill_l, 0.3) * u.fill.w;
    let ambient = mix(vec3<f32>(0.55, 0.42, 0.36), vec3<f32>(0.92, 0.95, 1.0), 0.5 + 0.5 * dot(n, u.sky.xyz)) * u.shading.x;
    return diffuse + ambient;
}

// A sharp highlight of the key and fill lights, for a wet surface seen along `view`.
fn glint(n: vec3<f32>, view: vec3<f32>, power: f32) -> f32 {
    let key_h = normalize(normalize(u.key.xyz) + view);
    let fill_h = normalize(normalize(u.fill.xyz) + view);
    return pow(max(dot(n, key_h), 0.0), power) * u.key.w + 0.4 * pow(max(dot(n, fill_h), 0.0), power) * u.fill.w;
}

// An eyeball seen through its opening, `c` the fragment's opening_cover.
fn shade_eye(e: Eyeball, origin: vec3<f32>, ray: vec3<f32>, c: vec4<f32>) -> vec3<f32> {
    let oc = origin - e.ball.xyz;
    let b = dot(oc, ray);
    let disc = b * b - (dot(oc, oc) - e.ball.w * e.ball.w);
    // Past the ball's edge, at a corner: the socket's shadow, pink towards
    // the nose (the caruncle).
    let socket = mix(vec3<f32>(0.1, 0.07, 0.06), vec3<f32>(0.22, 0.07, 0.07), smoothstep(0.6, 1.0, c.y)) * lit(-ray);
    if (disc <= 0.0) {
        return socket;
    }
    let hit = origin + ray * (-b - sqrt(disc));
    let n = (hit - e.ball.xyz) / e.ball.w;
    let g = e.gaze.xyz;
    let along = dot(n, g);
    // Across the iris from its centre: 0 there, 1 at the limbus.
    let rho = length(n - g * along) * e.ball.w / e.gaze.w;
    let corner = 1.0 - sin(PI * clamp(c.y, 0.0, 1.0));
    // Pinker towards the nose (s = 1), where the caruncle is.
    let inner = corner * smoothstep(0.5, 0.9, c.y);
    var albedo = mix(vec3<f32>(0.5, 0.46, 0.42), vec3<f32>(0.5, 0.25, 0.22), 0.6 * inner);
    var wet_n = n;
    var wet_power = 90.0;
    if (along > 0.0 && rho < 1.1) {
        // Fibres round the pupil, a lighter collarette, a dark limbal ring.
        let side = normalize(cross(g, select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(g.y) > 0.9)));
        let phi = atan2(dot(n, cross(g, side)), dot(n, side));
        let fibres = 0.78 + 0.22 * sin(phi * 31.0 + 4.0 * sin(phi * 7.0 + rho * 6.0));
        let collarette = 1.0 + 0.3 * exp(-pow((rho - 0.42) / 0.09, 2.0));
        let limbus = mix(1.0, 0.3, smoothstep(0.78, 1.0, rho));
        var iris = e.iris.rgb * fibres * collarette * limbus;
        iris = mix(iris, vec3<f32>(0.006, 0.005, 0.006), smoothstep(e.iris.w + 0.04, e.iris.w - 0.04, rho));
        albedo = mix(iris, albedo, smoothstep(0.97, 1.07, rho));
        // The cornea, a sphere of 0.65 of the ball's radius through the
        // limbus, bulges over the iris: its highlight is its own.
        let rc = 0.65 * e.ball.w;
        let ahead = sqrt(e.ball.w * e.ball.w - e.gaze.w * e.gaze.w) - sqrt(max(rc * rc - e.gaze.w * e.gaze.w, 0.0));
        let oc2 = origin - (e.ball.xyz + g * ahead);
        let b2 = dot(oc2, ray);
        let disc2 = b2 * b2 - (dot(oc2, oc2) - rc * rc);
        if (rho < 1.0 && disc2 > 0.0) {
            wet_n = normalize(oc2 + ray * (-b2 - sqrt(disc2)));
            wet_power = 400.0;
        }
    }
    // The lids' shadow: deep under the upper lid, light over the lower;
    // and the ball turning away towards the corners.
    let shade = (1.0 - 0.65 * smoothstep(0.45, 1.0, c.w)) * (0.6 + 0.4 * smoothstep(0.0, 0.3, c.w))
        * (1.0 - 0.55 * corner * corner)
        // The upper lid's lashes and margin, and the lower lid's margin.
        * (1.0 - 0.75 * smoothstep(0.86, 0.98, c.w)) * (0.65 + 0.35 * smoothstep(0.0, 0.08, c.w));
    let wet = glint(wet_n, -ray, wet_power) * select(0.6, 2.0, wet_power > 100.0);
    // Towards the ball's silhouette it turns into the socket's shadow.
    let rim = smoothstep(0.0, 0.08 * e.ball.w * e.ball.w, disc);
    return mix(socket, (albedo * lit(n) * 0.85 + vec3<f32>(wet)) * shade, rim);
}

// Where along the arch's front a point at angle phi lies (arc length from
// the midline), by Simpson's rule over ds = sqrt((a cos φ)² + (b sin φ)²).
fn arch_length(a: f32, b: f32, phi: f32) -> f32 {
    let ds = fn_ds(a, b, 0.0) + 4.0 * fn_ds(a, b, 0.5 * phi) + fn_ds(a, b, phi);
    return abs(phi) * ds / 6.0;
}

fn fn_ds(a: f32, b: f32, phi: f32) -> f32 {
    return length(vec2<f32>(a * cos(phi), b * sin(phi)));
}

// A row of teeth hit by the ray (o, d) in the row's own frame: the first of
// the arch's two crossings that meets a crown or the gums. The teeth from
// the midline: their widths for an arch 2.6 cm across the half.
fn arch_hit(arch: Arch, o: vec3<f32>, d: vec3<f32>) -> Hit {
    let a = arch.shape.x;
    let b = arch.shape.y;
    let zc = arch.edge.z - b;
    let q = vec2<f32>(o.x / a, (o.z - zc) / b);
    let e = vec2<f32>(d.x / a, d.z / b);
    let qa = dot(e, e);
    let qb = 2.0 * dot(q, e);
    let disc = qb * qb - 4.0 * qa * (dot(q, q) - 1.0);
    if (disc <= 0.0 || qa < 1e-9) {
        return no_hit();
    }
    var widths = array<f32, 7>(0.85, 0.66, 0.77, 0.7, 0.66, 1.0, 0.9);
    if (arch.shape.z < 0.0) {
        widths = array<f32, 7>(0.53, 0.59, 0.69, 0.71, 0.71, 1.1, 1.0);
    }
    let scale = a / 2.6;
    for (var k = 0; k < 2; k++) {
        let t = (-qb + select(-1.0, 1.0, k == 1) * sqrt(disc)) / (2.0 * qa);
        if (t <= 0.0) {
            continue;
        }
        let p = o + d * t;
        let x = p.x / a;
        let z = (p.z - zc) / b;
        let phi = atan2(x, z);
        if (abs(phi) > MAX_ARCH) {
            continue;
        }
        // Which tooth, and where across it (f from 0 to 1).
        let along = arch_length(a, b, phi) / scale;
        var start = 0.0;
        var tooth = 6;
        var width = widths[6];
        for (var i = 0; i < 7; i++) {
            if (along < start + widths[i]) {
                tooth = i;
                width = widths[i];
                break;
            }
            start = start + widths[i];
        }
        let f = clamp((along - start) / width, 0.0, 1.0);
        let across = 2.0 * f - 1.0;
        // Into the crown from the edge; the edge rounded at each tooth's
        // corners, a canine's pointed, the back teeth's higher.
        let into = (p.y - arch.edge.y) * arch.shape.z;
        var rise = 0.07 * scale * (1.0 - sqrt(max(1.0 - across * across, 0.0)));
        if (tooth == 2) {
            rise = 0.1 * scale * abs(across);
        } else if (tooth > 2) {
            rise = scale * (0.06 + 0.03 * f32(tooth - 3) + 0.04 * abs(across));
        }
        let crown = arch.edge.w * select(1.0, 0.8, tooth > 2) - 0.18 * scale * across * across;
        // The gums, a band above the crowns; past them the ray goes on.
        if (into < rise || into > crown + 0.35 * scale) {
            continue;
        }
        let outward = normalize(vec3<f32>(x / a, 0.0, z / b));
        let normal = select(outward, -outward, k == 1);
        if (into > crown) {
            return Hit(t, vec3<f32>(0.45, 0.1, 0.1), normal, 0.4);
        }
        // Enamel, greyer and clearer at the edge, warmer towards the gums.
        let up = clamp((into - rise) / max(crown - rise, 1e-3), 0.0, 1.0);
        let enamel = mix(vec3<f32>(0.56, 0.55, 0.53), vec3<f32>(0.8, 0.73, 0.58), smoothstep(0.0, 0.2, up))
            * (1.0 - 0.15 * up * up);
        let gap = smoothstep(0.0, 0.05, min(f, 1.0 - f) * width * scale);
        return Hit(t, enamel * mix(0.45, 1.0, gap) * select(1.0, 0.85, tooth > 2), normal, 1.0);
    }
    return no_hit();
}

// The tongue in the jaw's frame: an ellipsoid behind the lower teeth, its
// top at their edge; put out, forward past the lips and a little down.
fn tongue_hit(o: vec3<f32>, d: vec3<f32>) -> Hit {
    let lower = anatomy.lower;
    let out = anatomy.flags.y;
    let radii = vec3<f32>(0.8 * lower.shape.x * (1.0 - 0.35 * out), 0.65 * lower.edge.w * (1.0 - 0.3 * out), 0.55 * lower.shape.y);
    // Put out, it rises onto the lower teeth and lip and slides forward.
    let centre = vec3<f32>(
        0.0,
        lower.edge.y - 0.72 * lower.edge.w + 0.55 * out * lower.edge.w,
        lower.edge.z - 0.64 * lower.shape.y + 0.72 * out * lower.shape.y,
    );
    let q = (o - centre) / radii;
    let e = d / radii;
    let qa = dot(e, e);
    let qb = 2.0 * dot(q, e);
    let disc = qb * qb - 4.0 * qa * (dot(q, q) - 1.0);
    if (disc <= 0.0) {
        return no_hit();
    }
    let t = (-qb - sqrt(disc)) / (2.0 * qa);
    if (t <= 0.0) {
        return no_hit();
    }
    let p = o + d * t;
    let normal = normalize((p - centre) / (radii * radii));
    // A groove down its middle.
    let groove = 0.8 + 0.2 * smoothstep(0.0, 0.35, abs(p.x));
    return Hit(t, vec3<f32>(0.42, 0.09, 0.09) * groove, normal, 0.7);
}

// A hit in the jaw's frame, brought to the face's.
fn from_jaw(h: Hit) -> Hit {
    return Hit(h.t, h.albedo, normalize((anatomy.jaw * vec4<f32>(h.normal, 0.0)).xyz), h.wet);
}

// What the ray meets inside the mouth: the nearest of the upper teeth, the
// lower teeth and the tongue (the jaw's, in its frame), else the throat.
fn mouth_hit(origin: vec3<f32>, ray: vec3<f32>) -> Hit {
    var best = arch_hit(anatomy.upper, origin, ray);
    let o = (anatomy.jaw_inverse * vec4<f32>(origin, 1.0)).xyz;
    let d = (anatomy.jaw_inverse * vec4<f32>(ray, 0.0)).xyz;
    var low = arch_hit(anatomy.lower, o, d);
    if (low.t < best.t) {
        // In the upper teeth's shadow just below their edge.
        let below = anatomy.upper.edge.y - (origin + ray * low.t).y;
        low.albedo = low.albedo * (0.35 + 0.65 * smoothstep(0.0, 0.15, below));
        best = from_jaw(low);
    }
    let tongue = tongue_hit(o, d);
    if (tongue.t < best.t) {
        best = from_jaw(tongue);
    }
    return best;
}

// The mouth seen through its opening, `c` the fragment's opening_cover and
// `skin` the distance to the fragment.
fn shade_mouth(origin: vec3<f32>, ray: vec3<f32>, skin: f32, c: vec4<f32>) -> vec3<f32> {
    let throat = vec3<f32>(0.014, 0.004, 0.005);
    let h = mouth_hit(origin, ray);
    if (h.t > 1e8) {
        return throat;
    }
    // Less light the deeper past the lips (their thickness, MOUTH_LIPS,
    // lets it in), under the upper lip, and the narrower they part.
    let depth = max(h.t - skin - MOUTH_LIPS, 0.0);
    let fade = exp(-depth / MOUTH_DEPTH) * (1.0 - 0.35 * smoothstep(0.6, 1.0, c.w)) * anatomy.flags.w;
    let colour = h.albedo * lit(h.normal) * fade + vec3<f32>(0.5 * h.wet * glint(h.normal, -ray, 60.0) * fade);
    return max(colour, throat);
}

// The skin's colour `skin` at a fragment, or what an opening shows there.
// `big` is the fragment's (U, V), `step` its screen derivatives.
fn with_anatomy(skin: vec3<f32>, world: vec3<f32>, big: vec2<f32>, step: vec2<f32>) -> vec3<f32> {
    let origin = u.eye.xyz;
    let ray = normalize(world - origin);
    var colour = skin;
    for (var k = 0; k < 2; k++) {
        let e = anatomy.eyes[k];
        let c = opening_cover(e.opening, big, step, e.raise.x);
        if (c.x > 0.0) {
            colour = mix(colour, shade_eye(e, origin, ray, c), c.x);
        }
    }
    let distance = length(world - origin);
    let m = opening_cover(anatomy.mouth, big, step, 0.0);
    if (m.x > 0.0) {
        colour = mix(colour, shade_mouth(origin, ray, distance, m), m.x);
    }
    // A tongue put out shows over the lower lip and chin where it is in
    // front of them.
    let lip = anatomy.mouth;
    let s = (big.y - lip.v.x) / (lip.v.y - lip.v.x);
    if (anatomy.flags.y > 0.0 && m.x < 1.0 && big.x > anatomy.flags.z && big.x < lip.u.z && s > 0.0 && s < 1.0) {
        let o = (anatomy.jaw_inverse * vec4<f32>(origin, 1.0)).xyz;
        let d = (anatomy.jaw_inverse * vec4<f32>(ray, 0.0)).xyz;
        let tongue = tongue_hit(o, d);
        if (tongue.t < distance) {
            let t = from_jaw(tongue);
            colour = t.albedo * lit(t.normal) + vec3<f32>(0.5 * t.wet * glint(t.normal, -ray, 60.0));
        }
    }
    return colour;
}
