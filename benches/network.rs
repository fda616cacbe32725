//! Dense network forward on the compact preset's input sizes, radar on and off, on both CPU
//! engines: burn-flex (`cpu_engine: burn`) and the native channels-last path (`native`, the
//! default, its own radar module included). Run: `cargo bench --workspace --bench network`.

use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use liranet::model::input::{RadarBatch, RadarSlots};
use liranet::model::network::LiRaNetConfig;

/// 5 sweeps × 800 associated cells at pseudo-random places on the 100 × 100 radar grid (the
/// simulator's scenes associate 1–6 k of the 50 000 (sweep, cell) slots).
fn radar_slots(d: &Device) -> RadarBatch {
    host_slots().into_batch(d)
}

fn host_slots() -> RadarSlots {
    let mut slots = RadarSlots::new(1, 5, 100, 100);
    let mut state = 7u64;
    for s in 0..5 {
        for _ in 0..800 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let cell = (state >> 33) as usize % 10_000;
            slots.push(0, s, cell, &[10.0, -5.0, 3.0, 2.0, 1.0, 0.3, -0.2]);
        }
    }
    slots
}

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
                let rf = (radar > 0).then(|| radar_slots(&d));
                let (det, _) = net.forward(lidar.clone(), rf.as_ref(), map.clone());
                black_box(det.into_data())
            })
        });
        let native = liranet::model::native::NativeDense::new(&net).expect("native layers");
        let (lidar_v, map_v) = (vec![0f32; 30 * 200 * 200], vec![0f32; 3 * 200 * 200]);
        g.bench_function(if radar > 0 { "native_radar_on" } else { "native_radar_off" }, |b| {
            b.iter(|| {
                let r = native.radar().and_then(|m| m.forward(&host_slots()));
                let out = native.forward(&lidar_v, [30, 200, 200], &map_v, [3, 200, 200], r.as_ref());
                black_box(out.det.to_chw());
                native.recycle(out);
                if let (Some(m), Some(a)) = (native.radar(), r) {
                    m.recycle(a);
                }
            })
        });
    }
    // The radar module alone (spatial MLPs on the slots, temporal MLP on the active cells,
    // scatter into the grid), on the same slots.
    let module = liranet::model::radar::RadarFeaturesConfig::new(5).with_hidden(8).with_spatial_dim(8).with_output_dim(4).init(&d);
    g.bench_function("radar_module_only", |b| {
        b.iter(|| {
            let rf = radar_slots(&d);
            black_box(module.forward(&rf).into_data())
        })
    });
    // The network's own radar module (the preset's widths) on either engine: burn's (upload,
    // MLPs, scatter, read back) and the native one (the slots read on the host).
    let net = LiRaNetConfig::new(30, 3, 5).init(&d);
    g.bench_function("radar_module_network_burn", |b| b.iter(|| black_box(net.radar_features(&radar_slots(&d)))));
    let native = liranet::model::native::NativeDense::new(&net).expect("native layers");
    g.bench_function("radar_module_network_native", |b| {
        b.iter(|| {
            let slots = host_slots();
            let m = native.radar().expect("radar");
            let out = m.forward(&slots).expect("one frame");
            black_box(&out);
            m.recycle(out);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
