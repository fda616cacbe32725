//! End-to-end behaviour of the runtime pipeline through its safe Rust API (the one the C ABI wraps).

use liranet::config::Config;
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::pipeline::Pipeline;
use liranet::sensors::{MapDtype, MapLayout, PointLayout};

fn identity() -> [f64; 16] {
    pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0))
}

fn packed(points: &[[f32; 4]]) -> Vec<u8> {
    points.iter().flat_map(|p| p.iter().flat_map(|v| v.to_ne_bytes())).collect()
}

fn push_lidar(p: &Pipeline, t: i64, points: &[[f32; 4]]) -> liranet::Result<()> {
    p.push_lidar_bytes(t, &identity(), &packed(points), points.len(), &PointLayout::PACKED_XYZI)
}

/// Occupied (channel, row, col) cells of the lidar tensor.
fn occupied(t: &liranet::features::Tensor<f32>) -> Vec<(usize, usize, usize)> {
    let (h, w) = (t.shape[1], t.shape[2]);
    t.data.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, _)| (i / (h * w), (i / w) % h, i % w)).collect()
}

#[test]
fn past_sweep_lands_where_the_ego_motion_says() {
    // The ego moves 3 m forward and yaws 10° between t = 0 and t = 0.3 s. A sweep captured at
    // t = 0 (slot 3 of the compact preset: 0.3 s before the reference) sees world points (20.3, 4.9)
    // and (12.3, −6.1); in the reference frame they are R(−10°)·(p − (3, 0)), by hand:
    //   (20.3, 4.9)  → (17.888, 1.821)  → col ⌊(17.888 + 40)/0.4⌋ = 144, row ⌊(1.821 + 40)/0.4⌋ = 104
    //   (12.3, −6.1) → (8.099, −7.622)  → col 120, row 80
    // At height 1.5 m they fall in z bin ⌊(1.5 + 2)/1⌋ = 3, channel 3·6 + 3 = 21.
    let p = Pipeline::new(Config::compact()).unwrap();
    p.push_pose(0, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
    push_lidar(&p, 0, &[[20.3, 4.9, 1.5, 0.0], [12.3, -6.1, 1.5, 0.0]]).unwrap();
    p.push_pose(300_000, pose_xy_yaw(3.0, 0.0, 10f64.to_radians())).unwrap();
    // The reference sweep: one point 5 m ahead at z = 0.5 (bin 2) → col 112, row 100, channel 2.
    push_lidar(&p, 300_000, &[[5.0, 0.1, 0.5, 0.0]]).unwrap();
    let inp = p.inputs(300_000).unwrap();
    assert_eq!(inp.lidar.shape, vec![30, 200, 200]);
    let mut occ = occupied(&inp.lidar);
    occ.sort();
    assert_eq!(occ, vec![(2, 100, 112), (21, 80, 120), (21, 104, 144)]);
    assert_eq!(inp.info.lidar_timestamps_us, vec![Some(300_000), None, None, Some(0), None]);
}

#[test]
fn slots_pick_sweeps_nearest_their_target_times() {
    // 20 Hz lidar, slots 0.1 s apart: slot l takes the sweep at t_ref − l·0.1 s; a gap leaves a slot empty.
    let p = Pipeline::new(Config::compact()).unwrap();
    for i in 0..=100 {
        p.push_pose(i * 10_000, pose_xy_yaw(i as f64 * 0.1, 0.0, 0.0)).unwrap();
    }
    for k in 0..=20 {
        let t = k * 50_000 + 2_000;
        if t == 802_000 {
            continue; // a dropped sweep; its neighbours are exactly half an interval away
        }
        push_lidar(&p, t, &[[1.0, 1.0, 0.0, 0.0]]).unwrap();
    }
    let inp = p.inputs(1_002_000).unwrap();
    // Slot 2 (target 0.802 s) falls back to the 0.752 or 0.852 s sweep (ties go to the older one).
    assert_eq!(
        inp.info.lidar_timestamps_us,
        vec![Some(1_002_000), Some(902_000), Some(752_000), Some(702_000), Some(602_000)]
    );
}

#[test]
fn radar_detections_fall_in_the_interval_of_their_time() {
    let mut cfg = Config::compact(); // 5 radar sweeps over 0.5 s: intervals of 0.1 s ending at t_ref
    cfg.radar.max_distance_cells = Some(5.0);
    let p = Pipeline::new(cfg).unwrap();
    for i in 0..=150 {
        p.push_pose(i * 10_000, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
    }
    push_lidar(&p, 1_000_000, &[[1.0, 1.0, 0.0, 0.0]]).unwrap();
    let det: Vec<u8> = [10.0f32, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|v| v.to_ne_bytes()).collect();
    // Sweep m holds (t_ref − (m+1)·0.1 s, t_ref − m·0.1 s]. Times relative to t_ref = 1.0 s:
    // 0 (sweep 0), −0.1 s exactly (the closed end of sweep 1), −0.15 (sweep 1), −0.45 (sweep 4),
    // −0.55 (outside the history), +0.02 (after t_ref: excluded).
    for (sensor, t) in [(0u32, 1_000_000i64), (1, 900_000), (2, 850_000), (3, 550_000), (4, 450_000), (5, 1_020_000)] {
        p.push_radar_bytes(t, sensor, &identity(), &det, 1, &PointLayout::PACKED_RADAR, false).unwrap();
    }
    let inp = p.inputs(1_000_000).unwrap();
    assert_eq!(inp.info.radar_points_per_sweep, vec![1, 2, 0, 0, 1]);
    assert_eq!(inp.radar.point_sweep.data, vec![0, 1, 1, 4]);
}

#[test]
fn a_failed_push_leaves_held_data_untouched() {
    let p = Pipeline::new(Config::compact()).unwrap();
    for i in 0..=100 {
        p.push_pose(i * 10_000, pose_xy_yaw(i as f64 * 0.1, 0.0, 0.02 * i as f64)).unwrap();
    }
    let pts: Vec<[f32; 4]> = (0..500).map(|i| [(i % 50) as f32 - 25.0, (i / 50) as f32 - 5.0, 0.5, 1.0]).collect();
    push_lidar(&p, 500_000, &pts).unwrap();
    let det: Vec<u8> = [15.0f32, 2.0, 0.0, 3.0, -1.0].iter().flat_map(|v| v.to_ne_bytes()).collect();
    p.push_radar_bytes(480_000, 0, &identity(), &det, 1, &PointLayout::PACKED_RADAR, false).unwrap();
    p.set_map_bytes(2, 2, 3, MapDtype::U8, MapLayout::Hwc, &[255; 12], 50.0, &pose_to_col_major(&pose_xy_yaw(-40.0, -40.0, 0.0))).unwrap();
    let before = p.inputs(500_000).unwrap();
    let stats = p.buffer_stats();
    // A sweep with a NaN in its last point, an older sweep, a map with the wrong channels, a bad pose.
    let mut bad = pts.clone();
    bad[499][0] = f32::NAN;
    assert!(push_lidar(&p, 600_000, &bad).is_err());
    assert!(push_lidar(&p, 400_000, &pts).is_err());
    assert!(p.set_map_bytes(2, 2, 2, MapDtype::U8, MapLayout::Hwc, &[255; 8], 1.0, &identity()).is_err());
    let mut row_major = identity();
    row_major[3] = 1.0;
    assert!(p.push_pose_col_major(2_000_000, &row_major).is_err());
    assert_eq!(p.buffer_stats(), stats);
    let after = p.inputs(500_000).unwrap();
    assert_eq!(before.lidar, after.lidar);
    assert_eq!(before.radar, after.radar);
    assert_eq!(before.map, after.map);
    // And the next valid frame is accepted.
    push_lidar(&p, 600_000, &pts).unwrap();
}

#[test]
fn memory_stays_bounded_over_a_long_stream() {
    let p = Pipeline::new(Config::compact()).unwrap();
    let pts: Vec<[f32; 4]> = (0..1000).map(|i| [i as f32 * 0.01, 1.0, 0.0, 0.0]).collect();
    let det: Vec<u8> = [10.0f32, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|v| v.to_ne_bytes()).collect();
    let mut max_seen = (0, 0, 0, 0);
    // 10 minutes of driving: 100 Hz poses, 20 Hz lidar, five radars at ~13 Hz.
    for i in 0..60_000i64 {
        let t = i * 10_000;
        p.push_pose(t, pose_xy_yaw(i as f64 * 0.1, 0.0, 0.0)).unwrap();
        if i % 5 == 0 && i > 0 {
            push_lidar(&p, t - 1, &pts).unwrap();
        }
        if i % 8 == 0 && i > 0 {
            for s in 0..5 {
                p.push_radar_bytes(t - 100 * s as i64 - 1, s, &identity(), &det, 1, &PointLayout::PACKED_RADAR, false).unwrap();
            }
        }
        let st = p.buffer_stats();
        max_seen = (max_seen.0.max(st.poses), max_seen.1.max(st.lidar_sweeps), max_seen.2.max(st.lidar_points), max_seen.3.max(st.radar_frames));
    }
    // Retention: history (0.5 s) + 0.5 s margin for sensors, plus the velocity window for poses.
    assert!(max_seen.0 <= 170, "poses held: {}", max_seen.0);
    assert!(max_seen.1 <= 21, "lidar sweeps held: {}", max_seen.1);
    assert!(max_seen.2 <= 21_000, "lidar points held: {}", max_seen.2);
    assert!(max_seen.3 <= 70, "radar frames held: {}", max_seen.3);
    // The newest data is still all there.
    let inp = p.inputs(59_995 * 10_000 - 1).unwrap();
    assert_eq!(inp.info.lidar_timestamps_us.iter().filter(|t| t.is_some()).count(), 5);
}

#[test]
fn radar_off_gives_empty_radar_tensors() {
    let mut cfg = Config::compact();
    cfg.radar.enabled = false;
    let p = Pipeline::new(cfg).unwrap();
    p.push_pose(0, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
    push_lidar(&p, 0, &[[1.0, 1.0, 0.0, 0.0]]).unwrap();
    let inp = p.inputs(0).unwrap();
    assert_eq!(inp.radar.index.shape[0], 0);
    assert!(inp.info.radar_points_per_sweep.is_empty());
}

#[test]
fn recycled_buffers_carry_nothing_over() {
    let p = Pipeline::new(Config::compact()).unwrap();
    for i in 0..=100 {
        p.push_pose(i * 10_000, pose_xy_yaw(i as f64 * 0.2, 0.0, 0.0)).unwrap();
    }
    for k in 0..=10 {
        let pts: Vec<[f32; 4]> = (0..300).map(|i| [(i + 7 * k) as f32 * 0.1 - 15.0, k as f32, 0.5, 0.0]).collect();
        push_lidar(&p, k as i64 * 100_000, &pts).unwrap();
    }
    let a = p.inputs(500_000).unwrap();
    let a_copy = a.lidar.clone();
    p.recycle(a);
    let b = p.inputs(1_000_000).unwrap();
    assert_ne!(b.lidar, a_copy);
    p.recycle(b);
    let c = p.inputs(500_000).unwrap();
    assert_eq!(c.lidar, a_copy);
}

#[test]
fn extreme_timestamps_are_refused_not_overflowed() {
    let p = Pipeline::new(Config::compact()).unwrap();
    for t in [i64::MAX, i64::MIN, (1 << 60) + 1] {
        assert!(matches!(p.push_pose(t, pose_xy_yaw(0.0, 0.0, 0.0)), Err(liranet::Error::InvalidArgument(_))));
        assert!(matches!(push_lidar(&p, t, &[[1.0, 0.0, 0.0, 0.0]]), Err(liranet::Error::InvalidArgument(_))));
        assert!(matches!(p.inputs(t), Err(liranet::Error::InvalidArgument(_))));
    }
    // The limits themselves work end to end.
    let t = 1i64 << 60;
    p.push_pose(t - 100_000, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
    p.push_pose(t, pose_xy_yaw(1.0, 0.0, 0.0)).unwrap();
    push_lidar(&p, t, &[[1.0, 0.0, 0.0, 0.0]]).unwrap();
    assert!(p.inputs(t).is_ok());
}

#[test]
fn run_without_a_model_says_so_and_with_one_returns_vehicles_with_trajectories() {
    use liranet::model::network::LiRaNetConfig;
    let mut cfg = Config::compact();
    (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.8, 12.8, -12.8, 12.8);
    let p = Pipeline::new(cfg.clone()).unwrap();
    p.push_pose(0, pose_xy_yaw(0.0, 0.0, 0.0)).unwrap();
    p.push_pose(100_000, pose_xy_yaw(1.0, 0.0, 0.0)).unwrap();
    let pts: Vec<[f32; 4]> = (0..400).map(|i| [5.0 + (i % 20) as f32 * 0.2, -1.0 + (i / 20) as f32 * 0.1, 0.5, 0.5]).collect();
    push_lidar(&p, 100_000, &pts).unwrap();
    assert!(matches!(p.run(100_000), Err(liranet::Error::NoModel(_))));
    // An untrained network scores every cell near its 0.01 prior; with the score threshold at 0 the
    // top-200 cells all decode, NMS thins them and the trajectory header runs on the survivors.
    let d = burn::prelude::Device::flex();
    let ncfg = LiRaNetConfig::for_runtime(&cfg).with_lidar_stem([4, 4, 4]).with_blocks([4, 4, 4]).with_branch(2).with_features(4).with_roi_samples(4).with_modes(3);
    let net = ncfg.init(&d);
    let path = std::env::temp_dir().join(format!("liranet-run-{}.safetensors", std::process::id()));
    liranet::model::weights::save(&net, &ncfg, &cfg, &path).unwrap();
    p.load_model(&path).unwrap();
    p.set_decode_config(liranet::decode::DecodeConfig { score_threshold: 0.0, ..Default::default() });
    let out = p.run(100_000).unwrap();
    assert!(!out.detections.is_empty());
    assert_eq!(out.t_ref_us, 100_000);
    for det in &out.detections {
        assert!(det.score > 0.0 && det.score < 1.0);
        assert!(det.bbox.length > 0.0 && det.bbox.width > 0.0);
        assert_eq!(det.modes.len(), 3);
        let total: f64 = det.modes.iter().map(|m| m.probability).sum();
        assert!((total - 1.0).abs() < 1e-6);
        assert!(det.modes.windows(2).all(|w| w[0].probability >= w[1].probability));
        for m in &det.modes {
            assert_eq!(m.waypoints.len(), 6);
            assert!(m.waypoints.iter().enumerate().all(|(k, w)| (w.t - 0.5 * (k + 1) as f64).abs() < 1e-9 && w.sigma_x > 0.0 && w.sigma_y > 0.0));
        }
    }
    assert!(out.timings.network_ms > 0.0);
    std::fs::remove_file(&path).ok();
}

/// The late radar fusion's switch is not in a recording, so the two exclude each other: no
/// recording starts with the fusion off, the switch cannot change during one (switching to what
/// it already is passes), and both work again once the recording stops.
#[test]
fn the_late_fusion_switch_and_recordings_exclude_each_other() {
    let p = Pipeline::new(Config::compact()).unwrap();
    let path = std::env::temp_dir().join(format!("liranet-fusion-switch-{}.lrec", std::process::id()));
    p.set_radar_acceleration(false).unwrap();
    let e = p.start_recording(&path).unwrap_err();
    assert!(e.to_string().contains("late radar fusion is switched off"), "{e}");
    assert!(p.recording_path().is_none());
    p.set_radar_acceleration(true).unwrap();
    p.start_recording(&path).unwrap();
    let e = p.set_radar_acceleration(false).unwrap_err();
    assert!(e.to_string().contains("while recording"), "{e}");
    p.set_radar_acceleration(true).unwrap();
    p.stop_recording().unwrap();
    p.set_radar_acceleration(false).unwrap();
    p.set_radar_acceleration(true).unwrap();
    let _ = std::fs::remove_file(&path);
}
