//! The trajectory header of [`crate::model::network::LiRaNet::trajectories`] on channels-last
//! features: rotated ROI crops by bilinear sampling (burn-flex's `grid_sample_2d` arithmetic:
//! align_corners false, zero padding, f64 weights), the two strided convolutions on all crops at
//! once, and the two linear layers as gemms, the first with its rows permuted once from burn's
//! channels-first flattening to the channels-last one.

use rayon::prelude::*;

use super::conv::{with_thread_kept, Act, ConvLayer, Kept, View};
use super::gemm::{product, Epilogue, Lhs, Out, Panel};
use crate::model::roi::{GridExtent, Roi};

thread_local! {
    /// Each thread's crop `[S, S, c]` and first convolution's output, kept between crops and runs.
    static CROP: std::cell::RefCell<(Vec<f32>, Vec<f32>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// A linear layer `y = x·W + b` (`W` row-major `[in, out]`, burn's layout).
#[derive(Debug, Clone)]
pub(crate) struct Dense {
    pub(crate) w: Vec<f32>,
    pub(crate) b: Vec<f32>,
    pub(crate) d_in: usize,
    pub(crate) d_out: usize,
    /// `w` laid out for the gemm.
    panel: Panel,
    /// For a large layer, its columns in bands (each with its bias), one per thread: a product
    /// with few rows (the header's first linear layer on a frame's ROIs: 16 × 2304 → 256) is
    /// bound by streaming its 2.4 MB of weights, which two threads split. Empty otherwise.
    bands: Vec<(usize, Panel)>,
    /// The bands' outputs, kept from one call to the next.
    parts: Kept<Vec<Vec<f32>>>,
}

/// Weights (`d_in · d_out`) from which a layer's columns are split into bands.
const BANDED_WEIGHTS: usize = 256 * 1024;

impl Dense {
    /// From burn's module (`None` when the values cannot be read back).
    pub(crate) fn from_burn(l: &burn::nn::Linear) -> Option<Dense> {
        let [d_in, d_out] = l.weight.val().dims();
        let b = match &l.bias {
            Some(b) => super::floats(b.val())?,
            None => vec![0.0; d_out],
        };
        Some(Dense::new(super::floats(l.weight.val())?, b, d_in, d_out))
    }

    /// From its weights `w` (row-major `[d_in, d_out]`) and bias `b` (`[d_out]`).
    pub(crate) fn new(w: Vec<f32>, b: Vec<f32>, d_in: usize, d_out: usize) -> Dense {
        assert_eq!((w.len(), b.len()), (d_in * d_out, d_out), "linear {d_in} → {d_out}: weights of {}, bias of {}", w.len(), b.len());
        let panel = Panel::new(&w, d_in, d_out).with_bias(&b);
        let parts = if d_in * d_out >= BANDED_WEIGHTS && d_out >= 96 { 2 } else { 1 };
        // Band edges on whole 48-column groups (3 AVX2 vectors, 3 AVX-512 ones).
        let per = d_out.div_ceil(parts).next_multiple_of(48);
        let bands = if parts > 1 {
            (0..d_out)
                .step_by(per)
                .map(|j0| {
                    let j1 = (j0 + per).min(d_out);
                    let cols: Vec<f32> = w.chunks_exact(d_out).flat_map(|row| row[j0..j1].iter().copied()).collect();
                    (j0, Panel::new(&cols, d_in, j1 - j0).with_bias(&b[j0..j1]))
                })
                .collect()
        } else {
            Vec::new()
        };
        Dense { w, b, d_in, d_out, panel, bands, parts: Default::default() }
    }

    /// The weights and bias laid out for the gemm.
    pub(crate) fn panel(&self) -> &Panel {
        &self.panel
    }

    /// `x` `[n, d_in]` → `[n, d_out]`, ReLU applied when `relu`.
    pub(crate) fn forward(&self, x: &[f32], n: usize, relu: bool) -> Vec<f32> {
        let mut y = Vec::new();
        self.forward_into(x, n, relu, &mut y);
        y
    }

    /// [`Dense::forward`] into `y` (resized to `[n, d_out]`; its capacity only grows, to powers
    /// of two, so that a buffer kept across frames of varying `n` is rarely reallocated).
    pub(crate) fn forward_into(&self, x: &[f32], n: usize, relu: bool, y: &mut Vec<f32>) {
        super::conv::fit(y, n * self.d_out);
        self.forward_to(x, n, relu, y);
    }

    /// [`Dense::forward`] into the slice `y`, exactly `[n, d_out]`.
    pub(crate) fn forward_to(&self, x: &[f32], n: usize, relu: bool, y: &mut [f32]) {
        assert_eq!(y.len(), n * self.d_out, "linear: output of {} for {n} × {}", y.len(), self.d_out);
        if !self.bands.is_empty() && n >= 2 && rayon::current_num_threads() > 1 {
            // Each band on its own thread into a buffer of its own (kept across calls), then
            // into its columns of `y`.
            let mut parts = self.parts.take();
            parts.resize_with(self.bands.len(), Vec::new);
            parts.par_iter_mut().zip(&self.bands).for_each(|(part, (_, band))| {
                super::conv::fit(part, n * band.n);
                let out = Out { c: &mut part[..n * band.n], ldc: band.n, off: 0, period: n, valid: n, up: None };
                product(n, Lhs { a: x, lda: self.d_in, segments: &[0], k: self.d_in }, band, 0, out, Epilogue::Bias { relu });
            });
            for (part, (j0, band)) in parts.iter().zip(&self.bands) {
                for (row, src) in y.chunks_exact_mut(self.d_out).zip(part[..n * band.n].chunks_exact(band.n)) {
                    row[*j0..*j0 + band.n].copy_from_slice(src);
                }
            }
            self.parts.put(parts);
            return;
        }
        let out = Out { c: y, ldc: self.d_out, off: 0, period: n.max(1), valid: n.max(1), up: None };
        product(n, Lhs { a: x, lda: self.d_in, segments: &[0], k: self.d_in }, &self.panel, 0, out, Epilogue::Bias { relu });
    }
}

/// The header's weights in the native layout.
#[derive(Debug, Clone)]
pub struct NativeHeader {
    pub(crate) c1: ConvLayer,
    pub(crate) c2: ConvLayer,
    /// First linear layer, rows in channels-last flattening order of `c2`'s output.
    pub(crate) fc: Dense,
    pub(crate) out: Dense,
    /// MultiPath anchors `[modes, T, 2]`.
    pub(crate) anchors: Option<Vec<f32>>,
    pub(crate) modes: usize,
    pub(crate) waypoints: usize,
    pub(crate) roi_size_m: f64,
    pub(crate) roi_samples: usize,
    /// [`Self::forward`]'s buffers, kept from one run to the next.
    pub(crate) kept: Kept<(Vec<f32>, Vec<f32>, Vec<f32>)>,
}

/// One ROI's bilinear crop ([`NativeHeader::crop_into`]): the sample points and corner weights
/// in f64 as burn-flex computes them, each sample's four corners blended in SIMD in f32.
struct Crop<'a> {
    features: &'a Act,
    extent: GridExtent,
    r: Roi,
    s: usize,
    size: f64,
    out: &'a mut [f32],
}

impl pulp::WithSimd for Crop<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let Crop { features, extent, r, s, size, out } = self;
        let (c, hi, wi) = (features.c, features.h, features.w);
        let step = size / s as f64;
        let (cs, sn) = (r.yaw.cos(), r.yaw.sin());
        for (i, dst) in out.chunks_exact_mut(s * c).enumerate() {
            let v = -size / 2.0 + (i as f64 + 0.5) * step;
            for (j, d) in dst.chunks_exact_mut(c).enumerate() {
                let u = -size / 2.0 + (j as f64 + 0.5) * step;
                let x = r.x + cs * u - sn * v;
                let y = r.y + sn * u + cs * v;
                // The normalised grid as burn gets it (f32), then burn-flex's sample position
                // and weights in f64.
                let gx = (2.0 * (x - extent.x_min) / (extent.x_max - extent.x_min) - 1.0) as f32 as f64;
                let gy = (2.0 * (y - extent.y_min) / (extent.y_max - extent.y_min) - 1.0) as f32 as f64;
                let px = (gx + 1.0) * (wi as f64) / 2.0 - 0.5;
                let py = (gy + 1.0) * (hi as f64) / 2.0 - 0.5;
                d.fill(0.0);
                if !px.is_finite() || !py.is_finite() {
                    continue;
                }
                let (x0, y0) = (px.floor() as i64, py.floor() as i64);
                let (xf, yf) = (px - px.floor(), py - py.floor());
                let corners = [(x0, y0, (1.0 - xf) * (1.0 - yf)), (x0, y0 + 1, (1.0 - xf) * yf), (x0 + 1, y0, xf * (1.0 - yf)), (x0 + 1, y0 + 1, xf * yf)];
                for (xi, yi, wgt) in corners {
                    if xi >= 0 && xi < wi as i64 && yi >= 0 && yi < hi as i64 {
                        let at = (yi as usize * wi + xi as usize) * c;
                        let src = &features.data[at..at + c];
                        let wv = simd.splat_f32s(wgt as f32);
                        let (dv, dt) = S::as_mut_simd_f32s(d);
                        let (sv, st) = S::as_simd_f32s(src);
                        for (o, &f) in dv.iter_mut().zip(sv) {
                            *o = simd.mul_add_f32s(wv, f, *o);
                        }
                        for (o, &f) in dt.iter_mut().zip(st) {
                            *o += wgt as f32 * f;
                        }
                    }
                }
            }
        }
    }
}

/// The header's outputs, burn's layouts: waypoints `[N, modes, T, 4]` (x, y, ln σx, ln σy),
/// mode logits `[N, modes]`.
#[derive(Debug, Clone, PartialEq)]
pub struct HeaderOutput {
    /// `[N, modes, T, 4]`.
    pub waypoints: Vec<f32>,
    /// `[N, modes]`.
    pub mode_logits: Vec<f32>,
}

impl NativeHeader {
    /// Reorders burn's first linear layer (rows flattened `[c, h, w]`) to the channels-last
    /// flattening `[h, w, c]` of a `[h, w, c]` input.
    pub(crate) fn permute_fc_rows(w: &[f32], d_out: usize, c: usize, h: usize, wd: usize) -> Vec<f32> {
        let mut out = vec![0.0; w.len()];
        for ch in 0..c {
            for y in 0..h {
                for x in 0..wd {
                    let src = (ch * h + y) * wd + x;
                    let dst = (y * wd + x) * c + ch;
                    out[dst * d_out..(dst + 1) * d_out].copy_from_slice(&w[src * d_out..(src + 1) * d_out]);
                }
            }
        }
        out
    }

    /// The crop of `r` from `features` (`[h, w, c]`, covering `extent`) into `out` (`[S, S, c]`).
    fn crop_into(&self, features: &Act, extent: GridExtent, r: Roi, out: &mut [f32]) {
        let (s, c) = (self.roi_samples, features.c);
        if c == 0 || s == 0 {
            return;
        }
        pulp::Arch::new().dispatch(Crop { features, extent, r, s, size: self.roi_size_m, out });
    }

    /// The header on `rois` of `features` (the dense path's `[h, w, F]` output over `extent`).
    pub fn forward(&self, features: &Act, extent: GridExtent, rois: &[Roi]) -> HeaderOutput {
        let n = rois.len();
        if n == 0 {
            return HeaderOutput { waypoints: Vec::new(), mode_logits: Vec::new() };
        }
        let (s, c) = (self.roi_samples, features.c);
        let (h1, w1) = self.c1.out_hw(s, s);
        let (h2, w2) = self.c2.out_hw(h1, w1);
        let per = h2 * w2 * self.c2.cout;
        // The convolutions' outputs, the stack and its first activation, kept from one run to
        // the next (their gap rows are zeroed here: a kept buffer holds the last run's values).
        let (mut flat, mut stack, mut a1) = self.kept.take();
        super::conv::fit(&mut flat, n * per);
        // Two 3×3 stride-2 convolutions of an odd-sized crop with an odd-sized output (the
        // presets' 21 × 21 → 11 × 11 → 6 × 6): the crops stacked into one image, a zero row
        // between each two, give each crop's output exactly, one convolution over them all (each
        // crop's 11 rows split again across the threads cost more than they gave, and one crop
        // a task left products too small to run fast). Output row `k·h + j` of a stack of crops
        // `P = S + 1` rows apart (`S` odd, `h = P / 2`) reads stack rows `k·P + 2j − 1 ..= k·P +
        // 2j + 1`: crop k's rows `2j − 1 ..= 2j + 1`, its row −1 and row S the zero rows around
        // it, as its own padding. The first convolution's output goes to rows `h₁ + 1` apart with
        // a zero row after each crop's, the second's `[n·h₂, w₂, c]` is `flat` as it is.
        let s2p1 = |l: &ConvLayer| (l.k, l.stride, l.pad) == (3, 2, 1);
        // (`2·h₁ = S + 1` and `2·h₂ = h₁ + 1` hold exactly when `S` and `h₁` are odd.)
        if s2p1(&self.c1) && s2p1(&self.c2) && h1 * 2 == s + 1 && h2 * 2 == h1 + 1 {
            let (p0, p1) = (s + 1, h1 + 1);
            super::conv::fit(&mut stack, (n * p0 - 1) * s * c);
            stack.par_chunks_mut(p0 * s * c).zip(rois.par_iter()).for_each(|(dst, &r)| {
                let (crop, gap) = dst.split_at_mut(s * s * c);
                self.crop_into(features, extent, r, crop);
                gap.fill(0.0);
            });
            let x = View { data: &stack, h: n * p0 - 1, w: s, stride: c, off: 0, c };
            let rows: Vec<u32> = (0..n).flat_map(|k| (0..h1).map(move |j| (k * p1 + j) as u32)).collect();
            let c1 = self.c1.cout;
            super::conv::fit(&mut a1, (n * p1 - 1) * w1 * c1);
            for gap in a1.chunks_mut(p1 * w1 * c1).filter_map(|crop| crop.get_mut(h1 * w1 * c1..)) {
                gap.fill(0.0);
            }
            self.c1.forward_into_rows(x, &mut a1, c1, 0, true, &rows);
            let a = View { data: &a1, h: n * p1 - 1, w: w1, stride: c1, off: 0, c: c1 };
            self.c2.forward_into(a, &mut flat, self.c2.cout, 0, true);
        } else {
            self.crops_one_by_one(features, extent, rois, &mut flat);
        }
        let out = self.finish(&flat, n);
        self.kept.put((flat, stack, a1));
        out
    }

    /// The crops and both convolutions crop by crop, in parallel, into `flat` (`[n, h₂·w₂·c₂]`):
    /// each crop its own zero padding, in buffers each thread keeps from one crop and one run to
    /// the next.
    fn crops_one_by_one(&self, features: &Act, extent: GridExtent, rois: &[Roi], flat: &mut [f32]) {
        let (s, c) = (self.roi_samples, features.c);
        let (h1, w1) = self.c1.out_hw(s, s);
        let (h2, w2) = self.c2.out_hw(h1, w1);
        let per = h2 * w2 * self.c2.cout;
        flat.par_chunks_mut(per).zip(rois.par_iter()).for_each(|(dst, &r)| {
            with_thread_kept(&CROP, |(crop, a1)| {
                super::conv::fit(crop, s * s * c);
                super::conv::fit(a1, h1 * w1 * self.c1.cout);
                self.crop_into(features, extent, r, crop);
                let x = View { data: crop, h: s, w: s, stride: c, off: 0, c };
                // Each crop's convolutions on its own thread (the crops are the parallel
                // tasks; an 11-row convolution split again across the threads cost more).
                self.c1.forward_into_here(x, a1, self.c1.cout, 0, true);
                let a = View { data: a1, h: h1, w: w1, stride: self.c1.cout, off: 0, c: self.c1.cout };
                self.c2.forward_into_here(a, dst, self.c2.cout, 0, true);
            });
        });
    }

    /// The linear layers on the convolutions' outputs `flat` (`[n, h₂·w₂·c₂]`), then the
    /// outputs in burn's layouts.
    fn finish(&self, flat: &[f32], n: usize) -> HeaderOutput {
        let (m, t) = (self.modes, self.waypoints);
        let hidden = self.fc.forward(flat, n, true);
        let out = self.out.forward(&hidden, n, false); // [N, m·(4T + 1)]
        let row = m * (4 * t + 1);
        let mut waypoints = Vec::with_capacity(n * m * t * 4);
        let mut mode_logits = Vec::with_capacity(n * m);
        for r in out.chunks_exact(row) {
            let wp = &r[..m * t * 4];
            match &self.anchors {
                Some(a) => {
                    for (k, q) in wp.chunks_exact(4).enumerate() {
                        waypoints.extend_from_slice(&[q[0] + a[2 * k], q[1] + a[2 * k + 1], q[2], q[3]]);
                    }
                }
                None => waypoints.extend_from_slice(wp),
            }
            mode_logits.extend_from_slice(&r[m * t * 4..]);
        }
        HeaderOutput { waypoints, mode_logits }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear layer large enough to be split into column bands equals the triple loop (in f64)
    /// with its bias and ReLU, split across two threads or not, for one row and for several;
    /// its bands cover the columns once.
    #[test]
    fn banded_linear_equals_the_triple_loop() {
        let (d_in, d_out) = (600, 500);
        let w: Vec<f32> = (0..d_in * d_out).map(|i| ((i * 7919) % 211) as f32 / 105.0 - 1.0).collect();
        let b: Vec<f32> = (0..d_out).map(|j| (j % 17) as f32 * 0.3 - 2.0).collect();
        let dense = Dense::new(w.clone(), b.clone(), d_in, d_out);
        assert!(dense.bands.len() >= 2, "{} bands", dense.bands.len());
        let covered: usize = dense.bands.iter().map(|(_, p)| p.n).sum();
        assert_eq!((dense.bands[0].0, covered), (0, d_out));
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        for n in [1, 5, 16] {
            let x: Vec<f32> = (0..n * d_in).map(|i| ((i * 104729) % 97) as f32 / 48.0 - 1.0).collect();
            for relu in [false, true] {
                let got = pool.install(|| dense.forward(&x, n, relu));
                let serial = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| dense.forward(&x, n, relu));
                for i in 0..n {
                    for j in 0..d_out {
                        let mut want = b[j] as f64 + (0..d_in).map(|p| x[i * d_in + p] as f64 * w[p * d_out + j] as f64).sum::<f64>();
                        if relu {
                            want = want.max(0.0);
                        }
                        let g = got[i * d_out + j] as f64;
                        assert!((g - want).abs() <= 1e-3 * (1.0 + want.abs()), "n {n} ({i}, {j}): {g} vs {want}");
                        assert!((serial[i * d_out + j] as f64 - want).abs() <= 1e-3 * (1.0 + want.abs()));
                    }
                }
            }
        }
    }
}
