//! The paper's evaluation protocol (§4) on simulated held-out scenes: a model is replayed through
//! the runtime at 10 Hz after the history warm-up; per frame the ground truth (vehicles inside
//! the grid with ≥ 1 lidar point) and the detections with their modes are recorded; the metrics
//! are then computed from the records:
//!
//! - detection: greedy matching by score at rotated IoU ≥ 0.5 (and 0.7), AP with all-point
//!   interpolation ([`super::metrics::average_precision`]), over detections down to score 0.02;
//! - trajectories at a fixed recall (60 %, 80 %): the score threshold that first reaches the
//!   recall at IoU 0.5; over its true positives whose truth is labelled to 3 s, ADE over
//!   t = 0, 1, 2, 3 s and FDE at 3 s (eq. 2) of the most probable mode (t = 0 is the detected box
//!   centre); "moving" = ground-truth speed > 0.5 m/s (`sim::scene::MOVING_SPEED`);
//! - minADE_k over the k most probable modes, k = 1, 3, 5, 10, 15, at 80 % recall;
//! - calibration: the share of waypoint errors (per axis of the reference frame, all six
//!   waypoints) within one predicted Laplace scale, against the nominal 63.2 %.

use liranet::Config;
use liranet::decode::{BevBox, DecodeConfig};
use liranet::pipeline::{Pipeline, RunOutput};

use super::metrics::{ade_fde, average_precision, match_frame, min_ade, threshold_for_recall, within_one_scale};
use crate::sim::scene::{FrameLabels, Scene, SceneConfig};

/// A ground-truth vehicle of one frame, in the frame's reference (ego) frame.
#[derive(Debug, Clone)]
pub struct GtRecord {
    /// Box.
    pub bbox: BevBox,
    /// Future centres at `step, 2·step, …, horizon` (None where unlabelled).
    pub future: Vec<Option<[f64; 2]>>,
    /// Speed, m/s.
    pub speed: f64,
    /// Signed longitudinal acceleration, m/s².
    pub accel: f64,
    /// Speed above the "moving" threshold.
    pub moving: bool,
    /// Lidar points on the vehicle in the current sweep.
    pub lidar_points: u32,
    /// Distance to the ego, m.
    pub distance: f64,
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

/// Detections down to this score are kept for evaluation (the runtime default is 0.1), so the
/// precision–recall curve reaches as far as the model's ranking allows.
pub const EVAL_SCORE_THRESHOLD: f64 = 0.02;

/// Replays `model` over `scene` through a runtime pipeline (map, then every event in order) and
/// calls `on_frame` with the labels and the run output of each 10 Hz frame (every second lidar
/// sweep) after the history warm-up; `decode` replaces the default decoding settings.
pub fn replay_frames(cfg: &Config, model: &std::path::Path, scene: &Scene, decode: Option<DecodeConfig>, on_frame: &mut dyn FnMut(&FrameLabels, RunOutput)) -> Result<(), String> {
    let p = Pipeline::new(cfg.clone()).map_err(|e| e.to_string())?;
    p.load_model(model).map_err(|e| e.to_string())?;
    if let Some(d) = decode {
        p.set_decode_config(d);
    }
    let first = scene.labels[0].t_us;
    let warmup = (cfg.history_window_s() * 1e6) as i64;
    let mut err = None;
    scene
        .replay(&p, |i, l| {
            if err.is_some() || i % 2 != 0 || l.t_us - first < warmup {
                return;
            }
            match p.run(l.t_us) {
                Ok(out) => on_frame(l, out),
                Err(e) => err = Some(e.to_string()),
            }
        })
        .map_err(|e| e.to_string())?;
    err.map_or(Ok(()), Err)
}

/// The evaluated ground truth of a frame: labelled vehicles with ≥ 1 lidar point whose centre
/// lies inside the lidar grid, in the frame's reference frame.
pub fn ground_truth(cfg: &Config, l: &FrameLabels) -> Vec<GtRecord> {
    let ego_yaw = l.ego_yaw();
    l.objects
        .iter()
        .filter_map(|o| {
            let c = l.world_to_ego([o.x, o.y]);
            if o.lidar_points == 0 || c[0] < cfg.lidar.x_min || c[0] >= cfg.lidar.x_max || c[1] < cfg.lidar.y_min || c[1] >= cfg.lidar.y_max {
                return None;
            }
            Some(GtRecord {
                bbox: BevBox { x: c[0], y: c[1], yaw: o.yaw - ego_yaw, length: o.length, width: o.width },
                future: (0..cfg.waypoints()).map(|k| o.future.get(k).copied().flatten().map(|f| l.world_to_ego(f))).collect(),
                speed: o.speed,
                accel: o.accel,
                moving: o.moving,
                lidar_points: o.lidar_points,
                distance: c[0].hypot(c[1]),
            })
        })
        .collect()
}

/// Replays `model` (with the runtime config it was trained for) over `seeds`.
pub fn collect(cfg: &Config, model: &std::path::Path, seeds: &[u64], seconds: f64, progress: &mut dyn FnMut(usize)) -> Result<Vec<FrameRecord>, String> {
    let mut frames = Vec::new();
    for (si, &seed) in seeds.iter().enumerate() {
        let scene = Scene::simulate(&SceneConfig::new(seed, seconds));
        let decode = DecodeConfig { score_threshold: EVAL_SCORE_THRESHOLD, ..DecodeConfig::default() };
        replay_frames(cfg, model, &scene, Some(decode), &mut |l, out| {
            let gts = ground_truth(cfg, l);
            let dets = out
                .detections
                .iter()
                .map(|d| DetRecord {
                    bbox: d.bbox,
                    score: d.score,
                    modes: d.modes.iter().map(|m| (m.probability, m.waypoints.iter().map(|w| [w.x, w.y, w.sigma_x, w.sigma_y]).collect())).collect(),
                })
                .collect();
            frames.push(FrameRecord { seed, t_us: l.t_us, ego: FrameLabels { t_us: l.t_us, ego_pose: l.ego_pose, objects: Vec::new() }, gts, dets });
        })?;
        progress(si + 1);
    }
    Ok(frames)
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

/// Detection matching over all frames at `iou`: (score, TP) per detection, the TPs, and the
/// number of ground-truth vehicles.
pub fn match_all(frames: &[FrameRecord], iou: f64) -> (Vec<(f64, bool)>, Vec<TruePositive>, usize) {
    let (mut scored, mut tps, mut ngt) = (Vec::new(), Vec::new(), 0);
    for (fi, f) in frames.iter().enumerate() {
        let dets: Vec<(BevBox, f64)> = f.dets.iter().map(|d| (d.bbox, d.score)).collect();
        let gts: Vec<BevBox> = f.gts.iter().map(|g| g.bbox).collect();
        ngt += gts.len();
        for (k, m) in match_frame(&dets, &gts, iou).into_iter().enumerate() {
            scored.push((dets[k].1, m.is_some()));
            if let Some(g) = m {
                tps.push(TruePositive { frame: fi, det: k, gt: g, score: dets[k].1 });
            }
        }
    }
    (scored, tps, ngt)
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

/// Mean ADE / FDE over a set of errors.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DisplacementStats {
    /// Pairs averaged.
    pub n: usize,
    /// Mean ADE, m.
    pub ade: f64,
    /// Mean FDE, m.
    pub fde: f64,
}

impl DisplacementStats {
    /// Averages `(ade, fde)` pairs (NaN when empty).
    pub fn of(errors: &[(f64, f64)]) -> Self {
        let n = errors.len();
        let m = |f: fn(&(f64, f64)) -> f64| if n > 0 { errors.iter().map(f).sum::<f64>() / n as f64 } else { f64::NAN };
        DisplacementStats { n, ade: m(|e| e.0), fde: m(|e| e.1) }
    }
}

/// Trajectory figures at one fixed recall.
#[derive(Debug, Clone, Default)]
pub struct RecallPoint {
    /// Target recall.
    pub recall: f64,
    /// The score threshold (None: the recall is never reached; then all detections are used).
    pub threshold: Option<f64>,
    /// All true positives with a 3 s truth.
    pub all: DisplacementStats,
    /// Moving ones.
    pub moving: DisplacementStats,
    /// The TPs used (frame, det, gt) with their (ADE, FDE).
    pub pairs: Vec<(TruePositive, f64, f64)>,
}

/// A predictor of eq. 2 points for a true positive (the model's most probable mode, a baseline…).
pub type Predictor<'a> = dyn Fn(&TruePositive) -> Option<Vec<[f64; 2]>> + 'a;

/// Trajectory errors at `recall` of the TPs (at IoU 0.5) scoring at least the recall's
/// threshold, with points from `predict`.
pub fn at_recall(frames: &[FrameRecord], cfg: &Config, scored: &[(f64, bool)], tps: &[TruePositive], ngt: usize, recall: f64, predict: &Predictor) -> RecallPoint {
    let threshold = threshold_for_recall(scored, ngt, recall);
    let idx = whole_second_indices(cfg);
    let mut pairs = Vec::new();
    for tp in tps.iter().filter(|t| threshold.is_none_or(|th| t.score >= th)) {
        let gt = &frames[tp.frame].gts[tp.gt];
        let Some(pred) = predict(tp) else { continue };
        if let Some((a, f)) = ade_fde(&pred, &eq2_truth(gt, &idx)) {
            pairs.push((*tp, a, f));
        }
    }
    let all: Vec<(f64, f64)> = pairs.iter().map(|p| (p.1, p.2)).collect();
    let moving: Vec<(f64, f64)> = pairs.iter().filter(|p| frames[p.0.frame].gts[p.0.gt].moving).map(|p| (p.1, p.2)).collect();
    RecallPoint { recall, threshold, all: DisplacementStats::of(&all), moving: DisplacementStats::of(&moving), pairs }
}

/// The model's own prediction: the most probable mode's points of eq. 2.
pub fn model_prediction<'a>(frames: &'a [FrameRecord], cfg: &Config) -> impl Fn(&TruePositive) -> Option<Vec<[f64; 2]>> + 'a {
    let idx = whole_second_indices(cfg);
    move |tp: &TruePositive| {
        let d = &frames[tp.frame].dets[tp.det];
        let (_, wp) = d.modes.first()?;
        let xy: Vec<[f64; 2]> = wp.iter().map(|w| [w[0], w[1]]).collect();
        Some(eq2_points(&d.bbox, &xy, &idx))
    }
}

/// Multi-hypothesis figures at one operating point.
#[derive(Debug, Clone, Default)]
pub struct MultiModal {
    /// Modes per detection.
    pub modes: usize,
    /// (k, mean minADE_k, pairs).
    pub min_ade: Vec<(usize, f64, usize)>,
    /// Share of waypoint errors within one scale along the reference x and y axes.
    pub calibration: [f64; 2],
    /// Waypoint-axis samples behind `calibration`.
    pub calibration_samples: usize,
}

/// minADE_k (k in `ks`) and calibration over the TPs at `threshold`.
pub fn multi_modal(frames: &[FrameRecord], cfg: &Config, tps: &[TruePositive], threshold: Option<f64>, ks: &[usize]) -> MultiModal {
    let idx = whole_second_indices(cfg);
    let chosen: Vec<&TruePositive> = tps.iter().filter(|t| threshold.is_none_or(|th| t.score >= th)).collect();
    let modes = chosen.first().map(|t| frames[t.frame].dets[t.det].modes.len()).unwrap_or(0);
    let min_ade = ks
        .iter()
        .map(|&k| {
            let v: Vec<f64> = chosen
                .iter()
                .filter_map(|tp| {
                    let d = &frames[tp.frame].dets[tp.det];
                    let gt = &frames[tp.frame].gts[tp.gt];
                    let ms: Vec<Vec<[f64; 2]>> = d.modes.iter().map(|(_, wp)| eq2_points(&d.bbox, &wp.iter().map(|w| [w[0], w[1]]).collect::<Vec<_>>(), &idx)).collect();
                    min_ade(&ms, &eq2_truth(gt, &idx), k)
                })
                .collect();
            (k, if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }, v.len())
        })
        .collect();
    let (mut ex, mut ey) = (Vec::new(), Vec::new());
    for tp in &chosen {
        let d = &frames[tp.frame].dets[tp.det];
        let gt = &frames[tp.frame].gts[tp.gt];
        let Some((_, wp)) = d.modes.first() else { continue };
        for (w, t) in wp.iter().zip(&gt.future) {
            if let Some(t) = t {
                ex.push((w[0] - t[0], w[2]));
                ey.push((w[1] - t[1], w[3]));
            }
        }
    }
    let n = ex.len();
    let share = |v: &[(f64, f64)]| if n > 0 { within_one_scale(v) as f64 / n as f64 } else { f64::NAN };
    MultiModal { modes, min_ade, calibration: [share(&ex), share(&ey)], calibration_samples: n }
}

/// Everything reported for one model.
#[derive(Debug, Clone, Default)]
pub struct ModelReport {
    /// Label in the tables.
    pub label: String,
    /// Radar on.
    pub radar: bool,
    /// Frames and ground-truth vehicles.
    pub frames: usize,
    /// See `frames`.
    pub ground_truth: usize,
    /// AP at IoU 0.5 and 0.7.
    pub ap: [f64; 2],
    /// Trajectories at 60 % and 80 % recall.
    pub recall_points: Vec<RecallPoint>,
    /// The classical baseline on this model's detections, at the same recall points.
    pub baseline: Vec<RecallPoint>,
    /// Multi-hypothesis figures at 80 % recall.
    pub multi: MultiModal,
}

/// The recalls of the trajectory tables.
pub const RECALLS: [f64; 2] = [0.6, 0.8];
/// The k of minADE_k.
pub const MIN_ADE_K: [usize; 5] = [1, 3, 5, 10, 15];

/// Computes the report of one model from its records (the classical baseline tracks the same
/// detections).
pub fn report(label: &str, cfg: &Config, frames: &[FrameRecord]) -> ModelReport {
    let (s50, tps, ngt) = match_all(frames, 0.5);
    let (s70, _, _) = match_all(frames, 0.7);
    let own = model_prediction(frames, cfg);
    let recall_points: Vec<RecallPoint> = RECALLS.iter().map(|&r| at_recall(frames, cfg, &s50, &tps, ngt, r, &own)).collect();
    let baseline = recall_points
        .iter()
        .map(|rp| {
            let tracked = super::baseline::track(frames, cfg, rp.threshold.unwrap_or(0.0));
            let predict = |tp: &TruePositive| tracked.get(&(tp.frame, tp.det)).cloned();
            at_recall(frames, cfg, &s50, &tps, ngt, rp.recall, &predict)
        })
        .collect();
    let multi = multi_modal(frames, cfg, &tps, recall_points.last().and_then(|r| r.threshold), &MIN_ADE_K);
    ModelReport {
        label: label.to_string(),
        radar: cfg.radar.enabled,
        frames: frames.len(),
        ground_truth: ngt,
        ap: [average_precision(s50, ngt), average_precision(s70, ngt)],
        recall_points,
        baseline,
        multi,
    }
}


#[cfg(test)]
mod tests {
    use super::*;

    /// Frames of one scene at 10 Hz with a vehicle driving +x at 10 m/s from x = 5 (reference frame =
    /// world, ego at the origin) and a parked one; detections are `dets(frame)`.
    fn frames(n: usize, dets: impl Fn(usize, &[GtRecord]) -> Vec<DetRecord>) -> Vec<FrameRecord> {
        let id = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0));
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.1;
                let x0 = 5.0 + 10.0 * t;
                let moving = GtRecord {
                    bbox: BevBox { x: x0, y: 2.0, yaw: 0.0, length: 4.0, width: 2.0 },
                    future: (1..=6).map(|s| Some([x0 + 10.0 * 0.5 * s as f64, 2.0])).collect(),
                    speed: 10.0,
                    accel: 0.0,
                    moving: true,
                    lidar_points: 50,
                    distance: x0.hypot(2.0),
                };
                let parked = GtRecord { bbox: BevBox { x: -10.0, y: -5.0, yaw: 0.5, length: 4.5, width: 1.9 }, future: vec![Some([-10.0, -5.0]); 6], speed: 0.0, moving: false, distance: 125f64.sqrt(), ..moving.clone() };
                let gts = vec![moving, parked];
                let dets = dets(k, &gts);
                FrameRecord { seed: 1, t_us: (t * 1e6) as i64, ego: FrameLabels { t_us: (t * 1e6) as i64, ego_pose: id, objects: Vec::new() }, gts, dets }
            })
            .collect()
    }

    fn perfect(gts: &[GtRecord]) -> Vec<DetRecord> {
        gts.iter().map(|g| DetRecord { bbox: g.bbox, score: 0.9, modes: vec![(1.0, g.future.iter().map(|f| { let f = f.unwrap(); [f[0], f[1], 0.5, 0.5] }).collect())] }).collect()
    }

    #[test]
    fn perfect_predictions_give_zero_errors_and_full_ap() {
        let cfg = Config::compact();
        let f = frames(20, |_, g| perfect(g));
        let r = report("perfect", &cfg, &f);
        assert_eq!((r.frames, r.ground_truth), (20, 40));
        assert!((r.ap[0] - 1.0).abs() < 1e-12 && (r.ap[1] - 1.0).abs() < 1e-12);
        for p in &r.recall_points {
            assert_eq!(p.threshold, Some(0.9));
            assert_eq!((p.all.n, p.moving.n), (40, 20));
            assert!(p.all.ade.abs() < 1e-12 && p.all.fde.abs() < 1e-12 && p.moving.fde.abs() < 1e-12);
        }
        assert!(r.multi.min_ade.iter().all(|m| m.1.abs() < 1e-12));
        // Zero error is within any positive scale.
        assert_eq!(r.multi.calibration, [1.0, 1.0]);
        // The Kalman baseline converges on the 10 m/s vehicle: its 3 s error over the last frames
        // is small, and the parked one is predicted in place.
        let b = &r.baseline[1];
        let late: Vec<f64> = b.pairs.iter().filter(|p| p.0.frame >= 15 && p.0.gt == 0).map(|p| p.2).collect();
        assert!(!late.is_empty() && late.iter().all(|&e| e < 1.0), "{late:?}");
        assert!(b.pairs.iter().filter(|p| p.0.gt == 1).all(|p| p.2 < 1e-9));
    }

    #[test]
    fn a_constant_offset_gives_the_known_errors_and_recall_picks_the_threshold() {
        let cfg = Config::compact();
        // Trajectories (not boxes) shifted by (3, 4) m: errors 0 at t = 0 and 5 m at 1, 2, 3 s →
        // ADE 15 / 4 = 3.75, FDE 5. The parked car is detected with score 0.3 only in even frames.
        let f = frames(10, |k, g| {
            let mut d = perfect(g);
            for m in &mut d[0].modes {
                for w in &mut m.1 {
                    w[0] += 3.0;
                    w[1] += 4.0;
                }
            }
            d[1].score = 0.3;
            if k % 2 == 1 {
                d.pop();
            }
            d
        });
        let r = report("offset", &cfg, &f);
        // 20 vehicles; the moving one (10 TPs at 0.9) reaches 50 %; 60 % needs 12 TPs → 0.3.
        let p60 = &r.recall_points[0];
        assert_eq!(p60.threshold, Some(0.3));
        assert!((p60.moving.ade - 3.75).abs() < 1e-9 && (p60.moving.fde - 5.0).abs() < 1e-9);
        // 80 % (16 TPs) is never reached: 15 TPs in all → every detection is used.
        assert_eq!(r.recall_points[1].threshold, None);
        assert_eq!(r.recall_points[1].all.n, 15);
        assert!((r.ap[0] - 0.75).abs() < 1e-12, "AP {}", r.ap[0]);
    }
}
