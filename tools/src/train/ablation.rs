//! The paper's radar ablations (its graph, resolution and history tables) as runtime-config
//! variants of the compact preset, and a measurement of what a training step costs here.
//!
//! Mapping to the compact preset (0.4 m lidar cells, radar grid 0.25× = 1.6 m cells, d = 2.5 cells
//! = 4 m, M = 5 sweeps over 0.5 s):
//! - graph: (K, d) = (1, 1), (1, 2.5), (1, 5), (1, 12), (1, ∞), (2, ∞), d in radar cells;
//! - resolution: radar grid 0.125×, 0.25×, 0.5×, 1× the lidar grid, d scaled to keep 4 m;
//! - history: 0 s (one sweep of 1/13 s, the latest revolution of each radar), 0.1 s (one sweep),
//!   0.2 s (two sweeps), 0.5 s (five sweeps).

use std::time::Instant;

use burn::prelude::*;
use liranet::Config;
use liranet::model::network::LiRaNetConfig;

use super::trainer::{TrainSettings, det_grid, optimizer, step};
use super::targets::frame_targets;
use crate::sim::dataset::{Sample, samples};
use crate::sim::scene::{Scene, SceneConfig};

/// One ablation variant.
#[derive(Debug, Clone)]
pub struct Variant {
    /// Short name (the run folder).
    pub name: &'static str,
    /// What it varies.
    pub what: &'static str,
    /// Its runtime config.
    pub config: Config,
}

/// The variants, built on `base` (the compact preset).
pub fn variants(base: &Config) -> Vec<Variant> {
    let mut out = Vec::new();
    let mut add = |name: &'static str, what: &'static str, f: &dyn Fn(&mut Config)| {
        let mut c = base.clone();
        c.radar.enabled = true;
        f(&mut c);
        c.name = format!("ablate-{name}");
        out.push(Variant { name, what, config: c });
    };
    add("default", "K = 1, d = 2.5, 0.25×, 0.5 s", &|_| {});
    add("k1_d1", "graph", &|c| c.radar.max_distance_cells = Some(1.0));
    add("k1_d5", "graph", &|c| c.radar.max_distance_cells = Some(5.0));
    add("k1_d12", "graph", &|c| c.radar.max_distance_cells = Some(12.0));
    add("k1_dinf", "graph", &|c| c.radar.max_distance_cells = None);
    add("k2_dinf", "graph", &|c| {
        c.radar.neighbors = 2;
        c.radar.max_distance_cells = None;
    });
    for (name, ratio) in [("res_0.125", 0.125), ("res_0.5", 0.5), ("res_1", 1.0)] {
        add(name, "radar-grid resolution", &|c| {
            // The same reach in metres on the new grid (an unbounded reach stays unbounded).
            let metres = c.radar.max_distance_cells.map(|d| d * c.radar_resolution_m());
            c.radar.grid_ratio = ratio;
            c.radar.max_distance_cells = metres.map(|m| m / c.radar_resolution_m());
        });
    }
    for (name, sweeps, history) in [("hist_0", 1, 1.0 / 13.0), ("hist_0.1", 1, 0.1), ("hist_0.2", 2, 0.2)] {
        add(name, "radar history", &|c| {
            c.radar.sweeps = sweeps;
            c.radar.history_s = history;
        });
    }
    out
}

/// Seconds per training step (batch 2) on `cfg`, measured over three steps after a warm-up one
/// on a short simulated scene.
pub fn seconds_per_step(cfg: &Config) -> Result<f64, String> {
    let scene = Scene::simulate(&SceneConfig::new(crate::train::busy_seed(cfg, 3.0, 4, 2), 3.0));
    let data = samples(&scene, cfg, cfg.history_window_s(), 4).map_err(|e| e.to_string())?;
    let batch: Vec<&Sample> = data.iter().filter(|s| !frame_targets(&s.labels, &det_grid(cfg)).objects.is_empty()).take(2).collect();
    if batch.is_empty() {
        return Err("no frame with a vehicle to time a step on".into());
    }
    let device = Device::flex().autodiff();
    let mut net = LiRaNetConfig::for_runtime(cfg).init(&device);
    let mut optim = optimizer();
    let settings = TrainSettings::default();
    let mut t = 0.0;
    for k in 0..4 {
        let t0 = Instant::now();
        net = step(net, &mut optim, cfg, &batch, &settings, &mut crate::sim::rng::Rng::new(1, 1), &device).0;
        if k > 0 {
            t += t0.elapsed().as_secs_f64();
        }
    }
    Ok(t / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_is_a_valid_config_that_differs_as_named() {
        let base = Config::compact();
        let v = variants(&base);
        assert_eq!(v.len(), 12);
        for x in &v {
            x.config.validate().unwrap_or_else(|e| panic!("{}: {e}", x.name));
        }
        let get = |n: &str| &v.iter().find(|x| x.name == n).unwrap().config;
        assert_eq!(get("default").radar, base.radar);
        // The association radius stays 4 m across resolutions: d · cell = 2.5 · 1.6 m.
        for n in ["res_0.125", "default", "res_0.5", "res_1"] {
            let c = get(n);
            let metres = c.radar.max_distance_cells.unwrap() * c.radar_resolution_m();
            assert!((metres - 4.0).abs() < 1e-9, "{n}: {metres} m");
        }
        assert_eq!((get("res_1").radar.grid_ratio, get("res_0.5").radar.max_distance_cells), (1.0, Some(5.0)));
        assert_eq!((get("hist_0.2").radar.sweeps, get("hist_0.2").radar.history_s), (2, 0.2));
        assert_eq!((get("k2_dinf").radar.neighbors, get("k2_dinf").radar.max_distance_cells), (2, None));
        let names: std::collections::HashSet<_> = v.iter().map(|x| x.name).collect();
        assert_eq!(names.len(), v.len(), "unique run folders");
    }
}
