//! Motion compensation: every past sweep into the vehicle frame at the reference time, and radar
//! radial velocity compensated for the sensor's own motion (paper §3.2).
//!
//! Lidar: the stage hands the features stage one rigid transform per sweep
//! (`T_ref⁻¹ · T_capture`, capture pose re-interpolated from the pose history); the voxeliser
//! applies it per point. Radar: per detection, position into the reference frame, and the
//! compensated radial velocity `v_r + v_sensor · u` (the target's own velocity along the ray `u`),
//! expressed as the 2D vector `v · u_xy` in the reference frame.

use nalgebra::Vector3;

use crate::buffer::{PoseBuffer, StoredLidar, StoredRadar};
use crate::error::Result;
use crate::geometry::Pose;

/// Radar points of one sweep in the reference frame, structure of arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RadarSweepPoints {
    /// x, m.
    pub x: Vec<f32>,
    /// y, m.
    pub y: Vec<f32>,
    /// Radar cross-section as reported.
    pub rcs: Vec<f32>,
    /// Compensated radial velocity as a 2D vector along the ray, x component, m/s.
    pub vx: Vec<f32>,
    /// y component, m/s.
    pub vy: Vec<f32>,
    /// Age of the detection relative to the reference time, s (≥ 0).
    pub age_s: Vec<f32>,
}

impl RadarSweepPoints {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// The capture pose of a sweep: re-interpolated from the history when it covers the capture time
/// (later poses may have arrived since the push), else the pose computed at push time.
pub fn capture_pose(poses: &PoseBuffer, t: i64, at_push: &Pose) -> Pose {
    poses.pose_at(t).unwrap_or(*at_push)
}

/// `T_ref⁻¹ · T_capture`: maps vehicle-frame points at capture time into the reference frame.
pub fn lidar_to_reference(poses: &PoseBuffer, sweep: &StoredLidar, reference: &Pose) -> Pose {
    reference.inverse() * capture_pose(poses, sweep.timestamp_us, &sweep.pose_at_push)
}

/// Compensates and transforms radar frames into the reference frame, appending to `out`. A
/// detection whose position or compensated velocity in the reference frame is not finite as an
/// f32 (finite input, but a pose history implying a speed or a distance past f32's range) is left
/// out: no cell could take it and no feature could hold it.
pub fn radar_to_reference(
    poses: &PoseBuffer,
    frames: &[std::sync::Arc<StoredRadar>],
    reference: &Pose,
    t_ref: i64,
    velocity_window_s: f64,
    out: &mut RadarSweepPoints,
) -> Result<()> {
    let ref_inv = reference.inverse();
    let n: usize = frames.iter().map(|f| f.points.len()).sum();
    for v in [&mut out.x, &mut out.y, &mut out.rcs, &mut out.vx, &mut out.vy, &mut out.age_s] {
        v.reserve(n);
    }
    for f in frames {
        let cap = capture_pose(poses, f.timestamp_us, &f.pose_at_push);
        let to_ref = ref_inv * cap;
        // Sensor velocity in the world frame: v + ω × (R · r_mount); its component along a ray
        // `u` given in the vehicle frame is `(Rᵀ · v_sensor) · u`, so the velocity goes into the
        // vehicle frame once per frame, not each ray into the world.
        let v_vehicle = if f.compensated {
            Vector3::zeros()
        } else {
            let m = poses.motion_at(f.timestamp_us, velocity_window_s)?;
            cap.rotation.inverse_transform_vector(&(m.linear + m.angular.cross(&(cap.rotation * f.mount))))
        };
        // The frame's rotation into the reference frame as a matrix, once per frame (a
        // quaternion per point costs some three times the multiplications).
        let (r, t) = (to_ref.rotation.to_rotation_matrix().into_inner(), to_ref.translation.vector);
        let age = ((t_ref - f.timestamp_us) as f64 * 1e-6) as f32;
        let pts = &f.points;
        for i in 0..pts.len() {
            let p = r * Vector3::new(pts.x[i] as f64, pts.y[i] as f64, pts.z[i] as f64) + t;
            let u = f.rays[i];
            let u_vehicle = Vector3::new(u[0] as f64, u[1] as f64, u[2] as f64);
            let v = f.radial_velocity[i] as f64 + v_vehicle.dot(&u_vehicle);
            // Only the ray's x and y in the reference frame are used.
            let row = |k: usize| r[(k, 0)] * u_vehicle.x + r[(k, 1)] * u_vehicle.y + r[(k, 2)] * u_vehicle.z;
            let (ux, uy) = (row(0), row(1));
            let (x, y, vx, vy) = (p.x as f32, p.y as f32, (v * ux) as f32, (v * uy) as f32);
            // Past f32's range (see the doc above).
            if !(x.is_finite() && y.is_finite() && vx.is_finite() && vy.is_finite()) {
                continue;
            }
            out.x.push(x);
            out.y.push(y);
            out.rcs.push(pts.value[i]);
            out.vx.push(vx);
            out.vy.push(vy);
            out.age_s.push(age);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::buffer::us;
    use crate::geometry::pose_xy_yaw;
    use crate::sensors::{Points, RadarFrame};
    use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
    use std::sync::Arc;

    /// Ego at 10 m/s yawing at 0.3 rad/s (a circle of radius 33.3 m), poses at 100 Hz.
    fn circling_ego() -> (PoseBuffer, f64, f64) {
        let (v, w) = (10.0, 0.3);
        let r = v / w;
        let mut b = PoseBuffer::new(10_000, 100.0, 0.0);
        for i in 0..400 {
            let t = i as f64 * 0.01;
            let th = w * t;
            b.push(us(t), pose_xy_yaw(r * th.sin(), r * (1.0 - th.cos()), th)).unwrap();
        }
        (b, v, w)
    }

    /// A front-left radar mounted at (3.5, 0.8, 0.5), yawed 45°.
    fn mount() -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(3.5, 0.8, 0.5), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.785_398))
    }

    /// Builds the raw radial velocity a real radar reports for a target at world point `p_w`
    /// moving with world velocity `v_t`, computed by hand from the circle's analytic motion.
    fn raw_measurement(t: f64, p_w: Vector3<f64>, v_t: Vector3<f64>, v: f64, w: f64) -> (Vector3<f64>, f32) {
        let r = v / w;
        let th = w * t;
        let ego = pose_xy_yaw(r * th.sin(), r * (1.0 - th.cos()), th);
        let m = mount();
        let sensor_world = ego * m;
        let p_s = sensor_world.inverse() * Point3::from(p_w);
        let u_w = (p_w - sensor_world.translation.vector).normalize();
        // Sensor velocity: ego velocity plus ω × lever arm (lever arm = R_ego · mount position).
        let v_ego = Vector3::new(v * th.cos(), v * th.sin(), 0.0);
        let lever = ego.rotation * m.translation.vector;
        let v_sensor = v_ego + Vector3::new(0.0, 0.0, w).cross(&lever);
        let raw = (v_t - v_sensor).dot(&u_w);
        (p_s.coords, raw as f32)
    }

    fn frame(t: f64, p_s: Vector3<f64>, raw: f32) -> Arc<StoredRadar> {
        let m = mount();
        let mut e = [0.0; 16];
        e.copy_from_slice(m.to_homogeneous().as_slice());
        let f = RadarFrame {
            timestamp_us: us(t),
            sensor_id: 1,
            extrinsic: m,
            points: Points { x: vec![p_s.x as f32], y: vec![p_s.y as f32], z: vec![p_s.z as f32], value: vec![5.0] },
            radial_velocity: vec![raw],
            compensated: false,
        };
        Arc::new(StoredRadar::from_frame(f, pose_xy_yaw(0.0, 0.0, 0.0)))
    }

    #[test]
    fn already_compensated_input_is_not_compensated_again() {
        let (poses, _, _) = circling_ego();
        let reference = poses.pose_at(us(2.0)).unwrap();
        let mut f = (*frame(2.0, Vector3::new(20.0, 0.0, 0.0), 3.0)).clone();
        f.compensated = true;
        let mut out = RadarSweepPoints::default();
        radar_to_reference(&poses, &[Arc::new(f)], &reference, us(2.0), 0.05, &mut out).unwrap();
        // Straight ahead of a sensor yawed 45°: the vector is 3 m/s along the sensor's x axis,
        // i.e. at 45° in the vehicle frame.
        let h = std::f32::consts::FRAC_1_SQRT_2 * 3.0;
        assert!((out.vx[0] - h).abs() < 1e-4 && (out.vy[0] - h).abs() < 1e-4, "{} {}", out.vx[0], out.vy[0]);
    }

    #[test]
    fn static_wall_compensates_to_zero_and_mover_to_its_speed() {
        let (poses, v, w) = circling_ego();
        let t_det = 2.0;
        let t_ref = 2.2;
        let reference = poses.pose_at(us(t_ref)).unwrap();
        // A static wall: several points ahead-left of the ego in the world.
        let ego = poses.pose_at(us(t_det)).unwrap();
        let mut frames = Vec::new();
        for k in 0..5 {
            let p_w = (ego * Point3::new(20.0, 8.0 + k as f64 * 3.0, 0.5)).coords;
            let (p_s, raw) = raw_measurement(t_det, p_w, Vector3::zeros(), v, w);
            assert!(raw.abs() > 3.0, "the raw reading of a static wall must be large on a moving ego ({raw})");
            frames.push(frame(t_det, p_s, raw));
        }
        let mut out = RadarSweepPoints::default();
        radar_to_reference(&poses, &frames, &reference, us(t_ref), 0.05, &mut out).unwrap();
        for i in 0..out.len() {
            let s = (out.vx[i].powi(2) + out.vy[i].powi(2)).sqrt();
            assert!(s < 0.05, "static point {i} compensated to {s} m/s");
        }
        // A target moving radially away from the sensor at 5 m/s.
        let sensor_world = ego * mount();
        let p_w = (sensor_world * Point3::new(30.0, 5.0, 0.0)).coords;
        let u = (p_w - sensor_world.translation.vector).normalize();
        let (p_s, raw) = raw_measurement(t_det, p_w, u * 5.0, v, w);
        let mut out = RadarSweepPoints::default();
        radar_to_reference(&poses, &[frame(t_det, p_s, raw)], &reference, us(t_ref), 0.05, &mut out).unwrap();
        let s = (out.vx[0].powi(2) + out.vy[0].powi(2)).sqrt();
        assert!((s - 5.0).abs() < 0.05, "radial mover compensated to {s} m/s");
        // The vector points along the ray as seen in the reference frame.
        let u_ref = reference.rotation.inverse() * u;
        let dir = Vector3::new(out.vx[0] as f64, out.vy[0] as f64, 0.0) / s as f64;
        assert!((dir - Vector3::new(u_ref.x, u_ref.y, 0.0).normalize()).norm() < 1e-3);
        // And the position lands where the world point is, seen from the reference pose.
        let p_ref = reference.inverse() * Point3::from(p_w);
        assert!(((out.x[0] as f64 - p_ref.x).powi(2) + (out.y[0] as f64 - p_ref.y).powi(2)).sqrt() < 1e-3);
        assert!((out.age_s[0] - 0.2).abs() < 1e-6);
    }

    /// Poses 10 ms apart whose positions differ by 1e38 m (finite, accepted by the buffer) give a
    /// sensor speed of ~1e39 m/s, past f32's range: the frame compensated with it loses its
    /// points (their velocity would be ±∞ as f32); a frame compensated where the ego is still
    /// keeps its own.
    #[test]
    fn a_velocity_past_f32s_range_drops_the_point() {
        let mut poses = PoseBuffer::new(10_000, 100.0, 0.0);
        for i in 0..20 {
            poses.push(us(i as f64 * 0.01), pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
        }
        poses.push(us(0.2), pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
        poses.push(us(0.21), pose_xy_yaw(1e38, 0.0, 0.0)).unwrap();
        let at = |t: f64| frame(t, Vector3::new(10.0, 0.0, 0.0), -2.0);
        let reference = poses.pose_at(us(0.1)).unwrap();
        let mut out = RadarSweepPoints::default();
        radar_to_reference(&poses, &[at(0.1), at(0.205)], &reference, us(0.21), 0.05, &mut out).unwrap();
        assert_eq!(out.len(), 1, "the point compensated at 1e39 m/s is left out, the other kept: {out:?}");
        assert!([out.x[0], out.y[0], out.vx[0], out.vy[0]].iter().all(|v| v.is_finite()));
        // Still ego: the vector is the raw -2 m/s along the ray (the sensor's boresight, yawed 45°).
        assert!((out.vx[0].hypot(out.vy[0]) - 2.0).abs() < 1e-4, "{out:?}");
    }
}
