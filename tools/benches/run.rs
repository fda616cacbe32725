//! The whole run path — buffers → motion → features → network → decode, what `liranet_run`
//! executes behind its handle lookup — on the compact preset with the shipped models, over a
//! held-out simulated scene streamed at its real rates (lidar 20 Hz, five radars, poses 100 Hz),
//! one run per 10 Hz frame. Radar on (`models/liranet-compact.safetensors`) and radar off
//! (`models/liranet-compact-radar-off.safetensors`, the MultiXNet* baseline) on the same frames,
//! on the default CPU engine (`cpu_engine: native`), and radar on with `cpu_engine: burn` (every
//! layer on burn-flex) for the engines' ratio in the same run. The median of each stage's time
//! (`RunOutput::timings`) is printed beside the percentiles.
//!
//! Criterion reports the mean/median of its samples; every single run is also recorded, and the
//! per-run p50 / p99 are printed and written to
//! `target/criterion/liranet_run_compact/<variant>/percentiles.json`.
//! Run: `cargo bench -p liranet-tools --bench run && python3 scripts/bench_medians.py`; the
//! radar on / off comparison by turns alone: `cargo bench -p liranet-tools --bench run --
//! interleaved` (a filter that no criterion variant matches).

use criterion::{Criterion, criterion_group, criterion_main};
use liranet::Config;
use liranet::config::CpuEngine;
use liranet::pipeline::Pipeline;
use liranet_tools::eval::stats::SplitMix;
use liranet_tools::sim::scene::{Event, Scene, SceneConfig};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Held-out seed (training used 1000–1007, evaluation 5000+).
const SEED: u64 = 9100;

struct Replayer<'a> {
    scene: &'a Scene,
    cfg: Config,
    weights: PathBuf,
    pipeline: Pipeline,
    event: usize,
    frame: usize,
}

impl<'a> Replayer<'a> {
    fn new(scene: &'a Scene, cfg: Config, weights: PathBuf) -> Self {
        let pipeline = Self::fresh(scene, &cfg, &weights);
        Replayer { scene, cfg, weights, pipeline, event: 0, frame: 0 }
    }

    fn fresh(scene: &Scene, cfg: &Config, weights: &Path) -> Pipeline {
        let p = Pipeline::new(cfg.clone()).expect("config");
        p.load_model(weights).expect("weights");
        scene.set_map(&p).expect("map");
        p
    }

    /// Pushes events up to the next 10 Hz lidar frame past the history warm-up; its time.
    fn next_frame(&mut self) -> i64 {
        let first = self.scene.labels[0].t_us;
        let warmup = (self.cfg.history_window_s() * 1e6) as i64;
        loop {
            if self.event == self.scene.events.len() {
                self.pipeline = Self::fresh(self.scene, &self.cfg, &self.weights);
                (self.event, self.frame) = (0, 0);
            }
            let e = &self.scene.events[self.event];
            self.event += 1;
            e.push(&self.pipeline).expect("push");
            if let Event::Lidar { t, .. } = e {
                let f = self.frame;
                self.frame += 1;
                if f % 2 == 0 && t - first >= warmup {
                    return *t;
                }
            }
        }
    }
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf();
    let scene = Scene::simulate(&SceneConfig::new(SEED, 12.0));
    let mut g = c.benchmark_group("liranet_run_compact");
    g.sample_size(40).measurement_time(Duration::from_secs(12));
    let mut summary = Vec::new();
    let variants = [
        ("radar_on", true, "liranet-compact.safetensors", CpuEngine::Native),
        ("radar_off", false, "liranet-compact-radar-off.safetensors", CpuEngine::Native),
        ("radar_on_burn_engine", true, "liranet-compact.safetensors", CpuEngine::Burn),
    ];
    for (name, radar, file, engine) in variants {
        let mut cfg = Config::compact();
        cfg.radar.enabled = radar;
        cfg.cpu_engine = engine;
        let mut stages: Vec<[f64; 4]> = Vec::new();
        let mut rp = Replayer::new(&scene, cfg, root.join("models").join(file));
        let mut runs: Vec<f64> = Vec::new();
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t = rp.next_frame();
                    let t0 = Instant::now();
                    let out = rp.pipeline.run(t).expect("run");
                    let dt = t0.elapsed();
                    let tm = out.timings;
                    stages.push([tm.buffering_ms, tm.features_ms, tm.network_ms, tm.decode_ms]);
                    black_box(out);
                    total += dt;
                    runs.push(dt.as_secs_f64() * 1e3);
                }
                total
            })
        });
        if runs.is_empty() {
            // Filtered out (`--bench interleaved`: the by-turns comparison alone).
            continue;
        }
        runs.sort_by(f64::total_cmp);
        let (p50, p99) = (percentile(&runs, 0.5), percentile(&runs, 0.99));
        let stage = |i: usize| {
            let mut v: Vec<f64> = stages.iter().map(|s| s[i]).collect();
            v.sort_by(f64::total_cmp);
            percentile(&v, 0.5)
        };
        println!(
            "liranet_run_compact/{name}: {} runs, p50 {p50:.2} ms, p99 {p99:.2} ms; stage medians: buffering {:.2}, features {:.2}, network (dense + trajectory header) {:.2}, decode {:.2} ms",
            runs.len(),
            stage(0),
            stage(1),
            stage(2),
            stage(3)
        );
        let dir = root.join("target/criterion/liranet_run_compact").join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("percentiles.json"),
            format!(
                "{{\"runs\": {}, \"p50_ms\": {p50}, \"p99_ms\": {p99}, \"stage_medians_ms\": {{\"buffering\": {}, \"features\": {}, \"network\": {}, \"decode\": {}}}}}\n",
                runs.len(),
                stage(0),
                stage(1),
                stage(2),
                stage(3)
            ),
        )
        .unwrap();
        summary.push(p50);
    }
    g.finish();
    if summary.len() == 3 {
        println!("liranet_run_compact: radar on / off p50 ratio {:.3}; burn / native engine (radar on) {:.3}", summary[0] / summary[1], summary[2] / summary[0]);
    }
    interleaved(&root, &scene);
}

/// Radar on and radar off (native engine) run by turns, frame for frame (which of the two goes
/// first alternating), so that a shared host's slow and fast minutes fall on both alike: the
/// criterion groups above measure the variants one after the other, 13 s apart, and their p50
/// ratio moved by ±0.1 between bench runs on this machine (BENCHMARKS.md). Prints each side's
/// p50, their ratio and the median of the per-frame ratios; writes
/// `target/criterion/liranet_run_compact/interleaved.json`; both ratios with a 95 % interval
/// from a block bootstrap over the frames ([`ratio_intervals`]). Frames a side: 2 000, or
/// `LIRANET_INTERLEAVED_FRAMES` (400 until 2026-12-24: one code path's median per-frame ratio
/// then read 1.009, 1.072 and 1.047 in three runs, BENCHMARKS.md).
fn interleaved(root: &Path, scene: &Scene) {
    let frames_env = std::env::var("LIRANET_INTERLEAVED_FRAMES").ok().and_then(|v| v.parse::<usize>().ok()).filter(|&n| n >= 100);
    let frames = frames_env.unwrap_or(2000);
    let side = |radar: bool, file: &str| {
        let mut cfg = Config::compact();
        cfg.radar.enabled = radar;
        cfg.cpu_engine = CpuEngine::Native;
        Replayer::new(scene, cfg, root.join("models").join(file))
    };
    let mut sides = [side(true, "liranet-compact.safetensors"), side(false, "liranet-compact-radar-off.safetensors")];
    let mut times = [Vec::with_capacity(frames), Vec::with_capacity(frames)];
    // Per side: each run's features, network and decode times (ms), its vehicles, and the
    // features step's parts (buffering, motion, voxelisation, map, radar graph, radar module).
    let mut stages: [Vec<[f64; 10]>; 2] = [Vec::with_capacity(frames), Vec::with_capacity(frames)];
    let time = |rp: &mut Replayer<'_>| {
        let t = rp.next_frame();
        let t0 = Instant::now();
        let out = black_box(rp.pipeline.run(t).expect("run"));
        let dt = t0.elapsed().as_secs_f64() * 1e3;
        let (tm, st) = (&out.timings, &out.info.timings);
        (dt, [tm.features_ms, tm.network_ms, tm.decode_ms, out.detections.len() as f64, tm.buffering_ms, st.motion_ms, st.lidar_ms, st.map_ms, st.radar_graph_ms, st.radar_module_ms])
    };
    for _ in 0..20 {
        time(&mut sides[0]);
        time(&mut sides[1]);
    }
    for i in 0..frames {
        let order = if i % 2 == 0 { [0, 1] } else { [1, 0] };
        for s in order {
            let (dt, st) = time(&mut sides[s]);
            times[s].push(dt);
            stages[s].push(st);
        }
    }
    let mut per_frame: Vec<f64> = times[0].iter().zip(&times[1]).map(|(a, b)| a / b).collect();
    per_frame.sort_by(f64::total_cmp);
    let p = |v: &[f64], q: f64| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        percentile(&v, q)
    };
    let (on50, off50) = (p(&times[0], 0.5), p(&times[1], 0.5));
    let (on99, off99) = (p(&times[0], 0.99), p(&times[1], 0.99));
    let pf = percentile(&per_frame, 0.5);
    let ((p50_lo, p50_hi), (pf_lo, pf_hi)) = ratio_intervals(&times[0], &times[1]);
    println!("liranet_run_compact interleaved ({frames} frames each, by turns): radar on p50 {on50:.2} ms (p99 {on99:.2}), radar off p50 {off50:.2} ms (p99 {off99:.2}); on / off p50 ratio {:.3} [95 % {p50_lo:.3}, {p50_hi:.3}], median per-frame ratio {pf:.3} [95 % {pf_lo:.3}, {pf_hi:.3}]", on50 / off50);
    let stage = |s: usize, k: usize| p(&stages[s].iter().map(|v| v[k]).collect::<Vec<_>>(), 0.5);
    println!(
        "liranet_run_compact interleaved, stage medians (radar on / off): features {:.2} / {:.2} ms, network {:.2} / {:.2} ms, decode {:.2} / {:.2} ms; vehicles a run {:.0} / {:.0}",
        stage(0, 0),
        stage(1, 0),
        stage(0, 1),
        stage(1, 1),
        stage(0, 2),
        stage(1, 2),
        stage(0, 3),
        stage(1, 3)
    );
    println!(
        "liranet_run_compact interleaved, within (radar on / off): buffering {:.3} / {:.3} ms, motion (lidar + radar) {:.3} / {:.3}, lidar voxelisation {:.3} / {:.3}, map resampling {:.3} / {:.3}, radar graph {:.3}, radar module {:.3} ms",
        stage(0, 4),
        stage(1, 4),
        stage(0, 5),
        stage(1, 5),
        stage(0, 6),
        stage(1, 6),
        stage(0, 7),
        stage(1, 7),
        stage(0, 8),
        stage(0, 9)
    );
    let dir = root.join("target/criterion/liranet_run_compact");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("interleaved.json"),
        format!("{{\"frames\": {frames}, \"radar_on_p50_ms\": {on50}, \"radar_on_p99_ms\": {on99}, \"radar_off_p50_ms\": {off50}, \"radar_off_p99_ms\": {off99}, \"p50_ratio\": {}, \"p50_ratio_95\": [{p50_lo}, {p50_hi}], \"median_per_frame_ratio\": {pf}, \"median_per_frame_ratio_95\": [{pf_lo}, {pf_hi}]}}\n", on50 / off50),
    )
    .unwrap();
}

/// Frames a bootstrap block holds: the host's slow and fast spells last seconds, so frames close
/// in time are not independent; blocks of this many consecutive frame pairs (~0.5 s of runs)
/// are resampled whole.
const BLOCK: usize = 50;

/// 95 % intervals (2.5th and 97.5th percentiles of 2 000 replicates) of the on / off p50 ratio
/// and of the median per-frame ratio, by a block bootstrap over the frame pairs (`on[i]`,
/// `off[i]`): each replicate draws `⌈n / BLOCK⌉` blocks of consecutive pairs with replacement
/// (a fixed-seed generator: the same times give the same intervals).
fn ratio_intervals(on: &[f64], off: &[f64]) -> ((f64, f64), (f64, f64)) {
    let n = on.len().min(off.len());
    let blocks = n.div_ceil(BLOCK);
    let mut rng = SplitMix::new(0x9E37_79B9_7F4A_7C15);
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        percentile(v, 0.5)
    };
    let (mut p50s, mut pfs) = (Vec::with_capacity(2000), Vec::with_capacity(2000));
    let (mut a, mut b, mut r) = (Vec::with_capacity(n + BLOCK), Vec::with_capacity(n + BLOCK), Vec::with_capacity(n + BLOCK));
    for _ in 0..2000 {
        (a.clear(), b.clear(), r.clear());
        for _ in 0..blocks {
            let start = (rng.next_u64() % blocks as u64) as usize * BLOCK;
            for i in start..(start + BLOCK).min(n) {
                a.push(on[i]);
                b.push(off[i]);
                r.push(on[i] / off[i]);
            }
        }
        p50s.push(med(&mut a) / med(&mut b));
        pfs.push(med(&mut r));
    }
    let ci = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (percentile(v, 0.025), percentile(v, 0.975))
    };
    (ci(&mut p50s), ci(&mut pfs))
}

criterion_group!(benches, bench);
criterion_main!(benches);
