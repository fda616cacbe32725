//! Per-layer timing of liranet's dense forward on the CPU device (issue 12, scope 2; the
//! breakdown is in `docs/PROFILE.md`).
//!
//! Same inputs as `forward_dump` (a simulated scene streamed into a [`Pipeline`] built from the
//! weights file's own runtime config, `Pipeline::inputs` at the first lidar sweep `--at` s after
//! the first one, batched with [`liranet::model::input::batch`]), then `--warmup` untimed and
//! `--iters` timed runs of `LiRaNet::forward_profiled` — the same ops as `LiRaNet::forward`, in
//! the same order, with a callback as each op ends (flex is eager, so the time between two
//! callbacks is that op's) — plus the read-back of the detection map, as `Pipeline::run` does.
//!
//! Printed: per (layer, op) the median and mean ms, the share of the sum of medians, and for the
//! convolutions the FLOPs, GFLOP/s and burn-flex's conv path for that shape; then the same per
//! layer and per op kind (sums of the per-op medians). `--json FILE` writes every sample. The
//! first output line is the median of the whole forward measured the same way, to compare with
//! `forward_dump`'s. Before timing, one `forward` and one `forward_profiled` are compared bit
//! for bit (det and features); a difference aborts.
//!
//! Run: `target/release/examples/forward_layers --model models/liranet-compact.safetensors`.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use burn::prelude::Tensor;
use clap::Parser;
use liranet::Pipeline;
use liranet::config::DeviceKind;
use liranet::model::network::LiRaNetConfig;
use liranet::model::roi::{GridExtent, Roi};
use liranet_tools::sim::scene::{Scene, SceneConfig};
use serde_json::json;

#[derive(Parser, Debug)]
#[command(about = "Per-layer timing of liranet's dense forward")]
struct Args {
    /// Weights file.
    #[arg(long, default_value = "models/liranet-compact.safetensors")]
    model: PathBuf,
    /// Scene seed (9100: the held-out seed of the run benchmark, as forward_dump).
    #[arg(long, default_value_t = 9100)]
    seed: u64,
    /// Scene length, s.
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Reference time after the first lidar sweep, s.
    #[arg(long, default_value_t = 1.0)]
    at: f64,
    /// Untimed forwards before the timed ones.
    #[arg(long, default_value_t = 10)]
    warmup: usize,
    /// Timed forwards.
    #[arg(long, default_value_t = 200)]
    iters: usize,
    /// Write every sample here (JSON).
    #[arg(long)]
    json: Option<PathBuf>,
    /// The dense forward's engine: `burn` (`LiRaNet::forward_profiled`, burn-flex) or `native`
    /// (`NativeDense::forward_bev_marked`, the runtime's CPU default: the layout conversion, the
    /// radar module beside the first stems, every layer, then the detection map back to
    /// channels-first as `Pipeline::run` reads it, and the rest of the run's network stage: the
    /// boxes decoded and the trajectory header on their ROIs; and the radar module alone).
    #[arg(long, default_value = "burn", value_parser = ["burn", "native"])]
    engine: String,
    /// Runs of the native radar module alone after the forwards (default: `--iters`; a large
    /// count with `--iters 1` makes a loop of the module alone for `perf record`).
    #[arg(long)]
    radar_iters: Option<usize>,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[(s.len() - 1) / 2]
}

/// (c_in, c_out, kernel, stride, output [h, w]) of each convolution, by layer name, for the
/// network config and a `[H, W]` lidar grid (the same shapes as `LiRaNetConfig::init` builds and
/// `LiRaNetConfig::flops` counts).
fn conv_shapes(c: &LiRaNetConfig, hw: [usize; 2], radar: bool) -> BTreeMap<String, (usize, usize, usize, usize, [usize; 2])> {
    let half = |hw: [usize; 2]| [hw[0].div_ceil(2), hw[1].div_ceil(2)];
    let s1 = half(hw);
    let (s2, s3) = (half(s1), half(half(s1)));
    let (s4, s5) = (half(s3), half(half(s3)));
    let [l1, l2, l3] = c.lidar_stem;
    let m = c.map_stem;
    let r = if radar { c.radar_channels } else { 0 };
    let [c1, c2, c3] = c.blocks;
    let (b, f) = (c.branch, c.features);
    let mut v = vec![
        ("lidar_stem1", (c.lidar_channels, l1, 3, 2, s1)),
        ("lidar_stem2", (l1, l2, 3, 2, s2)),
        ("lidar_stem3", (l2, l3, 3, 2, s3)),
        ("map_stem1", (c.map_channels, m, 3, 2, s1)),
        ("map_stem2", (m, m, 3, 2, s2)),
        ("map_stem3", (m, m, 3, 2, s3)),
        ("block1.b1", (l1 + m + r, b, 3, 1, s1)),
        ("block1.b2", (l2 + m + r, b, 3, 1, s2)),
        ("block1.b4a", (l3 + m + r, b, 3, 1, s3)),
        ("block1", (3 * b, c1, 1, 1, s1)),
        ("down2", (c1, c2, 3, 2, s2)),
        ("block2.b1", (c2, b, 3, 1, s2)),
        ("block2.b2", (c2, b, 3, 2, s3)),
        ("block2.b4a", (c2, b, 3, 2, s3)),
        ("block2.b4b", (b, b, 3, 2, s4)),
        ("block2", (3 * b, c2, 1, 1, s2)),
        ("down3", (c2, c3, 3, 2, s3)),
        ("block3.b1", (c3, b, 3, 1, s3)),
        ("block3.b2", (c3, b, 3, 2, s4)),
        ("block3.b4a", (c3, b, 3, 2, s4)),
        ("block3.b4b", (b, b, 3, 2, s5)),
        ("block3", (3 * b, c3, 1, 1, s3)),
        ("fpn.lateral3", (c3, f, 1, 1, s3)),
        ("fpn.lateral2", (c2, f, 1, 1, s2)),
        ("fpn.lateral1", (c1, f, 1, 1, s1)),
        ("det_hidden", (f, f, 3, 1, s1)),
        ("det_out", (f, liranet::model::network::DET_CHANNELS, 1, 1, s1)),
    ];
    if radar {
        v.push(("radar_down1", (r, r, 3, 2, s2)));
        v.push(("radar_down2", (r, r, 3, 2, s3)));
    }
    v.into_iter().map(|(n, s)| (n.to_string(), s)).collect()
}

/// burn-flex 0.22.1's conv2d path for a shape (`burn_flex::ops::conv::conv3d_f32`'s dispatch):
/// 1×1 stride 1 → gemm on NCHW; c_in ≤ 4 and c_out ≤ 16 → the small-channel direct loop;
/// otherwise NCHW → NHWC copy, tiled im2col (512 outputs a tile) + gemm, scatter back to NCHW.
fn flex_path(cin: usize, cout: usize, k: usize, stride: usize) -> &'static str {
    if k == 1 && stride == 1 {
        "1x1 gemm"
    } else if cin <= 4 && cout <= 16 {
        "small-channel"
    } else {
        "nhwc+im2col+gemm"
    }
}

/// The native path's kernel for a shape (`ConvLayer::forward_into`'s dispatch, at ≥ 4 output
/// columns): 3×3 stride 1 or 2 → a padded slab and three accumulating gemms; 1×1 → one gemm on
/// the input as it is; else im2col + gemm.
fn native_path(_cin: usize, _cout: usize, k: usize, stride: usize) -> &'static str {
    match (k, stride) {
        (3, 1) => "3x3 s1 slab+gemm",
        (3, 2) => "3x3 s2 slab+gemm",
        (1, 1) => "1x1 gemm",
        _ => "im2col+gemm",
    }
}

fn main() {
    let args = Args::parse();
    assert!(args.iters >= 1, "--iters must be at least 1");
    let (mut cfg, net_cfg) = liranet::model::weights::read_configs(&args.model).expect("weights metadata");
    cfg.device = DeviceKind::Cpu;
    let device = liranet::model::device::device_for(DeviceKind::Cpu).expect("cpu device");
    let (net, _) = liranet::model::weights::load(&args.model, &cfg, &device).expect("load weights");

    let scene = Scene::simulate(&SceneConfig::new(args.seed, args.seconds));
    let pipeline = Pipeline::new(cfg.clone()).expect("pipeline config");
    pipeline.load_model(&args.model).expect("pipeline weights");
    scene.set_map(&pipeline).expect("map");
    let at = args.at.max(cfg.history_window_s());
    let t_ref = scene.push_until(&pipeline, at).expect("push").expect("no lidar sweep late enough: raise --seconds");
    let inputs = pipeline.inputs(t_ref).expect("inputs");
    let batch = liranet::model::input::batch(&[&inputs], &device);

    let native = (args.engine == "native").then(|| liranet::model::native::NativeDense::new(&net).expect("every layer has a native kernel"));
    // The profiled forward computes what `forward` computes, bit for bit, on these inputs.
    let bits = |t: Tensor<4>| t.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 read-back").iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
    let identical = match &native {
        Some(n) => {
            let act_bits = |a: &liranet::model::native::Act| a.data.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
            let (plain, marked) = (n.forward_bev(&inputs), n.forward_bev_marked(&inputs, &mut |_, _| {}));
            act_bits(&plain.det) == act_bits(&marked.det) && act_bits(&plain.features) == act_bits(&marked.features)
        }
        None => {
            let (det, feats) = net.forward(batch.lidar.clone(), batch.radar.as_ref(), batch.map.clone());
            let (det_p, feats_p) = net.forward_profiled(batch.lidar.clone(), batch.radar.as_ref(), batch.map.clone(), &mut |_, _| {});
            bits(det) == bits(det_p) && bits(feats) == bits(feats_p)
        }
    };
    assert!(identical, "the profiled forward differs from the plain one");

    // The decoding and the header's grid as `Pipeline::run` has them.
    let res = 2.0 * cfg.lidar.resolution_m;
    let dcfg = pipeline.decode_config();
    let rois_seen = std::cell::Cell::new(0usize);
    // One run: (layer, op, ms) in order, plus the total.
    let run = || {
        let mut marks: Vec<(&'static str, &'static str, Instant)> = Vec::with_capacity(96);
        let t0 = Instant::now();
        match &native {
            Some(n) => {
                let out = n.forward_bev_marked(&inputs, &mut |l, o| marks.push((l, o, Instant::now())));
                let det = out.det.to_chw();
                marks.push(("det_out", "readback", Instant::now()));
                // Then the rest of `Pipeline::run`'s network stage: the boxes decoded at the
                // pipeline's threshold and the trajectory header on their ROIs.
                let (h, w) = (out.det.h, out.det.w);
                let extent = GridExtent { x_min: cfg.lidar.x_min, x_max: cfg.lidar.x_min + w as f64 * res, y_min: cfg.lidar.y_min, y_max: cfg.lidar.y_min + h as f64 * res };
                let boxes = liranet::decode::decode_boxes(&det, h, w, cfg.lidar.x_min, cfg.lidar.y_min, res, &dcfg);
                marks.push(("decode", "boxes", Instant::now()));
                let rois: Vec<Roi> = boxes.iter().map(|(b, _)| Roi { batch: 0, x: b.x, y: b.y, yaw: b.yaw }).collect();
                let traj = n.header().forward(&out.features, extent, &rois);
                marks.push(("header", "forward", Instant::now()));
                rois_seen.set(rois.len());
                std::hint::black_box((det, traj));
                n.recycle(out);
            }
            None => {
                let (det, feats) = net.forward_profiled(batch.lidar.clone(), batch.radar.as_ref(), batch.map.clone(), &mut |l, o| marks.push((l, o, Instant::now())));
                let v = det.clone().into_data();
                marks.push(("det_out", "readback", Instant::now()));
                std::hint::black_box((det, feats, v));
            }
        }
        let total = t0.elapsed().as_secs_f64() * 1e3;
        let mut prev = t0;
        let ops: Vec<(&'static str, &'static str, f64)> = marks
            .into_iter()
            .map(|(l, o, t)| {
                let d = (t - prev).as_secs_f64() * 1e3;
                prev = t;
                (l, o, d)
            })
            .collect();
        (ops, total)
    };
    for _ in 0..args.warmup {
        std::hint::black_box(run());
    }
    let mut order: Vec<(&'static str, &'static str)> = Vec::new();
    let mut samples: BTreeMap<(&'static str, &'static str), Vec<f64>> = BTreeMap::new();
    let mut totals = Vec::with_capacity(args.iters);
    for _ in 0..args.iters {
        let (ops, total) = run();
        if order.is_empty() {
            order = ops.iter().map(|(l, o, _)| (*l, *o)).collect();
        }
        for (l, o, d) in ops {
            samples.entry((l, o)).or_default().push(d);
        }
        totals.push(total);
    }
    let total_med = median(&totals);
    let sum_med: f64 = order.iter().map(|k| median(&samples[k])).sum();
    let radar = batch.radar.is_some() && net_cfg.radar_sweeps > 0;
    let dims = cfg.dims();
    let shapes = conv_shapes(&net_cfg, [dims.height, dims.width], radar);
    let flex_path: fn(usize, usize, usize, usize) -> &'static str = if native.is_some() { native_path } else { flex_path };
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "liranet dense forward, per op ({} rayon threads, {} iterations after {} warm-up; load average {}): median of the whole forward {total_med:.2} ms, sum of the per-op medians {sum_med:.2} ms; {} engine, profiled forward bit-identical to the plain one: {identical}",
        rayon::current_num_threads(),
        args.iters,
        args.warmup,
        load.split_whitespace().take(3).collect::<Vec<_>>().join(" "),
        args.engine
    );
    if native.is_some() {
        println!();
        println!("Native engine: then the boxes decoded at the pipeline's score threshold and the trajectory header on their {} ROIs, as `Pipeline::run`'s network stage does (rows `decode` and `header`).", rois_seen.get());
    }
    // The native radar module on its own (in the forward it runs beside the first stems, so
    // the table shows the two together): its steps' medians.
    if let Some(m) = native.as_ref().and_then(|n| n.radar()) {
        let mut steps: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
        for _ in 0..args.radar_iters.unwrap_or(args.iters) {
            let mut t = Instant::now();
            let out = m.forward_marked(&inputs.radar, &mut |_, step| {
                let now = Instant::now();
                steps.entry(step).or_default().push((now - t).as_secs_f64() * 1e3);
                t = now;
            });
            if let Some(a) = out {
                m.recycle(a);
            }
        }
        println!();
        println!("The radar module alone (`NativeRadar::forward_marked`, {} slots; median of each step, its fastest run in brackets): {}", inputs.radar.pairs.iter().map(|p| p.len()).sum::<usize>(), steps.iter().map(|(k, v)| format!("{k} {:.3} ms (fastest {:.3})", median(v), v.iter().copied().fold(f64::INFINITY, f64::min))).collect::<Vec<_>>().join(", "));
    }
    println!();
    println!("| layer | op | median ms | mean ms | share | MFLOP | GFLOP/s | {} conv path |", args.engine);
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: | --- |");
    let mut rows = Vec::new();
    for k in &order {
        let s = &samples[k];
        let (med, mean) = (median(s), s.iter().sum::<f64>() / s.len() as f64);
        let conv = k.1 == "conv" || k.1 == "fuse.conv";
        let (flop, path) = match shapes.get(k.0).filter(|_| conv) {
            Some(&(ci, co, kk, st, [h, w])) => (Some(2.0 * (ci * co * kk * kk * h * w) as f64), Some(flex_path(ci, co, kk, st))),
            None => (None, None),
        };
        println!(
            "| {} | {} | {med:.3} | {mean:.3} | {:.1} % | {} | {} | {} |",
            k.0,
            k.1,
            100.0 * med / sum_med,
            flop.map_or(String::new(), |f| format!("{:.1}", f / 1e6)),
            flop.map_or(String::new(), |f| format!("{:.1}", f / (med * 1e6))),
            path.unwrap_or("")
        );
        rows.push(json!({ "layer": k.0, "op": k.1, "median_ms": med, "mean_ms": mean, "flop": flop, "flex_path": path, "samples_ms": s }));
    }

    // Per layer and per op kind: the sum of the per-op medians (additive, so the shares add up
    // to 100 %; a median of per-iteration sums is inflated by the load's tail on every op).
    let group = |key: &dyn Fn(&(&'static str, &'static str)) -> String| {
        let mut g: Vec<(String, f64)> = Vec::new();
        for k in &order {
            let (name, m) = (key(k), median(&samples[k]));
            match g.iter_mut().find(|(n, _)| *n == name) {
                Some(e) => e.1 += m,
                None => g.push((name, m)),
            }
        }
        g
    };
    let layer_of = |k: &(&'static str, &'static str)| -> String {
        let l = k.0;
        if l.starts_with("block") && l.len() > 6 && l.as_bytes()[6] == b'.' { l[..6].to_string() + " (" + &l[7..] + ")" } else { l.to_string() }
    };
    println!();
    println!("| layer | median ms | share |");
    println!("| --- | ---: | ---: |");
    let by_layer = group(&|k| layer_of(k));
    for (n, m) in &by_layer {
        println!("| {n} | {m:.3} | {:.1} % |", 100.0 * m / sum_med);
    }
    println!();
    println!("| op kind | median ms | share |");
    println!("| --- | ---: | ---: |");
    let kind = |k: &(&'static str, &'static str)| -> String {
        match k.1 {
            "conv" | "fuse.conv" => match shapes.get(k.0) {
                Some(&(ci, co, kk, st, _)) => format!("conv ({})", flex_path(ci, co, kk, st)),
                None => "conv".into(),
            },
            "fuse.relu" => "relu".into(),
            o => o.into(),
        }
    };
    let by_kind = group(&kind);
    for (n, m) in &by_kind {
        println!("| {n} | {m:.3} | {:.1} % |", 100.0 * m / sum_med);
    }
    if let Some(p) = &args.json {
        let j = json!({
            "model": args.model.display().to_string(),
            "rayon_threads": rayon::current_num_threads(),
            "iters": args.iters,
            "warmup": args.warmup,
            "loadavg": load.trim(),
            "bit_identical_to_forward": identical,
            "total_median_ms": total_med,
            "sum_of_op_medians_ms": sum_med,
            "total_samples_ms": totals,
            "ops": rows,
            "layers": by_layer.iter().map(|(n, m)| json!({ "layer": n, "median_ms": m })).collect::<Vec<_>>(),
            "op_kinds": by_kind.iter().map(|(n, m)| json!({ "kind": n, "median_ms": m })).collect::<Vec<_>>(),
        });
        std::fs::write(p, serde_json::to_string_pretty(&j).unwrap() + "\n").expect("write --json");
    }
}
