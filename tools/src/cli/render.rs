//! `liranet render`: draw lidar frames of a scene (and optionally a model's detections) to PNG.

use std::path::PathBuf;

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet_tools::render::{self, View};
use liranet_tools::sim::scene::{Event, FrameLabels, Scene};

use super::fail;

// The flags of the subcommand; its help text is the doc comment of `Cmd::Render` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// A scene directory written by `simulate`.
    #[arg(long, required_unless_present_any = ["nuscenes", "recording"], conflicts_with_all = ["nuscenes", "recording"])]
    scene: Option<PathBuf>,
    /// Instead of --scene: a flight recording; --frame then numbers its runs (default: run 0),
    /// drawn with the results the recording holds (or, with --model, the model's own run). A
    /// recording has no labels: no ground-truth boxes are drawn.
    #[arg(long, conflicts_with = "nuscenes")]
    recording: Option<PathBuf>,
    /// Instead of --scene: a nuScenes-format dataroot; draws the keyframe --sample.
    #[arg(long, requires = "sample")]
    nuscenes: Option<PathBuf>,
    /// With --nuscenes: the version folder.
    #[arg(long, default_value = "v1.0-mini", requires = "nuscenes")]
    version: String,
    /// With --nuscenes: the sample (keyframe) token to draw.
    #[arg(long, requires = "nuscenes")]
    sample: Option<String>,
    /// Lidar frame indices to draw (default: the middle frame).
    #[arg(long)]
    frame: Vec<usize>,
    /// Output PNG path; with several frames, `_<frame>` is inserted before the extension.
    #[arg(long)]
    out: PathBuf,
    /// Weights: draw the model's detections and most probable trajectories in gold.
    #[arg(long)]
    model: Option<PathBuf>,
}

pub fn run(args: Args) {
    let Args { scene, frame, out, model, nuscenes, version, sample, recording } = args;
    if let (Some(root), Some(token)) = (nuscenes, sample) {
        return render_nuscenes(&root, &version, &token, &out, model.as_deref());
    }
    if let Some(r) = recording {
        return render_recording(&r, &frame, &out, model.as_deref());
    }
    let Some(scene) = scene else { fail("give --scene DIR or --nuscenes DIR --sample TOKEN") };
    let sc = Scene::read(&scene).unwrap_or_else(|e| fail(format!("{}: {e}", scene.display())));
    let frames = if frame.is_empty() { vec![sc.labels.len() / 2] } else { frame };
    for &f in &frames {
        if f >= sc.labels.len() {
            fail(format!("frame {f} out of range (the scene has {} lidar frames)", sc.labels.len()));
        }
    }
    let cfg = Config::compact();
    let view = View::for_config(&cfg);
    let p = Pipeline::new(cfg).unwrap();
    if let Some(m) = &model {
        p.load_model(m).unwrap_or_else(|e| fail(e));
    }
    sc.set_map(&p).unwrap_or_else(|e| fail(e));
    let mut k = 0usize;
    for e in &sc.events {
        e.push(&p).unwrap_or_else(|er| fail(er));
        if let Event::Lidar { t, extrinsic, points } = e {
            if frames.contains(&k) {
                let inputs = p.inputs(*t).unwrap_or_else(|er| fail(er));
                let xy: Vec<[f32; 2]> = points
                    .iter()
                    .map(|q| {
                        let (x, y, z) = (q[0] as f64, q[1] as f64, q[2] as f64);
                        [(extrinsic[0] * x + extrinsic[4] * y + extrinsic[8] * z + extrinsic[12]) as f32, (extrinsic[1] * x + extrinsic[5] * y + extrinsic[9] * z + extrinsic[13]) as f32]
                    })
                    .collect();
                let preds: Vec<render::Prediction> = if model.is_some() {
                    p.run(*t)
                        .unwrap_or_else(|er| fail(er))
                        .detections
                        .iter()
                        .map(|d| render::Prediction {
                            bbox: [d.bbox.x, d.bbox.y, d.bbox.yaw, d.bbox.length, d.bbox.width],
                            waypoints: d.modes.first().map(|m| m.waypoints.iter().map(|w| [w.x, w.y]).collect()).unwrap_or_default(),
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                let img = render::render(&inputs, &xy, &sc.labels[k], &preds, view);
                let path = if frames.len() == 1 {
                    out.clone()
                } else {
                    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("frame");
                    out.with_file_name(format!("{stem}_{k}.png"))
                };
                img.save_png(&path).unwrap_or_else(|er| fail(format!("{}: {er}", path.display())));
                println!("wrote {}", path.display());
            }
            k += 1;
        }
    }
}

/// The lidar points of a sweep (sensor frame) in the vehicle frame, x and y.
fn vehicle_xy(points: &[[f32; 4]], extrinsic: &[f64; 16]) -> Vec<[f32; 2]> {
    points
        .iter()
        .map(|q| {
            let (x, y, z) = (q[0] as f64, q[1] as f64, q[2] as f64);
            [(extrinsic[0] * x + extrinsic[4] * y + extrinsic[8] * z + extrinsic[12]) as f32, (extrinsic[1] * x + extrinsic[5] * y + extrinsic[9] * z + extrinsic[13]) as f32]
        })
        .collect()
}

/// A model's detections with their most probable trajectories.
fn predictions(p: &Pipeline, t: i64) -> Vec<render::Prediction> {
    p.run(t)
        .unwrap_or_else(|er| fail(er))
        .detections
        .iter()
        .map(|d| render::Prediction { bbox: [d.bbox.x, d.bbox.y, d.bbox.yaw, d.bbox.length, d.bbox.width], waypoints: d.modes.first().map(|m| m.waypoints.iter().map(|w| [w.x, w.y]).collect()).unwrap_or_default() })
        .collect()
}

/// Draws keyframe `token` of a nuScenes-format dataset as the simulator's frames are drawn: its
/// scene replayed through a pipeline (compact preset, or the model's config) up to the
/// keyframe's LIDAR_TOP frame, that sweep's points, the network inputs, the keyframe's vehicle
/// boxes with their futures, and the model's detections when given.
fn render_nuscenes(root: &std::path::Path, version: &str, token: &str, out: &std::path::Path, model: Option<&std::path::Path>) {
    use liranet_tools::data::nuscenes::{FutureSpec, NuScenes, ReplayOptions, replay};
    let db = NuScenes::load(root, version).unwrap_or_else(|e| fail(e));
    let Some((scene, k)) = replay::find_sample(&db, token) else { fail(format!("{} {version}: no sample {token}", root.display())) };
    let st = db.scene_stream(scene, &FutureSpec::default()).unwrap_or_else(|e| fail(e));
    let cfg = match model {
        Some(m) => liranet::model::weights::read_configs(m).unwrap_or_else(|e| fail(e)).0,
        None => Config::compact(),
    };
    let view = View::for_config(&cfg);
    let p = Pipeline::new(cfg).unwrap_or_else(|e| fail(e));
    if let Some(m) = model {
        p.load_model(m).unwrap_or_else(|e| fail(e));
    }
    let kf = &st.keyframes[k];
    let f = st.frames.iter().find(|f| f.token == kf.lidar_token).unwrap_or_else(|| fail(format!("sample {token}: its LIDAR_TOP frame is not in the scene's stream")));
    let mut drawn = false;
    replay::replay(&p, &db, &st, &ReplayOptions::default(), true, &mut |j| {
        if j != k || drawn {
            return Ok(());
        }
        drawn = true;
        let pts: Vec<[f32; 4]> = db.read_lidar(f).map_err(|e| e.to_string())?.iter().map(|q| [q[0], q[1], q[2], q[3]]).collect();
        let xy = vehicle_xy(&pts, &f.sensor_to_ego.to_col_major());
        let inputs = p.inputs(kf.lidar_t_us).map_err(|e| e.to_string())?;
        let preds = if model.is_some() { predictions(&p, kf.lidar_t_us) } else { Vec::new() };
        let img = render::render(&inputs, &xy, &kf.to_frame_labels(), &preds, view);
        img.save_png(out).map_err(|e| format!("{}: {e}", out.display()))?;
        println!("wrote {} (scene {}, sample {token}, {} vehicles)", out.display(), st.name, kf.vehicles().count());
        // Stop the replay here (the empty error is the stop signal, turned into success below).
        Err(String::new())
    })
    .or_else(|e| if drawn && e.is_empty() { Ok(()) } else { Err(e) })
    .unwrap_or_else(|e| fail(e));
}

/// The output path of frame `k` when `n` frames are drawn.
fn frame_path(out: &std::path::Path, n: usize, k: usize) -> PathBuf {
    if n == 1 {
        return out.to_path_buf();
    }
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("frame");
    out.with_file_name(format!("{stem}_{k}.png"))
}

/// Draws runs of a flight recording: its records applied to a pipeline with the recorded config
/// up to each wanted run, the lidar sweep nearest that run's reference time, the network inputs,
/// and the objects the recording holds for that run (or, with `model`, the model's own run).
fn render_recording(path: &std::path::Path, frames: &[usize], out: &std::path::Path, model: Option<&std::path::Path>) {
    use liranet::recording::{Reader, Record, decode_result};
    use std::collections::BTreeMap;
    let f = std::fs::File::open(path).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    let mut rd = Reader::new(std::io::BufReader::new(f)).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    let cfg = Config::from_json(&rd.header().config_json).unwrap_or_else(|e| fail(format!("{}: the recorded config: {e}", path.display())));
    let view = View::for_config(&cfg);
    let p = Pipeline::new(cfg).unwrap_or_else(|e| fail(e));
    if let Some(m) = model {
        p.load_model(m).unwrap_or_else(|e| fail(e));
    }
    let wanted: Vec<u64> = if frames.is_empty() { vec![0] } else { frames.iter().map(|&k| k as u64).collect() };
    // Recent sweeps (time, x/y in the vehicle frame of their capture) to pick each run's sweep.
    let mut sweeps: std::collections::VecDeque<(i64, Vec<[f32; 2]>)> = std::collections::VecDeque::new();
    // Runs waiting for their recorded result: seq → (inputs, sweep points, predictions if run here).
    let mut pending: BTreeMap<u64, (liranet::BevInputs, Vec<[f32; 2]>, Option<Vec<render::Prediction>>)> = BTreeMap::new();
    let mut drawn = 0usize;
    let draw = |seq: u64, inputs: &liranet::BevInputs, xy: &[[f32; 2]], preds: &[render::Prediction]| {
        let labels = FrameLabels { t_us: inputs.info.t_ref_us, ego_pose: liranet::geometry::pose_to_col_major(&liranet::geometry::Pose::identity()), objects: Vec::new() };
        let img = render::render(inputs, xy, &labels, preds, view);
        let k = wanted.iter().position(|&w| w == seq).unwrap_or(0);
        let path = frame_path(out, wanted.len(), wanted[k] as usize);
        img.save_png(&path).unwrap_or_else(|er| fail(format!("{}: {er}", path.display())));
        println!("wrote {} (run {seq} at {} µs, {} objects)", path.display(), inputs.info.t_ref_us, preds.len());
    };
    while let Some((at, rec)) = rd.next_record() {
        match &rec {
            Record::Lidar(s) => {
                sweeps.push_back((s.timestamp_us, s.points.x.iter().zip(&s.points.y).map(|(&x, &y)| [x, y]).collect()));
                if sweeps.len() > 32 {
                    sweeps.pop_front();
                }
            }
            Record::Run { seq, t_ref_us } if wanted.contains(seq) => {
                let inputs = match p.inputs(*t_ref_us) {
                    Ok(i) => i,
                    Err(e) => {
                        println!("run {seq} at {t_ref_us} µs: {e}; not drawn");
                        continue;
                    }
                };
                let xy = sweeps.iter().min_by_key(|(t, _)| (t - t_ref_us).abs()).map(|(_, xy)| xy.clone()).unwrap_or_default();
                let preds = model.map(|_| predictions(&p, *t_ref_us));
                pending.insert(*seq, (inputs, xy, preds));
                continue;
            }
            Record::Run { .. } => continue,
            Record::Result { seq, bytes } => {
                if let Some((inputs, xy, preds)) = pending.remove(seq) {
                    let preds = preds.unwrap_or_else(|| match decode_result(bytes).map(|v| v.outcome) {
                        Ok(Ok(objs)) => objs
                            .iter()
                            .map(|o| render::Prediction { bbox: [o.x, o.y, o.yaw, o.length, o.width], waypoints: o.modes.first().map(|m| m.waypoints.iter().map(|w| [w.x, w.y]).collect()).unwrap_or_default() })
                            .collect(),
                        _ => Vec::new(),
                    });
                    draw(*seq, &inputs, &xy, &preds);
                    drawn += 1;
                }
            }
            _ => {}
        }
        if let Err(e) = p.apply_record(&rec) {
            eprintln!("warning: record at byte {at} refused: {e}");
        }
    }
    for (seq, (inputs, xy, preds)) in pending {
        draw(seq, &inputs, &xy, &preds.unwrap_or_default());
        drawn += 1;
    }
    if drawn < wanted.len() {
        fail(format!("{}: drew {drawn} of {} runs (stopped: {}); the recording has fewer runs", path.display(), wanted.len(), rd.stop().map(|s| s.to_string()).unwrap_or_default()));
    }
}
