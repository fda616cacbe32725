//! Dense network forward on the compact preset's input sizes, radar on and off, on both CPU
//! engines: burn-flex (`cpu_engine: burn`) and the native channels-last path (`native`, the
//! default, its own radar module included). Run: `cargo bench --workspace --bench network`.

use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use liranet::features::Tensor as Raster;
use liranet::features::radar::{RadarGraph, SweepPairs};
use liranet::model::input::{RadarBatch, RadarSlots};
use liranet::model::network::LiRaNetConfig;

/// The compact preset's radar grid side (80 m at 1.6 m: 50), from the preset itself.
fn radar_hw() -> usize {
    let d = liranet::config::Config::compact().dims();
    assert_eq!(d.radar_width, d.radar_height, "the compact preset's radar grid is square");
    d.radar_width
}

/// 5 sweeps × ~690 associated cells (800 draws, repeats dropped) at pseudo-random places on the
/// compact preset's 50 × 50 radar grid (the simulator's scenes associate ~2–4 k of its 12 500
/// (sweep, cell) slots; at the earlier 100 × 100 grid 1–6 k of 50 000).
fn radar_slots(d: &Device) -> RadarBatch {
    host_slots().into_batch(d)
}

fn host_slots() -> RadarSlots {
    let graph = host_graph();
    let (h, w) = graph.grid;
    let mut slots = RadarSlots::new(1, 5, h, w);
    for (s, p) in graph.pairs.iter().enumerate() {
        for (&cell, f) in p.cell.iter().zip(p.features.as_chunks::<7>().0) {
            slots.push(0, s, cell as usize, f);
        }
    }
    slots
}

/// The same slots as a radar graph (one point per sweep, associated with every one of the
/// sweep's cells, one slot per cell: K = 1), what the native module reads.
fn host_graph() -> RadarGraph {
    let hw = radar_hw();
    let mut state = 7u64;
    let pairs: Vec<SweepPairs> = (0..5)
        .map(|s| {
            let mut cells: Vec<u32> = (0..800)
                .map(|_| {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    ((state >> 33) % (hw * hw) as u64) as u32
                })
                .collect();
            cells.sort_unstable();
            cells.dedup();
            let n = cells.len();
            SweepPairs { point: vec![s as i32; n], cell: cells, features: [10.0, -5.0, 3.0, 2.0, 1.0, 0.3, -0.2].repeat(n) }
        })
        .collect();
    let raster = |shape: Vec<usize>, data| Raster { shape, data };
    let cells_associated = pairs.iter().map(|p| p.len()).sum();
    RadarGraph {
        points: raster(vec![5, 5], [10.0, -5.0, 3.0, 2.0, 1.0].repeat(5)),
        point_sweep: Raster { shape: vec![5], data: (0..5).collect() },
        index: Raster { shape: vec![0], data: Vec::new() },
        features: raster(vec![0], Vec::new()),
        pairs,
        grid: (hw, hw),
        cells_associated,
    }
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
                let r = native.radar().and_then(|m| m.forward(&host_graph()));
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
            let graph = host_graph();
            let m = native.radar().expect("radar");
            let out = m.forward(&graph).expect("this module's sweeps");
            black_box(&out);
            m.recycle(out);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
