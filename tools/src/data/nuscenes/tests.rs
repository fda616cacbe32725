//! Round trip simulate → export → read against the native scene, and one test per kind of bad
//! input. The fixture is one 3 s scene exported once per test binary.

use std::path::PathBuf;
use std::sync::OnceLock;

use serde_json::Value;

use super::export::{export, SceneSummary};
use super::tables::{CATEGORIES, RADAR_CHANNELS};
use super::*;
use crate::sim::scene::{Scene, SceneConfig};

const VERSION: &str = "v1.0-mini";

struct Fixture {
    root: PathBuf,
    scene: Scene,
    summary: SceneSummary,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        // One fixed folder (recreated each run) so runs do not accumulate copies.
        let root = std::env::temp_dir().join("liranet-nuscenes-test");
        let _ = std::fs::remove_dir_all(&root);
        let scene = Scene::simulate(&SceneConfig::new(7, 3.0));
        let summary = export(std::slice::from_ref(&scene), &root, VERSION).expect("export").remove(0);
        Fixture { root, scene, summary }
    })
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

#[test]
fn nuscenes_round_trip_matches_native_scene() {
    let fx = fixture();
    let db = NuScenes::load(&fx.root, VERSION).unwrap();
    assert_eq!(db.scene.len(), 1);
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    let world = fx.scene.world.as_ref().unwrap();
    let off = fx.summary.offset;

    // Sensor frames: the same frames, in the same order, with the same extrinsics and points.
    let events: Vec<Event> = st.events(&db, &ReplayOptions::default()).collect::<Result<_>>().unwrap();
    let native: Vec<&Event> = fx.scene.events.iter().filter(|e| !matches!(e, Event::Pose { .. })).collect();
    let read: Vec<&Event> = events.iter().filter(|e| !matches!(e, Event::Pose { .. })).collect();
    assert_eq!(read.len(), native.len());
    let (mut n_lidar, mut n_radar) = (0, 0);
    for (a, b) in read.iter().zip(&native) {
        match (a, b) {
            (Event::Lidar { t, extrinsic, points }, Event::Lidar { t: t2, extrinsic: e2, points: p2 }) => {
                assert_eq!(t, t2);
                assert!(extrinsic.iter().zip(e2.iter()).all(|(x, y)| (x - y).abs() < 1e-12));
                assert_eq!(points, p2, "lidar at {t}");
                n_lidar += 1;
            }
            (Event::Radar { t, sensor, extrinsic, points }, Event::Radar { t: t2, sensor: s2, extrinsic: e2, points: p2 }) => {
                assert_eq!((t, sensor), (t2, s2));
                assert!(extrinsic.iter().zip(e2.iter()).all(|(x, y)| (x - y).abs() < 1e-12), "{extrinsic:?} vs {e2:?}");
                assert_eq!(points.len(), p2.len());
                for (p, q) in points.iter().zip(p2) {
                    assert_eq!(&p[..4], &q[..4]);
                    // radial velocity re-projected from (vx, vy): float32 precision
                    assert!((p[4] - q[4]).abs() <= 1e-5 * q[4].abs().max(1.0), "{} vs {}", p[4], q[4]);
                }
                n_radar += 1;
            }
            _ => panic!("frame kinds differ: {:?} vs {:?}", a.t(), b.t()),
        }
    }
    assert_eq!(n_lidar, fx.scene.labels.len());
    assert!(n_radar > 5 * 30);

    // Poses: before every frame, the ego's true pose at the frame's time, shifted by the offset.
    for e in &events {
        if let Event::Pose { t, pose } = e {
            let s = world.state_at(0, *t as f64 * 1e-6);
            assert!((pose[12] - off[0] - s.pos[0]).abs() < 1e-3 && (pose[13] - off[1] - s.pos[1]).abs() < 1e-3, "pose at {t}");
            assert!(wrap(pose[1].atan2(pose[0]) - s.yaw).abs() < 1e-4);
            assert!(pose[14].abs() < 1e-12);
        }
    }
    // Each sensor frame's pose is exactly the one pushed before it.
    let mut last_pose = None;
    for e in &events {
        match e {
            Event::Pose { t, .. } => last_pose = Some(*t),
            other => assert_eq!(last_pose, Some(other.t())),
        }
    }

    // Keyframes: every 0.5 s, all six channels, the native labels.
    let key_labels: Vec<&FrameLabels> = fx.scene.labels.iter().filter(|l| l.t_us % 500_000 == 0).collect();
    assert_eq!(st.keyframes.len(), key_labels.len());
    assert_eq!(st.keyframes.len(), 6);
    for s in db.scene_samples(0) {
        assert_eq!(db.sample_key[*s].len(), 1 + RADAR_CHANNELS.len());
    }
    for (ki, (kf, nat)) in st.keyframes.iter().zip(&key_labels).enumerate() {
        assert_eq!(kf.lidar_t_us, nat.t_us);
        assert_eq!(kf.t_us, nat.t_us);
        let fl = kf.to_frame_labels();
        assert_eq!(fl.objects.len(), nat.objects.len());
        let vehicles: Vec<&BoxLabel> = kf.vehicles().collect();
        for ((o, n), b) in fl.objects.iter().zip(&nat.objects).zip(&vehicles) {
            assert!((o.x - off[0] - n.x).abs() < 1e-9 && (o.y - off[1] - n.y).abs() < 1e-9);
            assert!(wrap(o.yaw - n.yaw).abs() < 1e-9);
            assert_eq!((o.length, o.width, o.height, o.class), (n.length, n.width, n.height, n.class));
            assert_eq!((o.lidar_points, o.radar_points), (n.lidar_points, n.radar_points));
            // The box in the keyframe's ego frame, against the native label's own conversion.
            let e = nat.world_to_ego([n.x, n.y]);
            assert!((b.centre_ego[0] - e[0]).abs() < 1e-6 && (b.centre_ego[1] - e[1]).abs() < 1e-6);
            assert!((b.centre_ego[2] - n.height / 2.0).abs() < 1e-9);
            assert!(wrap(b.yaw_ego - (n.yaw - nat.ego_yaw())).abs() < 1e-9);
            // Futures: where the object stays labelled at the following keyframes, the native
            // future; after its annotations end, none.
            for k in 1..=6usize {
                let labelled_through = (1..=k).all(|j| key_labels.get(ki + j).is_some_and(|l| l.objects.iter().any(|x| x.id == n.id)));
                match (labelled_through, o.future[k - 1], n.future[k - 1]) {
                    (true, Some(f), Some(g)) => assert!((f[0] - off[0] - g[0]).abs() < 1e-6 && (f[1] - off[1] - g[1]).abs() < 1e-6, "future {k} of {}", n.id),
                    (false, None, _) => {}
                    other => panic!("future {k} of object {} at keyframe {ki}: {other:?}", n.id),
                }
                if let (Some(fe), Some(g)) = (b.future_ego[k - 1], n.future[k - 1]) {
                    let ge = nat.world_to_ego(g);
                    assert!((fe[0] - ge[0]).abs() < 1e-6 && (fe[1] - ge[1]).abs() < 1e-6);
                }
            }
        }
    }

    // Map: the drivable area read back at the simulator's pixel centres around the path.
    let bm = db.load_basemap(st.map_token.as_ref().unwrap()).unwrap();
    let m = &fx.scene.map;
    let e0 = fx.scene.labels[0].ego_pose;
    let (mut same, mut total, mut drivable) = (0, 0, 0);
    for j in 0..m.height {
        for i in 0..m.width {
            let (wx, wy) = (m.pose[12] + i as f64 * m.mpp, m.pose[13] + j as f64 * m.mpp);
            if (wx - e0[12]).abs() > 60.0 || (wy - e0[13]).abs() > 60.0 {
                continue;
            }
            let want = m.data[(j * m.width + i) * 3] > 0;
            total += 1;
            drivable += want as usize;
            same += ((bm.value_at(wx + off[0], wy + off[1]) > 0) == want) as usize;
        }
    }
    assert_eq!(same, total, "map pixels differ");
    assert!(drivable > total / 20, "{drivable} of {total} drivable");
    let md = db.scene_map(&st, 20.0, 0.5).unwrap().unwrap();
    assert!(md.data.chunks(3).any(|p| p[0] == 255));
}

/// Share of the `ch` pixels of raster `a` that have a `ch` pixel of raster `b` within `r` pixels
/// (both 0.5 m/px HWC maps; `b`'s frame is `a`'s shifted by `shift` metres).
fn near_share(a: &crate::sim::scene::MapData, b: &crate::sim::scene::MapData, shift: [f64; 2], ch: usize, r: i64) -> (usize, usize) {
    let (mut near, mut total) = (0, 0);
    for j in 0..a.height {
        for i in 0..a.width {
            if a.data[(j * a.width + i) * 3 + ch] == 0 {
                continue;
            }
            let (wx, wy) = (a.pose[12] + i as f64 * a.mpp + shift[0], a.pose[13] + j as f64 * a.mpp + shift[1]);
            let (bi, bj) = (((wx - b.pose[12]) / b.mpp).round() as i64, ((wy - b.pose[13]) / b.mpp).round() as i64);
            if bi < r || bj < r || bi + r >= b.width as i64 || bj + r >= b.height as i64 {
                continue;
            }
            total += 1;
            let hit = (-r..=r).any(|dj| (-r..=r).any(|di| b.data[(((bj + dj) as usize) * b.width + (bi + di) as usize) * 3 + ch] > 0));
            near += hit as usize;
        }
    }
    (near, total)
}

#[test]
fn nuscenes_map_has_the_simulators_centrelines_and_boundaries() {
    // The exporter writes the map expansion (lane centrelines as arcline paths); the reader
    // discretises them into channel 1 and draws channel 2 where the drivable area ends.
    let fx = fixture();
    let db = NuScenes::load(&fx.root, VERSION).unwrap();
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    let e = db.load_expansion(&st.location).unwrap().expect("the export writes a map expansion");
    assert!(e.version.as_str() >= "1.3" && e.lanes.len() > 10, "{} lanes", e.lanes.len());
    let md = db.scene_map(&st, 40.0, 0.5).unwrap().unwrap();
    let native = &fx.scene.map;
    let off = fx.summary.offset;
    // Centrelines: the same lanes, as 2 m chords, drawn with the same 0.15 m disc. That style
    // marks a pixel only where the line passes within 0.3 px of its centre, so a line running
    // half-way between pixel centres leaves gaps — in the simulator's raster too — and a few
    // millimetres of chord error move some gaps. Within 2 px (1 m; lanes are 3.5 m apart, so a
    // neighbouring lane never counts) every pixel should have a partner but for such gaps.
    let (near, total) = near_share(native, &md, off, 1, 2);
    eprintln!("centrelines: {near} of {total} native pixels near a dataset one");
    assert!(total > 200 && near * 100 >= total * 90, "native centreline pixels with a dataset one within 2 px: {near} of {total}");
    let (near, total) = near_share(&md, native, [-off[0], -off[1]], 1, 2);
    eprintln!("centrelines: {near} of {total} dataset pixels near a native one");
    assert!(total > 200 && near * 100 >= total * 85, "dataset centreline pixels near a native one: {near} of {total}");
    // Boundaries: the simulator's are the outer edges of the outermost lanes, the reader's the
    // edge of the drivable area — where both exist they coincide within a pixel or two.
    let (near, total) = near_share(native, &md, off, 2, 2);
    eprintln!("boundaries: {near} of {total} native pixels near a dataset one");
    assert!(total > 100 && near * 100 >= total * 80, "native boundary pixels near a dataset one: {near} of {total}");
}

#[test]
fn nuscenes_stats_count_what_the_native_scene_holds() {
    let fx = fixture();
    let db = NuScenes::load(&fx.root, VERSION).unwrap();
    let s = stats::stats(&db).unwrap();
    let ev = &fx.scene.events;
    let lidar: Vec<usize> = ev.iter().filter_map(|e| if let Event::Lidar { points, .. } = e { Some(points.len()) } else { None }).collect();
    assert_eq!(s["scenes"], 1);
    assert_eq!(s["sample_data"]["LIDAR_TOP"], lidar.len());
    assert_eq!(s["lidar_points"], lidar.iter().sum::<usize>());
    let keys: Vec<&FrameLabels> = fx.scene.labels.iter().filter(|l| l.t_us % 500_000 == 0).collect();
    assert_eq!(s["samples"], keys.len());
    let anns: usize = keys.iter().map(|l| l.objects.len()).sum();
    assert_eq!(s["annotations"], anns);
    assert_eq!(s["vehicle_annotations"], anns);
    for (id, ch) in RADAR_CHANNELS.iter().enumerate() {
        let frames: Vec<usize> = ev.iter().filter_map(|e| if let Event::Radar { sensor, points, .. } = e { (*sensor == id as u32).then_some(points.len()) } else { None }).collect();
        assert_eq!(s["sample_data"][ch], frames.len());
        let all = frames.iter().sum::<usize>() as f64;
        assert_eq!(s["radar_points"][ch]["all"].as_f64(), Some(all));
        // ~4 % invalid, ~2 % ambiguous, ~2 % "stopped", hashed independently: ~7.8 % removed.
        let kept = s["radar_points"][ch]["default_filtered"].as_f64().unwrap() / all;
        assert!((0.85..0.97).contains(&kept), "{ch}: {kept}");
    }
    assert_eq!(s["map_present"], true);
    db.check_files(&db.scene_stream(0, &FutureSpec::default()).unwrap()).unwrap();
    let d = stats::dump(&db).unwrap();
    assert_eq!(d["files"].as_array().unwrap().len() as u64, s["sample_data"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum::<u64>());
    assert_eq!(d["keyframes"].as_array().unwrap().len(), keys.len());
}

#[test]
fn nuscenes_vehicle_class_is_the_papers() {
    let vehicles: Vec<&str> = CATEGORIES.iter().copied().filter(|c| VehicleClass::from_category(c).is_some()).collect();
    assert_eq!(vehicles, ["vehicle.bus.bendy", "vehicle.bus.rigid", "vehicle.car", "vehicle.construction", "vehicle.trailer", "vehicle.truck"]);
    for c in ["vehicle.bicycle", "vehicle.motorcycle", "vehicle.emergency.ambulance", "vehicle.emergency.police", "vehicle", "vehicle.car.extra", "human.pedestrian.adult", "car"] {
        assert_eq!(VehicleClass::from_category(c), None, "{c}");
    }
    for v in vehicles {
        assert_eq!(VehicleClass::from_category(v).unwrap().category(), v);
    }
    assert_eq!(VehicleClass::from_category("vehicle.bus.bendy").unwrap().native_id(), 2);
    assert_eq!(VehicleClass::from_category("vehicle.trailer").unwrap().native_id(), 1);
    assert_eq!(VehicleClass::from_category("vehicle.car").unwrap().native_id(), 0);
}

/// A copy of the fixture's tables (no data files) under `name`, with `edit` applied to the parsed
/// tables (table name → JSON array; removing a key removes the file).
fn tables_copy(name: &str, edit: impl FnOnce(&mut serde_json::Map<String, Value>)) -> PathBuf {
    let fx = fixture();
    let root = fx.root.with_file_name(format!("{}-{name}", fx.root.file_name().unwrap().to_string_lossy()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join(VERSION)).unwrap();
    let mut t = serde_json::Map::new();
    for table in tables::TABLES {
        let v: Value = serde_json::from_slice(&std::fs::read(fx.root.join(VERSION).join(format!("{table}.json"))).unwrap()).unwrap();
        t.insert(table.to_string(), v);
    }
    edit(&mut t);
    for (table, v) in t {
        std::fs::write(root.join(VERSION).join(format!("{table}.json")), serde_json::to_vec(&v).unwrap()).unwrap();
    }
    root
}

fn arr<'a>(t: &'a mut serde_json::Map<String, Value>, table: &str) -> &'a mut Vec<Value> {
    t.get_mut(table).unwrap().as_array_mut().unwrap()
}

#[test]
fn nuscenes_bad_missing_table() {
    let root = tables_copy("missing-table", |t| {
        t.remove("sample_data");
    });
    match NuScenes::load(&root, VERSION) {
        Err(NuscError::MissingTable { table: "sample_data", path }) => assert!(path.ends_with("v1.0-mini/sample_data.json")),
        other => panic!("{other:?}"),
    }
    // a missing map table is not an error: no map
    let root = tables_copy("no-map", |t| {
        t.remove("map");
    });
    let db = NuScenes::load(&root, VERSION).unwrap();
    assert_eq!(db.scene_stream(0, &FutureSpec::default()).unwrap().map_token, None);
    // a table that is not JSON of the schema names the file
    let root = tables_copy("bad-json", |t| {
        arr(t, "sample")[0]["timestamp"] = Value::String("soon".into());
    });
    let e = NuScenes::load(&root, VERSION).unwrap_err();
    assert!(matches!(&e, NuscError::BadTable { table: "sample", .. }) && e.to_string().contains("sample.json"), "{e}");
}

#[test]
fn nuscenes_bad_dangling_token() {
    let mut owner = String::new();
    let root = tables_copy("dangling", |t| {
        let sd = &mut arr(t, "sample_data")[3];
        owner = sd["token"].as_str().unwrap().to_string();
        sd["ego_pose_token"] = Value::String("0123456789abcdef0123456789abcdef".into());
    });
    match NuScenes::load(&root, VERSION) {
        Err(e @ NuscError::DanglingToken { .. }) => {
            let NuscError::DanglingToken { table, owner: o, field, token, target } = &e else { unreachable!() };
            assert_eq!((*table, o.as_str(), *field, token.as_str(), *target), ("sample_data", owner.as_str(), "ego_pose_token", "0123456789abcdef0123456789abcdef", "ego_pose"));
            assert!(e.to_string().contains("0123456789abcdef0123456789abcdef"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn nuscenes_bad_non_unit_quaternion() {
    let mut tok = String::new();
    let root = tables_copy("quaternion", |t| {
        let p = &mut arr(t, "ego_pose")[2];
        tok = p["token"].as_str().unwrap().to_string();
        p["rotation"] = serde_json::json!([1.0, 0.2, 0.0, 0.0]);
    });
    match NuScenes::load(&root, VERSION) {
        Err(NuscError::NonUnitQuaternion { table: "ego_pose", token, norm, .. }) => {
            assert_eq!(token, tok);
            assert!((norm - 1.04f64.sqrt()).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let root = tables_copy("quaternion-ann", |t| {
        arr(t, "sample_annotation")[0]["rotation"] = serde_json::json!([0.5, 0.5, 0.5, 0.0]);
    });
    assert!(matches!(NuScenes::load(&root, VERSION), Err(NuscError::NonUnitQuaternion { table: "sample_annotation", .. })));
}

#[test]
fn nuscenes_bad_chain_out_of_time_order() {
    let (mut moved, mut after) = (String::new(), String::new());
    let root = tables_copy("chain", |t| {
        let sd = arr(t, "sample_data");
        let k = sd.iter().position(|r| r["prev"] != "" && r["next"] != "").unwrap();
        let next = sd[k]["next"].as_str().unwrap().to_string();
        let nt = sd.iter().find(|r| r["token"] == next.as_str()).unwrap()["timestamp"].as_i64().unwrap();
        moved = sd[k]["token"].as_str().unwrap().to_string();
        after = next;
        sd[k]["timestamp"] = Value::from(nt + 1);
    });
    match NuScenes::load(&root, VERSION) {
        Err(NuscError::ChainOutOfOrder { table: "sample_data", token, prev_token, t_us, prev_t_us, .. }) => {
            assert_eq!((token.as_str(), prev_token.as_str()), (after.as_str(), moved.as_str()));
            assert_eq!(prev_t_us, t_us + 1);
        }
        other => panic!("{other:?}"),
    }
}

fn lidar_key_frame(db: &NuScenes) -> SensorFrame {
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    st.frames.iter().find(|f| f.kind == SensorKind::Lidar).unwrap().clone()
}

#[test]
fn nuscenes_bad_missing_file_and_truncated_lidar() {
    let root = tables_copy("files", |_| {});
    let db = NuScenes::load(&root, VERSION).unwrap();
    let f = lidar_key_frame(&db);
    match db.read_lidar(&f) {
        Err(NuscError::MissingFile { path, token, .. }) => assert_eq!((path, token), (f.path.clone(), f.token.clone())),
        other => panic!("{other:?}"),
    }
    assert!(matches!(stats::stats(&db), Err(NuscError::MissingFile { .. })));
    // truncated: the real file less 3 bytes
    let src = fixture().root.join(&db.sample_data[db.lookup("sample_data", &f.token).unwrap()].filename);
    let bytes = std::fs::read(src).unwrap();
    std::fs::create_dir_all(f.path.parent().unwrap()).unwrap();
    std::fs::write(&f.path, &bytes[..bytes.len() - 3]).unwrap();
    match db.read_lidar(&f) {
        Err(e @ NuscError::TruncatedLidar { .. }) => {
            let NuscError::TruncatedLidar { path, len } = &e else { unreachable!() };
            assert_eq!((path, *len), (&f.path, bytes.len() - 3));
            assert!(e.to_string().contains(&*f.path.to_string_lossy()));
        }
        other => panic!("{other:?}"),
    }
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    assert!(matches!(db.check_files(&st), Err(NuscError::TruncatedLidar { .. } | NuscError::MissingFile { .. })));
    // stats meets a missing or the truncated file first, depending on table order: an error either way
    assert!(matches!(stats::stats(&db), Err(NuscError::TruncatedLidar { .. } | NuscError::MissingFile { .. })));
}

fn write_radar_variant(db: &NuScenes, edit: impl Fn(String) -> String) -> SensorFrame {
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    let f = st.frames.iter().find(|f| matches!(f.kind, SensorKind::Radar(_))).unwrap().clone();
    let src = fixture().root.join(&db.sample_data[db.lookup("sample_data", &f.token).unwrap()].filename);
    let bytes = std::fs::read(src).unwrap();
    let split = bytes.windows(12).position(|w| w == b"DATA binary\n").unwrap() + 12;
    let header = edit(String::from_utf8(bytes[..split].to_vec()).unwrap());
    let mut out = header.into_bytes();
    out.extend_from_slice(&bytes[split..]);
    std::fs::create_dir_all(f.path.parent().unwrap()).unwrap();
    std::fs::write(&f.path, out).unwrap();
    f
}

#[test]
fn nuscenes_bad_ascii_and_unknown_field_pcd() {
    let root = tables_copy("pcd", |_| {});
    let db = NuScenes::load(&root, VERSION).unwrap();
    let f = write_radar_variant(&db, |h| h.replace("DATA binary", "DATA ascii"));
    match db.read_radar(&f, &RadarFilter::devkit_default()) {
        Err(NuscError::PcdAscii { path }) => assert_eq!(path, f.path),
        other => panic!("{other:?}"),
    }
    let f = write_radar_variant(&db, |h| h.replace(" vx_rms ", " doppler_rms "));
    match db.read_radar(&f, &RadarFilter::none()) {
        Err(NuscError::PcdUnknownField { path, field }) => assert_eq!((path, field.as_str()), (f.path.clone(), "doppler_rms")),
        other => panic!("{other:?}"),
    }
    // the unmodified file reads, trailing bytes and all
    let f = write_radar_variant(&db, |h| h);
    let all = db.read_radar(&f, &RadarFilter::none()).unwrap();
    assert!(!all.is_empty());
    assert!(db.read_radar(&f, &RadarFilter::devkit_default()).unwrap().len() <= all.len());
}

#[test]
fn nuscenes_futures_interpolate_off_grid_keyframes() {
    // An instance annotated at the first four keyframes; the second keyframe moved from 1.0 s to
    // 1.1 s and the centres set by hand to x = 0, 6, 10, 12 m (y = 3 m).
    let mut inst_token = String::new();
    let root = tables_copy("futures", |t| {
        let first_sample = arr(t, "sample").iter().find(|s| s["prev"] == "").unwrap()["token"].as_str().unwrap().to_string();
        let anns = arr(t, "sample_annotation").clone();
        let ann = |tok: &str| anns.iter().find(|a| a["token"] == tok).unwrap().clone();
        let inst = arr(t, "instance")
            .iter()
            .find(|i| i["nbr_annotations"].as_u64().unwrap() >= 4 && ann(i["first_annotation_token"].as_str().unwrap())["sample_token"] == first_sample.as_str())
            .cloned()
            .unwrap();
        inst_token = inst["token"].as_str().unwrap().to_string();
        let mut chain = vec![ann(inst["first_annotation_token"].as_str().unwrap())];
        while chain.len() < 4 {
            let next = chain.last().unwrap()["next"].as_str().unwrap().to_string();
            chain.push(ann(&next));
        }
        for (r, x) in chain.iter().zip([0.0, 6.0, 10.0, 12.0]) {
            let rec = arr(t, "sample_annotation").iter_mut().find(|a| a["token"] == r["token"]).unwrap();
            rec["translation"] = serde_json::json!([x, 3.0, 1.0]);
        }
        let moved = chain[1]["sample_token"].as_str().unwrap().to_string();
        let s = arr(t, "sample").iter_mut().find(|s| s["token"] == moved.as_str()).unwrap();
        s["timestamp"] = Value::from(s["timestamp"].as_i64().unwrap() + 100_000);
    });
    let db = NuScenes::load(&root, VERSION).unwrap();
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    let b = st.keyframes.iter().flat_map(|k| &k.boxes).find(|b| b.instance_token == inst_token && b.centre_global[0] == 0.0).unwrap();
    // t0 = the first annotation's time; +0.5 s falls between (t0 + 0.6 s, 6 m) and t0: 6·0.5/0.6
    let f = &b.future_global;
    assert!((f[0].unwrap()[0] - 5.0).abs() < 1e-9, "{f:?}");
    assert!((f[0].unwrap()[1] - 3.0).abs() < 1e-9);
    assert!((f[1].unwrap()[0] - 10.0).abs() < 1e-9, "{f:?}");
    assert!((f[2].unwrap()[0] - 12.0).abs() < 1e-9, "{f:?}");
    // the devkit-style velocity: (6 − 0) / 0.6 s at the first annotation (forward difference)
    let v = b.velocity_global.unwrap();
    assert!((v[0] - 10.0).abs() < 1e-9 && v[1].abs() < 1e-9, "{v:?}");
}

#[test]
fn nuscenes_stream_replays_through_the_runtime_like_the_native_scene() {
    use liranet::sensors::{MapDtype, MapLayout};
    let fx = fixture();
    let db = NuScenes::load(&fx.root, VERSION).unwrap();
    let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
    let p = liranet::Pipeline::new(liranet::Config::compact()).unwrap();
    let m = db.scene_map(&st, 60.0, 0.5).unwrap().unwrap();
    p.set_map_bytes(m.width, m.height, 3, MapDtype::U8, MapLayout::Hwc, &m.data, m.mpp, &m.pose).unwrap();
    for e in st.events(&db, &ReplayOptions::default()) {
        e.unwrap().push(&p).unwrap();
    }
    let native = liranet::Pipeline::new(liranet::Config::compact()).unwrap();
    fx.scene.replay(&native, |_, _| {}).unwrap();
    let t = st.keyframes.last().unwrap().lidar_t_us;
    let (a, b) = (p.inputs(t).unwrap().info, native.inputs(t).unwrap().info);
    assert!(a.map_present);
    assert_eq!(a.lidar_timestamps_us, b.lidar_timestamps_us);
    assert_eq!(a.radar_points_per_sweep, b.radar_points_per_sweep);
    assert!(a.radar_points_per_sweep.iter().sum::<usize>() > 100);
    for (x, y) in a.lidar_points_in_grid.iter().zip(&b.lidar_points_in_grid) {
        assert!(x.abs_diff(*y) <= y / 1000 + 1, "{x} vs {y}");
    }
    assert!(a.lidar_points_in_grid[0] > 1000);
}

#[test]
fn nuscenes_several_scenes_keep_their_own_frames_logs_and_maps() {
    let scenes = [Scene::simulate(&SceneConfig::new(21, 1.5)), Scene::simulate(&SceneConfig::new(22, 1.5))];
    let root = fixture().root.with_file_name(format!("{}-multi", fixture().root.file_name().unwrap().to_string_lossy()));
    let _ = std::fs::remove_dir_all(&root);
    let sums = export(&scenes, &root, "v1.0-test").unwrap();
    let db = NuScenes::load(&root, "v1.0-test").unwrap();
    assert_eq!((db.scene.len(), db.log.len(), db.map.len()), (2, 2, 2));
    let mut maps = Vec::new();
    for (k, sc) in scenes.iter().enumerate() {
        let st = db.scene_stream(k, &FutureSpec::default()).unwrap();
        assert_eq!(st.name, sums[k].name);
        let native_frames = sc.events.iter().filter(|e| !matches!(e, Event::Pose { .. })).count();
        assert_eq!(st.frames.len(), native_frames);
        assert_eq!(st.keyframes.len(), 3); // 0.5, 1.0, 1.5 s
        for f in &st.frames {
            assert_eq!(db.sample[db.lookup("sample", &f.sample_token).unwrap()].scene_token, st.token);
        }
        let native_lidar: usize = sc.events.iter().map(|e| if let Event::Lidar { points, .. } = e { points.len() } else { 0 }).sum();
        let read_lidar: usize = st.frames.iter().filter(|f| f.kind == SensorKind::Lidar).map(|f| db.read_lidar(f).unwrap().len()).sum();
        assert_eq!(read_lidar, native_lidar);
        maps.push(st.map_token.unwrap());
    }
    assert_ne!(maps[0], maps[1]);
}
