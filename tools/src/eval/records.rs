//! The records the evaluation computes its figures from — one per evaluated frame, its ground
//! truth and its detections — and the eq. 2 point helpers shared by the protocol
//! ([`super::protocol`]), the classical baseline ([`super::baseline`]) and the diagnostics. This
//! module depends on neither of them, so the dependencies run one way: records ← baseline ←
//! protocol.

use liranet::Config;
use liranet::decode::BevBox;

use crate::sim::scene::FrameLabels;

/// A ground-truth vehicle of one frame, in the frame's reference (ego) frame.
#[derive(Debug, Clone)]
pub struct GtRecord {
    /// Instance id (stable over the scene).
    pub id: u32,
    /// Box.
    pub bbox: BevBox,
    /// Future centres at `step, 2·step, …, horizon` (None where unlabelled).
    pub future: Vec<Option<[f64; 2]>>,
    /// Speed, m/s.
    pub speed: f64,
    /// Signed longitudinal acceleration, m/s².
    pub accel: f64,
    /// Mean signed longitudinal acceleration over the labels of the 0.5 s history window (this
    /// frame and the earlier lidar frames within 0.5 s), m/s².
    pub accel_history_mean: f64,
    /// Speed above the "moving" threshold.
    pub moving: bool,
    /// Lidar points on the vehicle in the current sweep.
    pub lidar_points: u32,
    /// Distance to the ego, m.
    pub distance: f64,
    /// The labelled centres over the history window (0.5 s, or the radar history where that is
    /// longer), oldest first, ending with this frame:
    /// (time relative to this frame ≤ 0, s; centre in this frame's reference frame).
    pub history: Vec<(f64, [f64; 2])>,
    /// With `--diagnostics`: the trajectory header's most probable mode on an ROI at this box
    /// (waypoints `[x, y, σx, σy]` at `step, 2·step, …`, reference frame).
    pub roi_prediction: Option<Vec<[f64; 4]>>,
    /// With `--diagnostics`: the vehicle's own radar points' speed along its heading, one
    /// `(τ, speed)` per point (τ ≤ 0 the centre of the point's sweep window, s; speed m/s) —
    /// what the radar input tells of its speed over the history
    /// ([`super::diagnostics::radar_speed_samples`]); empty otherwise.
    pub radar_speeds: Vec<(f64, f64)>,
}

/// One decoded detection.
#[derive(Debug, Clone)]
pub struct DetRecord {
    /// Box.
    pub bbox: BevBox,
    /// Score.
    pub score: f64,
    /// Modes, most probable first: (probability, waypoints `[x, y, σx, σy]` at `step, 2·step, …`).
    pub modes: Vec<(f64, Vec<[f64; 4]>)>,
    /// The most probable mode's Laplace scales along and across the box's heading `[b_u, b_v]`
    /// per waypoint (what the calibration factors multiply).
    pub actor_scales: Vec<[f64; 2]>,
    /// The detection's radar acceleration along its heading, m/s² (the runtime's
    /// [`liranet::decode::Detection::radar_acceleration`]).
    pub radar_acceleration: Option<f64>,
}

/// One evaluated frame.
#[derive(Debug, Clone)]
pub struct FrameRecord {
    /// Scene seed.
    pub seed: u64,
    /// Reference time, µs.
    pub t_us: i64,
    /// The frame's labels' ego pose (for world ↔ reference transforms; objects dropped).
    pub ego: FrameLabels,
    /// Ground truth.
    pub gts: Vec<GtRecord>,
    /// Detections.
    pub dets: Vec<DetRecord>,
}

/// A true positive at IoU 0.5: frame, detection and ground-truth indices, score.
#[derive(Debug, Clone, Copy)]
pub struct TruePositive {
    /// Frame index.
    pub frame: usize,
    /// Detection index in the frame.
    pub det: usize,
    /// Ground-truth index in the frame.
    pub gt: usize,
    /// Detection score.
    pub score: f64,
}

/// The identity of a ground-truth vehicle across models' records of the same scenes: (scene
/// seed, frame time µs, instance id).
pub type GtKey = (u64, i64, u32);

/// The key of the ground truth of `tp`.
pub fn gt_key(frames: &[FrameRecord], tp: &TruePositive) -> GtKey {
    let f = &frames[tp.frame];
    (f.seed, f.t_us, f.gts[tp.gt].id)
}

/// Indices of the waypoints at 1, 2, 3 s (… up to the horizon) among `step, 2·step, …`.
pub fn whole_second_indices(cfg: &Config) -> Vec<usize> {
    let step = cfg.prediction.step_s;
    let n = cfg.waypoints();
    (1..=cfg.prediction.horizon_s.round() as usize).filter_map(|s| ((s as f64 / step).round() as usize).checked_sub(1)).filter(|&k| k < n).collect()
}

/// The points of eq. 2 for a detection: its box centre (t = 0) then the chosen waypoints.
pub fn eq2_points(bbox: &BevBox, waypoints: &[[f64; 2]], idx: &[usize]) -> Vec<[f64; 2]> {
    std::iter::once([bbox.x, bbox.y]).chain(idx.iter().map(|&k| waypoints[k])).collect()
}

/// The truth at the points of eq. 2.
pub fn eq2_truth(gt: &GtRecord, idx: &[usize]) -> Vec<Option<[f64; 2]>> {
    std::iter::once(Some([gt.bbox.x, gt.bbox.y])).chain(idx.iter().map(|&k| gt.future.get(k).copied().flatten())).collect()
}
