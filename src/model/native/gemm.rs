//! Row-major single-precision matrix products on strided slices, through nalgebra's strided
//! matrix views (nalgebra hands views of dynamic size to `matrixmultiply`'s packed, runtime
//! dispatched AVX2/FMA kernels), so this crate needs no `unsafe` of its own.
//!
//! Row-major `C[m×n] = A[m×k] · B[k×n]` is the column-major `Cᵀ = Bᵀ · Aᵀ`: the same memory read
//! with the strides swapped.

use nalgebra::{DMatrixView, DMatrixViewMut, Dyn, U1};

/// `c[i·ldc + j] = Σ_p a[i·lda + p] · b[p·n + j]` for `i < m`, `j < n`, `p < k`: `a` row-major with
/// row stride `lda` (rows may overlap: `lda < k` reads a sliding window), `b` row-major `k × n`
/// (contiguous), `c` row-major with row stride `ldc ≥ n`. Elements of `c` outside the `m × n`
/// block (the rest of each row) are left as they are; `c` is not read. Single-threaded: callers
/// split the rows across threads.
pub(crate) fn gemm(m: usize, k: usize, n: usize, a: &[f32], lda: usize, b: &[f32], c: &mut [f32], ldc: usize) {
    product(m, k, n, a, lda, b, c, ldc, false);
}

/// [`gemm`] added to what `c` holds: `c[i·ldc + j] += Σ_p a[i·lda + p] · b[p·n + j]`.
pub(crate) fn gemm_add(m: usize, k: usize, n: usize, a: &[f32], lda: usize, b: &[f32], c: &mut [f32], ldc: usize) {
    product(m, k, n, a, lda, b, c, ldc, true);
}

thread_local! {
    /// Each thread's padded `b` and temporary `c` of the few-column products.
    static PADDED: std::cell::RefCell<(Vec<f32>, Vec<f32>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

#[allow(clippy::too_many_arguments)]
fn product(m: usize, k: usize, n: usize, a: &[f32], lda: usize, b: &[f32], c: &mut [f32], ldc: usize, add: bool) {
    if m == 0 || n == 0 {
        return;
    }
    assert!(lda >= 1 && ldc >= n, "gemm: strides {lda}, {ldc} (k = {k}, n = {n})");
    assert!(a.len() >= (m - 1) * lda + k && b.len() >= k * n && c.len() >= (m - 1) * ldc + n, "gemm: buffers too small");
    if k == 0 {
        if !add {
            for i in 0..m {
                c[i * ldc..i * ldc + n].fill(0.0);
            }
        }
        return;
    }
    if m <= 5 || n <= 5 || k <= 5 {
        // Below nalgebra's threshold for handing the product to matrixmultiply (any side ≤ 5) its
        // generic column loops would run, slowly for many rows (the radar module's last layer:
        // thousands of cells × 4 channels).
        if n <= 5 && m > 5 && k > 5 {
            // Many rows, few columns (the radar convolutions' and the radar module's 4 outputs):
            // `b` padded with zero columns to 8 so that matrixmultiply takes it, into a
            // temporary from which the `n` real columns are copied or added.
            const NP: usize = 8;
            // In buffers the thread keeps between calls (their sizes vary with the row count).
            return super::conv::with_thread_kept(&PADDED, |(bp, t)| {
                super::conv::fit(bp, k * NP);
                bp.fill(0.0);
                for (dst, src) in bp.chunks_exact_mut(NP).zip(b.chunks_exact(n)) {
                    dst[..n].copy_from_slice(src);
                }
                super::conv::fit(t, m * NP);
                product(m, k, NP, a, lda, bp, t, NP, false);
                for (i, row) in t.chunks_exact(NP).enumerate() {
                    let crow = &mut c[i * ldc..i * ldc + n];
                    if add {
                        crow.iter_mut().zip(row).for_each(|(d, v)| *d += *v);
                    } else {
                        crow.copy_from_slice(&row[..n]);
                    }
                }
            });
        }
        // Otherwise a few rows or a short inner dimension: rows of `c` accumulated from rows of
        // `b`.
        for i in 0..m {
            let crow = &mut c[i * ldc..i * ldc + n];
            if !add {
                crow.fill(0.0);
            }
            for (p, &av) in a[i * lda..i * lda + k].iter().enumerate() {
                for (cv, bv) in crow.iter_mut().zip(&b[p * n..(p + 1) * n]) {
                    *cv += av * *bv;
                }
            }
        }
        return;
    }
    let at = DMatrixView::<f32, U1, Dyn>::from_slice_with_strides_generic(a, Dyn(k), Dyn(m), U1, Dyn(lda));
    let bt = DMatrixView::<f32, U1, Dyn>::from_slice_with_strides_generic(b, Dyn(n), Dyn(k), U1, Dyn(n));
    let mut ct = DMatrixViewMut::<f32, U1, Dyn>::from_slice_with_strides_generic(c, Dyn(n), Dyn(m), U1, Dyn(ldc));
    // beta = 0: `c` is never read (nalgebra's and matrixmultiply's contract).
    ct.gemm(1.0, &bt, &at, if add { 1.0 } else { 0.0 });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(m: usize, k: usize, n: usize, a: &[f32], lda: usize, b: &[f32]) -> Vec<f64> {
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                c[i * n + j] = (0..k).map(|p| a[i * lda + p] as f64 * b[p * n + j] as f64).sum();
            }
        }
        c
    }

    /// Adding to `c`, with overlapping rows of `a` (`lda < k`, the implicit convolution's sliding
    /// window), large and small shapes: `c` ends up as what it held plus the product.
    #[test]
    fn adds_with_overlapping_rows() {
        for &(m, k, n, lda) in &[(120, 48, 24, 16), (3, 9, 4, 3), (64, 30, 7, 10)] {
            let a: Vec<f32> = (0..(m - 1) * lda + k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let b: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let before: Vec<f32> = (0..m * n).map(|i| (i % 13) as f32 - 6.0).collect();
            let mut c = before.clone();
            gemm_add(m, k, n, &a, lda, &b, &mut c, n);
            let want = naive(m, k, n, &a, lda, &b);
            for i in 0..m * n {
                let w = want[i] + before[i] as f64;
                assert!((c[i] as f64 - w).abs() <= 1e-5 * (1.0 + w.abs()) * (k as f64).sqrt(), "({m},{k},{n}) [{i}]: {} vs {w}", c[i]);
            }
        }
    }

    /// Against a plain triple loop in f64, for large (matrixmultiply) and small shapes, with row
    /// strides larger than the rows; the padding of `c` is untouched.
    #[test]
    fn matches_the_triple_loop_with_strides() {
        for &(m, k, n, lda, ldc) in &[(37, 29, 11, 31, 16), (300, 270, 32, 270, 32), (4, 3, 2, 5, 7), (64, 9, 24, 12, 72), (1, 1, 1, 1, 1), (500, 6, 4, 6, 9), (700, 40, 4, 40, 4), (3, 200, 30, 200, 30)] {
            let a: Vec<f32> = (0..(m - 1) * lda + k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let b: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let mut c = vec![f32::NAN; (m - 1) * ldc + n + 3];
            gemm(m, k, n, &a, lda, &b, &mut c, ldc);
            let want = naive(m, k, n, &a, lda, &b);
            for i in 0..m {
                for j in 0..n {
                    let (got, w) = (c[i * ldc + j] as f64, want[i * n + j]);
                    assert!((got - w).abs() <= 1e-5 * (1.0 + w.abs()) * (k as f64).sqrt(), "({m},{k},{n}) [{i},{j}]: {got} vs {w}");
                }
                for j in n..ldc.min(c.len() - i * ldc) {
                    if i + 1 < m {
                        assert!(c[i * ldc + j].is_nan(), "padding written at [{i},{j}]");
                    }
                }
            }
        }
    }
}
