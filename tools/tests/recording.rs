//! The flight recorder on a simulated scene, in process: a recording started mid-stream replays
//! to the same results as the live pipeline (its state snapshot is complete); a failing disk
//! (or a missing folder) refuses the recording at its start, and pushes go on; replay refuses records the buffers would
//! refuse; and a recording cut anywhere replays to its last whole record.

use std::path::PathBuf;

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet::recording::{self, Record, Stop, encode_result};
use liranet_tools::sim::scene::{Event, Scene, SceneConfig};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liranet-recording-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn model() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/liranet-compact.safetensors")
}

fn canonical(out: &liranet::Result<liranet::pipeline::RunOutput>, t: i64) -> Vec<u8> {
    match out {
        Ok(o) => encode_result(t, Ok(&o.detections)),
        Err(e) => encode_result(t, Err(&e.to_string())),
    }
}

/// Pushes the scene's events; runs at every second lidar sweep once 0.5 s of history exist,
/// from `first_run` on; calls `at_sweep(k)` before the k-th sweep is pushed.
fn drive(p: &Pipeline, sc: &Scene, mut at_sweep: impl FnMut(usize), runs: &mut Vec<(i64, Vec<u8>)>) {
    sc.set_map(p).unwrap();
    let mut k = 0usize;
    let mut first = None;
    for e in &sc.events {
        if let Event::Lidar { .. } = e {
            at_sweep(k);
        }
        e.push(p).unwrap();
        if let Event::Lidar { t, .. } = e {
            let t0 = *first.get_or_insert(*t);
            if *t - t0 >= 500_000 && k % 2 == 0 {
                runs.push((*t, canonical(&p.run(*t), *t)));
            }
            k += 1;
        }
    }
}

#[test]
fn a_recording_started_mid_stream_replays_to_the_live_results() {
    let sc = Scene::simulate(&SceneConfig::new(21, 3.0));
    let dir = scratch("mid");
    let path = dir.join("mid.lrec");
    let p = Pipeline::new(Config::compact()).unwrap();
    p.load_model(&model()).unwrap();
    let mut live = Vec::new();
    // Start after 12 sweeps: the held poses, sweeps, radar frames and the map reach the file
    // only through the state snapshot.
    drive(&p, &sc, |k| if k == 12 { p.start_recording(&path).unwrap() }, &mut live);
    let summary = p.stop_recording().unwrap().expect("was recording");
    assert!(summary.records > 100 && summary.dropped == 0, "{summary:?}");
    assert_eq!(p.stop_recording().unwrap(), None);

    let bytes = std::fs::read(&path).unwrap();
    let c = recording::read(&bytes).unwrap();
    assert_eq!(c.stop, Stop::Complete);
    assert_eq!(c.header.weights_sha256, p.weights_sha256().unwrap());
    assert_eq!(Config::from_json(&c.header.config_json).unwrap(), Config::compact());
    let recorded_runs: Vec<i64> = c.records.iter().filter_map(|(_, r)| if let Record::Run { t_ref_us, .. } = r { Some(*t_ref_us) } else { None }).collect();
    let live_after: Vec<&(i64, Vec<u8>)> = live.iter().filter(|(t, _)| recorded_runs.contains(t)).collect();
    assert!(live_after.len() >= 5 && live_after.len() == recorded_runs.len(), "{} recorded runs", recorded_runs.len());

    let q = Pipeline::new(Config::compact()).unwrap();
    q.load_model(&model()).unwrap();
    let mut replayed = Vec::new();
    for (_, r) in &c.records {
        if let Some((_, out)) = q.apply_record(r).unwrap() {
            let Record::Run { t_ref_us, .. } = r else { unreachable!() };
            replayed.push((*t_ref_us, canonical(&out, *t_ref_us)));
        }
    }
    assert_eq!(replayed.len(), live_after.len());
    for ((t, a), (u, b)) in replayed.iter().zip(live_after.iter().copied()) {
        assert_eq!(t, u);
        assert!(a == b, "run at {t} µs differs from the live result");
        assert!(a.len() > 13, "run at {t} µs: an empty or failed result would compare trivially");
    }
    // The recorded results are the live ones too.
    let recorded: Vec<&Vec<u8>> = c.records.iter().filter_map(|(_, r)| if let Record::Result { bytes, .. } = r { Some(bytes) } else { None }).collect();
    assert_eq!(recorded.len(), live_after.len());
    assert!(recorded.iter().zip(&live_after).all(|(a, (_, b))| *a == b));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_recording_that_cannot_be_written_is_refused_at_start_and_pushes_go_on() {
    // /dev/full accepts the open and fails every write with ENOSPC.
    if !std::path::Path::new("/dev/full").exists() {
        return;
    }
    let sc = Scene::simulate(&SceneConfig::new(22, 1.0));
    let p = Pipeline::new(Config::compact()).unwrap();
    // The header is written (and flushed) at start: a full disk refuses the recording at once.
    let e = p.start_recording(std::path::Path::new("/dev/full")).unwrap_err();
    assert!(matches!(e, liranet::Error::Recording(ref m) if m.contains("/dev/full")), "{e}");
    assert!(p.recording_path().is_none());
    // A folder that does not exist, and a second start while recording.
    let dir = scratch("full");
    assert!(matches!(p.start_recording(&dir.join("no/such/dir/x.lrec")), Err(liranet::Error::Recording(_))));
    p.start_recording(&dir.join("a.lrec")).unwrap();
    let e = p.start_recording(&dir.join("b.lrec")).unwrap_err();
    assert!(e.to_string().contains("already recording"), "{e}");
    for e in &sc.events {
        e.push(&p).unwrap();
    }
    p.stop_recording().unwrap();
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn recording_replay_refuses_records_the_buffers_would_refuse() {
    let p = Pipeline::new(Config::compact()).unwrap();
    let pose = liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0);
    p.apply_record(&Record::Pose { t_us: 100, pose }).unwrap();
    // Out of time order: refused, and the buffer keeps what it held.
    assert!(matches!(p.apply_record(&Record::Pose { t_us: 50, pose }), Err(liranet::Error::NonMonotonic(_))));
    assert_eq!(p.buffer_stats().poses, 1);
    // A radar registry entry that would move the newest frame backwards.
    p.apply_record(&Record::RadarSensor { sensor_id: 3, first_us: 10, last_us: 90 }).unwrap();
    assert!(p.apply_record(&Record::RadarSensor { sensor_id: 3, first_us: 10, last_us: 80 }).is_err());
    // Without a model a run answers "no model"; the replay goes on.
    let r = p.apply_record(&Record::Run { seq: 0, t_ref_us: 100 }).unwrap();
    assert!(matches!(r, Some((0, Err(liranet::Error::NoModel(_))))));
}

#[test]
fn a_recording_cut_anywhere_replays_to_its_last_whole_record() {
    let sc = Scene::simulate(&SceneConfig::new(23, 1.2));
    let dir = scratch("cut");
    let path = dir.join("cut.lrec");
    let p = Pipeline::new(Config::compact()).unwrap();
    p.start_recording(&path).unwrap();
    for e in &sc.events {
        e.push(&p).unwrap();
        if let Event::Lidar { t, .. } = e {
            let _ = p.inputs(*t);
        }
    }
    p.stop_recording().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let full = recording::read(&bytes).unwrap();
    let ends: Vec<u64> = full.records.iter().skip(1).map(|(o, _)| *o).chain([bytes.len() as u64]).collect();
    let header_end = full.records[0].0 as usize;
    // 300 cuts spread over the file, each replayed into a fresh pipeline.
    let mut x = 0x2545f4914f6cdd1du64;
    for _ in 0..300 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let cut = header_end + (x % (bytes.len() - header_end) as u64) as usize;
        let c = recording::read(&bytes[..cut]).unwrap();
        let whole = ends.iter().filter(|&&e| e as usize <= cut).count();
        assert_eq!(c.records.len(), whole, "cut at {cut}");
        assert!(matches!(c.stop, Stop::Truncated { offset, .. } if offset as usize <= cut), "cut at {cut}: {:?}", c.stop);
        let q = Pipeline::new(Config::compact()).unwrap();
        for (at, r) in &c.records {
            q.apply_record(r).unwrap_or_else(|e| panic!("cut at {cut}: record at {at}: {e}"));
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}
