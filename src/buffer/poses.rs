//! The ego pose history: vehicle → world poses at strictly increasing timestamps.

use std::collections::VecDeque;

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::geometry::{Pose, interpolate};

use super::secs;

/// Ego velocity at an instant, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoMotion {
    /// Linear velocity of the vehicle origin, m/s, world frame.
    pub linear: Vector3<f64>,
    /// Angular velocity, rad/s, world frame.
    pub angular: Vector3<f64>,
}

/// Time-ordered vehicle → world poses, bounded in count and in time.
#[derive(Debug, Clone)]
pub struct PoseBuffer {
    poses: VecDeque<(i64, Pose)>,
    max_poses: usize,
    retention_us: i64,
    max_extrapolation_us: i64,
}

impl PoseBuffer {
    /// A buffer that holds at most `max_poses` poses and none older than `retention_s` before the
    /// newest, and extrapolates at most `max_extrapolation_s` past the newest.
    pub fn new(max_poses: usize, retention_s: f64, max_extrapolation_s: f64) -> Self {
        PoseBuffer {
            poses: VecDeque::new(),
            max_poses: max_poses.max(2),
            retention_us: super::us(retention_s),
            max_extrapolation_us: super::us(max_extrapolation_s),
        }
    }

    /// Number of poses held.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// True when no pose is held.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The poses held, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &(i64, Pose)> {
        self.poses.iter()
    }

    /// Oldest and newest timestamps held.
    pub fn span(&self) -> Option<(i64, i64)> {
        Some((self.poses.front()?.0, self.poses.back()?.0))
    }

    /// Checks that a pose at `t` may be appended (strictly newer than the newest held).
    pub fn check_append(&self, t: i64) -> Result<()> {
        if let Some(&(last, _)) = self.poses.back() {
            if t == last {
                return Err(Error::DuplicateTimestamp(format!("pose at {t} µs is already held")));
            }
            if t < last {
                return Err(Error::NonMonotonic(format!("pose at {t} µs is older than the newest pose at {last} µs")));
            }
        }
        Ok(())
    }

    /// Appends a pose; drops poses that fall out of the retention window or over the count limit.
    pub fn push(&mut self, t: i64, pose: Pose) -> Result<()> {
        self.check_append(t)?;
        self.poses.push_back((t, pose));
        while self.poses.len() > self.max_poses {
            self.poses.pop_front();
        }
        while self.poses.len() > 2 && self.poses.front().is_some_and(|&(t0, _)| t - t0 > self.retention_us) {
            self.poses.pop_front();
        }
        Ok(())
    }

    /// True when `pose_at(t)` would succeed.
    pub fn covers(&self, t: i64) -> bool {
        match self.span() {
            Some((a, b)) => t >= a && t <= b + self.max_extrapolation_us && (t <= b || self.poses.len() >= 2),
            None => false,
        }
    }

    /// The pose at `t`: interpolated between the bracketing poses (linear translation, slerp
    /// rotation), or extrapolated at constant velocity up to the configured limit past the newest.
    pub fn pose_at(&self, t: i64) -> Result<Pose> {
        let Some((first, last)) = self.span() else {
            return Err(Error::PoseNotCovered(format!("time {t} µs: no pose has been pushed yet")));
        };
        if !self.covers(t) {
            return Err(Error::PoseNotCovered(format!(
                "time {t} µs is outside the pose history [{first}, {last}] µs (extrapolation limit {} µs; the history keeps poses {} s before the newest one, buffer.pose_history_s, and at most {} poses, buffer.max_poses)",
                self.max_extrapolation_us,
                self.retention_us as f64 / 1e6,
                self.max_poses
            )));
        }
        // Index of the first pose with timestamp > t.
        let i = self.poses.partition_point(|&(ti, _)| ti <= t);
        let (a, b) = if i == 0 {
            (0, 1) // t == first handled below; t < first excluded by covers
        } else if i >= self.poses.len() {
            if self.poses.len() == 1 {
                return Ok(self.poses[0].1);
            }
            (self.poses.len() - 2, self.poses.len() - 1)
        } else {
            (i - 1, i)
        };
        let (ta, pa) = self.poses[a];
        if ta == t {
            return Ok(pa);
        }
        let (tb, pb) = self.poses[b];
        let s = (t - ta) as f64 / (tb - ta) as f64;
        Ok(interpolate(&pa, &pb, s))
    }

    /// Ego linear and angular velocity at `t` (world frame), by a central difference of the
    /// interpolated poses over `[t − h, t + h]`, clipped to what the history covers.
    pub fn motion_at(&self, t: i64, half_window_s: f64) -> Result<EgoMotion> {
        let Some((first, last)) = self.span() else {
            return Err(Error::PoseNotCovered(format!("time {t} µs: no pose has been pushed yet")));
        };
        let h = super::us(half_window_s).max(1);
        let hi_limit = if self.poses.len() >= 2 { last + self.max_extrapolation_us } else { last };
        let ta = (t - h).max(first);
        let tb = (t + h).min(hi_limit);
        if tb <= ta {
            return Ok(EgoMotion { linear: Vector3::zeros(), angular: Vector3::zeros() });
        }
        let pa = self.pose_at(ta)?;
        let pb = self.pose_at(tb)?;
        let dt = secs(tb - ta);
        let linear = (pb.translation.vector - pa.translation.vector) / dt;
        let dq = pa.rotation.inverse() * pb.rotation; // body-frame rotation over dt
        let body = dq.scaled_axis() / dt;
        // Express in the world frame through the mid rotation (exact for planar motion).
        let mid = interpolate(&pa, &pb, 0.5).rotation;
        let angular = mid * body;
        Ok(EgoMotion { linear, angular })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pose_xy_yaw, yaw_of};

    #[test]
    fn interpolates_at_midpoints_and_rejects_gaps() {
        let mut b = PoseBuffer::new(100, 10.0, 0.05);
        b.push(0, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
        b.push(100_000, pose_xy_yaw(1.0, 0.0, 0.2)).unwrap();
        b.push(200_000, pose_xy_yaw(1.0, 3.0, 0.4)).unwrap();
        let m = b.pose_at(50_000).unwrap();
        assert!((m.translation.x - 0.5).abs() < 1e-12 && (yaw_of(&m) - 0.1).abs() < 1e-12);
        let m = b.pose_at(175_000).unwrap();
        assert!((m.translation.y - 2.25).abs() < 1e-12 && (yaw_of(&m) - 0.35).abs() < 1e-12);
        // Exactly on a sample.
        assert!((b.pose_at(100_000).unwrap().translation.x - 1.0).abs() < 1e-15);
        // Before the history, or beyond the extrapolation limit.
        assert!(matches!(b.pose_at(-1), Err(Error::PoseNotCovered(_))));
        assert!(matches!(b.pose_at(250_001), Err(Error::PoseNotCovered(_))));
        // Extrapolation at constant velocity: 30 ms past the newest along the last segment (y at 30 m/s).
        let e = b.pose_at(230_000).unwrap();
        assert!((e.translation.y - 3.9).abs() < 1e-9, "{}", e.translation.y);
        assert!((yaw_of(&e) - 0.46).abs() < 1e-9);
    }

    #[test]
    fn monotonicity_and_duplicates() {
        let mut b = PoseBuffer::new(100, 10.0, 0.0);
        b.push(10, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
        assert!(matches!(b.push(10, pose_xy_yaw(0.0, 0.0, 0.0)), Err(Error::DuplicateTimestamp(_))));
        assert!(matches!(b.push(5, pose_xy_yaw(0.0, 0.0, 0.0)), Err(Error::NonMonotonic(_))));
        assert_eq!(b.len(), 1);
    }

    #[test]
    fn bounded_in_count_and_time() {
        let mut b = PoseBuffer::new(50, 1.0, 0.0);
        for i in 0..10_000 {
            b.push(i * 10_000, pose_xy_yaw(i as f64, 0.0, 0.0)).unwrap();
        }
        assert!(b.len() <= 50);
        let mut b = PoseBuffer::new(1000, 1.0, 0.0);
        for i in 0..10_000 {
            b.push(i * 10_000, pose_xy_yaw(i as f64, 0.0, 0.0)).unwrap();
        }
        let (a, z) = b.span().unwrap();
        assert!(z - a <= 1_000_000 && b.len() == 101, "{} poses over {} µs", b.len(), z - a);
    }

    #[test]
    fn velocity_on_a_circle() {
        // Ego on a circle of radius 50 m at 10 m/s: yaw rate 0.2 rad/s, poses at 100 Hz.
        let (r, v) = (50.0, 10.0);
        let w = v / r;
        let mut b = PoseBuffer::new(10_000, 100.0, 0.0);
        for i in 0..300 {
            let t = i as f64 * 0.01;
            let th = w * t;
            b.push(i * 10_000, pose_xy_yaw(r * th.sin(), r * (1.0 - th.cos()), th)).unwrap();
        }
        let t = 1.234;
        let m = b.motion_at(super::super::us(t), 0.05).unwrap();
        let th = w * t;
        let want = Vector3::new(v * th.cos(), v * th.sin(), 0.0);
        assert!((m.linear - want).norm() < 0.01, "{:?} vs {want:?}", m.linear);
        assert!((m.angular - Vector3::new(0.0, 0.0, w)).norm() < 1e-6, "{:?}", m.angular);
    }
}
