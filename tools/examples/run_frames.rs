//! Streams a simulated scene into a [`Pipeline`] at its real rates and calls `run` at every
//! 10 Hz lidar frame past the history warm-up, as `tools/benches/run.rs` does, for profiling the
//! whole run with `perf` (the scene is simulated first; `--frames` runs follow, the scene
//! replayed into a fresh pipeline when it ends). Prints the run's p50 / p99 and each stage's
//! median (`RunOutput::timings`, and the features stage's own split: `InputsInfo::timings`).
//!
//! Run: `target/release/examples/run_frames --model models/liranet-compact.safetensors --frames 400`
//! (add `--no-radar` with the radar-off model).

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet_tools::sim::scene::{Event, Scene, SceneConfig};

#[derive(Parser, Debug)]
#[command(about = "Run liranet's whole pipeline frame by frame on a simulated scene (for profiling)")]
struct Args {
    /// Weights file.
    #[arg(long, default_value = "models/liranet-compact.safetensors")]
    model: PathBuf,
    /// Scene seed (9100: the held-out seed of the run benchmark).
    #[arg(long, default_value_t = 9100)]
    seed: u64,
    /// Scene length, s.
    #[arg(long, default_value_t = 12.0)]
    seconds: f64,
    /// Timed runs (after 20 untimed ones).
    #[arg(long, default_value_t = 400)]
    frames: usize,
    /// Radar disabled in the runtime config (for the radar-off model).
    #[arg(long)]
    no_radar: bool,
    /// Call `run` from a thread of rayon's pool instead of from this one.
    #[arg(long)]
    in_pool: bool,
    /// Alternate frame by frame between calling `run` from this thread and from one of rayon's
    /// pool, and print both sides' p50 / p99.
    #[arg(long, conflicts_with = "in_pool")]
    compare_pool: bool,
}

fn fresh(scene: &Scene, cfg: &Config, weights: &Path) -> Pipeline {
    let p = Pipeline::new(cfg.clone()).expect("config");
    p.load_model(weights).expect("weights");
    scene.set_map(&p).expect("map");
    p
}

fn median(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let a = Args::parse();
    let mut cfg = Config::compact();
    cfg.radar.enabled = !a.no_radar;
    let scene = Scene::simulate(&SceneConfig::new(a.seed, a.seconds));
    eprintln!("scene simulated; running");
    let first = scene.labels[0].t_us;
    let warmup = (cfg.history_window_s() * 1e6) as i64;
    let mut p = fresh(&scene, &cfg, &a.model);
    let (mut event, mut frame) = (0usize, 0usize);
    let mut next = |p: &mut Pipeline| loop {
        if event == scene.events.len() {
            *p = fresh(&scene, &cfg, &a.model);
            (event, frame) = (0, 0);
        }
        let e = &scene.events[event];
        event += 1;
        e.push(p).expect("push");
        if let Event::Lidar { t, .. } = e {
            let f = frame;
            frame += 1;
            if f % 2 == 0 && t - first >= warmup {
                return *t;
            }
        }
    };
    let mut rows: Vec<[f64; 10]> = Vec::new();
    let mut sides: [Vec<f64>; 2] = Default::default();
    for i in 0..a.frames + 20 {
        let t = next(&mut p);
        let t0 = Instant::now();
        let inside = a.in_pool || (a.compare_pool && i % 2 == 1);
        let out = if inside { rayon::scope(|_| p.run(t)) } else { p.run(t) }.expect("run");
        let dt = t0.elapsed().as_secs_f64() * 1e3;
        let (tm, st) = (out.timings, out.info.timings);
        if i == 20 {
            eprintln!("lidar points in the grid per slot {:?}, radar points per sweep {:?}, (sweep, cell) pairs associated {}", out.info.lidar_points_in_grid, out.info.radar_points_per_sweep, out.info.radar_cells_associated);
        }
        if i >= 20 && a.compare_pool {
            sides[inside as usize].push(dt);
        }
        if i >= 20 {
            rows.push([dt, tm.buffering_ms, st.motion_ms, st.features_ms, tm.network_ms, tm.decode_ms, out.detections.len() as f64, st.lidar_ms, st.radar_graph_ms, st.map_ms]);
        }
    }
    let col = |j: usize, q: f64| median(rows.iter().map(|r| r[j]).collect(), q);
    println!(
        "{} runs: p50 {:.2} ms, p99 {:.2} ms; medians: buffering {:.2}, motion {:.2}, features {:.2} (lidar {:.2}, radar graph {:.2}, map {:.2}), network {:.2}, decode {:.2} ms; objects {:.0}",
        rows.len(),
        col(0, 0.5),
        col(0, 0.99),
        col(1, 0.5),
        col(2, 0.5),
        col(3, 0.5),
        col(7, 0.5),
        col(8, 0.5),
        col(9, 0.5),
        col(4, 0.5),
        col(5, 0.5),
        col(6, 0.5)
    );
    if a.compare_pool {
        for (name, v) in ["from this thread", "from rayon's pool"].iter().zip(sides) {
            println!("run called {name}: p50 {:.2} ms, p99 {:.2} ms ({} runs)", median(v.clone(), 0.5), median(v.clone(), 0.99), v.len());
        }
    }
}
