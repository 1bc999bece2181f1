//! Dense matrix products through the `matrixmultiply` crate.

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
