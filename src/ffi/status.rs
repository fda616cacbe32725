//! Status codes, their descriptions, and the library version.

use std::ffi::c_char;

use crate::error::Error;

/// The result of every fallible call. 0 is success; each failure kind has its own code, and the
/// message of the most recent failure is available from `liranet_last_error()` (this thread) and
/// `liranet_context_last_error()` (that context).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum liranet_status {
    /// Success.
    LIRANET_STATUS_OK = 0,
    /// A required pointer argument was NULL — including a NULL `ctx` (a non-NULL handle that is
    /// not a live context is `LIRANET_STATUS_INVALID_CONTEXT`), and NULL `points` with
    /// `num_points` > 0.
    LIRANET_STATUS_NULL_POINTER = 1,
    /// An argument is invalid in a way no more specific code covers: unknown radar flags, unknown
    /// tensor id, an object or mode index out of range, a detection at the sensor origin, a
    /// radar sensor id beyond the `LIRANET_MAX_RADARS` (64) distinct radars a context accepts, a
    /// timestamp beyond ±2^60 µs, an unknown log level, a log rate-limit window of 0 ms.
    LIRANET_STATUS_INVALID_ARGUMENT = 2,
    /// The config is not UTF-8, not valid JSON, or does not match the config schema (unknown or
    /// missing field, wrong type).
    LIRANET_STATUS_CONFIG_PARSE = 3,
    /// The config parsed, but a field holds an invalid value (the message names the field).
    LIRANET_STATUS_CONFIG_INVALID = 4,
    /// A coordinate, pose entry or value is NaN or infinite.
    LIRANET_STATUS_NON_FINITE = 5,
    /// A lidar sweep with zero points (a radar frame with zero detections is valid).
    LIRANET_STATUS_EMPTY_INPUT = 6,
    /// More points than the configured limit (`lidar.max_points_per_sweep`,
    /// `radar.max_points_per_frame`).
    LIRANET_STATUS_TOO_MANY_POINTS = 7,
    /// The point layout is impossible: stride 0, above `LIRANET_MAX_STRIDE` (4096) or smaller than
    /// a field needs, overlapping, misaligned or missing required fields, a negative offset other
    /// than -1, unknown scalar type.
    LIRANET_STATUS_BAD_LAYOUT = 8,
    /// A timestamp older than the newest already held for the same stream.
    LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP = 9,
    /// A timestamp equal to one already held for the same stream.
    LIRANET_STATUS_DUPLICATE_TIMESTAMP = 10,
    /// The pose history does not cover the frame's timestamp (or the reference time): before the
    /// oldest pose held (the history keeps `buffer.pose_history_s`, by default 1.6 s, and at most
    /// `buffer.max_poses` poses) or more than `buffer.max_pose_extrapolation_s` after the newest.
    LIRANET_STATUS_POSE_NOT_COVERED = 11,
    /// A pose or extrinsic is not a rigid transform (e.g. row-major, scaled, reflected).
    LIRANET_STATUS_INVALID_POSE = 12,
    /// The map raster is malformed: unknown dtype or layout, zero width or height, more than
    /// `map.max_pixels` pixels, `meters_per_pixel` not finite and > 0, `data_bytes` shorter than
    /// the raster. (A NULL `data` is `LIRANET_STATUS_NULL_POINTER`; a non-finite f32 pixel or
    /// pose entry `LIRANET_STATUS_NON_FINITE`; a non-rigid pose `LIRANET_STATUS_INVALID_POSE`.)
    LIRANET_STATUS_INVALID_MAP = 13,
    /// The map raster's channel count differs from the config's `map.channels`.
    LIRANET_STATUS_MAP_CHANNEL_MISMATCH = 14,
    /// The (non-NULL) context handle is not a live context (destroyed, or never created).
    LIRANET_STATUS_INVALID_CONTEXT = 15,
    /// No lidar sweep near the reference time.
    LIRANET_STATUS_NO_DATA = 16,
    /// The weights file cannot be read, is corrupt (truncated, bad header length or header, a
    /// tensor of another dtype than F32, a non-finite value, a tensor missing or unexpected, a
    /// wrong shape) or does not match the config; the message says which.
    LIRANET_STATUS_WEIGHTS = 17,
    /// A run was requested on a context without model weights.
    LIRANET_STATUS_NO_MODEL = 18,
    /// A caller-provided buffer is too small.
    LIRANET_STATUS_BUFFER_TOO_SMALL = 19,
    /// An internal failure (a caught panic); the context stays usable.
    LIRANET_STATUS_INTERNAL = 20,
    /// The config's device (`"gpu"`) cannot be brought up: no wgpu adapter or a driver failure.
    LIRANET_STATUS_DEVICE_UNAVAILABLE = 21,
    /// A recording cannot be started (already recording, the file cannot be created) or failed
    /// while writing (disk full: the message says after how many records); pushes and runs are
    /// not affected by a recording's failure.
    LIRANET_STATUS_RECORDING = 22,
}

/// Maps a runtime error to its status code.
pub fn from_error(e: &Error) -> liranet_status {
    use liranet_status::*;
    match e {
        Error::NullPointer(_) => LIRANET_STATUS_NULL_POINTER,
        Error::ConfigParse(_) => LIRANET_STATUS_CONFIG_PARSE,
        Error::ConfigInvalid(_) => LIRANET_STATUS_CONFIG_INVALID,
        Error::NonFinite(_) => LIRANET_STATUS_NON_FINITE,
        Error::EmptyInput(_) => LIRANET_STATUS_EMPTY_INPUT,
        Error::TooManyPoints(_) => LIRANET_STATUS_TOO_MANY_POINTS,
        Error::BadLayout(_) => LIRANET_STATUS_BAD_LAYOUT,
        Error::NonMonotonic(_) => LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP,
        Error::DuplicateTimestamp(_) => LIRANET_STATUS_DUPLICATE_TIMESTAMP,
        Error::PoseNotCovered(_) => LIRANET_STATUS_POSE_NOT_COVERED,
        Error::InvalidPose(_) => LIRANET_STATUS_INVALID_POSE,
        Error::InvalidMap(_) => LIRANET_STATUS_INVALID_MAP,
        Error::MapChannelMismatch(_) => LIRANET_STATUS_MAP_CHANNEL_MISMATCH,
        Error::NoData(_) => LIRANET_STATUS_NO_DATA,
        Error::InvalidArgument(_) => LIRANET_STATUS_INVALID_ARGUMENT,
        Error::Weights(_) => LIRANET_STATUS_WEIGHTS,
        Error::NoModel(_) => LIRANET_STATUS_NO_MODEL,
        Error::InvalidContext(_) => LIRANET_STATUS_INVALID_CONTEXT,
        Error::BufferTooSmall(_) => LIRANET_STATUS_BUFFER_TOO_SMALL,
        Error::Internal(_) => LIRANET_STATUS_INTERNAL,
        Error::DeviceUnavailable(_) => LIRANET_STATUS_DEVICE_UNAVAILABLE,
        Error::Recording(_) => LIRANET_STATUS_RECORDING,
    }
}

/// The description of a status, as a Rust string.
pub(crate) fn status_name(s: liranet_status) -> &'static str {
    // SAFETY: liranet_status_str returns a static NUL-terminated ASCII string.
    let p = liranet_status_str(s as i32);
    unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap_or("?")
}

/// A static, NUL-terminated description of a status code ("unknown status" for other values).
/// Never NULL; never free it.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_status_str(status: i32) -> *const c_char {
    let s: &'static [u8] = match status {
        0 => b"ok\0",
        1 => b"null pointer\0",
        2 => b"invalid argument\0",
        3 => b"config parse error\0",
        4 => b"invalid config value\0",
        5 => b"non-finite value\0",
        6 => b"empty input\0",
        7 => b"too many points\0",
        8 => b"bad point layout\0",
        9 => b"non-monotonic timestamp\0",
        10 => b"duplicate timestamp\0",
        11 => b"pose history does not cover the time\0",
        12 => b"invalid pose\0",
        13 => b"invalid map\0",
        14 => b"map channel mismatch\0",
        15 => b"invalid context\0",
        16 => b"no data\0",
        17 => b"weights error\0",
        18 => b"no model loaded\0",
        19 => b"buffer too small\0",
        20 => b"internal error\0",
        21 => b"device unavailable\0",
        22 => b"recording error\0",
        _ => b"unknown status\0",
    };
    s.as_ptr() as *const c_char
}

/// The library version, e.g. "0.1.0" (static; never free it). Equals `LIRANET_VERSION_STRING`
/// of the header the program was compiled against when the two match.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}

/// The message of the most recent failed call on the calling thread (empty if none). The pointer
/// stays valid until the next failing liranet call on this thread; never free it. Covers failures
/// before a context exists (e.g. `liranet_context_create`).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_last_error() -> *const c_char {
    super::thread_error_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_status_has_its_own_description() {
        let mut seen = std::collections::HashSet::new();
        for s in 0..=22 {
            // SAFETY-free check through CStr on a static string.
            let p = liranet_status_str(s);
            let text = unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap().to_string();
            assert!(seen.insert(text.clone()), "duplicate description {text}");
            assert_ne!(text, "unknown status");
        }
        let p = liranet_status_str(99);
        assert_eq!(unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap(), "unknown status");
    }
}
