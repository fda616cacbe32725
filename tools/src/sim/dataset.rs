//! The dataset view: (network inputs, labels) samples for training and evaluation, by replaying
//! simulated scenes through the runtime exactly as a car would push them.

use liranet::Config;
use liranet::pipeline::{BevInputs, Pipeline};

use super::scene::{FrameLabels, Scene, SceneConfig};

/// One training / evaluation sample.
#[derive(Debug, Clone)]
pub struct Sample {
    /// Scene seed.
    pub seed: u64,
    /// Lidar frame index in the scene.
    pub frame: usize,
    /// What the network sees at that frame's time.
    pub inputs: BevInputs,
    /// The labels of that frame (world frame; `ego_pose` converts).
    pub labels: FrameLabels,
}

/// Replays `scene` into a fresh pipeline for `cfg` and returns a sample every `every` lidar
/// frames once `warmup_s` of history has been pushed.
pub fn samples(scene: &Scene, cfg: &Config, warmup_s: f64, every: usize) -> liranet::Result<Vec<Sample>> {
    let p = Pipeline::new(cfg.clone())?;
    let first = scene.labels.first().map(|l| l.t_us).unwrap_or(0);
    let mut out = Vec::new();
    let mut err = None;
    scene.replay(&p, |i, l| {
        if err.is_some() || (l.t_us - first) < (warmup_s * 1e6) as i64 || i % every.max(1) != 0 {
            return;
        }
        match p.inputs(l.t_us) {
            Ok(inputs) => out.push(Sample { seed: scene.seed, frame: i, inputs, labels: l.clone() }),
            Err(e) => err = Some(e),
        }
    })?;
    match err {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// Lazily simulates one scene per seed and yields its samples.
#[derive(Debug, Clone)]
pub struct Dataset {
    seeds: Vec<u64>,
    seconds: f64,
    cfg: Config,
    every: usize,
    pending: Vec<Sample>,
    next_seed: usize,
}

impl Dataset {
    /// Samples of `seconds`-long scenes for `seeds`, every `every` lidar frames (2 = 10 Hz).
    pub fn new(seeds: Vec<u64>, seconds: f64, cfg: Config, every: usize) -> Self {
        Dataset { seeds, seconds, cfg, every, pending: Vec::new(), next_seed: 0 }
    }
}

impl Iterator for Dataset {
    type Item = liranet::Result<Sample>;

    fn next(&mut self) -> Option<Self::Item> {
        while self.pending.is_empty() {
            let seed = *self.seeds.get(self.next_seed)?;
            self.next_seed += 1;
            let scene = Scene::simulate(&SceneConfig::new(seed, self.seconds));
            match samples(&scene, &self.cfg, self.cfg.history_window_s(), self.every) {
                Ok(mut s) => {
                    s.reverse();
                    self.pending = s;
                }
                Err(e) => return Some(Err(e)),
            }
        }
        self.pending.pop().map(Ok)
    }
}
