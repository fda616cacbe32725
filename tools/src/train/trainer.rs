//! End-to-end training step: L = L_det + λ L_traj with L_det = focal + α · smooth L1 (paper
//! §3.5); trajectories are trained on ROIs at the ground-truth boxes (teacher forcing) with the
//! Laplace KL per waypoint — of the single hypothesis, or, with several modes (MTP, MultiPath),
//! of the winning mode plus the cross-entropy of the mode logits against the winner.

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;

use liranet::Config as RuntimeConfig;
use liranet::model::input::{ModelInputs, batch};
use liranet::model::network::LiRaNet;
use liranet::model::roi::{GridExtent, Roi};

use super::losses::{focal_loss, laplace_kl, mode_cross_entropy, smooth_l1, winner_modes};
use super::targets::{DetGrid, FrameTargets, frame_targets};
use crate::sim::dataset::Sample;

/// Loss weights and optimiser settings.
#[derive(Debug, Clone, Copy)]
pub struct TrainSettings {
    /// α: box regression weight.
    pub alpha: f32,
    /// λ: trajectory weight.
    pub lambda: f32,
    /// Ground-truth Laplace scale for the KL, m.
    pub b_gt: f32,
    /// Learning rate.
    pub lr: f64,
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings { alpha: 1.0, lambda: 0.5, b_gt: 0.2, lr: 4e-4 }
    }
}

/// The loss parts of one step.
#[derive(Debug, Clone, Copy, Default)]
pub struct LossParts {
    /// Focal classification loss per positive.
    pub cls: f32,
    /// Box regression loss per positive.
    pub reg: f32,
    /// Trajectory KL per positive (the winning mode's, with several modes).
    pub traj: f32,
    /// Mode cross-entropy per positive (0 with one mode).
    pub modes: f32,
    /// Weighted total.
    pub total: f32,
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
pub fn loss(net: &LiRaNet, cfg: &RuntimeConfig, samples: &[&Sample], settings: &TrainSettings, device: &Device) -> (Tensor<1>, LossParts) {
    let grid = det_grid(cfg);
    let targets: Vec<FrameTargets> = samples.iter().map(|s| frame_targets(&s.labels, &grid)).collect();
    let inputs = batch(&samples.iter().map(|s| &s.inputs).collect::<Vec<_>>(), device);
    loss_on(net, cfg, inputs, &targets, settings, device)
}

/// Loss of `net` on a prepared batch and its targets.
pub fn loss_on(net: &LiRaNet, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], settings: &TrainSettings, device: &Device) -> (Tensor<1>, LossParts) {
    let (det, feats) = net.forward(inputs.lidar, inputs.radar.as_ref(), inputs.map);
    let [b, _, h, w] = det.dims();
    let cls_t: Vec<f32> = targets.iter().flat_map(|t| t.cls.iter().copied()).collect();
    let cls_t = Tensor::<3>::from_data(TensorData::new(cls_t, [b, h, w]), device);
    let logits = det.clone().slice([0..b, 0..1, 0..h, 0..w]).reshape([b, h, w]);
    let npos: usize = targets.iter().map(|t| t.objects.len()).sum();
    let norm = npos.max(1) as f32;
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
        // Trajectories on ROIs at the ground-truth boxes.
        let rois: Vec<Roi> = targets.iter().enumerate().flat_map(|(bi, t)| t.objects.iter().map(move |o| Roi { batch: bi, x: o.bbox[0], y: o.bbox[1], yaw: o.bbox[2] })).collect();
        let tw = cfg.waypoints();
        let out = net.trajectories(feats, extent(cfg), &rois);
        let mut gt = Vec::with_capacity(npos * tw * 2);
        let mut valid = Vec::with_capacity(npos * tw * 2);
        for t in targets {
            for o in &t.objects {
                for k in 0..tw {
                    let f = o.future.get(k).copied().flatten();
                    let p = f.unwrap_or([0.0, 0.0]);
                    gt.extend_from_slice(&p);
                    let v = if f.is_some() { 1.0 } else { 0.0 };
                    valid.extend_from_slice(&[v, v]);
                }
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
        // Invalid waypoints: replace prediction by the truth so their KL term is a constant.
        let mu = mu.clone() * valid.clone() + gt.clone() * valid.clone().neg().add_scalar(1.0);
        let log_b = log_b.clone() * valid.clone() + valid.neg().add_scalar(1.0).mul_scalar(settings.b_gt.ln());
        let l_traj = laplace_kl(mu, log_b, gt, settings.b_gt).div_scalar(norm);
        parts.reg = l_reg.clone().into_scalar::<f32>();
        parts.traj = l_traj.clone().into_scalar::<f32>();
        let l_traj = match l_ce {
            Some(ce) => {
                parts.modes = ce.clone().into_scalar::<f32>();
                l_traj + ce
            }
            None => l_traj,
        };
        total = total + l_reg.mul_scalar(settings.alpha) + l_traj.mul_scalar(settings.lambda);
    }
    parts.total = total.clone().into_scalar::<f32>();
    (total, parts)
}

/// Adam over the network.
pub type NetOptimizer = ModuleOptimizer;

/// A fresh Adam optimiser.
pub fn optimizer() -> NetOptimizer {
    AdamConfig::new().init()
}

/// One optimisation step on a prepared batch.
pub fn step_on(net: LiRaNet, optim: &mut NetOptimizer, cfg: &RuntimeConfig, inputs: ModelInputs, targets: &[FrameTargets], settings: &TrainSettings, lr: f64, device: &Device) -> (LiRaNet, LossParts) {
    let (l, parts) = loss_on(&net, cfg, inputs, targets, settings, device);
    let grads = GradientsParams::from_grads(l.backward(), &net);
    (optim.step(lr, net, grads), parts)
}

/// One optimisation step on `samples`; returns the updated network and the loss parts.
pub fn step(net: LiRaNet, optim: &mut NetOptimizer, cfg: &RuntimeConfig, samples: &[&Sample], settings: &TrainSettings, device: &Device) -> (LiRaNet, LossParts) {
    let (l, parts) = loss(&net, cfg, samples, settings, device);
    let grads = GradientsParams::from_grads(l.backward(), &net);
    (optim.step(settings.lr, net, grads), parts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::dataset::samples;
    use liranet::model::network::{LiRaNetConfig, TrajectoryFormulation};
    use crate::sim::scene::{Scene, SceneConfig};

    /// A tiny runtime config: 24 m square at 0.4 m, 2 lidar sweeps × 3 z bins, 2 radar sweeps.
    fn tiny() -> RuntimeConfig {
        let mut c = RuntimeConfig::compact();
        (c.lidar.x_min, c.lidar.x_max, c.lidar.y_min, c.lidar.y_max) = (-12.0, 12.0, -12.0, 12.0);
        c.lidar.z_resolution_m = 2.0;
        c.lidar.sweeps = 2;
        c.radar.sweeps = 2;
        c.radar.history_s = 0.2;
        c
    }

    /// Trains a tiny network `steps` steps on two frames; (first, last) loss parts and the net.
    fn train_tiny(formulation: TrajectoryFormulation, modes: usize, steps: usize) -> (LossParts, LossParts, LiRaNet) {
        let cfg = tiny();
        let scene = Scene::simulate(&SceneConfig::new(4, 3.0));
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
        let settings = TrainSettings { lr: 2e-3, ..TrainSettings::default() };
        let mut first = None;
        let mut last = LossParts::default();
        for _ in 0..steps {
            let (n, parts) = step(net, &mut optim, &cfg, &batch, &settings, &device);
            net = n;
            first.get_or_insert(parts);
            last = parts;
        }
        (first.unwrap(), last, net)
    }

    #[test]
    fn a_few_dozen_steps_lower_the_loss() {
        let (first, last, _) = train_tiny(TrajectoryFormulation::Single, 1, 30);
        println!("loss {first:?} → {last:?}");
        assert_eq!((first.modes, last.modes), (0.0, 0.0));
        assert!(last.total < 0.7 * first.total, "loss {:.3} → {:.3} ({first:?} → {last:?})", first.total, last.total);
    }

    #[test]
    fn multi_hypothesis_training_lowers_trajectory_and_mode_losses_and_keeps_the_anchors() {
        // Mode cross-entropy starts near ln 4 (uniform over four modes) and must fall, as must
        // the winner's KL; MultiPath's anchors are fixed, not trained.
        for formulation in [TrajectoryFormulation::Mtp, TrajectoryFormulation::Multipath] {
            let (first, last, net) = train_tiny(formulation, 4, 25);
            println!("{formulation:?}: {first:?} → {last:?}");
            assert!(first.modes > 0.5 * 4f32.ln() && first.modes < 2.0 * 4f32.ln(), "{formulation:?} initial CE {}", first.modes);
            assert!(last.modes < 0.8 * first.modes, "{formulation:?} CE {} → {}", first.modes, last.modes);
            assert!(last.traj < 0.8 * first.traj, "{formulation:?} KL {} → {}", first.traj, last.traj);
            match formulation {
                TrajectoryFormulation::Multipath => {
                    let a = net.anchors().expect("MultiPath keeps its anchors").into_data().try_to_vec::<f32>().unwrap();
                    assert!(a.iter().any(|v| v.abs() > 0.1), "anchors were set from the futures");
                    let (_, _, again) = train_tiny(formulation, 4, 1);
                    assert_eq!(a, again.anchors().unwrap().into_data().try_to_vec::<f32>().unwrap(), "anchors unchanged by 25 steps");
                }
                _ => assert!(net.anchors().is_none()),
            }
        }
    }
}
