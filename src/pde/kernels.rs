//! The mesher's inner loops, as free functions over slices so that each is
//! compiled for the baseline target and for AVX2 + FMA and AVX-512, chosen
//! at run time (the `multiversion` crate). They are plain arithmetic; what
//! they compute is documented where [`Mesher`](crate::pde::Mesher) calls
//! them.

use multiversion::multiversion;
#[cfg(not(target_arch = "wasm32"))]
use multiversion::target::target_cfg_f;

/// Rows of the product that [`product_f64`] and [`product_f32`] take at once.
pub const PRODUCT_ROWS: usize = 8;
/// Columns they take at once (one AVX-512 register of f32, two of f64): the
/// right factor's rows are padded to a multiple of this.
pub const PRODUCT_COLUMNS: usize = 16;

/// `C = A B` for a small inner dimension k: A is `rows × k` column-major
/// (its columns are the mesher's u-functions), B is `k × width` row-major,
/// C `rows × width` row-major, with `rows` a multiple of
/// [`PRODUCT_ROWS`] and `width` of [`PRODUCT_COLUMNS`]. A block of C of
/// 8 rows by 16 columns stays in registers while the k terms are added
/// into it, each term one column of A (broadcast) times one row of B; with
/// FMA the terms are fused multiply-adds.
///
/// For the mesher's products (k = 2N + L, 10 or 12) this is about three
/// times as fast as `matrixmultiply`, whose packing and tiles are made for
/// large k (measured in `benches/update.rs`).
macro_rules! small_product {
    ($name:ident, $t:ty) => {
        #[cfg(not(target_arch = "wasm32"))]
        #[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
        pub fn $name(k: usize, a: &[$t], b: &[$t], c: &mut [$t]) {
            const R: usize = PRODUCT_ROWS;
            const W: usize = PRODUCT_COLUMNS;
            let width = if k == 0 { 0 } else { b.len() / k };
            let rows = if width == 0 { 0 } else { c.len() / width };
            assert!(
                rows % R == 0 && width % W == 0 && a.len() == rows * k && b.len() == k * width,
                "small product shapes"
            );
            let fused = target_cfg_f!(target_feature = "fma");
            // One row of the block: `acc += w · row`.
            #[inline(always)]
            fn term(acc: &mut [$t; W], w: $t, row: &[$t; W], fused: bool) {
                for (x, y) in acc.iter_mut().zip(row) {
                    *x = if fused { w.mul_add(*y, *x) } else { *x + w * *y };
                }
            }
            for i0 in (0..rows).step_by(R) {
                for j0 in (0..width).step_by(W) {
                    // Eight named rows rather than an array of them, so that
                    // LLVM keeps each in registers.
                    let zero = [0.0 as $t; W];
                    let (mut c0, mut c1, mut c2, mut c3) = (zero, zero, zero, zero);
                    let (mut c4, mut c5, mut c6, mut c7) = (zero, zero, zero, zero);
                    for (b, a) in b.chunks_exact(width).zip(a.chunks_exact(rows)) {
                        let row: &[$t; W] = b[j0..j0 + W].try_into().unwrap();
                        let a: &[$t; R] = a[i0..i0 + R].try_into().unwrap();
                        term(&mut c0, a[0], row, fused);
                        term(&mut c1, a[1], row, fused);
                        term(&mut c2, a[2], row, fused);
                        term(&mut c3, a[3], row, fused);
                        term(&mut c4, a[4], row, fused);
                        term(&mut c5, a[5], row, fused);
                        term(&mut c6, a[6], row, fused);
                        term(&mut c7, a[7], row, fused);
                    }
                    for (r, acc) in [c0, c1, c2, c3, c4, c5, c6, c7].iter().enumerate() {
                        c[(i0 + r) * width + j0..(i0 + r) * width + j0 + W].copy_from_slice(acc);
                    }
                }
            }
        }
    };
}
small_product!(product_f64, f64);
small_product!(product_f32, f32);

/// The modes' coefficient columns of one patch, for its three coordinates
/// at once: column t of coordinate a's `value` (and of `slope`, from
/// `dbasis`) is `Σ_l w[2N (L a + l) + t] basis_{l n}` with n = t mod N,
/// each column `rows` long (a multiple of [`PRODUCT_ROWS`]), coordinate a's
/// columns from `a · stride`; `basis` holds the columns `basis_{l n}` at
/// `[(l N + n) rows ..]`. Eight rows of a column of all three coordinates,
/// values and slopes, are summed in registers.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub fn coefficient_columns(
    w: &[f64],
    basis: &[f64],
    dbasis: &[f64],
    (modes, rows, stride): (usize, usize, usize),
    value: &mut [f64],
    slope: &mut [f64],
) {
    const R: usize = PRODUCT_ROWS;
    let columns = 2 * modes;
    if columns == 0 {
        return;
    }
    let conditions = w.len() / (3 * columns);
    for t in 0..columns {
        let n = t % modes;
        for i0 in (0..rows).step_by(R) {
            let (mut v, mut s) = ([[0.0; R]; 3], [[0.0; R]; 3]);
            for l in 0..conditions {
                let at = (l * modes + n) * rows + i0;
                let x: &[f64; R] = basis[at..at + R].try_into().unwrap();
                let dx: &[f64; R] = dbasis[at..at + R].try_into().unwrap();
                for a in 0..3 {
                    let weight = w[columns * (conditions * a + l) + t];
                    for q in 0..R {
                        v[a][q] += weight * x[q];
                        s[a][q] += weight * dx[q];
                    }
                }
            }
            for a in 0..3 {
                let at = a * stride + t * rows + i0;
                value[at..at + R].copy_from_slice(&v[a]);
                slope[at..at + R].copy_from_slice(&s[a]);
            }
        }
    }
}

/// Lanes that [`combine_row`] sums at once: its weights' rows are padded
/// to a multiple of this. Eight natively (one AVX-512 register of f64);
/// four in wasm, whose registers hold two, so that the tangents' ten
/// outputs are padded to 12 there, not 16 (Node's re-solve: about 300 µs at
/// eight, 287 at four).
#[cfg(not(target_arch = "wasm32"))]
pub const COMBINE_LANES: usize = 8;
#[cfg(target_arch = "wasm32")]
pub const COMBINE_LANES: usize = 4;

/// One row of a combination of curves: `to[3q + a] = Σ_c w[c lanes + q]
/// from[3c + a]` for the `to.len() / 3` outputs q and the three
/// coordinates a, with `from` holding `3 C` values (curve-major) and `w`
/// the weights `C × lanes`, `lanes` a multiple of [`COMBINE_LANES`] and
/// zero past the outputs. [`COMBINE_LANES`] outputs of all three
/// coordinates are summed in registers, one curve (broadcast) at a time.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub fn combine_row(from: &[f64], w: &[f64], lanes: usize, to: &mut [f64]) {
    const Q: usize = COMBINE_LANES;
    let (curves, count) = (from.len() / 3, to.len() / 3);
    assert!(lanes.is_multiple_of(Q) && count <= lanes && w.len() == curves * lanes, "combination shapes");
    #[cfg(not(target_arch = "wasm32"))]
    let fused = target_cfg_f!(target_feature = "fma");
    #[cfg(target_arch = "wasm32")]
    let fused = false;
    #[inline(always)]
    fn term(acc: &mut [f64; Q], f: f64, w: &[f64; Q], fused: bool) {
        for (x, w) in acc.iter_mut().zip(w) {
            *x = if fused { f.mul_add(*w, *x) } else { *x + f * w };
        }
    }
    for q0 in (0..count).step_by(Q) {
        // Three named accumulators rather than an array of them, so that
        // LLVM keeps each in registers.
        let (mut x, mut y, mut z) = ([0.0; Q], [0.0; Q], [0.0; Q]);
        for (f, w) in from.chunks_exact(3).zip(w.chunks_exact(lanes)) {
            let w: &[f64; Q] = w[q0..q0 + Q].try_into().unwrap();
            term(&mut x, f[0], w, fused);
            term(&mut y, f[1], w, fused);
            term(&mut z, f[2], w, fused);
        }
        for q in q0..count.min(q0 + Q) {
            to[3 * q..3 * q + 3].copy_from_slice(&[x[q - q0], y[q - q0], z[q - q0]]);
        }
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

/// `X_v × X_u / |X_v × X_u|` along one row, from the coordinates of `X_u`
/// (plus the constant `du0`) and `X_v`, into `out` laid out coordinate-major
/// `[x_j…, y_j…, z_j…]`; zero where the two are parallel.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub fn unit_normals(xu: [&[f32]; 3], du0: [f32; 3], xv: [&[f32]; 3], out: &mut [f32]) {
    let [ux, uy, uz] = xu;
    let [vx, vy, vz] = xv;
    let nv = ux.len();
    let (uy, uz) = (&uy[..nv], &uz[..nv]);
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

/// One row of the mesh: positions `x + offset` rounded to f32 (from the
/// coordinates `x`) and normals (from a coordinate-major row), into
/// interleaved vertices.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub fn write_row(x: [&[f64]; 3], offset: [f64; 3], n: &[f32], positions: &mut [[f32; 3]], normals: &mut [[f32; 3]]) {
    let [xs, ys, zs] = x;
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
