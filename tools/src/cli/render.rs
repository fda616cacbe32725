//! `liranet render`: draw lidar frames of a scene (and optionally a model's detections) to PNG.

use std::path::PathBuf;

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet_tools::render::{self, View};
use liranet_tools::sim::scene::{Event, Scene};

use super::fail;

// The flags of the subcommand; its help text is the doc comment of `Cmd::Render` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// A scene directory written by `simulate`.
    #[arg(long, required_unless_present = "nuscenes", conflicts_with = "nuscenes")]
    scene: Option<PathBuf>,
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
    let Args { scene, frame, out, model, nuscenes, version, sample } = args;
    if let (Some(root), Some(token)) = (nuscenes, sample) {
        return render_nuscenes(&root, &version, &token, &out, model.as_deref());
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
