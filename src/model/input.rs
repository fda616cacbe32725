//! BEV input tensors → burn tensors for the network, batched, with the radar edge features
//! normalised to unit-ish ranges.
//!
//! Radar goes to the network sparse: only the associated (sweep, cell, neighbour) slots are
//! sent, as per-sweep `[S_m, 7]` feature rows with the index of their cell among the batch's
//! *active* cells (cells with an association in any sweep), and the active cells' positions in
//! the `B · Hr · Wr` grid. The spatial MLP then runs on S_m rows instead of `Hr · Wr · K`, the
//! temporal MLP on the active cells only (see [`super::radar::RadarFeatures::forward`]).

use burn::prelude::*;

use crate::features::radar::RADAR_FEATURE_DIM;
use crate::features::BevInputs;

/// Scales applied to the radar edge features x, y, RCS, v_x, v_y, dx, dy before the MLP.
pub const RADAR_FEATURE_SCALE: [f32; RADAR_FEATURE_DIM] = [1.0 / 50.0, 1.0 / 50.0, 1.0 / 20.0, 1.0 / 10.0, 1.0 / 10.0, 1.0 / 5.0, 1.0 / 5.0];

/// One sweep's associated slots.
#[derive(Debug, Clone)]
pub struct SweepSlots {
    /// `[S_m, 7]` scaled edge features.
    pub features: Tensor<2>,
    /// `[S_m]` row of each slot's cell among the active cells.
    pub cell: Tensor<1, Int>,
}

/// A batch of sparse radar inputs.
#[derive(Debug, Clone)]
pub struct RadarBatch {
    /// Batch size B.
    pub batch: usize,
    /// Radar grid rows Hr.
    pub height: usize,
    /// Radar grid columns Wr.
    pub width: usize,
    /// Number of active cells U.
    pub active: usize,
    /// `[U]` flat position `b · Hr · Wr + row · Wr + col` of each active cell (`None` when U = 0).
    pub cells: Option<Tensor<1, Int>>,
    /// Per sweep (M entries): its slots, `None` when the sweep has none.
    pub sweeps: Vec<Option<SweepSlots>>,
}

/// Host-side builder of a [`RadarBatch`].
#[derive(Debug, Clone, Default)]
pub struct RadarSlots {
    batch: usize,
    height: usize,
    width: usize,
    active_of: Vec<i32>,
    cells: Vec<i64>,
    feats: Vec<Vec<f32>>,
    cell: Vec<Vec<i64>>,
}

impl RadarSlots {
    /// An empty batch of `batch` frames, `sweeps` sweeps, radar grid `height × width`.
    pub fn new(batch: usize, sweeps: usize, height: usize, width: usize) -> Self {
        RadarSlots { batch, height, width, active_of: vec![-1; batch * height * width], cells: Vec::new(), feats: vec![Vec::new(); sweeps], cell: vec![Vec::new(); sweeps] }
    }

    /// Empties `self` into an empty batch of `batch` frames, `sweeps` sweeps, radar grid
    /// `height × width`, as [`Self::new`] makes it, keeping the buffers' capacity: a builder
    /// kept across frames writes each frame's slots into memory it has already touched (fresh
    /// blocks of a few hundred kB each frame were most of the gathering's time, in page faults).
    pub fn reset(&mut self, batch: usize, sweeps: usize, height: usize, width: usize) {
        (self.batch, self.height, self.width) = (batch, height, width);
        self.active_of.clear();
        self.active_of.resize(batch * height * width, -1);
        self.cells.clear();
        self.feats.resize_with(sweeps, Vec::new);
        self.cell.resize_with(sweeps, Vec::new);
        self.feats.iter_mut().for_each(Vec::clear);
        self.cell.iter_mut().for_each(Vec::clear);
    }

    /// Makes room for `slots` more slots of sweep `sweep` at once, rounded up to a size class
    /// (one block of one of a few sizes per frame instead of a chain of doublings whose end
    /// follows the slot count: docs/ARCHITECTURE.md, "Memory in steady state").
    pub fn reserve(&mut self, sweep: usize, slots: usize) {
        let (f, c) = (&mut self.feats[sweep], &mut self.cell[sweep]);
        f.reserve_exact(crate::sensors::size_class(f.len() + slots * RADAR_FEATURE_DIM) - f.len());
        c.reserve_exact(crate::sensors::size_class(c.len() + slots) - c.len());
        // Active cells: at most one per slot.
        let a = &mut self.cells;
        a.reserve_exact(crate::sensors::size_class(a.len() + slots) - a.len());
    }

    /// Adds the slot of frame `b`, sweep `sweep`, cell `cell = row · Wr + col` with its unscaled
    /// edge features.
    pub fn push(&mut self, b: usize, sweep: usize, cell: usize, features: &[f32; RADAR_FEATURE_DIM]) {
        let flat = b * self.height * self.width + cell;
        if self.active_of[flat] < 0 {
            self.active_of[flat] = self.cells.len() as i32;
            self.cells.push(flat as i64);
        }
        self.cell[sweep].push(self.active_of[flat] as i64);
        // As one fixed-size row (a few vector operations, not an iterator over 7 floats).
        self.feats[sweep].extend_from_slice(&std::array::from_fn::<f32, RADAR_FEATURE_DIM, _>(|i| features[i] * RADAR_FEATURE_SCALE[i]));
    }

    /// Adds slot `slot` of frame `b`, a flat index into the graph's `[M, Hr, Wr, K]` layout with
    /// `k` neighbours per cell, with its unscaled edge features.
    pub fn push_flat(&mut self, b: usize, slot: usize, k: usize, features: &[f32; RADAR_FEATURE_DIM]) {
        let cells = self.height * self.width;
        self.push(b, slot / (cells * k), (slot / k) % cells, features);
    }

    /// Frames, radar grid rows and columns.
    pub fn grid(&self) -> (usize, usize, usize) {
        (self.batch, self.height, self.width)
    }

    /// Sweeps.
    pub fn sweeps(&self) -> usize {
        self.feats.len()
    }

    /// The active cells' flat positions `b · Hr · Wr + row · Wr + col`, in the order of their
    /// first slot.
    pub fn active_cells(&self) -> &[i64] {
        &self.cells
    }

    /// Sweep `m`'s slots: their scaled edge features `[S, 7]` and each one's active-cell row.
    pub fn sweep(&self, m: usize) -> (&[f32], &[i64]) {
        (&self.feats[m], &self.cell[m])
    }

    /// Slots added so far.
    pub fn slots(&self) -> usize {
        self.cell.iter().map(Vec::len).sum()
    }

    /// Uploads to `device`.
    pub fn into_batch(self, device: &Device) -> RadarBatch {
        let active = self.cells.len();
        let cells = (active > 0).then(|| Tensor::<1, Int>::from_data(TensorData::new(self.cells, [active]), device));
        let sweeps = self
            .feats
            .into_iter()
            .zip(self.cell)
            .map(|(f, c)| {
                let s = c.len();
                (s > 0).then(|| SweepSlots {
                    features: Tensor::<2>::from_data(TensorData::new(f, [s, RADAR_FEATURE_DIM]), device),
                    cell: Tensor::<1, Int>::from_data(TensorData::new(c, [s]), device),
                })
            })
            .collect();
        RadarBatch { batch: self.batch, height: self.height, width: self.width, active, cells, sweeps }
    }
}

/// A batch of network inputs.
#[derive(Debug, Clone)]
pub struct ModelInputs {
    /// `[B, L·Z, H, W]`.
    pub lidar: Tensor<4>,
    /// Sparse radar slots; `None` when radar is off.
    pub radar: Option<RadarBatch>,
    /// `[B, C, H, W]`.
    pub map: Tensor<4>,
}

/// Stacks `inputs` (all from one config) into a batch on `device`.
pub fn batch(inputs: &[&BevInputs], device: &Device) -> ModelInputs {
    let b = inputs.len();
    let l = &inputs[0].lidar.shape;
    let m = &inputs[0].map.shape;
    let lidar: Vec<f32> = inputs.iter().flat_map(|i| i.lidar.data.iter().copied()).collect();
    let map: Vec<f32> = inputs.iter().flat_map(|i| i.map.data.iter().copied()).collect();
    let lidar = Tensor::<4>::from_data(TensorData::new(lidar, [b, l[0], l[1], l[2]]), device);
    let map = Tensor::<4>::from_data(TensorData::new(map, [b, m[0], m[1], m[2]]), device);
    let radar = radar_batch(inputs, device);
    ModelInputs { lidar, radar, map }
}

/// The radar part of [`batch`] alone: the associated slots of `inputs` (`None` when the inputs
/// carry no radar index, i.e. radar is off). The native CPU path uses it: its dense layers read
/// the lidar and map rasters in place.
pub fn radar_batch(inputs: &[&BevInputs], device: &Device) -> Option<RadarBatch> {
    radar_slots(inputs).map(|s| s.into_batch(device))
}

/// The associated slots of `inputs` on the host, before [`RadarSlots::into_batch`] uploads them
/// (`None` when the inputs carry no radar index). The native CPU path's radar module reads them
/// in place.
pub fn radar_slots(inputs: &[&BevInputs]) -> Option<RadarSlots> {
    let mut slots = RadarSlots::default();
    radar_slots_into(inputs, &mut slots).then_some(slots)
}

/// [`radar_slots`] into `slots` (reset first, its buffers reused); `false`, and `slots` left
/// as it was, when the inputs carry no radar sweeps (radar off). Reads the graph's sparse
/// pairs, sweep by sweep in their order (cell order, nearest first within a cell): the slots
/// and active cells come out in the order of a scan of the dense `[M, Hr, Wr, K]` index.
pub fn radar_slots_into(inputs: &[&BevInputs], slots: &mut RadarSlots) -> bool {
    let b = inputs.len();
    let ms = inputs[0].radar.sweeps();
    if ms == 0 {
        return false;
    }
    let (hr, wr) = inputs[0].radar.grid;
    slots.reset(b, ms, hr, wr);
    for (bi, i) in inputs.iter().enumerate() {
        for (m, p) in i.radar.pairs.iter().enumerate() {
            slots.reserve(m, p.len());
            for (&cell, f) in p.cell.iter().zip(p.features.as_chunks::<RADAR_FEATURE_DIM>().0) {
                slots.push(bi, m, cell as usize, f);
            }
        }
    }
    true
}
