//! The GPU path: the same weights give the same outputs on flex (CPU) and on wgpu within 1e-4,
//! and a pipeline configured with `device: "gpu"` runs end to end. In CI wgpu runs on Mesa's
//! software Vulkan (lavapipe, installed by `scripts/deps.sh`), for correctness only. One test in
//! one process: every new kernel compiles for seconds on lavapipe, so the network is tiny.

use burn::prelude::*;

use liranet::config::{Config, DeviceKind};
use liranet::decode::DecodeConfig;
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::model::device::device_for;
use liranet::model::input::RadarSlots;
use liranet::model::network::{LiRaNetConfig, TrajectoryFormulation};
use liranet::model::roi::{GridExtent, Roi};
use liranet::model::weights;
use liranet::pipeline::Pipeline;
use liranet::sensors::PointLayout;

fn host<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

fn worst(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

#[test]
fn flex_and_wgpu_agree_and_a_gpu_pipeline_runs() {
    let gpu = device_for(DeviceKind::Gpu).unwrap_or_else(|e| panic!("{e} — the GPU test needs a Vulkan adapter; scripts/deps.sh installs lavapipe"));
    let cpu = Device::flex();
    let mut cfg = Config::compact();
    (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-6.4, 6.4, -6.4, 6.4);
    let dims = cfg.dims();
    let ncfg = LiRaNetConfig::for_runtime(&cfg)
        .with_lidar_stem([8, 8, 8])
        .with_blocks([8, 8, 8])
        .with_branch(4)
        .with_features(8)
        .with_roi_samples(8)
        .with_modes(3)
        .with_trajectory(Some(TrajectoryFormulation::Multipath));
    cpu.seed(3);
    let mut net = ncfg.init(&cpu);
    let anchors: Vec<f32> = (0..3 * 6 * 2).map(|i| (i as f32 * 0.37).sin() * 5.0).collect();
    assert!(net.set_anchors(Tensor::<1>::from_floats(anchors.as_slice(), &cpu).reshape([3, 6, 2])));
    let path = std::env::temp_dir().join(format!("liranet-wgpu-{}.safetensors", std::process::id()));
    weights::save(&net, &ncfg, &cfg, &path).unwrap();
    let (on_cpu, _) = weights::load(&path, &cfg, &cpu).unwrap();
    let (on_gpu, _) = weights::load(&path, &cfg, &gpu).unwrap();

    // Inputs: random occupancy and map, a handful of radar slots in several sweeps and cells.
    let lidar: Vec<f32> = (0..ncfg.lidar_channels * dims.height * dims.width).map(|i| if (i * 7919) % 13 == 0 { 1.0 } else { 0.0 }).collect();
    let map: Vec<f32> = (0..3 * dims.height * dims.width).map(|i| ((i * 31) % 17) as f32 / 17.0).collect();
    let run = |net: &liranet::model::network::LiRaNet, d: &Device| {
        let l = Tensor::<1>::from_floats(lidar.as_slice(), d).reshape([1, ncfg.lidar_channels, dims.height, dims.width]);
        let m = Tensor::<1>::from_floats(map.as_slice(), d).reshape([1, 3, dims.height, dims.width]);
        let mut slots = RadarSlots::new(1, 5, dims.radar_height, dims.radar_width);
        for (s, cell) in [(0, 3), (0, 40), (1, 40), (2, 41), (4, 60), (4, 3)] { // of 8 × 8 radar cells
            slots.push(0, s, cell, &[2.0, -1.0, 5.0, 3.0, -2.0, 0.4, 0.1]);
        }
        let rb = slots.into_batch(d);
        let (det, feats) = net.forward(l, Some(&rb), m);
        let ext = GridExtent { x_min: -6.4, x_max: 6.4, y_min: -6.4, y_max: 6.4 };
        let traj = net.trajectories(feats.clone(), ext, &[Roi { batch: 0, x: 1.0, y: -0.5, yaw: 0.7 }, Roi { batch: 0, x: -3.0, y: 2.0, yaw: -2.5 }]);
        (host(det), host(feats), host(traj.waypoints), host(traj.mode_logits))
    };
    let a = run(&on_cpu, &cpu);
    let b = run(&on_gpu, &gpu);
    for (name, x, y) in [("detection map", &a.0, &b.0), ("backbone features", &a.1, &b.1), ("waypoints", &a.2, &b.2), ("mode logits", &a.3, &b.3)] {
        let w = worst(x, y);
        println!("{name}: {} values, max |flex − wgpu| = {w:.2e}", x.len());
        assert!(w <= 1e-4, "{name}: flex and wgpu differ by {w}");
        assert!(x.iter().any(|v| v.abs() > 1e-3), "{name}: degenerate all-zero output");
    }

    // The same model through pipelines on the CPU and on the GPU: the same scores.
    let run_pipeline = |device: DeviceKind| {
        let mut c = cfg.clone();
        c.device = device;
        let p = Pipeline::new(c).unwrap();
        p.load_model(&path).unwrap();
        p.set_decode_config(DecodeConfig { score_threshold: 0.0, nms_iou: 1.0, ..Default::default() });
        p.push_pose(0, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
        p.push_pose(100_000, pose_xy_yaw(1.0, 0.0, 0.0)).unwrap();
        let pts: Vec<u8> = (0..400).flat_map(|i| [2.0 + (i % 20) as f32 * 0.2, -1.0 + (i / 20) as f32 * 0.1, 0.5, 0.5]).flat_map(|v: f32| v.to_ne_bytes()).collect();
        p.push_lidar_bytes(100_000, &pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0)), &pts, 400, &PointLayout::PACKED_XYZI).unwrap();
        let out = p.run(100_000).unwrap();
        let mut scores: Vec<f32> = out.detections.iter().map(|d| d.score as f32).collect();
        scores.sort_by(|x, y| y.total_cmp(x));
        scores
    };
    let (sc, sg) = (run_pipeline(DeviceKind::Cpu), run_pipeline(DeviceKind::Gpu));
    assert!(!sc.is_empty());
    assert_eq!(sc.len(), sg.len());
    assert!(worst(&sc, &sg) <= 1e-4, "pipeline scores differ by {}", worst(&sc, &sg));
    // "auto" never fails: a hardware GPU when there is one, else the CPU (a software adapter such
    // as lavapipe is skipped), and the scores are the same either way.
    assert!(device_for(DeviceKind::Auto).is_ok());
    let sa = run_pipeline(DeviceKind::Auto);
    assert!(worst(&sc, &sa) <= 1e-4);
    std::fs::remove_file(&path).ok();
}
