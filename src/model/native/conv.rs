//! Channels-last (NHWC, batch 1) activations and the layers of the dense network on them: 2D
//! convolution as a tiled im2col + gemm with bias and ReLU fused into the tile's pass, nearest
//! up-sampling into a channel slice, and layout conversion at the edges.
//!
//! Every layer writes into a *channel slice* of its destination (pixel stride `ldc`, first
//! channel `off`), so the concatenations of the network cost nothing: the branches write straight
//! into their part of the concatenated tensor.

use rayon::prelude::*;

use burn::nn::PaddingConfig2d;
use burn::nn::conv::Conv2d;

use super::gemm::{product, Epilogue, Lhs, Out, Panel, Up};

/// Target size of one thread's tile (its slab or im2col rows), floats (≈ 256 KiB: it stays in
/// the L2 of a core with 512 KiB while the product walks it; on the AMD EPYC host of 2026-12-17
/// the dense forward with these tiles took 0.95–0.98× the time it took with 512 KiB ones, a gain
/// within that host's noise).
const TILE_FLOATS: usize = 64 * 1024;

thread_local! {
    /// Each thread's im2col tile, kept between layers and runs (at most [`TILE_FLOATS`] floats,
    /// or one output row's worth when a row is larger).
    static COL: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `f` on each tile, on rayon's threads when `parallel`, else in order on the calling thread.
fn each_tile<'d>(tiles: Vec<(usize, usize, &'d mut [f32])>, parallel: bool, f: impl Fn((usize, usize, &'d mut [f32])) + Sync + Send) {
    if parallel {
        tiles.into_par_iter().for_each(f);
    } else {
        tiles.into_iter().for_each(f);
    }
}

/// `f(i, chunk)` over the `len`-float chunks of `data`, on rayon's threads (measured: running
/// the small passes on the calling thread instead was slower, the pool being awake anyway).
fn for_chunks(data: &mut [f32], len: usize, f: impl Fn(usize, &mut [f32]) + Sync + Send) {
    data.par_chunks_mut(len).enumerate().for_each(|(i, c)| f(i, c));
}

/// Buffers kept from one forward for the next, so that a steady stream of runs allocates (and
/// zero-fills, and page-faults) nothing for its activations: each forward asks for the same
/// sizes in the same order and gets back, size for size, what the previous one gave (a buffer
/// is only handed out for exactly its own size, so the pool settles at the forward's peak set
/// of buffers and cannot fill with misfits). The contents of a taken buffer are whatever was
/// there before; every caller in this module writes all of it before reading any (tested: a
/// second forward on other inputs equals burn's).
#[derive(Debug, Default)]
pub struct Pool(std::sync::Mutex<Vec<Vec<f32>>>);

/// Buffers a pool keeps at most (the dense forward uses about 20); past it the oldest goes.
const POOL_BUFFERS: usize = 48;

impl Clone for Pool {
    /// A new, empty pool (buffers are not shared between copies of a network).
    fn clone(&self) -> Pool {
        Pool::default()
    }
}

impl Pool {
    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Vec<f32>>> {
        self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// `len` floats of unspecified value: a kept buffer of exactly that size, else a new one.
    pub fn take(&self, len: usize) -> Vec<f32> {
        let mut kept = self.lock();
        match kept.iter().rposition(|v| v.len() == len) {
            Some(i) => kept.swap_remove(i),
            None => {
                drop(kept);
                vec![0.0; len]
            }
        }
    }

    /// An activation `[h, w, c]` of unspecified values.
    pub fn act(&self, h: usize, w: usize, c: usize) -> Act {
        Act { h, w, c, data: self.take(h * w * c) }
    }

    /// Keeps `v` for a later [`Self::take`] of its length.
    pub fn give(&self, v: Vec<f32>) {
        if v.is_empty() {
            return;
        }
        let mut kept = self.lock();
        if kept.len() >= POOL_BUFFERS {
            kept.remove(0);
        }
        kept.push(v);
    }

    /// Keeps an activation's buffer.
    pub fn give_act(&self, a: Act) {
        self.give(a.data);
    }

    /// Buffers kept now.
    pub fn kept(&self) -> usize {
        self.lock().len()
    }
}

/// Buffers a module keeps from one forward to the next, taken out for the call and put back after
/// it, never locked through it: the call may run rayon jobs, and a rayon worker waiting for them
/// may start another forward that needs the same buffers (it then gets fresh ones instead of
/// deadlocking on the lock it holds). A clone starts empty.
#[derive(Debug, Default)]
pub struct Kept<T>(std::sync::Mutex<T>);

impl<T: Default> Clone for Kept<T> {
    fn clone(&self) -> Kept<T> {
        Kept::default()
    }
}

impl<T: Default> Kept<T> {
    fn lock(&self) -> std::sync::MutexGuard<'_, T> {
        self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The kept value (the default when another call has it).
    pub fn take(&self) -> T {
        std::mem::take(&mut *self.lock())
    }

    /// Keeps `v` for the next call.
    pub fn put(&self, v: T) {
        *self.lock() = v;
    }
}

/// `f` on this thread's kept value of `key`, taken out for the call and put back after it (not
/// borrowed through it, for the same reason as [`Kept`]: `f` may run rayon jobs).
pub fn with_thread_kept<T: Default, R>(key: &'static std::thread::LocalKey<std::cell::RefCell<T>>, f: impl FnOnce(&mut T) -> R) -> R {
    let mut v = key.take();
    let r = f(&mut v);
    key.set(v);
    r
}

/// Resizes `v` to `len` (new elements zero) with a capacity that only grows, to the next power
/// of two: a buffer kept across frames whose sizes vary settles after a few growths instead of
/// being freed and allocated again at every new size (which fragments a long-running heap).
pub fn fit(v: &mut Vec<f32>, len: usize) {
    if v.capacity() < len {
        *v = Vec::with_capacity(len.next_power_of_two());
    }
    v.resize(len, 0.0);
}

/// An owned channels-last activation `[h, w, c]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Act {
    /// Rows.
    pub h: usize,
    /// Columns.
    pub w: usize,
    /// Channels (the pixel stride).
    pub c: usize,
    /// `[h, w, c]` row-major.
    pub data: Vec<f32>,
}

/// A read-only channel slice of an activation: pixel `(y, x)` channel `i` is at
/// `data[(y·w + x)·stride + off + i]`.
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    /// The whole activation's buffer.
    pub data: &'a [f32],
    /// Rows.
    pub h: usize,
    /// Columns.
    pub w: usize,
    /// Floats between neighbouring pixels.
    pub stride: usize,
    /// First channel of the slice.
    pub off: usize,
    /// Channels in the slice.
    pub c: usize,
}

impl Act {
    /// Zeros `[h, w, c]`.
    pub fn zeros(h: usize, w: usize, c: usize) -> Act {
        Act { h, w, c, data: vec![0.0; h * w * c] }
    }

    /// The whole activation.
    pub fn view(&self) -> View<'_> {
        View { data: &self.data, h: self.h, w: self.w, stride: self.c, off: 0, c: self.c }
    }

    /// Channels `off .. off + c`.
    pub fn slice(&self, off: usize, c: usize) -> View<'_> {
        assert!(off + c <= self.c, "channel slice {off}+{c} of {}", self.c);
        View { data: &self.data, h: self.h, w: self.w, stride: self.c, off, c }
    }

    /// From channels-first `[c, h, w]`.
    pub fn from_chw(data: &[f32], c: usize, h: usize, w: usize) -> Act {
        Act::from_chw_in(data, c, h, w, vec![0.0; h * w * c])
    }

    /// [`Self::from_chw`] into `out` (`h·w·c` floats, every one overwritten).
    pub fn from_chw_in(data: &[f32], c: usize, h: usize, w: usize, mut out: Vec<f32>) -> Act {
        assert_eq!(data.len(), c * h * w, "CHW buffer of {} floats for [{c}, {h}, {w}]", data.len());
        assert_eq!(out.len(), c * h * w, "from_chw_in: destination of {} floats", out.len());
        if c > 0 && w > 0 {
            // By output row, in blocks of `BX` pixels. The lidar raster is mostly zeros (an
            // occupancy grid): the row is zero-filled and only the blocks of a channel's row that
            // hold a value other than +0.0 (checked by OR-ing the bits, which vectorizes) are
            // spread into it, so a sparse input costs a scan rather than a scatter of every float.
            const BX: usize = 16;
            for_chunks(&mut out, w * c, |y, row| {
                row.fill(0.0);
                for ch in 0..c {
                    let src = &data[(ch * h + y) * w..(ch * h + y + 1) * w];
                    for (bi, blk) in src.chunks(BX).enumerate() {
                        if blk.iter().fold(0u32, |acc, v| acc | v.to_bits()) == 0 {
                            continue;
                        }
                        let dst = &mut row[bi * BX * c + ch..];
                        for (d, v) in dst.iter_mut().step_by(c).zip(blk) {
                            *d = *v;
                        }
                    }
                }
            });
        }
        Act { h, w, c, data: out }
    }

    /// To channels-first `[c, h, w]`.
    pub fn to_chw(&self) -> Vec<f32> {
        let (h, w, c) = (self.h, self.w, self.c);
        let mut out = vec![0.0; c * h * w];
        if h > 0 && w > 0 {
            for_chunks(&mut out, h * w, |ch, plane| {
                for (p, v) in plane.iter_mut().enumerate() {
                    *v = self.data[p * c + ch];
                }
            });
        }
        out
    }
}

/// `d.copy_from_slice(s)` for one pixel's channels: the channel counts of the network as
/// fixed-size copies (a few vector moves, where the general copy is a `memcpy` call per pixel:
/// 10⁴–10⁵ calls a layer for the strided reads and the up-samplings).
#[inline(always)]
pub(crate) fn copy_run(d: &mut [f32], s: &[f32]) {
    fn fixed<const N: usize>(d: &mut [f32], s: &[f32]) {
        let d: &mut [f32; N] = d.try_into().expect("copy_run: lengths differ");
        *d = s.try_into().expect("copy_run: lengths differ");
    }
    match s.len() {
        3 => fixed::<3>(d, s),
        4 => fixed::<4>(d, s),
        7 => fixed::<7>(d, s),
        8 => fixed::<8>(d, s),
        12 => fixed::<12>(d, s),
        16 => fixed::<16>(d, s),
        24 => fixed::<24>(d, s),
        32 => fixed::<32>(d, s),
        48 => fixed::<48>(d, s),
        64 => fixed::<64>(d, s),
        _ => d.copy_from_slice(s),
    }
}

/// For each source index of a nearest resize from `input` to `output` indices, the range of
/// output indices that pick it ([`nearest_map`]'s inverse: the map never decreases, so each
/// source's outputs are one run; empty when a down-sampling skips the source).
fn inverse_nearest(input: usize, output: usize) -> Vec<(u32, u32)> {
    let map = nearest_map(input, output);
    let mut ranges = vec![(0u32, 0u32); input];
    let mut o = 0;
    for (s, range) in ranges.iter_mut().enumerate() {
        let start = o;
        while o < output && map[o] == s {
            o += 1;
        }
        *range = (start as u32, o as u32);
    }
    debug_assert_eq!(o, output);
    ranges
}

/// How a convolution's output rows (`oh` of them) are split into tiles and stored: into a
/// destination of `dw` pixels a row, pixel stride `ldc`, channels from `off`; through the row and
/// column ranges of a nearest resize when `maps` is set.
struct Plan<'m> {
    oh: usize,
    ldc: usize,
    off: usize,
    dw: usize,
    maps: Option<(&'m [(u32, u32)], &'m [(u32, u32)])>,
}

impl<'m> Plan<'m> {
    /// The destination rows output row `y` is stored into.
    fn dst_rows(&self, y: usize) -> (usize, usize) {
        match self.maps {
            Some((rows, _)) => (rows[y].0 as usize, rows[y].1 as usize),
            None => (y, y + 1),
        }
    }

    /// `dst` split into the tiles of `rows` output rows: (first output row, output rows, the
    /// destination rows they are stored into).
    fn tiles<'d>(&self, dst: &'d mut [f32], rows: usize) -> Vec<(usize, usize, &'d mut [f32])> {
        let row_floats = self.dw * self.ldc;
        let mut out = Vec::with_capacity(self.oh.div_ceil(rows));
        let mut rest = dst;
        let mut at = 0; // destination row where `rest` starts
        for y0 in (0..self.oh).step_by(rows) {
            let r = rows.min(self.oh - y0);
            // Destination rows no output row is stored into (a row map with gaps) are skipped.
            let start = self.dst_rows(y0).0;
            let (_, after_gap) = std::mem::take(&mut rest).split_at_mut((start - at) * row_floats);
            rest = after_gap;
            at = start;
            let end = self.dst_rows(y0 + r - 1).1;
            let (tile, tail) = std::mem::take(&mut rest).split_at_mut((end - at) * row_floats);
            out.push((y0, r, tile));
            (rest, at) = (tail, end);
        }
        out
    }

    /// Where a tile's product goes: `c` (the tile's destination rows) for output rows `y0 ..
    /// y0 + r`, the product's rows `period` apart of which the first `valid` are pixels.
    fn out<'c>(&self, c: &'c mut [f32], y0: usize, r: usize, period: usize, valid: usize) -> Out<'c>
    where
        'm: 'c,
    {
        let up = self.maps.map(|(rows, cols)| Up { rows: &rows[y0..y0 + r], row_base: rows[y0].0 as usize, cols, width: self.dw });
        Out { c, ldc: self.ldc, off: self.off, period, valid, up }
    }
}

/// What [`ConvLayer::forward_into_then`] calls on each stored tile: (first output row, rows,
/// the tile's destination rows).
pub type TileHook<'a> = dyn Fn(usize, usize, &mut [f32]) + Sync + 'a;

/// Nearest source index for each output index: burn-flex's own rule (`floor(o · in / out)` in
/// f64, clamped), so that the two paths pick the same pixels.
fn nearest_map(input: usize, output: usize) -> Vec<usize> {
    let ratio = input as f64 / output as f64;
    (0..output).map(|o| ((o as f64 * ratio).floor() as usize).min(input - 1)).collect()
}

/// Nearest up- (or down-) sampling of `src` to `[h, w]`, written into channels `off .. off +
/// src.c` of `dst` (pixel stride `ldc`).
pub fn resize_into(src: View<'_>, h: usize, w: usize, dst: &mut [f32], ldc: usize, off: usize) {
    assert!(off + src.c <= ldc && dst.len() >= h * w * ldc, "resize_into: destination too small");
    if h == 0 || w == 0 || src.c == 0 {
        return;
    }
    let maps = NearestMaps::new(src, h, w);
    for_chunks(&mut dst[..h * w * ldc], w * ldc, |y, row| maps.rows_into(src, y, 1, row, ldc, off));
}

/// The source row and column of each destination row and column of a nearest resize of an
/// activation to `[h, w]` ([`nearest_map`]'s), for resizing it a band of rows at a time.
#[derive(Debug, Clone)]
pub struct NearestMaps {
    rows: Vec<usize>,
    cols: Vec<usize>,
}

impl NearestMaps {
    /// The maps of `src` resized to `[h, w]`.
    pub fn new(src: View<'_>, h: usize, w: usize) -> Self {
        NearestMaps { rows: nearest_map(src.h, h), cols: nearest_map(src.w, w) }
    }

    /// Destination rows `y0 .. y0 + r` of [`resize_into`] of `src`, into `rows` (those rows of
    /// the destination, `[r, w, ldc]`): channels `off .. off + src.c` of each pixel.
    pub fn rows_into(&self, src: View<'_>, y0: usize, r: usize, rows: &mut [f32], ldc: usize, off: usize) {
        let w = self.cols.len();
        assert!(off + src.c <= ldc && y0 + r <= self.rows.len() && rows.len() >= r * w * ldc, "resize: destination rows too small");
        for (row, &sy) in rows.chunks_exact_mut(w * ldc).zip(&self.rows[y0..y0 + r]) {
            for (x, &sx) in self.cols.iter().enumerate() {
                let s = (sy * src.w + sx) * src.stride + src.off;
                copy_run(&mut row[x * ldc + off..x * ldc + off + src.c], &src.data[s..s + src.c]);
            }
        }
    }
}

/// `dst += nearest(src)` over the whole of `dst` (same channel count).
pub fn add_resized(dst: &mut Act, src: &Act) {
    assert_eq!(dst.c, src.c, "add_resized: channel counts differ");
    let (h, w, c) = (dst.h, dst.w, dst.c);
    if h == 0 || w == 0 || c == 0 {
        return;
    }
    let (my, mx) = (nearest_map(src.h, h), nearest_map(src.w, w));
    for_chunks(&mut dst.data, w * c, |y, row| {
        let sy = my[y];
        for (x, &sx) in mx.iter().enumerate() {
            let s = &src.data[(sy * src.w + sx) * c..(sy * src.w + sx + 1) * c];
            for (d, v) in row[x * c..(x + 1) * c].iter_mut().zip(s) {
                *d += *v;
            }
        }
    });
}

/// ReLU in place (burn's: `max(x, 0)`).
pub fn relu(a: &mut Act) {
    for_chunks(&mut a.data, 1 << 14, |_, ch| {
        for v in ch {
            *v = if *v > 0.0 { *v } else { 0.0 };
        }
    });
}

/// A 2D convolution (square kernel, symmetric zero padding, no dilation or groups) with its
/// weights laid out for the gemm: `w[((ky·k + kx)·cin + ci)·cout + co]`, the im2col order.
#[derive(Debug, Clone)]
pub struct ConvLayer {
    /// Input channels.
    pub cin: usize,
    /// Output channels.
    pub cout: usize,
    /// Kernel side.
    pub k: usize,
    /// Stride (both axes).
    pub stride: usize,
    /// Zero padding (all sides).
    pub pad: usize,
    /// The weights and the bias, laid out for the gemm.
    w: Panel,
}

impl ConvLayer {
    /// From burn's module; `None` for what this path does not implement (groups, dilation,
    /// asymmetric kernels, strides or padding).
    pub fn from_burn(conv: &Conv2d) -> Option<ConvLayer> {
        let [cout, cin, kh, kw] = conv.weight.val().dims();
        if kh != kw || conv.groups != 1 || conv.dilation != [1, 1] || conv.stride[0] != conv.stride[1] {
            return None;
        }
        let pad = match conv.padding {
            PaddingConfig2d::Valid => 0,
            PaddingConfig2d::Explicit(a, b, c, d) if a == b && b == c && c == d => a,
            _ => return None,
        };
        let k = kh;
        let src = super::floats(conv.weight.val())?;
        let mut w = vec![0.0; k * k * cin * cout];
        for co in 0..cout {
            for ci in 0..cin {
                for ky in 0..k {
                    for kx in 0..k {
                        w[((ky * k + kx) * cin + ci) * cout + co] = src[((co * cin + ci) * k + ky) * k + kx];
                    }
                }
            }
        }
        let bias = match &conv.bias {
            Some(b) => super::floats(b.val())?,
            None => vec![0.0; cout],
        };
        Some(ConvLayer { cin, cout, k, stride: conv.stride[0], pad, w: Panel::new(&w, k * k * cin, cout).with_bias(&bias) })
    }

    /// The convolution of a channels-first input `[cin, h, w]` that is mostly zeros — the lidar
    /// occupancy, ~1.5 % of whose voxels are set on the compact preset — into channels `off ..
    /// off + cout` of `dst` (`[oh, ow, ldc]`), bias added and, when `relu`, ReLU applied: each
    /// output pixel starts at the bias and every input value other than +0.0 adds its value times
    /// the weights of each tap that reaches an output pixel (at most 4 for a 3×3 stride-2 kernel).
    /// The same sums as [`Self::forward_into`] in another order, without converting the input to
    /// channels-last or multiplying its zeros: the zero 16-value runs of each input row are
    /// skipped by one OR of their bits. Output rows are split across the threads; each thread
    /// reads the input rows its rows reach.
    pub fn forward_sparse_chw(&self, data: &[f32], chw: [usize; 3], dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        let [c, h, w] = chw;
        assert_eq!(c, self.cin, "conv: input has {c} channels, the layer takes {}", self.cin);
        assert_eq!(data.len(), c * h * w, "conv: CHW input of {} floats for [{c}, {h}, {w}]", data.len());
        let (oh, ow) = self.out_hw(h, w);
        let n = self.cout;
        assert!(off + n <= ldc && dst.len() >= oh * ow * ldc, "conv: destination too small");
        if oh * ow == 0 {
            return;
        }
        assert!(self.k <= MAX_TAPS, "conv: the sparse path takes kernels up to {MAX_TAPS} wide, not {}", self.k);
        // Four tiles a thread: in the forward this stem runs beside the radar module, and with
        // one tile a thread the stem's second tile waited for the thread that ran its first
        // while the module's thread, done, had nothing left to take (`radar_share`: the two
        // side by side took 0.87 ms more than the stems alone, 2026-12-17).
        let threads = rayon::current_num_threads().max(1);
        let rows = oh.div_ceil(4 * threads).max(1);
        // Which (tap, output index) pairs each input row and column reaches, once (no divisions
        // per value): input index i is reached by tap t of output o when o·stride + t − pad = i.
        let taps = |len: usize, out: usize| -> Vec<Taps> {
            (0..len)
                .map(|i| {
                    let mut t = Taps::default();
                    for tap in 0..self.k {
                        let q = i + self.pad;
                        if q >= tap && (q - tap) % self.stride == 0 && (q - tap) / self.stride < out {
                            t.pairs[t.n] = (tap as u32, ((q - tap) / self.stride) as u32);
                            t.n += 1;
                        }
                    }
                    t
                })
                .collect()
        };
        let (ytaps, xtaps) = (taps(h, oh), taps(w, ow));
        dst[..oh * ow * ldc].par_chunks_mut(rows * ow * ldc).enumerate().for_each(|(t, tile)| {
            pulp::Arch::new().dispatch(SparseTile { conv: self, data, chw, tile, oy0: t * rows, ldc, off, relu, ytaps: &ytaps, xtaps: &xtaps });
        });
    }

    /// Output size for an `[h, w]` input.
    pub fn out_hw(&self, h: usize, w: usize) -> (usize, usize) {
        ((h + 2 * self.pad - self.k) / self.stride + 1, (w + 2 * self.pad - self.k) / self.stride + 1)
    }

    /// Into a new activation `[oh, ow, cout]`.
    pub fn forward(&self, x: View<'_>, relu: bool) -> Act {
        let (oh, ow) = self.out_hw(x.h, x.w);
        self.forward_in(x, relu, Act { h: oh, w: ow, c: self.cout, data: vec![0.0; oh * ow * self.cout] })
    }

    /// Into `out`, an activation of the output's shape whose values are all overwritten (one
    /// taken from a [`Pool`]).
    pub fn forward_in(&self, x: View<'_>, relu: bool, mut out: Act) -> Act {
        assert_eq!((out.h, out.w, out.c), { let (oh, ow) = self.out_hw(x.h, x.w); (oh, ow, self.cout) }, "conv: output buffer of another shape");
        self.forward_into(x, &mut out.data, self.cout, 0, relu);
        out
    }

    /// Into channels `off .. off + cout` of `dst` (`[oh, ow, ldc]`), bias added and, when `relu`,
    /// ReLU applied in the same pass. The other channels of `dst` are not touched.
    pub fn forward_into(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        let (oh, ow) = self.out_hw(x.h, x.w);
        self.forward_into_resized(x, dst, ldc, off, relu, (oh, ow));
    }

    /// True when [`Self::forward_into_cat`] takes an input `w` pixels wide (the 3×3 convolutions
    /// through a slab).
    pub fn takes_two_parts(&self, w: usize) -> bool {
        self.slab_stride(self.out_hw(1, w).1).is_some()
    }

    /// The stride (1 or 2) of a convolution that runs through a padded slab instead of im2col
    /// (3×3, padding 1, at least four output columns: `ow`), `None` for the others. The one
    /// predicate of [`Self::forward_tiles`]' slab paths and of [`Self::takes_two_parts`].
    fn slab_stride(&self, ow: usize) -> Option<usize> {
        (self.k == 3 && self.pad == 1 && (self.stride == 1 || self.stride == 2) && ow >= 4).then_some(self.stride)
    }

    /// [`Self::forward_into`] of the concatenation `[x | extra]` (two activations of one size,
    /// their channels one after the other) without building it: the 3×3 convolutions copy their
    /// input rows into a padded slab anyway, and take each pixel's channels from both there.
    pub fn forward_into_cat(&self, x: View<'_>, extra: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        assert!(self.takes_two_parts(x.w), "conv: an input in two parts only for the 3×3 convolutions through a slab");
        let (oh, ow) = self.out_hw(x.h, x.w);
        self.forward_tiles(x, Some(extra), dst, ldc, off, relu, (oh, ow), true, None, None);
    }

    /// [`Self::forward_into`] with the output nearest-resized to `[dh, dw]` (`to`) as it is
    /// stored — burn-flex's nearest rule, as [`resize_into`] applies it — so that a branch whose
    /// output is up-sampled into its block's concatenation writes it there directly, each
    /// computed pixel stored into the destination pixels that pick it.
    pub fn forward_into_resized(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool, to: (usize, usize)) {
        self.forward_tiles(x, None, dst, ldc, off, relu, to, true, None, None);
    }

    /// [`Self::forward_into`] calling `after(y0, r, rows)` on each tile of output rows `y0 ..
    /// y0 + r` right after it is stored (`rows`: those rows of `dst`, `[r, ow, ldc]`), on the
    /// thread that computed it: for work on the same destination rows while they are in that
    /// core's cache, spread over the tiles as they are (the first scale's radar features copied
    /// beside the map stem's output; the radar down-convolutions beside the lidar stems').
    pub fn forward_into_then(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool, after: &TileHook<'_>) {
        let (oh, ow) = self.out_hw(x.h, x.w);
        self.forward_tiles(x, None, dst, ldc, off, relu, (oh, ow), true, None, Some(after));
    }

    /// [`Self::forward_into`] on the calling thread alone, tile after tile: for a convolution of
    /// a small input that is itself one of many parallel tasks (the trajectory header's, one
    /// crop a task), where splitting its dozen rows across the threads cost more than it gave.
    pub fn forward_into_here(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool) {
        let (oh, ow) = self.out_hw(x.h, x.w);
        self.forward_tiles(x, None, dst, ldc, off, relu, (oh, ow), false, None, None);
    }

    /// [`Self::forward_into`] with output row `y` stored into destination row `rows[y]` (rows
    /// increasing; the destination rows no output row names are not touched), in parallel: the
    /// trajectory header's crops stacked with a zero row between each two, so that each crop's
    /// output keeps its own zero padding for the next convolution.
    pub fn forward_into_rows(&self, x: View<'_>, dst: &mut [f32], ldc: usize, off: usize, relu: bool, rows: &[u32]) {
        let (oh, ow) = self.out_hw(x.h, x.w);
        assert!(rows.len() == oh && rows.windows(2).all(|w| w[0] < w[1]), "conv: a map of {} increasing rows for {oh} output rows", rows.len());
        let dh = rows.last().map_or(0, |&r| r as usize + 1);
        let maps = (rows.iter().map(|&r| (r, r + 1)).collect(), (0..ow as u32).map(|c| (c, c + 1)).collect());
        self.forward_tiles(x, None, dst, ldc, off, relu, (dh, ow), true, Some(maps), None);
    }

    /// The convolution, its tiles on rayon's threads when `parallel`; through `maps` (the
    /// destination rows and columns of each output row and column) when given, else those of a
    /// nearest resize to `to`.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn forward_tiles(&self, x: View<'_>, extra: Option<View<'_>>, dst: &mut [f32], ldc: usize, off: usize, relu: bool, to: (usize, usize), parallel: bool, maps: Option<(Vec<(u32, u32)>, Vec<(u32, u32)>)>, after: Option<&TileHook<'_>>) {
        let cin = x.c + extra.map_or(0, |e| e.c);
        assert_eq!(cin, self.cin, "conv: input has {cin} channels, the layer takes {}", self.cin);
        assert!(extra.is_none_or(|e| (e.h, e.w) == (x.h, x.w)), "conv: the two parts of the input differ in size");
        let (oh, ow) = self.out_hw(x.h, x.w);
        let (dh, dw) = to;
        assert!(dh >= oh && dw >= ow, "conv: resizing {oh} × {ow} to {dh} × {dw} is not an up-sampling");
        assert!(off + self.cout <= ldc && dst.len() >= dh * dw * ldc, "conv: destination too small");
        if oh * ow == 0 || dh * dw == 0 {
            return;
        }
        let maps = maps.or_else(|| ((dh, dw) != (oh, ow)).then(|| (inverse_nearest(oh, dh), inverse_nearest(ow, dw))));
        let plan = Plan { oh, ldc, off, dw, maps: maps.as_ref().map(|(r, c)| (r.as_slice(), c.as_slice())) };
        let dst = &mut dst[..dh * dw * ldc];
        // At least four tiles a thread when there are rows enough: the small layers (the map
        // stems, the last scale) were one tile a thread, and a thread slowed by anything else
        // running (the radar module beside the first stems, the host's other tenants) then held
        // the layer up while the other waited.
        let threads = if parallel { rayon::current_num_threads().max(1) } else { 1 };
        let by_threads = if parallel { oh.div_ceil(4 * threads).max(1) } else { oh };
        let epilogue = Epilogue::Bias { relu };
        let kk = self.k * self.k * self.cin;
        if self.slab_stride(ow) == Some(1) {
            // The 3×3, stride 1, padding 1 convolution without im2col. Each tile of output rows
            // copies its input rows, zero-padded by one pixel on every side, into a dense slab
            // `[R + 2, w + 2, cin]`; in that slab the three taps of kernel row `ky` for output
            // pixel `(r, x)` are the `3·cin` contiguous floats at `((r + ky)·(w + 2) + x)·cin`, so
            // row `p = r·(w + 2) + x` of a sliding-window matrix with row stride `cin`. One product
            // over the three kernel rows' runs (k = 3·cin each, [`Lhs::segments`]) computes every
            // output pixel of the tile in padded-width order, the two pad columns of each row
            // included (computed and dropped: the product's row map skips them), the bias added
            // and the ReLU applied as the registers are stored into the destination's channel
            // slice. The slab is 1 + 2/R times the tile's input, against im2col's 9 times.
            let (w, cin) = (x.w, self.cin);
            let wp = w + 2;
            let rows = (TILE_FLOATS / (wp * cin)).max(1).min(by_threads);
            let kr = 3 * cin;
            each_tile(plan.tiles(dst, rows), parallel, |(y0, r, c)| {
                COL.with_borrow_mut(|buf| {
                    let slab_len = (r + 2) * wp * cin;
                    if buf.len() < slab_len {
                        buf.resize(slab_len, 0.0);
                    }
                    let slab = &mut buf[..slab_len];
                    for (i, srow) in slab.chunks_exact_mut(wp * cin).enumerate() {
                        padded_row(x, extra, (y0 + i) as isize - 1, srow);
                    }
                    // The last row's two pad columns are not needed (and would read past the slab).
                    let m = r * wp - 2;
                    let segments = [0, wp * cin, 2 * wp * cin];
                    product(m, Lhs { a: slab, lda: cin, segments: &segments, k: kr }, &self.w, 0, plan.out(&mut *c, y0, r, wp, w), epilogue);
                    if let Some(f) = after {
                        f(y0, r, c);
                    }
                });
            });
            return;
        }
        if self.slab_stride(ow) == Some(2) {
            // The 3×3, stride 2, padding 1 convolution without im2col, as the stride-1 one above.
            // Output pixel `(i, x)` of a tile reads, for kernel row `ky`, the `3·cin` contiguous
            // floats at padded column `2x` of padded input row `2i + ky` (tile-relative). The
            // tile's `2R + 1` input rows, zero-padded to an even width `wq ≥ w + 2`, are copied
            // into a slab with the even rows first and the odd rows after them, so that for each
            // `ky` the rows the `R` output rows read are consecutive slab rows (`ky` = 0: even rows
            // 0 .. R, 1: odd rows, 2: even rows 1 .. R + 1). With `P = wq / 2`, output pixel
            // `(i, x)` is then row `p = i·P + x` of a sliding-window matrix of row stride `2·cin`
            // (row `i` of the slab is `wq·cin = P·2·cin` floats on): one product over the three
            // kernel rows' runs (`k = 3·cin` each) over the tile, the rows `x ≥ ow` (one or two
            // per output row) computed and dropped. The slab is about 4·cin floats per output
            // pixel, against im2col's 9·cin.
            let (w, cin) = (x.w, self.cin);
            let wq = (w + 2).next_multiple_of(2);
            let pq = wq / 2;
            debug_assert!(ow < pq);
            let rows = (TILE_FLOATS / (pq * 4 * cin)).max(1).min(by_threads);
            let kr = 3 * cin;
            each_tile(plan.tiles(dst, rows), parallel, |(y0, r, c)| {
                COL.with_borrow_mut(|buf| {
                    let row_len = wq * cin;
                    let slab_len = (2 * r + 1) * row_len;
                    if buf.len() < slab_len {
                        buf.resize(slab_len, 0.0);
                    }
                    let slab = &mut buf[..slab_len];
                    // Tile-relative input row j (padded row 2·y0 + j, input row 2·y0 + j − 1)
                    // goes to slab row j / 2 (even j) or r + 1 + j / 2 (odd j).
                    for j in 0..2 * r + 1 {
                        let at = if j % 2 == 0 { j / 2 } else { r + 1 + j / 2 };
                        padded_row(x, extra, (2 * y0 + j) as isize - 1, &mut slab[at * row_len..(at + 1) * row_len]);
                    }
                    // The last output row's rows from x = ow on are not needed (and would read
                    // past the slab's last row). Kernel row 0 reads the even rows from slab row
                    // 0, row 1 the odd rows from slab row r + 1, row 2 the even rows from slab
                    // row 1.
                    let m = (r - 1) * pq + ow;
                    let segments = [0, (r + 1) * row_len, row_len];
                    product(m, Lhs { a: slab, lda: 2 * cin, segments: &segments, k: kr }, &self.w, 0, plan.out(&mut *c, y0, r, pq, ow), epilogue);
                    if let Some(f) = after {
                        f(y0, r, c);
                    }
                });
            });
            return;
        }
        // Tiles of whole output rows, about TILE_FLOATS of im2col each, and at least one tile per
        // thread when there are enough rows.
        assert!(extra.is_none(), "conv: an input in two parts only for the 3×3 convolutions");
        let rows = (TILE_FLOATS / (ow * kk.max(1))).max(1).min(by_threads);
        if self.k == 1 && self.stride == 1 && self.pad == 0 {
            each_tile(plan.tiles(dst, rows), parallel, |(y0, r, c)| {
                let a = &x.data[y0 * ow * x.stride + x.off..];
                product(r * ow, Lhs { a, lda: x.stride, segments: &[0], k: kk }, &self.w, 0, plan.out(&mut *c, y0, r, ow, ow), epilogue);
                if let Some(f) = after {
                    f(y0, r, c);
                }
            });
            return;
        }
        each_tile(plan.tiles(dst, rows), parallel, |(y0, r, c)| {
            let pixels = r * ow;
            COL.with_borrow_mut(|col| {
                // Every element of the tile is written by im2col: the thread's buffer only grows.
                if col.len() < pixels * kk {
                    col.resize(pixels * kk, 0.0);
                }
                let col = &mut col[..pixels * kk];
                self.im2col(x, y0, r, ow, col);
                product(pixels, Lhs { a: col, lda: kk, segments: &[0], k: kk }, &self.w, 0, plan.out(&mut *c, y0, r, ow, ow), epilogue);
                if let Some(f) = after {
                    f(y0, r, c);
                }
            });
        });
    }

    /// The im2col rows of output rows `y0 .. y0 + rows` (each `ow` pixels) into `col`
    /// (`[rows·ow, k·k·cin]`, zeros where the kernel reaches into the padding).
    fn im2col(&self, x: View<'_>, y0: usize, rows: usize, ow: usize, col: &mut [f32]) {
        let (k, s, p, cin) = (self.k, self.stride, self.pad, self.cin);
        let kk = k * k * cin;
        // A kernel row's k taps are k neighbouring input pixels: one contiguous run of k·cin
        // floats when the view is dense (its pixels hold only its channels).
        let dense = x.stride == cin && x.off == 0;
        for (r, tile_row) in col.chunks_exact_mut(ow * kk).take(rows).enumerate() {
            let oy = y0 + r;
            for (ox, dst) in tile_row.chunks_exact_mut(kk).enumerate() {
                let ix0 = (ox * s) as isize - p as isize;
                let inside_x = ix0 >= 0 && ix0 as usize + k <= x.w;
                for (ky, drow) in dst.chunks_exact_mut(k * cin).enumerate() {
                    let iy = (oy * s + ky) as isize - p as isize;
                    if iy < 0 || iy as usize >= x.h {
                        drow.fill(0.0);
                        continue;
                    }
                    let base = iy as usize * x.w;
                    if dense && inside_x {
                        let at = (base + ix0 as usize) * cin;
                        drow.copy_from_slice(&x.data[at..at + k * cin]);
                        continue;
                    }
                    for (kx, d) in drow.chunks_exact_mut(cin).enumerate() {
                        let ix = ix0 + kx as isize;
                        if ix < 0 || ix as usize >= x.w {
                            d.fill(0.0);
                        } else {
                            let at = (base + ix as usize) * x.stride + x.off;
                            copy_run(d, &x.data[at..at + cin]);
                        }
                    }
                }
            }
        }
    }
}

/// Kernel side the sparse path takes at most.
const MAX_TAPS: usize = 7;

/// The (tap, output index) pairs that read one input index.
#[derive(Debug, Clone, Copy, Default)]
struct Taps {
    n: usize,
    pairs: [(u32, u32); MAX_TAPS],
}

/// One thread's output rows of [`ConvLayer::forward_sparse_chw`], compiled for the SIMD level
/// `pulp` finds (the weight rows' multiply-adds vectorize).
struct SparseTile<'a> {
    ytaps: &'a [Taps],
    xtaps: &'a [Taps],
    conv: &'a ConvLayer,
    data: &'a [f32],
    chw: [usize; 3],
    tile: &'a mut [f32],
    oy0: usize,
    ldc: usize,
    off: usize,
    relu: bool,
}

impl pulp::WithSimd for SparseTile<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let SparseTile { conv, data, chw: [c, h, w], tile, oy0, ldc, off, relu, ytaps, xtaps } = self;
        let (k, s, p, n) = (conv.k, conv.stride, conv.pad, conv.cout);
        let ow = conv.out_hw(h, w).1;
        let r = tile.len() / (ow * ldc);
        for px in tile.chunks_exact_mut(ldc) {
            copy_run(&mut px[off..off + n], conv.w.bias());
        }
        // Input rows iy reach output rows oy with oy·s + ky − p = iy for some ky < k.
        let iy_lo = (oy0 * s).saturating_sub(p);
        let iy_hi = ((oy0 + r - 1) * s + k - 1).saturating_sub(p).min(h - 1);
        const RUN: usize = 16;
        for ci in 0..c {
            for iy in iy_lo..=iy_hi {
                let row = &data[(ci * h + iy) * w..(ci * h + iy + 1) * w];
                for (bi, run) in row.chunks(RUN).enumerate() {
                    if run.iter().fold(0u32, |acc, v| acc | v.to_bits()) == 0 {
                        continue;
                    }
                    for (j, &v) in run.iter().enumerate() {
                        if v.to_bits() == 0 {
                            continue;
                        }
                        let ix = bi * RUN + j;
                        let (yt, xt) = (&ytaps[iy], &xtaps[ix]);
                        for &(ky, oy) in &yt.pairs[..yt.n] {
                            let oy = oy as usize;
                            if oy < oy0 || oy >= oy0 + r {
                                continue;
                            }
                            for &(kx, ox) in &xt.pairs[..xt.n] {
                                let wrow = conv.w.row((ky as usize * k + kx as usize) * c + ci);
                                let at = ((oy - oy0) * ow + ox as usize) * ldc + off;
                                for (d, wv) in tile[at..at + n].iter_mut().zip(wrow) {
                                    *d += v * *wv;
                                }
                            }
                        }
                    }
                }
            }
        }
        if relu {
            for px in tile.chunks_exact_mut(ldc) {
                for v in &mut px[off..off + n] {
                    *v = if *v > 0.0 { *v } else { 0.0 };
                }
            }
        }
    }
}

/// Input row `iy` of `x` — of `[x | extra]` when `extra` is given — (zeros when it lies in the
/// padding) into `srow`, a slab row of all those channels a pixel: one zero pixel, the row's `w` pixels, then zero pixels to the end (one, or
/// two when the slab's width was rounded up to an even count).
fn padded_row(x: View<'_>, extra: Option<View<'_>>, iy: isize, srow: &mut [f32]) {
    let (h, w) = (x.h, x.w);
    let cin = x.c + extra.map_or(0, |e| e.c);
    if iy < 0 || iy as usize >= h {
        srow.fill(0.0);
        return;
    }
    let base = iy as usize * w;
    srow[..cin].fill(0.0);
    srow[(w + 1) * cin..].fill(0.0);
    let inner = &mut srow[cin..(w + 1) * cin];
    if extra.is_none() && x.stride == cin && x.off == 0 {
        inner.copy_from_slice(&x.data[base * cin..(base + w) * cin]);
    } else {
        // Each pixel's channels of `x`, then those of `extra` when given: the concatenation
        // `[x | extra]` read where its two parts lie.
        for (px, d) in inner.chunks_exact_mut(cin).enumerate() {
            let (a, b) = d.split_at_mut(x.c);
            let at = (base + px) * x.stride + x.off;
            copy_run(a, &x.data[at..at + x.c]);
            if let Some(e) = extra {
                let at = (base + px) * e.stride + e.off;
                copy_run(b, &e.data[at..at + e.c]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `forward_into_then`: the same output as `forward_into`, and the hook called once for every
    /// output row with that row's destination pixels (marked here in a channel the convolution
    /// does not write), for the stride-1 and stride-2 slab paths and im2col.
    #[test]
    fn tile_hook_sees_every_row_once() {
        for (k, stride, pad, h, w) in [(3, 1, 1, 23, 9), (3, 2, 1, 40, 12), (5, 1, 2, 11, 7)] {
            let (cin, cout) = (3, 4);
            let wt: Vec<f32> = (0..cout * cin * k * k).map(|i| ((i * 37 % 11) as f32 - 5.0) * 0.1).collect();
            let conv = ConvLayer { cin, cout, k, stride, pad, w: Panel::new(&{
                let mut g = vec![0.0; k * k * cin * cout];
                for co in 0..cout { for ci in 0..cin { for t in 0..k * k { g[(t * cin + ci) * cout + co] = wt[(co * cin + ci) * k * k + t]; } } }
                g
            }, k * k * cin, cout) };
            let x: Vec<f32> = (0..h * w * cin).map(|i| ((i * 13 % 7) as f32 - 3.0) * 0.25).collect();
            let view = View { data: &x, h, w, stride: cin, off: 0, c: cin };
            let (oh, ow) = conv.out_hw(h, w);
            let ldc = cout + 1;
            let mut want = vec![0.0f32; oh * ow * ldc];
            conv.forward_into(view, &mut want, ldc, 0, true);
            let mut got = vec![0.0f32; oh * ow * ldc];
            let calls = std::sync::Mutex::new(Vec::new());
            let hook = |y0: usize, r: usize, rows: &mut [f32]| {
                assert_eq!(rows.len(), r * ow * ldc, "the hook gets its tile's rows");
                for (i, px) in rows.chunks_exact_mut(ldc).enumerate() {
                    px[cout] += (y0 * ow + i) as f32 + 1.0;
                }
                calls.lock().unwrap().push((y0, r));
            };
            conv.forward_into_then(view, &mut got, ldc, 0, true, &hook);
            let mut calls = calls.into_inner().unwrap();
            calls.sort();
            let mut next = 0;
            for (y0, r) in calls {
                assert_eq!(y0, next, "k {k} stride {stride}: tiles cover the rows in order without gaps or overlaps");
                next = y0 + r;
            }
            assert_eq!(next, oh, "k {k} stride {stride}: every row");
            for (p, (g, e)) in got.chunks_exact(ldc).zip(want.chunks_exact(ldc)).enumerate() {
                assert_eq!(&g[..cout], &e[..cout], "k {k} stride {stride}: pixel {p}: the convolution as forward_into's");
                assert_eq!(g[cout], p as f32 + 1.0, "k {k} stride {stride}: pixel {p} marked once, by its own row's call");
            }
        }
    }

    /// `NearestMaps::rows_into` band by band equals `resize_into` of the whole (2× and uneven).
    #[test]
    fn nearest_rows_equal_the_whole_resize() {
        for (sh, sw, h, w) in [(5, 4, 10, 8), (7, 5, 16, 11)] {
            let c = 3;
            let src: Vec<f32> = (0..sh * sw * c).map(|i| i as f32).collect();
            let view = View { data: &src, h: sh, w: sw, stride: c, off: 0, c };
            let ldc = c + 2;
            let mut want = vec![-1.0f32; h * w * ldc];
            resize_into(view, h, w, &mut want, ldc, 1);
            let maps = NearestMaps::new(view, h, w);
            let mut got = vec![-1.0f32; h * w * ldc];
            for y0 in (0..h).step_by(3) {
                let r = 3.min(h - y0);
                maps.rows_into(view, y0, r, &mut got[y0 * w * ldc..(y0 + r) * w * ldc], ldc, 1);
            }
            assert_eq!(got, want);
            // And the rule by hand at 2×: destination (y, x) holds source (y / 2, x / 2).
            if (h, w) == (2 * sh, 2 * sw) {
                for y in 0..h {
                    for x in 0..w {
                        assert_eq!(got[(y * w + x) * ldc + 1], src[((y / 2) * sw + x / 2) * c]);
                    }
                }
            }
        }
    }
    use burn::nn::conv::Conv2dConfig;
    use burn::prelude::*;
    use burn::tensor::module::interpolate;
    use burn::tensor::ops::{InterpolateMode, InterpolateOptions};

    fn rand(n: usize, seed: u64) -> Vec<f32> {
        let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
            })
            .collect()
    }

    fn burn_chw(t: Tensor<4>) -> Vec<f32> {
        t.into_data().convert::<f32>().try_into_vec::<f32>().unwrap()
    }

    /// Each kind of convolution the network has (3×3 stride 1 and 2, 1×1), on odd sizes, equals
    /// burn's within 1e-5 — bias, ReLU and the write into a channel slice included, the other
    /// channels untouched.
    #[test]
    fn convolutions_equal_burns() {
        let d = Device::flex();
        // 3×3 stride 1 and stride 2 run the implicit paths from 4 output columns up (stride 1:
        // the first and the two after the strided ones, one tile row and several; stride 2: even
        // and odd widths and heights, one tile and two), im2col below (the last two).
        for &(cin, cout, k, s, h, w) in &[
            (5, 7, 3, 1, 13, 11),
            (30, 32, 3, 2, 24, 21),
            (12, 9, 1, 1, 7, 10),
            (3, 8, 3, 2, 9, 9),
            (40, 24, 3, 1, 1, 6),
            (48, 24, 3, 1, 37, 30),
            (16, 24, 3, 2, 37, 30),
            (7, 5, 3, 2, 40, 41),
            (16, 24, 3, 1, 1, 1),
            (4, 6, 3, 2, 5, 5),
        ] {
            let p = k / 2;
            let conv = Conv2dConfig::new([cin, cout], [k, k]).with_stride([s, s]).with_padding(PaddingConfig2d::Explicit(p, p, p, p)).init(&d);
            let input = rand(cin * h * w, (cin * 31 + k) as u64);
            let x = Tensor::<4>::from_data(TensorData::new(input.clone(), [1, cin, h, w]), &d);
            let want = burn_chw(burn::tensor::activation::relu(conv.forward(x)));
            let layer = ConvLayer::from_burn(&conv).unwrap();
            let xa = Act::from_chw(&input, cin, h, w);
            // The same input as channels 2 .. 2 + cin of a wider activation (a concatenation's
            // slice), the other channels garbage that must not leak in.
            let mut wide = Act { h, w, c: cin + 3, data: vec![1e6; h * w * (cin + 3)] };
            for (px, v) in xa.data.chunks_exact(cin).enumerate() {
                wide.data[px * (cin + 3) + 2..px * (cin + 3) + 2 + cin].copy_from_slice(v);
            }
            let (oh, ow) = layer.out_hw(h, w);
            let ldc = cout + 5;
            for input_view in [xa.view(), wide.slice(2, cin)] {
                let mut dst = vec![-7.0f32; oh * ow * ldc];
                layer.forward_into(input_view, &mut dst, ldc, 3, true);
                let got = Act { h: oh, w: ow, c: ldc, data: dst.clone() };
                let chw = got.to_chw();
                for co in 0..cout {
                    for i in 0..oh * ow {
                        let (g, e) = (chw[(co + 3) * oh * ow + i], want[co * oh * ow + i]);
                        assert!((g - e).abs() <= 1e-5, "({cin},{cout},{k},{s}) channel {co} pixel {i}: {g} vs {e}");
                    }
                }
                for px in 0..oh * ow {
                    for ch in (0..3).chain(cout + 3..ldc) {
                        assert_eq!(dst[px * ldc + ch], -7.0, "channel {ch} outside the slice was written");
                    }
                }
            }
        }
    }

    /// Output rows stored through a row map with gaps (`forward_into_rows`): each output row
    /// where the map puts it, equal bit for bit to the plain convolution's row (and the same on
    /// the calling thread alone, `forward_into_here`), the gap rows and the rows past the last
    /// untouched; for the 3×3 stride-2 and stride-1 paths and the im2col one (5×5).
    #[test]
    fn convolution_through_a_row_map_places_each_row() {
        let d = Device::flex();
        for (cin, cout, k, s, h, w) in [(5, 7, 3, 2, 13, 9), (4, 9, 3, 1, 5, 8), (3, 4, 5, 1, 6, 7)] {
            let p = k / 2;
            let conv = Conv2dConfig::new([cin, cout], [k, k]).with_stride([s, s]).with_padding(PaddingConfig2d::Explicit(p, p, p, p)).init(&d);
            let layer = ConvLayer::from_burn(&conv).unwrap();
            let xa = Act::from_chw(&rand(cin * h * w, 77), cin, h, w);
            let (oh, ow) = layer.out_hw(h, w);
            let mut plain = vec![0.0f32; oh * ow * cout];
            layer.forward_into(xa.view(), &mut plain, cout, 0, true);
            let mut here = vec![0.0f32; oh * ow * cout];
            layer.forward_into_here(xa.view(), &mut here, cout, 0, true);
            assert_eq!(plain, here, "({cin},{cout},{k},{s}): on the calling thread");
            // Output row y to destination row 2y + (y ≥ 2) (gaps after rows 0, 1, 2, ...), two
            // spare rows past the last.
            let rows: Vec<u32> = (0..oh as u32).map(|y| 2 * y + (y >= 2) as u32).collect();
            let dh = *rows.last().unwrap() as usize + 3;
            let mut dst = vec![f32::NAN; dh * ow * cout];
            layer.forward_into_rows(xa.view(), &mut dst, cout, 0, true, &rows);
            for r in 0..dh {
                let got = &dst[r * ow * cout..(r + 1) * ow * cout];
                match rows.iter().position(|&m| m as usize == r) {
                    Some(y) => assert_eq!(got, &plain[y * ow * cout..(y + 1) * ow * cout], "({cin},{cout},{k},{s}): output row {y} at row {r}"),
                    None => assert!(got.iter().all(|v| v.is_nan()), "({cin},{cout},{k},{s}): gap row {r} written"),
                }
            }
        }
    }

    /// A 3×3 convolution of `[x | e]` read from its two parts (`forward_into_cat`) is the
    /// convolution of the concatenation built first, bit for bit (stride 1 and 2; the second
    /// part a channel slice of a wider activation); the other shapes do not take two parts.
    #[test]
    fn convolution_of_two_parts_equals_that_of_their_concatenation() {
        let d = Device::flex();
        for (ca, cb, cout, s, h, w) in [(5, 3, 7, 1, 9, 11), (4, 4, 9, 2, 13, 10), (40, 4, 24, 1, 12, 12)] {
            let cin = ca + cb;
            let conv = Conv2dConfig::new([cin, cout], [3, 3]).with_stride([s, s]).with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1)).init(&d);
            let layer = ConvLayer::from_burn(&conv).unwrap();
            let cat = Act::from_chw(&rand(cin * h * w, 31), cin, h, w);
            // The first part alone, the second as channels 2 .. 2 + cb of a wider activation.
            let mut a = Act::zeros(h, w, ca);
            let mut b = Act::zeros(h, w, cb + 3);
            for px in 0..h * w {
                a.data[px * ca..(px + 1) * ca].copy_from_slice(&cat.data[px * cin..px * cin + ca]);
                b.data[px * (cb + 3) + 2..px * (cb + 3) + 2 + cb].copy_from_slice(&cat.data[px * cin + ca..(px + 1) * cin]);
            }
            let (oh, ow) = layer.out_hw(h, w);
            let mut want = vec![0.0f32; oh * ow * cout];
            layer.forward_into(cat.view(), &mut want, cout, 0, true);
            assert!(layer.takes_two_parts(w));
            let mut got = vec![f32::NAN; oh * ow * (cout + 1)];
            layer.forward_into_cat(a.view(), b.slice(2, cb), &mut got, cout + 1, 1, true);
            for (px, g) in got.chunks_exact(cout + 1).enumerate() {
                assert!(g[0].is_nan(), "({ca}+{cb}, s{s}): channel outside the slice written");
                assert_eq!(&g[1..], &want[px * cout..(px + 1) * cout], "({ca}+{cb}, s{s}): pixel {px}");
            }
        }
        let one = ConvLayer::from_burn(&Conv2dConfig::new([4, 4], [1, 1]).init(&d)).unwrap();
        assert!(!one.takes_two_parts(16), "a 1×1 convolution reads its input where it lies");
    }

    /// A convolution stored up-sampled (`forward_into_resized`) equals the convolution into a
    /// temporary then [`resize_into`] — the same floats in the same places, bit for bit — for each
    /// conv path (3×3 stride 1 and 2, 1×1, im2col) and the network's factors (×2, ×4) and odd
    /// ones (13 → 25, 7 → 25), with several tiles; the channels outside the slice untouched.
    #[test]
    fn convolution_stored_resized_equals_conv_then_resize() {
        let d = Device::flex();
        for &(cin, cout, k, s, h, w, dh, dw) in &[
            (6, 24, 3, 1, 50, 50, 100, 100),
            (8, 24, 3, 2, 26, 26, 25, 25),
            (5, 16, 3, 1, 25, 25, 100, 100),
            (9, 7, 1, 1, 7, 7, 25, 25),
            (4, 8, 3, 2, 5, 5, 9, 9),
            (12, 32, 3, 2, 50, 48, 50, 48),
        ] {
            let p = k / 2;
            let conv = Conv2dConfig::new([cin, cout], [k, k]).with_stride([s, s]).with_padding(PaddingConfig2d::Explicit(p, p, p, p)).init(&d);
            let layer = ConvLayer::from_burn(&conv).unwrap();
            let x = Act::from_chw(&rand(cin * h * w, (cin * 17 + dh) as u64), cin, h, w);
            let (oh, ow) = layer.out_hw(h, w);
            assert!(oh <= dh && ow <= dw);
            let ldc = cout + 4;
            let mut want = vec![-3.0f32; dh * dw * ldc];
            let t = layer.forward(x.view(), true);
            resize_into(t.view(), dh, dw, &mut want, ldc, 1);
            let mut got = vec![-3.0f32; dh * dw * ldc];
            layer.forward_into_resized(x.view(), &mut got, ldc, 1, true, (dh, dw));
            assert_eq!(got, want, "({cin},{cout},{k},{s}) {h}×{w} → {dh}×{dw}");
            assert!(got.iter().any(|v| *v > 0.0), "a zero output tests nothing");
        }
    }

    /// The sparse channels-first path equals the dense one within float rounding (the same sums
    /// in another order): on an occupancy-like input (1–2 % ones), on a dense random one with
    /// negative values, a −0.0 and odd sizes, for 3×3 stride 2 (the lidar stem) and stride 1, into
    /// a channel slice whose other channels stay untouched.
    #[test]
    fn sparse_input_convolution_equals_the_dense_one() {
        let d = Device::flex();
        for &(cin, cout, s, h, w, density) in &[(30, 32, 2, 40, 38, 0.015f32), (6, 16, 2, 17, 23, 1.0), (5, 8, 1, 13, 11, 0.05), (3, 24, 1, 9, 40, 1.0)] {
            let conv = Conv2dConfig::new([cin, cout], [3, 3]).with_stride([s, s]).with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1)).init(&d);
            let layer = ConvLayer::from_burn(&conv).unwrap();
            let noise = rand(cin * h * w, (cin * 5 + h) as u64);
            let mut input: Vec<f32> = if density < 1.0 {
                noise.iter().map(|v| if (*v + 1.0) * 0.5 < density { 1.0 } else { 0.0 }).collect()
            } else {
                noise.clone()
            };
            input[7] = -0.0;
            let (oh, ow) = layer.out_hw(h, w);
            let ldc = cout + 3;
            let mut want = vec![-5.0f32; oh * ow * ldc];
            layer.forward_into(Act::from_chw(&input, cin, h, w).view(), &mut want, ldc, 2, true);
            let mut got = vec![-5.0f32; oh * ow * ldc];
            layer.forward_sparse_chw(&input, [cin, h, w], &mut got, ldc, 2, true);
            for px in 0..oh * ow {
                for ch in 0..ldc {
                    let (g, e) = (got[px * ldc + ch], want[px * ldc + ch]);
                    if ch < 2 || ch >= cout + 2 {
                        assert_eq!(g, -5.0, "channel {ch} outside the slice written");
                    } else {
                        assert!((g - e).abs() <= 1e-5 * (1.0 + e.abs()), "({cin},{cout},s{s}) pixel {px} channel {ch}: {g} vs {e}");
                    }
                }
            }
            assert!(want.iter().any(|v| *v > 0.0), "a zero output tests nothing");
        }
    }

    /// Nearest resizing picks the pixels burn picks (exactly), for the network's factors and odd
    /// ones.
    #[test]
    fn resizing_equals_burns_nearest() {
        let d = Device::flex();
        for &(c, h, w, oh, ow) in &[(4, 13, 13, 25, 25), (3, 7, 7, 25, 25), (2, 50, 50, 100, 100), (5, 6, 9, 13, 20)] {
            let input = rand(c * h * w, (h * 7 + ow) as u64);
            let x = Tensor::<4>::from_data(TensorData::new(input.clone(), [1, c, h, w]), &d);
            let want = burn_chw(interpolate(x, InterpolateOptions::new(InterpolateMode::Nearest).with_output_size([oh, ow])));
            let a = Act::from_chw(&input, c, h, w);
            let mut dst = vec![0.0; oh * ow * c];
            resize_into(a.view(), oh, ow, &mut dst, c, 0);
            assert_eq!(Act { h: oh, w: ow, c, data: dst }.to_chw(), want, "[{c},{h},{w}] -> [{oh},{ow}]");
        }
    }

    /// A buffer comes back only for its own size (so misfits cannot pile up), the most recently
    /// given first; the pool keeps at most `POOL_BUFFERS`; a scratch buffer keeps its contents
    /// and its capacity.
    #[test]
    fn pool_hands_buffers_back_by_exact_size() {
        let pool = Pool::default();
        let mut a = pool.take(10);
        a[3] = 7.0;
        let ptr = a.as_ptr();
        pool.give(a);
        let b = pool.take(5);
        assert_eq!((b.len(), pool.kept()), (5, 1), "a 10-float buffer is not handed out for 5");
        let c = pool.take(10);
        assert_eq!((c.as_ptr(), c[3], pool.kept()), (ptr, 7.0, 0), "the same buffer, as it was left");
        for n in 1..=POOL_BUFFERS + 5 {
            pool.give(vec![0.0; n]);
        }
        assert_eq!(pool.kept(), POOL_BUFFERS);
        assert_eq!(pool.take(1).len(), 1);
        assert_eq!(pool.kept(), POOL_BUFFERS, "the oldest (size 1) went: the 1-float buffer was new");
        // A kept buffer grows to the next power of two and stays for smaller sizes.
        let mut v = vec![1.0f32; 2];
        fit(&mut v, 6);
        let ptr = v.as_ptr();
        assert_eq!((v.len(), v.capacity()), (6, 8));
        fit(&mut v, 8);
        assert_eq!((v.len(), v.as_ptr()), (8, ptr), "grown to 8 for 6 floats: no new buffer for 8");
        fit(&mut v, 3);
        assert_eq!((v.len(), v.as_ptr()), (3, ptr));
    }

    #[test]
    fn layout_round_trip() {
        let v = rand(3 * 5 * 7, 1);
        let a = Act::from_chw(&v, 3, 5, 7);
        assert_eq!(a.data[(2 * 7 + 4) * 3 + 1], v[(5 + 2) * 7 + 4], "pixel (2, 4) channel 1");
        assert_eq!(a.to_chw(), v);
    }

    /// A sparse channels-first input (most 16-pixel blocks zero, a few values, a −0.0 and a NaN
    /// among them; rows not a multiple of 16) converted into a buffer full of other values: every
    /// float lands where the dense rule puts it, bit for bit.
    #[test]
    fn sparse_input_converts_bit_for_bit() {
        let (c, h, w) = (5, 6, 37);
        let mut v = vec![0.0f32; c * h * w];
        for (i, x) in [(3, 1.5), (40, -2.0), (111, -0.0), (200, f32::NAN), (c * h * w - 1, 7.0), (36, 0.25)] {
            v[i] = x;
        }
        let a = Act::from_chw_in(&v, c, h, w, vec![9.0; c * h * w]);
        for ch in 0..c {
            for y in 0..h {
                for x in 0..w {
                    assert_eq!(a.data[(y * w + x) * c + ch].to_bits(), v[(ch * h + y) * w + x].to_bits(), "[{ch}, {y}, {x}]");
                }
            }
        }
    }
}
