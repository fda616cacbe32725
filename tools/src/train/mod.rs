//! Training (issue 4): losses of paper §3.5, targets, the step, MultiPath anchors, and the
//! checkpointed run.

pub mod ablation;
pub mod anchors;
pub mod distributed;
pub mod losses;
pub mod run;
pub mod store;
pub mod targets;
pub mod trainer;

use liranet::Config;

use crate::sim::dataset::samples;
use crate::sim::scene::{Scene, SceneConfig};

/// The first simulator seed (from 1) whose `seconds`-long scene has at least `frames` frames
/// (every `every`-th lidar frame) holding a moving training target with its whole future labelled on
/// `cfg`'s grid — for tests and benches that need vehicles near the ego on a small grid,
/// whatever the simulator's traffic draws.
pub fn busy_seed(cfg: &Config, seconds: f64, every: usize, frames: usize) -> u64 {
    let grid = trainer::det_grid(cfg);
    (1..200)
        .find(|&seed| {
            let scene = Scene::simulate(&SceneConfig::new(seed, seconds));
            let Ok(data) = samples(&scene, cfg, cfg.history_window_s().min(0.5), every) else { return false };
            data.iter().filter(|s| targets::frame_targets(&s.labels, &grid).objects.iter().any(|o| o.moving && !o.future.is_empty() && o.future.iter().all(Option::is_some))).count() >= frames
        })
        .expect("a simulator seed with vehicles near the ego")
}
