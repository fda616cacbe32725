//! Simulator speed: a 20 s scene (20 Hz lidar, five ~13 Hz radars, 100 Hz poses, labels).
//! Target: under 20 s on the 2-core machine. Run: `cargo bench -p liranet-tools --bench simulate`.

use criterion::{Criterion, criterion_group, criterion_main};
use liranet_tools::sim::scene::{Scene, SceneConfig};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    g.bench_function("scene_20s_seed1", |b| b.iter(|| black_box(Scene::simulate(&SceneConfig::new(1, 20.0)))));
    g.bench_function("lidar_sweep_seed1", |b| {
        let w = liranet_tools::sim::world::World::simulate(1, 2.0, 0.0, Default::default());
        let spec = liranet_tools::sim::sensors::LidarSpec::default();
        b.iter(|| black_box(liranet_tools::sim::sensors::lidar_sweep(&w, &spec, 1.0, 1, 1)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
