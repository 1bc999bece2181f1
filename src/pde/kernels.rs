//! The mesher's inner loops, as free functions over slices so that each is
//! compiled twice: for the baseline target and for AVX2 + FMA, chosen at run
//! time (the `multiversion` crate). They are plain arithmetic; what they
//! compute is documented where [`Mesher`](crate::pde::Mesher) calls them.

use multiversion::multiversion;

/// One mode's row of the v-tables: `h_j = a cos_j + b sin_j` (in f64 and
/// f32) and `hv_j = n (b cos_j − a sin_j)`.
#[multiversion(targets("x86_64+avx2+fma"))]
#[allow(clippy::too_many_arguments)]
pub fn trig_row(a: f64, b: f64, n: f64, cos: &[f64], sin: &[f64], h: &mut [f64], h32: &mut [f32], hv32: &mut [f32]) {
    let len = h.len();
    let (cos, sin, h32, hv32) = (&cos[..len], &sin[..len], &mut h32[..len], &mut hv32[..len]);
    for j in 0..len {
        let value = a * cos[j] + b * sin[j];
        h[j] = value;
        h32[j] = value as f32;
        hv32[j] = ((b * cos[j] - a * sin[j]) * n) as f32;
    }
}

/// `out = Σ_k w_k rows[k]` and `dout = Σ_k s_k rows[k]` for four rows.
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn combine_four(rows: [&[f64]; 4], weights: [f64; 4], slopes: [f64; 4], out: &mut [f64], dout: &mut [f64]) {
    let len = out.len();
    let dout = &mut dout[..len];
    let [r0, r1, r2, r3] = rows.map(|r| &r[..len]);
    for q in 0..len {
        out[q] = weights[0] * r0[q] + weights[1] * r1[q] + weights[2] * r2[q] + weights[3] * r3[q];
        dout[q] = slopes[0] * r0[q] + slopes[1] * r1[q] + slopes[2] * r2[q] + slopes[3] * r3[q];
    }
}

/// `X_v × X_u / |X_v × X_u|` along one row, from coordinate-major rows
/// `[x_j…, y_j…, z_j…]` of `X_u` (plus the constant `du0`) and `X_v`, into
/// `out` laid out alike; zero where the two are parallel.
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn unit_normals(xu: &[f32], du0: [f32; 3], xv: &[f32], out: &mut [f32]) {
    let (ux, uy, uz) = split3(xu);
    let (vx, vy, vz) = split3(xv);
    let nv = ux.len();
    let (nx, rest) = out.split_at_mut(nv);
    let (ny, nz) = rest.split_at_mut(nv);
    let (vx, vy, vz, ny, nz) = (&vx[..nv], &vy[..nv], &vz[..nv], &mut ny[..nv], &mut nz[..nv]);
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    let done = simd::unit_normals([ux, uy, uz], du0, [vx, vy, vz], [&mut *nx, &mut *ny, &mut *nz]);
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    let done = 0;
    for j in done..nv {
        let (ux, uy, uz) = (ux[j] + du0[0], uy[j] + du0[1], uz[j] + du0[2]);
        let cx = vy[j] * uz - vz[j] * uy;
        let cy = vz[j] * ux - vx[j] * uz;
        let cz = vx[j] * uy - vy[j] * ux;
        let len2 = cx * cx + cy * cy + cz * cz;
        let inv = if len2 > 0.0 { 1.0 / len2.sqrt() } else { 0.0 };
        (nx[j], ny[j], nz[j]) = (cx * inv, cy * inv, cz * inv);
    }
}

/// One row of the mesh: positions `x + offset` rounded to f32 and normals,
/// from coordinate-major rows into interleaved vertices.
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn write_row(x: &[f64], offset: [f64; 3], n: &[f32], positions: &mut [[f32; 3]], normals: &mut [[f32; 3]]) {
    let (xs, ys, zs) = split3(x);
    for (out, ((x, y), z)) in positions.iter_mut().zip(xs.iter().zip(ys).zip(zs)) {
        *out = [(x + offset[0]) as f32, (y + offset[1]) as f32, (z + offset[2]) as f32];
    }
    let (nx, ny, nz) = split3(n);
    for (out, ((x, y), z)) in normals.iter_mut().zip(nx.iter().zip(ny).zip(nz)) {
        *out = [*x, *y, *z];
    }
}

/// The three equal thirds of a coordinate-major row, `[x_j…, y_j…, z_j…]`.
pub fn split3<T>(row: &[T]) -> (&[T], &[T], &[T]) {
    let n = row.len() / 3;
    let (x, rest) = row.split_at(n);
    let (y, z) = rest.split_at(n);
    (x, y, &z[..n])
}

/// Kernels written out in wasm's 128-bit SIMD, where the widget's opt-level s
/// leaves the plain loops scalar. Each computes what its plain loop does, in
/// the same order (so the same bits), over the first multiple of the lane
/// count, and returns how many columns it did; the caller does the rest.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd {
    use core::arch::wasm32::*;

    /// [`super::unit_normals`] four columns at a time; the length test
    /// becomes a mask (zero where `|c|² > 0` fails, as in the plain loop).
    pub fn unit_normals(u: [&[f32]; 3], du0: [f32; 3], v: [&[f32]; 3], n: [&mut [f32]; 3]) -> usize {
        let len = n[0].len();
        assert!(u.iter().chain(&v).all(|r| r.len() >= len) && n.iter().all(|r| r.len() == len), "row shapes");
        let body = len - len % 4;
        let [dx, dy, dz] = du0.map(|x| f32x4_splat(x));
        let ([ux, uy, uz], [vx, vy, vz]) = (u.map(|r| r.as_ptr()), v.map(|r| r.as_ptr()));
        let [nx, ny, nz] = n.map(|r| r.as_mut_ptr());
        let (zero, one) = (f32x4_splat(0.0), f32x4_splat(1.0));
        let mut j = 0;
        while j < body {
            // SAFETY: j + 4 ≤ len, and every row holds at least len values
            // (asserted); v128_load and v128_store need no alignment.
            unsafe {
                let load = |p: *const f32| v128_load(p.add(j) as *const v128);
                let (ax, ay, az) = (f32x4_add(load(ux), dx), f32x4_add(load(uy), dy), f32x4_add(load(uz), dz));
                let (bx, by, bz) = (load(vx), load(vy), load(vz));
                let cx = f32x4_sub(f32x4_mul(by, az), f32x4_mul(bz, ay));
                let cy = f32x4_sub(f32x4_mul(bz, ax), f32x4_mul(bx, az));
                let cz = f32x4_sub(f32x4_mul(bx, ay), f32x4_mul(by, ax));
                let len2 = f32x4_add(f32x4_add(f32x4_mul(cx, cx), f32x4_mul(cy, cy)), f32x4_mul(cz, cz));
                let inv = v128_and(f32x4_gt(len2, zero), f32x4_div(one, f32x4_sqrt(len2)));
                v128_store(nx.add(j) as *mut v128, f32x4_mul(cx, inv));
                v128_store(ny.add(j) as *mut v128, f32x4_mul(cy, inv));
                v128_store(nz.add(j) as *mut v128, f32x4_mul(cz, inv));
            }
            j += 4;
        }
        body
    }
}
