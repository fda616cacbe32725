//! Writes the hand-crafted seed inputs of every fuzz target into `fuzz/corpus/<target>/seed-*`
//! (deterministic: the same bytes on every run). `scripts/fuzz.sh --seeds` runs it; the
//! committed corpora are these seeds plus what `-merge=1` kept from the campaign.
//!
//! Usage: `make-seeds <corpus dir>`.

use std::path::{Path, PathBuf};

// The project's crates are compiled with SanitizerCoverage in this build (scripts/fuzz.sh);
// libFuzzer's runtime defines the coverage callbacks they call, so link it (its `main` is not
// used: this binary has its own).
extern crate libfuzzer_sys as _;

use liranet::Config;
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::model::network::LiRaNetConfig;
use liranet::model::weights;
use liranet_fuzz::Writer;
use liranet_tools::data::nuscenes::RadarPoint;
use liranet_tools::data::nuscenes::pcd::{encode_lidar_bin, encode_radar_pcd};
use liranet_tools::sim::scene::{Event, FrameLabels, Label, MapData, Scene, SceneConfig};

fn put(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join(format!("seed-{name}")), bytes).unwrap();
}

// ---- push: programs in the format fuzz_targets/push.rs reads ----

/// Op codes (the harness takes the byte % 12).
const POSE: u8 = 0;
const LIDAR: u8 = 2;
const RADAR: u8 = 4;
const MAP: u8 = 6;
const INPUTS: u8 = 7;
const MISC: u8 = 9;
const POSES: u8 = 10;
const RECREATE: u8 = 11;

/// Timestamp "the clock" (the newest pose pushed).
fn ts_clock(w: &mut Writer) {
    w.u8(0);
}
/// Identity extrinsic / pose (mode 7).
fn identity(w: &mut Writer) {
    w.u8(7);
}
/// A planar pose (mode 0): yaw (u16 turn fraction), x, y in units of `scale` (0.5 m for poses,
/// 0.01 m for extrinsics), z in 5 cm.
fn planar(w: &mut Writer, yaw: u16, x: i16, y: i16, z: i8) {
    w.u8(0).u16(yaw).i16(x).i16(y).u8(z as u8);
}
/// `n` poses `dt_us` apart from the clock, moving at `vx` (×0.5 m/s) with yaw rate `yr`
/// (×0.01 rad/s).
fn poses(w: &mut Writer, n: u8, dt_us: u16, vx: i8, yr: i8) {
    w.u8(POSES).u8(n - 1).u16(dt_us - 1).u8(vx as u8).u8(yr as u8);
}
/// A structured fill: `templates` (x, y in 0.25 m, z in 5 cm, value, fifth field in 0.5) repeated
/// with `drift` (×0.01 of the same units) per repetition; `special` injects special values.
fn fill(w: &mut Writer, templates: &[[i8; 5]], drift: [i8; 5], special: &[(u16, u8, u8)]) {
    w.u8(if special.is_empty() { 0 } else { 1 });
    w.u8(templates.len() as u8 - 1);
    for t in templates {
        for v in t {
            w.u8(*v as u8);
        }
    }
    for v in drift {
        w.u8(v as u8);
    }
    if !special.is_empty() {
        w.u8(special.len() as u8 - 1);
        for (i, f, k) in special {
            w.u16(*i).u8(*f).u8(*k);
        }
    }
}
/// A lidar sweep at the clock with layout mode `layout` (0 packed f32, 2 PCL, 3 packed f64,
/// 4 xyz only), `n` points (< 2048).
fn lidar(w: &mut Writer, layout: u8, n: u16, templates: &[[i8; 5]], drift: [i8; 5], special: &[(u16, u8, u8)]) {
    w.u8(LIDAR);
    ts_clock(w);
    identity(w);
    w.u8(layout);
    w.u8(2).u16(n);
    fill(w, templates, drift, special);
    w.u8(0);
}
/// A radar frame at the clock from sensor `sensor` (< 6), mounted at `mount` (yaw, x, y).
fn radar(w: &mut Writer, sensor: u8, compensated: bool, mount: (u16, i16, i16), layout: u8, n: u16, templates: &[[i8; 5]]) {
    w.u8(RADAR);
    ts_clock(w);
    w.u8(0).u8(sensor);
    w.u8(if compensated { 2 } else { 0 });
    planar(w, mount.0, mount.1, mount.2, 50);
    w.u8(layout);
    if n == 0 {
        w.u8(0);
    } else {
        w.u8(1).u8(2).u16(n);
    }
    fill(w, templates, [3, -2, 0, 0, 1], &[]);
    w.u8(0);
}
/// A `size`×`size` u8 (or f32) HWC map at 0.5 m/px, raster origin at (−16, −16) m.
fn map(w: &mut Writer, size: u8, f32_pixels: bool, chw: bool) {
    w.u8(MAP);
    w.u8(0).u8(size - 1).u8(0).u8(size - 1);
    w.u8(1); // channels: the config's
    w.u8(if f32_pixels { 2 } else { 0 });
    w.u8(if chw { 2 } else { 0 });
    w.u8(2); // 0.5 m/px
    planar(w, 0, -32, -32, 0);
    w.u8(0); // data_bytes exact
    w.u8(1).u8(6).u8(0x5A); // structured pixels
    if f32_pixels {
        w.u8(1); // no special value
    }
    w.u8(0);
}
fn inputs(w: &mut Writer) {
    w.u8(INPUTS);
    ts_clock(w);
    w.u32(6).u8(0);
}

const CAR: [[i8; 5]; 4] = [[40, 8, 10, 20, 0], [41, 8, 20, 30, 0], [40, 12, 14, 25, 0], [44, 10, 16, 10, 0]];
const GROUND: [[i8; 5]; 2] = [[-30, -30, 0, 5, 0], [-30, 20, 1, 5, 0]];
const DETS: [[i8; 5]; 3] = [[40, 8, 0, 10, 12], [-20, 4, 0, 3, -6], [12, -16, 0, 20, 0]];

fn push_seeds(dir: &Path) {
    // A stream as a car makes it: poses at 100 Hz, a lidar sweep every 100 ms, five radars,
    // inputs at each sweep; on each curated config.
    for sel in [0u8, 1, 3, 4, 5] {
        let mut w = Writer::new();
        w.u8(sel);
        if sel == 5 {
            map(&mut w, 32, false, false);
        }
        for k in 0..4 {
            poses(&mut w, 10, 10_000, 8, 3);
            lidar(&mut w, [0, 2, 3, 0][k], 600, &CAR, [2, 0, 1, 0, 0], &[]);
            lidar(&mut w, 4, 50, &GROUND, [5, 0, 0, 0, 0], &[]); // same time: refused (duplicate)
            for s in 0..5u8 {
                radar(&mut w, s, s % 2 == 0, (s as u16 * 13107, 200, 0), if s == 4 { 3 } else { 0 }, 6, &DETS);
            }
            if k == 1 {
                map(&mut w, 24, sel == 3, k % 2 == 1);
            }
            inputs(&mut w);
        }
        w.u8(MISC).u8(1).u8(1); // get_config, capacity len + 1
        w.u8(MISC).u8(2).u8(40); // last_error into 40 bytes
        w.u8(MISC).u8(0).u8(0); // run without weights
        put(dir, &format!("stream-config{sel}"), &w.out);
    }
    // Degraded: radar goes stale, lidar slots missing, pose extrapolated, empty radar frames.
    let mut w = Writer::new();
    w.u8(0);
    poses(&mut w, 30, 10_000, 4, 0);
    lidar(&mut w, 0, 300, &CAR, [1, 1, 0, 0, 0], &[]);
    radar(&mut w, 0, false, (0, 300, 0), 0, 0, &DETS);
    radar(&mut w, 1, false, (16384, 0, 100), 0, 4, &DETS);
    inputs(&mut w);
    poses(&mut w, 40, 10_000, 4, 0);
    radar(&mut w, 0, false, (0, 300, 0), 0, 0, &DETS);
    w.u8(LIDAR).u8(5).u16(30); // 30 ms after the newest pose: extrapolated
    identity(&mut w);
    w.u8(1).u8(2).u16(100);
    fill(&mut w, &CAR, [0, 1, 0, 0, 0], &[]);
    w.u8(0);
    w.u8(INPUTS).u8(5).u16(30).u32(9).u8(0);
    put(dir, "degraded", &w.out);
    // Refusals: non-finite points (with and without skip_non_finite), bad layouts, too many
    // points, stale and future timestamps, NULL pointers, a dead handle.
    for sel in [0u8, 1, 2] {
        let mut w = Writer::new();
        w.u8(sel);
        poses(&mut w, 20, 10_000, 2, 0);
        lidar(&mut w, 0, 40, &CAR, [1, 0, 0, 0, 0], &[(3, 0, 0), (7, 3, 1)]);
        lidar(&mut w, 0, 40, &CAR, [1, 0, 0, 0, 0], &[(5, 2, 3)]);
        // Arbitrary small layout: stride 20, scalar f32, offsets 0 4 8 -1.
        w.u8(LIDAR);
        ts_clock(&mut w);
        identity(&mut w);
        w.u8(5).u8(20).u8(0).u8(0).u8(4).u8(8).u8(0xFF);
        w.u8(0).u8(10);
        fill(&mut w, &GROUND, [0; 5], &[]);
        w.u8(0);
        // Stride above LIRANET_MAX_STRIDE.
        w.u8(LIDAR);
        ts_clock(&mut w);
        identity(&mut w);
        w.u8(7).u16(5000);
        w.u8(0).u8(3);
        fill(&mut w, &GROUND, [0; 5], &[]);
        w.u8(0);
        // Overlapping, misaligned offsets.
        w.u8(LIDAR);
        ts_clock(&mut w);
        identity(&mut w);
        w.u8(5).u8(16).u8(0).u8(0).u8(2).u8(8).u8(12);
        w.u8(0).u8(4);
        fill(&mut w, &GROUND, [0; 5], &[]);
        w.u8(0);
        // NULL points, NULL sweep.
        w.u8(LIDAR);
        ts_clock(&mut w);
        identity(&mut w);
        w.u8(0).u8(0).u8(5);
        fill(&mut w, &GROUND, [0; 5], &[]);
        w.u8(0xFF);
        w.u8(POSE).u8(7).i64(i64::MAX);
        planar(&mut w, 0, 0, 0, 0);
        w.u8(0);
        w.u8(POSE).u8(3).u16(5000); // older than the newest pose
        w.u8(5);
        for k in 0..16 {
            w.f64(if k % 5 == 0 { 2.0 } else { 0.0 }); // scaled: not rigid
        }
        w.u8(0);
        radar(&mut w, 0, false, (0, 0, 0), 0, 2000, &DETS);
        w.u8(RECREATE);
        poses(&mut w, 5, 1000, 0, 0);
        inputs(&mut w);
        put(dir, &format!("refusals-config{sel}"), &w.out);
    }
    // A config from the input (selector 7): radar off, one sweep.
    let mut v: serde_json::Value = serde_json::from_str(&Config::compact().to_json()).unwrap();
    v["lidar"]["x_min"] = (-4.0).into();
    v["lidar"]["x_max"] = 4.0.into();
    v["radar"]["enabled"] = false.into();
    let json = v.to_string();
    let mut w = Writer::new();
    w.u8(7).u16(json.len() as u16).bytes(json.as_bytes());
    poses(&mut w, 12, 10_000, 1, 1);
    lidar(&mut w, 1, 100, &CAR, [1, 0, 0, 0, 0], &[]);
    inputs(&mut w);
    put(dir, "config-from-input", &w.out);
}

// ---- config ----

fn config_seeds(dir: &Path) {
    let compact = Config::compact().to_json();
    put(dir, "compact", compact.as_bytes());
    put(dir, "nuscenes-paper", Config::nuscenes_paper().to_json().as_bytes());
    put(dir, "preset-compact", br#"{"preset":"compact"}"#);
    put(dir, "preset-paper", br#"{"preset": "nuscenes_paper"}"#);
    put(dir, "preset-unknown", br#"{"preset":"fast"}"#);
    put(dir, "empty", b"");
    put(dir, "null", b"null");
    let mut v: serde_json::Value = serde_json::from_str(&compact).unwrap();
    v["lidar"]["skip_non_finite"] = true.into();
    v["buffer"]["pose_history_s"] = 5.0.into();
    v["detection"]["score_threshold"] = 0.3.into();
    v["device"] = "auto".into();
    put(dir, "options", v.to_string().as_bytes());
    let mut bad = v.clone();
    bad["lidar"]["resolution_m"] = (-0.1).into();
    put(dir, "invalid-value", bad.to_string().as_bytes());
    let mut unknown = v.clone();
    unknown["lidar"]["colour"] = 3.into();
    put(dir, "unknown-field", unknown.to_string().as_bytes());
    let mut missing = v.clone();
    missing.as_object_mut().unwrap().remove("radar");
    put(dir, "missing-field", missing.to_string().as_bytes());
    let mut no_det = serde_json::from_str::<serde_json::Value>(&compact).unwrap();
    no_det.as_object_mut().unwrap().remove("detection");
    no_det["radar"]["max_distance_cells"] = serde_json::Value::Null;
    put(dir, "defaults", no_det.to_string().as_bytes());
}

// ---- weights ----

/// A narrow network (a few thousand parameters) for `cfg`.
fn narrow(cfg: &Config) -> LiRaNetConfig {
    LiRaNetConfig::for_runtime(cfg).with_lidar_stem([2, 2, 2]).with_blocks([2, 2, 2]).with_branch(1).with_features(2).with_roi_samples(3).with_map_stem(1).with_radar_spatial(2).with_radar_channels(1)
}

fn weights_seeds(dir: &Path, tmp: &Path) {
    let cfg = Config::compact();
    let device = liranet::model::device::device_for(liranet::config::DeviceKind::Cpu).unwrap();
    let mut files = Vec::new();
    for (name, ncfg) in [
        ("narrow", narrow(&cfg)),
        ("narrow-mtp", narrow(&cfg).with_modes(3).with_trajectory(Some(liranet::model::network::TrajectoryFormulation::Mtp))),
        ("narrow-calibrated", narrow(&cfg).with_scale_calibration(Some([1.25, 0.8]))),
    ] {
        let net = ncfg.init(&device);
        let p = tmp.join(format!("{name}.safetensors"));
        weights::save(&net, &ncfg, &cfg, &p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        weights::load_bytes(bytes.clone(), name, &cfg, &device).unwrap_or_else(|e| panic!("seed {name} does not load: {e}"));
        put(dir, name, &bytes);
        files.push(bytes);
    }
    // For another config (refused at the last check), and cut short.
    let mut paper_like = Config::compact();
    paper_like.lidar.resolution_m = 0.5;
    let ncfg = narrow(&paper_like);
    let p = tmp.join("other.safetensors");
    weights::save(&ncfg.init(&device), &ncfg, &paper_like, &p).unwrap();
    put(dir, "other-config", &std::fs::read(&p).unwrap());
    let b = &files[0];
    put(dir, "truncated", &b[..b.len() / 2]);
}

// ---- scene ----

fn pack_scene(dir: &Path) -> Vec<u8> {
    let f = |n: &str| std::fs::read(dir.join(n)).unwrap();
    let (s, m, l, st) = (f("scene.json"), f("map.bin"), f("labels.json"), f("stream.bin"));
    let mut w = Writer::new();
    w.u32(s.len() as u32).u32(m.len() as u32).u32(l.len() as u32).bytes(&s).bytes(&m).bytes(&l).bytes(&st);
    w.out
}

fn scene_seeds(dir: &Path, tmp: &Path) {
    // A simulated scene, cut down: 0.3 s, every sweep thinned to 24 points, radar frames to 3,
    // a 6 × 5 map, two labelled frames.
    let sim = Scene::simulate(&SceneConfig::new(3, 0.3));
    let mut events: Vec<Event> = sim
        .events
        .iter()
        .map(|e| match e {
            Event::Lidar { t, extrinsic, points } => Event::Lidar { t: *t, extrinsic: *extrinsic, points: points.iter().step_by(points.len().div_ceil(24).max(1)).copied().collect() },
            Event::Radar { t, sensor, extrinsic, points } => Event::Radar { t: *t, sensor: *sensor, extrinsic: *extrinsic, points: points.iter().take(3).copied().collect() },
            p => p.clone(),
        })
        .collect();
    events.retain(|e| !matches!(e, Event::Pose { t, .. } if t % 50_000 != 0));
    let map = MapData { width: 6, height: 5, mpp: 0.5, pose: pose_to_col_major(&pose_xy_yaw(-10.0, -5.0, 0.0)), data: (0..90).map(|i| (i * 37 % 256) as u8).collect() };
    let labels: Vec<FrameLabels> = sim.labels.iter().take(2).cloned().map(|mut l| {
        l.objects.truncate(1);
        l
    }).collect();
    let scene = Scene { seed: 3, seconds: 0.3, events, labels, map, world: None };
    let d = tmp.join("scene-sim");
    scene.write(&d).unwrap();
    Scene::read(&d).expect("seed scene reads");
    put(dir, "simulated", &pack_scene(&d));
    // Hand-made: one pose, one lidar sweep of two points, one radar frame, a 1 × 1 map.
    let pose = pose_to_col_major(&pose_xy_yaw(1.0, 2.0, 0.5));
    let label = Label { id: 1, class: 0, x: 5.0, y: 1.0, yaw: 0.1, length: 4.5, width: 1.9, height: 1.5, speed: 3.0, accel: 0.0, yaw_rate: 0.0, moving: true, future: vec![Some([6.5, 1.0]), None], lidar_points: 2, radar_points: 1 };
    let scene = Scene {
        seed: 1,
        seconds: 0.1,
        events: vec![
            Event::Pose { t: 0, pose },
            Event::Lidar { t: 100_000, extrinsic: pose, points: vec![[1.0, 2.0, 0.5, 9.0], [-3.0, 0.25, 1.0, 0.0]] },
            Event::Radar { t: 100_000, sensor: 2, extrinsic: pose, points: vec![[10.0, 1.0, 0.5, 5.0, -2.5]] },
            Event::Radar { t: 120_000, sensor: 4, extrinsic: pose, points: vec![] },
        ],
        labels: vec![FrameLabels { t_us: 100_000, ego_pose: pose, objects: vec![label] }],
        map: MapData { width: 1, height: 1, mpp: 1.0, pose, data: vec![1, 2, 3] },
        world: None,
    };
    let d = tmp.join("scene-hand");
    scene.write(&d).unwrap();
    Scene::read(&d).expect("seed scene reads");
    put(dir, "hand", &pack_scene(&d));
}

// ---- pcd ----

fn pcd_seeds(dir: &Path) {
    let p = |x: f32, y: f32, dyn_prop: i8, invalid: i8, ambig: i8| RadarPoint { x, y, z: 0.5, dyn_prop, id: 3, rcs: 7.5, vx: 1.5, vy: -0.5, vx_comp: 0.25, vy_comp: 0.0, is_quality_valid: 1, ambig_state: ambig, x_rms: 3, y_rms: 4, invalid_state: invalid, pdh0: 1, vx_rms: 2, vy_rms: 5 };
    let pts = [p(10.5, -2.0, 0, 0, 3), p(1.0, 1.0, 7, 16, 1), p(0.0, 0.0, 2, 0, 3)];
    let mut radar = vec![0u8];
    radar.extend(encode_radar_pcd(&pts, b"\n"));
    put(dir, "radar", &radar);
    let mut empty = vec![0u8];
    empty.extend(encode_radar_pcd(&[], b"\n"));
    put(dir, "radar-empty", &empty);
    // Hand-written header: comments, the ".7" spelling, no trailing byte.
    let enc = encode_radar_pcd(&pts[..1], b"");
    let text = String::from_utf8_lossy(&enc[..enc.len() - 43]).replace("VERSION 0.7", "# a comment\n\nVERSION .7");
    let mut hand = vec![2u8];
    hand.extend(text.as_bytes());
    hand.extend(&enc[enc.len() - 43..]);
    put(dir, "radar-hand", &hand);
    let mut ascii = vec![4u8];
    ascii.extend(String::from_utf8_lossy(&enc[..enc.len() - 43]).replace("DATA binary", "DATA ascii").as_bytes());
    put(dir, "radar-ascii", &ascii);
    let mut lidar = vec![1u8];
    lidar.extend(encode_lidar_bin(&[[1.0, 2.0, 3.0, 40.0, 0.0], [-5.5, 0.25, -1.0, 3.0, 31.0], [f32::NAN, 0.0, 0.0, 0.0, 1.0]]));
    put(dir, "lidar", &lidar);
}

// ---- recording ----

/// A recording made through the C ABI: a context (compact preset, no weights) recording poses,
/// lidar sweeps, radar frames (one empty), a map and inputs calls; then cut and single records.
fn recording_seeds(dir: &Path, tmp: &Path) {
    use liranet::ffi::context::*;
    use liranet::ffi::inputs::*;
    use liranet::ffi::push::*;
    use liranet::ffi::recording::*;
    use liranet::ffi::status::liranet_status::LIRANET_STATUS_OK;
    let path = tmp.join("seed.lrec");
    let cpath = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    let mut ctx = std::ptr::null_mut();
    assert_eq!(liranet_context_create(std::ptr::null(), std::ptr::null(), &mut ctx), LIRANET_STATUS_OK);
    assert_eq!(liranet_context_start_recording(ctx, cpath.as_ptr()), LIRANET_STATUS_OK);
    let ident = pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0));
    let pixels: Vec<u8> = (0..4 * 4 * 3).map(|i| (i * 21 % 256) as u8).collect();
    let map = liranet_map_raster { width: 4, height: 4, channels: 3, dtype: LIRANET_MAP_U8, layout: LIRANET_MAP_HWC, meters_per_pixel: 2.0, pose: pose_to_col_major(&pose_xy_yaw(-4.0, -4.0, 0.0)), data: pixels.as_ptr() as *const _, data_bytes: pixels.len() };
    assert_eq!(liranet_set_map(ctx, &map), LIRANET_STATUS_OK);
    for k in 0..3i64 {
        for j in 0..5 {
            let t = k * 100_000 + j * 20_000;
            let p = pose_to_col_major(&pose_xy_yaw(t as f64 * 1e-5, 0.0, 0.01 * k as f64));
            assert_eq!(liranet_push_pose(ctx, t, p.as_ptr()), LIRANET_STATUS_OK);
        }
        let t = k * 100_000 + 80_000;
        let pts: [f32; 12] = [5.0, 1.0, 0.5, 10.0, -3.0, 2.0, 1.0, 4.0, 12.0, -6.0, 0.2, 1.0];
        let sweep = liranet_lidar_sweep { timestamp_us: t, extrinsic: ident, points: pts.as_ptr() as *const _, num_points: 3, layout: liranet_lidar_layout_packed_xyzi() };
        assert_eq!(liranet_push_lidar(ctx, &sweep), LIRANET_STATUS_OK);
        let dets: [f32; 10] = [8.0, 1.0, 0.3, 5.0, -2.0, 20.0, -4.0, 0.5, 12.0, 3.5];
        let frame = liranet_radar_frame { timestamp_us: t, sensor_id: k as u32 % 2, flags: (k as u32) & 1, extrinsic: ident, points: dets.as_ptr() as *const _, num_points: if k == 1 { 0 } else { 2 }, layout: liranet_radar_layout_packed() };
        assert_eq!(liranet_push_radar(ctx, &frame), LIRANET_STATUS_OK);
        let mut inputs = std::ptr::null_mut();
        assert_eq!(liranet_compute_inputs(ctx, t, &mut inputs), LIRANET_STATUS_OK);
        liranet_inputs_destroy(inputs);
    }
    assert_eq!(liranet_context_stop_recording(ctx), LIRANET_STATUS_OK);
    assert_eq!(liranet_context_destroy(ctx), LIRANET_STATUS_OK);
    let bytes = std::fs::read(&path).unwrap();
    let c = liranet::recording::read(&bytes).expect("the seed recording reads");
    assert_eq!(c.stop, liranet::recording::Stop::Complete);
    let with = |mode: u8, b: &[u8]| [&[mode][..], b].concat();
    put(dir, "complete", &with(0, &bytes));
    put(dir, "complete-crc", &with(1, &bytes));
    let (mid, _) = c.records[c.records.len() / 2];
    put(dir, "cut-mid-record", &with(0, &bytes[..mid as usize + 7]));
    put(dir, "cut-after-record", &with(1, &bytes[..mid as usize]));
    // Each kind of record body alone (mode 2: parse_record).
    let mut kinds = std::collections::BTreeSet::new();
    for (at, _) in &c.records {
        let at = *at as usize;
        let n = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let body = &bytes[at + 4..at + 4 + n];
        if kinds.insert(body[0]) {
            put(dir, &format!("record-kind{}", body[0]), &with(2, body));
        }
    }
}

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).expect("usage: make-seeds <corpus dir>"));
    let tmp = std::env::temp_dir().join(format!("liranet-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    push_seeds(&out.join("push"));
    config_seeds(&out.join("config"));
    weights_seeds(&out.join("weights"), &tmp);
    scene_seeds(&out.join("scene"), &tmp);
    pcd_seeds(&out.join("pcd"));
    recording_seeds(&out.join("recording"), &tmp);
    std::fs::remove_dir_all(&tmp).ok();
    eprintln!("seeds written under {}", out.display());
}
