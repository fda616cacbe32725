//! The radar feature module of [`crate::model::radar::RadarFeatures`] (paper §3.2) on the host,
//! channels-last, as products over the associated slots only.
//!
//! burn's module runs, per sweep m, `g^m = L2_m(ReLU(L1_m(f)))` on the sweep's slots, sums each
//! cell's slot outputs into its slice of a `[U, M·C]` concatenation, and the temporal MLP
//! `T2(ReLU(T1(·)))` on that. `L2_m` and `T1` are both linear with no activation between, so
//! `T1(concat) = b_T1 + Σ_m Σ_{slots s of m in the cell} (h_s · (W2_m · T1_m) + b2_m · T1_m)`,
//! where `T1_m` is the block of `T1`'s rows that reads sweep m's slice and `h_s` the slot's
//! hidden row. Here each slot's hidden row goes straight through the folded `[H, T]` product
//! `A_m = W2_m · T1_m` (computed once, in f64, when the weights are loaded), its rows are added
//! into their cell's temporal pre-activation, and only `T2` runs per cell. That does the work of
//! the slots that exist: no zero-filled concatenation and no temporal products on the zero
//! slices of sweeps a cell has no slot in (most of them: a cell has a slot in ~3 of 5 sweeps on
//! the compact preset), and the slot products split into even chunks across the threads instead
//! of one task per sweep.
//!
//! Why: on burn the module is a dozen small ops (uploads of the slots, two linears per sweep, a
//! scatter-add per sweep, a concatenation, the temporal linears, a dense fill and a scatter, a
//! permute to channels-first) whose fixed costs were most of radar's share of a run
//! (BENCHMARKS.md). Here it reads [`RadarSlots`] where the features stage left them and writes
//! the `[Hr, Wr, R]` activation the dense layers take.

use rayon::prelude::*;

use super::conv::{fit, with_thread_kept, Act, Kept, Pool};
use super::header::Dense;
use crate::model::input::RadarSlots;
use crate::model::radar::RadarFeatures;

thread_local! {
    /// Each thread's hidden rows of the spatial MLP for one chunk of slots, or its
    /// pre-activations of the temporal MLP for one chunk of cells.
    static HIDDEN: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Slots per parallel chunk of the spatial products (a chunk may span two sweeps).
const SLOTS_PER_CHUNK: usize = 512;

/// Active cells per parallel chunk of the per-cell sums and the temporal MLP's last layer.
const CELLS_PER_CHUNK: usize = 512;

/// The radar module's weights in the native layout (burn's `[in, out]` linears as they are).
#[derive(Debug, Clone)]
pub struct NativeRadar {
    /// Per sweep, `g^m`'s first layer `L1_m` (ReLU after it).
    spatial: Vec<Dense>,
    /// Per sweep, `L2_m` folded into its block of `T1`: weights `W2_m · T1_m` `[H, T]`, bias
    /// `b2_m · T1_m` `[T]`.
    folded: Vec<Dense>,
    /// `T1`'s own bias `[T]`: every active cell's pre-activation starts from it.
    t1_bias: Vec<f32>,
    t2: Dense,
    /// The temporal MLP on an all-zero input: the value of every cell without slots.
    background: Vec<f32>,
    /// The output's buffer, reused from one frame to the next.
    pool: Pool,
    /// Per thread's part of the slots, the sums of its slots' contributions to each active
    /// cell's temporal pre-activation `[U, T]`, kept from one frame to the next.
    accs: Kept<Vec<Vec<f32>>>,
    /// The active cells' outputs `[U, R]`, kept.
    fused: Kept<Vec<f32>>,
}

/// `L2`'s weights `[H, C]` times sweep m's block of `T1` `[C, T]`, and `L2`'s bias `[C]` times
/// the same block: the folded layer, accumulated in f64.
fn fold(l2: &Dense, t1_block: &[f32], t: usize) -> Dense {
    let (h, c) = (l2.d_in, l2.d_out);
    let mut w = vec![0.0f32; h * t];
    for i in 0..h {
        for j in 0..t {
            w[i * t + j] = (0..c).map(|p| l2.w[i * c + p] as f64 * t1_block[p * t + j] as f64).sum::<f64>() as f32;
        }
    }
    let b = (0..t).map(|j| (0..c).map(|p| l2.b[p] as f64 * t1_block[p * t + j] as f64).sum::<f64>() as f32).collect();
    Dense::new(w, b, h, t)
}

impl NativeRadar {
    /// Copies the weights out of burn's module (`None` when they cannot be read back or the
    /// layers do not chain).
    pub(crate) fn from_burn(m: &RadarFeatures) -> Option<NativeRadar> {
        let layers = m.spatial.iter().map(|g| Some((Dense::from_burn(&g.l1)?, Dense::from_burn(&g.l2)?))).collect::<Option<Vec<_>>>()?;
        let (t1, t2) = (Dense::from_burn(&m.t1)?, Dense::from_burn(&m.t2)?);
        let c = layers.first().map_or(0, |(_, l2)| l2.d_out);
        let chained = !layers.is_empty() && layers.iter().all(|(l1, l2)| l1.d_out == l2.d_in && l2.d_out == c) && t1.d_in == layers.len() * c && t1.d_out == t2.d_in;
        if !chained {
            return None;
        }
        let t = t1.d_out;
        let background = t2.forward(&t1.forward(&vec![0.0; t1.d_in], 1, true), 1, false);
        let folded = layers.iter().enumerate().map(|(i, (_, l2))| fold(l2, &t1.w[i * c * t..(i + 1) * c * t], t)).collect();
        let spatial = layers.into_iter().map(|(l1, _)| l1).collect();
        Some(NativeRadar { spatial, folded, t1_bias: t1.b, t2, background, pool: Pool::default(), accs: Default::default(), fused: Default::default() })
    }

    /// Output channels R.
    pub fn output_dim(&self) -> usize {
        self.t2.d_out
    }

    /// Sweeps M.
    pub fn sweeps(&self) -> usize {
        self.spatial.len()
    }

    /// The module on one frame's slots → `[Hr, Wr, R]`. `None` when `slots` is not one frame of
    /// this module's sweeps and edge-feature width.
    pub fn forward(&self, slots: &RadarSlots) -> Option<Act> {
        self.forward_marked(slots, &mut |_, _| {})
    }

    /// [`Self::forward`] calling `mark("radar_module", step)` as each step ends (the background
    /// fill, the spatial MLPs with the folded products summed per cell, the temporal MLP's
    /// ReLU and last layer (`temporal_mlp`), the scatter), for per-step timing; the same
    /// computation.
    pub fn forward_marked(&self, slots: &RadarSlots, mark: &mut dyn FnMut(&'static str, &'static str)) -> Option<Act> {
        let (batch, h, w) = slots.grid();
        let ms = self.spatial.len();
        if batch != 1 || slots.sweeps() != ms {
            return None;
        }
        let d_in = self.spatial[0].d_in;
        if (0..ms).any(|m| {
            let (f, cell) = slots.sweep(m);
            f.len() != cell.len() * d_in
        }) {
            return None;
        }
        let (t, r) = (self.t1_bias.len(), self.t2.d_out);
        let cells = slots.active_cells();
        let u = cells.len();
        // Every cell first takes the background, as burn's dense fill does.
        let mut out = self.pool.act(h, w, r);
        for px in out.data.chunks_exact_mut(r) {
            super::conv::copy_run(px, &self.background);
        }
        mark("radar_module", "background");
        if u == 0 {
            return Some(out);
        }
        // Spatial: every slot's hidden row and its folded contribution, the slots of all sweeps
        // (sweep-major, slot order) in one contiguous part per thread, each part in chunks; each
        // chunk's contributions are added at once into the part's own `[U, T]` pre-activation
        // buffer (≈ 0.5 MB on the compact preset: it stays in the thread's L2, where a `[S, T]`
        // buffer of every slot's row, gathered per cell afterwards, was a scattered read of
        // 1.8 MB).
        let total: usize = (0..ms).map(|m| slots.sweep(m).1.len()).sum();
        let parts = rayon::current_num_threads().clamp(1, total.div_ceil(SLOTS_PER_CHUNK).max(1));
        let per_part = total.div_ceil(parts);
        let mut accs = self.accs.take();
        accs.resize_with(parts, Vec::new);
        accs.par_iter_mut().enumerate().for_each(|(pi, acc)| {
            fit(acc, u * t);
            acc.fill(0.0);
            let (part_lo, part_hi) = (pi * per_part, ((pi + 1) * per_part).min(total));
            with_thread_kept(&HIDDEN, |buf| {
                let (mut g, mut first) = (part_lo, 0); // g: next slot, first: the sweep's first slot
                for m in 0..ms {
                    let (f, cell) = slots.sweep(m);
                    let last = first + cell.len();
                    while g < last && g < part_hi {
                        let (lo, hi) = (g - first, (g + SLOTS_PER_CHUNK).min(last).min(part_hi) - first);
                        let n = hi - lo;
                        // [n, H] hidden rows, then [n, T] contributions, in the thread's buffer.
                        let hd = self.spatial[m].d_out;
                        fit(buf, n * (hd + t));
                        let (hidden, contrib) = buf.split_at_mut(n * hd);
                        self.spatial[m].forward_to(&f[lo * d_in..hi * d_in], n, true, hidden);
                        self.folded[m].forward_to(hidden, n, false, &mut contrib[..n * t]);
                        for (row, &a) in contrib.chunks_exact(t).zip(&cell[lo..hi]) {
                            let dst = &mut acc[a as usize * t..(a as usize + 1) * t];
                            for (d, v) in dst.iter_mut().zip(row) {
                                *d += *v;
                            }
                        }
                        g += n;
                    }
                    first = last;
                }
            });
        });
        mark("radar_module", "spatial_mlps");
        // Per chunk of active cells, in parallel: each cell's pre-activation (T1's bias plus the
        // parts' sums), its ReLU, and T2, into the kept output.
        let mut fused = self.fused.take();
        fit(&mut fused, u * r);
        let accs_ref = &accs;
        fused.par_chunks_mut(CELLS_PER_CHUNK * r).enumerate().for_each(|(ci, dst)| {
            let (c0, n) = (ci * CELLS_PER_CHUNK, dst.len() / r);
            with_thread_kept(&HIDDEN, |pre| {
                fit(pre, n * t);
                for (i, row) in pre.chunks_exact_mut(t).enumerate() {
                    row.copy_from_slice(&self.t1_bias);
                    for acc in accs_ref {
                        for (d, v) in row.iter_mut().zip(&acc[(c0 + i) * t..(c0 + i + 1) * t]) {
                            *d += *v;
                        }
                    }
                    for v in row.iter_mut() {
                        *v = v.max(0.0);
                    }
                }
                self.t2.forward_to(pre, n, false, dst);
            });
        });
        self.accs.put(accs);
        mark("radar_module", "temporal_mlp");
        for (row, &flat) in fused.chunks_exact(r).zip(cells) {
            super::conv::copy_run(&mut out.data[flat as usize * r..][..r], row);
        }
        self.fused.put(fused);
        mark("radar_module", "scatter");
        Some(out)
    }

    /// Gives an output back for the next frame to reuse.
    pub fn recycle(&self, out: Act) {
        self.pool.give_act(out);
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::radar::RadarFeaturesConfig;
    use burn::prelude::*;

    /// Random slots over a 9 × 11 grid, three sweeps (one of them empty), several slots per cell
    /// in some cells, and a frame of more slots than one chunk of the products: the module equals burn's within 1e-5 everywhere, background cells included;
    /// no slots at all gives the background alone.
    #[test]
    fn radar_module_equals_burns() {
        let d = Device::flex();
        let module = RadarFeaturesConfig::new(3).with_hidden(12).with_spatial_dim(6).with_output_dim(5).with_temporal_hidden(Some(7)).init(&d);
        let native = NativeRadar::from_burn(&module).expect("chained layers");
        assert_eq!((native.sweeps(), native.output_dim()), (3, 5));
        let (h, w) = (9, 11);
        let mut state = 11u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as usize
        };
        // The second case spans several chunks of the slot products, one of them across two sweeps.
        for slots_per_sweep in [[40, 0, 17], [700, 390, 9], [0, 0, 0]] {
            let mut slots = RadarSlots::new(1, 3, h, w);
            for (m, &n) in slots_per_sweep.iter().enumerate() {
                for _ in 0..n {
                    let cell = next() % 30; // crowded: several slots per cell
                    let f: Vec<f32> = (0..7).map(|_| (next() % 2000) as f32 / 40.0 - 25.0).collect();
                    slots.push(0, m, cell, &f);
                }
            }
            let got = native.forward(&slots).expect("one frame");
            assert_eq!((got.h, got.w, got.c), (h, w, 5));
            let want = module.forward(&slots.clone().into_batch(&d)).into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let chw = got.to_chw();
            let diff = chw.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
            assert!(diff <= 1e-5, "{slots_per_sweep:?}: differs by {diff}");
            // Cells without slots are the background exactly; with slots, the cells differ from
            // it (else the comparison would not see the spatial MLPs at all).
            let bg = &native.background;
            let active: std::collections::HashSet<i64> = slots.active_cells().iter().copied().collect();
            let mut differing = 0;
            for (p, px) in got.data.chunks_exact(5).enumerate() {
                if active.contains(&(p as i64)) {
                    differing += px.iter().zip(bg).any(|(a, b)| (a - b).abs() > 1e-4) as usize;
                } else {
                    assert_eq!(px, bg.as_slice(), "cell {p}");
                }
            }
            assert_eq!(differing > 0, !active.is_empty(), "{differing} of {} active cells differ from the background", active.len());
            // The next case (no slots) gets this output's buffer back as it is: none of these
            // values may survive into it.
            native.recycle(got);
        }
        // Not one frame, or not this module's sweeps: refused.
        assert!(native.forward(&RadarSlots::new(2, 3, h, w)).is_none());
        assert!(native.forward(&RadarSlots::new(1, 4, h, w)).is_none());
    }
}
