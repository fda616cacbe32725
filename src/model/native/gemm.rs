//! Row-major single-precision matrix products for the native path: `C (+)= A · B` with `B` a
//! [`Panel`] (the layer's weights, laid out once at load) and `A` read where it lies — the
//! convolutions' sliding windows over their input slabs, a linear layer's rows — without the
//! packing copy a general gemm makes of both operands on every call (it was 18 % of the native
//! forward's samples under `perf`, 2026-12-17, against 29 % in the multiply kernel itself).
//!
//! The kernel keeps a block of `MR` rows of `C` × `NV` SIMD vectors of columns in registers and
//! walks `k` once: per step one load of `NV` vectors of `B`'s row, one broadcast of each of the
//! `MR` rows' `A` element, `MR·NV` fused multiply-adds. `B`'s rows are padded with zeros to a
//! multiple of 16 floats, so that the last vector of a row is always a whole one. SIMD through
//! `pulp` (runtime dispatch: AVX-512, else AVX2 + FMA, else scalar), safe code only.

use pulp::{Simd, WithSimd};

/// Floats `B`'s rows are padded to a multiple of (the widest SIMD vector's lanes).
const PAD: usize = 16;

/// A row-major `k × n` right-hand side, each row padded with zeros to `ld` (a multiple of 16)
/// floats, and a bias row `[n]` (zeros unless given) padded the same way.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Panel {
    /// Rows.
    pub(crate) k: usize,
    /// Columns.
    pub(crate) n: usize,
    ld: usize,
    data: Vec<f32>,
    bias: Vec<f32>,
}

impl Panel {
    /// From row-major `b` (`k × n`, contiguous), with a zero bias.
    pub(crate) fn new(b: &[f32], k: usize, n: usize) -> Panel {
        assert_eq!(b.len(), k * n, "panel: {} floats for {k} × {n}", b.len());
        let ld = n.next_multiple_of(PAD).max(PAD);
        let mut data = vec![0.0; k * ld];
        if n > 0 {
            for (dst, src) in data.chunks_exact_mut(ld).zip(b.chunks_exact(n)) {
                dst[..n].copy_from_slice(src);
            }
        }
        Panel { k, n, ld, data, bias: vec![0.0; ld] }
    }

    /// Row `p` (`n` floats).
    pub(crate) fn row(&self, p: usize) -> &[f32] {
        &self.data[p * self.ld..p * self.ld + self.n]
    }

    /// The bias (`n` floats).
    pub(crate) fn bias(&self) -> &[f32] {
        &self.bias[..self.n]
    }

    /// The same panel with bias `bias` (`[n]`), which [`Epilogue::Bias`] adds.
    pub(crate) fn with_bias(mut self, bias: &[f32]) -> Panel {
        assert_eq!(bias.len(), self.n, "panel bias of {} for {} columns", bias.len(), self.n);
        self.bias[..self.n].copy_from_slice(bias);
        self
    }
}

/// The left-hand side of a product: row `i`'s `K = segments.len() · k` elements are the
/// `segments.len()` runs of `k` floats at `a[i·lda + segments[s]]`, `s` in order (one run for a
/// plain matrix; a 3×3 convolution's three kernel rows for its input slab). Runs may overlap
/// (`lda < k`: a sliding window).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lhs<'a> {
    pub(crate) a: &'a [f32],
    pub(crate) lda: usize,
    pub(crate) segments: &'a [usize],
    pub(crate) k: usize,
}

/// Where the rows of a product go: row `i` is pixel `x = i mod period` of output row `i / period`;
/// it is written to `c[((i / period)·valid + x)·ldc + off + j]` when `x < valid` and dropped
/// otherwise (the pad columns of a convolution's slab); `period = valid = m` for a plain matrix.
#[derive(Debug)]
pub(crate) struct Out<'a> {
    pub(crate) c: &'a mut [f32],
    pub(crate) ldc: usize,
    pub(crate) off: usize,
    pub(crate) period: usize,
    pub(crate) valid: usize,
    /// When set, output pixel `(y, x)` (the row map's) is stored, instead of at its own place,
    /// into every destination pixel of [`Up`]'s ranges for it (a nearest up-sampling).
    pub(crate) up: Option<Up<'a>>,
}

/// A nearest resize applied as the product is stored: the product's output row `y` goes to
/// destination rows `rows[y].0 − row_base .. rows[y].1 − row_base` of `c`, its pixel `x` to
/// destination columns `cols[x].0 .. cols[x].1` of `width`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Up<'a> {
    pub(crate) rows: &'a [(u32, u32)],
    pub(crate) row_base: usize,
    pub(crate) cols: &'a [(u32, u32)],
    pub(crate) width: usize,
}

/// What is done with the product before it is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Epilogue {
    /// Stored as it is.
    #[cfg_attr(not(test), allow(dead_code))]
    Set,
    /// Added to what the output holds.
    Add,
    /// The panel's bias added, then ReLU when `relu`.
    Bias { relu: bool },
}

/// `C = A · B[p0 .. p0 + K]` over `m` rows, stored through `out` as `epilogue` says: `B`'s rows
/// `p0 ..` in the order of `lhs`'s runs. Single-threaded: callers split the rows across threads.
pub(crate) fn product(m: usize, lhs: Lhs<'_>, b: &Panel, p0: usize, out: Out<'_>, epilogue: Epilogue) {
    if let Some(p) = Product::new(m, lhs, b, p0, out, epilogue) {
        pulp::Arch::new().dispatch(p);
    }
}

impl<'a> Product<'a> {
    /// The product's shape checked against its buffers (`None`: nothing to compute).
    fn new(m: usize, lhs: Lhs<'a>, b: &'a Panel, p0: usize, out: Out<'a>, epilogue: Epilogue) -> Option<Product<'a>> {
    let n = b.n;
    if m == 0 || n == 0 {
        return None;
    }
    let Lhs { a, lda, segments, k } = lhs;
    let segments = if k == 0 { &[][..] } else { segments };
    let kt = segments.len() * k;
    assert!(p0 + kt <= b.k, "gemm: rows {p0}..{} of a {}-row panel", p0 + kt, b.k);
    assert!(out.period >= 1 && out.valid >= 1 && out.valid <= out.period, "gemm: row map {} of {}", out.valid, out.period);
    let reach = match out.up {
        None => ((m - 1) / out.period * out.valid + ((m - 1) % out.period).min(out.valid - 1)) * out.ldc + out.off + n,
        Some(up) => {
            assert!(up.rows.len() >= (m - 1) / out.period + 1 && up.cols.len() >= out.valid, "gemm: resize ranges for {} rows and {} columns, the product has {} and {}", up.rows.len(), up.cols.len(), (m - 1) / out.period + 1, out.valid);
            let rows_end = up.rows[..(m - 1) / out.period + 1].iter().map(|r| r.1 as usize).max().unwrap_or(0);
            assert!(up.cols.iter().all(|c| c.1 as usize <= up.width) && rows_end >= up.row_base, "gemm: resize ranges outside the destination");
            (rows_end - up.row_base) * up.width * out.ldc
        }
    };
    assert!(out.ldc >= out.off + n && out.c.len() >= reach, "gemm: output of {} floats, pixel stride {}, channels {}+{n}, for {m} rows", out.c.len(), out.ldc, out.off);
    if kt > 0 {
        let reach = segments.iter().max().copied().unwrap_or(0) + k;
        assert!(lda >= 1 && a.len() >= (m - 1) * lda + reach, "gemm: input of {} floats, row stride {lda}, for {m} rows reaching {reach}", a.len());
    }
    let b_rows = &b.data[p0 * b.ld..(p0 + kt) * b.ld];
    let shape = Shape { m, k, segments, a, lda, b: b_rows, ldb: b.ld, n, bias: &b.bias, epilogue, ldc: out.ldc, off: out.off, period: out.period, valid: out.valid, up: out.up };
    Some(Product { shape, c: out.c })
    }
}

/// `c[i·ldc + j] = Σ_p a[i·lda + p] · b[p0 + p, j]` for `i < m`, `j < b.n`, `p < k`: rows `p0 ..
/// p0 + k` of `b`; `a` row-major with row stride `lda` (rows may overlap: `lda < k` reads a
/// sliding window); `c` row-major with row stride `ldc ≥ n`. Elements of `c` outside the `m × n`
/// block are left as they are; `c` is not read.
#[cfg(test)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm(m: usize, a: &[f32], lda: usize, b: &Panel, p0: usize, k: usize, c: &mut [f32], ldc: usize) {
    product(m, Lhs { a, lda, segments: &[0], k }, b, p0, Out { c, ldc, off: 0, period: m.max(1), valid: m.max(1), up: None }, Epilogue::Set);
}

/// [`gemm`] added to what `c` holds.
#[cfg(test)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm_add(m: usize, a: &[f32], lda: usize, b: &Panel, p0: usize, k: usize, c: &mut [f32], ldc: usize) {
    product(m, Lhs { a, lda, segments: &[0], k }, b, p0, Out { c, ldc, off: 0, period: m.max(1), valid: m.max(1), up: None }, Epilogue::Add);
}

struct Product<'a> {
    shape: Shape<'a>,
    c: &'a mut [f32],
}

/// Everything of a product but its output buffer.
#[derive(Clone, Copy)]
struct Shape<'a> {
    m: usize,
    k: usize,
    segments: &'a [usize],
    a: &'a [f32],
    lda: usize,
    b: &'a [f32],
    ldb: usize,
    n: usize,
    bias: &'a [f32],
    epilogue: Epilogue,
    ldc: usize,
    off: usize,
    period: usize,
    valid: usize,
    up: Option<Up<'a>>,
}

impl WithSimd for Product<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Product { shape: p, c } = self;
        let l = S::F32_LANES;
        let nvec = p.n.div_ceil(l);
        // Column panels of 2 vectors (3 when exactly 3 are left: 24 columns on AVX2), rows in
        // blocks of 8 on AVX-512 (measured on a 3×3 convolution's slab, 2026-12-17: 12 rows × 2
        // vectors ran 1.7× slower than 8 — the twelve row pointers and the accumulators then
        // spill — and 6 or 10 no faster than 8).
        // On AVX2, 4 rows × 3 vectors ran faster than 6 × 2 (86 against 79 GFLOP/s on one
        // core for a 3×3 convolution's product, AMD EPYC, 2026-12-17: `kernel_shapes_timing`),
        // so its column panels are 3 vectors wide wherever the rest allows (4 left: 2 + 2).
        // Rows in bands of `BAND` (a multiple of every block height), each band through every
        // column panel before the next: the band's rows of `A` (≤ 48 × K floats) stay in cache
        // across the panels, where one panel at a time over all rows re-read all of `A` per
        // panel from farther away.
        const BAND: usize = 48;
        // A short product (K ≤ 64) exactly 4 AVX2 vectors wide — the radar module's folded
        // 32 → 32 layer — in 2 × 4 blocks: one pass over `A` and all of its row's outputs
        // at once, where the row pointers and stores of two 6 × 2 panels weigh more than the
        // few steps of `K` (`kernel_shapes_timing`, AMD EPYC, 2026-12-17: 36.4 against 27.2
        // GFLOP/s on one core for 108 × 32 → 32).
        let short4 = l < 16 && nvec == 4 && p.segments.len() * p.k <= 64;
        let mut i_lo = 0;
        while i_lo < p.m {
            let i_hi = (i_lo + BAND).min(p.m);
            let mut v0 = 0;
            while v0 < nvec {
                let nv = match (nvec - v0, l >= 16) {
                    _ if short4 => 4,
                    (3, _) => 3,
                    (1, _) => 1,
                    (4, false) => 2,
                    (r, false) if r > 4 => 3,
                    _ => 2,
                };
                let j0 = v0 * l;
                let cols = (p.n - j0).min(nv * l);
                match (nv, l >= 16) {
                    (1, true) => rows::<S, 8, 1>(simd, p, c, j0, cols, i_lo, i_hi),
                    (2, true) => rows::<S, 8, 2>(simd, p, c, j0, cols, i_lo, i_hi),
                    (3, true) => rows::<S, 6, 3>(simd, p, c, j0, cols, i_lo, i_hi),
                    (1, false) => rows::<S, 8, 1>(simd, p, c, j0, cols, i_lo, i_hi),
                    (2, false) => rows::<S, 6, 2>(simd, p, c, j0, cols, i_lo, i_hi),
                    (4, false) => rows::<S, 2, 4>(simd, p, c, j0, cols, i_lo, i_hi),
                    _ => rows::<S, 4, 3>(simd, p, c, j0, cols, i_lo, i_hi),
                }
                v0 += nv;
            }
            i_lo = i_hi;
        }
    }
}

/// `acc[rows[i]·ldacc + j] += bias[j] + Σ_p a[i·lda + p] · b[p, j]` for `i < rows.len()`,
/// `j < b.n`, `p < b.k`: each row's product, with the panel's bias, added into the accumulator
/// row its index names, one row after the other (an index may repeat). The radar module's
/// per-slot contributions summed into their cells' rows, with no buffer of the products between
/// the multiply and the scatter.
pub(crate) fn product_scatter_add(a: &[f32], lda: usize, b: &Panel, rows: &[u32], acc: &mut [f32], ldacc: usize) {
    let (m, k, n) = (rows.len(), b.k, b.n);
    if m == 0 || n == 0 {
        return;
    }
    assert!(k == 0 || (lda >= k && a.len() >= (m - 1) * lda + k), "scatter-add: input of {} floats, row stride {lda}, for {m} rows of {k}", a.len());
    let top = rows.iter().copied().max().unwrap_or(0) as usize;
    assert!(ldacc >= n && acc.len() >= top * ldacc + n, "scatter-add: accumulator of {} floats, row stride {ldacc}, for row {top} of {n}", acc.len());
    pulp::Arch::new().dispatch(ScatterAdd { src: Src { a, lda, k, b: &b.data, ldb: b.ld, bias: &b.bias }, n, rows, acc, ldacc });
}

/// A [`product_scatter_add`]'s operands.
#[derive(Clone, Copy)]
struct Src<'a> {
    a: &'a [f32],
    lda: usize,
    k: usize,
    /// `B`'s padded rows from the column panel's first column on.
    b: &'a [f32],
    ldb: usize,
    /// The bias from the same column on.
    bias: &'a [f32],
}

struct ScatterAdd<'a> {
    src: Src<'a>,
    n: usize,
    rows: &'a [u32],
    acc: &'a mut [f32],
    ldacc: usize,
}

impl WithSimd for ScatterAdd<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let ScatterAdd { src, n, rows, acc, ldacc } = self;
        let l = S::F32_LANES;
        let nvec = n.div_ceil(l);
        // Column panels of up to 4 vectors, in blocks of rows that keep 8 to 12 accumulators.
        // On AVX2 the radar module's 32 columns are one panel of 4, in 2 × 4 blocks: 3 × 4 ran
        // at 31–33 GFLOP/s against 72–75 (its twelve accumulators, four rows of `B` and the
        // broadcast do not fit the 16 registers and spill), the general product's 2 × 4 at
        // 53–57 (`kernel_shapes_timing`, 2048 × 32 → 32, one core, AMD EPYC, 2026-12-17).
        let mut v0 = 0;
        while v0 < nvec {
            let nv = (nvec - v0).min(4);
            let j0 = v0 * l;
            let cols = (n - j0).min(nv * l);
            // (`B` is empty when K = 0: only the bias is added.)
            let s = Src { b: src.b.get(j0..).unwrap_or(&[]), bias: &src.bias[j0..], ..src };
            match nv {
                4 => scatter_panel::<S, 2, 4>(simd, s, rows, acc, ldacc, j0, cols),
                3 => scatter_panel::<S, 4, 3>(simd, s, rows, acc, ldacc, j0, cols),
                2 => scatter_panel::<S, 6, 2>(simd, s, rows, acc, ldacc, j0, cols),
                _ => scatter_panel::<S, 8, 1>(simd, s, rows, acc, ldacc, j0, cols),
            }
            v0 += nv;
        }
    }
}

/// Every row of a [`product_scatter_add`] for one column panel, `MR` rows at a time.
#[inline(always)]
fn scatter_panel<S: Simd, const MR: usize, const NV: usize>(simd: S, s: Src<'_>, rows: &[u32], acc: &mut [f32], ldacc: usize, j0: usize, cols: usize) {
    let mut i0 = 0;
    while i0 + MR <= rows.len() {
        scatter_block::<S, MR, NV>(simd, s, &rows[i0..i0 + MR], i0, acc, ldacc, j0, cols);
        i0 += MR;
    }
    while i0 < rows.len() {
        scatter_block::<S, 1, NV>(simd, s, &rows[i0..i0 + 1], i0, acc, ldacc, j0, cols);
        i0 += 1;
    }
}

/// Rows `i0 .. i0 + MR` (`rows`: their accumulator rows) of one column panel.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn scatter_block<S: Simd, const MR: usize, const NV: usize>(simd: S, s: Src<'_>, rows: &[u32], i0: usize, acc: &mut [f32], ldacc: usize, j0: usize, cols: usize) {
    let l = S::F32_LANES;
    let k = s.k;
    let (bias, _) = S::as_simd_f32s(&s.bias[..NV * l]);
    let start: [S::f32s; NV] = core::array::from_fn(|v| bias[v]);
    let mut sum = [start; MR];
    if k > 0 {
        let arows: [&[f32]; MR] = core::array::from_fn(|r| &s.a[(i0 + r) * s.lda..][..k]);
        let (bvec, _) = S::as_simd_f32s(&s.b[..(k - 1) * s.ldb + NV * l]);
        let ldv = s.ldb / l;
        for (q, bq) in bvec.chunks(ldv).enumerate() {
            let bq: &[S::f32s; NV] = bq[..NV].try_into().unwrap();
            for r in 0..MR {
                let x = simd.splat_f32s(arows[r][q]);
                for v in 0..NV {
                    sum[r][v] = simd.mul_add_f32s(x, bq[v], sum[r][v]);
                }
            }
        }
    }
    for (sum, &row) in sum.iter().zip(rows) {
        put_row(simd, &mut acc[row as usize * ldacc + j0..][..cols], sum, true);
    }
}

/// Rows `i_lo .. i_hi` of `C`'s column panel `j0 .. j0 + cols` (at most `NV` vectors wide).
#[inline(always)]
fn rows<S: Simd, const MR: usize, const NV: usize>(simd: S, p: Shape<'_>, c: &mut [f32], j0: usize, cols: usize, i_lo: usize, i_hi: usize) {
    let mut i0 = i_lo;
    while i0 + MR <= i_hi {
        block::<S, MR, NV>(simd, p, c, i0, j0, cols);
        i0 += MR;
    }
    while i0 < i_hi {
        block::<S, 1, NV>(simd, p, c, i0, j0, cols);
        i0 += 1;
    }
}

/// Rows `i0 .. i0 + MR` of `C`'s column panel `j0 .. j0 + cols`.
#[inline(always)]
fn block<S: Simd, const MR: usize, const NV: usize>(simd: S, p: Shape<'_>, c: &mut [f32], i0: usize, j0: usize, cols: usize) {
    let l = S::F32_LANES;
    let k = p.k;
    let start = match p.epilogue {
        Epilogue::Bias { .. } => {
            let (bv, _) = S::as_simd_f32s(&p.bias[j0..j0 + NV * l]);
            core::array::from_fn(|v| bv[v])
        }
        _ => [simd.splat_f32s(0.0); NV],
    };
    let mut acc = [start; MR];
    let b = &p.b[j0..];
    // `B`'s rows as whole vectors (`ldb` is a multiple of the lanes, `j0` of a vector).
    let ldv = p.ldb / l;
    for (s, &seg) in p.segments.iter().enumerate() {
        let arows: [&[f32]; MR] = core::array::from_fn(|r| &p.a[(i0 + r) * p.lda + seg..][..k]);
        let (bvec, _) = S::as_simd_f32s(&b[s * k * p.ldb..][..(k - 1) * p.ldb + NV * l]);
        for (q, bv) in bvec.chunks(ldv).enumerate() {
            let bv: &[S::f32s; NV] = bv[..NV].try_into().unwrap();
            for r in 0..MR {
                let x = simd.splat_f32s(arows[r][q]);
                for v in 0..NV {
                    acc[r][v] = simd.mul_add_f32s(x, bv[v], acc[r][v]);
                }
            }
        }
    }
    let zero = simd.splat_f32s(0.0);
    // The block's first row's place in the row map, the next rows' by counting (two integer
    // divisions per row were most of a product's time when `k` is small: a radar slot's 7
    // features).
    let (mut y, mut x) = (i0 / p.period, i0 % p.period);
    for acc in acc.iter() {
        let (row_y, row_x) = (y, x);
        x += 1;
        if x == p.period {
            (y, x) = (y + 1, 0);
        }
        let (y, x) = (row_y, row_x);
        if x >= p.valid {
            continue;
        }
        let vals: [S::f32s; NV] = core::array::from_fn(|v| match p.epilogue {
            Epilogue::Bias { relu: true } => simd.max_f32s(acc[v], zero),
            _ => acc[v],
        });
        match p.up {
            None => store::<S, NV>(simd, p, c, (y * p.valid + x) * p.ldc + p.off + j0, &vals, cols),
            Some(up) => {
                let (r0, r1) = up.rows[y];
                let (c0, c1) = up.cols[x];
                for dy in r0 as usize - up.row_base..r1 as usize - up.row_base {
                    for dx in c0 as usize..c1 as usize {
                        store::<S, NV>(simd, p, c, (dy * up.width + dx) * p.ldc + p.off + j0, &vals, cols);
                    }
                }
            }
        }
    }
}

/// One row's `cols` values (in `NV` vectors) into `c[at..]`, added to what is there for
/// [`Epilogue::Add`].
#[inline(always)]
fn store<S: Simd, const NV: usize>(simd: S, p: Shape<'_>, c: &mut [f32], at: usize, vals: &[S::f32s; NV], cols: usize) {
    put_row(simd, &mut c[at..at + cols], vals, p.epilogue == Epilogue::Add);
}

/// A row's values (whole vectors; the last one's lanes past `row.len()` dropped) into `row`,
/// added to what it holds when `add`.
#[inline(always)]
fn put_row<S: Simd>(simd: S, row: &mut [f32], vals: &[S::f32s], add: bool) {
    let l = S::F32_LANES;
    let cols = row.len();
    for (v, &val) in vals.iter().enumerate() {
        let lo = v * l;
        if lo >= cols {
            break;
        }
        let dst = &mut row[lo..(lo + l).min(cols)];
        if dst.len() == l {
            let (h, _) = S::as_mut_simd_f32s(dst);
            h[0] = if add { simd.add_f32s(val, h[0]) } else { val };
        } else {
            let val = if add { simd.add_f32s(val, simd.partial_load_f32s(dst)) } else { val };
            simd.partial_store_f32s(dst, val);
        }
    }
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
        for &(m, k, n, lda) in &[(120, 48, 24, 16), (3, 9, 4, 3), (64, 30, 7, 10), (7, 4, 1100, 4)] {
            let a: Vec<f32> = (0..(m - 1) * lda + k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let b: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let before: Vec<f32> = (0..m * n).map(|i| (i % 13) as f32 - 6.0).collect();
            let mut c = before.clone();
            gemm_add(m, &a, lda, &Panel::new(&b, k, n), 0, k, &mut c, n);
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
        for &(m, k, n, lda, ldc) in &[(37, 29, 11, 31, 16), (300, 270, 32, 270, 32), (29, 33, 24, 33, 24), (26, 17, 48, 20, 50), (13, 8, 64, 8, 64), (25, 12, 17, 12, 17), (4, 3, 2, 5, 7), (64, 9, 24, 12, 72), (1, 1, 1, 1, 1), (500, 6, 4, 6, 9), (700, 40, 4, 40, 4), (3, 200, 30, 200, 30)] {
            let a: Vec<f32> = (0..(m - 1) * lda + k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let b: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let mut c = vec![f32::NAN; (m - 1) * ldc + n + 3];
            gemm(m, &a, lda, &Panel::new(&b, k, n), 0, k, &mut c, ldc);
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

    /// Rows `p0 .. p0 + k` of a taller panel (the convolutions' kernel rows): the same as a panel
    /// of those rows alone, and as the triple loop.
    #[test]
    fn takes_a_band_of_the_panels_rows() {
        let (m, kt, n) = (31, 27, 40);
        let b: Vec<f32> = (0..kt * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
        let whole = Panel::new(&b, kt, n);
        for (p0, k) in [(0, 9), (9, 9), (18, 9), (5, 1)] {
            let a: Vec<f32> = (0..m * k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let band = Panel::new(&b[p0 * n..(p0 + k) * n], k, n);
            let (mut c1, mut c2) = (vec![0.0; m * n], vec![0.0; m * n]);
            gemm(m, &a, k, &whole, p0, k, &mut c1, n);
            gemm(m, &a, k, &band, 0, k, &mut c2, n);
            assert_eq!(c1, c2, "band {p0}+{k}");
            let want = naive(m, k, n, &a, k, &b[p0 * n..(p0 + k) * n]);
            for (g, w) in c1.iter().zip(&want) {
                assert!((*g as f64 - w).abs() <= 1e-5 * (1.0 + w.abs()) * (k as f64).sqrt(), "band {p0}+{k}: {g} vs {w}");
            }
        }
    }

    /// The row map and the fused bias + ReLU, by hand: a 2-row "image" of 3 valid pixels and one
    /// pad pixel per row (period 4), two runs of k = 1 per row (segments 0 and 1 over a sliding
    /// window of stride 1), 2 output channels written at channel 1 of a 4-channel destination.
    #[test]
    fn row_map_and_bias_by_hand() {
        // Row i's inputs are (a[i], a[i + 1]); B = [[1, 2], [10, 20]], bias (0.5, -100).
        let a: Vec<f32> = (0..9).map(|i| i as f32).collect();
        let b = Panel::new(&[1.0, 2.0, 10.0, 20.0], 2, 2).with_bias(&[0.5, -100.0]);
        let mut c = vec![-7.0f32; 6 * 4];
        let m = 7; // rows 0..7: pixels (0,0) (0,1) (0,2) pad (1,0) (1,1) (1,2)
        product(m, Lhs { a: &a, lda: 1, segments: &[0, 1], k: 1 }, &b, 0, Out { c: &mut c, ldc: 4, off: 1, period: 4, valid: 3, up: None }, Epilogue::Bias { relu: true });
        let want_row = |i: usize| {
            let (x0, x1) = (i as f32, i as f32 + 1.0);
            [(x0 + 10.0 * x1 + 0.5).max(0.0), (2.0 * x0 + 20.0 * x1 - 100.0).max(0.0)]
        };
        for (px, i) in [0, 1, 2, 4, 5, 6].into_iter().enumerate() {
            let got = &c[px * 4..px * 4 + 4];
            let w = want_row(i);
            assert_eq!(got, &[-7.0, w[0], w[1], -7.0], "pixel {px} (row {i})");
        }
        // Row 6 (x0 = 6): 6 + 70 + 0.5 = 76.5 and 12 + 140 − 100 = 52; row 0: 10.5 and 0 (ReLU).
        assert_eq!(&c[1..3], &[10.5, 0.0]);
        assert_eq!(&c[5 * 4 + 1..5 * 4 + 3], &[76.5, 52.0]);
    }

    /// The SIMD levels this machine runs: the scalar fallback always, AVX2 + FMA and AVX-512
    /// where present.
    #[cfg(target_arch = "x86_64")]
    fn simd_levels() -> Vec<&'static str> {
        let mut levels = vec!["scalar"];
        if pulp::x86::V3::try_new().is_some() {
            levels.push("avx2");
        }
        if pulp::x86::V4::try_new().is_some() {
            levels.push("avx512");
        }
        levels
    }

    /// Every SIMD level this machine has — the scalar fallback, AVX2 + FMA (8 lanes: 3-vector
    /// panels, 4- to 8-row blocks), AVX-512 (16 lanes) — against the triple loop, with the bias,
    /// the ReLU, the pad-dropping row map and an up-sampled store, for column counts across the
    /// lane boundaries: a CI machine without AVX-512 runs the AVX2 kernel, which the dispatch
    /// alone would never test here.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn every_simd_level_equals_the_triple_loop() {
        use pulp::Simd;
        for &(rows, period, valid, k, n) in &[(3, 9, 7, 13, 24), (4, 6, 6, 5, 7), (2, 11, 10, 40, 48), (5, 4, 3, 3, 33), (1, 13, 13, 17, 64), (3, 5, 5, 8, 4), (7, 7, 7, 32, 32), (2, 9, 8, 20, 29), (3, 5, 5, 70, 32)] {
            let m = (rows - 1) * period + valid;
            let a: Vec<f32> = (0..m * k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let bw: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let bias: Vec<f32> = (0..n).map(|j| j as f32 * 0.1 - 1.0).collect();
            let panel = Panel::new(&bw, k, n).with_bias(&bias);
            let want = naive(m, k, n, &a, k, &bw);
            // Each output row doubled in both directions (a ×2 nearest up-sampling).
            let up_rows: Vec<(u32, u32)> = (0..rows as u32).map(|y| (2 * y, 2 * y + 2)).collect();
            let up_cols: Vec<(u32, u32)> = (0..valid as u32).map(|x| (2 * x, 2 * x + 2)).collect();
            let (ldc, off) = (n + 3, 2);
            let run = |level: &str, up: bool, c: &mut Vec<f32>| {
                let out = Out { c, ldc, off, period, valid, up: up.then_some(Up { rows: &up_rows, row_base: 0, cols: &up_cols, width: 2 * valid }) };
                let p = Product::new(m, Lhs { a: &a, lda: k, segments: &[0], k }, &panel, 0, out, Epilogue::Bias { relu: true }).expect("work to do");
                match level {
                    "scalar" => Simd::vectorize(pulp::Scalar, p),
                    "avx2" => Simd::vectorize(pulp::x86::V3::try_new().expect("checked"), p),
                    _ => Simd::vectorize(pulp::x86::V4::try_new().expect("checked"), p),
                }
            };
            for level in simd_levels() {
                for up in [false, true] {
                    let scale = if up { 2 } else { 1 };
                    let mut c = vec![-9.0f32; rows * scale * valid * scale * ldc];
                    run(level, up, &mut c);
                    for i in 0..m {
                        let (y, x) = (i / period, i % period);
                        if x >= valid {
                            continue;
                        }
                        for (dy, dx) in [(0, 0), (0, 1), (1, 0), (1, 1)].into_iter().take(if up { 4 } else { 1 }) {
                            let px = (y * scale + dy) * valid * scale + x * scale + dx;
                            for j in 0..n {
                                let w = (want[i * n + j] + bias[j] as f64).max(0.0);
                                let g = c[px * ldc + off + j] as f64;
                                assert!((g - w).abs() <= 1e-5 * (1.0 + w.abs()) * (k as f64).sqrt(), "{level} up {up} ({rows},{period},{valid},{k},{n}) row {i} col {j}: {g} vs {w}");
                            }
                            assert_eq!(&c[px * ldc..px * ldc + off], &[-9.0, -9.0], "{level}: channels before the slice written");
                            assert_eq!(c[px * ldc + off + n], -9.0, "{level}: a channel after the slice written");
                        }
                    }
                }
            }
        }
    }
    /// The scatter-add at every SIMD level this machine has against the triple loop: rows added,
    /// with the bias, into the accumulator rows their indices name — repeated indices (each
    /// addition in turn), rows never named left as they were, the padding past `n` of each
    /// accumulator row untouched — for widths across the lane boundaries (1, 2, 3 and 4 vectors
    /// of both widths, two panels past 4), a remainder of rows after the whole blocks, and K = 0
    /// (the bias alone).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn scatter_add_equals_the_triple_loop_at_every_simd_level() {
        use pulp::Simd;
        for &(m, k, n) in &[(7, 32, 32), (10, 32, 32), (5, 9, 7), (13, 20, 29), (8, 5, 48), (11, 17, 72), (4, 3, 40), (3, 0, 12), (1, 32, 32), (26, 7, 16)] {
            let lda = k + 2;
            let a: Vec<f32> = (0..m * lda).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let bw: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let bias: Vec<f32> = (0..n).map(|j| j as f32 * 0.1 - 1.0).collect();
            let panel = Panel::new(&bw, k, n).with_bias(&bias);
            let prod = naive(m, k, n, &a, lda, &bw);
            // Rows 0..m into 5 accumulator rows, some named twice or more, row 3 never.
            let rows: Vec<u32> = (0..m).map(|i| [0u32, 2, 4, 1, 2, 0, 4][i % 7]).collect();
            let ldacc = n + 3;
            let before: Vec<f32> = (0..5 * ldacc).map(|i| (i % 11) as f32 - 5.0).collect();
            let mut want: Vec<f64> = before.iter().map(|&v| v as f64).collect();
            for (i, &r) in rows.iter().enumerate() {
                for j in 0..n {
                    want[r as usize * ldacc + j] += prod[i * n + j] + bias[j] as f64;
                }
            }
            for level in simd_levels() {
                let mut acc = before.clone();
                let p = ScatterAdd { src: Src { a: &a, lda, k, b: &panel.data, ldb: panel.ld, bias: &panel.bias }, n, rows: &rows, acc: &mut acc, ldacc };
                match level {
                    "scalar" => Simd::vectorize(pulp::Scalar, p),
                    "avx2" => Simd::vectorize(pulp::x86::V3::try_new().expect("checked"), p),
                    _ => Simd::vectorize(pulp::x86::V4::try_new().expect("checked"), p),
                }
                for (i, (&g, &w)) in acc.iter().zip(&want).enumerate() {
                    if i % ldacc >= n || i / ldacc == 3 {
                        assert_eq!(g, before[i], "{level} ({m},{k},{n}): [{i}] outside the rows' columns changed");
                    } else {
                        assert!((g as f64 - w).abs() <= 1e-5 * (1.0 + w.abs()) * ((k + 1) as f64).sqrt(), "{level} ({m},{k},{n}): [{i}] {g} vs {w}");
                    }
                }
            }
            // The dispatched entry point: the same sums.
            let mut acc = before.clone();
            product_scatter_add(&a, lda, &panel, &rows, &mut acc, ldacc);
            for (i, (&g, &w)) in acc.iter().zip(&want).enumerate() {
                assert!((g as f64 - w).abs() <= 1e-5 * (1.0 + w.abs()) * ((k + 1) as f64).sqrt(), "dispatched ({m},{k},{n}): [{i}] {g} vs {w}");
            }
        }
    }

    /// Times the AVX2 kernel's register-block shapes on 3×3 convolutions' products and prints
    /// their GFLOP/s (`cargo test --release --workspace kernel_shapes -- --ignored --nocapture`;
    /// ignored: a timing, run by hand), checking that every shape computes the same product
    /// as the dispatched one (the same sums in the same order: equal bit for bit).
    #[test]
    #[ignore]
    fn kernel_shapes_timing() {
        struct K<'a, const MR: usize, const NV: usize> {
            p: Shape<'a>,
            c: &'a mut [f32],
        }
        impl<const MR: usize, const NV: usize> WithSimd for K<'_, MR, NV> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                let l = S::F32_LANES;
                let mut j0 = 0;
                while j0 < self.p.n {
                    rows::<S, MR, NV>(simd, self.p, self.c, j0, (self.p.n - j0).min(NV * l), 0, self.p.m);
                    j0 += NV * l;
                }
            }
        }
        let Some(v3) = pulp::x86::V3::try_new() else { return };
        for &(cin, n, w) in &[(44usize, 24usize, 202usize), (32, 32, 102), (32, 48, 102), (48, 64, 52), (96, 96, 66)] {
            let rows_ = (128 * 1024 / (w * cin)).max(1);
            let k = 3 * cin;
            let m = rows_ * w;
            let a: Vec<f32> = (0..(rows_ + 2) * w * cin + 3 * cin).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let bw: Vec<f32> = (0..3 * k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let panel = Panel::new(&bw, 3 * k, n);
            let segs = [0, w * cin, 2 * w * cin];
            let mut c = vec![0.0f32; m * n];
            let mut want = vec![0.0f32; m * n];
            product(m, Lhs { a: &a, lda: cin, segments: &segs, k }, &panel, 0, Out { c: &mut want, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: true });
            let flops = 2.0 * (m * 3 * k * n) as f64;
            macro_rules! time {
                ($mr:literal, $nv:literal) => {{
                    let mut best = f64::INFINITY;
                    for _ in 0..30 {
                        let Product { shape, c: cc } = Product::new(m, Lhs { a: &a, lda: cin, segments: &segs, k }, &panel, 0, Out { c: &mut c, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: true }).unwrap();
                        let t = std::time::Instant::now();
                        Simd::vectorize(v3, K::<$mr, $nv> { p: shape, c: cc });
                        best = best.min(t.elapsed().as_secs_f64());
                    }
                    assert!(c == want, "cin {cin} n {n}: the {}x{} blocks differ from the dispatched product", $mr, $nv);
                    c.fill(0.0);
                    println!("cin {cin} n {n}: {}x{}: {:.1} GFLOP/s", $mr, $nv, flops / best * 1e-9);
                }};
            }
            if n % 16 == 0 {
                time!(6, 2);
                time!(5, 2);
                time!(4, 2);
                time!(3, 2);
            }
            if n % 24 == 0 {
                time!(4, 3);
                time!(3, 3);
            }
            if n % 32 == 0 {
                time!(2, 4);
            }
            let mut best = f64::INFINITY;
            for _ in 0..30 {
                let t = std::time::Instant::now();
                product(m, Lhs { a: &a, lda: cin, segments: &segs, k }, &panel, 0, Out { c: &mut c, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: true });
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("cin {cin} n {n}: as dispatched: {:.1} GFLOP/s", flops / best * 1e-9);
        }
        // The trajectory header's first linear layer: 16 ROIs, 2304 → 256.
        for &(m, k, n) in &[(16usize, 2304usize, 256usize), (64, 2304, 256), (2048, 32, 32), (2048, 7, 32)] {
            let a: Vec<f32> = (0..m * k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let bw: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let panel = Panel::new(&bw, k, n);
            let mut c = vec![0.0f32; m * n];
            let mut best = f64::INFINITY;
            for _ in 0..30 {
                let t = std::time::Instant::now();
                product(m, Lhs { a: &a, lda: k, segments: &[0], k }, &panel, 0, Out { c: &mut c, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: true });
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("linear {m} x {k} -> {n}: {:.3} ms, {:.1} GFLOP/s", best * 1e3, 2.0 * (m * k * n) as f64 / best * 1e-9);
        }
        // The radar module's folded products: a band's run of one sweep's slots, 32 → 32.
        for &(m, k, n) in &[(108usize, 32usize, 32usize), (2048, 32, 32)] {
            let a: Vec<f32> = (0..m * k).map(|i| ((i * 7919) % 113) as f32 / 56.0 - 1.0).collect();
            let bw: Vec<f32> = (0..k * n).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            let panel = Panel::new(&bw, k, n);
            let (mut c, mut want) = (vec![0.0f32; m * n], vec![0.0f32; m * n]);
            product(m, Lhs { a: &a, lda: k, segments: &[0], k }, &panel, 0, Out { c: &mut want, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: false });
            let flops = 2.0 * (m * k * n) as f64;
            macro_rules! time {
                ($mr:literal, $nv:literal) => {{
                    let mut best = f64::INFINITY;
                    for _ in 0..200 {
                        let Product { shape, c: cc } = Product::new(m, Lhs { a: &a, lda: k, segments: &[0], k }, &panel, 0, Out { c: &mut c, ldc: n, off: 0, period: m, valid: m, up: None }, Epilogue::Bias { relu: false }).unwrap();
                        let t = std::time::Instant::now();
                        Simd::vectorize(v3, K::<$mr, $nv> { p: shape, c: cc });
                        best = best.min(t.elapsed().as_secs_f64());
                    }
                    assert!(c == want, "linear {m} x {k} -> {n}: the {}x{} blocks differ from the dispatched product", $mr, $nv);
                    println!("linear {m} x {k} -> {n}: {}x{}: {:.1} GFLOP/s", $mr, $nv, flops / best * 1e-9);
                }};
            }
            time!(6, 2);
            time!(4, 2);
            time!(3, 4);
            time!(2, 4);
            time!(4, 4);
            // The same rows added into accumulator rows (one per row, as K = 1 associates).
            let rows: Vec<u32> = (0..m as u32).map(|i| (i * 7) % m as u32).collect();
            let mut acc = vec![0.0f32; m * n];
            let mut best = f64::INFINITY;
            for _ in 0..200 {
                let t = std::time::Instant::now();
                product_scatter_add(&a, k, &panel, &rows, &mut acc, n);
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("linear {m} x {k} -> {n}: scatter-add as dispatched: {:.1} GFLOP/s", flops / best * 1e-9);
        }
    }
}
