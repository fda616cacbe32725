//! Rigid transforms as nuScenes stores them: a unit quaternion (w, x, y, z) and a translation.

use super::error::{NuscError, Result};

/// Accepted deviation of a stored quaternion's norm from 1 (the stored value is then normalised).
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// A rigid transform a → b: `p_b = r · p_a + t` (`r` row-major).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigid {
    /// Rotation, row-major.
    pub r: [[f64; 3]; 3],
    /// Translation.
    pub t: [f64; 3],
}

impl Rigid {
    /// The identity.
    pub const IDENTITY: Rigid = Rigid { r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], t: [0.0; 3] };

    /// From a unit quaternion (w, x, y, z) and a translation; no norm check (see [`checked_quaternion`]).
    pub fn from_quaternion(q: [f64; 4], t: [f64; 3]) -> Rigid {
        Rigid { r: quaternion_to_matrix(q), t }
    }

    /// A rotation about z by `yaw` and a translation.
    pub fn from_yaw(yaw: f64, t: [f64; 3]) -> Rigid {
        let (c, s) = (yaw.cos(), yaw.sin());
        Rigid { r: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], t }
    }

    /// From a column-major 4×4 matrix (the runtime's layout); no rigidity check.
    pub fn from_col_major(m: &[f64; 16]) -> Rigid {
        Rigid { r: [[m[0], m[4], m[8]], [m[1], m[5], m[9]], [m[2], m[6], m[10]]], t: [m[12], m[13], m[14]] }
    }

    /// The column-major 4×4 matrix (the runtime's layout).
    pub fn to_col_major(&self) -> [f64; 16] {
        let r = &self.r;
        [r[0][0], r[1][0], r[2][0], 0.0, r[0][1], r[1][1], r[2][1], 0.0, r[0][2], r[1][2], r[2][2], 0.0, self.t[0], self.t[1], self.t[2], 1.0]
    }

    /// Applies the transform to a point.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [0, 1, 2].map(|i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + self.t[i])
    }

    /// Rotates a vector (no translation).
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    }

    /// The inverse b → a.
    pub fn inverse(&self) -> Rigid {
        let r = &self.r;
        let rt = [[r[0][0], r[1][0], r[2][0]], [r[0][1], r[1][1], r[2][1]], [r[0][2], r[1][2], r[2][2]]];
        let t = [0, 1, 2].map(|i| -(rt[i][0] * self.t[0] + rt[i][1] * self.t[1] + rt[i][2] * self.t[2]));
        Rigid { r: rt, t }
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn compose(&self, other: &Rigid) -> Rigid {
        let (a, b) = (&self.r, &other.r);
        let mut r = [[0.0; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
        }
        Rigid { r, t: self.apply(other.t) }
    }

    /// Heading: the angle of the rotated x axis in the x-y plane (the devkit's
    /// `Quaternion.yaw_pitch_roll[0]` for a z-y-x Euler decomposition).
    pub fn yaw(&self) -> f64 {
        self.r[1][0].atan2(self.r[0][0])
    }
}

/// The rotation matrix (row-major) of a unit quaternion (w, x, y, z).
pub fn quaternion_to_matrix(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

/// The quaternion (w, x, y, z) of a rotation about z by `yaw`.
pub fn yaw_quaternion(yaw: f64) -> [f64; 4] {
    [(yaw / 2.0).cos(), 0.0, 0.0, (yaw / 2.0).sin()]
}

/// The unit quaternion (w, x, y, z, with w ≥ 0) of a rotation matrix (row-major; Shepperd's
/// method: the largest of the four diagonal combinations is used as the pivot).
pub fn matrix_to_quaternion(r: &[[f64; 3]; 3]) -> [f64; 4] {
    let tr = r[0][0] + r[1][1] + r[2][2];
    let q = if tr > r[0][0].max(r[1][1]).max(r[2][2]) {
        let s = (1.0 + tr).sqrt() * 2.0;
        [0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s]
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let s = (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt() * 2.0;
        [(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s]
    } else if r[1][1] >= r[2][2] {
        let s = (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt() * 2.0;
        [(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s]
    } else {
        let s = (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt() * 2.0;
        [(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let sign = if q[0] < 0.0 { -1.0 } else { 1.0 };
    q.map(|v| sign * v / n)
}

/// Checks a stored quaternion: finite, norm within [`QUATERNION_NORM_TOLERANCE`] of 1; returns it
/// normalised. The error names the table, record and field.
pub fn checked_quaternion(q: &[f64], table: &'static str, token: &str, field: &'static str) -> Result<[f64; 4]> {
    let q: [f64; 4] = q.try_into().map_err(|_| NuscError::BadValue { table, token: token.into(), field, reason: format!("a quaternion needs 4 numbers (w x y z), got {}", q.len()) })?;
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !norm.is_finite() || (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(NuscError::NonUnitQuaternion { table, token: token.into(), field, q, norm });
    }
    Ok(q.map(|v| v / norm))
}

/// Checks a stored 3-vector: three finite numbers.
pub fn checked_vec3(v: &[f64], table: &'static str, token: &str, field: &'static str) -> Result<[f64; 3]> {
    let v: [f64; 3] = v.try_into().map_err(|_| NuscError::BadValue { table, token: token.into(), field, reason: format!("needs 3 numbers, got {}", v.len()) })?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err(NuscError::BadValue { table, token: token.into(), field, reason: format!("non-finite {v:?}") });
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> bool {
        (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() < 1e-12))
    }

    #[test]
    fn quaternion_hand_computed_cases() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // identity
        assert!(close(quaternion_to_matrix([1.0, 0.0, 0.0, 0.0]), [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]));
        // 90° about z: x → y, y → −x
        assert!(close(quaternion_to_matrix([h, 0.0, 0.0, h]), [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]));
        // 180° about x: y → −y, z → −z
        assert!(close(quaternion_to_matrix([0.0, 1.0, 0.0, 0.0]), [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]));
        // 90° about y: z → x, x → −z
        assert!(close(quaternion_to_matrix([h, 0.0, h, 0.0]), [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]));
        // 120° about (1,1,1)/√3 = (0.5, 0.5, 0.5, 0.5): cyclic x → y → z → x
        assert!(close(quaternion_to_matrix([0.5, 0.5, 0.5, 0.5]), [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]));
        // q and −q are the same rotation
        assert!(close(quaternion_to_matrix([-h, 0.0, 0.0, -h]), quaternion_to_matrix([h, 0.0, 0.0, h])));
        // yaw quaternion and yaw read-back
        let r = Rigid::from_quaternion(yaw_quaternion(0.7), [1.0, 2.0, 3.0]);
        assert!((r.yaw() - 0.7).abs() < 1e-12);
        assert!(close(r.r, Rigid::from_yaw(0.7, [0.0; 3]).r));
    }

    #[test]
    fn matrix_to_quaternion_hand_computed_cases() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let near = |a: [f64; 4], b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(near(matrix_to_quaternion(&[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), [h, 0.0, 0.0, h]));
        // 180° about x (trace −1: the x pivot) → (0, 1, 0, 0)
        assert!(near(matrix_to_quaternion(&[[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]), [0.0, 1.0, 0.0, 0.0]));
        // 180° about z → (0, 0, 0, 1)
        assert!(near(matrix_to_quaternion(&[[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]), [0.0, 0.0, 0.0, 1.0]));
        assert!(near(matrix_to_quaternion(&[[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), [0.5, 0.5, 0.5, 0.5]));
        // −150° yaw: (cos −75°, 0, 0, sin −75°)
        let q = matrix_to_quaternion(&Rigid::from_yaw((-150f64).to_radians(), [0.0; 3]).r);
        assert!(near(q, [(75f64).to_radians().cos(), 0.0, 0.0, -(75f64).to_radians().sin()]));
    }

    #[test]
    fn rigid_apply_inverse_compose() {
        // sensor 90° to the left, 2 m ahead: sensor x axis = ego y axis
        let s2e = Rigid::from_yaw(std::f64::consts::FRAC_PI_2, [2.0, 0.0, 1.0]);
        let p = s2e.apply([1.0, 0.0, 0.0]);
        assert!((p[0] - 2.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12 && (p[2] - 1.0).abs() < 1e-12);
        let back = s2e.inverse().apply(p);
        assert!((back[0] - 1.0).abs() < 1e-12 && back[1].abs() < 1e-12 && back[2].abs() < 1e-12);
        // ego at (10, 0) facing −x: ego point (1, 0) is world (9, 0), then sensor point (1,0,0) → (8, −1)
        let e2g = Rigid::from_yaw(std::f64::consts::PI, [10.0, 0.0, 0.0]);
        let w = e2g.compose(&s2e).apply([1.0, 0.0, 0.0]);
        assert!((w[0] - 8.0).abs() < 1e-12 && (w[1] + 1.0).abs() < 1e-12 && (w[2] - 1.0).abs() < 1e-12);
        let m = Rigid::from_col_major(&e2g.to_col_major());
        assert_eq!(m, e2g);
    }

    #[test]
    fn non_unit_quaternion_is_an_error() {
        let e = checked_quaternion(&[1.0, 0.1, 0.0, 0.0], "ego_pose", "tok", "rotation").unwrap_err();
        match e {
            NuscError::NonUnitQuaternion { token, norm, .. } => {
                assert_eq!(token, "tok");
                assert!((norm - 1.01f64.sqrt()).abs() < 1e-12);
            }
            other => panic!("{other}"),
        }
        assert!(matches!(checked_quaternion(&[1.0, 0.0, 0.0], "ego_pose", "t", "rotation"), Err(NuscError::BadValue { .. })));
        let q = checked_quaternion(&[1.0002, 0.0, 0.0, 0.0], "ego_pose", "t", "rotation").unwrap();
        assert!((q[0] - 1.0).abs() < 1e-15);
    }
}
