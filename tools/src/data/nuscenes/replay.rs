//! A nuScenes-format dataset as training and evaluation input: which scenes a run uses (a
//! [`Source`]: dataroot, version, an official split, `--skip-bad`, the radar velocity), and each
//! scene pushed through the runtime's own push path ([`replay`]) as a car would push it — the
//! map its log has (or none: `map_present = false`), then per sensor frame its ego pose and the
//! frame — with a callback right after each keyframe's LIDAR_TOP frame, where the training
//! samples ([`samples`]) and the evaluation records (`eval::protocol::collect_nuscenes_scene`)
//! are taken exactly as the simulator path takes them after its lidar pushes.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet::sensors::{MapDtype, MapLayout, PointLayout};

use super::{FutureSpec, NuScenes, RadarFilter, ReplayOptions, SceneStream, SensorKind, splits};
use crate::sim::dataset::Sample;
use crate::sim::scene::Event;

/// Resolution of the map raster cut from a scene's basemap, m/px (the simulator's).
pub const MAP_MPP: f64 = 0.5;

/// Where a run's scenes come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// The dataroot (holding `VERSION/`, `samples/`, `sweeps/`, `maps/`).
    pub root: PathBuf,
    /// The version folder (`v1.0-mini`, `v1.0-trainval`, …).
    pub version: String,
    /// An official split ([`splits::SPLIT_NAMES`]); `None`: every scene of the version.
    pub split: Option<String>,
    /// Skip (with a warning) a scene whose tables or files are bad instead of failing.
    pub skip_bad: bool,
    /// Radial velocity from `(vx_comp, vy_comp)`, pushed with the runtime's "already
    /// compensated" flag (`LIRANET_RADAR_COMPENSATED`), instead of the raw `(vx, vy)` that the
    /// runtime compensates itself.
    pub radar_compensated: bool,
    /// Keep only the radar points the devkit's default filters keep (`invalid_state` 0,
    /// `dyn_prop` 0–6, `ambig_state` 3) instead of every point.
    pub radar_devkit_filters: bool,
}

impl Source {
    /// Every scene of `version` under `root`, raw radial velocity, failing on bad files.
    pub fn new(root: impl Into<PathBuf>, version: &str) -> Source {
        Source { root: root.into(), version: version.to_string(), split: None, skip_bad: false, radar_compensated: false, radar_devkit_filters: false }
    }

    /// How the radar frames are read: every point, or the devkit's default filters; the chosen
    /// velocity.
    pub fn replay_options(&self) -> ReplayOptions {
        let radar_filter = if self.radar_devkit_filters { RadarFilter::devkit_default() } else { RadarFilter::none() };
        ReplayOptions { radar_filter, compensated: self.radar_compensated }
    }

    /// `DIR version V[, split S]`.
    pub fn describe(&self) -> String {
        let split = self.split.as_ref().map(|s| format!(", split {s}")).unwrap_or_default();
        format!("{} version {}{split}", self.root.display(), self.version)
    }
}

/// A loaded dataset and the scenes of a [`Source`] that passed the file checks.
#[derive(Debug, Clone)]
pub struct Scenes {
    /// The dataset.
    pub db: NuScenes,
    /// (scene index in the dataset, its stream), in the dataset's order.
    pub streams: Vec<(usize, SceneStream)>,
    /// (scene name, error) of the scenes skipped with `skip_bad`.
    pub skipped: Vec<(String, String)>,
}

/// Loads `src`'s dataset, selects its split and checks every file of every selected scene
/// ([`NuScenes::check_files`]). A bad scene fails the whole call with an error naming the scene
/// and the file or token, unless `src.skip_bad`: then it is skipped and `warn` is told why.
pub fn open(src: &Source, warn: &mut dyn FnMut(&str)) -> Result<Scenes, String> {
    let db = NuScenes::load(&src.root, &src.version).map_err(|e| format!("{}: {e}", src.describe()))?;
    let picked: Vec<usize> = match &src.split {
        Some(s) => splits::select(s, &src.version, db.scene.iter().map(|r| r.name.as_str()))?,
        None => (0..db.scene.len()).collect(),
    };
    let (mut streams, mut skipped) = (Vec::new(), Vec::new());
    for k in picked {
        let name = db.scene[k].name.clone();
        match db.scene_stream(k, &FutureSpec::default()).and_then(|st| db.check_files(&st).map(|_| st)) {
            Ok(st) => streams.push((k, st)),
            Err(e) if src.skip_bad => {
                warn(&format!("warning: skipping scene {name} ({}): {e}", db.scene[k].token));
                skipped.push((name, e.to_string()));
            }
            Err(e) => return Err(format!("scene {name} of {}: {e} (--skip-bad skips scenes with bad files)", src.describe())),
        }
    }
    if streams.is_empty() {
        return Err(format!("{}: no scene to use{}", src.describe(), if skipped.is_empty() { " (the version has no scenes)" } else { " (every selected scene was skipped)" }));
    }
    Ok(Scenes { db, streams, skipped })
}

/// The indices of `st`'s keyframes that are evaluated and trained on: those whose LIDAR_TOP
/// frame comes at least the config's history window after the scene's first lidar frame (as
/// the simulator path waits `history_window_s` after its first lidar frame).
pub fn warm_keyframes(cfg: &Config, st: &SceneStream) -> Vec<usize> {
    let Some(first) = st.frames.iter().find(|f| f.kind == SensorKind::Lidar).map(|f| f.t_us) else { return Vec::new() };
    let warmup = (cfg.history_window_s() * 1e6) as i64;
    st.keyframes.iter().enumerate().filter(|(_, k)| k.lidar_t_us - first >= warmup).map(|(i, _)| i).collect()
}

/// The map margin around the ego's path: the grid's half-diagonal plus 10 m.
fn map_margin(cfg: &Config) -> f64 {
    let l = &cfg.lidar;
    l.x_min.abs().max(l.x_max.abs()).hypot(l.y_min.abs().max(l.y_max.abs())) + 10.0
}

/// Pushes one event, radar frames with the "already compensated" flag when `compensated`.
fn push(p: &Pipeline, e: &Event, compensated: bool) -> liranet::Result<()> {
    match e {
        Event::Radar { t, sensor, extrinsic, points } if compensated => {
            let bytes: Vec<u8> = points.iter().flat_map(|q| q.iter().flat_map(|v| v.to_ne_bytes())).collect();
            p.push_radar_bytes(*t, *sensor, extrinsic, &bytes, points.len(), &PointLayout::PACKED_RADAR, true)
        }
        other => other.push(p),
    }
}

/// Streams scene `st` into `p`: its log's map (cut around the ego path at [`MAP_MPP`]; none when
/// the dataset has no map for the log), then every sensor frame in time order after its ego
/// pose ([`SceneStream::events`] with `opts`; radar frames left out when `radar` is false), and
/// calls `on_keyframe(k)` right after keyframe `k`'s LIDAR_TOP frame has been pushed. Errors
/// name the scene and the file or timestamp.
pub fn replay(p: &Pipeline, db: &NuScenes, st: &SceneStream, opts: &ReplayOptions, radar: bool, on_keyframe: &mut dyn FnMut(usize) -> Result<(), String>) -> Result<(), String> {
    let cfg = p.config().clone();
    if let Some(m) = db.scene_map(st, map_margin(&cfg), MAP_MPP).map_err(|e| format!("scene {}: {e}", st.name))? {
        p.set_map_bytes(m.width, m.height, 3, MapDtype::U8, MapLayout::Hwc, &m.data, m.mpp, &m.pose).map_err(|e| format!("scene {}: map: {e}", st.name))?;
    }
    let key_at: std::collections::HashMap<i64, usize> = st.keyframes.iter().enumerate().map(|(k, kf)| (kf.lidar_t_us, k)).collect();
    for e in st.events(db, opts) {
        let e = e.map_err(|e| format!("scene {}: {e}", st.name))?;
        if !radar && matches!(e, Event::Radar { .. }) {
            continue;
        }
        push(p, &e, opts.compensated).map_err(|er| format!("scene {} at {} µs: {er}", st.name, e.t()))?;
        if let Event::Lidar { t, .. } = &e {
            if let Some(&k) = key_at.get(t) {
                on_keyframe(k)?;
            }
        }
    }
    Ok(())
}

/// The training samples of one scene: at each warm keyframe ([`warm_keyframes`]) the
/// pipeline's inputs at its LIDAR_TOP time, taken right after that frame's push (as
/// `sim::dataset::samples` takes them), with the keyframe's vehicle labels and futures
/// ([`super::Keyframe::to_frame_labels`]; the targets keep only vehicles with ≥ 1 lidar point).
/// `scene_id` becomes the samples' `seed`, the keyframe index their `frame`.
pub fn samples(cfg: &Config, db: &NuScenes, st: &SceneStream, opts: &ReplayOptions, scene_id: u64) -> Result<Vec<Sample>, String> {
    let p = Pipeline::new(cfg.clone()).map_err(|e| e.to_string())?;
    let warm = warm_keyframes(cfg, st);
    let mut out = Vec::new();
    replay(&p, db, st, opts, true, &mut |k| {
        if warm.contains(&k) {
            let labels = st.keyframes[k].to_frame_labels();
            let inputs = p.inputs(labels.t_us).map_err(|e| format!("scene {} keyframe {}: {e}", st.name, st.keyframes[k].sample_token))?;
            out.push(Sample { seed: scene_id, frame: k, inputs, labels });
        }
        Ok(())
    })?;
    Ok(out)
}

/// The scene and keyframe index of sample `token`.
pub fn find_sample(db: &NuScenes, token: &str) -> Option<(usize, usize)> {
    let s = db.sample.iter().find(|s| s.token == token)?;
    let scene = db.scene.iter().position(|sc| sc.token == s.scene_token)?;
    let k = db.scene_samples(scene).iter().position(|&i| db.sample[i].token == token)?;
    Some((scene, k))
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};
    use std::sync::OnceLock;

    use super::*;
    use crate::eval::protocol::{self, CollectOptions, FrameRecord};
    use crate::sim::scene::{Scene, SceneConfig};

    const VERSION: &str = "v1.0-mini";

    /// Two 1.5 s scenes (seeds 21, 22) exported once per test binary.
    fn two_scenes() -> &'static PathBuf {
        static F: OnceLock<PathBuf> = OnceLock::new();
        F.get_or_init(|| {
            let root = std::env::temp_dir().join("liranet-nuscenes-replay-two");
            let _ = std::fs::remove_dir_all(&root);
            let scenes = [Scene::simulate(&SceneConfig::new(21, 1.5)), Scene::simulate(&SceneConfig::new(22, 1.5))];
            super::super::export::export(&scenes, &root, VERSION).unwrap();
            root
        })
    }

    fn copy_dir(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for e in std::fs::read_dir(from).unwrap() {
            let e = e.unwrap();
            let (src, dst) = (e.path(), to.join(e.file_name()));
            if e.file_type().unwrap().is_dir() { copy_dir(&src, &dst) } else { std::fs::copy(&src, &dst).map(|_| ()).unwrap() }
        }
    }

    fn small_grid() -> Config {
        let mut cfg = Config::compact();
        (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.0, 12.0, -12.0, 12.0);
        cfg
    }

    #[test]
    fn nuscenes_splits_select_the_exported_mini_scenes() {
        let db = NuScenes::load(two_scenes(), VERSION).unwrap();
        // The exporter names its first scenes after v1.0-mini's: both in mini_train (and train).
        let names: Vec<&str> = db.scene.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["scene-0061", "scene-0553"]);
        // (scene-0553 is one of the two mini_train scenes from the val split.)
        for (split, want) in [("mini_train", vec![0, 1]), ("train", vec![0]), ("val", vec![1])] {
            let src = Source { split: Some(split.into()), ..Source::new(two_scenes(), VERSION) };
            assert_eq!(open(&src, &mut |_| {}).unwrap().streams.iter().map(|s| s.0).collect::<Vec<_>>(), want, "{split}");
        }
        for split in ["mini_val", "test"] {
            let e = open(&Source { split: Some(split.into()), ..Source::new(two_scenes(), VERSION) }, &mut |_| {}).unwrap_err();
            assert!(e.contains(&format!("{split:?}")) && e.contains(VERSION), "{e}");
        }
        let e = open(&Source { split: Some("minitrain".into()), ..Source::new(two_scenes(), VERSION) }, &mut |_| {}).unwrap_err();
        assert!(e.contains("minitrain") && e.contains("mini_train"), "{e}");
    }

    #[test]
    fn nuscenes_skip_bad_skips_a_truncated_lidar_file_and_otherwise_names_it() {
        let root = std::env::temp_dir().join("liranet-nuscenes-replay-bad");
        let _ = std::fs::remove_dir_all(&root);
        copy_dir(two_scenes(), &root);
        let db = NuScenes::load(&root, VERSION).unwrap();
        let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
        let f = st.frames.iter().filter(|f| f.kind == SensorKind::Lidar).nth(3).unwrap();
        let bytes = std::fs::read(&f.path).unwrap();
        std::fs::write(&f.path, &bytes[..bytes.len() - 7]).unwrap();
        let shown = f.path.display().to_string();
        // Without --skip-bad: an error naming the scene and the file; training fails with it too.
        let src = Source::new(&root, VERSION);
        let e = open(&src, &mut |_| {}).unwrap_err();
        assert!(e.contains(&shown) && e.contains("scene-0061") && e.contains("--skip-bad"), "{e}");
        let dir = std::env::temp_dir().join("liranet-nuscenes-replay-bad-train");
        let _ = std::fs::remove_dir_all(&dir);
        let recipe = train_recipe(small_grid());
        let e = crate::train::run::train_nuscenes(&recipe, &src, &dir, &mut |_, _| {}, &mut |_| {}).unwrap_err();
        assert!(e.contains(&shown), "{e}");
        assert!(!dir.join("model.safetensors").exists());
        // With it: the other scene only, and a warning naming the file.
        let mut warnings = Vec::new();
        let sc = open(&Source { skip_bad: true, ..src }, &mut |w| warnings.push(w.to_string())).unwrap();
        assert_eq!(sc.streams.iter().map(|s| s.1.name.as_str()).collect::<Vec<_>>(), ["scene-0553"]);
        assert_eq!(sc.skipped.len(), 1);
        assert!(warnings.len() == 1 && warnings[0].contains(&shown) && warnings[0].contains("scene-0061"), "{warnings:?}");
        // Every scene bad: an error even with --skip-bad.
        let st1 = db.scene_stream(1, &FutureSpec::default()).unwrap();
        let g = st1.frames.iter().find(|f| f.kind == SensorKind::Lidar).unwrap();
        std::fs::write(&g.path, [0u8; 21]).unwrap();
        assert!(open(&Source { skip_bad: true, ..Source::new(&root, VERSION) }, &mut |_| {}).unwrap_err().contains("skipped"));
        std::fs::remove_dir_all(&root).ok();
    }

    fn train_recipe(cfg: Config) -> crate::train::run::Recipe {
        use crate::train::run::{NetworkShape, Recipe};
        use crate::train::trainer::TrainSettings;
        use liranet::model::network::TrajectoryFormulation;
        Recipe { seeds: vec![], config: cfg, seconds: 0.0, every: 1, steps: 2, batch: 1, lr: 1e-3, seed: 1, checkpoint_every: 10, trajectory: TrajectoryFormulation::Single, modes: 1, settings: TrainSettings::default(), network: NetworkShape::default(), keep_empty_frames: true, mirror_share: 0.5, world_size: 1, init: None }
    }

    #[test]
    fn nuscenes_training_takes_the_warm_keyframes_and_writes_a_model_that_loads() {
        let cfg = small_grid();
        let db = NuScenes::load(two_scenes(), VERSION).unwrap();
        // Lidar from 0.05 s, keyframes every 0.5 s, warm-up 0.5 s: the keyframes at 1.0 and 1.5 s.
        let warm = (cfg.history_window_s() * 1e6) as i64;
        assert_eq!(warm, 500_000);
        for k in 0..2 {
            let st = db.scene_stream(k, &FutureSpec::default()).unwrap();
            let s = samples(&cfg, &db, &st, &ReplayOptions::default(), k as u64).unwrap();
            assert_eq!(s.iter().map(|s| s.labels.t_us).collect::<Vec<_>>(), [1_000_000, 1_500_000]);
            assert_eq!(s.iter().map(|s| s.frame).collect::<Vec<_>>(), [1, 2]);
            for x in &s {
                assert_eq!(x.labels, st.keyframes[x.frame].to_frame_labels());
                assert!(x.inputs.info.map_present);
                assert_eq!(x.inputs.info.lidar_timestamps_us[0], Some(x.labels.t_us));
            }
        }
        let dir = std::env::temp_dir().join("liranet-nuscenes-replay-train");
        let _ = std::fs::remove_dir_all(&dir);
        let recipe = train_recipe(cfg.clone());
        let mut steps = Vec::new();
        let mut msgs = Vec::new();
        let model = crate::train::run::train_nuscenes(&recipe, &Source::new(two_scenes(), VERSION), &dir, &mut |s, _| steps.push(s), &mut |m| msgs.push(m.to_string())).unwrap();
        assert_eq!(steps, [1, 2]);
        assert!(msgs.iter().any(|m| m.starts_with("4 training samples")), "{msgs:?}");
        let (back, _) = liranet::model::weights::read_configs(&model).unwrap();
        assert_eq!(back, cfg);
        liranet::model::weights::load(&model, &cfg, &burn::prelude::Device::flex()).unwrap();
        let p = Pipeline::new(cfg).unwrap();
        p.load_model(&model).unwrap();
        // Another dataset in the same folder is refused.
        let e = crate::train::run::train_nuscenes(&recipe, &Source { radar_compensated: true, ..Source::new(two_scenes(), VERSION) }, &dir, &mut |_, _| {}, &mut |_| {}).unwrap_err();
        assert!(e.contains("another dataset"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn nuscenes_compensated_radar_is_pushed_as_already_compensated() {
        // The exporter's (vx_comp, vy_comp) is the raw radial velocity plus the sensor's own
        // velocity along the ray; pushed with the "already compensated" flag it must give the
        // velocity vectors the runtime computes itself from the raw (vx, vy) and the poses, up
        // to the two ego-velocity estimates (compensating twice would add the ego's ≈ 10 m/s).
        let cfg = Config::compact();
        let db = NuScenes::load(two_scenes(), VERSION).unwrap();
        let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
        let k = &st.keyframes;
        let ego_speed = (k[2].ego_to_global.t[0] - k[1].ego_to_global.t[0]).hypot(k[2].ego_to_global.t[1] - k[1].ego_to_global.t[1]) / 0.5;
        assert!(ego_speed > 2.0, "ego at {ego_speed} m/s");
        let raw = samples(&cfg, &db, &st, &ReplayOptions { radar_filter: RadarFilter::none(), compensated: false }, 0).unwrap();
        let comp = samples(&cfg, &db, &st, &Source { radar_compensated: true, ..Source::new(two_scenes(), VERSION) }.replay_options(), 0).unwrap();
        let mut diffs = Vec::new();
        for (a, b) in raw.iter().zip(&comp) {
            let (pa, pb) = (&a.inputs.radar.points, &b.inputs.radar.points);
            assert_eq!(pa.shape, pb.shape);
            for (x, y) in pa.data.chunks(5).zip(pb.data.chunks(5)) {
                assert_eq!(&x[..3], &y[..3]);
                diffs.push((x[3] - y[3]).abs().max((x[4] - y[4]).abs()));
            }
        }
        assert!(diffs.len() > 100, "{} radar points", diffs.len());
        // What the flag saves: the shift between the raw and the compensated radial velocities.
        let radial = |o: &ReplayOptions| -> Vec<f32> { st.events(&db, o).filter_map(|e| if let Ok(Event::Radar { points, .. }) = e { Some(points) } else { None }).flatten().map(|p| p[4]).collect() };
        let (vr, vc) = (radial(&ReplayOptions::default()), radial(&Source { radar_compensated: true, ..Source::new(two_scenes(), VERSION) }.replay_options()));
        let mut shift: Vec<f32> = vr.iter().zip(&vc).map(|(a, b)| (a - b).abs()).collect();
        let q = |v: &mut Vec<f32>, f: f64| {
            v.sort_by(f32::total_cmp);
            v[((v.len() - 1) as f64 * f) as usize]
        };
        let (med, p90, med_shift) = (q(&mut diffs, 0.5), q(&mut diffs, 0.9), q(&mut shift, 0.5));
        assert!(med < 0.1 && p90 < 0.5, "compensated velocities differ: median {med}, 90 % {p90} m/s");
        assert!(med_shift > 0.3 && med_shift > 10.0 * med, "raw vs compensated radial velocity: median shift {med_shift} m/s");
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn nuscenes_eval_records_equal_the_native_scenes_at_the_keyframes() {
        let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/liranet-compact.safetensors");
        if !model.exists() {
            eprintln!("skipped: {} missing", model.display());
            return;
        }
        let (cfg, _) = liranet::model::weights::read_configs(&model).unwrap();
        let scene = Scene::simulate(&SceneConfig::new(7, 4.0));
        let root = std::env::temp_dir().join("liranet-nuscenes-replay-eval");
        let _ = std::fs::remove_dir_all(&root);
        let off = super::super::export::export(std::slice::from_ref(&scene), &root, VERSION).unwrap()[0].offset;
        let db = NuScenes::load(&root, VERSION).unwrap();
        let st = db.scene_stream(0, &FutureSpec::default()).unwrap();
        let ns = protocol::collect_nuscenes_scene(&cfg, &model, &db, &st, &ReplayOptions::default(), CollectOptions::default(), 7).unwrap();
        // The native scene with the map a nuScenes-format dataset carries (drivable area only:
        // a basemap has no lanes or boundaries), moved back into the simulator's world frame.
        let mut native = scene.clone();
        let mut m = db.scene_map(&st, map_margin(&cfg), MAP_MPP).unwrap().unwrap();
        (m.pose[12], m.pose[13]) = (m.pose[12] - off[0], m.pose[13] - off[1]);
        native.map = m;
        // And only the futures a nuScenes-format dataset can carry: annotations end with the
        // scene and when a vehicle leaves the label radius (its instance ends), so the native
        // future at t + k·0.5 s is kept only where the vehicle is labelled at every keyframe
        // t + 0.5 s … t + k·0.5 s.
        let keys: Vec<(i64, Vec<u32>)> = native.labels.iter().filter(|l| l.t_us % 500_000 == 0).map(|l| (l.t_us, l.objects.iter().map(|o| o.id).collect())).collect();
        let labelled = |t: i64, id: u32| keys.iter().any(|(kt, ids)| *kt == t && ids.contains(&id));
        let mut trimmed = 0;
        for l in native.labels.iter_mut().filter(|l| l.t_us % 500_000 == 0) {
            for o in &mut l.objects {
                for k in 0..o.future.len() {
                    if o.future[k].is_some() && !(1..=k as i64 + 1).all(|j| labelled(l.t_us + j * 500_000, o.id)) {
                        o.future[k] = None;
                        trimmed += 1;
                    }
                }
            }
        }
        assert!(trimmed > 0);
        let nat = protocol::collect_scene_selected(&cfg, &model, &native, CollectOptions::default(), &|_, l, warm| warm && l.t_us % 500_000 == 0).unwrap();
        // Keyframes 1.0 … 4.0 s (the first, 0.5 s, is inside the warm-up).
        assert_eq!(nat.iter().map(|f| f.t_us).collect::<Vec<_>>(), (2..=8).map(|k| k * 500_000).collect::<Vec<_>>());
        assert_eq!(ns.iter().map(|f| f.t_us).collect::<Vec<_>>(), nat.iter().map(|f| f.t_us).collect::<Vec<_>>());
        let (mut ngt, mut ndet) = (0, 0);
        for (a, b) in ns.iter().zip(&nat) {
            // Ego pose: global = world + offset.
            assert!(close(a.ego.ego_pose[12] - off[0], b.ego.ego_pose[12], 1e-6) && close(a.ego.ego_pose[13] - off[1], b.ego.ego_pose[13], 1e-6));
            assert_eq!(a.gts.len(), b.gts.len(), "ground truth at {}", a.t_us);
            for (g, h) in a.gts.iter().zip(&b.gts) {
                let (p, q) = (g.bbox, h.bbox);
                assert!(close(p.x, q.x, 1e-6) && close(p.y, q.y, 1e-6) && close(p.yaw, q.yaw, 1e-9) && close(p.length, q.length, 1e-12) && close(p.width, q.width, 1e-12), "{p:?} vs {q:?}");
                assert_eq!((g.lidar_points, g.moving), (h.lidar_points, h.moving), "at {}", a.t_us);
                assert!(close(g.distance, h.distance, 1e-6));
                assert_eq!(g.future.len(), h.future.len());
                for (f, e) in g.future.iter().zip(&h.future) {
                    match (f, e) {
                        (Some(f), Some(e)) => assert!(close(f[0], e[0], 1e-6) && close(f[1], e[1], 1e-6)),
                        (None, None) => {}
                        other => panic!("future at {}: {other:?}", a.t_us),
                    }
                }
            }
            ngt += a.gts.len();
            assert_eq!(a.dets.len(), b.dets.len(), "detections at {}", a.t_us);
            for (d, e) in a.dets.iter().zip(&b.dets) {
                let (p, q) = (d.bbox, e.bbox);
                // Headings of low-score detections are the least determined output: a 1e-4
                // change of the inputs can turn them by a degree or two.
                assert!(close(p.x, q.x, 1e-2) && close(p.y, q.y, 1e-2) && close(p.yaw, q.yaw, 0.05) && close(d.score, e.score, 1e-3), "{d:?} vs {e:?}");
                for ((pa, wa), (pb, wb)) in d.modes.iter().zip(&e.modes) {
                    assert!(close(*pa, *pb, 1e-4));
                    for (x, y) in wa.iter().zip(wb) {
                        // Positions to 10 cm; scales to 25 % (a low-score detection's scales move most; the reference-axis scales mix the
                        // along- and across-heading ones by the heading).
                        assert!((0..2).all(|c| close(x[c], y[c], 0.1)) && (2..4).all(|c| close(x[c], y[c], 0.25 * y[c].abs().max(0.1))), "{x:?} vs {y:?}");
                    }
                }
            }
            ndet += a.dets.len();
        }
        assert!(ngt > 0 && ndet > 0, "{ngt} ground-truth vehicles, {ndet} detections");
        // (Above: detections equal in number, boxes to 1 cm and 0.05 rad, scores to 1e-3,
        // waypoints to 10 cm and their scales to 25 %: the format carries the ego pose of each sensor frame only, not the 100 Hz pose
        // stream, so the runtime's pose interpolation and ego velocity (radar compensation)
        // differ slightly.)
        // The same figures from both sets of records.
        let (ra, rb) = (protocol::report("ns", &cfg, &ns), protocol::report("native", &cfg, &nat));
        assert_eq!((ra.frames, ra.ground_truth), (rb.frames, rb.ground_truth));
        assert!(close(ra.ap[0], rb.ap[0], 1e-9) && close(ra.ap[1], rb.ap[1], 1e-9), "{:?} vs {:?}", ra.ap, rb.ap);
        assert!(ra.ap[0] > 0.0 && ra.recall_points[0].all.n > 0, "no true positive to compare: AP {:?}", ra.ap);
        for (x, y) in ra.recall_points.iter().chain(&ra.baseline).zip(rb.recall_points.iter().chain(&rb.baseline)) {
            assert_eq!((x.threshold.is_some(), x.all.n, x.moving.n), (y.threshold.is_some(), y.all.n, y.moving.n));
            for (u, v) in [(x.all.ade, y.all.ade), (x.all.fde, y.all.fde), (x.moving.ade, y.moving.ade), (x.moving.fde, y.moving.fde)] {
                assert!((u.is_nan() && v.is_nan()) || close(u, v, 5e-3), "{u} vs {v}");
            }
        }
        for (x, y) in ra.multi.min_ade.iter().zip(&rb.multi.min_ade) {
            assert!(x.2 == y.2 && ((x.1.is_nan() && y.1.is_nan()) || close(x.1, y.1, 5e-3)));
        }
        let _: &[FrameRecord] = &ns;
        std::fs::remove_dir_all(&root).ok();
    }
}
