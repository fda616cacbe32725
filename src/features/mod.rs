//! Feature stage: the BEV input tensors the network sees.
//!
//! - [`lidar`]: binary occupancy, one z-binned volume per sweep, `[L·Z, H, W]`.
//! - [`radar`]: the radar graph — for every radar-grid cell its K nearest points within d, per
//!   sweep, as index and feature tensors for the learned MLP (paper eq. 1).
//! - [`map`]: the HD-map raster resampled into the reference BEV grid, `[C, H, W]`.

pub mod lidar;
pub mod map;
pub mod radar;

use crate::geometry::Pose;

/// Per-stage wall times of one `inputs` call, milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimings {
    /// Taking snapshots of the buffers and selecting sweeps.
    pub buffering_ms: f64,
    /// Motion compensation (pose interpolation, radar velocity compensation). The radar's part
    /// runs in the features step's radar branch, beside the lidar voxelisation; its time is
    /// counted here and not in `features_ms`, so that the two still add up to their wall time.
    pub motion_ms: f64,
    /// Lidar voxelisation, radar graph and map resampling (run side by side: this is the
    /// step's wall time, less the radar's motion compensation; the three below are each
    /// part's own).
    pub features_ms: f64,
    /// Of the features step: the lidar voxelisation.
    pub lidar_ms: f64,
    /// Of the features step: the radar graph.
    pub radar_graph_ms: f64,
    /// Of the features step: the map resampling.
    pub map_ms: f64,
    /// Of the features step, in a run on the native engine: the network's radar feature module
    /// on the graph, run in the radar branch after the map (the lidar voxelisation is the longer
    /// branch); 0 otherwise.
    pub radar_module_ms: f64,
}

/// Bits of [`InputsInfo::degraded`]: what was missing from a set of inputs (0: nothing).
pub mod degraded {
    /// Radar is enabled but no radar frame (of any radar, empty frames included) has a timestamp
    /// in the radar history `(t_ref − radar.history_s, t_ref]`. The radar model still runs (on
    /// no points).
    pub const NO_RADAR: u32 = 1 << 0;
    /// A radar known at the reference time (its first frame is at or before it) is stale: its
    /// newest frame at or before `t_ref` is more than `radar.stale_after_s` older than `t_ref`.
    pub const RADAR_STALE: u32 = 1 << 1;
    /// At least one lidar slot found no sweep near its target time (slot 0 always has one).
    pub const LIDAR_SLOTS_MISSING: u32 = 1 << 2;
    /// No map raster has been set.
    pub const NO_MAP: u32 = 1 << 3;
    /// The reference time, or the timestamp of a lidar sweep or radar frame used, is after the
    /// newest pose held: its pose was extrapolated (up to `buffer.max_pose_extrapolation_s`).
    pub const POSE_EXTRAPOLATED: u32 = 1 << 4;
    /// Every flag.
    pub const ALL: u32 = NO_RADAR | RADAR_STALE | LIDAR_SLOTS_MISSING | NO_MAP | POSE_EXTRAPOLATED;

    /// The names of the flags set in `bits`, e.g. "no radar, no map".
    pub fn describe(bits: u32) -> String {
        let names = [(NO_RADAR, "no radar"), (RADAR_STALE, "radar stale"), (LIDAR_SLOTS_MISSING, "lidar slots missing"), (NO_MAP, "no map"), (POSE_EXTRAPOLATED, "pose extrapolated")];
        let v: Vec<&str> = names.iter().filter(|(b, _)| bits & b != 0).map(|(_, n)| *n).collect();
        v.join(", ")
    }
}

/// One radar known to the context at a reference time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RadarStatus {
    /// The radar's sensor id.
    pub sensor_id: u32,
    /// Timestamp of its newest frame at or before the reference time, µs (`None`: no longer held,
    /// older than the buffers' retention).
    pub newest_us: Option<i64>,
    /// True when it is stale (see [`degraded::RADAR_STALE`]).
    pub stale: bool,
}

/// What went into one set of inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct InputsInfo {
    /// The reference time, µs.
    pub t_ref_us: i64,
    /// Per lidar slot, the timestamp of the sweep used (`None`: no sweep near that slot's time).
    pub lidar_timestamps_us: Vec<Option<i64>>,
    /// Per lidar slot, points that fell inside the grid.
    pub lidar_points_in_grid: Vec<usize>,
    /// Per radar sweep, the number of detections (all radars) in its interval, less any whose
    /// motion-compensated position or velocity is not finite as an f32 (a pose history implying
    /// a speed past f32's range; [`crate::motion::radar_to_reference`]): the points the radar
    /// features were built from.
    pub radar_points_per_sweep: Vec<usize>,
    /// Distinct radar sensor ids with a frame (zero detections included) in the radar history.
    pub radar_sensors: Vec<u32>,
    /// Reference time minus the reference lidar sweep's timestamp, µs (the lidar–radar pairing
    /// offset: radar sweeps end at the reference time).
    pub lidar_offset_us: i64,
    /// True when a map was set.
    pub map_present: bool,
    /// Per lidar slot, the points its sweep lost at decoding to a non-finite field (with
    /// `lidar.skip_non_finite`; 0 for empty slots).
    pub lidar_points_skipped: Vec<usize>,
    /// (sweep, cell) pairs with at least one associated radar point.
    pub radar_cells_associated: usize,
    /// Every radar known at the reference time, by id, with its newest frame and staleness.
    pub radars: Vec<RadarStatus>,
    /// How far past the newest pose the latest time whose pose was needed lies, µs (0 when
    /// nothing was extrapolated).
    pub pose_extrapolated_us: i64,
    /// Bit set of [`degraded`] flags: what was missing (0 when nothing).
    pub degraded: u32,
    /// Stage timings.
    pub timings: StageTimings,
}

/// The network inputs for one reference time, in the vehicle frame at that time.
#[derive(Debug, Clone, PartialEq)]
pub struct BevInputs {
    /// `[L·Z, H, W]` binary occupancy.
    pub lidar: Tensor<f32>,
    /// The radar graph (empty tensors when radar is disabled).
    pub radar: radar::RadarGraph,
    /// `[C, H, W]` resampled map (zeros when no map was set).
    pub map: Tensor<f32>,
    /// Vehicle → world at the reference time.
    pub reference_pose: Pose,
    /// What went in.
    pub info: InputsInfo,
}


/// A dense row-major tensor with its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Tensor<T> {
    /// Dimensions, outermost first.
    pub shape: Vec<usize>,
    /// `shape.iter().product()` elements, row-major.
    pub data: Vec<T>,
}

impl<T: Clone + Default> Tensor<T> {
    /// A tensor filled with `T::default()`.
    pub fn zeros(shape: &[usize]) -> Self {
        Tensor { shape: shape.to_vec(), data: vec![T::default(); shape.iter().product()] }
    }
}

impl<T: Clone> Tensor<T> {
    /// A tensor of `shape` filled with `value`, in `data`'s memory (grown if too small): for
    /// buffers handed back by an earlier call ([`Spare`]).
    pub fn filled_in(shape: &[usize], value: T, mut data: Vec<T>) -> Self {
        data.clear();
        data.resize(shape.iter().product(), value);
        Tensor { shape: shape.to_vec(), data }
    }
}

/// Large buffers of one set of inputs handed back for the next (the pipeline's runs build
/// tensors of the same sizes every time: reusing them means a steady stream of runs neither
/// allocates them again nor lets other threads' blocks take their place in the heap between two
/// runs, which made a long-running heap grow; docs/SOAK.md).
#[derive(Debug, Default)]
pub struct Spare {
    f32s: Vec<Vec<f32>>,
    i32s: Vec<Vec<i32>>,
    pairs: Vec<radar::SweepPairs>,
}

/// Buffers of each type a [`Spare`] keeps at most.
const SPARE_BUFFERS: usize = 8;

fn take_fitting<T>(kept: &mut Vec<Vec<T>>, len: usize) -> Vec<T> {
    // One of exactly `len` elements (the same tensor as last time, in a steady stream), else the
    // smallest that holds `len`.
    let best = kept.iter().position(|v| v.len() == len).or_else(|| {
        kept.iter().enumerate().filter(|(_, v)| v.capacity() >= len).min_by_key(|(_, v)| v.capacity()).map(|(i, _)| i)
    });
    best.map(|i| kept.swap_remove(i)).unwrap_or_default()
}

impl Spare {
    /// An f32 buffer with room for `len` (contents unspecified: use with [`Tensor::filled_in`]).
    pub fn f32s(&mut self, len: usize) -> Vec<f32> {
        take_fitting(&mut self.f32s, len)
    }

    /// An i32 buffer with room for `len` (contents unspecified).
    pub fn i32s(&mut self, len: usize) -> Vec<i32> {
        take_fitting(&mut self.i32s, len)
    }

    /// Keeps `v` for a later call (at most a few buffers; empty ones are dropped).
    pub fn give_f32s(&mut self, v: Vec<f32>) {
        if v.capacity() > 0 && self.f32s.len() < SPARE_BUFFERS {
            self.f32s.push(v);
        }
    }

    /// Keeps `v` for a later call.
    pub fn give_i32s(&mut self, v: Vec<i32>) {
        if v.capacity() > 0 && self.i32s.len() < SPARE_BUFFERS {
            self.i32s.push(v);
        }
    }

    /// The radar graph's sparse lists of the last set of inputs handed back (empty when none):
    /// for [`radar::build_graph_in`], which clears and refills them.
    pub fn pairs(&mut self) -> Vec<radar::SweepPairs> {
        std::mem::take(&mut self.pairs)
    }

    /// Keeps a graph's sparse lists for the next set of inputs.
    pub fn give_pairs(&mut self, p: Vec<radar::SweepPairs>) {
        self.pairs = p;
    }

    /// Buffers kept, f32 and i32.
    pub fn kept(&self) -> (usize, usize) {
        (self.f32s.len(), self.i32s.len())
    }
}

impl<T> Tensor<T> {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A buffer handed back is handed out again (the same memory) for a request it holds, the
    /// smallest that fits first; its old contents never show through `filled_in`.
    #[test]
    fn spare_buffers_come_back_filled_afresh() {
        let mut spare = Spare::default();
        let (small, large) = (vec![7.0f32; 100], vec![9.0f32; 1000]);
        let (p_small, p_large) = (small.as_ptr(), large.as_ptr());
        spare.give_f32s(large);
        spare.give_f32s(small);
        assert_eq!(spare.kept(), (2, 0));
        let t = Tensor::filled_in(&[2, 40], 0.0f32, spare.f32s(80));
        assert_eq!((t.data.as_ptr(), t.shape.as_slice(), t.data.len()), (p_small, &[2usize, 40][..], 80));
        assert!(t.data.iter().all(|&v| v == 0.0));
        let u = Tensor::filled_in(&[500], -1i32, spare.i32s(500));
        assert_eq!(u.data, vec![-1; 500]);
        let big = spare.f32s(1000);
        assert_eq!((big.as_ptr(), spare.kept()), (p_large, (0, 0)));
        // Nothing fits: a new (empty) buffer, which `filled_in` sizes.
        assert_eq!(spare.f32s(5).capacity(), 0);
        spare.give_f32s(Vec::new());
        assert_eq!(spare.kept(), (0, 0));
        for _ in 0..20 {
            spare.give_i32s(vec![0; 4]);
        }
        assert_eq!(spare.kept(), (0, SPARE_BUFFERS));
    }
}
