//! Dense matrix products: through the `matrixmultiply` crate natively, and
//! through [`by_rows`] in wasm, where matrixmultiply has no SIMD kernel for
//! f64 and its packing dominates at the mesher's small sizes.
//!
//! Measured on the update benchmark (james, 31 × 41, median µs): in Node,
//! `by_rows` takes the re-solve from 370 to 240; natively (AVX2 + FMA through
//! `multiversion`) it would take it from 116 to 171, so native keeps
//! matrixmultiply for its large products. The mesher's products, whose
//! inner dimension is 10 or 12, go through [`Gemm::small_product`].

#[cfg(not(target_arch = "wasm32"))]
use crate::pde::kernels;

/// `C = α A B + β C` for dense row-major matrices: A is `m × k`, B `k × n`,
/// C `m × n`.
pub trait Gemm: Sized + Copy {
    #[allow(clippy::too_many_arguments)]
    fn gemm_into(m: usize, k: usize, n: usize, alpha: Self, a: &[Self], b: &[Self], beta: Self, c: &mut [Self]) {
        Self::gemm_strided(m, k, n, alpha, a, b, n, beta, c)
    }

    /// As [`Gemm::gemm_into`], with B's rows `row_stride` apart (B may be a
    /// block of columns of a wider matrix).
    #[allow(clippy::too_many_arguments)]
    fn gemm_strided(
        m: usize,
        k: usize,
        n: usize,
        alpha: Self,
        a: &[Self],
        b: &[Self],
        row_stride: usize,
        beta: Self,
        c: &mut [Self],
    );

    /// `C = A B`.
    fn gemm(m: usize, k: usize, n: usize, a: &[Self], b: &[Self], c: &mut [Self]);

    /// `C = A B` for a small inner dimension k (the mesher's products): A
    /// `rows × k` column-major, B `k × width` and C `rows × width`
    /// row-major, with `rows` a multiple of `kernels::PRODUCT_ROWS` and
    /// `width` of `kernels::PRODUCT_COLUMNS`. Natively `kernels::product_f64`
    /// and `product_f32`; in wasm `simd_small` (or [`by_rows`] without
    /// simd128).
    fn small_product(k: usize, a: &[Self], b: &[Self], c: &mut [Self]);
}

macro_rules! impl_gemm {
    ($t:ty, $f:path, $small:path, $wasm_small:path) => {
        impl Gemm for $t {
            fn gemm_strided(
                m: usize,
                k: usize,
                n: usize,
                alpha: $t,
                a: &[$t],
                b: &[$t],
                rsb: usize,
                beta: $t,
                c: &mut [$t],
            ) {
                let b_len = if k == 0 { 0 } else { (k - 1) * rsb + n };
                assert!(a.len() == m * k && b.len() >= b_len && rsb >= n && c.len() == m * n, "gemm shapes");
                #[cfg(target_arch = "wasm32")]
                by_rows(m, k, n, alpha, (a, (k, 1)), b, rsb, beta, c);
                #[cfg(not(target_arch = "wasm32"))]
                // SAFETY: the three slices were just checked to hold row-major
                // matrices of the dimensions and strides passed.
                unsafe {
                    $f(
                        m,
                        k,
                        n,
                        alpha,
                        a.as_ptr(),
                        k as isize,
                        1,
                        b.as_ptr(),
                        rsb as isize,
                        1,
                        beta,
                        c.as_mut_ptr(),
                        n as isize,
                        1,
                    )
                }
            }

            fn gemm(m: usize, k: usize, n: usize, a: &[$t], b: &[$t], c: &mut [$t]) {
                Self::gemm_into(m, k, n, 1.0, a, b, 0.0, c)
            }

            fn small_product(k: usize, a: &[$t], b: &[$t], c: &mut [$t]) {
                #[cfg(target_arch = "wasm32")]
                {
                    let width = if k == 0 { 0 } else { b.len() / k };
                    let rows = if width == 0 { 0 } else { c.len() / width };
                    assert!(a.len() == rows * k && b.len() == k * width, "small product shapes");
                    #[cfg(target_feature = "simd128")]
                    $wasm_small(k, rows, width, a, b, c);
                    #[cfg(not(target_feature = "simd128"))]
                    by_rows(rows, k, width, 1.0, (a, (1, rows)), b, width, 0.0, c);
                }
                #[cfg(not(target_arch = "wasm32"))]
                $small(k, a, b, c);
            }
        }
    };
}
impl_gemm!(f64, matrixmultiply::dgemm, kernels::product_f64, simd_small::product_f64);
impl_gemm!(f32, matrixmultiply::sgemm, kernels::product_f32, simd_small::product_f32);

/// `C = α A B + β C` two rows of C at a time: row i is
/// `β c_i + Σ_l α a_il b_l`, taken four rows of B per pass ([`Elem::pass2`]),
/// each loaded once for both rows of C. No packing: at the mesher's sizes
/// the rows of C stay in cache. A's element `a_il` is at `a[i sa.0 + l sa.1]`
/// (row-major: `(k, 1)`; column-major: `(1, m)`). Where β is 0, C's old
/// values are never read (a NaN there does not survive).
#[cfg(any(target_arch = "wasm32", test))]
#[allow(clippy::too_many_arguments)]
fn by_rows<T: Elem>(
    m: usize,
    k: usize,
    n: usize,
    alpha: T,
    (a, sa): (&[T], (usize, usize)),
    b: &[T],
    rsb: usize,
    beta: T,
    c: &mut [T],
) {
    let zero = T::default();
    let row = |l: usize| &b[l * rsb..l * rsb + n];
    let c = &mut c[..m * n];
    if beta == zero {
        c.fill(zero);
    } else {
        c.iter_mut().for_each(|x| *x = beta * *x);
    }
    let at = |i: usize, l: usize| alpha * a[i * sa.0 + l * sa.1];
    let weights = |i: usize, l: usize| [0, 1, 2, 3].map(|d| at(i, l + d));
    let four = |l: usize| [row(l), row(l + 1), row(l + 2), row(l + 3)];
    let mut pairs = c.chunks_exact_mut(2 * n);
    for (i, pair) in (0..).step_by(2).zip(&mut pairs) {
        let (c0, c1) = pair.split_at_mut(n);
        for l in (0..k - k % 4).step_by(4) {
            T::pass2(c0, c1, weights(i, l), weights(i + 1, l), four(l));
        }
        for l in k - k % 4..k {
            axpy(c0, at(i, l), row(l));
            axpy(c1, at(i + 1, l), row(l));
        }
    }
    let last = pairs.into_remainder();
    if !last.is_empty() {
        for l in (0..k - k % 4).step_by(4) {
            T::pass(last, weights(m - 1, l), four(l));
        }
        for l in k - k % 4..k {
            axpy(last, at(m - 1, l), row(l));
        }
    }
}

/// [`Gemm::small_product`] in wasm's 128-bit SIMD: four rows of C by one
/// vector of columns summed in registers over the k terms, one call per
/// product (`by_rows`, four terms per call, spent more on its calls than on
/// its sums at the mesher's 12 terms by 48 columns). The same sums in the
/// same order as the definition, so the same results as natively without
/// FMA.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd_small {
    use core::arch::wasm32::*;

    macro_rules! small {
        ($name:ident, $t:ty, $lanes:literal, $splat:ident, $mul:ident, $add:ident) => {
            /// C (`rows × width`) = A (`rows × k`, column-major) B (`k × width`),
            /// rows a multiple of 4 and width of the lanes (checked by the caller's shapes).
            pub fn $name(k: usize, rows: usize, width: usize, a: &[$t], b: &[$t], c: &mut [$t]) {
                assert!(rows % 4 == 0 && width % $lanes == 0 && c.len() == rows * width, "small product shapes");
                let (pa, pb, pc) = (a.as_ptr(), b.as_ptr(), c.as_mut_ptr());
                for i in (0..rows).step_by(4) {
                    for j in (0..width).step_by($lanes) {
                        // SAFETY: i + 3 < rows and j + lanes ≤ width, so every
                        // read is within A (rows × k) and B (k × width) and
                        // every write within C (rows × width), as asserted;
                        // v128_load and v128_store need no alignment.
                        unsafe {
                            let zero = $splat(0.0);
                            let (mut c0, mut c1, mut c2, mut c3) = (zero, zero, zero, zero);
                            for t in 0..k {
                                let row = v128_load(pb.add(t * width + j) as *const v128);
                                let w = pa.add(t * rows + i);
                                c0 = $add(c0, $mul($splat(*w), row));
                                c1 = $add(c1, $mul($splat(*w.add(1)), row));
                                c2 = $add(c2, $mul($splat(*w.add(2)), row));
                                c3 = $add(c3, $mul($splat(*w.add(3)), row));
                            }
                            v128_store(pc.add(i * width + j) as *mut v128, c0);
                            v128_store(pc.add((i + 1) * width + j) as *mut v128, c1);
                            v128_store(pc.add((i + 2) * width + j) as *mut v128, c2);
                            v128_store(pc.add((i + 3) * width + j) as *mut v128, c3);
                        }
                    }
                }
            }
        };
    }
    small!(product_f64, f64, 2, f64x2_splat, f64x2_mul, f64x2_add);
    small!(product_f32, f32, 4, f32x4_splat, f32x4_mul, f32x4_add);
}

/// `c += p b`.
#[cfg(any(target_arch = "wasm32", test))]
fn axpy<T: Elem>(c: &mut [T], p: T, b: &[T]) {
    for (x, b) in c.iter_mut().zip(b) {
        *x = *x + p * *b;
    }
}

/// An element type of [`by_rows`], with its inner passes: `c += w_0 b_0 +
/// w_1 b_1 + w_2 b_2 + w_3 b_3`, summed in that order, over the length of
/// the rows `b_d`, for one row c or for two at once.
#[cfg(any(target_arch = "wasm32", test))]
trait Elem: Copy + PartialEq + Default + std::ops::Mul<Output = Self> + std::ops::Add<Output = Self> {
    fn pass(c: &mut [Self], w: [Self; 4], b: [&[Self]; 4]) {
        plain_pass(c, w, b)
    }

    fn pass2(c0: &mut [Self], c1: &mut [Self], w0: [Self; 4], w1: [Self; 4], b: [&[Self]; 4]) {
        Self::pass(c0, w0, b);
        Self::pass(c1, w1, b);
    }
}

/// The pass as a plain loop: each type's own, and the SIMD passes' tail.
#[cfg(any(target_arch = "wasm32", test))]
fn plain_pass<T: Elem>(c: &mut [T], w: [T; 4], b: [&[T]; 4]) {
    let rows = b[0].iter().zip(b[1]).zip(b[2]).zip(b[3]);
    for (x, (((b0, b1), b2), b3)) in c.iter_mut().zip(rows) {
        *x = *x + w[0] * *b0 + w[1] * *b1 + w[2] * *b2 + w[3] * *b3;
    }
}

/// The passes in wasm's 128-bit SIMD, written out with no arrays in the
/// loop: at opt-level s (the widget's) LLVM neither vectorises the plain
/// loop nor keeps arrays of vectors in locals. The same sums in the same
/// order as [`plain_pass`], so the same results; the last `n mod lanes`
/// columns go through it.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
macro_rules! simd_pass {
    ($t:ty, $lanes:literal, $splat:ident, $mul:ident, $add:ident) => {
        impl Elem for $t {
            fn pass(c: &mut [$t], w: [$t; 4], b: [&[$t]; 4]) {
                Self::pass2(c, &mut [], w, [0.0; 4], b)
            }

            fn pass2(c0: &mut [$t], c1: &mut [$t], w0: [$t; 4], w1: [$t; 4], b: [&[$t]; 4]) {
                use core::arch::wasm32::{v128, v128_load, v128_store, $add, $mul, $splat};
                let two = !c1.is_empty();
                let n = c0.len();
                assert!(b.iter().all(|r| r.len() >= n) && (!two || c1.len() == n), "pass shapes");
                let body = n - n % $lanes;
                let [p0, p1, p2, p3] = w0.map(|x| $splat(x));
                let [q0, q1, q2, q3] = w1.map(|x| $splat(x));
                let [b0, b1, b2, b3] = b.map(|r| r.as_ptr());
                let (x0, x1) = (c0.as_mut_ptr(), c1.as_mut_ptr());
                let mut j = 0;
                while j < body {
                    // SAFETY: j + lanes ≤ n, and every row here holds at
                    // least n values (asserted); v128_load and v128_store
                    // need no alignment.
                    unsafe {
                        let v0 = v128_load(b0.add(j) as *const v128);
                        let v1 = v128_load(b1.add(j) as *const v128);
                        let v2 = v128_load(b2.add(j) as *const v128);
                        let v3 = v128_load(b3.add(j) as *const v128);
                        let at = x0.add(j) as *mut v128;
                        let acc = $add(v128_load(at), $mul(p0, v0));
                        let acc = $add($add($add(acc, $mul(p1, v1)), $mul(p2, v2)), $mul(p3, v3));
                        v128_store(at, acc);
                        if two {
                            let at = x1.add(j) as *mut v128;
                            let acc = $add(v128_load(at), $mul(q0, v0));
                            let acc = $add($add($add(acc, $mul(q1, v1)), $mul(q2, v2)), $mul(q3, v3));
                            v128_store(at, acc);
                        }
                    }
                    j += $lanes;
                }
                let tail = b.map(|r| &r[body..n]);
                plain_pass(&mut c0[body..], w0, tail);
                if two {
                    plain_pass(&mut c1[body..], w1, tail);
                }
            }
        }
    };
}
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
simd_pass!(f64, 2, f64x2_splat, f64x2_mul, f64x2_add);
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
simd_pass!(f32, 4, f32x4_splat, f32x4_mul, f32x4_add);
#[cfg(all(any(target_arch = "wasm32", test), not(all(target_arch = "wasm32", target_feature = "simd128"))))]
impl Elem for f64 {}
#[cfg(all(any(target_arch = "wasm32", test), not(all(target_arch = "wasm32", target_feature = "simd128"))))]
impl Elem for f32 {}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// `α A B + β C` by the definition, in f64.
    #[allow(clippy::too_many_arguments)]
    fn naive(
        m: usize,
        k: usize,
        n: usize,
        alpha: f64,
        a: &[f64],
        b: &[f64],
        rsb: usize,
        beta: f64,
        c: &[f64],
    ) -> Vec<f64> {
        let mut out = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                let dot: f64 = (0..k).map(|l| a[i * k + l] * b[l * rsb + j]).sum();
                out[i * n + j] = alpha * dot + if beta == 0.0 { 0.0 } else { beta * c[i * n + j] };
            }
        }
        out
    }

    #[test]
    fn the_row_product_and_the_native_one_agree_with_the_definition() {
        let mut rng = fastrand::Rng::with_seed(5);
        // Odd and even m, k below, at and off multiples of 4, a strided B.
        for (m, k, n, pad) in
            [(1, 1, 1, 0), (2, 4, 3, 0), (3, 5, 7, 2), (31, 28, 123, 246), (4, 9, 16, 1), (5, 0, 3, 0)]
        {
            let rsb = n + pad;
            let a: Vec<f64> = (0..m * k).map(|_| rng.f64() - 0.5).collect();
            let b: Vec<f64> = (0..k.max(1) * rsb).map(|_| rng.f64() - 0.5).collect();
            let c0: Vec<f64> = (0..m * n).map(|_| rng.f64() - 0.5).collect();
            for (alpha, beta) in [(1.0, 0.0), (-1.0, 1.0), (0.5, -2.0)] {
                let want = naive(m, k, n, alpha, &a, &b, rsb, beta, &c0);
                // C's old values are never read where β = 0.
                let start: Vec<f64> = c0.iter().map(|&x| if beta == 0.0 { f64::NAN } else { x }).collect();
                let (mut rows, mut native) = (start.clone(), start.clone());
                by_rows(m, k, n, alpha, (&a, (k, 1)), &b, rsb, beta, &mut rows);
                f64::gemm_strided(m, k, n, alpha, &a, &b, rsb, beta, &mut native);
                for (q, ((r, g), w)) in rows.iter().zip(&native).zip(&want).enumerate() {
                    assert!(
                        (r - w).abs() < 1e-13 && (g - w).abs() < 1e-13,
                        "{m}×{k}×{n} α {alpha} β {beta} at {q}: {r} {g} {w}"
                    );
                }
                let (a32, b32): (Vec<f32>, Vec<f32>) =
                    (a.iter().map(|&x| x as f32).collect(), b.iter().map(|&x| x as f32).collect());
                let mut r32: Vec<f32> = c0.iter().map(|&x| x as f32).collect();
                by_rows(m, k, n, alpha as f32, (&a32, (k, 1)), &b32, rsb, beta as f32, &mut r32);
                for (q, (r, w)) in r32.iter().zip(&want).enumerate() {
                    assert!((*r as f64 - w).abs() < 1e-5, "f32 {m}×{k}×{n} at {q}: {r} {w}");
                }
            }
        }
    }

    #[test]
    fn the_small_products_agree_with_the_definition() {
        let mut rng = fastrand::Rng::with_seed(9);
        // The mesher's shapes at both orders and at N = 0, and one larger.
        for (rows, k, width) in [(8, 4, 16), (32, 10, 48), (32, 12, 48), (16, 7, 32), (128, 20, 176)] {
            let a: Vec<f64> = (0..rows * k).map(|_| rng.f64() - 0.5).collect();
            let b: Vec<f64> = (0..k * width).map(|_| rng.f64() - 0.5).collect();
            // A is column-major: element (i, l) at l rows + i.
            let row_major: Vec<f64> = (0..rows * k).map(|q| a[(q % k) * rows + q / k]).collect();
            let want = naive(rows, k, width, 1.0, &row_major, &b, width, 0.0, &[]);
            let (mut native, mut by_row) = (vec![f64::NAN; rows * width], vec![f64::NAN; rows * width]);
            f64::small_product(k, &a, &b, &mut native);
            by_rows(rows, k, width, 1.0, (&a, (1, rows)), &b, width, 0.0, &mut by_row);
            for (q, ((x, y), w)) in native.iter().zip(&by_row).zip(&want).enumerate() {
                assert!((x - w).abs() < 1e-13 && (y - w).abs() < 1e-13, "{rows}×{k}×{width} at {q}: {x} {y} {w}");
            }
            let (a32, b32): (Vec<f32>, Vec<f32>) =
                (a.iter().map(|&x| x as f32).collect(), b.iter().map(|&x| x as f32).collect());
            let mut native32 = vec![f32::NAN; rows * width];
            f32::small_product(k, &a32, &b32, &mut native32);
            for (q, (x, w)) in native32.iter().zip(&want).enumerate() {
                assert!((*x as f64 - w).abs() < 1e-5, "f32 {rows}×{k}×{width} at {q}: {x} {w}");
            }
        }
    }
}
