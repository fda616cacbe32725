//! Pushing sensor streams and setting the map. Every push is validated completely before any
//! held data is touched; on failure the context holds exactly what it held before.

use std::ffi::c_void;

use crate::error::Error;
use crate::sensors::{MapDtype, MapLayout, PointLayout, ScalarType};

use super::context::liranet_context;
use super::status::liranet_status;
use super::{non_null, with_context};

/// Point fields are 32-bit floats.
pub const LIRANET_SCALAR_F32: u32 = 0;
/// Point fields are 64-bit floats.
pub const LIRANET_SCALAR_F64: u32 = 1;
/// Offset value marking an absent optional field.
pub const LIRANET_FIELD_ABSENT: i32 = -1;
/// Radar frame flag: `radial_velocity` is already ego-motion compensated (like nuScenes'
/// `vx_comp`, `vy_comp`); liranet then does not compensate it again.
pub const LIRANET_RADAR_COMPENSATED: u32 = 1;
/// Map element type: uint8, scaled to [0, 1] by /255.
pub const LIRANET_MAP_U8: u32 = 0;
/// Map element type: float32, used as is.
pub const LIRANET_MAP_F32: u32 = 1;
/// Map layout: interleaved, `data[(row * width + col) * channels + ch]`.
pub const LIRANET_MAP_HWC: u32 = 0;
/// Map layout: planar, `data[(ch * height + row) * width + col]`.
pub const LIRANET_MAP_CHW: u32 = 1;
/// Timestamps (µs) beyond ±this are refused with `LIRANET_STATUS_INVALID_ARGUMENT` (2^60).
pub const LIRANET_MAX_ABS_TIMESTAMP_US: i64 = 1_152_921_504_606_846_976;

/// Largest accepted point stride in bytes; a larger one is refused with
/// `LIRANET_STATUS_BAD_LAYOUT`.
pub const LIRANET_MAX_STRIDE: u32 = 4096;

/// Byte layout of a lidar point record. Offsets are in bytes from the start of a record;
/// `LIRANET_FIELD_ABSENT` (-1) marks an absent optional field. x, y, z are required.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_lidar_layout {
    /// Bytes from one point to the next.
    pub stride: u32,
    /// `LIRANET_SCALAR_F32` or `LIRANET_SCALAR_F64`, for every field.
    pub scalar_type: u32,
    /// Offset of x.
    pub x_offset: i32,
    /// Offset of y.
    pub y_offset: i32,
    /// Offset of z.
    pub z_offset: i32,
    /// Offset of intensity, or -1.
    pub intensity_offset: i32,
}

/// Byte layout of a radar detection record. x, y and radial velocity are required; z and RCS
/// may be `LIRANET_FIELD_ABSENT` (read as 0).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_radar_layout {
    /// Bytes from one detection to the next.
    pub stride: u32,
    /// `LIRANET_SCALAR_F32` or `LIRANET_SCALAR_F64`, for every field.
    pub scalar_type: u32,
    /// Offset of x.
    pub x_offset: i32,
    /// Offset of y.
    pub y_offset: i32,
    /// Offset of z, or -1.
    pub z_offset: i32,
    /// Offset of the radar cross-section, or -1.
    pub rcs_offset: i32,
    /// Offset of the radial velocity (m/s, positive away from the sensor).
    pub radial_velocity_offset: i32,
}

/// One lidar sweep. `points` is read during the call only (copied); it must hold
/// `(num_points - 1) * layout.stride` bytes plus the last record's fields.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_lidar_sweep {
    /// Capture time, µs. Strictly increasing from sweep to sweep.
    pub timestamp_us: i64,
    /// Sensor → vehicle, column-major 4×4 (Eigen `Isometry3d::matrix().data()`).
    pub extrinsic: [f64; 16],
    /// Point records in the sensor frame, metres.
    pub points: *const c_void,
    /// Number of records.
    pub num_points: usize,
    /// Their layout.
    pub layout: liranet_lidar_layout,
}

/// One radar frame: one sensor's detections at one time. Each `sensor_id` is its own stream with
/// strictly increasing timestamps; streams of different radars may interleave freely. At most
/// `LIRANET_MAX_RADARS` (64) distinct ids per context. A frame with `num_points` 0 (and `points`
/// then may be NULL) is valid: a radar cycle that saw nothing, which keeps the radar from being
/// reported stale.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_radar_frame {
    /// Capture time, µs.
    pub timestamp_us: i64,
    /// Which radar.
    pub sensor_id: u32,
    /// Bit set of `LIRANET_RADAR_*` flags.
    pub flags: u32,
    /// Sensor → vehicle, column-major 4×4.
    pub extrinsic: [f64; 16],
    /// Detection records in the sensor frame (read during the call only); may be NULL when
    /// `num_points` is 0.
    pub points: *const c_void,
    /// Number of records.
    pub num_points: usize,
    /// Their layout.
    pub layout: liranet_radar_layout,
}

/// An HD-map raster in the world frame. Pixel (row i, column j) has its centre at
/// `(j * meters_per_pixel, i * meters_per_pixel, 0)` in the raster frame; `pose` is raster
/// frame → world (column-major 4×4). `data` is read during the call only (copied).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct liranet_map_raster {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Channels; must equal the config's `map.channels`.
    pub channels: u32,
    /// `LIRANET_MAP_U8` or `LIRANET_MAP_F32`.
    pub dtype: u32,
    /// `LIRANET_MAP_HWC` or `LIRANET_MAP_CHW`.
    pub layout: u32,
    /// Metres per pixel.
    pub meters_per_pixel: f64,
    /// Raster frame → world, column-major 4×4.
    pub pose: [f64; 16],
    /// Pixel data.
    pub data: *const c_void,
    /// Size of `data` in bytes (at least width × height × channels × element size).
    pub data_bytes: usize,
}

#[test]
fn timestamp_limit_matches_the_pipeline() {
    assert_eq!(LIRANET_MAX_ABS_TIMESTAMP_US, crate::pipeline::MAX_ABS_TIMESTAMP_US);
}

fn scalar(t: u32, what: &str) -> Result<ScalarType, Error> {
    match t {
        LIRANET_SCALAR_F32 => Ok(ScalarType::F32),
        LIRANET_SCALAR_F64 => Ok(ScalarType::F64),
        other => Err(Error::BadLayout(format!("{what}: unknown scalar_type {other}"))),
    }
}

fn offset(o: i32, name: &str, what: &str) -> Result<Option<usize>, Error> {
    match o {
        -1 => Ok(None),
        o if o >= 0 => Ok(Some(o as usize)),
        o => Err(Error::BadLayout(format!("{what}: {name}_offset {o} is negative (use -1 for absent)"))),
    }
}

fn stride(s: u32, what: &str) -> Result<usize, Error> {
    if s > LIRANET_MAX_STRIDE {
        return Err(Error::BadLayout(format!("{what}: stride {s} exceeds {LIRANET_MAX_STRIDE} bytes")));
    }
    Ok(s as usize)
}

impl liranet_lidar_layout {
    fn to_layout(self) -> Result<PointLayout, Error> {
        let w = "lidar layout";
        Ok(PointLayout {
            stride: stride(self.stride, w)?,
            scalar: scalar(self.scalar_type, w)?,
            offsets: [
                offset(self.x_offset, "x", w)?,
                offset(self.y_offset, "y", w)?,
                offset(self.z_offset, "z", w)?,
                offset(self.intensity_offset, "intensity", w)?,
                None,
            ],
        })
    }
}

impl liranet_radar_layout {
    fn to_layout(self) -> Result<PointLayout, Error> {
        let w = "radar layout";
        Ok(PointLayout {
            stride: stride(self.stride, w)?,
            scalar: scalar(self.scalar_type, w)?,
            offsets: [
                offset(self.x_offset, "x", w)?,
                offset(self.y_offset, "y", w)?,
                offset(self.z_offset, "z", w)?,
                offset(self.rcs_offset, "rcs", w)?,
                offset(self.radial_velocity_offset, "radial_velocity", w)?,
            ],
        })
    }
}

/// The layout of `pcl::PointXYZI` (32 bytes: x, y, z at 0, 4, 8; intensity at 16).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_lidar_layout_pcl_xyzi() -> liranet_lidar_layout {
    liranet_lidar_layout { stride: 32, scalar_type: LIRANET_SCALAR_F32, x_offset: 0, y_offset: 4, z_offset: 8, intensity_offset: 16 }
}

/// The layout of packed `float[4]` records x, y, z, intensity (16 bytes).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_lidar_layout_packed_xyzi() -> liranet_lidar_layout {
    liranet_lidar_layout { stride: 16, scalar_type: LIRANET_SCALAR_F32, x_offset: 0, y_offset: 4, z_offset: 8, intensity_offset: 12 }
}

/// The layout of packed `float[5]` radar records x, y, z, rcs, radial velocity (20 bytes).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_radar_layout_packed() -> liranet_radar_layout {
    liranet_radar_layout { stride: 20, scalar_type: LIRANET_SCALAR_F32, x_offset: 0, y_offset: 4, z_offset: 8, rcs_offset: 12, radial_velocity_offset: 16 }
}

/// Views the caller's point buffer as bytes, after the count and layout are known to be sane.
///
/// # Safety
/// `points` must be valid for reads of `layout.required_bytes(n)` bytes (the caller's promise).
unsafe fn point_bytes<'a>(points: *const c_void, n: usize, layout: &PointLayout) -> &'a [u8] {
    let len = layout.required_bytes(n);
    // SAFETY: per the function contract.
    unsafe { std::slice::from_raw_parts(points as *const u8, len) }
}

fn check_count(points: *const c_void, n: usize, max: usize, what: &str) -> Result<(), Error> {
    if n == 0 {
        return Err(Error::EmptyInput(format!("{what}: num_points is 0")));
    }
    if n > max {
        return Err(Error::TooManyPoints(format!("{what}: {n} points exceed the limit of {max}")));
    }
    non_null(points, &format!("{what}: points"))
}

/// Pushes a lidar sweep. The pose history must cover `timestamp_us` (push poses first; up to
/// `buffer.max_pose_extrapolation_s` past the newest pose is accepted). A point with a NaN or
/// infinite field refuses the sweep with `LIRANET_STATUS_NON_FINITE`, unless the config sets
/// `lidar.skip_non_finite` (then such points are skipped and counted in the inputs info's
/// `lidar_points_skipped`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_push_lidar(ctx: *mut liranet_context, sweep: *const liranet_lidar_sweep) -> liranet_status {
    with_context(ctx, "liranet_push_lidar", |c| {
        non_null(sweep, "liranet_push_lidar: sweep")?;
        // SAFETY: non-NULL; the caller promises a valid struct.
        let s = unsafe { &*sweep };
        let layout = s.layout.to_layout()?;
        let cfg = c.pipeline.config();
        layout.validate(&crate::sensors::LIDAR_FIELDS, "lidar layout")?;
        check_count(s.points, s.num_points, cfg.lidar.max_points_per_sweep, "lidar sweep")?;
        // SAFETY: points non-NULL, count and layout validated; the caller promises the buffer size.
        let bytes = unsafe { point_bytes(s.points, s.num_points, &layout) };
        c.pipeline.push_lidar_bytes(s.timestamp_us, &s.extrinsic, bytes, s.num_points, &layout)
    })
}

/// Pushes a radar frame. The pose history must cover `timestamp_us`. Zero detections are
/// accepted (see `liranet_radar_frame`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_push_radar(ctx: *mut liranet_context, frame: *const liranet_radar_frame) -> liranet_status {
    with_context(ctx, "liranet_push_radar", |c| {
        non_null(frame, "liranet_push_radar: frame")?;
        // SAFETY: non-NULL; the caller promises a valid struct.
        let f = unsafe { &*frame };
        let layout = f.layout.to_layout()?;
        let cfg = c.pipeline.config();
        if f.flags & !LIRANET_RADAR_COMPENSATED != 0 {
            return Err(Error::InvalidArgument(format!("liranet_push_radar: unknown flags 0x{:x}", f.flags)));
        }
        layout.validate(&crate::sensors::RADAR_FIELDS, "radar layout")?;
        let bytes: &[u8] = if f.num_points == 0 {
            &[]
        } else {
            check_count(f.points, f.num_points, cfg.radar.max_points_per_frame, &format!("radar frame (sensor {})", f.sensor_id))?;
            // SAFETY: as for lidar.
            unsafe { point_bytes(f.points, f.num_points, &layout) }
        };
        c.pipeline.push_radar_bytes(f.timestamp_us, f.sensor_id, &f.extrinsic, bytes, f.num_points, &layout, f.flags & LIRANET_RADAR_COMPENSATED != 0)
    })
}

/// Pushes an ego pose: vehicle → world at `timestamp_us`, column-major 4×4 (`pose` points to 16
/// doubles, read during the call only). Timestamps strictly increasing.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_push_pose(ctx: *mut liranet_context, timestamp_us: i64, pose: *const f64) -> liranet_status {
    with_context(ctx, "liranet_push_pose", |c| {
        non_null(pose, "liranet_push_pose: pose")?;
        // SAFETY: non-NULL; the caller promises 16 readable doubles.
        let m: &[f64; 16] = unsafe { &*(pose as *const [f64; 16]) };
        c.pipeline.push_pose_col_major(timestamp_us, m)
    })
}

/// Sets (replaces) the HD-map raster. On failure the previous map stays in place.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_set_map(ctx: *mut liranet_context, map: *const liranet_map_raster) -> liranet_status {
    with_context(ctx, "liranet_set_map", |c| {
        non_null(map, "liranet_set_map: map")?;
        // SAFETY: non-NULL; the caller promises a valid struct.
        let m = unsafe { &*map };
        let dtype = match m.dtype {
            LIRANET_MAP_U8 => MapDtype::U8,
            LIRANET_MAP_F32 => MapDtype::F32,
            other => return Err(Error::InvalidMap(format!("unknown map dtype {other}"))),
        };
        let layout = match m.layout {
            LIRANET_MAP_HWC => MapLayout::Hwc,
            LIRANET_MAP_CHW => MapLayout::Chw,
            other => return Err(Error::InvalidMap(format!("unknown map layout {other}"))),
        };
        if m.width == 0 || m.height == 0 {
            return Err(Error::InvalidMap(format!("map size is {}×{}: width and height must be > 0", m.width, m.height)));
        }
        let cfg = c.pipeline.config();
        if m.channels as usize != cfg.map.channels {
            return Err(Error::MapChannelMismatch(format!("map has {} channels, the config expects {}", m.channels, cfg.map.channels)));
        }
        non_null(m.data, "liranet_set_map: data")?;
        let pixels = m.width as usize * m.height as usize;
        if pixels > cfg.map.max_pixels {
            return Err(Error::InvalidMap(format!("map of {}×{} pixels exceeds map.max_pixels {}", m.width, m.height, cfg.map.max_pixels)));
        }
        let esz = if dtype == MapDtype::U8 { 1 } else { 4 };
        let need = pixels * m.channels as usize * esz;
        if m.data_bytes < need {
            return Err(Error::InvalidMap(format!("data_bytes {} is less than the {need} bytes a {}×{}×{} raster needs", m.data_bytes, m.width, m.height, m.channels)));
        }
        // SAFETY: non-NULL; the caller promises `data_bytes` readable bytes; we read `need` ≤ that.
        let bytes = unsafe { std::slice::from_raw_parts(m.data as *const u8, need) };
        c.pipeline.set_map_bytes(m.width as usize, m.height as usize, m.channels as usize, dtype, layout, bytes, m.meters_per_pixel, &m.pose)
    })
}
