//! The radar graph (paper §3.2, eq. 1): for each radar-grid cell `j` and sweep `m`, the set
//! `A_j^m` of its K nearest radar points within d radar cells of the cell centre, with the input
//! of the shared MLP `g`: the point feature `f_i = (x, y, RCS, v_x, v_y)` concatenated with the
//! offset `x_i − x_j` (point minus cell centre).
//!
//! Tensors (M sweeps, radar grid `Hr × Wr`, K neighbours, N points over all sweeps):
//! - `points [N, 5]`: x, y, RCS, v_x, v_y in the reference frame; `point_sweep [N]` its sweep.
//! - `index [M, Hr, Wr, K]` i32: the associated point's row in `points`, nearest first; −1 none.
//! - `features [M, Hr, Wr, K, 7]` f32: `f_i ⊕ (x_i − x_j)` for each slot, zeros where index is −1.
//! - `pairs`: the same associations sparse, per sweep the associated (cell, point) pairs in cell
//!   order (nearest first within a cell) with their 7 features — what the network consumes. The
//!   two dense tensors are a view of it, built only when asked for ([`build_graph_in`]'s `dense`:
//!   `Pipeline::inputs` and the C ABI's input tensors do; a run does not).
//!
//! Association visits, for each point, only the cells within d of it, so the cost is
//! `O(N · (2d+1)²)` rather than `O(cells · N)`. Equal distances keep the lower point index.

use rayon::prelude::*;

use crate::config::Config;
use crate::motion::RadarSweepPoints;

use super::Tensor;

/// Width of the per-slot feature vector: x, y, RCS, v_x, v_y, dx, dy.
pub const RADAR_FEATURE_DIM: usize = 7;
/// Width of the per-point feature vector: x, y, RCS, v_x, v_y.
pub const RADAR_POINT_DIM: usize = 5;

/// One sweep's associations, sparse: slot `s` associates point `point[s]` (its row in the
/// graph's `points`) with radar cell `cell[s] = row · Wr + col`, its edge features
/// `features[7s .. 7s + 7]`. Slots are in cell order, nearest first within a cell (at most K per
/// cell).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepPairs {
    /// `[S]` cell of each slot.
    pub cell: Vec<u32>,
    /// `[S]` point of each slot (row in `points`).
    pub point: Vec<i32>,
    /// `[S, 7]` edge features `f_i ⊕ (x_i − x_j)`.
    pub features: Vec<f32>,
}

impl SweepPairs {
    /// Slots.
    pub fn len(&self) -> usize {
        self.cell.len()
    }

    /// True without slots.
    pub fn is_empty(&self) -> bool {
        self.cell.is_empty()
    }

    fn clear(&mut self) {
        self.cell.clear();
        self.point.clear();
        self.features.clear();
    }
}

/// The radar graph.
#[derive(Debug, Clone, PartialEq)]
pub struct RadarGraph {
    /// `[N, 5]` point features.
    pub points: Tensor<f32>,
    /// `[N]` sweep of each point.
    pub point_sweep: Tensor<i32>,
    /// `[M, Hr, Wr, K]` associated point indices, −1 for none (shape `[0]`, no data, when the
    /// graph was built without its dense form).
    pub index: Tensor<i32>,
    /// `[M, Hr, Wr, K, 7]` MLP inputs (shape `[0]` without the dense form).
    pub features: Tensor<f32>,
    /// Per sweep (M entries), the associations sparse: what the network reads.
    pub pairs: Vec<SweepPairs>,
    /// The radar grid `(Hr, Wr)` the cells index.
    pub grid: (usize, usize),
    /// Number of (cell, sweep) pairs with at least one associated point.
    pub cells_associated: usize,
}

impl RadarGraph {
    /// Sweeps M (0 when radar is off).
    pub fn sweeps(&self) -> usize {
        self.pairs.len()
    }

    /// True when the dense `index` and `features` tensors were built.
    pub fn has_dense(&self) -> bool {
        self.index.shape.len() == 4
    }
}

/// Centre of radar cell `(row, col)` in the reference frame, metres.
#[inline]
pub fn cell_centre(cfg: &Config, row: usize, col: usize) -> (f32, f32) {
    let res = cfg.radar_resolution_m();
    ((cfg.lidar.x_min + (col as f64 + 0.5) * res) as f32, (cfg.lidar.y_min + (row as f64 + 0.5) * res) as f32)
}

/// Squared association radius in metres² (∞ when unbounded).
pub fn radius_sq(cfg: &Config) -> f32 {
    match cfg.radar.max_distance_cells {
        Some(d) => {
            let r = (d * cfg.radar_resolution_m()) as f32;
            r * r
        }
        None => f32::INFINITY,
    }
}

/// Builds the graph for the given sweeps (index 0 = the most recent), with its dense tensors.
pub fn build_graph(cfg: &Config, sweeps: &[RadarSweepPoints]) -> RadarGraph {
    build_graph_in(cfg, sweeps, Vec::new(), Vec::new(), Vec::new(), true)
}

thread_local! {
    /// Each thread's per-cell slot distances and points of one sweep, kept between sweeps and
    /// runs.
    static SCRATCH: std::cell::RefCell<(Vec<f32>, Vec<i32>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// The sizes of the graph's dense tensors for `sweeps` sweeps: `index` (i32) and `features`
/// (f32), elements.
pub fn graph_tensor_sizes(cfg: &Config, sweeps: usize) -> (usize, usize) {
    let d = cfg.dims();
    let slots = sweeps * d.radar_height * d.radar_width * cfg.radar.neighbors;
    (slots, slots * RADAR_FEATURE_DIM)
}

/// The cells `(c0, c1, r0, r1)` (inclusive) within the association radius `r` of the point
/// `(px, py)`, or `None` when the point's window misses the grid; every cell when `r` is ∞.
#[allow(clippy::too_many_arguments)]
fn cell_window(px: f32, py: f32, r: f32, res: f32, x0: f32, y0: f32, wr: usize, hr: usize) -> Option<(usize, usize, usize, usize)> {
    if !r.is_finite() {
        return Some((0, wr - 1, 0, hr - 1));
    }
    let c0 = ((px - r - x0) / res).floor().max(0.0);
    let c1 = ((px + r - x0) / res).floor().min(wr as f32 - 1.0);
    let r0 = ((py - r - y0) / res).floor().max(0.0);
    let r1 = ((py + r - y0) / res).floor().min(hr as f32 - 1.0);
    if c1 < c0 || r1 < r0 {
        return None;
    }
    Some((c0 as usize, c1 as usize, r0 as usize, r1 as usize))
}

/// Cells more per row of the K = 1 scratch lists than the grid has: the most lanes of a SIMD
/// vector (AVX-512's 16).
const NEAREST_ONE_PAD: usize = 16;

/// The K = 1 association of one sweep's points: for each point, each row of the cells within
/// the radius in whole SIMD vectors, a cell taking the point when it is within the radius and
/// strictly nearer than the cell's point so far (so equal distances keep the earlier point, as
/// the insertion for K > 1 does). A row's window is rounded up to whole vectors: the cells past
/// its end are more than the radius away (by half a cell at least) or the row's padding (centres
/// at +∞), so neither takes the point. The squared distance is `dx·dx + dy·dy` rounded as the
/// scalar expression is (a multiply, then an add: no fused multiply-add), so every SIMD level
/// gives the same associations. `dist`, `idx`: `[hr, wp]`; `cx`: `[wp]`.
struct NearestOne<'a> {
    s: &'a RadarSweepPoints,
    cx: &'a [f32],
    cy: &'a [f32],
    dist: &'a mut [f32],
    idx: &'a mut [i32],
    wr: usize,
    wp: usize,
    hr: usize,
    r: f32,
    r2: f32,
    res: f32,
    x0: f32,
    y0: f32,
}

impl pulp::WithSimd for NearestOne<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let NearestOne { s, cx, cy, dist, idx, wr, wp, hr, r, r2, res, x0, y0 } = self;
        let lanes = S::F32_LANES;
        assert!(lanes <= NEAREST_ONE_PAD && wp >= wr + lanes && cx.len() >= wp && dist.len() >= hr * wp && idx.len() >= hr * wp, "radar association: scratch rows too short");
        let r2v = simd.splat_f32s(r2);
        for i in 0..s.len() {
            let (px, py) = (s.x[i], s.y[i]);
            let Some((c0, c1, r0, r1)) = cell_window(px, py, r, res, x0, y0, wr, hr) else { continue };
            let (pxv, iv) = (simd.splat_f32s(px), simd.splat_i32s(i as i32));
            for row in r0..=r1 {
                let dy = py - cy[row];
                let dy2 = simd.splat_f32s(dy * dy);
                let n = (c1 - c0 + 1).next_multiple_of(lanes);
                let lo = row * wp + c0;
                let (d, _) = S::as_mut_simd_f32s(&mut dist[lo..lo + n]);
                let (ii, _) = S::as_mut_simd_i32s(&mut idx[lo..lo + n]);
                let (x, _) = S::as_simd_f32s(&cx[c0..c0 + n]);
                for ((d, ii), &x) in d.iter_mut().zip(ii.iter_mut()).zip(x) {
                    let dx = simd.sub_f32s(pxv, x);
                    let d2 = simd.add_f32s(simd.mul_f32s(dx, dx), dy2);
                    // The old values through `black_box`: otherwise LLVM turns each blend and its
                    // store into a masked store (`vmaskmovps`), microcoded on AMD's cores and
                    // most of this loop's time there; a blend and a whole store are cheap on all.
                    let (od, oi) = (std::hint::black_box(*d), std::hint::black_box(*ii));
                    let take = simd.and_m32s(simd.less_than_or_equal_f32s(d2, r2v), simd.less_than_f32s(d2, od));
                    *d = simd.select_f32s(take, d2, od);
                    *ii = simd.select_i32s(take, iv, oi);
                }
            }
        }
    }
}

/// [`build_graph`] into buffers of an earlier graph (from a [`crate::features::Spare`]:
/// `pairs` cleared and refilled, its lists' memory reused; `index_buf` and `features_buf`
/// with unspecified contents, grown when too small), the dense tensors only when `dense`
/// (without it they are left empty and their buffers dropped: hand none in).
///
/// Association visits, for each point, only the cells within d of it; each sweep's per-cell
/// nearest-K lists live in the thread's scratch (`Hr · Wr · K` distances and points), and the
/// associated cells are read out of it in cell order.
pub fn build_graph_in(cfg: &Config, sweeps: &[RadarSweepPoints], index_buf: Vec<i32>, features_buf: Vec<f32>, mut pairs: Vec<SweepPairs>, dense: bool) -> RadarGraph {
    let d = cfg.dims();
    let (hr, wr) = (d.radar_height, d.radar_width);
    let k = cfg.radar.neighbors;
    let m = sweeps.len();
    let cells = hr * wr;
    let n: usize = sweeps.iter().map(|s| s.len()).sum();
    let mut points = Tensor::<f32>::zeros(&[n, RADAR_POINT_DIM]);
    let mut point_sweep = Tensor::<i32>::zeros(&[n]);
    let mut offsets = Vec::with_capacity(m);
    let mut o = 0usize;
    for (si, s) in sweeps.iter().enumerate() {
        offsets.push(o);
        for i in 0..s.len() {
            let row = &mut points.data[(o + i) * RADAR_POINT_DIM..(o + i + 1) * RADAR_POINT_DIM];
            row.copy_from_slice(&[s.x[i], s.y[i], s.rcs[i], s.vx[i], s.vy[i]]);
            point_sweep.data[o + i] = si as i32;
        }
        o += s.len();
    }
    // Cell centres by column and by row (the values `cell_centre` gives).
    // With K = 1 each row of the scratch lists has `NEAREST_ONE_PAD` cells more than the grid
    // (`wp`), their centres at +∞ (never within reach), so that a point's window of a row is
    // whole SIMD vectors ([`NearestOne`]).
    let wp = if k == 1 { wr + NEAREST_ONE_PAD } else { wr };
    let cx: Vec<f32> = (0..wp).map(|c| if c < wr { cell_centre(cfg, 0, c).0 } else { f32::INFINITY }).collect();
    let cy: Vec<f32> = (0..hr).map(|r| cell_centre(cfg, r, 0).1).collect();
    let r2 = radius_sq(cfg);
    let r = r2.sqrt();
    let res = cfg.radar_resolution_m() as f32;
    let (x0, y0) = (cfg.lidar.x_min as f32, cfg.lidar.y_min as f32);
    pairs.resize_with(m, SweepPairs::default);
    let assoc: Vec<usize> = pairs
        .par_iter_mut()
        .enumerate()
        .map(|(si, out)| {
            out.clear();
            let s = &sweeps[si];
            if s.is_empty() || cells == 0 {
                return 0;
            }
            // Taken out of the thread's slot (not borrowed: rayon may run another sweep here).
            let (mut dist, mut idx) = SCRATCH.take();
            dist.clear();
            dist.resize(hr * wp * k, f32::INFINITY);
            idx.clear();
            idx.resize(hr * wp * k, -1);
            if k == 1 {
                // One neighbour (the presets' K): each point's rows of cells in SIMD.
                pulp::Arch::new().dispatch(NearestOne { s, cx: &cx, cy: &cy, dist: &mut dist, idx: &mut idx, wr, wp, hr, r, r2, res, x0, y0 });
            } else {
                for i in 0..s.len() {
                    let (px, py) = (s.x[i], s.y[i]);
                    let Some((c0, c1, r0, r1)) = cell_window(px, py, r, res, x0, y0, wr, hr) else { continue };
                    for row in r0..=r1 {
                        let dy = py - cy[row];
                        for col in c0..=c1 {
                            let dx = px - cx[col];
                            let d2 = dx * dx + dy * dy;
                            if d2 > r2 {
                                continue;
                            }
                            let base = (row * wp + col) * k;
                            let slot = &mut dist[base..base + k];
                            if d2 >= slot[k - 1] {
                                continue;
                            }
                            // Insert keeping (distance, index) order: ties stay behind earlier points.
                            let mut p = k - 1;
                            while p > 0 && d2 < slot[p - 1] {
                                slot[p] = slot[p - 1];
                                idx[base + p] = idx[base + p - 1];
                                p -= 1;
                            }
                            slot[p] = d2;
                            idx[base + p] = i as i32;
                        }
                    }
                }
            }
            // The associated cells in cell order, their points nearest first, global indices.
            let off = offsets[si] as i32;
            let mut associated = 0;
            // The pairs counted first and stored by index (no growth check per pair), by row
            // and column (no division per cell); a row without any point skipped whole.
            let n = idx.iter().filter(|&&j| j >= 0).count();
            out.cell.resize(n, 0);
            out.point.resize(n, 0);
            out.features.resize(n * RADAR_FEATURE_DIM, 0.0);
            let mut q = 0;
            for (row, (row_idx, &ccy)) in idx.chunks_exact(wp * k).zip(&cy).enumerate() {
                let row_idx = &row_idx[..wr * k];
                if row_idx.iter().all(|&j| j < 0) {
                    continue;
                }
                for (col, (list, &ccx)) in row_idx.chunks_exact(k).zip(&cx).enumerate() {
                    if list[0] < 0 {
                        continue;
                    }
                    associated += 1;
                    let cell = (row * wr + col) as u32;
                    for &j in list.iter().take_while(|&&j| j >= 0) {
                        let i = j as usize;
                        let (x, y) = (s.x[i], s.y[i]);
                        out.cell[q] = cell;
                        out.point[q] = j + off;
                        out.features[q * RADAR_FEATURE_DIM..(q + 1) * RADAR_FEATURE_DIM].copy_from_slice(&[x, y, s.rcs[i], s.vx[i], s.vy[i], x - ccx, y - ccy]);
                        q += 1;
                    }
                }
            }
            debug_assert_eq!(q, n);
            SCRATCH.set((dist, idx));
            associated
        })
        .collect();
    let (index, features) = if dense {
        let mut index = Tensor::filled_in(&[m, hr, wr, k], -1i32, index_buf);
        let mut features = Tensor::filled_in(&[m, hr, wr, k, RADAR_FEATURE_DIM], 0f32, features_buf);
        for (si, p) in pairs.iter().enumerate() {
            let mut q = 0;
            for s in 0..p.len() {
                // Rank within the cell: slots of one cell are consecutive.
                q = if s > 0 && p.cell[s] == p.cell[s - 1] { q + 1 } else { 0 };
                let slot = (si * cells + p.cell[s] as usize) * k + q;
                index.data[slot] = p.point[s];
                features.data[slot * RADAR_FEATURE_DIM..(slot + 1) * RADAR_FEATURE_DIM].copy_from_slice(&p.features[s * RADAR_FEATURE_DIM..(s + 1) * RADAR_FEATURE_DIM]);
            }
        }
        (index, features)
    } else {
        (Tensor { shape: vec![0], data: Vec::new() }, Tensor { shape: vec![0], data: Vec::new() })
    };
    RadarGraph { points, point_sweep, index, features, pairs, grid: (hr, wr), cells_associated: assoc.iter().sum() }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / (1u64 << 24) as f32
        }
    }

    fn random_sweep(rng: &mut Lcg, n: usize, span: f32) -> RadarSweepPoints {
        let mut s = RadarSweepPoints::default();
        for _ in 0..n {
            s.x.push((rng.next() * 2.0 - 1.0) * span);
            s.y.push((rng.next() * 2.0 - 1.0) * span);
            s.rcs.push(rng.next() * 20.0);
            s.vx.push(rng.next() - 0.5);
            s.vy.push(rng.next() - 0.5);
            s.age_s.push(0.0);
        }
        s
    }

    /// Exhaustive reference: every cell against every point, sort by (distance², index), keep K.
    fn brute_force(cfg: &Config, sweeps: &[RadarSweepPoints]) -> Vec<i32> {
        let d = cfg.dims();
        let k = cfg.radar.neighbors;
        let r2 = radius_sq(cfg);
        let mut out = Vec::new();
        let mut off = 0i32;
        for s in sweeps {
            for row in 0..d.radar_height {
                for col in 0..d.radar_width {
                    let (cx, cy) = cell_centre(cfg, row, col);
                    let mut cand: Vec<(f32, i32)> = (0..s.len())
                        .map(|i| {
                            let (dx, dy) = (s.x[i] - cx, s.y[i] - cy);
                            (dx * dx + dy * dy, i as i32)
                        })
                        .filter(|&(d2, _)| d2 <= r2)
                        .collect();
                    cand.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap().then(a.1.cmp(&b.1)));
                    for q in 0..k {
                        out.push(cand.get(q).map(|c| c.1 + off).unwrap_or(-1));
                    }
                }
            }
            off += s.len() as i32;
        }
        out
    }

    /// A 20 × 16 m grid of 0.8 m radar cells (0.5× of 0.4 m: the hand-computed cells below).
    fn small_cfg(k: usize, d: Option<f64>) -> Config {
        let mut cfg = Config::compact();
        cfg.radar.grid_ratio = 0.5;
        cfg.lidar.x_min = -10.0;
        cfg.lidar.x_max = 10.0;
        cfg.lidar.y_min = -8.0;
        cfg.lidar.y_max = 8.0;
        cfg.radar.neighbors = k;
        cfg.radar.max_distance_cells = d;
        cfg
    }

    #[test]
    fn association_equals_brute_force_on_random_clouds() {
        let mut rng = Lcg(7);
        for (k, d) in [(1, Some(1.0)), (1, Some(10.0)), (2, Some(3.0)), (3, None), (1, None)] {
            let cfg = small_cfg(k, d);
            let sweeps: Vec<_> = (0..3).map(|i| random_sweep(&mut rng, 20 + i * 15, 14.0)).collect();
            let g = build_graph(&cfg, &sweeps);
            assert_eq!(g.index.data, brute_force(&cfg, &sweeps), "K={k} d={d:?}");
        }
    }

    /// The K = 1 association in SIMD at every level this machine has (the scalar fallback,
    /// AVX2, AVX-512) gives the brute force's points, ties included (a point given twice: the
    /// earlier keeps the cells; rows of cells across the lane boundaries).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn nearest_one_is_the_brute_force_at_every_simd_level() {
        use pulp::{Simd, WithSimd};
        let mut rng = Lcg(5);
        for d in [Some(1.0), Some(4.5), Some(9.0), None] {
            let cfg = small_cfg(1, d);
            let mut sweep = random_sweep(&mut rng, 40, 10.0);
            // A point that holds a cell, given again as point 40.
            let held = *brute_force(&cfg, std::slice::from_ref(&sweep)).iter().find(|&&j| j >= 0).expect("a cell associated") as usize;
            for v in [&mut sweep.x, &mut sweep.y, &mut sweep.rcs, &mut sweep.vx, &mut sweep.vy, &mut sweep.age_s] {
                let again = v[held];
                v.push(again);
            }
            let want = brute_force(&cfg, std::slice::from_ref(&sweep));
            let dims = cfg.dims();
            let (hr, wr) = (dims.radar_height, dims.radar_width);
            let wp = wr + NEAREST_ONE_PAD;
            let cx: Vec<f32> = (0..wp).map(|c| if c < wr { cell_centre(&cfg, 0, c).0 } else { f32::INFINITY }).collect();
            let cy: Vec<f32> = (0..hr).map(|r| cell_centre(&cfg, r, 0).1).collect();
            let r2 = radius_sq(&cfg);
            let mut levels = vec!["scalar"];
            if pulp::x86::V3::try_new().is_some() {
                levels.push("avx2");
            }
            if pulp::x86::V4::try_new().is_some() {
                levels.push("avx512");
            }
            for level in levels {
                let (mut dist, mut idx) = (vec![f32::INFINITY; hr * wp], vec![-1i32; hr * wp]);
                let op = NearestOne { s: &sweep, cx: &cx, cy: &cy, dist: &mut dist, idx: &mut idx, wr, wp, hr, r: r2.sqrt(), r2, res: cfg.radar_resolution_m() as f32, x0: cfg.lidar.x_min as f32, y0: cfg.lidar.y_min as f32 };
                match level {
                    "scalar" => op.with_simd(pulp::Scalar::new()),
                    "avx2" => Simd::vectorize(pulp::x86::V3::try_new().expect("checked"), op),
                    _ => Simd::vectorize(pulp::x86::V4::try_new().expect("checked"), op),
                }
                let idx: Vec<i32> = idx.chunks_exact(wp).flat_map(|row| row[..wr].iter().copied()).collect();
                assert_eq!(idx, want, "d = {d:?}, {level}");
                assert!(idx.contains(&(held as i32)) && !idx.contains(&40), "the repeated point loses every tie");
            }
        }
    }

    /// The sparse pairs are the dense tensors' associated slots, in scan order (sweep, cell,
    /// rank), with the same points and features; a graph built without its dense form has the
    /// same pairs, no dense data, and refills lists handed back from a larger frame.
    #[test]
    fn pairs_are_the_dense_slots_in_scan_order() {
        let mut rng = Lcg(21);
        for (k, d) in [(1, Some(3.0)), (3, Some(2.0)), (2, None)] {
            let cfg = small_cfg(k, d);
            let sweeps: Vec<_> = (0..4).map(|i| random_sweep(&mut rng, if i == 2 { 0 } else { 10 + i * 9 }, 12.0)).collect();
            let g = build_graph(&cfg, &sweeps);
            assert!(g.has_dense());
            let dd = cfg.dims();
            let cells = dd.radar_height * dd.radar_width;
            assert_eq!((g.sweeps(), g.grid), (4, (dd.radar_height, dd.radar_width)));
            let mut want: Vec<Vec<(u32, i32, Vec<f32>)>> = vec![Vec::new(); 4];
            for (slot, &j) in g.index.data.iter().enumerate() {
                if j >= 0 {
                    let (m, cell) = (slot / (cells * k), (slot / k) % cells);
                    want[m].push((cell as u32, j, g.features.data[slot * RADAR_FEATURE_DIM..(slot + 1) * RADAR_FEATURE_DIM].to_vec()));
                }
            }
            assert!(want[2].is_empty() && want[0].len() > 10, "K={k} d={d:?}");
            let mut associated = 0;
            for (m, p) in g.pairs.iter().enumerate() {
                let got: Vec<(u32, i32, Vec<f32>)> = (0..p.len()).map(|s| (p.cell[s], p.point[s], p.features[s * 7..(s + 1) * 7].to_vec())).collect();
                assert_eq!(got, want[m], "sweep {m}, K={k} d={d:?}");
                let mut c = p.cell.clone();
                c.dedup();
                associated += c.len();
            }
            assert_eq!(associated, g.cells_associated);
            // Sparse only, into the lists of a larger frame's graph.
            let big = build_graph(&cfg, &(0..6).map(|_| random_sweep(&mut rng, 40, 12.0)).collect::<Vec<_>>());
            let sparse = build_graph_in(&cfg, &sweeps, Vec::new(), Vec::new(), big.pairs, false);
            assert!(!sparse.has_dense() && sparse.index.data.is_empty() && sparse.features.data.is_empty());
            assert_eq!((&sparse.pairs, &sparse.points, sparse.cells_associated), (&g.pairs, &g.points, g.cells_associated));
        }
    }

    #[test]
    fn features_hold_point_and_offset() {
        let cfg = small_cfg(1, Some(10.0)); // radar cells 0.8 m, 25 × 20 grid
        let mut s = RadarSweepPoints::default();
        s.x.push(1.0);
        s.y.push(-2.0);
        s.rcs.push(7.0);
        s.vx.push(3.0);
        s.vy.push(-1.0);
        s.age_s.push(0.0);
        let g = build_graph(&cfg, &[RadarSweepPoints::default(), s]);
        let dd = cfg.dims();
        assert_eq!(g.index.shape, vec![2, dd.radar_height, dd.radar_width, 1]);
        assert_eq!(g.points.data, vec![1.0, -2.0, 7.0, 3.0, -1.0]);
        assert_eq!(g.point_sweep.data, vec![1]);
        // Cell (row 0, col 0) has centre (−9.6, −7.6); the point is 11.05 m away — within 8 m? no.
        let cells = dd.radar_height * dd.radar_width;
        assert!(g.index.data[..cells].iter().all(|&i| i == -1), "sweep 0 is empty");
        let c = cells; // sweep 1, cell (0, 0)
        assert_eq!(g.index.data[c], -1);
        // The cell containing the point: col = (1 + 10)/0.8 = 13.75 → 13, row = (−2 + 8)/0.8 = 7.5 → 7,
        // centre (−10 + 13.5·0.8, −8 + 7.5·0.8) = (0.8, −2.0): offset (0.2, 0.0).
        let cell = 7 * dd.radar_width + 13;
        assert_eq!(g.index.data[cells + cell], 0);
        let f = &g.features.data[(cells + cell) * 7..(cells + cell + 1) * 7];
        assert!((f[5] - 0.2).abs() < 1e-5 && f[6].abs() < 1e-5, "{f:?}");
        assert_eq!(&f[..5], &[1.0, -2.0, 7.0, 3.0, -1.0]);
        // Every associated cell lies within 8 m of the point.
        for row in 0..dd.radar_height {
            for col in 0..dd.radar_width {
                let (cx, cy) = cell_centre(&cfg, row, col);
                let near = ((1.0 - cx).powi(2) + (-2.0 - cy).powi(2)).sqrt() <= 8.0;
                assert_eq!(g.index.data[cells + row * dd.radar_width + col] == 0, near, "cell ({row}, {col})");
            }
        }
    }
}
