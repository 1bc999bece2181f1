//! Dense matrix products: through the `matrixmultiply` crate natively, and
//! through [`by_rows`] in wasm, where matrixmultiply has no SIMD kernel for
//! f64 and its packing dominates at the mesher's small sizes.
//!
//! Measured on the update benchmark (james, 31 × 41, median µs): in Node,
//! `by_rows` takes the re-solve from 370 to 240; natively (AVX2 + FMA through
//! `multiversion`) it would take it from 116 to 171, so native keeps
//! matrixmultiply.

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
}

macro_rules! impl_gemm {
    ($t:ty, $f:path) => {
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
                by_rows(m, k, n, alpha, a, b, rsb, beta, c);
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
        }
    };
}
impl_gemm!(f64, matrixmultiply::dgemm);
impl_gemm!(f32, matrixmultiply::sgemm);

/// `C = α A B + β C` two rows of C at a time: row i is
/// `β c_i + Σ_l α a_il b_l`, taken four rows of B per pass, each loaded once
/// for both rows of C, in plain loops that LLVM vectorises (f64x2 and f32x4
/// under wasm's simd128). No packing: at the mesher's sizes (`31 × 28` by
/// `28 × 3nv P`) the rows of C stay in cache. Where β is 0, C's old values
/// are never read (a NaN there does not survive).
#[cfg(any(target_arch = "wasm32", test))]
#[allow(clippy::too_many_arguments)]
fn by_rows<T>(m: usize, k: usize, n: usize, alpha: T, a: &[T], b: &[T], rsb: usize, beta: T, c: &mut [T])
where
    T: Copy + PartialEq + Default + std::ops::Mul<Output = T> + std::ops::Add<Output = T>,
{
    let zero = T::default();
    let row = |l: usize| &b[l * rsb..l * rsb + n];
    let c = &mut c[..m * n];
    if beta == zero {
        c.fill(zero);
    } else {
        c.iter_mut().for_each(|x| *x = beta * *x);
    }
    let mut pairs = c.chunks_exact_mut(2 * n);
    for (i, pair) in (0..).step_by(2).zip(&mut pairs) {
        let (c0, c1) = pair.split_at_mut(n);
        let (r0, r1) = (&a[i * k..(i + 1) * k], &a[(i + 1) * k..(i + 2) * k]);
        let mut l = 0;
        while l + 4 <= k {
            let [p0, p1, p2, p3] = [0, 1, 2, 3].map(|d| alpha * r0[l + d]);
            let [q0, q1, q2, q3] = [0, 1, 2, 3].map(|d| alpha * r1[l + d]);
            let rows = row(l).iter().zip(row(l + 1)).zip(row(l + 2)).zip(row(l + 3));
            for ((x0, x1), (((b0, b1), b2), b3)) in c0.iter_mut().zip(c1.iter_mut()).zip(rows) {
                *x0 = *x0 + p0 * *b0 + p1 * *b1 + p2 * *b2 + p3 * *b3;
                *x1 = *x1 + q0 * *b0 + q1 * *b1 + q2 * *b2 + q3 * *b3;
            }
            l += 4;
        }
        for l in l..k {
            let (p, q) = (alpha * r0[l], alpha * r1[l]);
            for ((x0, x1), b) in c0.iter_mut().zip(c1.iter_mut()).zip(row(l)) {
                *x0 = *x0 + p * *b;
                *x1 = *x1 + q * *b;
            }
        }
    }
    let last = pairs.into_remainder();
    if !last.is_empty() {
        let r = &a[(m - 1) * k..m * k];
        for (l, &r) in r.iter().enumerate() {
            let p = alpha * r;
            for (x, b) in last.iter_mut().zip(row(l)) {
                *x = *x + p * *b;
            }
        }
    }
}

#[cfg(test)]
mod tests {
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
                by_rows(m, k, n, alpha, &a, &b, rsb, beta, &mut rows);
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
                by_rows(m, k, n, alpha as f32, &a32, &b32, rsb, beta as f32, &mut r32);
                for (q, (r, w)) in r32.iter().zip(&want).enumerate() {
                    assert!((*r as f64 - w).abs() < 1e-5, "f32 {m}×{k}×{n} at {q}: {r} {w}");
                }
            }
        }
    }
}
