//! Feature-stage benchmarks: lidar voxelisation (5 sweeps × 35 k points, compact and paper
//! presets), the radar graph (5 sweeps × 300 points), map resampling, and a whole `inputs` call.
//! Run: `cargo bench --bench features` (figures in BENCHMARKS.md).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use liranet::config::Config;
use liranet::features::{lidar, map, radar};
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::motion::RadarSweepPoints;
use liranet::pipeline::Pipeline;
use liranet::sensors::{MapDtype, MapLayout, MapRaster, PointLayout, Points};

struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self, a: f32, b: f32) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 40) as f32 / (1u64 << 24) as f32)
    }
}

fn cloud(rng: &mut Lcg, n: usize) -> Points {
    let mut p = Points::default();
    for _ in 0..n {
        p.x.push(rng.uniform(-60.0, 60.0));
        p.y.push(rng.uniform(-60.0, 60.0));
        p.z.push(rng.uniform(-2.5, 4.5));
        p.value.push(rng.uniform(0.0, 1.0));
    }
    p
}

fn radar_sweep(rng: &mut Lcg, n: usize) -> RadarSweepPoints {
    let mut s = RadarSweepPoints::default();
    for _ in 0..n {
        s.x.push(rng.uniform(-45.0, 45.0));
        s.y.push(rng.uniform(-45.0, 45.0));
        s.rcs.push(rng.uniform(-5.0, 30.0));
        s.vx.push(rng.uniform(-10.0, 10.0));
        s.vy.push(rng.uniform(-10.0, 10.0));
        s.age_s.push(0.0);
    }
    s
}

fn bench_voxelize(c: &mut Criterion) {
    let mut rng = Lcg(1);
    let sweeps: Vec<Points> = (0..5).map(|_| cloud(&mut rng, 35_000)).collect();
    for (name, cfg) in [("compact", Config::compact()), ("nuscenes_paper", Config::nuscenes_paper())] {
        let slots: Vec<lidar::SweepSlot<'_>> =
            sweeps.iter().enumerate().map(|(i, s)| Some((s, pose_xy_yaw(-0.5 * i as f64, 0.01 * i as f64, 0.002 * i as f64)))).collect();
        let mut g = c.benchmark_group("voxelize_5x35k");
        if name == "nuscenes_paper" {
            g.sample_size(10);
        }
        g.bench_function(name, |b| b.iter(|| black_box(lidar::voxelize(&cfg, black_box(&slots)))));
        let mut reuse = lidar::voxelize(&cfg, &slots).0;
        g.bench_function(format!("{name}/reused_buffer"), |b| {
            b.iter(|| black_box(lidar::voxelize_into(&cfg, black_box(&slots), &mut reuse)))
        });
        g.finish();
    }
}

fn bench_radar_graph(c: &mut Criterion) {
    let mut rng = Lcg(2);
    let sweeps: Vec<RadarSweepPoints> = (0..5).map(|_| radar_sweep(&mut rng, 300)).collect();
    for (name, cfg) in [("compact", Config::compact()), ("nuscenes_paper", Config::nuscenes_paper())] {
        c.bench_function(&format!("radar_graph_5x300/{name}"), |b| b.iter(|| black_box(radar::build_graph(&cfg, black_box(&sweeps)))));
        // What a run builds: the associated pairs alone, their buffers reused from the last call.
        let mut pairs = Vec::new();
        c.bench_function(&format!("radar_graph_pairs_5x300/{name}"), |b| {
            b.iter(|| {
                let g = radar::build_graph_in(&cfg, black_box(&sweeps), Vec::new(), Vec::new(), std::mem::take(&mut pairs), false);
                black_box(g.cells_associated);
                pairs = g.pairs;
            })
        });
    }
}

fn bench_map(c: &mut Criterion) {
    let cfg = Config::compact();
    let (w, h) = (400usize, 400usize);
    let bytes: Vec<u8> = (0..w * h * 3).map(|i| (i % 251) as u8).collect();
    let m = MapRaster::decode(&cfg, w, h, 3, MapDtype::U8, MapLayout::Hwc, &bytes, 0.25, &pose_to_col_major(&pose_xy_yaw(-50.0, -50.0, 0.1))).unwrap();
    let reference = pose_xy_yaw(1.0, 2.0, 0.4);
    c.bench_function("map_resample_400x400x3_to_200x200/compact", |b| b.iter(|| black_box(map::resample(&cfg, &m, &reference))));
}

fn bench_inputs(c: &mut Criterion) {
    // A whole `inputs` call on compact: 5 lidar sweeps × 35 k, 5 radars × 60 detections over 0.5 s, a map.
    let p = Pipeline::new(Config::compact()).unwrap();
    let mut rng = Lcg(3);
    for i in 0..=100 {
        p.push_pose(i * 10_000, pose_xy_yaw(i as f64 * 0.1, 0.0, 0.003 * i as f64)).unwrap();
    }
    let id = pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0));
    for k in 10..=20 {
        let pts = cloud(&mut rng, 35_000);
        let bytes: Vec<u8> = (0..pts.len()).flat_map(|i| [pts.x[i], pts.y[i], pts.z[i], pts.value[i]]).flat_map(|v| v.to_ne_bytes()).collect();
        p.push_lidar_bytes(k * 50_000, &id, &bytes, pts.len(), &PointLayout::PACKED_XYZI).unwrap();
    }
    for k in 0..80i64 {
        let s = radar_sweep(&mut rng, 12);
        let bytes: Vec<u8> = (0..s.len()).flat_map(|i| [s.x[i], s.y[i], 0.5, s.rcs[i], s.vx[i]]).flat_map(|v| v.to_ne_bytes()).collect();
        p.push_radar_bytes(k * 12_500 + 1, (k % 5) as u32, &id, &bytes, s.len(), &PointLayout::PACKED_RADAR, false).unwrap();
    }
    let map_bytes: Vec<u8> = (0..400 * 400 * 3).map(|i| (i % 251) as u8).collect();
    p.set_map_bytes(400, 400, 3, MapDtype::U8, MapLayout::Hwc, &map_bytes, 0.25, &pose_to_col_major(&pose_xy_yaw(-50.0, -50.0, 0.0))).unwrap();
    c.bench_function("inputs_end_to_end/compact", |b| {
        b.iter(|| {
            let i = p.inputs(1_000_000).unwrap();
            black_box(&i);
            p.recycle(i);
        })
    });
}

criterion_group!(benches, bench_voxelize, bench_radar_graph, bench_map, bench_inputs);
criterion_main!(benches);
