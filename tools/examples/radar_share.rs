//! Where radar's share of a run goes (issue 12): the native dense forward of the radar-on model
//! and of its radar-off twin, by turns on the same frame (which of the two goes first
//! alternating, as the run benchmark's interleaved comparison does), per op, side by side.
//!
//! Each side's inputs are built by a [`Pipeline`] with that side's runtime config (the radar-off
//! side's without radar) from the same simulated scene at the same reference time; each run is
//! `NativeDense::forward_bev_marked` (the radar module beside the first stems, every layer),
//! the detection map read back, the decoded boxes and the trajectory header on their ROIs, as the run's network stage. Printed: per (layer, op) each side's
//! median, the difference, and the sums; the ops only one side has count for that side alone.
//!
//! (A run on the native engine computes the module in the features step instead, beside the
//! lidar voxelisation; here it runs beside the first stems, as `forward_bev_marked` does.)
//!
//! Run: `target/release/examples/radar_share --iters 400` (`--as-run`: the network as a run
//! calls it, the module's output computed beforehand).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use liranet::Pipeline;
use liranet::config::DeviceKind;
use liranet::model::native::NativeDense;
use liranet::model::roi::{GridExtent, Roi};
use liranet_tools::sim::scene::{Scene, SceneConfig};

#[derive(Parser, Debug)]
#[command(about = "The radar-on and radar-off dense forwards by turns, per op")]
struct Args {
    /// The radar-on weights.
    #[arg(long, default_value = "models/liranet-compact.safetensors")]
    model: PathBuf,
    /// The radar-off weights.
    #[arg(long, default_value = "models/liranet-compact-radar-off.safetensors")]
    radar_off_model: PathBuf,
    /// Scene seed (9100: the held-out seed of the run benchmark).
    #[arg(long, default_value_t = 9100)]
    seed: u64,
    /// Reference time after the first lidar sweep, s.
    #[arg(long, default_value_t = 1.0)]
    at: f64,
    /// Timed runs of each side (after 20 untimed ones).
    #[arg(long, default_value_t = 400)]
    iters: usize,
    /// The boxes' score threshold of both sides (default: each pipeline's own).
    #[arg(long)]
    score_threshold: Option<f64>,
    /// As `Pipeline::run` runs the network: the radar module's output computed before each
    /// radar-on run (untimed: a run computes it in the features step) and handed to the dense
    /// forward, the first stems then one after the other.
    #[arg(long)]
    as_run: bool,
    /// Instead: the radar module alone on the radar-on side's graph, per step (`points`,
    /// `bands`), on one thread and on all of rayon's, with the graph's slot count.
    #[arg(long)]
    module: bool,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[(s.len() - 1) / 2]
}

/// One side: its network and the inputs its pipeline built.
struct Side {
    net: NativeDense,
    inputs: liranet::features::BevInputs,
    pipeline: Pipeline,
    cfg: liranet::Config,
    t_ref: i64,
}

fn side(model: &PathBuf, scene: &Scene, at: f64, score_threshold: Option<f64>) -> Side {
    let (mut cfg, _) = liranet::model::weights::read_configs(model).expect("weights metadata");
    cfg.device = DeviceKind::Cpu;
    let device = liranet::model::device::device_for(DeviceKind::Cpu).expect("cpu device");
    let (net, _) = liranet::model::weights::load(model, &cfg, &device).expect("load weights");
    let pipeline = Pipeline::new(cfg.clone()).expect("pipeline config");
    pipeline.load_model(model).expect("pipeline weights");
    if let Some(t) = score_threshold {
        pipeline.set_decode_config(liranet::decode::DecodeConfig { score_threshold: t, ..pipeline.decode_config() });
    }
    scene.set_map(&pipeline).expect("map");
    let at = at.max(cfg.history_window_s());
    let t_ref = scene.push_until(&pipeline, at).expect("push").expect("no lidar sweep late enough");
    let inputs = pipeline.inputs(t_ref).expect("inputs");
    Side { net: NativeDense::new(&net).expect("every layer has a native kernel"), inputs, pipeline, cfg, t_ref }
}

fn main() {
    let args = Args::parse();
    let scene = Scene::simulate(&SceneConfig::new(args.seed, 2.0 + args.at));
    let sides = [side(&args.model, &scene, args.at, args.score_threshold), side(&args.radar_off_model, &scene, args.at, args.score_threshold)];
    assert_eq!(sides[0].t_ref, sides[1].t_ref, "both sides at the same frame");
    assert!(sides[0].inputs.radar.sweeps() > 0 && sides[1].inputs.radar.sweeps() == 0, "the first model takes radar, the second not");
    if args.module {
        module_alone(&sides[0], args.iters);
        return;
    }
    // One run of a side: (layer, op, ms) in order.
    let rois_seen = [std::cell::Cell::new(0usize), std::cell::Cell::new(0usize)];
    let run = |s: &Side| {
        let mut marks: Vec<(&'static str, &'static str, Instant)> = Vec::with_capacity(96);
        let radar = match (args.as_run, s.net.radar()) {
            (true, Some(m)) if s.inputs.radar.sweeps() > 0 => Some(m.forward_graph(&s.inputs.radar)),
            _ => None,
        };
        let t0 = Instant::now();
        let out = if args.as_run {
            s.net.forward_bev_with_marked(&s.inputs, radar.as_ref(), &mut |l, o| marks.push((l, o, Instant::now())))
        } else {
            s.net.forward_bev_marked(&s.inputs, &mut |l, o| marks.push((l, o, Instant::now())))
        };
        let det = out.det.to_chw();
        marks.push(("det_out", "readback", Instant::now()));
        // Then the rest of the run's network stage: the boxes decoded at the pipeline's
        // threshold and the trajectory header on their ROIs.
        let (h, w) = (out.det.h, out.det.w);
        let (cfg, res) = (&s.cfg, 2.0 * s.cfg.lidar.resolution_m);
        let extent = GridExtent { x_min: cfg.lidar.x_min, x_max: cfg.lidar.x_min + w as f64 * res, y_min: cfg.lidar.y_min, y_max: cfg.lidar.y_min + h as f64 * res };
        let boxes = liranet::decode::decode_boxes(&det, h, w, cfg.lidar.x_min, cfg.lidar.y_min, res, &s.pipeline.decode_config());
        marks.push(("decode", "boxes", Instant::now()));
        let rois: Vec<Roi> = boxes.iter().map(|(b, _)| Roi { batch: 0, x: b.x, y: b.y, yaw: b.yaw }).collect();
        std::hint::black_box(s.net.header().forward(&out.features, extent, &rois));
        marks.push(("header", "forward", Instant::now()));
        rois_seen[(s.inputs.radar.sweeps() == 0) as usize].set(rois.len());
        s.net.recycle(out);
        if let (Some(m), Some(r)) = (s.net.radar(), radar) {
            m.recycle(r);
        }
        let mut prev = t0;
        marks
            .into_iter()
            .map(|(l, o, t)| {
                let d = (t - prev).as_secs_f64() * 1e3;
                prev = t;
                (l, o, d)
            })
            .collect::<Vec<_>>()
    };
    for _ in 0..20 {
        run(&sides[0]);
        run(&sides[1]);
    }

    let mut samples: [BTreeMap<(&'static str, &'static str), Vec<f64>>; 2] = [BTreeMap::new(), BTreeMap::new()];
    let mut order: Vec<(&'static str, &'static str)> = Vec::new();
    let mut totals = [Vec::new(), Vec::new()];
    for i in 0..args.iters {
        for s in if i % 2 == 0 { [0, 1] } else { [1, 0] } {
            let ops = run(&sides[s]);
            let mut total = 0.0;
            for (l, o, d) in ops {
                if !order.contains(&(l, o)) {
                    order.push((l, o));
                }
                samples[s].entry((l, o)).or_default().push(d);
                total += d;
            }
            totals[s].push(total);
        }
    }
    println!("radar on ({}) and off ({}) by turns, {} runs each, {} rayon threads:", args.model.display(), args.radar_off_model.display(), args.iters, rayon::current_num_threads());
    println!();
    println!("| layer | op | on ms | off ms | on − off |");
    println!("| --- | --- | ---: | ---: | ---: |");
    let (mut sum_on, mut sum_off) = (0.0, 0.0);
    for k in &order {
        let m = |s: usize| samples[s].get(k).map(|v| median(v));
        let (on, off) = (m(0), m(1));
        sum_on += on.unwrap_or(0.0);
        sum_off += off.unwrap_or(0.0);
        let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
        println!("| {} | {} | {} | {} | {:+.3} |", k.0, k.1, f(on), f(off), on.unwrap_or(0.0) - off.unwrap_or(0.0));
    }
    println!("| sum of the medians | | {sum_on:.3} | {sum_off:.3} | {:+.3} |", sum_on - sum_off);
    let (t_on, t_off) = (median(&totals[0]), median(&totals[1]));
    println!("| median of the runs | | {t_on:.3} | {t_off:.3} | {:+.3} (ratio {:.3}) |", t_on - t_off, t_on / t_off);
    println!();
    println!("ROIs for the header: {} (on), {} (off)", rois_seen[0].get(), rois_seen[1].get());
}

/// The radar module alone on the side's graph: each step's median (and the whole), on one
/// thread and on all of rayon's threads.
fn module_alone(s: &Side, iters: usize) {
    let module = s.net.radar().expect("the radar-on model has a radar module");
    let graph = &s.inputs.radar;
    let slots: usize = graph.pairs.iter().map(|p| p.len()).sum();
    println!("radar module on {} points, {slots} slots ({} sweeps, grid {:?}), {iters} runs:", graph.point_sweep.data.len(), graph.sweeps(), graph.grid);
    println!();
    println!("| threads, caller | points ms | bands ms | whole ms |");
    println!("| ---: | ---: | ---: | ---: |");
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a one-thread pool");
    let all = rayon::current_num_threads();
    // (threads, called from inside the pool): from this thread (outside rayon's pool, as a C
    // caller's thread is) each parallel step is handed to the pool and waited for.
    for (threads, inside) in [(1, true), (all, false), (all, true)] {
        let time = || {
            let mut v: [Vec<f64>; 3] = Default::default();
            for i in 0..iters + 20 {
                let mut marks = Vec::with_capacity(2);
                let t0 = Instant::now();
                let out = module.forward_marked(graph, &mut |_, _| marks.push(Instant::now())).expect("this module's graph");
                let t1 = Instant::now();
                module.recycle(out);
                if i >= 20 && marks.len() == 2 {
                    v[0].push((marks[0] - t0).as_secs_f64() * 1e3);
                    v[1].push((marks[1] - marks[0]).as_secs_f64() * 1e3);
                    v[2].push((t1 - t0).as_secs_f64() * 1e3);
                }
            }
            v
        };
        let v = match (threads, inside) {
            (1, _) => one.install(time),
            (_, true) => rayon::scope(|_| time()),
            _ => time(),
        };
        let place = if inside { "in the pool" } else { "outside the pool" };
        println!("| {threads}, {place} | {:.3} | {:.3} | {:.3} |", median(&v[0]), median(&v[1]), median(&v[2]));
    }
}
