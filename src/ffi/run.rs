//! Inference: `liranet_run` and the result handle (objects, their trajectory modes and
//! waypoints, per-stage timings).

use crate::error::Error;
use crate::pipeline::RunOutput;

use super::context::liranet_context;
use super::inputs::{info_to_c, liranet_inputs_info};
use super::status::liranet_status;
use super::{guard, non_null, with_context};

/// Opaque result of `liranet_run`; release with `liranet_result_destroy`. Immutable.
#[allow(non_camel_case_types)]
pub struct liranet_result {
    inner: RunOutput,
}

/// One detected vehicle, reference vehicle frame (the ego at `t_ref_us`).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_object {
    /// Box centre x, m.
    pub x: f64,
    /// Box centre y, m.
    pub y: f64,
    /// Heading, rad, counter-clockwise from x.
    pub yaw: f64,
    /// Length along the heading, m.
    pub length: f64,
    /// Width, m.
    pub width: f64,
    /// Detection score in (0, 1).
    pub score: f64,
    /// Class: 0 = vehicle.
    pub class_id: u32,
    /// Number of trajectory modes (most probable first).
    pub num_modes: u32,
}

/// One trajectory waypoint: a 2D Laplace, reference frame.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_waypoint {
    /// Seconds after the reference time.
    pub t: f64,
    /// Position, m.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Laplace scale along the reference x axis, m.
    pub sigma_x: f64,
    /// Laplace scale along the reference y axis, m.
    pub sigma_y: f64,
}

/// Per-stage wall times of a run, ms.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_timings {
    /// Buffer snapshots and sweep selection.
    pub buffering_ms: f64,
    /// Motion compensation and BEV features (on the default CPU engine also the network's radar
    /// feature module, which runs there on the radar graph as soon as it is built).
    pub features_ms: f64,
    /// Network forward (the dense layers and the trajectory header).
    pub network_ms: f64,
    /// Box decoding and NMS (between the dense layers and the header, which crops at the
    /// boxes), and trajectory decoding.
    pub decode_ms: f64,
}

/// Runs buffers → features → network → decode for `t_ref_us` and returns the result in
/// `*out_result` (NULL on failure). A context created without weights answers
/// `LIRANET_STATUS_NO_MODEL`; no lidar sweep near `t_ref_us`, `LIRANET_STATUS_NO_DATA`. With
/// radar, older lidar slots or the map missing the run still happens (the radar model runs on
/// no points) and `liranet_result_get_info` reports it in `degraded`. Objects scoring below the
/// config's `detection.score_threshold` (default 0.1) are not returned.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_run(ctx: *mut liranet_context, t_ref_us: i64, out_result: *mut *mut liranet_result) -> liranet_status {
    with_context(ctx, "liranet_run", |c| {
        non_null(out_result, "liranet_run: out_result")?;
        // SAFETY: non-NULL; the caller promises a writable pointer.
        unsafe { *out_result = std::ptr::null_mut() };
        let inner = c.pipeline.run(t_ref_us)?;
        // SAFETY: as above.
        unsafe { *out_result = Box::into_raw(Box::new(liranet_result { inner })) };
        Ok(())
    })
}

/// Releases a result. NULL is a no-op. Each result must be destroyed exactly once.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_destroy(result: *mut liranet_result) {
    if result.is_null() {
        return;
    }
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: created by Box::into_raw in liranet_run; destroyed once (caller's promise).
        drop(unsafe { Box::from_raw(result) });
    });
}

fn get<'a>(result: *const liranet_result, what: &str) -> Result<&'a RunOutput, Error> {
    non_null(result, &format!("{what}: result"))?;
    // SAFETY: non-NULL, from liranet_run, not destroyed (caller's promise).
    Ok(&unsafe { &*result }.inner)
}

/// Number of objects in a result (0 for NULL).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_num_objects(result: *const liranet_result) -> usize {
    std::panic::catch_unwind(|| get(result, "liranet_result_num_objects").map(|r| r.detections.len()).unwrap_or(0)).unwrap_or(0)
}

/// Fills `*out` with object `index`.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_get_object(result: *const liranet_result, index: usize, out: *mut liranet_object) -> liranet_status {
    guard(None, || {
        let r = get(result, "liranet_result_get_object")?;
        non_null(out, "liranet_result_get_object: out")?;
        let d = r.detections.get(index).ok_or_else(|| Error::InvalidArgument(format!("object index {index} out of range (the result holds {})", r.detections.len())))?;
        let o = liranet_object { x: d.bbox.x, y: d.bbox.y, yaw: d.bbox.yaw, length: d.bbox.length, width: d.bbox.width, score: d.score, class_id: d.class, num_modes: d.modes.len() as u32 };
        // SAFETY: non-NULL; the caller promises a writable struct.
        unsafe { *out = o };
        Ok(())
    })
}

/// Writes mode `mode` of object `index`: its probability into `*out_probability` and up to
/// `capacity` waypoints into `out_waypoints`; the number of waypoints the mode has goes into
/// `*out_num_waypoints` (`LIRANET_STATUS_BUFFER_TOO_SMALL` when it exceeds `capacity`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_get_mode(
    result: *const liranet_result,
    index: usize,
    mode: usize,
    out_probability: *mut f64,
    out_waypoints: *mut liranet_waypoint,
    capacity: usize,
    out_num_waypoints: *mut usize,
) -> liranet_status {
    guard(None, || {
        let r = get(result, "liranet_result_get_mode")?;
        non_null(out_probability, "liranet_result_get_mode: out_probability")?;
        non_null(out_num_waypoints, "liranet_result_get_mode: out_num_waypoints")?;
        let d = r.detections.get(index).ok_or_else(|| Error::InvalidArgument(format!("object index {index} out of range (the result holds {})", r.detections.len())))?;
        let m = d.modes.get(mode).ok_or_else(|| Error::InvalidArgument(format!("mode {mode} out of range (object {index} has {})", d.modes.len())))?;
        // SAFETY: non-NULL, writable (caller's promise).
        unsafe {
            *out_probability = m.probability;
            *out_num_waypoints = m.waypoints.len();
        }
        if m.waypoints.len() > capacity {
            return Err(Error::BufferTooSmall(format!("mode has {} waypoints, capacity is {capacity}", m.waypoints.len())));
        }
        non_null(out_waypoints, "liranet_result_get_mode: out_waypoints")?;
        for (k, w) in m.waypoints.iter().enumerate() {
            // SAFETY: k < len ≤ capacity; the caller promises `capacity` writable elements.
            unsafe { *out_waypoints.add(k) = liranet_waypoint { t: w.t, x: w.x, y: w.y, sigma_x: w.sigma_x, sigma_y: w.sigma_y } };
        }
        Ok(())
    })
}

/// Fills `*out` with what went into the run — the same summary `liranet_inputs_get_info` gives
/// for `liranet_compute_inputs` at that reference time: lidar slots present, radars known with
/// their newest frame and staleness, map present, pose extrapolation, the `degraded` flags.
/// `*out` is a copy; it stays valid after the result is destroyed. Any thread.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_get_info(result: *const liranet_result, out: *mut liranet_inputs_info) -> liranet_status {
    guard(None, || {
        let r = get(result, "liranet_result_get_info")?;
        non_null(out, "liranet_result_get_info: out")?;
        let info = info_to_c(&r.info);
        // SAFETY: non-NULL; the caller promises a writable struct.
        unsafe { *out = info };
        Ok(())
    })
}

/// Fills `*out` with the per-stage timings of the run, and `*out_t_ref_us` (may be NULL) with its
/// reference time.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_result_get_timings(result: *const liranet_result, out: *mut liranet_timings, out_t_ref_us: *mut i64) -> liranet_status {
    guard(None, || {
        let r = get(result, "liranet_result_get_timings")?;
        non_null(out, "liranet_result_get_timings: out")?;
        let t = r.timings;
        // SAFETY: non-NULL, writable (caller's promise).
        unsafe {
            *out = liranet_timings { buffering_ms: t.buffering_ms, features_ms: t.features_ms, network_ms: t.network_ms, decode_ms: t.decode_ms };
            if !out_t_ref_us.is_null() {
                *out_t_ref_us = r.t_ref_us;
            }
        }
        Ok(())
    })
}
