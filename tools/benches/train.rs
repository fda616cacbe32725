//! One training step (forward, backward, Adam; batch 2) on the compact preset, for the first
//! shipped network shape and the current one, on frames of a held-out simulated scene.
//! Run: `cargo bench -p liranet-tools --bench train && python3 scripts/bench_medians.py`.

use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use liranet::Config;
use liranet::model::network::LiRaNetConfig;
use liranet_tools::sim::dataset::samples;
use liranet_tools::sim::rng::Rng;
use liranet_tools::sim::scene::{Scene, SceneConfig};
use liranet_tools::train::run::NetworkShape;
use liranet_tools::train::store::{CompactSample, expand};
use liranet_tools::train::targets::frame_targets;
use liranet_tools::train::trainer::{TrainSettings, det_grid, optimizer, step_on};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let cfg = Config::compact();
    let scene = Scene::simulate(&SceneConfig::new(9100, 3.0));
    let grid = det_grid(&cfg);
    let shared = std::sync::Arc::new(cfg.clone());
    let data: Vec<CompactSample> = samples(&scene, &cfg, cfg.history_window_s(), 2).unwrap().iter().map(|s| CompactSample::new(s, &shared).unwrap()).filter(|s| !frame_targets(&s.labels, &grid).objects.is_empty()).collect();
    assert!(data.len() >= 2, "frames with vehicles");
    let mut g = c.benchmark_group("train_step_compact");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for (name, shape, settings) in [("legacy_shape_kl", NetworkShape::legacy(), TrainSettings::legacy()), ("current_shape_beta_nll", NetworkShape::default(), TrainSettings::default())] {
        let device = Device::flex().autodiff();
        device.seed(1);
        let mut net = Some(shape.apply(LiRaNetConfig::for_runtime(&cfg)).init(&device));
        let mut optim = optimizer();
        let mut rng = Rng::new(1, 1);
        let mut k = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                let pick = [&data[k % data.len()], &data[(k + 1) % data.len()]];
                k += 1;
                let targets: Vec<_> = pick.iter().map(|s| frame_targets(&s.labels, &grid)).collect();
                let inputs = expand(&pick, &device);
                let (n, parts) = step_on(net.take().unwrap(), &mut optim, &cfg, inputs, &targets, &settings, 4e-4, &mut rng, &device);
                net = Some(n);
                parts.total
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
