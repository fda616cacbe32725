//! The trained-model sanity check: on held-out seeds, AP at IoU 0.5 and 0.7 of the model's
//! detections, and the FDE at the horizon of its trajectories (most probable mode) against a
//! constant-velocity extrapolation of the same detections (tracked run to run by nearest
//! neighbour within 3 m; velocity over up to 0.5 s of track), over true positives that have both.

use liranet::Config;
use liranet::decode::BevBox;

use super::metrics::{average_precision, match_frame};
use super::protocol::ground_truth;
use crate::sim::scene::{Scene, SceneConfig};

/// Sanity metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct Sanity {
    /// Frames evaluated.
    pub frames: usize,
    /// Ground-truth vehicles (≥ 1 lidar point, inside the grid).
    pub ground_truth: usize,
    /// AP at IoU 0.5.
    pub ap50: f64,
    /// AP at IoU 0.7.
    pub ap70: f64,
    /// True positives at IoU 0.5 with a full future and a velocity estimate.
    pub fde_pairs: usize,
    /// Mean FDE of the model, m.
    pub fde_model: f64,
    /// Mean FDE of constant velocity from the model's own detections, m.
    pub fde_cv: f64,
    /// The same two on moving vehicles only.
    pub fde_model_moving: f64,
    /// See `fde_model_moving`.
    pub fde_cv_moving: f64,
    /// Moving pairs.
    pub moving_pairs: usize,
}

/// Evaluates `model` on `seeds` (scenes of `seconds`) at 10 Hz after the history warm-up.
pub fn evaluate(cfg: &Config, model: &std::path::Path, seeds: &[u64], seconds: f64, progress: &mut dyn FnMut(usize)) -> Result<Sanity, String> {
    let mut scored50 = Vec::new();
    let mut scored70 = Vec::new();
    let (mut ngt, mut frames) = (0usize, 0usize);
    let (mut fm, mut fc, mut n, mut fmm, mut fcm, mut nm) = (0.0, 0.0, 0usize, 0.0, 0.0, 0usize);
    let horizon = cfg.prediction.horizon_s;
    let steps = cfg.waypoints();
    for (si, &seed) in seeds.iter().enumerate() {
        let scene = Scene::simulate(&SceneConfig::new(seed, seconds));
        // Tracks for the constant-velocity baseline: per previous detection its world position
        // history (time, position), extended by nearest-neighbour association run to run.
        let mut prev: Option<(Vec<[f64; 2]>, Vec<Vec<(i64, [f64; 2])>>)> = None;
        super::protocol::replay_frames(cfg, model, &scene, None, &mut |l, out| {
            frames += 1;
            // Ground truth as the protocol defines it: its boxes, and its 3 s future with the moving flag.
            let records = ground_truth(cfg, l);
            let gts: Vec<BevBox> = records.iter().map(|g| g.bbox).collect();
            let gt_future: Vec<(Option<[f64; 2]>, bool)> = records.iter().map(|g| (g.future.get(steps - 1).copied().flatten(), g.moving)).collect();
            ngt += gts.len();
            let dets: Vec<(BevBox, f64)> = out.detections.iter().map(|d| (d.bbox, d.score)).collect();
            let m50 = match_frame(&dets, &gts, 0.5);
            let m70 = match_frame(&dets, &gts, 0.7);
            for (k, d) in dets.iter().enumerate() {
                scored50.push((d.1, m50[k].is_some()));
                scored70.push((d.1, m70[k].is_some()));
            }
            // World positions of this run's detections, for the next run's velocity estimates.
            let world: Vec<[f64; 2]> = dets.iter().map(|(b, _)| l.ego_to_world([b.x, b.y])).collect();
            // Associate with the previous run (nearest within 3 m) and extend the tracks.
            let mut tracks: Vec<Vec<(i64, [f64; 2])>> = Vec::with_capacity(world.len());
            for w in &world {
                let hist = prev.as_ref().and_then(|(pw, ph)| {
                    pw.iter()
                        .enumerate()
                        .filter(|(_, q)| (q[0] - w[0]).hypot(q[1] - w[1]) < 3.0)
                        .min_by(|a, b| (a.1[0] - w[0]).hypot(a.1[1] - w[1]).partial_cmp(&(b.1[0] - w[0]).hypot(b.1[1] - w[1])).unwrap())
                        .map(|(j, _)| ph[j].clone())
                });
                let mut h = hist.unwrap_or_default();
                h.push((l.t_us, *w));
                // keep 0.5 s of history
                h.retain(|(t, _)| l.t_us - t <= 500_000);
                tracks.push(h);
            }
            for (k, d) in out.detections.iter().enumerate() {
                let (Some(g), Some(mode)) = (m50[k], d.modes.first()) else { continue };
                let (Some(truth), moving) = gt_future[g] else { continue };
                let h = &tracks[k];
                if h.len() < 2 {
                    continue;
                }
                // Constant velocity over the track's history (up to 0.5 s): v = Δp / Δt.
                let (t0, p0) = h[0];
                let (t1, p1) = h[h.len() - 1];
                let dt = (t1 - t0) as f64 * 1e-6;
                let v = [(p1[0] - p0[0]) / dt, (p1[1] - p0[1]) / dt];
                let cv = l.world_to_ego([p1[0] + v[0] * horizon, p1[1] + v[1] * horizon]);
                let last = mode.waypoints[steps - 1];
                let em = (last.x - truth[0]).hypot(last.y - truth[1]);
                let ec = (cv[0] - truth[0]).hypot(cv[1] - truth[1]);
                fm += em;
                fc += ec;
                n += 1;
                if moving {
                    fmm += em;
                    fcm += ec;
                    nm += 1;
                }
            }
            prev = Some((world, tracks));
        })?;
        progress(si + 1);
    }
    let avg = |s: f64, k: usize| if k > 0 { s / k as f64 } else { f64::NAN };
    Ok(Sanity {
        frames,
        ground_truth: ngt,
        ap50: average_precision(scored50, ngt),
        ap70: average_precision(scored70, ngt),
        fde_pairs: n,
        fde_model: avg(fm, n),
        fde_cv: avg(fc, n),
        fde_model_moving: avg(fmm, nm),
        fde_cv_moving: avg(fcm, nm),
        moving_pairs: nm,
    })
}
