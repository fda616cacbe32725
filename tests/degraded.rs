//! Degraded operation (issue 11, point 3): what the inputs and run info say was present and
//! missing, flag by flag; the log messages about it (point 4); and the integrator findings of
//! point 8 that the safe Rust API shows (pose retention, non-finite points, empty radar frames,
//! the score threshold).

use std::sync::{Arc, Mutex};

use liranet::config::Config;
use liranet::features::degraded::*;
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::pipeline::Pipeline;
use liranet::sensors::{MapDtype, MapLayout, PointLayout};

fn identity() -> [f64; 16] {
    pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0))
}

fn lidar_bytes(points: &[[f32; 4]]) -> Vec<u8> {
    points.iter().flat_map(|p| p.iter().flat_map(|v| v.to_ne_bytes())).collect()
}

fn ring() -> Vec<[f32; 4]> {
    (0..100).map(|i| {
        let a = i as f32 * 0.0628;
        [10.0 * a.cos(), 10.0 * a.sin(), 0.5, 0.5]
    })
    .collect()
}

fn push_lidar(p: &Pipeline, t: i64) -> liranet::Result<()> {
    let pts = ring();
    p.push_lidar_bytes(t, &identity(), &lidar_bytes(&pts), pts.len(), &PointLayout::PACKED_XYZI)
}

fn push_radar(p: &Pipeline, t: i64, id: u32, n: usize) -> liranet::Result<()> {
    let det: Vec<u8> = (0..n).flat_map(|k| [20.0f32, k as f32, 0.0, 1.0, -3.0]).flat_map(|v| v.to_ne_bytes()).collect();
    p.push_radar_bytes(t, id, &identity(), &det, n, &PointLayout::PACKED_RADAR, false)
}

fn set_map(p: &Pipeline) {
    // 200 × 200 px at 0.5 m around the ego's path: the whole compact grid.
    let bytes = vec![255u8; 200 * 200 * 3];
    let mut pose = identity();
    pose[12] = -50.0;
    pose[13] = -50.0;
    p.set_map_bytes(200, 200, 3, MapDtype::U8, MapLayout::Hwc, &bytes, 0.5, &pose).unwrap();
}

/// The ego drives along x at 10 m/s: poses every 10 ms over [0, until_us].
fn poses(p: &Pipeline, until_us: i64) {
    for i in 0..=until_us / 10_000 {
        p.push_pose(i * 10_000, pose_xy_yaw(i as f64 * 0.1, 0.0, 0.0)).unwrap();
    }
}

/// Radar frame times of one 13 Hz radar (every 77 ms from `phase`) in `[0, until]`.
fn radar_times(phase: i64, until: i64) -> Vec<i64> {
    (0..).map(|k| phase + k * 77_000).take_while(|t| *t <= until).collect()
}

/// Pushes, in time order, poses every 10 ms over [0, until] (the ego along x at 10 m/s), lidar
/// sweeps at `lidar` and radar frames `(t, id, detections)`, each frame after the first pose at
/// or after its time.
fn feed(p: &Pipeline, until: i64, lidar: &[i64], radar: &[(i64, u32, usize)]) {
    // Sorted by the first pose time at or after the frame (a frame is pushed once a pose covers it).
    let key = |t: i64| (t + 9_999) / 10_000 * 10_000;
    let mut events: Vec<(i64, u8, i64, u32, usize)> = (0..=until / 10_000).map(|i| (i * 10_000, 0, i * 10_000, 0, 0)).collect();
    events.extend(lidar.iter().filter(|&&t| t <= until).map(|&t| (key(t), 1, t, 0, 0)));
    events.extend(radar.iter().filter(|f| f.0 <= until).map(|&(t, id, n)| (key(t), 2, t, id, n)));
    events.sort();
    for (_, kind, t, id, n) in events {
        match kind {
            0 => p.push_pose(t, pose_xy_yaw(t as f64 * 1e-5, 0.0, 0.0)).unwrap(),
            1 => push_lidar(p, t).unwrap(),
            _ => push_radar(p, t, id, n).unwrap(),
        }
    }
}

/// Lidar every 50 ms over [0, until] but at `lidar_skip`; 13 Hz radars as given by (id, stops
/// at µs), each with 3 detections a frame, radar `id`'s frames at `id·3 ms + k·77 ms`. (The
/// buffers keep 1 s before their newest frame, so a stream ends at or soon after the reference
/// times it is asked about.)
fn stream(radars: &[(u32, i64)], lidar_skip: &[i64], until: i64) -> Pipeline {
    let p = Pipeline::new(Config::compact()).unwrap();
    let lidar: Vec<i64> = (0..=40).map(|k| k * 50_000).filter(|t| !lidar_skip.contains(t)).collect();
    let mut radar = Vec::new();
    for &(id, stop) in radars {
        radar.extend(radar_times(id as i64 * 3_000, stop).into_iter().map(|t| (t, id, 3)));
    }
    feed(&p, until, &lidar, &radar);
    p
}

/// The newest time of `radar_times(phase, stop)` at or before `t`.
fn newest(phase: i64, stop: i64, t: i64) -> i64 {
    *radar_times(phase, stop.min(t)).last().unwrap()
}

#[test]
fn everything_present_is_not_degraded_and_each_radar_reports_its_newest_frame() {
    let p = stream(&[(1, 2_000_000), (2, 2_000_000)], &[], 2_000_000);
    set_map(&p);
    let t = 1_500_000;
    let i = p.inputs(t).unwrap().info;
    assert_eq!(i.degraded, 0, "{}", describe(i.degraded));
    assert_eq!(i.radar_sensors, vec![1, 2]);
    let got: Vec<(u32, Option<i64>, bool)> = i.radars.iter().map(|r| (r.sensor_id, r.newest_us, r.stale)).collect();
    assert_eq!(got, vec![(1, Some(newest(3_000, 2_000_000, t)), false), (2, Some(newest(6_000, 2_000_000, t)), false)]);
    assert_eq!(i.pose_extrapolated_us, 0);
    assert!(i.map_present);
}

#[test]
fn radar_removed_mid_stream_goes_stale_then_absent() {
    // The only radar stops at 1.0 s (its last frame: newest(3000, 1 s)); radar.stale_after_s is
    // 0.3 s and the radar history 0.5 s.
    let last = newest(3_000, 1_000_000, 1_000_000);
    let at = |t: i64| {
        let p = stream(&[(1, 1_000_000)], &[], t);
        set_map(&p);
        p.inputs(t).unwrap().info
    };
    // Within 0.3 s of the last frame: nothing missing.
    let i = at(last + 250_000 - (last + 250_000) % 50_000);
    assert!(i.radars[0].newest_us == Some(last) && !i.radars[0].stale);
    assert_eq!(i.degraded, 0, "{}", describe(i.degraded));
    // 0.3–0.5 s after it: stale, but its frames are still in the history.
    let t = last + 450_000 - (last + 450_000) % 50_000;
    assert!(t - last > 300_000 && t - last <= 500_000);
    let i = at(t);
    assert_eq!(i.degraded, RADAR_STALE);
    assert_eq!(i.radar_sensors, vec![1]);
    // More than 0.5 s after it: no radar at all, and still stale (it never came back).
    let i = at(1_700_000);
    assert_eq!(i.degraded, NO_RADAR | RADAR_STALE);
    assert!(i.radar_sensors.is_empty() && i.radar_points_per_sweep.iter().all(|n| *n == 0));
    assert_eq!((i.radars[0].sensor_id, i.radars[0].newest_us, i.radars[0].stale), (1, Some(last), true));
    // Before the radar's first frame it is not known at all.
    let p2 = Pipeline::new(Config::compact()).unwrap();
    poses(&p2, 1_000_000);
    push_lidar(&p2, 500_000).unwrap();
    push_radar(&p2, 600_000, 9, 1).unwrap();
    let i = p2.inputs(500_000).unwrap().info;
    assert!(i.radars.is_empty());
    assert_ne!(i.degraded & NO_RADAR, 0);
}

#[test]
fn one_radar_going_stale_while_another_lives_and_empty_frames_keep_a_radar_alive() {
    let p = Pipeline::new(Config::compact()).unwrap();
    set_map(&p);
    let lidar: Vec<i64> = (0..=40).map(|k| k * 50_000).collect();
    let mut radar: Vec<(i64, u32, usize)> = radar_times(3_000, 2_000_000).into_iter().map(|t| (t, 1, 3)).collect(); // alive
    radar.extend(radar_times(6_000, 1_000_000).into_iter().map(|t| (t, 2, 3))); // dies at 1 s
    radar.extend(radar_times(9_000, 2_000_000).into_iter().map(|t| (t, 3, 0))); // alive, sees nothing
    feed(&p, 2_000_000, &lidar, &radar);
    let t = 1_500_000;
    let i = p.inputs(t).unwrap().info;
    assert_eq!(i.degraded, RADAR_STALE, "{}", describe(i.degraded));
    let got: Vec<(u32, Option<i64>, bool)> = i.radars.iter().map(|r| (r.sensor_id, r.newest_us, r.stale)).collect();
    assert_eq!(got, vec![(1, Some(newest(3_000, 2_000_000, t)), false), (2, Some(newest(6_000, 1_000_000, t)), true), (3, Some(newest(9_000, 2_000_000, t)), false)]);
    // Radar 3 contributed frames but no points: every point is radar 1's (3 a frame).
    assert_eq!(i.radar_sensors, vec![1, 3]);
    let frames_1 = radar_times(3_000, t).into_iter().filter(|f| t - f < 500_000).count();
    assert_eq!(i.radar_points_per_sweep.iter().sum::<usize>(), 3 * frames_1);
}

#[test]
fn lidar_gaps_flag_missing_slots_and_no_lidar_is_no_data() {
    // Slot 2 of t = 1.5 s targets 1.3 s: without the sweeps at 1.25, 1.3 and 1.35 s it is empty.
    let gaps = [1_250_000, 1_300_000, 1_350_000];
    let p = stream(&[(1, 2_000_000)], &gaps, 1_500_000);
    set_map(&p);
    let i = p.inputs(1_500_000).unwrap().info;
    assert_eq!(i.degraded, LIDAR_SLOTS_MISSING);
    assert_eq!(i.lidar_timestamps_us, vec![Some(1_500_000), Some(1_400_000), None, Some(1_200_000), Some(1_100_000)]);
    let before = stream(&[(1, 2_000_000)], &gaps, 1_000_000);
    set_map(&before);
    assert_eq!(before.inputs(1_000_000).unwrap().info.degraded, 0);
    assert!(matches!(p.inputs(1_300_000), Err(liranet::Error::NoData(_))));
}

#[test]
fn map_absent_until_set() {
    let p = stream(&[(1, 2_000_000)], &[], 2_000_000);
    let i = p.inputs(1_500_000).unwrap().info;
    assert_eq!((i.degraded, i.map_present), (NO_MAP, false));
    set_map(&p);
    let i = p.inputs(1_500_000).unwrap().info;
    assert_eq!((i.degraded, i.map_present), (0, true));
}

#[test]
fn pose_extrapolated_by_how_much() {
    let p = Pipeline::new(Config::compact()).unwrap();
    poses(&p, 1_000_000);
    set_map(&p);
    for k in 0..=20 {
        push_lidar(&p, k * 50_000).unwrap();
        push_radar(&p, k * 50_000 + 1_000, 1, 1).unwrap();
    }
    // The sweep at 1.03 s is 30 ms past the newest pose (the limit is 50 ms).
    push_lidar(&p, 1_030_000).unwrap();
    let i = p.inputs(1_030_000).unwrap().info;
    assert_eq!((i.degraded, i.pose_extrapolated_us), (POSE_EXTRAPOLATED, 30_000));
    // A reference time on a pose: nothing extrapolated.
    let i = p.inputs(900_000).unwrap().info;
    assert_eq!((i.degraded, i.pose_extrapolated_us), (0, 0));
    // Once poses arrive past it, the same reference time is exact.
    p.push_pose(1_100_000, pose_xy_yaw(11.0, 0.0, 0.0)).unwrap();
    assert_eq!(p.inputs(1_030_000).unwrap().info.degraded, 0);
}

fn tiny_model(cfg: &Config, tag: &str) -> std::path::PathBuf {
    use liranet::model::network::LiRaNetConfig;
    let d = burn::prelude::Device::flex();
    let ncfg = LiRaNetConfig::for_runtime(cfg).with_lidar_stem([4, 4, 4]).with_blocks([4, 4, 4]).with_branch(2).with_features(4).with_roi_samples(4);
    let net = ncfg.init(&d);
    let path = std::env::temp_dir().join(format!("liranet-degraded-{tag}-{}.safetensors", std::process::id()));
    liranet::model::weights::save(&net, &ncfg, cfg, &path).unwrap();
    path
}

fn small_cfg() -> Config {
    let mut cfg = Config::compact();
    (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.8, 12.8, -12.8, 12.8);
    cfg
}

#[test]
fn a_run_without_radar_still_runs_and_reports_what_was_missing() {
    let cfg = small_cfg();
    let path = tiny_model(&cfg, "run");
    let p = Pipeline::new(cfg).unwrap();
    p.load_model(&path).unwrap();
    poses(&p, 1_200_000);
    for k in 0..=20 {
        push_lidar(&p, k * 50_000).unwrap();
    }
    let out = p.run(1_000_000).unwrap();
    assert_eq!(out.info.degraded, NO_RADAR | NO_MAP);
    assert_eq!(out.info, liranet::pipeline::InputsInfo { timings: out.info.timings, ..p.inputs(1_000_000).unwrap().info });
    // No lidar near the reference time (the last sweep is 100 ms before it): no run.
    assert!(matches!(p.run(1_100_000), Err(liranet::Error::NoData(_))));
    std::fs::remove_file(&path).ok();
}

#[test]
fn score_threshold_is_a_config_field_with_the_old_default() {
    assert_eq!(Config::compact().detection.score_threshold, 0.1);
    assert_eq!(liranet::decode::DecodeConfig::default().score_threshold, Config::compact().detection.score_threshold);
    // A config JSON without the section (as in every existing file) gets the default.
    let mut v: serde_json::Value = serde_json::from_str(&Config::compact().to_json()).unwrap();
    v.as_object_mut().unwrap().remove("detection");
    assert_eq!(Config::from_json(&v.to_string()).unwrap(), Config::compact());
    let cfg = small_cfg();
    let run = |path: &std::path::Path, threshold: f64| {
        let mut c = cfg.clone();
        c.detection.score_threshold = threshold;
        let p = Pipeline::new(c).unwrap();
        p.load_model(path).unwrap();
        poses(&p, 200_000);
        push_lidar(&p, 100_000).unwrap();
        // Boxes and scores (the trajectory header runs on another batch of ROIs per threshold).
        p.run(100_000).unwrap().detections.into_iter().map(|d| (d.bbox, d.score)).collect::<Vec<_>>()
    };
    // An untrained network often scores every cell alike (the cells the sweep misses all see the
    // same zeros, and a random init may leave the hit cells within rounding of them): draw fresh
    // weights until at least two scores differ, so that a threshold between them means something.
    let (path, all, tau) = (0..12)
        .find_map(|attempt| {
            let path = tiny_model(&cfg, &format!("score{attempt}"));
            let all = run(&path, 0.0);
            let mut scores: Vec<f64> = all.iter().map(|d| d.1).collect();
            scores.sort_by(|a, b| a.partial_cmp(b).unwrap());
            // A threshold between two distinct scores (scores come back rounded to f32).
            let k = (scores.len() / 2..scores.len()).chain(1..scores.len() / 2).find(|&k| scores[k] - scores[k - 1] > 1e-6);
            match k {
                Some(k) if all.len() > 2 => Some((path, all, 0.5 * (scores[k - 1] + scores[k]))),
                _ => {
                    std::fs::remove_file(&path).ok();
                    None
                }
            }
        })
        .expect("twelve random inits all scored every detection alike");
    // Greedy NMS in score order: a higher threshold returns exactly the objects at or above it.
    let want: Vec<_> = all.iter().filter(|d| d.1 >= tau).cloned().collect();
    assert_eq!(run(&path, tau), want);
    assert!(want.len() < all.len());
    let mut bad = cfg.clone();
    bad.detection.score_threshold = 1.0;
    assert!(matches!(bad.validate(), Err(liranet::Error::ConfigInvalid(m)) if m.starts_with("detection.score_threshold")));
    std::fs::remove_file(&path).ok();
}

#[test]
fn pose_history_retention_is_a_config_field_named_in_the_error() {
    let cfg = Config::compact();
    assert!((cfg.pose_history_s() - 1.6).abs() < 1e-12, "{}", cfg.pose_history_s());
    let sweep_at = |c: Config, t: i64| {
        let p = Pipeline::new(c).unwrap();
        poses(&p, 10_000_000);
        push_lidar(&p, t)
    };
    // 10 s of poses: the default keeps 1.6 s, so a sweep 2 s old is not covered, and the message
    // says how long the history is and which field sets it.
    match sweep_at(cfg.clone(), 8_000_000) {
        Err(liranet::Error::PoseNotCovered(m)) => assert!(m.contains("1.6 s") && m.contains("buffer.pose_history_s") && m.contains("buffer.max_poses"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert!(sweep_at(cfg.clone(), 8_500_000).is_ok());
    let mut long = cfg.clone();
    long.buffer.pose_history_s = Some(5.0);
    assert!(sweep_at(long.clone(), 8_000_000).is_ok());
    assert!(matches!(sweep_at(long, 4_900_000), Err(liranet::Error::PoseNotCovered(_))));
    let mut short = cfg;
    short.buffer.pose_history_s = Some(1.0);
    assert!(matches!(short.validate(), Err(liranet::Error::ConfigInvalid(m)) if m.starts_with("buffer.pose_history_s")));
}

#[test]
fn non_finite_points_are_skipped_and_counted_when_asked() {
    let mut pts = ring();
    pts[3][0] = f32::NAN;
    pts[50][2] = f32::INFINITY;
    pts[77][3] = f32::NAN; // intensity
    let bytes = lidar_bytes(&pts);
    let push = |c: Config| {
        let p = Pipeline::new(c).unwrap();
        poses(&p, 1_000_000);
        p.push_lidar_bytes(500_000, &identity(), &bytes, pts.len(), &PointLayout::PACKED_XYZI).map(|_| p)
    };
    assert!(matches!(push(Config::compact()), Err(liranet::Error::NonFinite(m)) if m.contains("point 3 field x")));
    let mut c = Config::compact();
    c.lidar.skip_non_finite = true;
    let p = push(c).unwrap();
    let i = p.inputs(500_000).unwrap().info;
    assert_eq!(i.lidar_points_skipped, vec![3, 0, 0, 0, 0]);
    assert_eq!(i.lidar_points_in_grid[0], pts.len() - 3);
}

#[test]
fn a_radar_frame_with_zero_detections_is_accepted() {
    let p = Pipeline::new(Config::compact()).unwrap();
    poses(&p, 1_000_000);
    push_lidar(&p, 500_000).unwrap();
    push_radar(&p, 450_000, 4, 0).unwrap();
    // It is a frame of its stream: the same timestamp again is a duplicate.
    assert!(matches!(push_radar(&p, 450_000, 4, 0), Err(liranet::Error::DuplicateTimestamp(_))));
    let i = p.inputs(500_000).unwrap().info;
    assert_eq!(i.radar_sensors, vec![4]);
    assert_eq!(i.radar_points_per_sweep.iter().sum::<usize>(), 0);
    assert_eq!(i.degraded & (NO_RADAR | RADAR_STALE), 0);
}

#[test]
fn degraded_inputs_and_late_frames_are_logged() {
    use liranet::log::{self, Level};
    let _l = log::test_lock();
    let got: Arc<Mutex<Vec<(Level, String)>>> = Arc::default();
    let g = got.clone();
    log::set_rate_limit(0, std::time::Duration::from_secs(1));
    log::set_sink(Some(Box::new(move |l, m| g.lock().unwrap().push((l, m.to_string())))));
    let p = Pipeline::new(Config::compact()).unwrap();
    poses(&p, 1_000_000);
    push_lidar(&p, 700_000).unwrap();
    p.inputs(777_000 - 77_000).unwrap(); // no radar, no map, slots missing
    push_lidar(&p, 750_000).unwrap(); // after that run: not late
    push_radar(&p, 690_000, 5, 1).unwrap(); // late: before the run at 700 ms
    log::set_sink(None);
    log::set_rate_limit(log::DEFAULT_BURST, std::time::Duration::from_millis(log::DEFAULT_WINDOW_MS as u64));
    let g = got.lock().unwrap();
    let mine = |needle: &str| g.iter().filter(|(_, m)| m.contains(needle)).cloned().collect::<Vec<_>>();
    let d = mine("degraded inputs at 700000 µs");
    assert_eq!(d.len(), 1, "{g:?}");
    assert_eq!(d[0].0, Level::Warn);
    assert!(d[0].1.contains("no radar") && d[0].1.contains("lidar slots missing") && d[0].1.contains("no map"), "{}", d[0].1);
    assert!(mine("lidar sweep at 750000 µs arrived after").is_empty());
    let late = mine("radar frame from sensor 5 at 690000 µs arrived after a run at 700000 µs");
    assert_eq!(late.len(), 1, "{g:?}");
    assert_eq!(late[0].0, Level::Warn);
}
