//! The radar feature module of [`crate::model::radar::RadarFeatures`] (paper §3.2) on the host,
//! channels-last: each sweep's spatial MLP `g^m` on its associated slots as two gemms, the sums
//! over each cell's slots, the temporal MLP on the active cells, and the grid filled with the
//! temporal MLP's value for an all-zero input everywhere else.
//!
//! Why: on burn the module is a dozen small ops (uploads of the slots, two linears per sweep, a
//! scatter-add per sweep, a concatenation, the temporal linears, a dense fill and a scatter, a
//! permute to channels-first) whose fixed costs were most of radar's share of a run
//! (BENCHMARKS.md). Here it reads [`RadarSlots`] where the features stage left them and writes
//! the `[Hr, Wr, R]` activation the dense layers take.

use rayon::prelude::*;

use super::conv::{with_thread_kept, Act, Kept, Pool, Scratch};
use super::header::Dense;
use crate::model::input::RadarSlots;
use crate::model::radar::RadarFeatures;

thread_local! {
    /// Each thread's hidden and output rows of the temporal MLP for one chunk of cells.
    static HIDDEN: std::cell::RefCell<(Vec<f32>, Vec<f32>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// Active cells per parallel chunk of the temporal MLP.
const CELLS_PER_CHUNK: usize = 256;

/// The radar module's weights in the native layout (burn's `[in, out]` linears as they are).
#[derive(Debug, Clone)]
pub struct NativeRadar {
    /// Per sweep, `g^m`'s two layers.
    spatial: Vec<(Dense, Dense)>,
    t1: Dense,
    t2: Dense,
    /// The temporal MLP on an all-zero input: the value of every cell without slots.
    background: Vec<f32>,
    /// The output's buffer, reused from one frame to the next.
    pool: Pool,
    /// The per-cell concatenation `[U, M·C]` (U changes from frame to frame).
    cat: Scratch,
    /// Per sweep, `g^m`'s hidden and output rows, kept from one frame to the next.
    sweep_bufs: Kept<Vec<(Vec<f32>, Vec<f32>)>>,
    /// The temporal MLP's output `[U, R]`, kept from one frame to the next.
    fused: Kept<Vec<f32>>,
}

impl NativeRadar {
    /// Copies the weights out of burn's module (`None` when they cannot be read back or the
    /// layers do not chain).
    pub(crate) fn from_burn(m: &RadarFeatures) -> Option<NativeRadar> {
        let spatial = m.spatial.iter().map(|g| Some((Dense::from_burn(&g.l1)?, Dense::from_burn(&g.l2)?))).collect::<Option<Vec<_>>>()?;
        let (t1, t2) = (Dense::from_burn(&m.t1)?, Dense::from_burn(&m.t2)?);
        let c = spatial.first().map_or(0, |(_, l2)| l2.d_out);
        let chained = !spatial.is_empty() && spatial.iter().all(|(l1, l2)| l1.d_out == l2.d_in && l2.d_out == c) && t1.d_in == spatial.len() * c && t1.d_out == t2.d_in;
        if !chained {
            return None;
        }
        let background = t2.forward(&t1.forward(&vec![0.0; t1.d_in], 1, true), 1, false);
        Some(NativeRadar { spatial, t1, t2, background, pool: Pool::default(), cat: Scratch::default(), sweep_bufs: Default::default(), fused: Default::default() })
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
    /// fill, the spatial MLPs, the per-cell sums, the temporal MLP, the scatter), for per-step
    /// timing; the same computation.
    pub fn forward_marked(&self, slots: &RadarSlots, mark: &mut dyn FnMut(&'static str, &'static str)) -> Option<Act> {
        let (batch, h, w) = slots.grid();
        let ms = self.spatial.len();
        if batch != 1 || slots.sweeps() != ms {
            return None;
        }
        let c = self.spatial[0].1.d_out;
        let r = self.t2.d_out;
        let cells = slots.active_cells();
        let u = cells.len();
        // Every cell first takes the background, as burn's dense fill does.
        let mut out = self.pool.act(h, w, r);
        for px in out.data.chunks_exact_mut(r) {
            px.copy_from_slice(&self.background);
        }
        mark("radar_module", "background");
        if u == 0 {
            return Some(out);
        }
        // Spatial: per sweep, g^m on its slots (the sweeps in parallel), then each slot's output
        // added to its cell's slice of the concatenation [U, M·C], in slot order.
        let d_in = self.spatial[0].0.d_in;
        let mut bufs = self.sweep_bufs.take();
        bufs.resize_with(ms, Default::default);
        let ok = bufs.par_iter_mut().enumerate().all(|(m, (hidden, g))| {
            let (f, cell) = slots.sweep(m);
            let s = cell.len();
            if f.len() != s * d_in {
                return false;
            }
            let (l1, l2) = &self.spatial[m];
            l1.forward_into(f, s, true, hidden);
            l2.forward_into(hidden, s, false, g);
            true
        });
        mark("radar_module", "spatial_mlps");
        if !ok {
            self.sweep_bufs.put(bufs);
            return None;
        }
        let mut fused = self.fused.take();
        {
            self.cat.with_len(u * ms * c, |cat| {
                // The per-cell sums, sweep by sweep in slot order. (Blocks of cells in parallel,
                // each scanning every slot for its own, measured no faster: 2026-12-16.)
                let row = ms * c;
                cat.fill(0.0);
                for (m, (_, g)) in bufs.iter().enumerate() {
                    let (_, cell) = slots.sweep(m);
                    for (v, &a) in g.chunks_exact(c).zip(cell) {
                        for (d, v) in cat[a as usize * row + m * c..][..c].iter_mut().zip(v) {
                            *d += *v;
                        }
                    }
                }
                mark("radar_module", "cell_sums");
                // Temporal on the active cells, in parallel chunks, into the kept output.
                super::conv::fit(&mut fused, u * r);
                fused.par_chunks_mut(CELLS_PER_CHUNK * r).zip(cat.par_chunks(CELLS_PER_CHUNK * row)).for_each(|(dst, chunk)| {
                    let n = chunk.len() / row;
                    with_thread_kept(&HIDDEN, |(hidden, o)| {
                        self.t1.forward_into(chunk, n, true, hidden);
                        self.t2.forward_into(hidden, n, false, o);
                        dst.copy_from_slice(&o[..n * r]);
                    })
                });
            });
        }
        self.sweep_bufs.put(bufs);
        mark("radar_module", "temporal_mlp");
        // Scattered as burn does it: background + (fused − background).
        for (row, &flat) in fused[..u * r].chunks_exact(r).zip(cells) {
            let dst = &mut out.data[flat as usize * r..][..r];
            for ((d, f), b) in dst.iter_mut().zip(row).zip(&self.background) {
                *d += *f - *b;
            }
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
    /// in some cells: the module equals burn's within 1e-5 everywhere, background cells included;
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
        for slots_per_sweep in [[40, 0, 17], [0, 0, 0]] {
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
