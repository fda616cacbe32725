//! Dumps one dense forward pass of a weights file, with realistic inputs, for the PyTorch
//! side-by-side in `benches/torch/` (see its README), and times the dense forward on the CPU
//! device as the runtime uses it.
//!
//! The inputs come from a simulated scene streamed into a [`Pipeline`] built from the weights
//! file's own runtime config (the model loaded), read back with [`Pipeline::inputs`] at a lidar
//! time past the history window, and batched with [`liranet::model::input::batch`] exactly as the
//! runtime does before its forward. Written to `--out`:
//! - `dump.safetensors`: the inputs (`lidar` occupancy `[1, L·Z, H, W]`, `map` `[1, C, H, W]`,
//!   and the radar in the sparse form the network consumes: `radar.cells` `[U]` (flat positions
//!   of the active cells), `radar.sweep<m>.features` `[S_m, 7]` (scaled edge features) and
//!   `radar.sweep<m>.cell` `[S_m]` per sweep that has slots), the dense outputs (`det`
//!   `[1, 7, H/2, W/2]`, `features` `[1, F, H/2, W/2]`, the backbone features the trajectory
//!   header consumes), and the trajectory header on the decoded boxes (`traj.rois` `[N, 3]` x, y,
//!   yaw in the grid frame, f64; `traj.waypoints` `[N, modes, T, 4]`; `traj.mode_logits`
//!   `[N, modes]`);
//! - `manifest.json`: shapes, dtypes, the radar batch geometry, the grid extent, the network
//!   config, the scene and the timings;
//! - `timings.json`: the dense-forward timings alone (with every sample, in run order).
//!
//! Timing: `--warmup` forwards, then `--iters` timed forwards (`net.forward` on the batched
//! inputs plus the detection map's read-back, as `Pipeline::run` does; the batch upload is timed
//! apart); median and p99 (nearest rank). `--time-only` skips the dump files.
//!
//! Run: `target/release/examples/forward_dump --model models/liranet-compact.safetensors --out DIR`.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

use burn::prelude::*;
use clap::Parser;
use liranet::Pipeline;
use liranet::config::DeviceKind;
use liranet::decode::{DecodeConfig, decode_boxes};
use liranet::model::input::RadarBatch;
use liranet::model::roi::{GridExtent, Roi};
use liranet_tools::sim::scene::{Scene, SceneConfig};
use safetensors::{Dtype, tensor::TensorView};
use serde_json::json;

#[derive(Parser, Debug)]
#[command(about = "Dump and time liranet's dense forward for the PyTorch side-by-side")]
struct Args {
    /// Weights file.
    #[arg(long, default_value = "models/liranet-compact.safetensors")]
    model: PathBuf,
    /// Output folder (created).
    #[arg(long)]
    out: PathBuf,
    /// Scene seed (9100: the held-out seed of the run benchmark).
    #[arg(long, default_value_t = 9100)]
    seed: u64,
    /// Scene length, s.
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Reference time: the first lidar sweep at least this long after the first one, s (≥ 0.5,
    /// and at least the config's history window).
    #[arg(long, default_value_t = 1.0)]
    at: f64,
    /// Untimed forwards before the timed ones.
    #[arg(long, default_value_t = 10)]
    warmup: usize,
    /// Timed forwards.
    #[arg(long, default_value_t = 100)]
    iters: usize,
    /// Time only; write timings.json but no dump.
    #[arg(long)]
    time_only: bool,
    /// The dense forward's engine: `native` (the runtime's default on the CPU: channels-last
    /// radar module and layers) or `burn` (burn-flex for every layer).
    #[arg(long, default_value = "native", value_parser = ["native", "burn"])]
    engine: String,
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn f32s<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 read-back")
}

fn i64s(t: Tensor<1, Int>) -> Vec<i64> {
    t.into_data().convert::<i64>().try_to_vec::<i64>().expect("int read-back")
}

/// Named tensors to write: (name, dtype, shape, little-endian bytes).
#[derive(Default)]
struct Dump {
    entries: Vec<(String, Dtype, Vec<usize>, Vec<u8>)>,
}

impl Dump {
    fn f32(&mut self, name: &str, shape: Vec<usize>, v: &[f32]) {
        assert_eq!(shape.iter().product::<usize>(), v.len(), "{name}");
        self.entries.push((name.into(), Dtype::F32, shape, v.iter().flat_map(|x| x.to_le_bytes()).collect()));
    }
    fn f64(&mut self, name: &str, shape: Vec<usize>, v: &[f64]) {
        assert_eq!(shape.iter().product::<usize>(), v.len(), "{name}");
        self.entries.push((name.into(), Dtype::F64, shape, v.iter().flat_map(|x| x.to_le_bytes()).collect()));
    }
    fn i64(&mut self, name: &str, shape: Vec<usize>, v: &[i64]) {
        assert_eq!(shape.iter().product::<usize>(), v.len(), "{name}");
        self.entries.push((name.into(), Dtype::I64, shape, v.iter().flat_map(|x| x.to_le_bytes()).collect()));
    }
    fn manifest(&self) -> serde_json::Value {
        let m: serde_json::Map<String, serde_json::Value> =
            self.entries.iter().map(|(n, d, s, _)| (n.clone(), json!({ "dtype": format!("{d:?}"), "shape": s }))).collect();
        serde_json::Value::Object(m)
    }
    fn write(&self, path: &std::path::Path) {
        let views: Vec<(String, TensorView<'_>)> = self.entries.iter().map(|(n, d, s, b)| (n.clone(), TensorView::new(*d, s.clone(), b).expect("view"))).collect();
        let meta: HashMap<String, String> = [("format".to_string(), "liranet forward dump 1".to_string())].into();
        safetensors::serialize_to_file(views, Some(meta), path).expect("write dump");
    }
}

fn radar_to_dump(r: &RadarBatch, d: &mut Dump) -> serde_json::Value {
    if let Some(c) = &r.cells {
        d.i64("radar.cells", vec![r.active], &i64s(c.clone()));
    }
    let mut present = Vec::new();
    let mut slots = Vec::new();
    for (m, s) in r.sweeps.iter().enumerate() {
        present.push(s.is_some());
        match s {
            Some(s) => {
                let n = s.cell.dims()[0];
                slots.push(n);
                d.f32(&format!("radar.sweep{m}.features"), s.features.dims().to_vec(), &f32s(s.features.clone()));
                d.i64(&format!("radar.sweep{m}.cell"), vec![n], &i64s(s.cell.clone()));
            }
            None => slots.push(0),
        }
    }
    json!({ "batch": r.batch, "height": r.height, "width": r.width, "active": r.active, "sweeps": r.sweeps.len(), "sweep_present": present, "slots_per_sweep": slots })
}

fn main() {
    let args = Args::parse();
    assert!(args.at >= 0.5, "--at must be at least 0.5 s");
    assert!(args.iters >= 1, "--iters must be at least 1");
    std::fs::create_dir_all(&args.out).expect("create --out");

    // The weights file's own configs; the runtime's CPU device.
    let (mut cfg, net_cfg) = liranet::model::weights::read_configs(&args.model).expect("weights metadata");
    cfg.device = DeviceKind::Cpu;
    let device = liranet::model::device::device_for(DeviceKind::Cpu).expect("cpu device");
    let (net, _) = liranet::model::weights::load(&args.model, &cfg, &device).expect("load weights");

    // Realistic inputs: a simulated scene streamed into a pipeline, read back at a lidar time.
    let scene = Scene::simulate(&SceneConfig::new(args.seed, args.seconds));
    let pipeline = Pipeline::new(cfg.clone()).expect("pipeline config");
    pipeline.load_model(&args.model).expect("pipeline weights");
    scene.set_map(&pipeline).expect("map");
    let at = args.at.max(cfg.history_window_s());
    let t_ref = scene.push_until(&pipeline, at).expect("push");
    let t_ref = t_ref.unwrap_or_else(|| panic!("no lidar sweep {at} s after the first in a {} s scene: raise --seconds", args.seconds));
    let inputs = pipeline.inputs(t_ref).expect("inputs");
    let tb = Instant::now();
    let batch = liranet::model::input::batch(&[&inputs], &device);
    let batch_ms = tb.elapsed().as_secs_f64() * 1e3;

    // The dense forward, timed: what Pipeline::run does before decoding, on either engine.
    let native = (args.engine == "native").then(|| liranet::model::native::NativeDense::new(&net).expect("every layer has a native kernel"));
    let forward = || match &native {
        Some(n) => {
            let out = n.forward_bev(&inputs);
            let (h, w) = (out.det.h, out.det.w);
            let det = Tensor::<4>::from_data(TensorData::new(out.det.to_chw(), [1, out.det.c, h, w]), &device);
            let feats = Tensor::<4>::from_data(TensorData::new(out.features.to_chw(), [1, out.features.c, h, w]), &device);
            n.recycle(out); // as the pipeline does after the trajectory header
            let v = det.clone().into_data();
            (det, feats, v)
        }
        None => {
            let (det, feats) = net.forward(batch.lidar.clone(), batch.radar.as_ref(), batch.map.clone());
            let v = det.clone().into_data();
            (det, feats, v)
        }
    };
    // Each forward from a thread of rayon's pool, as `Pipeline::run` calls it (the hand-over to
    // the pool and the wait for it, once a forward, are in the time).
    let forward = || rayon::scope(|_| forward());
    for _ in 0..args.warmup {
        std::hint::black_box(forward());
    }
    let mut ms = Vec::with_capacity(args.iters);
    for _ in 0..args.iters {
        let t0 = Instant::now();
        let out = forward();
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(out);
    }
    let samples = ms.clone();
    ms.sort_by(f64::total_cmp);
    let (p50, p99) = (percentile(&ms, 0.5), percentile(&ms, 0.99));
    let mean = ms.iter().sum::<f64>() / ms.len() as f64;
    let dims = cfg.dims();
    let impl_name = if native.is_some() { "liranet (native channels-last)" } else { "liranet (burn-flex)" };
    let timings = json!({
        "impl": impl_name,
        "device": "cpu",
        "engine": args.engine,
        "rayon_threads": rayon::current_num_threads(),
        "warmup": args.warmup,
        "iters": args.iters,
        "median_ms": p50,
        "p99_ms": p99,
        "mean_ms": mean,
        "min_ms": ms[0],
        "max_ms": ms[ms.len() - 1],
        "batch_upload_ms": batch_ms,
        "samples_ms": samples,
        "gflop": net_cfg.flops([dims.height, dims.width], [dims.radar_height, dims.radar_width], cfg.radar.neighbors, 0) as f64 / 1e9,
    });
    std::fs::write(args.out.join("timings.json"), serde_json::to_string_pretty(&timings).unwrap() + "\n").expect("write timings");
    println!("liranet dense forward, {} engine ({} threads): median {p50:.2} ms, p99 {p99:.2} ms over {} iterations ({} warm-up); batch upload {batch_ms:.2} ms", args.engine, rayon::current_num_threads(), args.iters, args.warmup);
    if args.time_only {
        return;
    }

    // One forward for the dump, and the trajectory header on its decoded boxes.
    let (det, feats, _) = forward();
    let det_dims = det.dims().to_vec();
    let feat_dims = feats.dims().to_vec();
    let det_v = f32s(det);
    let (h, w) = (det_dims[2], det_dims[3]);
    let res = 2.0 * cfg.lidar.resolution_m;
    let boxes = decode_boxes(&det_v, h, w, cfg.lidar.x_min, cfg.lidar.y_min, res, &DecodeConfig::default());
    let extent = GridExtent { x_min: cfg.lidar.x_min, x_max: cfg.lidar.x_min + w as f64 * res, y_min: cfg.lidar.y_min, y_max: cfg.lidar.y_min + h as f64 * res };
    let mut rois: Vec<Roi> = boxes.iter().map(|(b, _)| Roi { batch: 0, x: b.x, y: b.y, yaw: b.yaw }).collect();
    let decoded = rois.len();
    // A few fixed ROIs as well, one reaching past the grid edge (the zero padding).
    rois.extend([Roi { batch: 0, x: 5.0, y: -3.0, yaw: 0.4 }, Roi { batch: 0, x: -20.0, y: 12.0, yaw: -2.5 }, Roi { batch: 0, x: 38.0, y: 37.0, yaw: 1.2 }]);
    let traj = net.trajectories(feats.clone(), extent, &rois);

    let mut d = Dump::default();
    d.f32("lidar", batch.lidar.dims().to_vec(), &f32s(batch.lidar.clone()));
    d.f32("map", batch.map.dims().to_vec(), &f32s(batch.map.clone()));
    let radar = batch.radar.as_ref().map(|r| radar_to_dump(r, &mut d));
    d.f32("det", det_dims, &det_v);
    d.f32("features", feat_dims, &f32s(feats));
    let roi_v: Vec<f64> = rois.iter().flat_map(|r| [r.x, r.y, r.yaw]).collect();
    d.f64("traj.rois", vec![rois.len(), 3], &roi_v);
    d.f32("traj.waypoints", traj.waypoints.dims().to_vec(), &f32s(traj.waypoints));
    d.f32("traj.mode_logits", traj.mode_logits.dims().to_vec(), &f32s(traj.mode_logits));
    d.write(&args.out.join("dump.safetensors"));

    let manifest = json!({
        "format": "liranet forward dump 1",
        "model": args.model.display().to_string(),
        "network": serde_json::to_value(&net_cfg).unwrap(),
        "scene": { "seed": args.seed, "seconds": args.seconds, "t_ref_us": t_ref, "after_first_sweep_s": at },
        "inputs": { "lidar_points_in_grid": inputs.info.lidar_points_in_grid, "radar_points_per_sweep": inputs.info.radar_points_per_sweep, "radar_cells_associated": inputs.info.radar_cells_associated, "map_present": inputs.info.map_present },
        "radar": radar,
        "extent": { "x_min": extent.x_min, "x_max": extent.x_max, "y_min": extent.y_min, "y_max": extent.y_max },
        "rois": { "decoded": decoded, "fixed": rois.len() - decoded },
        "outputs": ["det", "features", "traj.waypoints", "traj.mode_logits"],
        "tensors": d.manifest(),
        "timings": timings,
    });
    std::fs::write(args.out.join("manifest.json"), serde_json::to_string_pretty(&manifest).unwrap() + "\n").expect("write manifest");
    println!("wrote {} ({} tensors; {} decoded + {} fixed ROIs)", args.out.join("dump.safetensors").display(), d.entries.len(), decoded, rois.len() - decoded);
}
