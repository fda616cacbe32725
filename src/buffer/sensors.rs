//! Held lidar sweeps and radar frames.

use std::collections::{HashMap, VecDeque};
use std::sync::Arc;

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};
use crate::geometry::Pose;
use crate::sensors::{LidarSweep, Points, RadarFrame};

/// A lidar sweep as held: points already in the vehicle frame of the capture time.
#[derive(Debug, Clone)]
pub struct StoredLidar {
    /// Capture time, µs.
    pub timestamp_us: i64,
    /// Points in the vehicle frame at capture time; `value` is intensity.
    pub points: Points,
    /// Vehicle → world at capture, as known at push time (possibly extrapolated).
    pub pose_at_push: Pose,
    /// Points skipped at decoding for a non-finite field (`lidar.skip_non_finite`).
    pub skipped_non_finite: usize,
}

impl StoredLidar {
    /// Moves a decoded sweep into the vehicle frame.
    pub fn from_sweep(s: LidarSweep, pose_at_push: Pose) -> Self {
        let e = crate::geometry::affine_f32(&s.extrinsic);
        let mut p = s.points;
        for i in 0..p.len() {
            let (x, y, z) = (p.x[i], p.y[i], p.z[i]);
            p.x[i] = e[0][0] * x + e[0][1] * y + e[0][2] * z + e[0][3];
            p.y[i] = e[1][0] * x + e[1][1] * y + e[1][2] * z + e[1][3];
            p.z[i] = e[2][0] * x + e[2][1] * y + e[2][2] * z + e[2][3];
        }
        StoredLidar { timestamp_us: s.timestamp_us, points: p, pose_at_push, skipped_non_finite: s.skipped_non_finite }
    }
}

/// A radar frame as held: detections in the vehicle frame at capture time, with their rays.
#[derive(Debug, Clone)]
pub struct StoredRadar {
    /// Capture time, µs.
    pub timestamp_us: i64,
    /// Sensor id.
    pub sensor_id: u32,
    /// Mount position of the sensor in the vehicle frame, m.
    pub mount: Vector3<f64>,
    /// Detections in the vehicle frame; `value` is RCS.
    pub points: Points,
    /// Unit ray (sensor → detection) per point in the vehicle frame: x, y, z.
    pub rays: Vec<[f32; 3]>,
    /// Radial velocity as reported, m/s, positive away from the sensor.
    pub radial_velocity: Vec<f32>,
    /// True when `radial_velocity` was already ego-motion compensated by the sensor.
    pub compensated: bool,
    /// Vehicle → world at capture, as known at push time.
    pub pose_at_push: Pose,
}

impl StoredRadar {
    /// Moves a decoded frame into the vehicle frame and computes the rays.
    pub fn from_frame(f: RadarFrame, pose_at_push: Pose) -> Self {
        let n = f.points.len();
        let mut pts = Points { x: Vec::with_capacity(n), y: Vec::with_capacity(n), z: Vec::with_capacity(n), value: f.points.value };
        let mut rays = Vec::with_capacity(n);
        for i in 0..n {
            let ps = Vector3::new(f.points.x[i] as f64, f.points.y[i] as f64, f.points.z[i] as f64);
            let pv = f.extrinsic * Point3::from(ps);
            let u = f.extrinsic.rotation * ps.normalize();
            pts.x.push(pv.x as f32);
            pts.y.push(pv.y as f32);
            pts.z.push(pv.z as f32);
            rays.push([u.x as f32, u.y as f32, u.z as f32]);
        }
        StoredRadar {
            timestamp_us: f.timestamp_us,
            sensor_id: f.sensor_id,
            mount: f.extrinsic.translation.vector,
            points: pts,
            rays,
            radial_velocity: f.radial_velocity,
            compensated: f.compensated,
            pose_at_push,
        }
    }
}

fn order_check(last: Option<i64>, t: i64, what: &str) -> Result<()> {
    if let Some(last) = last {
        if t == last {
            return Err(Error::DuplicateTimestamp(format!("{what} at {t} µs is already held")));
        }
        if t < last {
            return Err(Error::NonMonotonic(format!("{what} at {t} µs is older than the newest one at {last} µs")));
        }
    }
    Ok(())
}

/// Lidar sweeps in time order, bounded by the history window and a count limit.
#[derive(Debug, Clone)]
pub struct LidarBuffer {
    sweeps: VecDeque<Arc<StoredLidar>>,
    retention_us: i64,
    max_sweeps: usize,
}

impl LidarBuffer {
    /// A buffer keeping sweeps no older than `retention_s` before the newest, at most `max_sweeps`.
    pub fn new(retention_s: f64, max_sweeps: usize) -> Self {
        LidarBuffer { sweeps: VecDeque::new(), retention_us: super::us(retention_s), max_sweeps: max_sweeps.max(1) }
    }

    /// Fails when a sweep at `t` may not be appended.
    pub fn check_append(&self, t: i64) -> Result<()> {
        order_check(self.sweeps.back().map(|s| s.timestamp_us), t, "lidar sweep")
    }

    /// Appends a sweep (after `check_append`) and prunes.
    pub fn push(&mut self, s: StoredLidar) -> Result<()> {
        self.check_append(s.timestamp_us)?;
        let t = s.timestamp_us;
        self.sweeps.push_back(Arc::new(s));
        while self.sweeps.len() > self.max_sweeps
            || self.sweeps.front().is_some_and(|f| t - f.timestamp_us > self.retention_us)
        {
            self.sweeps.pop_front();
        }
        Ok(())
    }

    /// The sweeps held, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Arc<StoredLidar>> {
        self.sweeps.iter()
    }

    /// Number of sweeps held.
    pub fn len(&self) -> usize {
        self.sweeps.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.sweeps.is_empty()
    }

    /// Total points held (for memory accounting).
    pub fn points_held(&self) -> usize {
        self.sweeps.iter().map(|s| s.points.len()).sum()
    }

    /// The sweep nearest `target` within `tolerance` µs (ties go to the older sweep), never newer
    /// than `not_after`.
    pub fn nearest(&self, target: i64, tolerance: i64, not_after: i64) -> Option<Arc<StoredLidar>> {
        self.sweeps
            .iter()
            .filter(|s| s.timestamp_us <= not_after && (s.timestamp_us - target).abs() <= tolerance)
            .min_by_key(|s| ((s.timestamp_us - target).abs(), s.timestamp_us))
            .cloned()
    }
}

/// Most distinct radar sensor ids one context accepts; a frame from one more radar is refused
/// with `InvalidArgument`.
pub const MAX_RADARS: usize = 64;

/// Radar frames from all sensors, sorted by time, bounded by the history window and limits.
#[derive(Debug, Clone)]
pub struct RadarBuffer {
    frames: VecDeque<Arc<StoredRadar>>,
    last_per_sensor: HashMap<u32, i64>,
    first_per_sensor: HashMap<u32, i64>,
    retention_us: i64,
    max_frames: usize,
    max_sensors: usize,
}

impl RadarBuffer {
    /// A buffer keeping frames no older than `retention_s` before the newest, at most `max_frames`.
    pub fn new(retention_s: f64, max_frames: usize) -> Self {
        RadarBuffer {
            frames: VecDeque::new(),
            last_per_sensor: HashMap::new(),
            first_per_sensor: HashMap::new(),
            retention_us: super::us(retention_s),
            max_frames: max_frames.max(1),
            max_sensors: MAX_RADARS,
        }
    }

    /// Fails when a frame from `sensor` at `t` may not be appended.
    pub fn check_append(&self, sensor: u32, t: i64) -> Result<()> {
        if !self.last_per_sensor.contains_key(&sensor) && self.last_per_sensor.len() >= self.max_sensors {
            return Err(Error::InvalidArgument(format!(
                "radar sensor id {sensor}: already {} radars registered (limit {})",
                self.last_per_sensor.len(),
                self.max_sensors
            )));
        }
        order_check(self.last_per_sensor.get(&sensor).copied(), t, &format!("radar frame from sensor {sensor}"))
    }

    /// Inserts a frame in time order (radars interleave) and prunes.
    pub fn push(&mut self, f: StoredRadar) -> Result<()> {
        self.check_append(f.sensor_id, f.timestamp_us)?;
        self.last_per_sensor.insert(f.sensor_id, f.timestamp_us);
        self.first_per_sensor.entry(f.sensor_id).or_insert(f.timestamp_us);
        let t = f.timestamp_us;
        let i = self.frames.partition_point(|g| g.timestamp_us <= t);
        self.frames.insert(i, Arc::new(f));
        let newest = self.frames.back().map(|g| g.timestamp_us).unwrap_or(t);
        while self.frames.len() > self.max_frames
            || self.frames.front().is_some_and(|g| newest - g.timestamp_us > self.retention_us)
        {
            self.frames.pop_front();
        }
        Ok(())
    }

    /// The frames held, in time order.
    pub fn iter(&self) -> impl Iterator<Item = &Arc<StoredRadar>> {
        self.frames.iter()
    }

    /// Every radar ever pushed: id, first and newest frame time, by id.
    pub fn sensors(&self) -> Vec<(u32, i64, i64)> {
        let mut v: Vec<(u32, i64, i64)> = self.first_per_sensor.iter().map(|(&id, &first)| (id, first, self.last_per_sensor[&id])).collect();
        v.sort_unstable();
        v
    }

    /// Registers a radar with its first and newest frame times (replaying a recording's state
    /// snapshot, after its frames). Fails when it would exceed the radar limit or move the newest
    /// time backwards.
    pub fn restore_sensor(&mut self, id: u32, first: i64, last: i64) -> Result<()> {
        if first > last {
            return Err(Error::InvalidArgument(format!("radar sensor {id}: first frame {first} µs after its newest {last} µs")));
        }
        if let Some(&held) = self.last_per_sensor.get(&id) {
            if held > last {
                return Err(Error::NonMonotonic(format!("radar sensor {id}: newest frame {held} µs is after {last} µs")));
            }
        } else if self.last_per_sensor.len() >= self.max_sensors {
            return Err(Error::InvalidArgument(format!("radar sensor id {id}: already {} radars registered (limit {})", self.last_per_sensor.len(), self.max_sensors)));
        }
        self.last_per_sensor.insert(id, last);
        let f = self.first_per_sensor.entry(id).or_insert(first);
        *f = (*f).min(first);
        Ok(())
    }

    /// Number of frames held.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Every radar whose first frame is at or before `t`, by id, with the timestamp of its newest
    /// frame at or before `t` (`None` when that frame is no longer held: older than the retention).
    pub fn radars_at(&self, t: i64) -> Vec<(u32, Option<i64>)> {
        let mut out: Vec<(u32, Option<i64>)> = self
            .first_per_sensor
            .iter()
            .filter(|(_, first)| **first <= t)
            .map(|(&id, _)| {
                let last = self.last_per_sensor[&id];
                let newest = if last <= t {
                    Some(last)
                } else {
                    let b = self.frames.partition_point(|g| g.timestamp_us <= t);
                    self.frames.range(..b).rev().find(|g| g.sensor_id == id).map(|g| g.timestamp_us)
                };
                (id, newest)
            })
            .collect();
        out.sort_unstable_by_key(|r| r.0);
        out
    }

    /// Frames with `from < t ≤ to`, in time order.
    pub fn window(&self, from: i64, to: i64) -> Vec<Arc<StoredRadar>> {
        let a = self.frames.partition_point(|g| g.timestamp_us <= from);
        let b = self.frames.partition_point(|g| g.timestamp_us <= to);
        self.frames.range(a..b).cloned().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pose_xy_yaw;

    fn lidar(t: i64) -> StoredLidar {
        StoredLidar { timestamp_us: t, points: Points { x: vec![1.0], y: vec![0.0], z: vec![0.0], value: vec![0.0] }, pose_at_push: pose_xy_yaw(0.0, 0.0, 0.0), skipped_non_finite: 0 }
    }

    fn radar(sensor: u32, t: i64) -> StoredRadar {
        StoredRadar {
            timestamp_us: t,
            sensor_id: sensor,
            mount: Vector3::zeros(),
            points: Points { x: vec![1.0], y: vec![0.0], z: vec![0.0], value: vec![0.0] },
            rays: vec![[1.0, 0.0, 0.0]],
            radial_velocity: vec![0.0],
            compensated: false,
            pose_at_push: pose_xy_yaw(0.0, 0.0, 0.0),
        }
    }

    #[test]
    fn lidar_bounded_and_nearest() {
        let mut b = LidarBuffer::new(1.0, 100);
        for i in 0..10_000 {
            b.push(lidar(i * 50_000)).unwrap();
        }
        assert_eq!(b.len(), 21); // 1 s at 20 Hz, inclusive
        let last = 9_999 * 50_000;
        assert_eq!(b.nearest(last - 120_000, 50_000, last).unwrap().timestamp_us, last - 100_000);
        // ties go to the older sweep
        assert_eq!(b.nearest(last - 25_000, 50_000, last).unwrap().timestamp_us, last - 50_000);
        assert!(b.nearest(last - 2_000_000, 50_000, last).is_none());
        assert!(matches!(b.push(lidar(last)), Err(Error::DuplicateTimestamp(_))));
        assert!(matches!(b.push(lidar(last - 1)), Err(Error::NonMonotonic(_))));
        assert_eq!(b.len(), 21);
    }

    #[test]
    fn radar_interleaves_sensors_in_time_order() {
        let mut b = RadarBuffer::new(1.0, 1000);
        b.push(radar(0, 100)).unwrap();
        b.push(radar(1, 50)).unwrap(); // another sensor may lag behind
        b.push(radar(0, 200)).unwrap();
        assert!(matches!(b.push(radar(1, 40)), Err(Error::NonMonotonic(_))));
        assert!(matches!(b.push(radar(0, 200)), Err(Error::DuplicateTimestamp(_))));
        let w: Vec<i64> = b.window(0, 1000).iter().map(|f| f.timestamp_us).collect();
        assert_eq!(w, vec![50, 100, 200]);
        let w: Vec<i64> = b.window(50, 100).iter().map(|f| f.timestamp_us).collect();
        assert_eq!(w, vec![100]);
        for i in 0..100_000 {
            b.push(radar(2, 1_000 + i * 10_000)).unwrap();
        }
        assert!(b.len() <= 102);
    }
}
