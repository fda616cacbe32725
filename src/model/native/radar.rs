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
//! the compact preset).
//!
//! The work is split by bands of radar-grid rows of about equal work ([`bands`]), one parallel
//! task each: a sweep's pairs are in
//! cell order, so a band's slots are one run of each sweep's; the band sums its cells'
//! contributions in a buffer of its own (a few tens of kB, in the core's cache), runs `T2` on
//! them and writes its own rows of the output, background included. No per-thread sums over
//! every active cell to merge afterwards, no cell index to build first: the module reads the
//! features stage's [`SweepPairs`] as they are, the edge features' scaling
//! ([`RADAR_FEATURE_SCALE`]) folded into `L1_m`'s rows at load. And `L1_m` is split: the part
//! reading the point's own features runs once per point, not once for each of the (up to ~80)
//! cells the point is associated with; per slot only the offset's two rows are added.
//!
//! Why: on burn the module is a dozen small ops (uploads of the slots, two linears per sweep, a
//! scatter-add per sweep, a concatenation, the temporal linears, a dense fill and a scatter, a
//! permute to channels-first) whose fixed costs were most of radar's share of a run
//! (BENCHMARKS.md). Here it writes the `[Hr, Wr, R]` activation the dense layers take.

use rayon::prelude::*;

use super::conv::{fit, with_thread_kept, Act, Kept, Pool};
use super::gemm::product_scatter_add;
use super::header::Dense;
use crate::features::radar::{RadarGraph, SweepPairs, RADAR_FEATURE_DIM, RADAR_POINT_DIM};
use crate::model::input::RADAR_FEATURE_SCALE;
use crate::model::radar::RadarFeatures;

/// One band's working memory, kept per thread from one frame to the next.
#[derive(Debug, Default)]
struct Scratch {
    /// Per sweep, the band's run of its slots.
    slots: Vec<(usize, usize)>,
    /// Per cell of the band, its row in `pre` (`u32::MAX`: no slot yet).
    local: Vec<u32>,
    /// The band's cells with slots, in the order of their first slot.
    cells: Vec<u32>,
    /// Their temporal pre-activations `[cells, T]`.
    pre: Vec<f32>,
    /// One chunk's hidden rows.
    rows: Vec<f32>,
    /// One chunk's rows in `pre`, slot by slot.
    at: Vec<u32>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// Makes `v` at least `len` long (it never shrinks: a buffer used for rows of varying counts is
/// not zero-filled again each time it is used for more of them; callers slice what they use).
fn grow(v: &mut Vec<f32>, len: usize) {
    if v.len() < len {
        v.resize(len, 0.0);
    }
}

/// Slots per product (a band's run of one sweep in pieces of at most this many).
const SLOTS_PER_CHUNK: usize = 512;

/// Parallel tasks per thread of the pool: the bands of radar-grid rows are cut to carry about
/// equal work (see [`bands`]), several a thread so that one slowed by the host is made up by
/// the others.
const BANDS_PER_THREAD: usize = 6;

/// A slot's work against a cell's in [`bands`]' weights: a slot is its hidden row and a
/// `[H, T]` product (~1 100 multiply-adds on the shipped widths), a cell without slots the copy
/// of its background (R floats), a few tens of times less.
const SLOT_WEIGHT: usize = 32;

/// The module's parallel tasks: `n` bands of whole radar-grid rows `(first, end)` covering the
/// `h` rows in order, cut so that each carries about the same work — its slots (over every
/// sweep) weighted [`SLOT_WEIGHT`] times its cells. The radar points crowd the rows the road
/// crosses, so equal row counts (as before: 4 rows a band) left most of the slots to a few
/// bands and one thread (the module took 0.43–0.48 ms on two threads against 0.51–0.54 on one,
/// BENCHMARKS.md). At most `n` bands, each of one row or more; fewer when the grid has fewer
/// rows or the work does not spread over `n`.
fn bands(pairs: &[SweepPairs], h: usize, w: usize, n: usize) -> Vec<(usize, usize)> {
    // Work before each row boundary: the slots before it (each sweep's cells are sorted) and
    // the cells.
    let before = |row: usize| -> usize {
        let cell = row * w;
        pairs.iter().map(|p| p.cell.partition_point(|&c| (c as usize) < cell)).sum::<usize>() * SLOT_WEIGHT + cell
    };
    let total = before(h);
    let n = n.clamp(1, h.max(1));
    let mut out = Vec::with_capacity(n);
    let mut first = 0;
    for k in 1..n {
        let target = total * k / n;
        // The first boundary past `first` with at least `target` before it (`before` grows
        // with the row).
        let (mut lo, mut hi) = (first + 1, h);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if before(mid) >= target {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        // Or the boundary before it, when that one is nearer the target.
        if lo > first + 1 && target - before(lo - 1) < before(lo) - target {
            lo -= 1;
        }
        if lo < h {
            out.push((first, lo));
            first = lo;
        }
    }
    if first < h {
        out.push((first, h));
    }
    out
}

/// The radar module's weights in the native layout (burn's `[in, out]` linears as they are).
#[derive(Debug, Clone)]
pub struct NativeRadar {
    /// Per sweep, `g^m`'s first layer `L1_m` (ReLU after it), split by what its inputs
    /// depend on.
    spatial: Vec<FirstLayer>,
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
    /// Every point's part of its sweep's first layer `[N, H]`, kept from one frame to the next.
    per_point: Kept<Vec<f32>>,
}

/// One sweep's `L1_m` with its rows scaled by [`RADAR_FEATURE_SCALE`] (it reads the unscaled
/// features), split: an edge's input is its point's features `(x, y, RCS, v_x, v_y)` — the
/// same for every cell the point is associated with — and its offset `(dx, dy)` from the cell
/// centre, so `L1_m(f) = point(f_i) + dx · w_dx + dy · w_dy`, the first part once per point.
#[derive(Debug, Clone)]
struct FirstLayer {
    /// The five rows reading the point's features, with `L1_m`'s bias.
    point: Dense,
    /// The row reading `dx` `[H]`.
    w_dx: Vec<f32>,
    /// The row reading `dy` `[H]`.
    w_dy: Vec<f32>,
}

impl FirstLayer {
    fn new(l1: &Dense) -> FirstLayer {
        let hd = l1.d_out;
        let w: Vec<f32> = l1.w.chunks_exact(hd).zip(RADAR_FEATURE_SCALE).flat_map(|(row, s)| row.iter().map(move |v| v * s)).collect();
        let p = RADAR_POINT_DIM;
        FirstLayer { point: Dense::new(w[..p * hd].to_vec(), l1.b.clone(), p, hd), w_dx: w[p * hd..(p + 1) * hd].to_vec(), w_dy: w[(p + 1) * hd..].to_vec() }
    }

    /// Hidden width H.
    fn width(&self) -> usize {
        self.point.d_out
    }
}

/// One chunk's hidden rows of `g^m`'s first layer: per slot, its point's part plus the offset's
/// two rows, ReLU (`out` `[slots, H]`), in SIMD (the band's closure itself is compiled for the
/// baseline instruction set).
struct HiddenRows<'a> {
    layer: &'a FirstLayer,
    /// Every point's part `[N, H]`.
    per_point: &'a [f32],
    /// The slots' points.
    points: &'a [i32],
    /// The slots' features `[slots, RADAR_FEATURE_DIM]` (the offset last).
    features: &'a [f32],
    out: &'a mut [f32],
}

impl pulp::WithSimd for HiddenRows<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let HiddenRows { layer, per_point, points, features, out } = self;
        let hd = layer.width();
        let (wx, wx_tail) = S::as_simd_f32s(&layer.w_dx);
        let (wy, wy_tail) = S::as_simd_f32s(&layer.w_dy);
        let zero = simd.splat_f32s(0.0);
        for ((z, &i), f) in out.chunks_exact_mut(hd).zip(points).zip(features.chunks_exact(RADAR_FEATURE_DIM)) {
            let (dx, dy) = (f[RADAR_POINT_DIM], f[RADAR_POINT_DIM + 1]);
            let (sx, sy) = (simd.splat_f32s(dx), simd.splat_f32s(dy));
            let (own, own_tail) = S::as_simd_f32s(&per_point[i as usize * hd..][..hd]);
            let (zv, z_tail) = S::as_mut_simd_f32s(z);
            for (((z, &a), &bx), &by) in zv.iter_mut().zip(own).zip(wx).zip(wy) {
                *z = simd.max_f32s(simd.mul_add_f32s(sy, by, simd.mul_add_f32s(sx, bx, a)), zero);
            }
            for (((z, &a), &bx), &by) in z_tail.iter_mut().zip(own_tail).zip(wx_tail).zip(wy_tail) {
                *z = (a + dx * bx + dy * by).max(0.0);
            }
        }
    }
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
        // The split first layer reads the point's five features and the two offsets.
        if RADAR_POINT_DIM + 2 != RADAR_FEATURE_DIM || layers.iter().any(|(l1, _)| l1.d_in != RADAR_FEATURE_DIM) {
            return None;
        }
        let (t1, t2) = (Dense::from_burn(&m.t1)?, Dense::from_burn(&m.t2)?);
        let c = layers.first().map_or(0, |(_, l2)| l2.d_out);
        let chained = !layers.is_empty() && layers.iter().all(|(l1, l2)| l1.d_out > 0 && l1.d_out == l2.d_in && l2.d_out == c) && t1.d_in == layers.len() * c && t1.d_out == t2.d_in && t2.d_out > 0;
        if !chained {
            return None;
        }
        let t = t1.d_out;
        let background = t2.forward(&t1.forward(&vec![0.0; t1.d_in], 1, true), 1, false);
        let folded = layers.iter().enumerate().map(|(i, (_, l2))| fold(l2, &t1.w[i * c * t..(i + 1) * c * t], t)).collect();
        let spatial = layers.iter().map(|(l1, _)| FirstLayer::new(l1)).collect();
        Some(NativeRadar { spatial, folded, t1_bias: t1.b, t2, background, pool: Pool::default(), per_point: Default::default() })
    }

    /// Output channels R.
    pub fn output_dim(&self) -> usize {
        self.t2.d_out
    }

    /// Sweeps M.
    pub fn sweeps(&self) -> usize {
        self.spatial.len()
    }

    /// The module on one frame's radar graph (the features stage's points and per-sweep pairs
    /// over its `(Hr, Wr)` grid, as [`crate::features::radar::build_graph_in`] makes them: each
    /// slot's first five features its point's own) → `[Hr, Wr, R]`. `None` when the graph is
    /// not this module's sweeps and widths, a pair's cell lies outside the grid or its point
    /// outside its sweep, or a sweep's pairs are not in cell order.
    pub fn forward(&self, graph: &RadarGraph) -> Option<Act> {
        self.forward_marked(graph, &mut |_, _| {})
    }

    /// [`Self::forward`] calling `mark("radar_module", step)` as each step ends (`points`: every
    /// point's part of the first layer; `bands`: the rest), for per-step timing; the same
    /// computation.
    pub fn forward_marked(&self, graph: &RadarGraph, mark: &mut dyn FnMut(&'static str, &'static str)) -> Option<Act> {
        let runs = self.point_runs(graph)?;
        Some(self.forward_checked(graph, &runs, mark))
    }

    /// [`Self::forward_marked`] on a graph already checked: `runs` is what
    /// [`Self::point_runs`] gave for it.
    pub(crate) fn forward_checked(&self, graph: &RadarGraph, runs: &[(usize, usize)], mark: &mut dyn FnMut(&'static str, &'static str)) -> Act {
        let (pairs, (h, w)) = (&graph.pairs, graph.grid);
        let (points, n_points) = (&graph.points.data, graph.point_sweep.data.len());
        let hd = self.spatial[0].width();
        let (t, r) = (self.t1_bias.len(), self.t2.d_out);
        // Every point's part of its sweep's first layer, once (not once per cell it reaches).
        let mut per_point = self.per_point.take();
        fit(&mut per_point, n_points * hd);
        for (l, &(lo, hi)) in self.spatial.iter().zip(runs) {
            l.point.forward_to(&points[lo * RADAR_POINT_DIM..hi * RADAR_POINT_DIM], hi - lo, false, &mut per_point[lo * hd..hi * hd]);
        }
        mark("radar_module", "points");
        let per_point_ref = &per_point;
        let mut out = self.pool.act(h, w, r);
        // Bands of grid rows of about equal work, each on its own: its background, then its
        // cells with slots.
        let mut tasks = Vec::new();
        let mut rest: &mut [f32] = &mut out.data;
        for (first, end) in bands(pairs, h, w, BANDS_PER_THREAD * rayon::current_num_threads()) {
            let (dst, tail) = rest.split_at_mut((end - first) * w * r);
            tasks.push((first * w, dst));
            rest = tail;
        }
        tasks.into_par_iter().for_each(|(p0, dst)| {
            for px in dst.chunks_exact_mut(r) {
                super::conv::copy_run(px, &self.background);
            }
            let p1 = p0 + dst.len() / r;
            with_thread_kept(&SCRATCH, |s| {
                let Scratch { slots, local, cells, pre, rows, at } = s;
                // Each sweep's slots in this band: a run of its (cell-ordered) slots.
                slots.clear();
                slots.extend(pairs.iter().map(|p| (p.cell.partition_point(|&c| (c as usize) < p0), p.cell.partition_point(|&c| (c as usize) < p1))));
                if slots.iter().all(|(lo, hi)| lo == hi) {
                    return;
                }
                local.clear();
                local.resize(p1 - p0, u32::MAX);
                cells.clear();
                pre.clear();
                for (m, (p, &(lo, hi))) in pairs.iter().zip(slots.iter()).enumerate() {
                    let l = &self.spatial[m];
                    for c0 in (lo..hi).step_by(SLOTS_PER_CHUNK) {
                        let c1 = (c0 + SLOTS_PER_CHUNK).min(hi);
                        let n = c1 - c0;
                        // Each slot's cell's row of `pre` (a cell's first slot starts it from
                        // T1's bias).
                        at.clear();
                        at.extend(p.cell[c0..c1].iter().map(|&cell| {
                            let row = &mut local[cell as usize - p0];
                            if *row == u32::MAX {
                                *row = cells.len() as u32;
                                cells.push(cell);
                                pre.extend_from_slice(&self.t1_bias);
                            }
                            *row
                        }));
                        // [n, H] hidden rows (the point's part plus the offset's, ReLU) in the
                        // thread's buffer, then their folded products added into their cells'
                        // rows.
                        grow(rows, n * hd);
                        let hidden = &mut rows[..n * hd];
                        pulp::Arch::new().dispatch(HiddenRows { layer: l, per_point: per_point_ref, points: &p.point[c0..c1], features: &p.features[c0 * RADAR_FEATURE_DIM..c1 * RADAR_FEATURE_DIM], out: hidden });
                        product_scatter_add(hidden, hd, self.folded[m].panel(), at, pre, t);
                    }
                }
                // The band's cells with slots: ReLU, T2, each into its pixel.
                for v in pre.iter_mut() {
                    *v = v.max(0.0);
                }
                // Straight into the cells' pixels: zeroed (they hold the background), then T2's
                // product with its bias added.
                at.clear();
                at.extend(cells.iter().map(|&cell| cell - p0 as u32));
                for &px in at.iter() {
                    dst[px as usize * r..][..r].fill(0.0);
                }
                product_scatter_add(pre, t, self.t2.panel(), at, dst, r);
            });
        });
        self.per_point.put(per_point);
        mark("radar_module", "bands");
        out
    }

    /// The module on a graph as the features stage builds it: [`Self::forward`]; a graph it
    /// cannot take (another module's sweeps, pairs out of cell order: never one the features
    /// stage built for this model's config) gives the module's output on no points, with a
    /// warning, so that the network keeps its channels.
    pub fn forward_graph(&self, graph: &RadarGraph) -> Act {
        match self.point_runs(graph) {
            Some(runs) => self.forward_checked(graph, &runs, &mut |_, _| {}),
            None => {
                crate::log::warn(("radar_graph", 0), || format!("radar graph of {} sweeps over {:?} not this model's ({} sweeps) or out of order: the radar features of no points used", graph.sweeps(), graph.grid, self.sweeps()));
                self.forward_on_no_points(graph.grid)
            }
        }
    }

    /// The module's output on a graph of this module's sweeps without any point over `grid`
    /// (`[Hr, Wr, R]`, every cell the background).
    pub(crate) fn forward_on_no_points(&self, grid: (usize, usize)) -> Act {
        fn empty<T>(shape: Vec<usize>) -> crate::features::Tensor<T> {
            crate::features::Tensor { shape, data: Vec::new() }
        }
        let graph = RadarGraph {
            points: empty(vec![0, RADAR_POINT_DIM]),
            point_sweep: empty(vec![0]),
            index: empty(vec![0]),
            features: empty(vec![0]),
            pairs: vec![SweepPairs::default(); self.sweeps()],
            grid,
            cells_associated: 0,
        };
        self.forward_checked(&graph, &vec![(0, 0); self.sweeps()], &mut |_, _| {})
    }

    /// Each sweep's points, a run of the graph's rows; `None` when the graph is not one
    /// [`Self::forward`] takes (its sweeps and widths not this module's, its pairs out of cell
    /// order, outside the grid, or with a point of another sweep).
    pub(crate) fn point_runs(&self, graph: &RadarGraph) -> Option<Vec<(usize, usize)>> {
        let (pairs, (h, w)) = (&graph.pairs, graph.grid);
        let (points, sweep_of) = (&graph.points.data, &graph.point_sweep.data);
        if pairs.len() != self.spatial.len() || points.len() != sweep_of.len() * RADAR_POINT_DIM || !sweep_of.is_sorted() {
            return None;
        }
        let runs: Vec<(usize, usize)> = (0..pairs.len()).map(|m| (sweep_of.partition_point(|&s| (s as usize) < m), sweep_of.partition_point(|&s| (s as usize) <= m))).collect();
        let fits = |p: &SweepPairs, &(lo, hi): &(usize, usize)| {
            p.features.len() == p.cell.len() * RADAR_FEATURE_DIM
                && p.point.len() == p.cell.len()
                && p.cell.last().is_none_or(|&c| (c as usize) < h * w)
                && p.cell.is_sorted()
                && p.point.iter().all(|&i| i >= 0 && (lo..hi).contains(&(i as usize)))
        };
        pairs.iter().zip(&runs).all(|(p, r)| fits(p, r)).then_some(runs)
    }

    /// Gives an output back for the next frame to reuse.
    pub fn recycle(&self, out: Act) {
        self.pool.give_act(out);
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::Tensor as Raster;

    fn sweep_of_cells(cell: Vec<u32>) -> SweepPairs {
        let n = cell.len();
        SweepPairs { cell, point: vec![0; n], features: vec![0.0; n * RADAR_FEATURE_DIM] }
    }

    #[test]
    fn bands_split_the_work_not_the_rows() {
        // 10 rows of 4 cells; rows 2 and 3 hold 4 slots each (one sweep), every other row none.
        // Work before boundary b: 32 per slot before it plus 4 per row: before(3) = 4·32 + 12 =
        // 140, before(4) = 8·32 + 16 = 272, total before(10) = 296, half of it 148. The nearer
        // boundary to 148 is row 3 (8 off, against 124): rows 0–2 and 3–9, four slots each.
        let pairs = vec![sweep_of_cells((8..16).collect())];
        assert_eq!(bands(&pairs, 10, 4, 2), vec![(0, 3), (3, 10)]);
        // The same slots over two sweeps count alike.
        let two = vec![sweep_of_cells(vec![8, 9, 12, 13]), sweep_of_cells(vec![10, 11, 14, 15])];
        assert_eq!(bands(&two, 10, 4, 2), vec![(0, 3), (3, 10)]);
        // Without slots the cells alone: four bands of 10 rows split at 2.5 / 5 / 7.5 rows' work
        // (10 / 20 / 30 of 40), at the nearer boundary of each (ties to the later one: rows 3, 5, 8).
        assert_eq!(bands(&[sweep_of_cells(Vec::new())], 10, 4, 4), vec![(0, 3), (3, 5), (5, 8), (8, 10)]);
        // Every band one row or more, in order, covering every row; never more bands than rows.
        for n in 1..14 {
            let b = bands(&pairs, 10, 4, n);
            assert!(b.len() <= n.min(10) && b[0].0 == 0 && b.last().unwrap().1 == 10, "{n}: {b:?}");
            assert!(b.iter().all(|&(f, e)| e > f) && b.windows(2).all(|x| x[0].1 == x[1].0), "{n}: {b:?}");
        }
        assert!(bands(&pairs, 0, 4, 3).is_empty());
    }
    use crate::model::input::RadarSlots;
    use crate::model::radar::RadarFeaturesConfig;
    use burn::prelude::*;

    /// A radar graph of these points (`[N, 5]` flat, each one's sweep) and pairs, without its
    /// dense tensors (as a run builds it).
    fn graph_of(points: Vec<f32>, point_sweep: Vec<i32>, pairs: Vec<SweepPairs>, grid: (usize, usize)) -> RadarGraph {
        let n = point_sweep.len();
        let cells_associated = pairs.iter().map(|p| p.cell.chunk_by(|a, b| a == b).count()).sum();
        fn empty<T>() -> Raster<T> {
            Raster { shape: vec![0], data: Vec::new() }
        }
        RadarGraph { points: Raster { shape: vec![n, 5], data: points }, point_sweep: Raster { shape: vec![n], data: point_sweep }, index: empty(), features: empty(), pairs, grid, cells_associated }
    }

    /// Random pairs over a 9 × 11 grid (three bands of rows), three sweeps (one of them empty in
    /// some cases), several slots per cell in some cells, a band with more slots of one sweep
    /// than one product takes: the module equals burn's on the same slots within 1e-5
    /// everywhere, background cells included; no slots at all gives the background alone.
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
        // Per sweep: slot count and the cells they fall in (0..30: crowded, several slots per
        // cell; the whole grid otherwise). The second case's first sweep gives a band more
        // slots than one product (a band's run in two pieces); the third has a sweep without
        // slots; the fourth none at all.
        for (slots_per_sweep, spread) in [([40, 0, 17], 30), ([1500, 390, 9], h * w), ([200, 150, 0], 30), ([0, 0, 0], 30)] {
            // Each sweep's points (17 of them, random features), each slot one of its sweep's
            // points with a random offset.
            let (mut points, mut point_sweep) = (Vec::new(), Vec::new());
            let mut pairs = Vec::new();
            for (m, &n) in slots_per_sweep.iter().enumerate() {
                let first = point_sweep.len();
                for _ in 0..17 {
                    points.extend((0..5).map(|_| (next() % 2000) as f32 / 40.0 - 25.0));
                    point_sweep.push(m as i32);
                }
                let mut cell: Vec<u32> = (0..n).map(|_| (next() % spread) as u32).collect();
                cell.sort_unstable();
                let point: Vec<i32> = (0..n).map(|_| (first + next() % 17) as i32).collect();
                let features = point.iter().flat_map(|&i| {
                    let mut f = points[i as usize * 5..][..5].to_vec();
                    f.extend([(next() % 400) as f32 / 40.0 - 5.0, (next() % 400) as f32 / 40.0 - 5.0]);
                    f
                });
                pairs.push(SweepPairs { cell, point: point.clone(), features: features.collect() });
            }
            let graph = graph_of(points, point_sweep, pairs, (h, w));
            let pairs = &graph.pairs;
            // burn's module on the same slots, as the runtime's input builder gives them.
            let mut slots = RadarSlots::new(1, 3, h, w);
            for (m, p) in pairs.iter().enumerate() {
                for (&cell, f) in p.cell.iter().zip(p.features.as_chunks::<7>().0) {
                    slots.push(0, m, cell as usize, f);
                }
            }
            let got = native.forward(&graph).expect("this module's sweeps");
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
            // The next case gets this output's buffer back as it is: none of these values may
            // survive into it.
            native.recycle(got);
        }
        // The output on no points at all (the fallback of a graph the module cannot take):
        // the background in every cell.
        let none = native.forward_on_no_points((h, w));
        assert_eq!((none.h, none.w, none.c), (h, w, 5));
        assert!(none.data.chunks_exact(5).all(|px| px == native.background.as_slice()));
        // Not this module's sweeps, a slot without its seven features or its point, a cell
        // outside the grid, cells out of order, a point of another sweep: refused.
        let ok = || {
            let one = |cell: Vec<u32>, point: Vec<i32>| SweepPairs { features: vec![0.5; 7 * cell.len()], cell, point };
            let pairs = vec![one(vec![3, 5], vec![0, 1]), one(vec![], vec![]), one(vec![0], vec![2])];
            graph_of(vec![0.5; 15], vec![0, 0, 2], pairs, (h, w))
        };
        assert!(native.forward(&ok()).is_some());
        let mut g = ok();
        g.pairs.pop();
        assert!(native.forward(&g).is_none());
        let mut g = ok();
        g.pairs[0].features.pop();
        assert!(native.forward(&g).is_none());
        let mut g = ok();
        g.pairs[0].point.pop();
        assert!(native.forward(&g).is_none());
        let mut g = ok();
        g.pairs[2].cell[0] = (h * w) as u32;
        assert!(native.forward(&g).is_none());
        let mut g = ok();
        g.pairs[0].cell = vec![5, 3];
        assert!(native.forward(&g).is_none());
        let mut g = ok();
        g.pairs[2].point[0] = 1;
        assert!(native.forward(&g).is_none());
    }

    /// The graph as the features stage builds it (K = 1 and a 4 m radius, on the compact preset's
    /// 1.6 m grid and on the earlier 0.8 m one; random points over a 24 × 20 m grid and beyond it,
    /// three sweeps), at the shipped network's widths: the module equals burn's on the same slots
    /// within 1e-5.
    #[test]
    fn radar_module_on_a_built_graph_equals_burns() {
        use crate::config::Config;
        use crate::motion::RadarSweepPoints;
        let d = Device::flex();
        let module = RadarFeaturesConfig::new(3).with_hidden(32).with_spatial_dim(16).with_output_dim(4).with_temporal_hidden(Some(32)).init(&d);
        let native = NativeRadar::from_burn(&module).expect("chained layers");
        for (ratio, d_cells, min_slots) in [(0.25, 2.5, 150), (0.5, 5.0, 500)] {
            let mut cfg = Config::compact();
            (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.0, 12.0, -10.0, 10.0);
            (cfg.radar.grid_ratio, cfg.radar.max_distance_cells) = (ratio, Some(d_cells));
            let mut state = 5u64;
            let mut next = || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 40) as f32 / (1u64 << 24) as f32
            };
            let sweeps: Vec<RadarSweepPoints> = [12, 30, 5]
                .iter()
                .map(|&n| {
                    let mut s = RadarSweepPoints::default();
                    for _ in 0..n {
                        s.x.push(next() * 28.0 - 14.0);
                        s.y.push(next() * 24.0 - 12.0);
                        s.rcs.push(next() * 20.0 - 5.0);
                        s.vx.push(next() * 20.0 - 10.0);
                        s.vy.push(next() * 6.0 - 3.0);
                        s.age_s.push(0.0);
                    }
                    s
                })
                .collect();
            let graph = crate::features::radar::build_graph_in(&cfg, &sweeps, Vec::new(), Vec::new(), Vec::new(), false);
            let (h, w) = graph.grid;
            let slot_count: usize = graph.pairs.iter().map(|p| p.len()).sum();
            assert!(slot_count > min_slots && graph.pairs.iter().all(|p| !p.is_empty()), "{slot_count} slots");
            let mut slots = RadarSlots::new(1, 3, h, w);
            for (m, p) in graph.pairs.iter().enumerate() {
                for (&cell, f) in p.cell.iter().zip(p.features.as_chunks::<7>().0) {
                    slots.push(0, m, cell as usize, f);
                }
            }
            let got = native.forward(&graph).expect("this module's sweeps").to_chw();
            let want = module.forward(&slots.into_batch(&d)).into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let diff = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
            let scale = want.iter().map(|v| v.abs()).fold(0.0, f32::max);
            assert!(diff <= 1e-5, "grid {ratio}×: differs by {diff} (values up to {scale})");
        }
    }
}
