// The creases an expression shows (creases.rs): lines of shade in the
// surface's (U, V) domain, measured in centimetres on the face (`scale`),
// each family blended by its weight. A line is a valley: a Gaussian of
// shade, widened to a pixel where it is finer than one (keeping its ink),
// with a faint light on its ridge.

struct Creases {
    // The forehead, the brows, the nose, the nasolabial folds (right, left).
    weights: vec4<f32>,
    // The crow's feet (right, left).
    weights_2: vec4<f32>,
    // U low, U high, V a, V b.
    forehead: vec4<f32>,
    // U low, U high, the lines' V offset from the midline.
    brows: vec4<f32>,
    // U low, U high, V a, V b.
    nose: vec4<f32>,
    // The right fold's Bézier points A (xy) and B (zw) ...
    fold: vec4<f32>,
    // ... C (xy), and the right eye's outer corner (zw).
    fold_2: vec4<f32>,
    // Centimetres per U (x) and per V (y).
    scale: vec4<f32>,
};

// A line's shade at `d` cm from it: `sigma` its half-width, `px` a pixel;
// beside it, at twice its half-width, its ridges catch a little light.
fn crease_line(d: f32, sigma: f32, px: f32) -> f32 {
    let s = max(sigma, px);
    let ridge = abs(d) - 2.0 * s;
    return sigma / s * (exp(-(d * d) / (s * s)) - 0.3 * exp(-(ridge * ridge) / (s * s)));
}

// 0 outside [0, 1], rising and falling as sin² inside: a line's fade at its ends.
fn crease_fade(x: f32) -> f32 {
    let s = sin(PI * clamp(x, 0.0, 1.0));
    return s * s;
}

// Distance (cm) from p to the segment a-b, all in cm.
fn crease_segment(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let h = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-9), 0.0, 1.0);
    return length(p - a - ab * h);
}

// How deep the creases are at (U, V), relative (a line's ink; its ridges
// below 0), for lines widened to `px` cm.
fn crease_depth(c: Creases, big: vec2<f32>, px: f32) -> f32 {
    let cm = c.scale.xy;
    var dark = 0.0;
    // The forehead: three wavy lines across, between the brows and the hair.
    if (c.weights.x > 0.0) {
        let t = (big.x - c.forehead.x) / (c.forehead.y - c.forehead.x);
        let s = (big.y - c.forehead.z) / (c.forehead.w - c.forehead.z);
        if (t > 0.0 && t < 1.0 && s > 0.0 && s < 1.0) {
            for (var k = 0; k < 3; k++) {
                let line = 0.3 + 0.22 * f32(k) + 0.025 * sin(s * 9.0 + f32(k) * 2.1);
                let d = (t - line) * (c.forehead.y - c.forehead.x) * cm.x;
                dark += c.weights.x * 0.3 * crease_fade(s) * crease_line(d, 0.08, px);
            }
        }
    }
    // Between the brows: two upright lines beside the midline.
    if (c.weights.y > 0.0) {
        let t = (big.x - c.brows.x) / (c.brows.y - c.brows.x);
        if (t > 0.0 && t < 1.0) {
            let d = (abs(big.y - 0.5) - c.brows.z) * cm.y;
            dark += c.weights.y * 0.38 * crease_fade(t) * crease_line(d, 0.09, px);
        }
    }
    // The nose: short lines across its bridge.
    if (c.weights.z > 0.0) {
        let t = (big.x - c.nose.x) / (c.nose.y - c.nose.x);
        let s = (big.y - c.nose.z) / (c.nose.w - c.nose.z);
        if (t > 0.0 && t < 1.0 && s > 0.0 && s < 1.0) {
            for (var k = 0; k < 3; k++) {
                let line = 0.25 + 0.25 * f32(k) + 0.08 * (s - 0.5) * (s - 0.5) * 4.0;
                let d = (t - line) * (c.nose.y - c.nose.x) * cm.x;
                dark += c.weights.z * 0.5 * crease_fade(s) * crease_line(d, 0.08, px);
            }
        }
    }
    // The nasolabial folds and the crow's feet, each side mirrored onto the right.
    for (var side = 0; side < 2; side++) {
        let fold_w = select(c.weights.w, c.weights_2.x, side == 1);
        let feet_w = select(c.weights_2.y, c.weights_2.z, side == 1);
        let p = vec2<f32>(big.x, select(big.y, 1.0 - big.y, side == 1)) * cm;
        if (fold_w > 0.0) {
            let a = c.fold.xy * cm;
            let b = c.fold.zw * cm;
            let e = c.fold_2.xy * cm;
            var d = 1e9;
            var prev = a;
            for (var k = 1; k <= 6; k++) {
                let t = f32(k) / 6.0;
                let next = (1.0 - t) * (1.0 - t) * a + 2.0 * t * (1.0 - t) * b + t * t * e;
                d = min(d, crease_segment(p, prev, next));
                prev = next;
            }
            // A fine line in a broad furrow, the cheek's bulge over it
            // shading it: FACS at E, AU6, 9, 10 and 12 deepen the furrow.
            // At 0.15 the furrow's shade was lost in james's stubble, and
            // his smile read as neutral turned 20° (0.68; at 0.4, happy 0.83).
            dark += fold_w * (0.3 * crease_line(d, 0.1, px) + 0.4 * crease_line(d, 0.35, px));
        }
        if (feet_w > 0.0) {
            let corner = c.fold_2.zw * cm;
            for (var k = 0; k < 3; k++) {
                let angle = 0.5 * (f32(k) - 1.0);
                let out = vec2<f32>(sin(angle), -cos(angle));
                let d = crease_segment(p, corner + out * 0.3, corner + out * 1.3);
                let along = dot(p - corner, out);
                dark += feet_w * 0.3 * crease_fade((along - 0.3) / 1.0) * crease_line(d, 0.06, px);
            }
        }
    }
    return clamp(dark, -0.2, 0.6);
}

// A crease's depth in cm per unit of `crease_depth`: a wrinkle is a
// fraction of a millimetre deep.
const CREASE_DEPTH: f32 = 0.08;

// The creases at (U, V): x how much of the skin's colour the valleys keep
// (their shadow: less light reaches in), y and z the slopes of the skin's
// height (cm) along U and V, which tilt its normal, so that each wrinkle
// takes light on one side and shade on the other.
fn creased(c: Creases, big: vec2<f32>, step: vec2<f32>) -> vec3<f32> {
    let cm = c.scale.xy;
    let px = max(step.x * cm.x, step.y * cm.y);
    let d = crease_depth(c, big, px);
    // Finite differences over 0.02 cm of the face.
    let du = 0.02 / cm.x;
    let dv = 0.02 / cm.y;
    let slope_u = -CREASE_DEPTH * (crease_depth(c, big + vec2<f32>(du, 0.0), px) - d) / du;
    let slope_v = -CREASE_DEPTH * (crease_depth(c, big + vec2<f32>(0.0, dv), px) - d) / dv;
    return vec3<f32>(1.0 - 0.6 * d, slope_u, slope_v);
}
