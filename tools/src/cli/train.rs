//! `liranet train`: train LiRaNet end to end on simulated scenes.

use std::path::PathBuf;

use liranet::model::network::TrajectoryFormulation;

use super::{bar, fail, load_config, parse_seeds};

// The flags of the subcommand; its help text is the doc comment of `Cmd::Train` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// Runtime config: a preset name or a JSON file.
    #[arg(long, default_value = "compact")]
    config: String,
    /// Train the lidar + map baseline (radar off).
    #[arg(long)]
    radar_off: bool,
    /// Training scene seeds: "A..B" (B exclusive) or "a,b,c".
    #[arg(long, default_value = "1000..1008")]
    seeds: String,
    /// Seconds per scene.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Use every n-th lidar frame.
    #[arg(long, default_value_t = 4)]
    every: usize,
    /// Optimisation steps.
    #[arg(long, default_value_t = 2000)]
    steps: usize,
    /// Samples per step.
    #[arg(long, default_value_t = 2)]
    batch: usize,
    /// Initial learning rate (paper: 4e-4).
    #[arg(long, default_value_t = 4e-4)]
    lr: f64,
    /// Seed of initialisation and batch order.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Steps between checkpoints.
    #[arg(long, default_value_t = 50)]
    checkpoint_every: usize,
    /// Training device: cpu (flex, deterministic given the seed), gpu (wgpu) or auto.
    #[arg(long, default_value = "cpu")]
    device: String,
    /// Data-parallel workers, one per device, comma-separated: cpu, gpu, gpu:N, igpu:N,
    /// vgpu:N, swgpu (e.g. `gpu:0,gpu:1`). --batch is the global batch, split between them;
    /// gradients are all-reduced by burn's distributed engine, which in burn 0.22.1 runs on
    /// CUDA only (docs/DISTRIBUTED.md). One device: the same as --device.
    #[arg(long, conflicts_with = "device")]
    devices: Option<String>,
    /// Machines taking part (several nodes): burn 0.22.1 has no collectives across processes,
    /// so only 1 is accepted (docs/DISTRIBUTED.md).
    #[arg(long, default_value_t = 1)]
    nodes: usize,
    /// This machine's rank among --nodes.
    #[arg(long, default_value_t = 0)]
    node_rank: usize,
    /// The rank-0 machine's address (host:port) for several nodes.
    #[arg(long)]
    coordinator: Option<String>,
    /// Trajectory formulation: single, mtp or multipath.
    #[arg(long, value_enum, default_value = "single")]
    trajectory: Formulation,
    /// Trajectory modes (default: 1 for single, 16 for mtp and multipath as in the paper).
    #[arg(long)]
    modes: Option<usize>,
    /// Waypoint loss: beta-nll (β-NLL of a Laplace) or kl (the paper's Laplace KL).
    #[arg(long, value_enum, default_value = "beta-nll")]
    traj_loss: TrajLossArg,
    /// β of the β-NLL (0: plain NLL; 1: every actor gets the same mean gradient).
    #[arg(long, default_value_t = 0.5)]
    beta: f32,
    /// Ground-truth Laplace scale of the KL, m.
    #[arg(long, default_value_t = 0.2)]
    b_gt: f32,
    /// Train the trajectory header on ROIs exactly at the true boxes (no jitter, no flips).
    #[arg(long)]
    teacher_forcing: bool,
    /// Share of training ROIs turned by 180° (as a flipped detection would be).
    #[arg(long, default_value_t = 0.2)]
    flip_share: f64,
    /// The first shipped models' network widths (radar g^m 7→8→8, temporal →4→4, 16² ROI).
    #[arg(long)]
    legacy_shape: bool,
    /// Radar channels into the backbone (the temporal radar MLP's output; default: the default
    /// shape's 4). Not with --legacy-shape.
    #[arg(long, conflicts_with = "legacy_shape")]
    radar_channels: Option<usize>,
    /// Leave the radar features out of the first scale's concatenation (they join the second
    /// and third scales only; on the 0.25× radar grid the second scale is the radar grid's
    /// own). With --init from a file that has them, block 1's first branch drops its weights
    /// on the radar channels. Not with --legacy-shape.
    #[arg(long, conflicts_with = "legacy_shape")]
    no_radar_first_scale: bool,
    /// Drop frames without any vehicle from the training set (the first recipes did).
    #[arg(long)]
    skip_empty_frames: bool,
    /// Share of training samples reflected left ↔ right (y → −y), so that forecasts follow
    /// the motion evidence rather than which side of the ego a vehicle is on.
    #[arg(long, default_value_t = 0.5)]
    mirror_share: f64,
    /// Share of training samples whose map raster is zeroed, as a run without a map sees it,
    /// so that forecasts do not depend on the map to read motion (0: none).
    #[arg(long, default_value_t = 0.0)]
    map_dropout: f64,
    /// Weight λ of the trajectory loss in L = L_det + λ L_traj (the paper leaves it open).
    #[arg(long, default_value_t = 0.5)]
    lambda: f32,
    /// Start from this weights file's network instead of a fresh initialisation (a fine-tune,
    /// with the recipe's own schedule from step 0); its shape must be the recipe's. The
    /// recipe names the file by path, size and hash.
    #[arg(long)]
    init: Option<PathBuf>,
    /// Output directory (checkpoint, state, final model).
    #[arg(long)]
    out: PathBuf,
    /// Train on the keyframes of a nuScenes-format dataset (this dataroot) instead of simulated
    /// scenes; --seeds, --seconds and --every are then not used.
    #[arg(long)]
    nuscenes: Option<PathBuf>,
    /// The other nuScenes options.
    #[command(flatten)]
    ns: super::NuscenesOptions,
}

pub fn run(args: Args) {
    let Args { config, radar_off, seeds, seconds, every, steps, batch, lr, seed, checkpoint_every, device, devices, nodes, node_rank, coordinator, trajectory, modes, traj_loss, beta, b_gt, teacher_forcing, flip_share, legacy_shape, radar_channels, no_radar_first_scale, skip_empty_frames, mirror_share, map_dropout, lambda, init, out, nuscenes, ns } = args;
    let super::NuscenesOptions { version, split, skip_bad, radar_compensated, radar_devkit_filters } = ns;
    let mut cfg = load_config(&config);
    cfg.device = serde_json::from_value(serde_json::Value::String(device.clone())).unwrap_or_else(|_| fail(format!("--device {device:?}: use cpu, gpu or auto")));
    if radar_off {
        cfg.radar.enabled = false;
    }
    if nodes != 1 || node_rank != 0 || coordinator.is_some() {
        fail(format!(
            "--nodes {nodes} --node-rank {node_rank}{}: burn 0.22.1 has no collectives across processes (its sync server is in-process, NCCL's id is process-local and burn-remote panics on cross-peer all-reduce); train on one machine with --devices (docs/DISTRIBUTED.md)",
            coordinator.as_deref().map(|c| format!(" --coordinator {c}")).unwrap_or_default()
        ));
    }
    use liranet_tools::train::distributed::{init_devices, parse_devices};
    // One device: the ordinary single-device loop on it; two or more: data-parallel.
    let specs = devices.as_deref().map(parse_devices).transpose().unwrap_or_else(|e| fail(e)).unwrap_or_default();
    let workers = init_devices(&specs).unwrap_or_else(|e| fail(e));
    if workers.len() > batch {
        fail(format!("--batch {batch} is the global batch: it must give each of the {} workers a sample", workers.len()));
    }
    let seeds = parse_seeds(&seeds).unwrap_or_else(|e| fail(e));
    if steps == 0 || batch == 0 || every == 0 || !(lr.is_finite() && lr > 0.0) {
        fail("--steps, --batch and --every must be > 0 and --lr a positive number");
    }
    let trajectory = trajectory.into_lib();
    let modes = modes.unwrap_or(if trajectory == TrajectoryFormulation::Single { 1 } else { 16 });
    if !(0.0..=1.0).contains(&beta) || !(b_gt > 0.0) || !(0.0..=1.0).contains(&flip_share) || !(0.0..=1.0).contains(&mirror_share) || !(0.0..=1.0).contains(&map_dropout) || !(lambda.is_finite() && lambda > 0.0) {
        fail("--beta, --flip-share, --mirror-share and --map-dropout must lie in [0, 1] and --b-gt and --lambda be > 0");
    }
    use liranet_tools::train::trainer::{RoiJitter, TrainSettings, TrajLoss};
    let settings = TrainSettings {
        lr,
        lambda,
        traj_loss: match traj_loss {
            TrajLossArg::BetaNll => TrajLoss::BetaNll { beta },
            TrajLossArg::Kl => TrajLoss::Kl { b_gt },
        },
        roi_jitter: (!teacher_forcing).then_some(RoiJitter { flip_share, ..RoiJitter::DEFAULT }),
        map_dropout,
        ..TrainSettings::default()
    };
    let mut network = if legacy_shape { liranet_tools::train::run::NetworkShape::legacy() } else { liranet_tools::train::run::NetworkShape::default() };
    if let Some(r) = radar_channels {
        if r == 0 {
            fail("--radar-channels must be at least 1 (train the radar-off baseline with --radar-off)");
        }
        network.radar_channels = r;
    }
    if no_radar_first_scale {
        if radar_off {
            fail("--no-radar-first-scale is for a radar network (--radar-off has no radar)");
        }
        network.radar_first_scale = false;
    }
    let recipe = liranet_tools::train::run::Recipe { config: cfg, seeds, seconds, every, steps, batch, lr, seed, checkpoint_every, trajectory, modes, settings, network, keep_empty_frames: !skip_empty_frames, mirror_share, world_size: workers.len().max(1), init: init.as_deref().map(liranet_tools::train::run::InitWeights::of).transpose().unwrap_or_else(|e| fail(e)) };
    std::fs::create_dir_all(&out).unwrap_or_else(|e| fail(format!("{}: {e}", out.display())));
    let source = nuscenes.map(|root| liranet_tools::data::nuscenes::replay::Source { root, version, split, skip_bad, radar_compensated, radar_devkit_filters });
    let recipe_text = match &source {
        Some(src) => {
            // The data source beside the recipe's fields (seeds, seconds and every are not used).
            let mut v = serde_json::to_value(&recipe).unwrap();
            v["nuscenes"] = serde_json::to_value(src).unwrap();
            serde_json::to_string_pretty(&v).unwrap()
        }
        None => serde_json::to_string_pretty(&recipe).unwrap(),
    };
    std::fs::write(out.join("recipe.json"), recipe_text).unwrap_or_else(|e| fail(e));
    let pb = bar(steps as u64, "training");
    let mut avg = [0f32; 5];
    let mut step_times: Vec<f64> = Vec::new();
    let last_step = std::cell::Cell::new(std::time::Instant::now());
    let mut progress = |s: usize, p: &liranet_tools::train::trainer::LossParts| {
        step_times.push(last_step.get().elapsed().as_secs_f64());
        last_step.set(std::time::Instant::now());
        let k = 0.05;
        for (a, v) in avg.iter_mut().zip([p.cls, p.reg, p.traj, p.total, p.modes]) {
            *a = if *a == 0.0 { v } else { (1.0 - k) * *a + k * v };
        }
        pb.set_position(s as u64);
        pb.set_message(if recipe.modes > 1 {
            format!("cls {:.3} reg {:.3} traj {:.2} modes {:.2} total {:.2}", avg[0], avg[1], avg[2], avg[4], avg[3])
        } else {
            format!("cls {:.3} reg {:.3} traj {:.2} total {:.2}", avg[0], avg[1], avg[2], avg[3])
        });
    };
    // Each message (simulating or reading the scenes, anchors) restarts the step clock: a step's
    // time is the step's, not the data's preparation before it.
    let mut message = |m: &str| {
        // Skipped-scene warnings must show without a terminal too (a hidden bar prints nothing).
        if pb.is_hidden() { eprintln!("{m}") } else { pb.println(m) }
        last_step.set(std::time::Instant::now());
    };
    let r = liranet_tools::train::run::train_on(&recipe, source.as_ref(), &workers, &out, &mut progress, &mut message);
    pb.finish();
    if !step_times.is_empty() {
        // The first step includes the last phase's tail (anchors, optimiser set-up): the median.
        step_times.sort_by(f64::total_cmp);
        eprintln!("training step time: median {:.3} s over {} steps (global batch {batch}, {} worker(s))", step_times[step_times.len() / 2], step_times.len(), recipe.world_size);
    }
    match r {
        Ok(p) => println!("wrote {}", p.display()),
        Err(e) => fail(e),
    }
}

/// `--trajectory` values.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Formulation {
    /// One trajectory per actor.
    Single,
    /// MTP: anchor-free modes with probabilities.
    Mtp,
    /// MultiPath: k-means anchors plus offsets, with probabilities.
    Multipath,
}

impl Formulation {
    fn into_lib(self) -> TrajectoryFormulation {
        match self {
            Formulation::Single => TrajectoryFormulation::Single,
            Formulation::Mtp => TrajectoryFormulation::Mtp,
            Formulation::Multipath => TrajectoryFormulation::Multipath,
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum TrajLossArg {
    BetaNll,
    Kl,
}
