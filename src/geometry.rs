//! Rigid transforms and their interpolation. Poses are `Isometry3<f64>`; they cross the C ABI as
//! column-major `double[16]` (Eigen's `Isometry3d::matrix().data()` layout).

use nalgebra::{Isometry3, Matrix3, Matrix4, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};

/// A rigid transform `a → b` (maps points expressed in frame a into frame b).
pub type Pose = Isometry3<f64>;

/// Tolerance on `RᵀR = I` and on the bottom row when accepting a 4×4 matrix as a rigid pose.
pub const RIGID_TOLERANCE: f64 = 1e-4;

/// Builds a pose from a column-major 4×4 matrix, rejecting non-finite or non-rigid input.
/// `what` names the value in the error message.
pub fn pose_from_col_major(m: &[f64; 16], what: &str) -> Result<Pose> {
    if let Some(i) = m.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFinite(format!("{what}: element {i} (column-major) is {}", m[i])));
    }
    let mat = Matrix4::from_column_slice(m);
    let bottom = [mat[(3, 0)], mat[(3, 1)], mat[(3, 2)], mat[(3, 3)]];
    let want = [0.0, 0.0, 0.0, 1.0];
    for k in 0..4 {
        if (bottom[k] - want[k]).abs() > RIGID_TOLERANCE {
            return Err(Error::InvalidPose(format!(
                "{what}: bottom row must be [0 0 0 1], got {bottom:?} (is the matrix row-major? poses are column-major)"
            )));
        }
    }
    let r: Matrix3<f64> = mat.fixed_view::<3, 3>(0, 0).into_owned();
    let err = (r.transpose() * r - Matrix3::identity()).abs().max();
    if err > RIGID_TOLERANCE {
        return Err(Error::InvalidPose(format!(
            "{what}: rotation block is not orthonormal (max |RᵀR − I| = {err:.3e})"
        )));
    }
    if r.determinant() < 0.0 {
        return Err(Error::InvalidPose(format!("{what}: rotation block has determinant < 0 (a reflection)")));
    }
    let rot = Rotation3::from_matrix_unchecked(r);
    let q = UnitQuaternion::from_rotation_matrix(&rot);
    Ok(Isometry3::from_parts(Translation3::new(mat[(0, 3)], mat[(1, 3)], mat[(2, 3)]), q))
}

/// The column-major `double[16]` of a pose.
pub fn pose_to_col_major(p: &Pose) -> [f64; 16] {
    let m = p.to_homogeneous();
    let mut out = [0.0; 16];
    out.copy_from_slice(m.as_slice());
    out
}

/// A planar pose (x, y, yaw) lifted to 3D; handy in tests and the simulator.
pub fn pose_xy_yaw(x: f64, y: f64, yaw: f64) -> Pose {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

/// Interpolates between `a` (at s = 0) and `b` (at s = 1): linear in translation, slerp in
/// rotation. Values of `s` outside [0, 1] extrapolate at constant velocity.
pub fn interpolate(a: &Pose, b: &Pose, s: f64) -> Pose {
    let t = a.translation.vector + (b.translation.vector - a.translation.vector) * s;
    let dq = a.rotation.inverse() * b.rotation;
    // Shortest arc: the quaternion double cover may hand us the long way round.
    let (axis_angle, angle) = match dq.axis_angle() {
        Some((axis, angle)) => (Some(axis), angle),
        None => (None, 0.0),
    };
    let rot = match axis_angle {
        Some(axis) => a.rotation * UnitQuaternion::from_axis_angle(&axis, angle * s),
        None => a.rotation,
    };
    Isometry3::from_parts(Translation3::from(t), rot)
}

/// Yaw (rotation about z, counter-clockwise from x) of a pose.
pub fn yaw_of(p: &Pose) -> f64 {
    let v = p.rotation * Vector3::x();
    v.y.atan2(v.x)
}

/// Applies a pose to a point given as an `[f64; 3]`.
#[inline]
pub fn apply(p: &Pose, v: [f64; 3]) -> [f64; 3] {
    let q = p * Point3::new(v[0], v[1], v[2]);
    [q.x, q.y, q.z]
}

/// Row-major 3×4 `[R | t]` in f32 for fast per-point transforms.
pub fn affine_f32(p: &Pose) -> [[f32; 4]; 3] {
    let m = p.to_homogeneous();
    let mut out = [[0f32; 4]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = m[(r, c)] as f32;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn col_major_round_trip_matches_eigen_layout() {
        // A pose with translation (1, 2, 3): Eigen's data() puts it at indices 12, 13, 14.
        let mut m = [0.0; 16];
        m[0] = 1.0;
        m[5] = 1.0;
        m[10] = 1.0;
        m[15] = 1.0;
        m[12] = 1.0;
        m[13] = 2.0;
        m[14] = 3.0;
        let p = pose_from_col_major(&m, "pose").unwrap();
        assert_eq!(p.translation.vector, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(pose_to_col_major(&p), m);
    }

    #[test]
    fn rejects_row_major_and_reflections_and_nan() {
        let mut m = [0.0; 16];
        m[0] = 1.0;
        m[5] = 1.0;
        m[10] = 1.0;
        m[15] = 1.0;
        let mut row_major = m;
        row_major[3] = 5.0; // translation written into the bottom row
        assert!(matches!(pose_from_col_major(&row_major, "p"), Err(Error::InvalidPose(_))));
        let mut refl = m;
        refl[0] = -1.0;
        assert!(matches!(pose_from_col_major(&refl, "p"), Err(Error::InvalidPose(_))));
        let mut scaled = m;
        scaled[0] = 2.0;
        assert!(matches!(pose_from_col_major(&scaled, "p"), Err(Error::InvalidPose(_))));
        let mut nan = m;
        nan[7] = f64::NAN;
        assert!(matches!(pose_from_col_major(&nan, "p"), Err(Error::NonFinite(_))));
    }

    #[test]
    fn interpolation_midpoint_by_hand() {
        // From (0,0) yaw 0 to (2,4) yaw 90°: the midpoint is (1,2) with yaw 45°.
        let a = pose_xy_yaw(0.0, 0.0, 0.0);
        let b = pose_xy_yaw(2.0, 4.0, PI / 2.0);
        let m = interpolate(&a, &b, 0.5);
        assert!((m.translation.x - 1.0).abs() < 1e-12);
        assert!((m.translation.y - 2.0).abs() < 1e-12);
        assert!((yaw_of(&m) - PI / 4.0).abs() < 1e-12);
        // A quarter of the way: yaw 22.5°.
        let q = interpolate(&a, &b, 0.25);
        assert!((yaw_of(&q) - PI / 8.0).abs() < 1e-12);
        assert!((q.translation.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn interpolation_takes_the_short_way_across_pi() {
        // yaw 170° → −170° is a 20° turn, not 340°; the midpoint is 180°.
        let a = pose_xy_yaw(0.0, 0.0, 170f64.to_radians());
        let b = pose_xy_yaw(0.0, 0.0, (-170f64).to_radians());
        let m = interpolate(&a, &b, 0.5);
        assert!((yaw_of(&m).abs() - PI).abs() < 1e-9, "yaw {}", yaw_of(&m));
    }
}
