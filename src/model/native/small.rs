//! Direct 3×3, stride-2, padding-1 convolutions of a few channels: the radar down-convolutions
//! (4 → 4 on the compact preset), which the gemm path ran at a fraction of its speed (its
//! register blocks are 16 output channels wide, and a 4-channel slab row is a short product).
//!
//! Each output row is summed a kernel tap at a time over whole rows of planar input (one
//! channel's padded row, contiguous), so the inner loop is a multiply-add over the row that the
//! compiler vectorises. The stride-2 reads are made contiguous by splitting each padded input
//! row into its even and odd columns.
//!
//! A stride-2 3×3 convolution of a 2× nearest up-sampling is a 2×2 convolution of the original
//! (output row `i` reads up-sampled rows `2i − 1, 2i, 2i + 1` = original rows `i − 1, i, i`), so
//! [`SmallConv::rows_into`] (`upsampled`) takes the radar module's output at its own size, with
//! the kernel folded (rows `1` and `2` summed, and columns alike), and never builds the
//! up-sampled input: 4 taps an output instead of 9.

use burn::nn::PaddingConfig2d;
use burn::nn::conv::Conv2d;

use super::conv::View;

thread_local! {
    /// Each thread's planar input rows, kept between calls.
    static PLANES: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The widest input or output the direct path takes (not `pub`: cbindgen would export it).
const MAX_CHANNELS: usize = 16;

/// A 3×3, stride-2, padding-1 convolution of at most [`MAX_CHANNELS`] channels in and out.
#[derive(Debug, Clone)]
pub struct SmallConv {
    cin: usize,
    cout: usize,
    /// Output channels padded to a kernel width (4, 8 or 16).
    lanes: usize,
    /// The 3×3 kernel for [`kernel`]: `[cin, 9, lanes]` (taps row-major), zero past `cout`.
    w_packed: Vec<f32>,
    /// The folded kernel alike: `[cin, 4, lanes]`.
    folded_packed: Vec<f32>,
    /// The bias, zero past `cout`: `[lanes]`.
    bias_packed: Vec<f32>,
}

impl SmallConv {
    /// From burn's module; `None` unless it is 3×3, stride 2, padding 1, without groups or
    /// dilation, with at most [`MAX_CHANNELS`] channels in and out.
    pub fn from_burn(conv: &Conv2d) -> Option<SmallConv> {
        let [cout, cin, kh, kw] = conv.weight.val().dims();
        let padded = matches!(conv.padding, PaddingConfig2d::Explicit(1, 1, 1, 1));
        if (kh, kw) != (3, 3) || conv.stride != [2, 2] || !padded || conv.groups != 1 || conv.dilation != [1, 1] || cin > MAX_CHANNELS || cout > MAX_CHANNELS {
            return None;
        }
        let w = super::floats(conv.weight.val())?;
        let bias = match &conv.bias {
            Some(b) => super::floats(b.val())?,
            None => vec![0.0; cout],
        };
        Some(Self::new(cin, cout, w, bias))
    }

    /// From `[cout, cin, 3, 3]` weights and `cout` biases.
    pub fn new(cin: usize, cout: usize, w: Vec<f32>, bias: Vec<f32>) -> SmallConv {
        assert_eq!(w.len(), cout * cin * 9, "small conv: {} weights for {cout} × {cin} × 3 × 3", w.len());
        assert_eq!(bias.len(), cout, "small conv: {} biases for {cout} outputs", bias.len());
        let folded = fold(&w, cout * cin);
        let lanes = [4, 8, 16].into_iter().find(|&l| l >= cout).expect("at most 16 output channels");
        let pack = |src: &[f32], taps: usize| {
            let mut out = vec![0.0; cin * taps * lanes];
            for co in 0..cout {
                for ci in 0..cin {
                    for t in 0..taps {
                        out[(ci * taps + t) * lanes + co] = src[(co * cin + ci) * taps + t];
                    }
                }
            }
            out
        };
        let (w_packed, folded_packed) = (pack(&w, 9), pack(&folded, 4));
        let mut bias_packed = bias;
        bias_packed.resize(lanes, 0.0);
        SmallConv { cin, cout, lanes, w_packed, folded_packed, bias_packed }
    }

    /// Output `[oh, ow]` of an `h × w` input.
    pub fn out_hw(h: usize, w: usize) -> (usize, usize) {
        (h.div_ceil(2), w.div_ceil(2))
    }

    /// The output size `[oh, ow]` of `x` (of its 2× up-sampling when `upsampled`).
    pub fn out_hw_of(x: View<'_>, upsampled: bool) -> (usize, usize) {
        if upsampled { (x.h, x.w) } else { Self::out_hw(x.h, x.w) }
    }

    /// The convolution of `x` into channels `off .. off + cout` of `dst` (`[oh, ow, ldc]`, other
    /// channels untouched), bias added and, when `relu`, ReLU applied; on the calling thread.
    /// (The whole output at once, for the tests; the network calls [`Self::rows_into`] a band
    /// of rows at a time.)
    #[cfg(test)]
    pub fn forward_into(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        let (oh, _) = Self::out_hw(x.h, x.w);
        self.rows_into(x, false, 0, oh, dst, ldc, off, relu);
    }

    /// `forward_into` of `x` nearest-up-sampled to `[2h, 2w]`, without building it:
    /// the output is `h × w` (the folded 2×2 kernel on `x` itself; see the module's text).
    #[cfg(test)]
    pub fn forward_upsampled_into(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        self.rows_into(x, true, 0, x.h, dst, ldc, off, relu);
    }

    /// Output rows `y0 .. y0 + r` of the convolution of `x` (of its 2× nearest up-sampling
    /// `[2h, 2w]` when `upsampled`, the output then `h × w`) into `rows`, those rows of the
    /// destination (`[r, ow, ldc]`): for computing them beside another layer's tile of the same
    /// rows ([`super::conv::ConvLayer::forward_into_then`]). Reads only the input rows they reach.
    #[allow(clippy::too_many_arguments)]
    pub fn rows_into(&self, x: View<'_>, upsampled: bool, y0: usize, r: usize, rows: &mut [f32], ldc: usize, off: usize, relu: bool) {
        let (oh, ow) = Self::out_hw_of(x, upsampled);
        assert_eq!(x.c, self.cin, "small conv: input has {} channels, the layer takes {}", x.c, self.cin);
        assert!(y0 + r <= oh, "small conv: rows {y0} + {r} of {oh}");
        assert!(off + self.cout <= ldc && rows.len() >= r * ow * ldc, "small conv: destination too small");
        if r * ow == 0 {
            return;
        }
        // Each plane row is `W8` (= ow rounded up to the kernel's [`V`] columns) columns and one
        // more wide, so the kernel's last column block reads zeros past the row's end.
        //
        // Up-sampled: local row `lr` is input row `y0 + lr − 1` (zeros above the input) of
        // channel `ci`, padded by one zero column on the left; local output row `i` at column `j`
        // reads local rows `i, i + 1` and columns `j, j + 1` (the folded kernel).
        //
        // Stride 2: local row `lr` is padded row `2·y0 + lr` = input row `2·y0 + lr − 1` (zeros
        // outside the input), split: even padded columns `2j` (j = 0 ..= ow, from 0) then odd
        // ones `2j + 1` (from `ev` = W8 + 1); padded column `q` is input column `q − 1`. Local
        // output row `i` reads local rows `2i + ky`; its column `j`'s taps kx = 0, 1, 2 read
        // even[j], odd[j], even[j + 1].
        let w8 = ow.next_multiple_of(V);
        let ev = w8 + 1;
        let (rows_per_out, row_len, np) = if upsampled { (1, w8 + 1, r + 1) } else { (2, ev + w8, 2 * r + 1) };
        let column = |xc: usize| match (upsampled, xc + 1) {
            (true, q) => q,
            (false, q) if q % 2 == 0 => q / 2,
            (false, q) => ev + q / 2,
        };
        const UP_TAPS: [(usize, usize); 4] = [(0, 0), (0, 1), (1, 0), (1, 1)];
        let stride_taps: [(usize, usize); 9] = std::array::from_fn(|t| (t / 3, [0, ev, 1][t % 3]));
        let (taps, weights): (&[(usize, usize)], _) = if upsampled { (&UP_TAPS, &self.folded_packed) } else { (&stride_taps, &self.w_packed) };
        PLANES.with_borrow_mut(|buf| {
            buf.clear();
            buf.resize(self.cin * np * row_len, 0.0);
            for lr in 0..np {
                let Some(y) = (rows_per_out * y0 + lr).checked_sub(1).filter(|&y| y < x.h) else { continue };
                for xc in 0..x.w {
                    let px = &x.data[(y * x.w + xc) * x.stride + x.off..][..self.cin];
                    for (ci, &v) in px.iter().enumerate() {
                        buf[(ci * np + lr) * row_len + column(xc)] = v;
                    }
                }
            }
            let k = Kernel { planes: buf, np, row_len, rows_per_out, taps, weights, bias: &self.bias_packed, cin: self.cin, cout: self.cout, r, ow, rows, ldc, off, relu };
            match self.lanes {
                4 => pulp::Arch::new().dispatch(Lanes::<4>(k)),
                8 => pulp::Arch::new().dispatch(Lanes::<8>(k)),
                _ => pulp::Arch::new().dispatch(Lanes::<16>(k)),
            }
        });
    }
}

/// `n` 3×3 kernels (`[n, 3, 3]`) folded for a 2× up-sampled input (`[n, 2, 2]`): folded row 0 =
/// kernel row 0, folded row 1 = kernel rows 1 + 2; columns alike.
fn fold(w: &[f32], n: usize) -> Vec<f32> {
    const FOLD: [&[usize]; 2] = [&[0], &[1, 2]];
    let mut folded = vec![0.0; n * 4];
    for o in 0..n {
        for (a, rows) in FOLD.iter().enumerate() {
            for (b, cols) in FOLD.iter().enumerate() {
                folded[o * 4 + a * 2 + b] = rows.iter().flat_map(|&ky| cols.iter().map(move |&kx| w[o * 9 + ky * 3 + kx])).sum();
            }
        }
    }
    folded
}

/// Output columns a kernel step computes.
const V: usize = 8;

/// One [`SmallConv::rows_into`] call: its planar input rows, its packed kernel and where the
/// output goes. Local output row `i`, column `j` is `bias + Σ_ci Σ_t weights[ci, t] ·
/// planes[ci][rows_per_out·i + taps[t].0][j + taps[t].1]`, stored into `rows` (`[r, ow, ldc]`,
/// channels `off ..`), ReLU'd when `relu`.
struct Kernel<'a> {
    planes: &'a [f32],
    np: usize,
    row_len: usize,
    rows_per_out: usize,
    taps: &'a [(usize, usize)],
    weights: &'a [f32],
    bias: &'a [f32],
    cin: usize,
    cout: usize,
    r: usize,
    ow: usize,
    rows: &'a mut [f32],
    ldc: usize,
    off: usize,
    relu: bool,
}

/// [`Kernel::run_n`] with `N` packed output channels, compiled for the SIMD level `pulp` finds
/// (the column blocks' multiply-adds vectorise).
struct Lanes<'a, const N: usize>(Kernel<'a>);

impl<const N: usize> pulp::WithSimd for Lanes<'_, N> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        self.0.run_n::<N>();
    }
}

impl Kernel<'_> {
    /// `N` output channels (the packed width) × [`V`] columns of sums held at once.
    #[inline(always)]
    fn run_n<const N: usize>(self) {
        let Kernel { r, ow, rows, ldc, off, relu, .. } = self;
        let nt = self.taps.len();
        for i in 0..r {
            let out_row = &mut rows[i * ow * ldc..(i + 1) * ow * ldc];
            for j0 in (0..ow).step_by(V) {
                let mut acc = [[0.0f32; V]; N];
                for (a, &b) in acc.iter_mut().zip(self.bias) {
                    *a = [b; V];
                }
                for ci in 0..self.cin {
                    let plane = &self.planes[ci * self.np * self.row_len..(ci + 1) * self.np * self.row_len];
                    for (t, &(dr, dc)) in self.taps.iter().enumerate() {
                        let at = (self.rows_per_out * i + dr) * self.row_len + dc + j0;
                        let v: [f32; V] = plane[at..at + V].try_into().expect("V floats");
                        let w: &[f32; N] = self.weights[(ci * nt + t) * N..(ci * nt + t + 1) * N].try_into().expect("N weights");
                        for (a, &wc) in acc.iter_mut().zip(w) {
                            for (a, &x) in a.iter_mut().zip(&v) {
                                *a += wc * x;
                            }
                        }
                    }
                }
                for l in 0..V.min(ow - j0) {
                    let px = &mut out_row[(j0 + l) * ldc + off..(j0 + l) * ldc + off + self.cout];
                    for (d, a) in px.iter_mut().zip(&acc) {
                        let v = a[l];
                        *d = if relu && !(v > 0.0) { 0.0 } else { v };
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rand(n: usize, seed: u64) -> Vec<f32> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
            })
            .collect()
    }

    /// The convolution by its definition: `out[co][i][j] = b + Σ w · x[2i + ky − 1][2j + kx − 1]`
    /// (zero outside), channels-last `[oh, ow, cout]`.
    fn reference(x: &[f32], h: usize, w: usize, cin: usize, cout: usize, wt: &[f32], bias: &[f32], relu: bool) -> Vec<f32> {
        let (oh, ow) = SmallConv::out_hw(h, w);
        let mut out = vec![0.0; oh * ow * cout];
        for i in 0..oh {
            for j in 0..ow {
                for co in 0..cout {
                    let mut s = bias[co] as f64;
                    for ci in 0..cin {
                        for ky in 0..3 {
                            for kx in 0..3 {
                                let (y, xx) = ((2 * i + ky) as isize - 1, (2 * j + kx) as isize - 1);
                                if y >= 0 && xx >= 0 && (y as usize) < h && (xx as usize) < w {
                                    s += wt[((co * cin + ci) * 3 + ky) * 3 + kx] as f64 * x[((y as usize) * w + xx as usize) * cin + ci] as f64;
                                }
                            }
                        }
                    }
                    out[(i * ow + j) * cout + co] = if relu { s.max(0.0) as f32 } else { s as f32 };
                }
            }
        }
        out
    }

    /// Odd and even sizes, a strided channel slice for input, a destination slice with other
    /// channels that must stay untouched: equal to the definition within float rounding.
    #[test]
    fn stride_two_equals_the_definition() {
        for (h, w, cin, cout, relu) in [(7, 9, 3, 4, true), (10, 6, 4, 4, false), (1, 1, 2, 5, true), (50, 50, 4, 4, true), (9, 17, 4, 12, true)] {
            let wt = rand(cout * cin * 9, 1);
            let bias = rand(cout, 2);
            let conv = SmallConv::new(cin, cout, wt.clone(), bias.clone());
            // The input as channels 2 .. 2 + cin of a 7-channel-wider activation.
            let stride = cin + 7;
            let full = rand(h * w * stride, 3);
            let x: Vec<f32> = (0..h * w).flat_map(|p| full[p * stride + 2..p * stride + 2 + cin].to_vec()).collect();
            let view = View { data: &full, h, w, stride, off: 2, c: cin };
            let (oh, ow) = SmallConv::out_hw(h, w);
            let ldc = cout + 3;
            let mut dst = vec![7.5f32; oh * ow * ldc];
            conv.forward_into(view, &mut dst, ldc, 1, relu);
            let want = reference(&x, h, w, cin, cout, &wt, &bias, relu);
            for p in 0..oh * ow {
                assert_eq!(dst[p * ldc], 7.5, "channel before the slice untouched");
                assert!(dst[p * ldc + 1 + cout..(p + 1) * ldc].iter().all(|&v| v == 7.5), "channels after the slice untouched");
                for co in 0..cout {
                    let (got, want) = (dst[p * ldc + 1 + co], want[p * cout + co]);
                    assert!((got - want).abs() <= 1e-5 * (1.0 + want.abs()), "{h}×{w}: pixel {p} channel {co}: {got} vs {want}");
                }
            }
        }
    }

    /// On a 2× nearest up-sampling built explicitly, the stride-2 3×3 convolution equals the
    /// folded 2×2 one on the original, including the borders.
    #[test]
    fn upsampled_equals_the_convolution_of_the_upsampling() {
        for (h, w, cin, cout) in [(5, 8, 4, 4), (1, 3, 2, 3), (50, 50, 4, 4)] {
            let wt = rand(cout * cin * 9, 4);
            let bias = rand(cout, 5);
            let conv = SmallConv::new(cin, cout, wt.clone(), bias.clone());
            let x = rand(h * w * cin, 6);
            let up: Vec<f32> = (0..4 * h * w).flat_map(|p| {
                let (y, xx) = (p / (2 * w), p % (2 * w));
                x[((y / 2) * w + xx / 2) * cin..][..cin].to_vec()
            }).collect();
            let want = reference(&up, 2 * h, 2 * w, cin, cout, &wt, &bias, true);
            let mut dst = vec![0.0f32; h * w * cout];
            conv.forward_upsampled_into(View { data: &x, h, w, stride: cin, off: 0, c: cin }, &mut dst, cout, 0, true);
            for (p, (g, e)) in dst.iter().zip(&want).enumerate() {
                assert!((g - e).abs() <= 1e-5 * (1.0 + e.abs()), "{h}×{w}: value {p}: {g} vs {e}");
            }
        }
    }

    /// The folded kernel by hand: a kernel of ones folds to [[1, 2], [2, 4]]; a kernel whose
    /// only non-zero tap is the centre folds to [[0, 0], [0, 1]].
    #[test]
    fn folded_kernel_by_hand() {
        assert_eq!(fold(&[1.0; 9], 1), vec![1.0, 2.0, 2.0, 4.0]);
        let mut centre = vec![0.0; 9];
        centre[4] = 3.0;
        assert_eq!(fold(&centre, 1), vec![0.0, 0.0, 0.0, 3.0]);
        let mut corner = vec![0.0; 9];
        corner[8] = 2.0; // ky = 2, kx = 2 → folded (1, 1)
        corner[2] = 5.0; // ky = 0, kx = 2 → folded (0, 1)
        assert_eq!(fold(&corner, 1), vec![0.0, 5.0, 0.0, 2.0]);
    }

    /// Any split of the output rows into bands (as the lidar stem's tiles call it) writes
    /// exactly what the whole call writes, bit for bit, on both paths.
    #[test]
    fn bands_equal_the_whole() {
        for (h, w, cin, cout) in [(13, 11, 4, 4), (50, 50, 4, 4), (8, 9, 3, 6)] {
            let conv = SmallConv::new(cin, cout, rand(cout * cin * 9, 7), rand(cout, 8));
            let x = rand(h * w * cin, 9);
            let view = View { data: &x, h, w, stride: cin, off: 0, c: cin };
            for up in [false, true] {
                let (oh, ow) = SmallConv::out_hw_of(view, up);
                let mut whole = vec![0.0f32; oh * ow * cout];
                conv.rows_into(view, up, 0, oh, &mut whole, cout, 0, true);
                for band in [1, 3, 7] {
                    let mut parts = vec![f32::NAN; oh * ow * cout];
                    for y0 in (0..oh).step_by(band) {
                        let r = band.min(oh - y0);
                        conv.rows_into(view, up, y0, r, &mut parts[y0 * ow * cout..(y0 + r) * ow * cout], cout, 0, true);
                    }
                    assert!(whole.iter().zip(&parts).all(|(a, b)| a.to_bits() == b.to_bits()), "{h}×{w} up {up}: bands of {band} rows differ from the whole");
                }
            }
        }
    }
}
