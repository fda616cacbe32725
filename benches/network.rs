//! Network forward on the compact preset's input sizes (flex CPU backend), radar on and off.
//! Run: `cargo bench --bench network`.

use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use liranet::model::network::LiRaNetConfig;

fn bench(c: &mut Criterion) {
    let d = Device::flex();
    let mut g = c.benchmark_group("network_forward_compact");
    g.sample_size(20);
    for radar in [5usize, 0] {
        let net = LiRaNetConfig::new(30, 3, radar).init(&d);
        let lidar = Tensor::<4>::zeros([1, 30, 200, 200], &d);
        let map = Tensor::<4>::zeros([1, 3, 200, 200], &d);
        g.bench_function(if radar > 0 { "radar_on" } else { "radar_off" }, |b| {
            b.iter(|| {
                let rf = (radar > 0).then(|| (Tensor::<6>::zeros([1, 5, 100, 100, 1, 7], &d), Tensor::<5>::ones([1, 5, 100, 100, 1], &d)));
                let (det, _) = net.forward(lidar.clone(), rf, map.clone());
                black_box(det.into_data())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
