//! Per-sensor, time-ordered buffers bounded by the configured history (memory never grows with
//! stream length), and the pose history with interpolation at any sweep's own timestamp.
//!
//! Owns: the pose history, held lidar sweeps (already in the vehicle frame of their capture
//! time), held radar frames from every radar. Hands out cheap snapshots (`Arc`s) so the feature
//! stages run without holding any lock.

mod poses;
mod sensors;

pub use poses::{EgoMotion, PoseBuffer};
pub use sensors::{LidarBuffer, MAX_RADARS, RadarBuffer, StoredLidar, StoredRadar};

/// Seconds → microseconds.
pub fn us(s: f64) -> i64 {
    (s * 1e6).round() as i64
}

/// Microseconds → seconds.
pub fn secs(us: i64) -> f64 {
    us as f64 * 1e-6
}
