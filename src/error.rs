//! The one error type of the runtime. Every variant maps onto one C status code
//! (`crate::ffi::status`), so a caller in C learns *what kind* of input was wrong and
//! the message says *which* value.

use thiserror::Error;

/// Result alias used across the runtime.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in the runtime. The message names the offending value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A required pointer was NULL (only produced at the C boundary).
    #[error("null pointer: {0}")]
    NullPointer(String),
    /// The configuration JSON could not be parsed.
    #[error("config parse error: {0}")]
    ConfigParse(String),
    /// The configuration parsed but a field holds an invalid value.
    #[error("invalid config: {0}")]
    ConfigInvalid(String),
    /// A coordinate, pose entry or scalar is NaN or infinite.
    #[error("non-finite value: {0}")]
    NonFinite(String),
    /// A point buffer with zero points, or a map of zero size.
    #[error("empty input: {0}")]
    EmptyInput(String),
    /// More points (or pixels) than the configured limit.
    #[error("too many points: {0}")]
    TooManyPoints(String),
    /// The byte stride is smaller than the fields it must hold, or a field is misplaced.
    #[error("bad point layout: {0}")]
    BadLayout(String),
    /// A timestamp older than the newest one already held for that stream.
    #[error("non-monotonic timestamp: {0}")]
    NonMonotonic(String),
    /// A timestamp equal to one already held for that stream.
    #[error("duplicate timestamp: {0}")]
    DuplicateTimestamp(String),
    /// The pose history does not cover the requested time.
    #[error("pose history does not cover the time: {0}")]
    PoseNotCovered(String),
    /// A pose or extrinsic is not a rigid transform.
    #[error("invalid pose: {0}")]
    InvalidPose(String),
    /// The map raster is malformed (zero size, bad resolution, buffer too short).
    #[error("invalid map: {0}")]
    InvalidMap(String),
    /// The map raster has a different channel count from the config.
    #[error("map channel mismatch: {0}")]
    MapChannelMismatch(String),
    /// No lidar sweep near the reference time, so there is nothing to build inputs from.
    #[error("no data: {0}")]
    NoData(String),
    /// Any other invalid argument (bad enum value, bad tensor id, ...).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// The weights file could not be read or does not match the config.
    #[error("weights error: {0}")]
    Weights(String),
    /// A run was requested but no model weights were loaded.
    #[error("no model loaded: {0}")]
    NoModel(String),
    /// The context handle is not a live context.
    #[error("invalid context: {0}")]
    InvalidContext(String),
    /// A caller-provided buffer is too small.
    #[error("buffer too small: {0}")]
    BufferTooSmall(String),
    /// The configured compute device cannot be brought up (no wgpu adapter, driver failure).
    #[error("device unavailable: {0}")]
    DeviceUnavailable(String),
    /// A recording could not be started, written or finished, or a recording file is not one.
    #[error("recording: {0}")]
    Recording(String),
    /// An internal failure (a caught panic, a poisoned lock).
    #[error("internal error: {0}")]
    Internal(String),
}
