//! The map expansion (`maps/expansion/<location>.json`, version ≥ 1.3): the lane and
//! lane-connector centrelines as the expansion stores them — `arcline_path_3`, each lane a list of
//! Dubins-shaped arcline paths — discretised exactly as the devkit's
//! `arcline_path_utils.discretize_lane` does. The exporter writes one from the simulator's lanes
//! (straight `LSL` pieces with zero-length arcs, polygons of the lane strips, connectivity).
//!
//! Only the lane layer is read: the basemap PNG already carries the drivable area, and the road
//! boundaries are drawn where the drivable area ends (`map::BaseMap::to_map_data`).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{NuscError, Result};

/// One arcline path of the expansion: a start pose, a Dubins shape of three pieces (`L`eft arc,
/// `S`traight, `R`ight arc) with their lengths, and the arcs' radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArclinePath {
    /// x, y (global, m), yaw (rad).
    pub start_pose: [f64; 3],
    /// The pose at the end (not used for discretisation, as in the devkit).
    pub end_pose: [f64; 3],
    /// One of LSL, LSR, RSL, RSR, LRL, RLR.
    pub shape: String,
    /// Radius of the arcs, m.
    pub radius: f64,
    /// Lengths of the three pieces, m.
    pub segment_length: [f64; 3],
}

#[derive(Deserialize)]
struct Token {
    token: String,
}

#[derive(Deserialize)]
struct Json {
    version: Option<String>,
    #[serde(default)]
    lane: Vec<Token>,
    #[serde(default)]
    lane_connector: Vec<Token>,
    #[serde(default)]
    arcline_path_3: BTreeMap<String, Vec<ArclinePath>>,
}

/// The lanes of a map expansion.
#[derive(Debug, Clone, PartialEq)]
pub struct Expansion {
    /// The file's version (≥ 1.3).
    pub version: String,
    /// Lane and lane-connector tokens → their arcline paths.
    pub lanes: BTreeMap<String, Vec<ArclinePath>>,
}

/// Spacing of the discretised centrelines, m (the devkit's examples use 1 m; the runtime's map
/// is 0.5 m/px).
pub const RESOLUTION_M: f64 = 0.25;

const SHAPES: [&str; 6] = ["LSL", "LSR", "RSL", "RSR", "LRL", "RLR"];

impl Expansion {
    /// Reads and validates an expansion file: version ≥ 1.3 (what the devkit accepts), every
    /// arcline path with a known shape, a positive finite radius, finite poses and non-negative
    /// finite lengths; arcline paths only for listed lanes or lane connectors.
    pub fn read(path: &Path) -> Result<Expansion> {
        let bad = |reason: String| NuscError::BadMap { path: path.to_path_buf(), reason };
        let text = std::fs::read_to_string(path).map_err(|e| NuscError::Io { path: path.to_path_buf(), source: e })?;
        let j: Json = serde_json::from_str(&text).map_err(|e| bad(format!("map expansion JSON: {e}")))?;
        let version = j.version.unwrap_or_else(|| "1.0".into());
        if version.as_str() < "1.3" {
            return Err(bad(format!("map expansion version {version}; the devkit needs 1.3 or later")));
        }
        let known: std::collections::HashSet<&str> = j.lane.iter().chain(&j.lane_connector).map(|t| t.token.as_str()).collect();
        for (tok, paths) in &j.arcline_path_3 {
            if !known.contains(tok.as_str()) {
                return Err(bad(format!("arcline_path_3 of {tok}, which is neither a lane nor a lane connector")));
            }
            for (i, a) in paths.iter().enumerate() {
                let ok = SHAPES.contains(&a.shape.as_str())
                    && a.radius.is_finite()
                    && a.radius > 0.0
                    && a.start_pose.iter().chain(&a.end_pose).all(|v| v.is_finite())
                    && a.segment_length.iter().all(|v| v.is_finite() && *v >= 0.0);
                if !ok {
                    return Err(bad(format!("lane {tok}, arcline path {i}: shape {:?}, radius {}, lengths {:?}", a.shape, a.radius, a.segment_length)));
                }
            }
        }
        Ok(Expansion { version, lanes: j.arcline_path_3 })
    }

    /// Every lane's centreline as (x, y) points about `resolution_m` apart.
    pub fn centrelines(&self, resolution_m: f64) -> Vec<Vec<[f64; 2]>> {
        self.lanes.values().map(|l| discretize_lane(l, resolution_m).into_iter().map(|p| [p[0], p[1]]).collect()).collect()
    }
}

/// The devkit's `principal_value`: the angle in [−π, π).
fn principal_value(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI
}

/// `compute_segment_sign`: +1 left, −1 right, 0 straight per piece.
fn segment_sign(shape: &str) -> [f64; 3] {
    let first = if matches!(shape, "LRL" | "LSL" | "LSR") { 1.0 } else { -1.0 };
    let mid = match shape {
        "RLR" => 1.0,
        "LRL" => -1.0,
        _ => 0.0,
    };
    let last = if matches!(shape, "LRL" | "LSL" | "RSL") { 1.0 } else { -1.0 };
    [first, mid, last]
}

/// `get_transformation_at_step`: the motion after `step` metres of the Lie-algebra element `p`.
fn transformation_at_step(p: [f64; 3], step: f64) -> [f64; 3] {
    let theta = p[2] * step;
    let (c, s) = (theta.cos(), theta.sin());
    if p[2].abs() < 1e-6 {
        [p[0] * step, p[1] * step, theta]
    } else {
        [(p[1] * (c - 1.0) + p[0] * s) / p[2], (p[0] * (1.0 - c) + p[1] * s) / p[2], theta]
    }
}

/// `apply_affine_transformation`.
fn apply(pose: [f64; 3], t: [f64; 3]) -> [f64; 3] {
    let (c, s) = (pose[2].cos(), pose[2].sin());
    [c * t[0] - s * t[1] + pose[0], s * t[0] + c * t[1] + pose[1], principal_value(pose[2] + t[2])]
}

fn lie_algebra(shape: &str, radius: f64) -> [[f64; 3]; 3] {
    let s = segment_sign(shape);
    [[1.0, 0.0, s[0] / radius], [1.0, 0.0, s[1] / radius], [1.0, 0.0, s[2] / radius]]
}

/// `pose_at_length`: the pose `pos` metres along the path (clamped to its length).
pub fn pose_at_length(a: &ArclinePath, pos: f64) -> [f64; 3] {
    let total: f64 = a.segment_length.iter().sum();
    let mut pos = pos.clamp(0.0, total);
    let mut result = a.start_pose;
    let pieces = lie_algebra(&a.shape, a.radius);
    for (i, piece) in pieces.iter().enumerate() {
        let len = a.segment_length[i];
        if pos <= len {
            return apply(result, transformation_at_step(*piece, pos));
        }
        result = apply(result, transformation_at_step(*piece, len));
        pos -= len;
    }
    result
}

/// `discretize`: `max(ceil(length / resolution) + 1.5, 2)` (truncated) poses, evenly spaced.
pub fn discretize(a: &ArclinePath, resolution_m: f64) -> Vec<[f64; 3]> {
    let total: f64 = a.segment_length.iter().sum();
    let n = ((total / resolution_m).ceil() + 1.5).max(2.0) as usize;
    let res = total / (n - 1) as f64;
    let cumulative = [a.segment_length[0], a.segment_length[0] + a.segment_length[1], total + res];
    let pieces = lie_algebra(&a.shape, a.radius);
    let mut temp = a.start_pose;
    let (mut gi, mut gs) = (0usize, 0.0f64);
    let mut out = Vec::with_capacity(n);
    for step in 0..n {
        let along = step as f64 * res;
        if along > cumulative[gi] {
            temp = pose_at_length(a, along);
            gs = along;
            gi += 1;
        }
        out.push(apply(temp, transformation_at_step(pieces[gi.min(2)], along - gs)));
    }
    out
}

/// `discretize_lane`: the poses of every path of the lane, concatenated.
pub fn discretize_lane(lane: &[ArclinePath], resolution_m: f64) -> Vec<[f64; 3]> {
    lane.iter().flat_map(|a| discretize(a, resolution_m)).collect()
}

/// A straight piece from `a` to `b` as an arcline path (`LSL` with zero-length arcs).
pub fn straight(a: [f64; 2], b: [f64; 2]) -> ArclinePath {
    let yaw = (b[1] - a[1]).atan2(b[0] - a[0]);
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    ArclinePath { start_pose: [a[0], a[1], yaw], end_pose: [b[0], b[1], yaw], shape: "LSL".into(), radius: 999.0, segment_length: [0.0, len, 0.0] }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9 && principal_value(a[2] - b[2]).abs() < 1e-9
    }

    #[test]
    fn a_straight_piece_is_sampled_evenly_along_its_heading() {
        let a = straight([1.0, 2.0], [4.0, 6.0]); // length 5, heading atan2(4, 3)
        let p = discretize(&a, 1.0);
        // n = int(max(ceil(5 / 1) + 1.5, 2)) = 6 poses, 1 m apart.
        assert_eq!(p.len(), 6);
        for (k, q) in p.iter().enumerate() {
            let s = k as f64;
            assert!(close(*q, [1.0 + 0.6 * s, 2.0 + 0.8 * s, (0.8f64).atan2(0.6)]), "{k}: {q:?}");
        }
    }

    #[test]
    fn a_left_quarter_circle_ends_where_geometry_says() {
        // From the origin heading +x, a left arc of radius 10 over a quarter turn (15.708 m),
        // then nothing: it must end at (10, 10) heading +y.
        let q = std::f64::consts::FRAC_PI_2 * 10.0;
        let a = ArclinePath { start_pose: [0.0, 0.0, 0.0], end_pose: [10.0, 10.0, std::f64::consts::FRAC_PI_2], shape: "LSL".into(), radius: 10.0, segment_length: [q, 0.0, 0.0] };
        let end = pose_at_length(&a, q);
        assert!(close(end, [10.0, 10.0, std::f64::consts::FRAC_PI_2]), "{end:?}");
        // Every discretised pose lies on the circle of radius 10 around (0, 10).
        for p in discretize(&a, 0.5) {
            assert!(((p[0]).powi(2) + (p[1] - 10.0).powi(2)).sqrt() - 10.0 < 1e-9, "{p:?}");
        }
        // A right arc mirrors it.
        let r = ArclinePath { shape: "RSR".into(), ..a };
        assert!(close(pose_at_length(&r, q), [10.0, -10.0, -std::f64::consts::FRAC_PI_2]));
    }

    #[test]
    fn principal_value_wraps_into_minus_pi_to_pi() {
        assert!((principal_value(3.0 * std::f64::consts::PI) + std::f64::consts::PI).abs() < 1e-12);
        assert!((principal_value(-0.5) + 0.5).abs() < 1e-12);
        assert!((principal_value(7.0) - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-12);
    }
}
