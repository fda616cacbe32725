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
//! - calibration: the share of waypoint errors (all six waypoints) within one predicted Laplace
//!   scale, against the nominal 63.2 %, along and across the detected heading (the axes of the
//!   predicted Laplace) and, for continuity, along the reference x and y axes (whose marginal
//!   scales mix the two and are not Laplace scales of a turned vehicle).

use liranet::Config;
use liranet::decode::{BevBox, DecodeConfig, decode_trajectories};
use liranet::model::network::{LiRaNet, LiRaNetConfig};
use liranet::model::roi::{GridExtent, Roi};
use liranet::pipeline::{Pipeline, RunOutput};

use super::metrics::{ade_fde, average_precision, match_frame, min_ade, threshold_for_recall, within_one_scale};
use crate::sim::scene::{Event, FrameLabels, Scene, SceneConfig};

pub use super::records::{DetRecord, FrameRecord, GtKey, GtRecord, TruePositive, eq2_points, eq2_truth, gt_key, whole_second_indices};

/// Detections down to this score are kept for evaluation (the runtime default is 0.1), so the
/// precision–recall curve reaches as far as the model's ranking allows.
pub const EVAL_SCORE_THRESHOLD: f64 = 0.02;

/// Replays `model` over `scene` through a runtime pipeline (map, then every event in order) and
/// calls `on_frame` with the labels and the run output of each 10 Hz frame (every second lidar
/// sweep) after the history warm-up; `decode` replaces the default decoding settings.
pub fn replay_frames(cfg: &Config, model: &std::path::Path, scene: &Scene, decode: Option<DecodeConfig>, on_frame: &mut dyn FnMut(&FrameLabels, RunOutput)) -> Result<(), String> {
    replay_with(cfg, model, scene, decode, RadarInput::AsRecorded, &mut |_, _, l, out| {
        on_frame(l, out);
        Ok(())
    })
}

/// What reaches the pipeline's radar buffer during a replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RadarInput {
    /// Every radar frame of the scene.
    #[default]
    AsRecorded,
    /// No radar frame is pushed (the radar model runs with an empty radar graph).
    Dropped,
}

/// Whether the scene's map reaches the pipeline during a replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapInput {
    /// The scene's map raster is set before the first event.
    #[default]
    AsRecorded,
    /// No map is set (a car without an HD map): every run reports `NO_MAP` and the network's
    /// map channels are zero.
    Withheld,
}

/// As [`replay_frames`], with the pipeline and the label index passed to `on_frame` (which may
/// build further inputs from the pipeline) and a choice of radar input.
pub fn replay_with(
    cfg: &Config,
    model: &std::path::Path,
    scene: &Scene,
    decode: Option<DecodeConfig>,
    radar: RadarInput,
    on_frame: &mut dyn FnMut(&Pipeline, usize, &FrameLabels, RunOutput) -> Result<(), String>,
) -> Result<(), String> {
    replay_selected(cfg, model, scene, decode, radar, MapInput::AsRecorded, false, &ten_hz_after_warmup, on_frame)
}

/// The frames the protocol evaluates on a native scene: every second lidar sweep (10 Hz) once
/// the history window has passed since the first one (`warm`).
pub fn ten_hz_after_warmup(i: usize, _: &FrameLabels, warm: bool) -> bool {
    warm && i % 2 == 0
}

/// As [`replay_with`], evaluating the lidar frames `select(index, labels, warm)` picks (`warm`:
/// the history window has passed since the first lidar frame), with a choice of map input too.
#[allow(clippy::too_many_arguments)]
pub fn replay_selected(
    cfg: &Config,
    model: &std::path::Path,
    scene: &Scene,
    decode: Option<DecodeConfig>,
    radar: RadarInput,
    map: MapInput,
    network_only: bool,
    select: &dyn Fn(usize, &FrameLabels, bool) -> bool,
    on_frame: &mut dyn FnMut(&Pipeline, usize, &FrameLabels, RunOutput) -> Result<(), String>,
) -> Result<(), String> {
    let p = Pipeline::new(cfg.clone()).map_err(|e| e.to_string())?;
    p.load_model(model).map_err(|e| e.to_string())?;
    if let Some(d) = decode {
        p.set_decode_config(d);
    }
    p.set_radar_acceleration(!network_only).map_err(|e| e.to_string())?;
    let first = scene.labels[0].t_us;
    let warmup = (cfg.history_window_s() * 1e6) as i64;
    if map == MapInput::AsRecorded {
        scene.set_map(&p).map_err(|e| e.to_string())?;
    }
    let mut i = 0;
    for e in &scene.events {
        if radar == RadarInput::Dropped && matches!(e, Event::Radar { .. }) {
            continue;
        }
        e.push(&p).map_err(|e| e.to_string())?;
        if let Event::Lidar { .. } = e {
            let l = &scene.labels[i];
            if select(i, l, l.t_us - first >= warmup) {
                let out = p.run(l.t_us).map_err(|e| e.to_string())?;
                on_frame(&p, i, l, out)?;
            }
            i += 1;
        }
    }
    Ok(())
}

/// The history window of the ground-truth records (the oracle predictors, the history-mean
/// acceleration), s: the paper's 0.5 s.
pub const HISTORY_WINDOW_S: f64 = 0.5;

/// The evaluated ground truth of a frame: labelled vehicles with ≥ 1 lidar point whose centre
/// lies inside the lidar grid, in the frame's reference frame (no history: see
/// [`ground_truth_at`]).
pub fn ground_truth(cfg: &Config, l: &FrameLabels) -> Vec<GtRecord> {
    ground_truth_at(cfg, std::slice::from_ref(l), 0)
}

/// The evaluated ground truth of frame `i` of `labels` (time-ordered lidar frames of one scene)
/// as [`ground_truth`], with each vehicle's history: its labels in the frames within
/// [`HISTORY_WINDOW_S`] before frame `i` (same instance id), or within the config's radar
/// history where that is longer (for the radar read-out; the oracles use the last
/// [`HISTORY_WINDOW_S`] of it), positions in frame `i`'s reference frame, and the mean of their
/// accelerations over [`HISTORY_WINDOW_S`].
pub fn ground_truth_at(cfg: &Config, labels: &[FrameLabels], i: usize) -> Vec<GtRecord> {
    let l = &labels[i];
    let ego_yaw = l.ego_yaw();
    let window = (HISTORY_WINDOW_S.max(cfg.radar.history_s) * 1e6).round() as i64;
    let accel_window = (HISTORY_WINDOW_S * 1e6).round() as i64;
    let earlier: Vec<&FrameLabels> = labels[..=i].iter().rev().take_while(|f| l.t_us - f.t_us <= window).collect();
    l.objects
        .iter()
        .filter_map(|o| {
            let c = l.world_to_ego([o.x, o.y]);
            if o.lidar_points == 0 || c[0] < cfg.lidar.x_min || c[0] >= cfg.lidar.x_max || c[1] < cfg.lidar.y_min || c[1] >= cfg.lidar.y_max {
                return None;
            }
            let mut history = Vec::new();
            let mut accels = Vec::new();
            for f in earlier.iter().rev() {
                if let Some(h) = f.objects.iter().find(|h| h.id == o.id) {
                    history.push(((f.t_us - l.t_us) as f64 * 1e-6, l.world_to_ego([h.x, h.y])));
                    if l.t_us - f.t_us <= accel_window {
                        accels.push(h.accel);
                    }
                }
            }
            Some(GtRecord {
                id: o.id,
                bbox: BevBox { x: c[0], y: c[1], yaw: o.yaw - ego_yaw, length: o.length, width: o.width },
                future: (0..cfg.waypoints()).map(|k| o.future.get(k).copied().flatten().map(|f| l.world_to_ego(f))).collect(),
                speed: o.speed,
                accel: o.accel,
                accel_history_mean: accels.iter().sum::<f64>() / accels.len().max(1) as f64,
                moving: o.moving,
                lidar_points: o.lidar_points,
                distance: c[0].hypot(c[1]),
                history,
                roi_prediction: None,
                radar_speeds: Vec::new(),
            })
        })
        .collect()
}

/// How [`collect_scene`] replays a model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CollectOptions {
    /// Radar input (the radar-zeroed diagnostic drops it).
    pub radar: RadarInput,
    /// Also run the trajectory header on ROIs at the ground-truth boxes
    /// ([`GtRecord::roi_prediction`]).
    pub gt_rois: bool,
    /// Map input (`liranet eval --no-map` withholds it).
    pub map: MapInput,
    /// The network's forecasts without the decode stage's late radar fusion
    /// (`liranet eval --network-only`; [`liranet::decode::kinematics`]).
    pub network_only: bool,
}

/// A tensor's elements as f32 on the host.
fn host<const D: usize>(t: burn::prelude::Tensor<D>) -> Result<Vec<f32>, String> {
    t.into_data().convert::<f32>().try_into_vec::<f32>().map_err(|e| format!("tensor readback: {e:?}"))
}

/// The trajectory header's most probable mode on ROIs at `gts`' boxes, for the frame at `t_us`:
/// the frame's inputs from the same pipeline ([`Pipeline::inputs`]), batched and run through the
/// dense network, ROIs at the ground-truth centres and headings, decoded as the runtime decodes
/// detections' trajectories (with the late radar fusion when `net`'s config has a share).
pub fn gt_roi_predictions(p: &Pipeline, net: &(LiRaNet, LiRaNetConfig), device: &burn::prelude::Device, t_us: i64, gts: &[GtRecord]) -> Result<Vec<Vec<[f64; 4]>>, String> {
    if gts.is_empty() {
        return Ok(Vec::new());
    }
    let inputs = p.inputs(t_us).map_err(|e| e.to_string())?;
    let preds = gt_roi_predictions_on(p.config(), &inputs, net, device, gts);
    p.recycle(inputs);
    preds
}

/// [`gt_roi_predictions`] on the frame's inputs as [`Pipeline::inputs`] gave them.
fn gt_roi_predictions_on(cfg: &Config, inputs: &liranet::features::BevInputs, net: &(LiRaNet, LiRaNetConfig), device: &burn::prelude::Device, gts: &[GtRecord]) -> Result<Vec<Vec<[f64; 4]>>, String> {
    if gts.is_empty() {
        return Ok(Vec::new());
    }
    let batch = liranet::model::input::batch(&[inputs], device);
    let (det, feats) = net.0.forward(batch.lidar, batch.radar.as_ref(), batch.map);
    let [_, _, h, w] = det.dims();
    let res = 2.0 * cfg.lidar.resolution_m;
    let extent = GridExtent { x_min: cfg.lidar.x_min, x_max: cfg.lidar.x_min + w as f64 * res, y_min: cfg.lidar.y_min, y_max: cfg.lidar.y_min + h as f64 * res };
    let rois: Vec<Roi> = gts.iter().map(|g| Roi { batch: 0, x: g.bbox.x, y: g.bbox.y, yaw: g.bbox.yaw }).collect();
    let traj = net.0.trajectories(feats, extent, &rois);
    let (wp, logits) = (host(traj.waypoints)?, host(traj.mode_logits)?);
    let boxes: Vec<(BevBox, f64)> = gts.iter().map(|g| (g.bbox, 1.0)).collect();
    let mut dets = decode_trajectories(&boxes, &wp, &logits, net.1.modes, net.1.waypoints, cfg.prediction.step_s, net.1.scale_calibration.unwrap_or([1.0, 1.0]));
    // The decode stage's late radar fusion, as the runtime runs it on its detections (a network
    // config without the share — `liranet eval --network-only` — leaves the forecasts as given).
    let points = liranet::decode::kinematics::RadarPoints::of(&inputs.radar, cfg.radar.history_s);
    liranet::decode::kinematics::fuse(&mut dets, &points, net.1.radar_acceleration_share);
    Ok(dets.iter().map(|d| d.modes.first().map(|m| m.waypoints.iter().map(|w| [w.x, w.y, w.sigma_x, w.sigma_y]).collect()).unwrap_or_default()).collect())
}

/// The dense network for [`gt_roi_predictions`] when `opts` asks for ground-truth ROIs.
type GtRoiNet = Option<((LiRaNet, LiRaNetConfig), burn::prelude::Device)>;

fn gt_roi_net(cfg: &Config, model: &std::path::Path, opts: CollectOptions) -> Result<GtRoiNet, String> {
    if !opts.gt_rois {
        return Ok(None);
    }
    let device = liranet::model::device::device_for(cfg.device).map_err(|e| e.to_string())?;
    let mut net = liranet::model::weights::load(model, cfg, &device).map_err(|e| e.to_string())?;
    if opts.network_only {
        net.1.radar_acceleration_share = None;
    }
    Ok(Some((net, device)))
}

/// The record of frame `i` of `labels` (one scene's evaluated label frames in time order) from
/// the run output `out` of pipeline `p` at its time: the ground truth of [`ground_truth_at`]
/// (with ground-truth-ROI predictions when `net` is given) and the decoded detections. Shared
/// by the native replay ([`collect_scene`]) and the nuScenes one ([`collect_nuscenes_scene`]).
fn frame_record(cfg: &Config, p: &Pipeline, net: &GtRoiNet, seed: u64, labels: &[FrameLabels], i: usize, out: RunOutput) -> Result<FrameRecord, String> {
    let l = &labels[i];
    let mut gts = ground_truth_at(cfg, labels, i);
    if let Some((net, device)) = net {
        // One set of inputs for both diagnostics: the header on ground-truth ROIs, and what the
        // radar graph tells of each vehicle's speed over the sweeps.
        let inputs = p.inputs(l.t_us).map_err(|e| e.to_string())?;
        let preds = gt_roi_predictions_on(p.config(), &inputs, net, device, &gts);
        let speeds = super::diagnostics::radar_speed_samples(p.config(), &inputs.radar, &gts);
        p.recycle(inputs);
        for ((g, pred), sp) in gts.iter_mut().zip(preds?).zip(speeds) {
            g.roi_prediction = Some(pred);
            g.radar_speeds = sp;
        }
    }
    let dets = out
        .detections
        .iter()
        .map(|d| DetRecord {
            bbox: d.bbox,
            score: d.score,
            modes: d.modes.iter().map(|m| (m.probability, m.waypoints.iter().map(|w| [w.x, w.y, w.sigma_x, w.sigma_y]).collect())).collect(),
            actor_scales: d.modes.first().map(|m| m.waypoints.iter().map(|w| [w.sigma_u, w.sigma_v]).collect()).unwrap_or_default(),
            radar_acceleration: d.radar_acceleration,
        })
        .collect();
    Ok(FrameRecord { seed, t_us: l.t_us, ego: FrameLabels { t_us: l.t_us, ego_pose: l.ego_pose, objects: Vec::new() }, gts, dets })
}

/// Replays `model` (with the runtime config it was trained for) over one simulated scene.
pub fn collect_scene(cfg: &Config, model: &std::path::Path, scene: &Scene, opts: CollectOptions) -> Result<Vec<FrameRecord>, String> {
    collect_scene_selected(cfg, model, scene, opts, &ten_hz_after_warmup)
}

/// As [`collect_scene`], evaluating the lidar frames `select` picks (see [`replay_selected`]).
pub fn collect_scene_selected(cfg: &Config, model: &std::path::Path, scene: &Scene, opts: CollectOptions, select: &dyn Fn(usize, &FrameLabels, bool) -> bool) -> Result<Vec<FrameRecord>, String> {
    let mut frames = Vec::new();
    let decode = DecodeConfig { score_threshold: EVAL_SCORE_THRESHOLD, ..DecodeConfig::default() };
    let net = gt_roi_net(cfg, model, opts)?;
    replay_selected(cfg, model, scene, Some(decode), opts.radar, opts.map, opts.network_only, select, &mut |p, i, _, out| {
        frames.push(frame_record(cfg, p, &net, scene.seed, &scene.labels, i, out)?);
        Ok(())
    })?;
    Ok(frames)
}

/// Replays `model` over one scene of a nuScenes-format dataset through the runtime's push path
/// ([`crate::data::nuscenes::replay::replay`]) and records its warm keyframes
/// ([`crate::data::nuscenes::replay::warm_keyframes`]) exactly as [`collect_scene`] records a
/// native frame: the run at the keyframe's LIDAR_TOP time right after that frame's push, the
/// ground truth from the keyframes' labels (vehicles of the paper's class with ≥ 1 lidar point
/// inside the grid; their history is the keyframes within [`HISTORY_WINDOW_S`], i.e. 2 Hz),
/// `scene_id` as the record's scene.
pub fn collect_nuscenes_scene(
    cfg: &Config,
    model: &std::path::Path,
    db: &crate::data::nuscenes::NuScenes,
    st: &crate::data::nuscenes::SceneStream,
    replay: &crate::data::nuscenes::ReplayOptions,
    opts: CollectOptions,
    scene_id: u64,
) -> Result<Vec<FrameRecord>, String> {
    use crate::data::nuscenes::replay as nr;
    if opts.map == MapInput::Withheld {
        return Err("the map cannot be withheld on a nuScenes-format dataset yet (its replay sets the log's basemap, or none when the log has no map); evaluate simulated seeds with --no-map".into());
    }
    let p = Pipeline::new(cfg.clone()).map_err(|e| e.to_string())?;
    p.load_model(model).map_err(|e| e.to_string())?;
    p.set_decode_config(DecodeConfig { score_threshold: EVAL_SCORE_THRESHOLD, ..DecodeConfig::default() });
    p.set_radar_acceleration(!opts.network_only).map_err(|e| e.to_string())?;
    let net = gt_roi_net(cfg, model, opts)?;
    let labels = st.frame_labels();
    let warm = nr::warm_keyframes(cfg, st);
    let mut frames = Vec::new();
    nr::replay(&p, db, st, replay, opts.radar == RadarInput::AsRecorded, &mut |k| {
        if warm.contains(&k) {
            let out = p.run(labels[k].t_us).map_err(|e| format!("scene {} keyframe {}: {e}", st.name, st.keyframes[k].sample_token))?;
            frames.push(frame_record(cfg, &p, &net, scene_id, &labels, k, out)?);
        }
        Ok(())
    })?;
    Ok(frames)
}

/// Replays `model` (with the runtime config it was trained for) over `seeds`.
pub fn collect(cfg: &Config, model: &std::path::Path, seeds: &[u64], seconds: f64, progress: &mut dyn FnMut(usize)) -> Result<Vec<FrameRecord>, String> {
    collect_with(cfg, model, seeds, seconds, CollectOptions::default(), progress)
}

/// As [`collect`], with the replay's options.
pub fn collect_with(cfg: &Config, model: &std::path::Path, seeds: &[u64], seconds: f64, opts: CollectOptions, progress: &mut dyn FnMut(usize)) -> Result<Vec<FrameRecord>, String> {
    let mut frames = Vec::new();
    for (si, &seed) in seeds.iter().enumerate() {
        let scene = Scene::simulate(&SceneConfig::new(seed, seconds));
        frames.extend(collect_scene(cfg, model, &scene, opts)?);
        progress(si + 1);
    }
    Ok(frames)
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
    /// The same share along and across the detected heading (`eval::calibration`).
    pub calibration_actor: [f64; 2],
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
    let (ru, rv) = super::calibration::scale_ratios(frames, &chosen);
    let within = super::calibration::within_share;
    MultiModal { modes, min_ade, calibration: [share(&ex), share(&ey)], calibration_samples: n, calibration_actor: [within(&ru), within(&rv)] }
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
pub(crate) mod tests {
    use super::*;

    /// Frames of one scene at 10 Hz with a vehicle driving +x at 10 m/s from x = 5 (reference frame =
    /// world, ego at the origin) and a parked one; detections are `dets(frame)`.
    pub(crate) fn frames(n: usize, dets: impl Fn(usize, &[GtRecord]) -> Vec<DetRecord>) -> Vec<FrameRecord> {
        let id = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0));
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.1;
                let x0 = 5.0 + 10.0 * t;
                let moving = GtRecord {
                    id: 1,
                    bbox: BevBox { x: x0, y: 2.0, yaw: 0.0, length: 4.0, width: 2.0 },
                    future: (1..=6).map(|s| Some([x0 + 10.0 * 0.5 * s as f64, 2.0])).collect(),
                    speed: 10.0,
                    accel: 0.0,
                    accel_history_mean: 0.0,
                    moving: true,
                    lidar_points: 50,
                    distance: x0.hypot(2.0),
                    history: (0..=10).map(|j| (-0.05 * (10 - j) as f64, [x0 - 10.0 * 0.05 * (10 - j) as f64, 2.0])).collect(),
                    roi_prediction: None,
                    radar_speeds: Vec::new(),
                };
                let parked = GtRecord { id: 2, history: vec![(0.0, [-10.0, -5.0])], bbox: BevBox { x: -10.0, y: -5.0, yaw: 0.5, length: 4.5, width: 1.9 }, future: vec![Some([-10.0, -5.0]); 6], speed: 0.0, moving: false, distance: 125f64.sqrt(), ..moving.clone() };
                let gts = vec![moving, parked];
                let dets = dets(k, &gts);
                FrameRecord { seed: 1, t_us: (t * 1e6) as i64, ego: FrameLabels { t_us: (t * 1e6) as i64, ego_pose: id, objects: Vec::new() }, gts, dets }
            })
            .collect()
    }

    /// A second model on [`frames`]: its trajectory of the moving car is off by (3, 4) m (5 m)
    /// at every waypoint and it misses the parked car in odd frames.
    pub(crate) fn offset_and_missing(n: usize) -> Vec<FrameRecord> {
        frames(n, |k, g| {
            let mut d = perfect(g);
            for w in &mut d[0].modes[0].1 {
                w[0] += 3.0;
                w[1] += 4.0;
            }
            if k % 2 == 1 {
                d.pop();
            }
            d
        })
    }

    pub(crate) fn perfect(gts: &[GtRecord]) -> Vec<DetRecord> {
        gts.iter().map(|g| DetRecord { bbox: g.bbox, score: 0.9, modes: vec![(1.0, g.future.iter().map(|f| { let f = f.unwrap(); [f[0], f[1], 0.5, 0.5] }).collect())], actor_scales: vec![[0.5, 0.5]; g.future.len()], radar_acceleration: None }).collect()
    }

    /// The shipped default model, its runtime config and a 1.2 s scene (seed 77); `None`, with
    /// a note, when the model file is missing.
    fn shipped_model_and_a_short_scene() -> Option<(std::path::PathBuf, Config, Scene)> {
        let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/liranet-compact.safetensors");
        if !model.exists() {
            eprintln!("skipped: {} missing", model.display());
            return None;
        }
        let (cfg, _) = liranet::model::weights::read_configs(&model).unwrap();
        Some((model, cfg, Scene::simulate(&SceneConfig::new(77, 1.2))))
    }

    #[test]
    fn rois_at_the_detected_boxes_reproduce_the_runtime_trajectories() {
        // The ground-truth-ROI path (inputs → batch → forward → trajectories → decode) with ROIs
        // placed at the runtime's own detections gives the runtime's trajectories (the network's,
        // without the decode stage's late radar fusion, which that path does not run).
        let Some((model, cfg, scene)) = shipped_model_and_a_short_scene() else { return };
        let device = liranet::model::device::device_for(cfg.device).unwrap();
        let mut net = liranet::model::weights::load(&model, &cfg, &device).unwrap();
        net.1.radar_acceleration_share = None;
        let mut checked = 0;
        replay_selected(&cfg, &model, &scene, None, RadarInput::AsRecorded, MapInput::AsRecorded, true, &ten_hz_after_warmup, &mut |p, _, _, out| {
            if checked > 0 || out.detections.is_empty() {
                return Ok(());
            }
            let fake: Vec<GtRecord> = out
                .detections
                .iter()
                .map(|d| GtRecord { id: 0, bbox: d.bbox, future: vec![], speed: 0.0, accel: 0.0, accel_history_mean: 0.0, moving: false, lidar_points: 1, distance: 0.0, history: vec![], roi_prediction: None, radar_speeds: Vec::new() })
                .collect();
            let preds = gt_roi_predictions(p, &net, &device, out.t_ref_us, &fake)?;
            for (d, pr) in out.detections.iter().zip(&preds) {
                for (w, q) in d.modes[0].waypoints.iter().zip(pr) {
                    assert!((w.x - q[0]).abs() < 1e-3 && (w.y - q[1]).abs() < 1e-3 && (w.sigma_x - q[2]).abs() < 1e-3, "{w:?} vs {q:?}");
                }
            }
            checked += preds.len();
            Ok(())
        })
        .unwrap();
        assert!(checked > 0, "no detection to check");
    }

    /// The late radar fusion as the runtime runs it: with the shipped model's share, every
    /// detection's forecast is the network-only forecast moved by `share · a · t²/2` along its
    /// heading (`kinematics::apply_acceleration`, a its radar acceleration); the boxes, scores
    /// and scales are the network-only run's; some detection has an acceleration and moves.
    #[test]
    fn late_fusion_moves_the_network_forecasts_by_the_share() {
        let Some((model, cfg, scene)) = shipped_model_and_a_short_scene() else { return };
        let (_, net_cfg) = liranet::model::weights::read_configs(&model).unwrap();
        let Some(share) = net_cfg.radar_acceleration_share else {
            eprintln!("skipped: the shipped model has no radar_acceleration_share");
            return;
        };
        let mut runs: Vec<Vec<liranet::decode::Detection>> = Vec::new();
        for network_only in [true, false] {
            let mut dets = Vec::new();
            replay_selected(&cfg, &model, &scene, None, RadarInput::AsRecorded, MapInput::AsRecorded, network_only, &ten_hz_after_warmup, &mut |_, _, _, out| {
                dets.extend(out.detections);
                Ok(())
            })
            .unwrap();
            runs.push(dets);
        }
        assert_eq!(runs[0].len(), runs[1].len());
        let mut moved = 0;
        for (plain, fused) in runs[0].iter().zip(&runs[1]) {
            assert_eq!((plain.bbox, plain.score, plain.radar_acceleration), (fused.bbox, fused.score, fused.radar_acceleration));
            let mut want = plain.clone();
            if let Some(a) = plain.radar_acceleration {
                liranet::decode::kinematics::apply_acceleration(&mut want, a, share);
            }
            assert_eq!(want.modes, fused.modes);
            moved += (want.modes != plain.modes) as usize;
        }
        assert!(moved > 0, "no forecast moved in {} detections", runs[0].len());
    }

    /// The runtime's radar acceleration against the simulator's labels (an independent truth):
    /// on a held-out scene, the matched moving vehicles that accelerate or brake at ≥ 1.5 m/s²
    /// mostly get a radar acceleration of the same sign along their heading (a sign or frame
    /// error, or the sweeps taken in the wrong order, would make it mostly the opposite), and on
    /// average of about the right size.
    #[test]
    fn radar_acceleration_follows_the_labels() {
        let Some((model, cfg, _)) = shipped_model_and_a_short_scene() else { return };
        let scene = Scene::simulate(&SceneConfig::new(5003, 8.0));
        let frames = collect_scene(&cfg, &model, &scene, CollectOptions::default()).unwrap();
        let (_, tps, _) = match_all(&frames, 0.5);
        let (mut agree, mut n, mut ratio) = (0usize, 0usize, Vec::new());
        for tp in &tps {
            let (g, d) = (&frames[tp.frame].gts[tp.gt], &frames[tp.frame].dets[tp.det]);
            let Some(a) = d.radar_acceleration else { continue };
            if !g.moving || g.accel.abs() < 1.5 {
                continue;
            }
            // Along the detection's heading: a flipped box reads the opposite sign.
            let a = a * (d.bbox.yaw - g.bbox.yaw).cos().signum();
            n += 1;
            agree += (a.signum() == g.accel.signum()) as usize;
            ratio.push(a / g.accel);
        }
        ratio.sort_by(f64::total_cmp);
        assert!(n >= 20, "only {n} accelerating vehicles with a radar acceleration");
        let median = ratio[ratio.len() / 2];
        eprintln!("{agree} of {n} agree in sign; median ratio to the label {median:.2}");
        assert!(agree as f64 >= 0.75 * n as f64, "{agree} of {n} agree in sign");
        assert!((0.5..2.0).contains(&median), "median ratio {median:.2}");
    }

    /// `MapInput::Withheld` (`liranet eval --no-map`): no run of the replay has a map and the
    /// network's map channels are zero; as recorded, every run has the scene's map (channels
    /// not all zero); and the outputs differ (the map is an input the network reads).
    #[test]
    fn a_withheld_map_reaches_no_run() {
        let Some((model, cfg, scene)) = shipped_model_and_a_short_scene() else { return };
        let mut seen: Vec<Vec<(bool, bool, Vec<(f64, f64)>)>> = Vec::new();
        for map in [MapInput::AsRecorded, MapInput::Withheld] {
            let mut runs = Vec::new();
            let decode = DecodeConfig { score_threshold: EVAL_SCORE_THRESHOLD, ..DecodeConfig::default() };
            replay_selected(&cfg, &model, &scene, Some(decode), RadarInput::AsRecorded, map, false, &ten_hz_after_warmup, &mut |p, _, _, out| {
                let inputs = p.inputs(out.t_ref_us).map_err(|e| e.to_string())?;
                let any_map = inputs.map.data.iter().any(|&v| v != 0.0);
                runs.push((out.info.map_present, any_map, out.detections.iter().map(|d| (d.bbox.x, d.score)).collect()));
                Ok(())
            })
            .unwrap();
            seen.push(runs);
        }
        let (with, without) = (&seen[0], &seen[1]);
        assert!(!with.is_empty() && with.len() == without.len(), "{} / {} runs", with.len(), without.len());
        assert!(with.iter().all(|r| r.0 && r.1), "a run without the scene's map while it was set");
        assert!(without.iter().all(|r| !r.0 && !r.1), "a run with a map while it was withheld");
        assert!(with.iter().zip(without).any(|(a, b)| a.2 != b.2), "the same detections with and without the map");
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
        assert_eq!(r.multi.calibration_actor, [1.0, 1.0]);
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
