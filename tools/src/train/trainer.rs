//! End-to-end training step: L = L_det + λ L_traj with L_det = focal + α · smooth L1 (paper
//! §3.5). Trajectories are trained on ROIs placed the way the header runs: at the ground-truth
//! boxes perturbed like detections (centre and heading jitter, a share of 180° flips — a flipped
//! box is a true positive under IoU), with the future waypoints re-expressed in that ROI's frame,
//! so the header learns to read the motion from the features instead of trusting the box heading.
//! The waypoint loss is the Laplace KL of the paper or β-NLL (Seitzer et al., 2022), per
//! waypoint — of the single hypothesis, or, with several modes (MTP, MultiPath), of the winning
//! mode plus the cross-entropy of the mode logits against the winner.

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use serde::{Deserialize, Serialize};

use liranet::Config as RuntimeConfig;
use liranet::model::input::{ModelInputs, batch};
use liranet::model::network::LiRaNet;
use liranet::model::roi::{GridExtent, Roi};

use super::losses::{beta_nll_laplace, focal_loss, laplace_kl, mode_cross_entropy, smooth_l1, winner_modes};
use super::targets::{DetGrid, FrameTargets, ObjectTarget, frame_targets};
use crate::sim::dataset::Sample;
use crate::sim::rng::Rng;

/// The waypoint regression loss.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum TrajLoss {
    /// KL(Laplace(truth, b_gt) ‖ Laplace(μ, b)) (paper §3.5, LaserNet-KL). Its gradient on μ is
    /// ≈ sign/b, so actors with large predicted scales (moving ones) get little of it.
    Kl {
        /// Ground-truth scale, m.
        b_gt: f32,
    },
    /// β-NLL of a Laplace: `sg(b)^β · (ln 2b + |d|/b)`; β = 1 gives every actor the same mean
    /// gradient (sign d) whatever its scale, β = 0.5 (the default, as Seitzer et al. advise)
    /// shrinks the KL's ~1/b imbalance to 1/√b; either still calibrates b (fixed point E|d|).
    BetaNll {
        /// β ∈ [0, 1]; 0 is the plain NLL.
        beta: f32,
    },
}

/// How the training ROIs are perturbed from the ground-truth boxes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoiJitter {
    /// Standard deviation of the centre offset per axis, m.
    pub centre_sigma_m: f64,
    /// Standard deviation of the heading error, rad.
    pub yaw_sigma_rad: f64,
    /// Share of ROIs turned by 180°.
    pub flip_share: f64,
}

impl RoiJitter {
    /// The recipe's default: about what the detector's boxes are off by.
    pub const DEFAULT: RoiJitter = RoiJitter { centre_sigma_m: 0.3, yaw_sigma_rad: 0.08, flip_share: 0.2 };
}

/// Loss weights and optimiser settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrainSettings {
    /// α: box regression weight.
    pub alpha: f32,
    /// λ: trajectory weight.
    pub lambda: f32,
    /// Waypoint loss.
    pub traj_loss: TrajLoss,
    /// ROI perturbation (None: ROIs exactly at the ground-truth boxes, teacher forcing).
    pub roi_jitter: Option<RoiJitter>,
    /// Learning rate.
    pub lr: f64,
    /// Share of training samples whose map raster is zeroed, as a run without a map gets it
    /// (the runtime's `NO_MAP` case), so that forecasts do not need the map to read motion
    /// (absent in older recipes: none). Drawn per sample from a stream of its own
    /// ([`super::distributed::global_batch`]): the other draws of a step do not change with it.
    #[serde(default)]
    pub map_dropout: f64,
}

impl TrainSettings {
    /// The first recipes' settings (KL with b_gt 0.2 m, ROIs at the true boxes).
    pub fn legacy() -> Self {
        TrainSettings { alpha: 1.0, lambda: 0.5, traj_loss: TrajLoss::Kl { b_gt: 0.2 }, roi_jitter: None, lr: 4e-4, map_dropout: 0.0 }
    }
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings { alpha: 1.0, lambda: 0.5, traj_loss: TrajLoss::BetaNll { beta: 0.5 }, roi_jitter: Some(RoiJitter::DEFAULT), lr: 4e-4, map_dropout: 0.0 }
    }
}

/// The loss parts of one step.
#[derive(Debug, Clone, Copy, Default)]
pub struct LossParts {
    /// Focal classification loss per positive.
    pub cls: f32,
    /// Box regression loss per positive.
    pub reg: f32,
    /// Trajectory loss per positive (the winning mode's, with several modes): the KL, or for
    /// β-NLL the plain Laplace NLL (the β-weighted value is not a minimised objective).
    pub traj: f32,
    /// Mode cross-entropy per positive (0 with one mode).
    pub modes: f32,
    /// Weighted total of the parts above (what training minimises, up to the β weights).
    pub total: f32,
}

/// A target's future (actor frame at the true box: x along its heading, from its centre)
/// re-expressed in the frame of `roi` — the waypoints the header must output on that crop.
/// `bbox` is the true box (x, y, yaw, …) in the reference frame.
pub fn reexpress(bbox: &[f64; 5], future: &[Option<[f32; 2]>], roi: &Roi) -> Vec<Option<[f32; 2]>> {
    let (ct, st) = (bbox[2].cos(), bbox[2].sin());
    let (cr, sr) = (roi.yaw.cos(), roi.yaw.sin());
    future
        .iter()
        .map(|f| {
            f.map(|p| {
                let (u, v) = (p[0] as f64, p[1] as f64);
                // Reference frame point, then into the ROI frame.
                let (x, y) = (bbox[0] + ct * u - st * v - roi.x, bbox[1] + st * u + ct * v - roi.y);
                [(cr * x + sr * y) as f32, (-sr * x + cr * y) as f32]
            })
        })
        .collect()
}

/// The training ROI of each target (batch `bi`) and its re-expressed future: at the true box,
/// or perturbed by `jitter` with draws from `rng`.
pub fn training_rois(targets: &[FrameTargets], jitter: Option<&RoiJitter>, rng: &mut Rng) -> Vec<(Roi, Vec<Option<[f32; 2]>>)> {
    let mut out = Vec::new();
    for (bi, t) in targets.iter().enumerate() {
        for o in &t.objects {
            out.push(roi_for(bi, o, jitter, rng));
        }
    }
    out
}

fn roi_for(bi: usize, o: &ObjectTarget, jitter: Option<&RoiJitter>, rng: &mut Rng) -> (Roi, Vec<Option<[f32; 2]>>) {
    let exact = Roi { batch: bi, x: o.bbox[0], y: o.bbox[1], yaw: o.bbox[2] };
    let Some(j) = jitter else {
        return (exact, o.future.clone());
    };
    let flip = if rng.chance(j.flip_share) { std::f64::consts::PI } else { 0.0 };
    let roi = Roi { batch: bi, x: o.bbox[0] + rng.gauss(j.centre_sigma_m), y: o.bbox[1] + rng.gauss(j.centre_sigma_m), yaw: o.bbox[2] + rng.gauss(j.yaw_sigma_rad) + flip };
    let f = reexpress(&o.bbox, &o.future, &roi);
    (roi, f)
}

/// The detection grid (backbone resolution, stride 2 of the lidar grid).
pub fn det_grid(cfg: &RuntimeConfig) -> DetGrid {
    let d = cfg.dims();
    DetGrid { x_min: cfg.lidar.x_min, y_min: cfg.lidar.y_min, res: 2.0 * cfg.lidar.resolution_m, height: d.height.div_ceil(2), width: d.width.div_ceil(2) }
}

/// The backbone grid's metric extent.
pub fn extent(cfg: &RuntimeConfig) -> GridExtent {
    let g = det_grid(cfg);
    GridExtent { x_min: g.x_min, x_max: g.x_min + g.width as f64 * g.res, y_min: g.y_min, y_max: g.y_min + g.height as f64 * g.res }
}

/// Loss of `net` on `samples` (forward only; call `.backward()` on the result to train).
pub fn loss(net: &LiRaNet, cfg: &RuntimeConfig, samples: &[&Sample], settings: &TrainSettings, rng: &mut Rng, device: &Device) -> (Tensor<1>, LossParts) {
    let grid = det_grid(cfg);
    let targets: Vec<FrameTargets> = samples.iter().map(|s| frame_targets(&s.labels, &grid)).collect();
    let inputs = batch(&samples.iter().map(|s| &s.inputs).collect::<Vec<_>>(), device);
    loss_on(net, cfg, inputs, &targets, settings, rng, device)
}

/// Loss of `net` on a prepared batch and its targets; `rng` draws the ROI perturbations.
pub fn loss_on(net: &LiRaNet, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], settings: &TrainSettings, rng: &mut Rng, device: &Device) -> (Tensor<1>, LossParts) {
    let placed = training_rois(targets, settings.roi_jitter.as_ref(), rng);
    loss_placed(net, cfg, inputs, targets, placed, positives(targets).max(1) as f32, settings, device)
}

/// The number of positives (training targets) of a batch.
pub fn positives(targets: &[FrameTargets]) -> usize {
    targets.iter().map(|t| t.objects.len()).sum()
}

/// Loss of `net` on a prepared batch whose training ROIs are already placed (`placed`, one per
/// target in batch order, as [`training_rois`] makes them), every part divided by `norm`.
/// With `norm` the batch's own positive count this is [`loss_on`]; a data-parallel worker on a
/// shard of a global batch passes the global batch's count, so that the shards' losses — and
/// their gradients, which burn's all-reduce sums — add up to the global batch's
/// (see [`super::distributed`]).
#[allow(clippy::too_many_arguments)]
pub fn loss_placed(net: &LiRaNet, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], placed: Vec<(Roi, Vec<Option<[f32; 2]>>)>, norm: f32, settings: &TrainSettings, device: &Device) -> (Tensor<1>, LossParts) {
    let (det, feats) = net.forward(inputs.lidar, inputs.radar.as_ref(), inputs.map);
    let [b, _, h, w] = det.dims();
    let cls_t: Vec<f32> = targets.iter().flat_map(|t| t.cls.iter().copied()).collect();
    let cls_t = Tensor::<3>::from_data(TensorData::new(cls_t, [b, h, w]), device);
    let logits = det.clone().slice([0..b, 0..1, 0..h, 0..w]).reshape([b, h, w]);
    let npos = positives(targets);
    assert_eq!(placed.len(), npos, "one placed ROI per target");
    let l_cls = focal_loss(logits, cls_t, 0.25, 2.0).div_scalar(norm);
    let mut total = l_cls.clone();
    let mut parts = LossParts { cls: l_cls.clone().into_scalar::<f32>(), ..Default::default() };
    if npos > 0 {
        // Rows of positive cells in [B·H·W, 6].
        let rows: Vec<i64> = targets.iter().enumerate().flat_map(|(bi, t)| t.objects.iter().map(move |o| (bi * h * w + o.cell) as i64)).collect();
        let reg_t: Vec<f32> = targets.iter().flat_map(|t| t.objects.iter().flat_map(|o| o.reg)).collect();
        let reg = det.slice([0..b, 1..7, 0..h, 0..w]).permute([0, 2, 3, 1]).reshape([b * h * w, 6]);
        let reg = reg.select(0, Tensor::<1, Int>::from_data(TensorData::new(rows, [npos]), device));
        let reg_t = Tensor::<2>::from_data(TensorData::new(reg_t, [npos, 6]), device);
        let l_reg = smooth_l1(reg, reg_t, 1.0).div_scalar(norm);
        // Trajectories on ROIs placed like detections, futures in each ROI's frame.
        let rois: Vec<Roi> = placed.iter().map(|(r, _)| *r).collect();
        let tw = cfg.waypoints();
        let out = net.trajectories(feats, extent(cfg), &rois);
        let mut gt = Vec::with_capacity(npos * tw * 2);
        let mut valid = Vec::with_capacity(npos * tw * 2);
        for (_, future) in &placed {
            for k in 0..tw {
                let f = future.get(k).copied().flatten();
                let p = f.unwrap_or([0.0, 0.0]);
                gt.extend_from_slice(&p);
                let v = if f.is_some() { 1.0 } else { 0.0 };
                valid.extend_from_slice(&[v, v]);
            }
        }
        let gt = Tensor::<3>::from_data(TensorData::new(gt, [npos, tw, 2]), device);
        let valid = Tensor::<3>::from_data(TensorData::new(valid, [npos, tw, 2]), device);
        // Winner takes all over the modes (MTP: the predicted mode closest to the truth;
        // MultiPath: the closest anchor), regression on the winner, cross-entropy on the logits.
        let modes = net.modes();
        let (wp, l_ce) = if modes == 1 {
            (out.waypoints.slice([0..npos, 0..1, 0..tw, 0..4]).reshape([npos, tw, 4]), None)
        } else {
            let host = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap_or_default();
            let gt_h = gt.clone().into_data().try_to_vec::<f32>().unwrap_or_default();
            let valid_h: Vec<f32> = valid.clone().into_data().try_to_vec::<f32>().unwrap_or_default().iter().step_by(2).copied().collect();
            let winners = match net.anchors() {
                Some(a) => winner_modes(&a.into_data().try_to_vec::<f32>().unwrap_or_default(), false, npos, modes, tw, &gt_h, &valid_h),
                None => winner_modes(&host(out.waypoints.clone().slice([0..npos, 0..modes, 0..tw, 0..2])), true, npos, modes, tw, &gt_h, &valid_h),
            };
            let rows: Vec<i64> = winners.iter().enumerate().map(|(i, &w)| (i * modes + w) as i64).collect();
            let wp = out.waypoints.reshape([npos * modes, tw, 4]).select(0, Tensor::<1, Int>::from_data(TensorData::new(rows, [npos]), device));
            (wp, Some(mode_cross_entropy(out.mode_logits, &winners).div_scalar(norm)))
        };
        let mu = wp.clone().slice([0..npos, 0..tw, 0..2]);
        let log_b = wp.slice([0..npos, 0..tw, 2..4]).clamp(-5.0, 5.0);
        let l_traj = match settings.traj_loss {
            TrajLoss::Kl { b_gt } => {
                // Invalid waypoints: replace prediction by the truth so their KL term is a constant.
                let mu = mu.clone() * valid.clone() + gt.clone() * valid.clone().neg().add_scalar(1.0);
                let log_b = log_b.clone() * valid.clone() + valid.neg().add_scalar(1.0).mul_scalar(b_gt.ln());
                laplace_kl(mu, log_b, gt, b_gt)
            }
            TrajLoss::BetaNll { beta } => {
                // The β-weighted value is not itself minimised (its weights are stopped); report
                // the plain NLL, which is.
                parts.traj = beta_nll_laplace(mu.clone().detach(), log_b.clone().detach(), gt.clone(), valid.clone(), 0.0).div_scalar(norm).into_scalar::<f32>();
                beta_nll_laplace(mu, log_b, gt, valid, beta)
            }
        }
        .div_scalar(norm);
        parts.reg = l_reg.clone().into_scalar::<f32>();
        if let TrajLoss::Kl { .. } = settings.traj_loss {
            parts.traj = l_traj.clone().into_scalar::<f32>();
        }
        let l_traj = match l_ce {
            Some(ce) => {
                parts.modes = ce.clone().into_scalar::<f32>();
                l_traj + ce
            }
            None => l_traj,
        };
        total = total + l_reg.mul_scalar(settings.alpha) + l_traj.mul_scalar(settings.lambda);
    }
    parts.total = parts.cls + settings.alpha * parts.reg + settings.lambda * (parts.traj + parts.modes);
    (total, parts)
}

/// Adam over the network.
pub type NetOptimizer = ModuleOptimizer;

/// A fresh Adam optimiser.
pub fn optimizer() -> NetOptimizer {
    AdamConfig::new().init()
}

/// One optimisation step on a prepared batch.
#[allow(clippy::too_many_arguments)]
pub fn step_on(net: LiRaNet, optim: &mut NetOptimizer, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], settings: &TrainSettings, lr: f64, rng: &mut Rng, device: &Device) -> (LiRaNet, LossParts) {
    let (l, parts) = loss_on(&net, cfg, inputs, targets, settings, rng, device);
    let grads = GradientsParams::from_grads(l.backward(), &net);
    (optim.step(lr, net, grads), parts)
}

/// One optimisation step on a prepared batch with its ROIs placed and its loss divided by `norm`
/// ([`loss_placed`]); a data-parallel worker's step on its shard.
#[allow(clippy::too_many_arguments)]
pub fn step_placed(net: LiRaNet, optim: &mut NetOptimizer, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], placed: Vec<(Roi, Vec<Option<[f32; 2]>>)>, norm: f32, settings: &TrainSettings, lr: f64, device: &Device) -> (LiRaNet, LossParts) {
    let (l, parts) = loss_placed(&net, cfg, inputs, targets, placed, norm, settings, device);
    let grads = GradientsParams::from_grads(l.backward(), &net);
    (optim.step(lr, net, grads), parts)
}

/// One optimisation step on `samples`; returns the updated network and the loss parts.
pub fn step(net: LiRaNet, optim: &mut NetOptimizer, cfg: &RuntimeConfig, samples: &[&Sample], settings: &TrainSettings, rng: &mut Rng, device: &Device) -> (LiRaNet, LossParts) {
    let (l, parts) = loss(&net, cfg, samples, settings, rng, device);
    let grads = GradientsParams::from_grads(l.backward(), &net);
    (optim.step(settings.lr, net, grads), parts)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sim::dataset::samples;
    use liranet::model::network::{LiRaNetConfig, TrajectoryFormulation};
    use crate::sim::scene::{Scene, SceneConfig};

    /// A tiny runtime config: 24 m square at 0.4 m, 2 lidar sweeps × 3 z bins, 2 radar sweeps.
    pub(crate) fn tiny() -> RuntimeConfig {
        let mut c = RuntimeConfig::compact();
        (c.lidar.x_min, c.lidar.x_max, c.lidar.y_min, c.lidar.y_max) = (-12.0, 12.0, -12.0, 12.0);
        c.lidar.z_resolution_m = 2.0;
        c.lidar.sweeps = 2;
        c.radar.sweeps = 2;
        c.radar.history_s = 0.2;
        c
    }

    /// Trains a tiny network `steps` steps on two frames; (first, last) loss parts and the net.
    fn train_tiny(formulation: TrajectoryFormulation, modes: usize, steps: usize, jitter: Option<RoiJitter>) -> (LossParts, LossParts, LiRaNet) {
        let cfg = tiny();
        let scene = Scene::simulate(&SceneConfig::new(crate::train::busy_seed(&cfg, 3.0, 10, 2), 3.0));
        let data = samples(&scene, &cfg, 0.5, 10).unwrap();
        let with_objects: Vec<&Sample> = data.iter().filter(|s| !frame_targets(&s.labels, &det_grid(&cfg)).objects.is_empty()).collect();
        assert!(with_objects.len() >= 2, "need frames with vehicles near the ego");
        let batch: Vec<&Sample> = with_objects.into_iter().take(2).collect();
        let device = Device::flex().autodiff();
        device.seed(1);
        let mut ncfg = LiRaNetConfig::for_runtime(&cfg).with_modes(modes).with_trajectory(Some(formulation));
        ncfg.lidar_stem = [8, 8, 8];
        ncfg.blocks = [8, 8, 8];
        ncfg.branch = 4;
        ncfg.features = 8;
        ncfg.roi_samples = 8;
        let mut net = ncfg.init(&device);
        if formulation == TrajectoryFormulation::Multipath {
            let futures: Vec<Vec<f32>> = batch.iter().flat_map(|s| frame_targets(&s.labels, &det_grid(&cfg)).objects).map(|o| o.future.iter().flat_map(|f| f.unwrap_or([0.0, 0.0])).collect()).collect();
            let anchors = crate::train::anchors::kmeans(&futures, modes, 20, 1);
            let flat: Vec<f32> = anchors.into_iter().flatten().collect();
            assert!(net.set_anchors(Tensor::<1>::from_floats(flat.as_slice(), &device).reshape([modes, cfg.waypoints(), 2])));
        }
        let mut optim = optimizer();
        let settings = TrainSettings { lr: 2e-3, roi_jitter: jitter, ..TrainSettings::default() };
        let mut rng = Rng::new(1, 2);
        let mut first = None;
        let mut last = LossParts::default();
        for _ in 0..steps {
            let (n, parts) = step(net, &mut optim, &cfg, &batch, &settings, &mut rng, &device);
            net = n;
            first.get_or_insert(parts);
            last = parts;
        }
        (first.unwrap(), last, net)
    }

    fn target(bbox: [f64; 5], future: Vec<Option<[f32; 2]>>) -> FrameTargets {
        FrameTargets { cls: vec![], objects: vec![ObjectTarget { label: 0, cell: 0, bbox, reg: [0.0; 6], future, moving: true }] }
    }

    #[test]
    fn a_flipped_roi_sees_the_negated_future_and_a_shifted_one_the_offset_future() {
        // A car at (10, −4) heading 30°, driving 5 m then 10 m straight ahead and drifting 1 m left.
        let bbox = [10.0, -4.0, 30f64.to_radians(), 4.5, 1.9];
        let future = vec![Some([5.0, 0.0]), Some([10.0, 1.0]), None];
        // Same centre, heading + 180°: every waypoint is the negated original.
        let flipped = Roi { batch: 0, x: 10.0, y: -4.0, yaw: bbox[2] + std::f64::consts::PI };
        let f = reexpress(&bbox, &future, &flipped);
        assert_eq!(f[2], None);
        for (a, b) in f.iter().zip(&future).take(2) {
            let (a, b) = (a.unwrap(), b.unwrap());
            assert!((a[0] + b[0]).abs() < 1e-5 && (a[1] + b[1]).abs() < 1e-5, "{a:?} vs −{b:?}");
        }
        // Same heading, centre 1 m further along the heading: waypoints 1 m shorter in x.
        let ahead = Roi { batch: 0, x: 10.0 + bbox[2].cos(), y: -4.0 + bbox[2].sin(), yaw: bbox[2] };
        let f = reexpress(&bbox, &future, &ahead);
        assert!((f[0].unwrap()[0] - 4.0).abs() < 1e-5 && f[0].unwrap()[1].abs() < 1e-5);
        assert!((f[1].unwrap()[0] - 9.0).abs() < 1e-5 && (f[1].unwrap()[1] - 1.0).abs() < 1e-5);
        // Heading 90° more: forward motion appears as motion to the right (−y).
        let turned = Roi { batch: 0, x: 10.0, y: -4.0, yaw: bbox[2] + std::f64::consts::FRAC_PI_2 };
        let f = reexpress(&bbox, &future, &turned);
        assert!((f[0].unwrap()[0]).abs() < 1e-5 && (f[0].unwrap()[1] + 5.0).abs() < 1e-5);
    }

    #[test]
    fn training_rois_follow_the_jitter_settings() {
        let t = vec![target([3.0, 2.0, 0.5, 4.0, 2.0], vec![Some([4.0, 0.0])])];
        let mut rng = Rng::new(9, 9);
        // No jitter: the ROI is the true box and the future unchanged.
        let exact = training_rois(&t, None, &mut rng);
        assert_eq!(exact[0].0, Roi { batch: 0, x: 3.0, y: 2.0, yaw: 0.5 });
        assert_eq!(exact[0].1, vec![Some([4.0, 0.0])]);
        // Flips only (no noise): about flip_share of the ROIs point backwards and see x = −4.
        let j = RoiJitter { centre_sigma_m: 0.0, yaw_sigma_rad: 0.0, flip_share: 0.25 };
        let n = 4000;
        let flips = (0..n)
            .filter(|_| {
                let (roi, f) = training_rois(&t, Some(&j), &mut rng).remove(0);
                let flipped = (roi.yaw - 0.5 - std::f64::consts::PI).abs() < 1e-12;
                assert!(flipped || (roi.yaw - 0.5).abs() < 1e-12);
                let x = f[0].unwrap()[0];
                assert!((x - if flipped { -4.0 } else { 4.0 }).abs() < 1e-5);
                flipped
            })
            .count();
        let share = flips as f64 / n as f64;
        assert!((share - 0.25).abs() < 0.03, "flip share {share}");
        // Centre noise: the spread of the ROI centre matches sigma.
        let j = RoiJitter { centre_sigma_m: 0.3, yaw_sigma_rad: 0.0, flip_share: 0.0 };
        let xs: Vec<f64> = (0..n).map(|_| training_rois(&t, Some(&j), &mut rng)[0].0.x - 3.0).collect();
        let sd = (xs.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        assert!((sd - 0.3).abs() < 0.02, "centre sd {sd}");
    }

    #[test]
    fn a_few_dozen_steps_lower_the_loss() {
        let (first, last, _) = train_tiny(TrajectoryFormulation::Single, 1, 30, Some(RoiJitter::DEFAULT));
        println!("loss {first:?} → {last:?}");
        assert_eq!((first.modes, last.modes), (0.0, 0.0));
        assert!(last.total < 0.7 * first.total, "loss {:.3} → {:.3} ({first:?} → {last:?})", first.total, last.total);
    }

    #[test]
    fn multi_hypothesis_training_lowers_trajectory_and_mode_losses_and_keeps_the_anchors() {
        // Mode cross-entropy starts near ln 4 (uniform over four modes) and must fall, as must
        // the winner's loss; MultiPath's anchors are fixed, not trained. ROIs at the true boxes:
        // with random flips the winning mode of a target changes from step to step.
        for formulation in [TrajectoryFormulation::Mtp, TrajectoryFormulation::Multipath] {
            let (first, last, net) = train_tiny(formulation, 4, 25, None);
            println!("{formulation:?}: {first:?} → {last:?}");
            assert!(first.modes > 0.5 * 4f32.ln() && first.modes < 2.0 * 4f32.ln(), "{formulation:?} initial CE {}", first.modes);
            assert!(last.modes < 0.8 * first.modes, "{formulation:?} CE {} → {}", first.modes, last.modes);
            assert!(last.traj < 0.8 * first.traj, "{formulation:?} winner loss {} → {}", first.traj, last.traj);
            match formulation {
                TrajectoryFormulation::Multipath => {
                    let a = net.anchors().expect("MultiPath keeps its anchors").into_data().try_to_vec::<f32>().unwrap();
                    assert!(a.iter().any(|v| v.abs() > 0.1), "anchors were set from the futures");
                    let (_, _, again) = train_tiny(formulation, 4, 1, None);
                    assert_eq!(a, again.anchors().unwrap().into_data().try_to_vec::<f32>().unwrap(), "anchors unchanged by 25 steps");
                }
                _ => assert!(net.anchors().is_none()),
            }
        }
    }
}
