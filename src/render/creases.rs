//! The creases an expression shows (`creases.wgsl`): lines of shading in
//! the surface's (U, V) domain, each family blended by its weight, on both
//! paths alike (the fragment shader reads only (U, V)). Plain numbers: the
//! caller places them by the face's layout.

use bytemuck::{Pod, Zeroable};

/// Where each family of creases lies in the (U, V) domain, and how deep
/// it shows. The left side's folds and crow's feet mirror the right's
/// (`V → 1 − V`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Creases {
    /// The forehead's, the brows', the nose's, the nasolabial folds'
    /// (right, left), the crow's feet's (right, left), each in [0, 1].
    pub weights: [f32; 7],
    /// The forehead's band: `[U_low, U_high, V_a, V_b]`.
    pub forehead: [f32; 4],
    /// Between the brows: `[U_low, U_high]`, the lines `V` apart from the
    /// midline by `[V offset]`.
    pub brows: [f32; 3],
    /// The nose's bridge: `[U_low, U_high, V_a, V_b]`.
    pub nose: [f32; 4],
    /// The right nasolabial fold, a quadratic Bézier in (U, V) from beside
    /// the nose's wing, past the mouth's corner: its three control points.
    pub fold: [[f32; 2]; 3],
    /// The right eye's outer corner, where its crow's feet start.
    pub corner: [f32; 2],
    /// Centimetres per unit of U and of V on the face, so that lines keep
    /// their width.
    pub scale: [f32; 2],
}

/// The uniform block's part for the creases (`creases.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct CreaseUniforms {
    weights: [f32; 8],
    forehead: [f32; 4],
    brows: [f32; 4],
    nose: [f32; 4],
    fold: [f32; 8],
    scale: [f32; 4],
}

impl CreaseUniforms {
    pub(super) fn new(c: &Creases) -> CreaseUniforms {
        let [w0, w1, w2, w3, w4, w5, w6] = c.weights.map(|w| w.clamp(0.0, 1.0));
        let [[a0, a1], [b0, b1], [c0, c1]] = c.fold;
        CreaseUniforms {
            weights: [w0, w1, w2, w3, w4, w5, w6, 0.0],
            forehead: c.forehead,
            brows: [c.brows[0], c.brows[1], c.brows[2], 0.0],
            nose: c.nose,
            fold: [a0, a1, b0, b1, c0, c1, c.corner[0], c.corner[1]],
            scale: [c.scale[0], c.scale[1], 0.0, 0.0],
        }
    }
}
