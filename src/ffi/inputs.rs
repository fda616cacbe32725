//! The network inputs for a reference time: BEV tensors and a summary of what went in.

use std::ffi::c_void;

use crate::error::Error;
use crate::pipeline::{BevInputs, InputsInfo};

use super::context::liranet_context;
use super::status::liranet_status;
use super::{guard, non_null, with_context};

/// Most sweeps of one modality (the config limits L and M to this).
pub const LIRANET_MAX_SWEEPS: usize = 32;
/// Most distinct radars (sensor ids) one context accepts; a frame from one more radar is refused
/// with `LIRANET_STATUS_INVALID_ARGUMENT`. Also the size of the per-radar arrays of
/// `liranet_inputs_info`.
pub const LIRANET_MAX_RADARS: usize = 64;
/// Degraded flag: radar is enabled but no radar frame (of any radar; frames with zero
/// detections count) has a timestamp in the radar history `(t_ref - radar.history_s, t_ref]`.
/// The radar model still runs, on no points.
pub const LIRANET_DEGRADED_NO_RADAR: u32 = 1;
/// Degraded flag: a radar known at the reference time (its first frame is at or before it) is
/// stale: its newest frame at or before `t_ref` is more than `radar.stale_after_s` (default
/// 0.3 s) older than `t_ref`. A radar that stopped sending stays stale; one that sends frames
/// with zero detections is alive.
pub const LIRANET_DEGRADED_RADAR_STALE: u32 = 2;
/// Degraded flag: at least one lidar slot found no sweep within half a sweep interval of its
/// target time (slot 0 always has one, else the call answers `LIRANET_STATUS_NO_DATA`).
pub const LIRANET_DEGRADED_LIDAR_SLOTS_MISSING: u32 = 4;
/// Degraded flag: no map raster has been set (the map tensor is zeros).
pub const LIRANET_DEGRADED_NO_MAP: u32 = 8;
/// Degraded flag: the reference time, or the timestamp of a lidar sweep or radar frame used, is
/// after the newest pose held, so its pose was extrapolated (`pose_extrapolated_us` says by how
/// much; at most `buffer.max_pose_extrapolation_s`).
pub const LIRANET_DEGRADED_POSE_EXTRAPOLATED: u32 = 16;
/// Most tensor dimensions.
pub const LIRANET_MAX_DIMS: usize = 6;
/// Tensor element type: float32.
pub const LIRANET_DTYPE_F32: u32 = 0;
/// Tensor element type: int32.
pub const LIRANET_DTYPE_I32: u32 = 1;
/// `[L*Z, H, W]` f32 binary lidar occupancy; channel `l*Z + k` is height bin k of sweep slot l
/// (slot 0 = the sweep nearest the reference time). Row = y cell, column = x cell.
pub const LIRANET_TENSOR_LIDAR_OCCUPANCY: u32 = 0;
/// `[N, 5]` f32 radar points over all sweeps: x, y, RCS, v_x, v_y (reference frame).
pub const LIRANET_TENSOR_RADAR_POINTS: u32 = 1;
/// `[N]` i32 radar sweep of each point (0 = the most recent interval).
pub const LIRANET_TENSOR_RADAR_POINT_SWEEP: u32 = 2;
/// `[M, Hr, Wr, K]` i32: per radar sweep and radar cell, the K nearest points within d (rows of
/// the points tensor), nearest first, -1 for none.
pub const LIRANET_TENSOR_RADAR_INDEX: u32 = 3;
/// `[M, Hr, Wr, K, 7]` f32: per association, the MLP input x, y, RCS, v_x, v_y, dx, dy
/// (point minus cell centre), zeros where the index is -1.
pub const LIRANET_TENSOR_RADAR_FEATURES: u32 = 4;
/// `[C, H, W]` f32 map raster resampled into the lidar grid (zeros when no map is set).
pub const LIRANET_TENSOR_MAP: u32 = 5;

/// Opaque inputs handle from `liranet_compute_inputs`; release with `liranet_inputs_destroy`.
/// Immutable: may be read from several threads.
#[allow(non_camel_case_types)]
pub struct liranet_inputs {
    inner: BevInputs,
    /// The context that made it, to hand the buffers back on destroy (if it still lives).
    origin: std::sync::Weak<super::Context>,
}

/// A read-only view of one tensor; `data` stays valid until `liranet_inputs_destroy`.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_tensor {
    /// Row-major elements (NULL when the tensor is empty).
    pub data: *const c_void,
    /// `LIRANET_DTYPE_F32` or `LIRANET_DTYPE_I32`.
    pub dtype: u32,
    /// Number of dimensions.
    pub ndim: u32,
    /// Dimensions, outermost first; unused entries 0.
    pub shape: [u64; LIRANET_MAX_DIMS],
    /// Product of the dimensions.
    pub num_elements: u64,
}

/// What went into a set of inputs.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_inputs_info {
    /// The reference time, µs.
    pub t_ref_us: i64,
    /// Reference time minus the reference lidar sweep's timestamp, µs.
    pub lidar_offset_us: i64,
    /// L, the number of lidar slots.
    pub lidar_sweeps: u32,
    /// Slots that found a sweep.
    pub lidar_sweeps_present: u32,
    /// Per slot, the sweep timestamp used, or INT64_MIN when the slot is empty.
    pub lidar_timestamps_us: [i64; LIRANET_MAX_SWEEPS],
    /// Per slot, points that fell inside the grid.
    pub lidar_points_in_grid: [u64; LIRANET_MAX_SWEEPS],
    /// M, the number of radar sweeps (0 when radar is disabled).
    pub radar_sweeps: u32,
    /// Distinct radars with a frame (frames with zero detections included) in the radar history.
    pub radar_sensors: u32,
    /// Per radar sweep, detections (all radars) in its interval, less any whose
    /// motion-compensated position or velocity is not finite as a 32-bit float (a pose history
    /// implying a speed past f32's range): the points the radar features were built from.
    pub radar_points_per_sweep: [u64; LIRANET_MAX_SWEEPS],
    /// (sweep, cell) pairs with at least one associated radar point.
    pub radar_cells_associated: u64,
    /// 1 when a map was set.
    pub map_present: u32,
    /// Bit set of `LIRANET_DEGRADED_*` flags: what was missing (0 when nothing).
    pub degraded: u32,
    /// Time spent taking buffer snapshots and selecting sweeps, ms.
    pub buffering_ms: f64,
    /// Time spent on motion compensation, ms.
    pub motion_ms: f64,
    /// Time spent building the BEV tensors, ms.
    pub features_ms: f64,
    /// How far past the newest pose held the latest time whose pose was needed lies, µs (0 when
    /// no pose was extrapolated).
    pub pose_extrapolated_us: i64,
    /// Per lidar slot, points its sweep lost at decoding to a non-finite field (only with the
    /// config's `lidar.skip_non_finite`; 0 for empty slots).
    pub lidar_points_skipped: [u64; LIRANET_MAX_SWEEPS],
    /// Radars known at the reference time (their first frame is at or before it), at most
    /// `LIRANET_MAX_RADARS`; entries `[0, radars_known)` of the arrays below are valid, by
    /// increasing id. `radar_sensors` counts those with a frame in the radar history.
    pub radars_known: u32,
    /// Per known radar, its sensor id.
    pub radar_ids: [u32; LIRANET_MAX_RADARS],
    /// Per known radar, the timestamp of its newest frame at or before the reference time, µs
    /// (INT64_MIN when that frame is no longer held: older than the buffers keep).
    pub radar_newest_us: [i64; LIRANET_MAX_RADARS],
    /// Per known radar, 1 when it is stale (see `LIRANET_DEGRADED_RADAR_STALE`), else 0.
    pub radar_stale: [u8; LIRANET_MAX_RADARS],
}

/// The C summary of an inputs info.
pub(crate) fn info_to_c(i: &InputsInfo) -> liranet_inputs_info {
    let mut info = liranet_inputs_info {
        t_ref_us: i.t_ref_us,
        lidar_offset_us: i.lidar_offset_us,
        lidar_sweeps: i.lidar_timestamps_us.len() as u32,
        lidar_sweeps_present: i.lidar_timestamps_us.iter().filter(|t| t.is_some()).count() as u32,
        lidar_timestamps_us: [i64::MIN; LIRANET_MAX_SWEEPS],
        lidar_points_in_grid: [0; LIRANET_MAX_SWEEPS],
        radar_sweeps: i.radar_points_per_sweep.len() as u32,
        radar_sensors: i.radar_sensors.len() as u32,
        radar_points_per_sweep: [0; LIRANET_MAX_SWEEPS],
        radar_cells_associated: i.radar_cells_associated as u64,
        map_present: i.map_present as u32,
        degraded: i.degraded,
        buffering_ms: i.timings.buffering_ms,
        motion_ms: i.timings.motion_ms,
        features_ms: i.timings.features_ms,
        pose_extrapolated_us: i.pose_extrapolated_us,
        lidar_points_skipped: [0; LIRANET_MAX_SWEEPS],
        radars_known: i.radars.len().min(LIRANET_MAX_RADARS) as u32,
        radar_ids: [0; LIRANET_MAX_RADARS],
        radar_newest_us: [i64::MIN; LIRANET_MAX_RADARS],
        radar_stale: [0; LIRANET_MAX_RADARS],
    };
    for (k, t) in i.lidar_timestamps_us.iter().enumerate().take(LIRANET_MAX_SWEEPS) {
        info.lidar_timestamps_us[k] = t.unwrap_or(i64::MIN);
    }
    for (k, n) in i.lidar_points_in_grid.iter().enumerate().take(LIRANET_MAX_SWEEPS) {
        info.lidar_points_in_grid[k] = *n as u64;
    }
    for (k, n) in i.lidar_points_skipped.iter().enumerate().take(LIRANET_MAX_SWEEPS) {
        info.lidar_points_skipped[k] = *n as u64;
    }
    for (k, n) in i.radar_points_per_sweep.iter().enumerate().take(LIRANET_MAX_SWEEPS) {
        info.radar_points_per_sweep[k] = *n as u64;
    }
    for (k, r) in i.radars.iter().enumerate().take(LIRANET_MAX_RADARS) {
        info.radar_ids[k] = r.sensor_id;
        info.radar_newest_us[k] = r.newest_us.unwrap_or(i64::MIN);
        info.radar_stale[k] = r.stale as u8;
    }
    info
}

#[test]
fn constants_match_the_runtime() {
    use crate::features::degraded;
    assert_eq!(LIRANET_MAX_RADARS, crate::buffer::MAX_RADARS);
    assert_eq!(
        [LIRANET_DEGRADED_NO_RADAR, LIRANET_DEGRADED_RADAR_STALE, LIRANET_DEGRADED_LIDAR_SLOTS_MISSING, LIRANET_DEGRADED_NO_MAP, LIRANET_DEGRADED_POSE_EXTRAPOLATED],
        [degraded::NO_RADAR, degraded::RADAR_STALE, degraded::LIDAR_SLOTS_MISSING, degraded::NO_MAP, degraded::POSE_EXTRAPOLATED]
    );
    assert_eq!(
        LIRANET_DEGRADED_NO_RADAR | LIRANET_DEGRADED_RADAR_STALE | LIRANET_DEGRADED_LIDAR_SLOTS_MISSING | LIRANET_DEGRADED_NO_MAP | LIRANET_DEGRADED_POSE_EXTRAPOLATED,
        degraded::ALL
    );
}

/// Builds the network inputs for `t_ref_us` and returns them in `*out_inputs` (NULL on failure).
/// Needs a lidar sweep within half a sweep interval of `t_ref_us` (else
/// `LIRANET_STATUS_NO_DATA`) and a pose covering it; anything else missing (radar, older lidar
/// slots, the map, an exact pose) is reported in the info's `degraded` flags, not refused.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_compute_inputs(ctx: *mut liranet_context, t_ref_us: i64, out_inputs: *mut *mut liranet_inputs) -> liranet_status {
    with_context(ctx, "liranet_compute_inputs", |c| {
        non_null(out_inputs, "liranet_compute_inputs: out_inputs")?;
        // SAFETY: non-NULL; the caller promises a writable pointer.
        unsafe { *out_inputs = std::ptr::null_mut() };
        let inner = c.pipeline.inputs(t_ref_us)?;
        let b = Box::new(liranet_inputs { inner, origin: std::sync::Arc::downgrade(c) });
        // SAFETY: as above.
        unsafe { *out_inputs = Box::into_raw(b) };
        Ok(())
    })
}

/// Releases inputs. NULL is a no-op. Each handle must be destroyed exactly once.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_inputs_destroy(inputs: *mut liranet_inputs) {
    if inputs.is_null() {
        return;
    }
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: created by Box::into_raw in liranet_compute_inputs; the caller destroys once.
        let b = unsafe { Box::from_raw(inputs) };
        if let Some(ctx) = b.origin.upgrade() {
            ctx.pipeline.recycle(b.inner);
        }
    });
}

/// Fills `*out` with the summary of the inputs: what contributed (lidar slots, radars and the
/// newest frame of each, the map) and what was missing (`degraded`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_inputs_get_info(inputs: *const liranet_inputs, out: *mut liranet_inputs_info) -> liranet_status {
    guard(None, || {
        non_null(inputs, "liranet_inputs_get_info: inputs")?;
        non_null(out, "liranet_inputs_get_info: out")?;
        // SAFETY: non-NULL, created by liranet_compute_inputs and not yet destroyed (caller's promise).
        let info = info_to_c(&unsafe { &*inputs }.inner.info);
        // SAFETY: non-NULL; the caller promises a writable struct.
        unsafe { *out = info };
        Ok(())
    })
}

fn view<T>(shape: &[usize], data: &[T], dtype: u32) -> liranet_tensor {
    let mut s = [0u64; LIRANET_MAX_DIMS];
    for (k, d) in shape.iter().enumerate() {
        s[k] = *d as u64;
    }
    liranet_tensor {
        data: if data.is_empty() { std::ptr::null() } else { data.as_ptr() as *const c_void },
        dtype,
        ndim: shape.len() as u32,
        shape: s,
        num_elements: data.len() as u64,
    }
}

/// Fills `*out` with a view of tensor `which` (`LIRANET_TENSOR_*`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_inputs_get_tensor(inputs: *const liranet_inputs, which: u32, out: *mut liranet_tensor) -> liranet_status {
    guard(None, || {
        non_null(inputs, "liranet_inputs_get_tensor: inputs")?;
        non_null(out, "liranet_inputs_get_tensor: out")?;
        // SAFETY: as in liranet_inputs_get_info.
        let b = &unsafe { &*inputs }.inner;
        let v = match which {
            LIRANET_TENSOR_LIDAR_OCCUPANCY => view(&b.lidar.shape, &b.lidar.data, LIRANET_DTYPE_F32),
            LIRANET_TENSOR_RADAR_POINTS => view(&b.radar.points.shape, &b.radar.points.data, LIRANET_DTYPE_F32),
            LIRANET_TENSOR_RADAR_POINT_SWEEP => view(&b.radar.point_sweep.shape, &b.radar.point_sweep.data, LIRANET_DTYPE_I32),
            LIRANET_TENSOR_RADAR_INDEX => view(&b.radar.index.shape, &b.radar.index.data, LIRANET_DTYPE_I32),
            LIRANET_TENSOR_RADAR_FEATURES => view(&b.radar.features.shape, &b.radar.features.data, LIRANET_DTYPE_F32),
            LIRANET_TENSOR_MAP => view(&b.map.shape, &b.map.data, LIRANET_DTYPE_F32),
            other => return Err(Error::InvalidArgument(format!("liranet_inputs_get_tensor: unknown tensor id {other}"))),
        };
        // SAFETY: non-NULL; the caller promises a writable struct.
        unsafe { *out = v };
        Ok(())
    })
}
