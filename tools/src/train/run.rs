//! `liranet train`: simulate the training scenes, then Adam with the paper's schedule shape (the
//! learning rate drops ×0.1 at 75 % and again at 95 % of the steps, as 1.5 and 1.9 of 2 epochs),
//! checkpointing so that a run resumes after an interruption (weights and step; Adam's moment
//! estimates restart from zero on resume). Batches are drawn from a seeded generator keyed by the
//! step, so a resumed run sees the same batches as an uninterrupted one.

use std::path::{Path, PathBuf};

use burn::prelude::*;
use serde::{Deserialize, Serialize};

use liranet::Config as RuntimeConfig;
use liranet::model::network::{LiRaNetConfig, TrajectoryFormulation};
use liranet::model::weights;

use liranet::model::network::LiRaNet;

use super::distributed::global_batch;
use super::store::{CompactSample, expand_batch};
use super::targets::frame_targets;
use super::trainer::{LossParts, TrainSettings, det_grid, optimizer, step_placed};
use crate::sim::dataset::samples;
use crate::sim::scene::{Scene, SceneConfig};

/// A training run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Recipe {
    /// Runtime config the model is for.
    pub config: RuntimeConfig,
    /// Simulator seeds of the training scenes.
    pub seeds: Vec<u64>,
    /// Seconds per scene.
    pub seconds: f64,
    /// Take every n-th lidar frame (2 = 10 Hz).
    pub every: usize,
    /// Optimisation steps.
    pub steps: usize,
    /// Samples per step.
    pub batch: usize,
    /// Initial learning rate.
    pub lr: f64,
    /// Seed of initialisation and batch order.
    pub seed: u64,
    /// Steps between checkpoints.
    pub checkpoint_every: usize,
    /// Trajectory formulation (absent in recipes written before it existed: single).
    #[serde(default = "single")]
    pub trajectory: TrajectoryFormulation,
    /// Trajectory modes (1 for single; the paper uses 16 for MTP and MultiPath).
    #[serde(default = "one")]
    pub modes: usize,
    /// Loss and training-ROI settings (absent in older recipes: KL, ROIs at the true boxes).
    #[serde(default = "TrainSettings::legacy")]
    pub settings: TrainSettings,
    /// Network widths (absent in older recipes: the first shape).
    #[serde(default = "NetworkShape::legacy")]
    pub network: NetworkShape,
    /// Also train on frames without any vehicle (absent in older recipes: no), so that empty
    /// roads are seen as background.
    #[serde(default)]
    pub keep_empty_frames: bool,
    /// Share of training samples reflected across the vehicle's x axis (absent in older
    /// recipes: none); see [`super::store::expand_mirrored`].
    #[serde(default)]
    pub mirror_share: f64,
    /// Data-parallel workers (absent in older recipes: one); `batch` is the global batch, split
    /// between them ([`super::distributed`]). A run resumes with another worker count: the
    /// global batches do not depend on it.
    #[serde(default = "one")]
    pub world_size: usize,
    /// Weights the run starts from instead of a fresh initialisation (a fine-tune; absent:
    /// fresh, and left out of the recipe's JSON, so that older recipes still resume). Read at
    /// step 0 only: a resumed run goes on from its own checkpoint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init: Option<InitWeights>,
}

/// A weights file a run starts from, named by its size and FNV-1a hash as well as its path, so
/// that the recipe says which file it was and a file changed since is refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitWeights {
    /// Where the file was read.
    pub path: PathBuf,
    /// Its length, bytes.
    pub bytes: u64,
    /// FNV-1a (64 bit) of its bytes, hex.
    pub fnv1a64: String,
}

impl InitWeights {
    /// Names the file at `path` (read to hash it).
    pub fn of(path: &Path) -> Result<InitWeights, String> {
        let b = std::fs::read(path).map_err(|e| format!("--init {}: {e}", path.display()))?;
        Ok(InitWeights::named(path, &b))
    }

    fn named(path: &Path, b: &[u8]) -> InitWeights {
        InitWeights { path: path.to_path_buf(), bytes: b.len() as u64, fnv1a64: format!("{:016x}", fnv1a64(b)) }
    }

    /// The network in the file, on `device`, after checking that it is still the file the
    /// recipe names and that its shape is `want`'s (the Laplace-scale calibration and the late
    /// radar fusion's share aside: a fine-tune trains the scales and the forecasts themselves, and
    /// `liranet calibrate [--radar-acceleration]` fits both anew).
    fn load(&self, cfg: &RuntimeConfig, want: &LiRaNetConfig, device: &Device) -> Result<LiRaNet, String> {
        // Read once: the bytes hashed are the bytes loaded.
        let bytes = std::fs::read(&self.path).map_err(|e| format!("--init {}: {e}", self.path.display()))?;
        let now = InitWeights::named(&self.path, &bytes);
        if now != *self {
            return Err(format!("--init {}: the file changed since the recipe named it ({} bytes, FNV-1a {} then; {} bytes, {} now)", self.path.display(), self.bytes, self.fnv1a64, now.bytes, now.fnv1a64));
        }
        let (mut net, mut got) = weights::load_bytes(bytes, &self.path.display().to_string(), cfg, device).map_err(|e| format!("--init {}: {e}", self.path.display()))?;
        got.scale_calibration = None;
        got.radar_acceleration_share = None;
        // A file with radar in its first scale starts a run without it: block 1's first branch
        // drops its weights on the radar channels, every other weight as it was.
        if got.radar_sweeps > 0 && got.radar_in_first_scale() && !want.radar_in_first_scale() {
            net = net.without_first_scale_radar().ok_or_else(|| format!("--init {}: its radar cannot be taken out of the first scale", self.path.display()))?;
            got.radar_first_scale = Some(false);
        }
        let (g, w) = (serde_json::to_value(&got).unwrap(), serde_json::to_value(want).unwrap());
        if g != w {
            let differ: Vec<String> = w.as_object().into_iter().flatten().filter(|(k, v)| g.get(k.as_str()) != Some(v)).map(|(k, v)| format!("{k}: {} (recipe {v})", g.get(k.as_str()).map_or("absent".into(), |x| x.to_string()))).collect();
            return Err(format!("--init {}: a network of another shape than the recipe's: {}", self.path.display(), differ.join(", ")));
        }
        Ok(net)
    }
}

/// FNV-1a, 64 bit.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The network widths a recipe chooses (the rest follows from the runtime config).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NetworkShape {
    /// Radar channels into the backbone.
    pub radar_channels: usize,
    /// Output width of each per-sweep radar MLP g^m.
    pub radar_spatial: usize,
    /// Hidden width of g^m (None: `radar_spatial`).
    pub radar_hidden: Option<usize>,
    /// Hidden width of the temporal radar MLP (None: `radar_channels`).
    pub radar_temporal: Option<usize>,
    /// ROI samples per side.
    pub roi_samples: usize,
    /// Whether the radar features join the first scale (absent in older recipes: yes);
    /// [`LiRaNetConfig::radar_first_scale`], whose `None` it writes for yes (so that a file of
    /// an older shape is of this shape).
    #[serde(default = "yes")]
    pub radar_first_scale: bool,
}

fn yes() -> bool {
    true
}

impl NetworkShape {
    /// The shape of the first shipped models: g^m 7 → 8 → 8, temporal M·8 → 4 → 4, 16 × 16 ROI.
    pub fn legacy() -> Self {
        NetworkShape { radar_channels: 4, radar_spatial: 8, radar_hidden: None, radar_temporal: None, roi_samples: 16, radar_first_scale: true }
    }

    /// Applies the widths to a network config.
    pub fn apply(&self, c: LiRaNetConfig) -> LiRaNetConfig {
        LiRaNetConfig { radar_channels: self.radar_channels, radar_spatial: self.radar_spatial, radar_hidden: self.radar_hidden, radar_temporal: self.radar_temporal, roi_samples: self.roi_samples, radar_first_scale: (!self.radar_first_scale).then_some(false), ..c }
    }
}

impl Default for NetworkShape {
    /// Radar wide enough to carry a signed velocity and its change over the sweeps
    /// (g^m 7 → 32 → 16, temporal M·16 → 32 → 4: the four channels into the backbone keep the
    /// latency), and an odd 21 × 21 ROI (1.9 m pitch) whose centre sample is the actor's own cell.
    fn default() -> Self {
        NetworkShape { radar_channels: 4, radar_spatial: 16, radar_hidden: Some(32), radar_temporal: Some(32), roi_samples: 21, radar_first_scale: true }
    }
}

fn single() -> TrajectoryFormulation {
    TrajectoryFormulation::Single
}

fn one() -> usize {
    1
}

/// MultiPath anchors from the training targets: k-means (k = `modes`) over the futures (actor
/// frame) of every target with its whole future labelled, at most 20 000 of them.
pub fn anchors_from(data: &[CompactSample], cfg: &RuntimeConfig, modes: usize, seed: u64) -> Result<Vec<f32>, String> {
    let grid = det_grid(cfg);
    let t = cfg.waypoints();
    let mut futures: Vec<Vec<f32>> = data
        .iter()
        .flat_map(|s| frame_targets(&s.labels, &grid).objects)
        .filter(|o| o.future.len() == t && o.future.iter().all(Option::is_some))
        .map(|o| o.future.iter().flatten().flatten().copied().collect())
        .collect();
    if futures.is_empty() {
        return Err("no training target has a whole future to cluster into anchors".into());
    }
    let stride = futures.len().div_ceil(20_000);
    futures = futures.into_iter().step_by(stride).collect();
    Ok(super::anchors::kmeans(&futures, modes, 100, seed).into_iter().flatten().collect())
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct State {
    step: usize,
    /// (step, cls, reg, traj, total) every 10 steps.
    losses: Vec<(usize, f32, f32, f32, f32)>,
    recipe: Recipe,
    /// (first step, worker count) of each stretch of the run (absent in older states).
    #[serde(default)]
    workers: Vec<(usize, usize)>,
}

/// The recipe as a resume compares it: the worker count may change between stretches.
fn resumable(r: &Recipe) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap();
    if let Some(o) = v.as_object_mut() {
        o.remove("world_size");
    }
    v
}

/// Learning rate at `step` of `steps`.
pub fn lr_at(base: f64, step: usize, steps: usize) -> f64 {
    let f = step as f64 / steps.max(1) as f64;
    if f >= 0.95 {
        base * 0.01
    } else if f >= 0.75 {
        base * 0.1
    } else {
        base
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(tmp, path)
}

/// Runs (or resumes) a recipe into `out`; `progress(step, losses)` after each step and
/// `message` for phases. Writes `out/model.safetensors` at the end.
pub fn train(recipe: &Recipe, out: &Path, progress: &mut dyn FnMut(usize, &LossParts), message: &mut dyn FnMut(&str)) -> Result<PathBuf, String> {
    train_from(recipe, None, &[], out, progress, message)
}

/// As [`train`] (simulated scenes, or a nuScenes-format `source`), data-parallel over `devices`
/// (burn devices, not autodiff; one worker each, `recipe.world_size` of them) when there are
/// two or more, on the recipe config's device when there are none.
pub fn train_on(recipe: &Recipe, source: Option<&crate::data::nuscenes::replay::Source>, devices: &[Device], out: &Path, progress: &mut dyn FnMut(usize, &LossParts), message: &mut dyn FnMut(&str)) -> Result<PathBuf, String> {
    train_from(recipe, source, devices, out, progress, message)
}

/// As [`train`], on the keyframes of a nuScenes-format dataset instead of simulated scenes (the
/// recipe's `seeds`, `seconds` and `every` are not used): each selected scene is replayed
/// through a runtime pipeline ([`crate::data::nuscenes::replay::samples`]) and every warm
/// keyframe becomes a training sample. The source is kept in `out/nuscenes.json`; resuming
/// with another source is refused.
pub fn train_nuscenes(recipe: &Recipe, source: &crate::data::nuscenes::replay::Source, out: &Path, progress: &mut dyn FnMut(usize, &LossParts), message: &mut dyn FnMut(&str)) -> Result<PathBuf, String> {
    train_from(recipe, Some(source), &[], out, progress, message)
}

fn train_from(recipe: &Recipe, source: Option<&crate::data::nuscenes::replay::Source>, devices: &[Device], out: &Path, progress: &mut dyn FnMut(usize, &LossParts), message: &mut dyn FnMut(&str)) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    if let Some(src) = source {
        let path = out.join("nuscenes.json");
        let want = serde_json::to_value(src).map_err(|e| e.to_string())?;
        if let Ok(text) = std::fs::read_to_string(&path) {
            let had: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            if had != want && out.join("state.json").exists() {
                return Err(format!("{} holds a run on another dataset ({}); use a new --out", out.display(), path.display()));
            }
        }
        write_atomic(&path, serde_json::to_string_pretty(&want).unwrap().as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    } else if out.join("nuscenes.json").exists() && out.join("state.json").exists() {
        return Err(format!("{} holds a run on a nuScenes-format dataset; use a new --out", out.display()));
    }
    let ckpt = out.join("checkpoint.safetensors");
    let state_path = out.join("state.json");
    let cfg = &recipe.config;
    if recipe.world_size != devices.len().max(1) {
        return Err(format!("the recipe names {} worker(s) but {} device(s) were given", recipe.world_size, devices.len().max(1)));
    }
    // burn's sync server for the data-parallel workers, first: a backend without collectives is
    // refused before any data is prepared.
    let context = if devices.len() >= 2 { Some(super::distributed::start(devices)?) } else { None };
    // The config's device (flex on the CPU, deterministic given the seed, or wgpu), or the
    // first data-parallel device (rank 0's).
    let device = match devices.first() {
        Some(d) => d.clone().autodiff(),
        None => liranet::model::device::device_for(cfg.device).map_err(|e| e.to_string())?.autodiff(),
    };
    device.seed(recipe.seed);
    if (recipe.trajectory == TrajectoryFormulation::Single) != (recipe.modes == 1) || recipe.modes == 0 {
        return Err(format!("{:?} with {} modes: single takes exactly one mode, MTP and MultiPath more", recipe.trajectory, recipe.modes));
    }
    let ncfg = recipe.network.apply(LiRaNetConfig::for_runtime(cfg).with_modes(recipe.modes).with_trajectory(Some(recipe.trajectory)));
    let resuming = ckpt.exists() && state_path.exists();
    let (mut net, mut state) = if resuming {
        let mut st: State = serde_json::from_str(&std::fs::read_to_string(&state_path).map_err(|e| e.to_string())?).map_err(|e| format!("state.json: {e}"))?;
        if resumable(&st.recipe) != resumable(recipe) {
            return Err(format!("{} holds a run of another recipe; use a new --out", out.display()));
        }
        let (net, _) = weights::load(&ckpt, cfg, &device).map_err(|e| e.to_string())?;
        if st.workers.is_empty() {
            st.workers.push((0, st.recipe.world_size));
        }
        if st.recipe.world_size != recipe.world_size {
            message(&format!("resuming at step {} with {} worker(s) instead of {}", st.step, recipe.world_size, st.recipe.world_size));
            st.workers.push((st.step, recipe.world_size));
            st.recipe.world_size = recipe.world_size;
        } else {
            message(&format!("resuming at step {}", st.step));
        }
        (net, st)
    } else {
        let net = match &recipe.init {
            None => ncfg.init(&device),
            Some(init) => {
                let net = init.load(cfg, &ncfg, &device)?;
                message(&format!("starting from the weights of {}", init.path.display()));
                net
            }
        };
        (net, State { step: 0, losses: Vec::new(), recipe: recipe.clone(), workers: vec![(0, recipe.world_size)] })
    };
    if recipe.mirror_share > 0.0 && (cfg.lidar.y_min + cfg.lidar.y_max).abs() > 1e-9 {
        return Err(format!("mirroring needs a grid symmetric about y = 0 (y from {} to {})", cfg.lidar.y_min, cfg.lidar.y_max));
    }
    let mut data: Vec<CompactSample> = Vec::new();
    let shared_cfg = std::sync::Arc::new(cfg.clone());
    if let Some(src) = source {
        use crate::data::nuscenes::replay;
        message(&format!("reading {}", src.describe()));
        let sc = replay::open(src, &mut |w| message(w))?;
        message(&format!("replaying {} scene(s) of {}", sc.streams.len(), src.describe()));
        for (k, st) in &sc.streams {
            for s in replay::samples(cfg, &sc.db, st, &src.replay_options(), *k as u64)? {
                data.push(CompactSample::new(&s, &shared_cfg)?);
            }
        }
    } else {
        message(&format!("simulating {} training scenes", recipe.seeds.len()));
        for &seed in &recipe.seeds {
            let scene = Scene::simulate(&SceneConfig::new(seed, recipe.seconds));
            for s in samples(&scene, cfg, cfg.history_window_s(), recipe.every).map_err(|e| e.to_string())? {
                data.push(CompactSample::new(&s, &shared_cfg)?);
            }
        }
    }
    let grid = det_grid(cfg);
    // Older recipes trained on frames with at least one target only.
    let data: Vec<CompactSample> = data.into_iter().filter(|s| recipe.keep_empty_frames || !frame_targets(&s.labels, &grid).objects.is_empty()).collect();
    if data.is_empty() {
        return Err("no training frame holds a vehicle".into());
    }
    message(&format!("{} training samples ({:.0} MB)", data.len(), data.iter().map(|s| s.bytes()).sum::<usize>() as f64 / 1e6));
    if recipe.trajectory == TrajectoryFormulation::Multipath && !resuming && recipe.init.is_none() {
        let a = anchors_from(&data, cfg, recipe.modes, recipe.seed)?;
        let t = cfg.waypoints();
        if !net.set_anchors(Tensor::<1>::from_floats(a.as_slice(), &device).reshape([recipe.modes, t, 2])) {
            return Err("the network has no MultiPath anchors to set".into());
        }
        message(&format!("{} MultiPath anchors from k-means over the training futures", recipe.modes));
    }
    let settings = TrainSettings { lr: recipe.lr, ..recipe.settings };
    let checkpoint_at = |step: usize| step % recipe.checkpoint_every.max(1) == 0 || step == recipe.steps;
    // After a step (rank 0's network when it is to be checkpointed): losses, progress, checkpoint.
    let mut after = |step: usize, parts: &LossParts, rank0: Option<&LiRaNet>, state: &mut State| -> Result<(), String> {
        if (step - 1) % 10 == 0 {
            state.losses.push((step - 1, parts.cls, parts.reg, parts.traj, parts.total));
        }
        state.step = step;
        progress(step, parts);
        if let Some(net) = rank0 {
            let tmp = out.join("checkpoint.tmp.safetensors");
            weights::save(net, &ncfg, cfg, &tmp).map_err(|e| e.to_string())?;
            std::fs::rename(&tmp, &ckpt).map_err(|e| e.to_string())?;
            write_atomic(&state_path, serde_json::to_string_pretty(&*state).unwrap().as_bytes()).map_err(|e| e.to_string())?;
        }
        Ok(())
    };
    if let Some(context) = &context {
        // Data-parallel: one worker per device over burn's collectives; the same global batches.
        use super::distributed::{Run, train_data_parallel};
        message(&format!("data-parallel over {} devices, global batch {} ({} per worker)", devices.len(), recipe.batch, recipe.batch / devices.len()));
        let lr = |s: usize| lr_at(recipe.lr, s, recipe.steps);
        let run = Run { cfg, settings, grid, batch: recipe.batch, seed: recipe.seed, mirror_share: recipe.mirror_share, steps: state.step..recipe.steps, lr_at: &lr, checkpoint_at: &checkpoint_at };
        let store = std::sync::Arc::new(data);
        net = train_data_parallel(net, store, devices, context, &run, &mut |s, p, n| after(s, p, n, &mut state))?;
    } else {
        let mut optim = optimizer();
        while state.step < recipe.steps {
            let g = global_batch(&data, &grid, recipe.batch, recipe.seed, state.step, recipe.mirror_share, &settings);
            let pick: Vec<&CompactSample> = g.picks.iter().map(|&i| &data[i]).collect();
            let inputs = expand_batch(&pick, &g.mirror, &g.no_map, &device);
            let lr = lr_at(recipe.lr, state.step, recipe.steps);
            let (n, parts) = step_placed(net, &mut optim, cfg, inputs, &g.targets, g.placed, g.norm, &settings, lr, &device);
            net = n;
            let step = state.step + 1;
            after(step, &parts, checkpoint_at(step).then_some(&net), &mut state)?;
        }
    }
    let model = out.join("model.safetensors");
    weights::save(&net, &ncfg, cfg, &model).map_err(|e| e.to_string())?;
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-step single-trajectory recipe on a 24 m grid and one busy 3 s scene.
    fn tiny_recipe() -> Recipe {
        let mut cfg = RuntimeConfig::compact();
        (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.0, 12.0, -12.0, 12.0);
        Recipe { seeds: vec![crate::train::busy_seed(&cfg, 3.0, 4, 2)], config: cfg, seconds: 3.0, every: 4, steps: 1, batch: 2, lr: 1e-3, seed: 1, checkpoint_every: 1, trajectory: TrajectoryFormulation::Single, modes: 1, settings: TrainSettings::default(), network: NetworkShape::default(), keep_empty_frames: true, mirror_share: 0.5, world_size: 1, init: None }
    }

    #[test]
    fn schedule_shape() {
        assert_eq!(lr_at(1.0, 0, 100), 1.0);
        assert_eq!(lr_at(1.0, 74, 100), 1.0);
        assert!((lr_at(1.0, 75, 100) - 0.1).abs() < 1e-12);
        assert!((lr_at(1.0, 95, 100) - 0.01).abs() < 1e-12);
    }

    #[test]
    fn an_interrupted_run_resumes_to_the_same_step_count() {
        let recipe = Recipe { steps: 4, batch: 1, checkpoint_every: 2, trajectory: TrajectoryFormulation::Multipath, modes: 3, ..tiny_recipe() };
        let dir = std::env::temp_dir().join(format!("liranet-train-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // "Interrupt" after 2 steps by running a 2-step copy of the recipe's state, then resume.
        let mut short = recipe.clone();
        short.steps = 2;
        let mut seen = Vec::new();
        let r = train(&short, &dir, &mut |s, _| seen.push(s), &mut |_| {});
        assert!(r.is_ok(), "{r:?}");
        // A different recipe in the same folder is refused.
        assert!(train(&recipe, &dir, &mut |_, _| {}, &mut |_| {}).is_err());
        // Make the saved state look like an interrupted run of the full recipe and resume it.
        let st = std::fs::read_to_string(dir.join("state.json")).unwrap().replace("\"steps\": 2", "\"steps\": 4");
        std::fs::write(dir.join("state.json"), st).unwrap();
        let mut resumed = Vec::new();
        let model = train(&recipe, &dir, &mut |s, _| resumed.push(s), &mut |_| {}).unwrap();
        assert_eq!(seen, vec![1, 2]);
        assert_eq!(resumed, vec![3, 4]);
        // The MultiPath anchors (k-means over the futures) survive checkpoint, resume and save.
        let (net, ncfg) = liranet::model::weights::load(&model, &recipe.config, &Device::flex()).unwrap();
        assert_eq!((ncfg.modes, ncfg.formulation()), (3, TrajectoryFormulation::Multipath));
        let a = net.anchors().unwrap().into_data().try_to_vec::<f32>().unwrap();
        assert!(a.iter().any(|v| v.abs() > 0.1), "anchors set");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Every tensor of two weights files, by name.
    fn tensors(path: &Path) -> std::collections::BTreeMap<String, Vec<f32>> {
        let bytes = std::fs::read(path).unwrap();
        let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
        st.tensors().into_iter().map(|(name, t)| (name, t.data().chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect())).collect()
    }

    fn largest_difference(a: &std::collections::BTreeMap<String, Vec<f32>>, b: &std::collections::BTreeMap<String, Vec<f32>>) -> f32 {
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
        a.iter().flat_map(|(k, v)| v.iter().zip(&b[k]).map(|(x, y)| (x - y).abs())).fold(0.0, f32::max)
    }

    /// A run started from a weights file (`--init`) starts from that network, not a fresh one:
    /// with a learning rate too small to move an f32 weight by a visible amount (1e-12, Adam's
    /// steps being about the learning rate), one step later every tensor is the file's within
    /// 1e-9, while a run without it differs by far more (at least by the file's own first
    /// Adam step, ~1e-3: the fresh initialisation itself may even be the file's, burn's
    /// seed being global to the process and the tests running side by side). The recipe names the file;
    /// a file changed since, a network of another shape and a resume with another file are
    /// refused.
    #[test]
    fn a_run_from_weights_starts_from_them_and_refuses_another_shape_or_file() {
        let base = Recipe { batch: 1, ..tiny_recipe() };
        let dir = std::env::temp_dir().join(format!("liranet-train-init-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let first = train(&base, &dir.join("a"), &mut |_, _| {}, &mut |_| {}).unwrap();
        let init = InitWeights::of(&first).unwrap();
        assert_eq!(init.bytes, std::fs::metadata(&first).unwrap().len());
        let tiny = Recipe { seed: 2, lr: 1e-12, init: Some(init.clone()), settings: TrainSettings { lr: 1e-12, ..base.settings }, ..base.clone() };
        let mut said = Vec::new();
        let tuned = train(&tiny, &dir.join("b"), &mut |_, _| {}, &mut |m| said.push(m.to_string())).unwrap();
        assert!(said.iter().any(|m| m.starts_with("starting from the weights of")), "{said:?}");
        let fresh = train(&Recipe { init: None, ..tiny.clone() }, &dir.join("c"), &mut |_, _| {}, &mut |_| {}).unwrap();
        let (a, b, c) = (tensors(&first), tensors(&tuned), tensors(&fresh));
        let (same, other) = (largest_difference(&a, &b), largest_difference(&a, &c));
        assert!(same <= 1e-9, "the fine-tune moved a weight by {same}");
        assert!(other > 1e-4, "a run without --init is only {other} from the file: the test cannot tell them apart");
        // The recipe in the run's state names the file.
        let st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("b/state.json")).unwrap()).unwrap();
        assert_eq!(st["recipe"]["init"]["fnv1a64"], serde_json::json!(init.fnv1a64));
        // Without an init the recipe's JSON has no such field (older recipes resume as before).
        let st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("c/state.json")).unwrap()).unwrap();
        assert!(st["recipe"].get("init").is_none());
        // Another network shape (narrower radar) is refused, naming what differs.
        let narrow = Recipe { network: NetworkShape { radar_hidden: Some(16), ..NetworkShape::default() }, ..tiny.clone() };
        let e = train(&narrow, &dir.join("d"), &mut |_, _| {}, &mut |_| {}).unwrap_err();
        assert!(e.contains("another shape") && e.contains("radar_hidden: 32 (recipe 16)"), "{e}");
        // A run without radar in the first scale starts from the file with block 1's first
        // branch's weights on the 4 radar channels (the last of its 32 + 8 + 4 inputs) dropped,
        // and every other weight the file's.
        let thin = Recipe { network: NetworkShape { radar_first_scale: false, ..NetworkShape::default() }, ..tiny.clone() };
        let thinned = tensors(&train(&thin, &dir.join("f"), &mut |_, _| {}, &mut |_| {}).unwrap());
        let key = "block1.b1.conv.weight";
        let (wide, got) = (&a[key], &thinned[key]);
        assert_eq!((wide.len(), got.len()), (24 * 44 * 9, 24 * 40 * 9));
        let want: Vec<f32> = wide.chunks_exact(44 * 9).flat_map(|o| o[..40 * 9].to_vec()).collect();
        assert!(got.iter().zip(&want).all(|(x, y)| (x - y).abs() <= 1e-9), "block 1's first branch is not the file's on the lidar and map channels");
        let rest = |m: &std::collections::BTreeMap<String, Vec<f32>>| m.iter().filter(|(k, _)| k.as_str() != key).map(|(k, v)| (k.clone(), v.clone())).collect::<std::collections::BTreeMap<_, _>>();
        assert!(largest_difference(&rest(&a), &rest(&thinned)) <= 1e-9, "a weight other than block 1's first branch moved");
        // Resuming run b with another file is refused (the recipe differs).
        let other = Recipe { init: Some(InitWeights::of(&fresh).unwrap()), steps: 2, ..tiny.clone() };
        let mut st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("b/state.json")).unwrap()).unwrap();
        st["recipe"]["steps"] = 2.into();
        std::fs::write(dir.join("b/state.json"), serde_json::to_string(&st).unwrap()).unwrap();
        assert!(train(&other, &dir.join("b"), &mut |_, _| {}, &mut |_| {}).unwrap_err().contains("another recipe"));
        // A file changed since the recipe named it is refused.
        std::fs::copy(&fresh, &first).unwrap();
        let e = train(&tiny, &dir.join("e"), &mut |_, _| {}, &mut |_| {}).unwrap_err();
        assert!(e.contains("changed since the recipe named it"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_run_checkpointed_by_two_workers_resumes_on_one_and_records_both() {
        let recipe = Recipe { steps: 4, checkpoint_every: 2, ..tiny_recipe() };
        let dir = std::env::temp_dir().join(format!("liranet-train-world-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // A recipe naming two workers without their devices is refused before anything runs.
        let two = Recipe { world_size: 2, ..recipe.clone() };
        let e = train(&two, &dir, &mut |_, _| {}, &mut |_| {}).unwrap_err();
        assert!(e.contains("2 worker(s) but 1 device(s)"), "{e}");
        // Two steps, then make the checkpoint look like two workers' (what rank 0 writes).
        let short = Recipe { steps: 2, ..recipe.clone() };
        train(&short, &dir, &mut |_, _| {}, &mut |_| {}).unwrap();
        let mut st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
        assert_eq!(st["workers"], serde_json::json!([[0, 1]]));
        st["recipe"]["steps"] = 4.into();
        st["recipe"]["world_size"] = 2.into();
        st["workers"] = serde_json::json!([[0, 2]]);
        std::fs::write(dir.join("state.json"), serde_json::to_string(&st).unwrap()).unwrap();
        // Resumed by one worker: the same run (the global batches do not depend on the count).
        let mut said = Vec::new();
        let mut steps = Vec::new();
        train(&recipe, &dir, &mut |s, _| steps.push(s), &mut |m| said.push(m.to_string())).unwrap();
        assert_eq!(steps, vec![3, 4]);
        assert!(said.iter().any(|m| m.contains("with 1 worker(s) instead of 2")), "{said:?}");
        let st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
        assert_eq!(st["workers"], serde_json::json!([[0, 2], [2, 1]]));
        assert_eq!(st["recipe"]["world_size"], 1);
        // Another recipe (not just another worker count) is still refused.
        let other = Recipe { lr: 2e-3, ..recipe.clone() };
        assert!(train(&other, &dir, &mut |_, _| {}, &mut |_| {}).unwrap_err().contains("another recipe"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
