//! `liranet simulate`: simulate a scene and write it to a directory and/or print its statistics.

use std::path::PathBuf;

use liranet_tools::data::nuscenes::export::Exporter;
use liranet_tools::sim::scene::{Scene, SceneConfig};
use liranet_tools::sim::stats;

use super::{bar, fail};

// The flags of the subcommand; its help text is the doc comment of `Cmd::Simulate` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// Seed; the same seed gives bit-identical output.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seconds of driving.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Output directory (omit with --stats to only print statistics).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print lidar/radar points per vehicle against range and the motion shares.
    #[arg(long)]
    stats: bool,
    /// Share of kerb parking spots holding a parked vehicle (0–1).
    #[arg(long, default_value_t = 0.35)]
    parked_share: f64,
    /// Moving vehicles per km of lane.
    #[arg(long, default_value_t = 14.0)]
    density: f64,
    /// Instead of random traffic, a scripted scene on a straight road (tools/src/sim/scripted.rs):
    /// the ego at 10 m/s overtaking a car 20 m ahead at 8 m/s in the lane on its left or right,
    /// or the ego alone.
    #[arg(long, value_enum)]
    scripted: Option<ScriptedArg>,
    /// Output format: `native` (scene.json, stream.bin, …) or `nuscenes` (a nuScenes-format
    /// dataroot: VERSION/*.json, samples/, sweeps/, maps/; see docs/NUSCENES.md).
    #[arg(long, default_value = "native")]
    format: String,
    /// With `--format nuscenes`: the number of scenes, seeds SEED, SEED+1, …
    #[arg(long, default_value_t = 1)]
    scenes: u64,
    /// With `--format nuscenes`: the version folder name.
    #[arg(long, default_value = "v1.0-mini")]
    version: String,
}

/// `--scripted` values.
#[derive(Clone, Copy, clap::ValueEnum)]
enum ScriptedArg {
    /// The car in the lane left of the ego.
    OvertakeLeft,
    /// The car in the lane right of the ego.
    OvertakeRight,
    /// No other vehicle.
    Empty,
}

pub fn run(args: Args) {
    let Args { seed, seconds, out, stats: want_stats, parked_share, density, scripted, format, scenes, version } = args;
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 600.0) {
        fail(format!("--seconds must be in (0, 600], got {seconds}"));
    }
    if out.is_none() && !want_stats {
        fail("give --out DIR and/or --stats");
    }
    if !(0.0..=1.0).contains(&parked_share) {
        fail(format!("--parked-share must be in [0, 1], got {parked_share}"));
    }
    if !(density.is_finite() && (0.0..=100.0).contains(&density)) {
        fail(format!("--density must be in [0, 100] vehicles/km, got {density}"));
    }
    if !matches!(format.as_str(), "native" | "nuscenes") {
        fail(format!("--format must be native or nuscenes, got {format:?}"));
    }
    if let Some(which) = scripted {
        use liranet_tools::sim::scripted::{Placement, Script, scene};
        let placement = match which {
            ScriptedArg::OvertakeLeft => Placement::Left,
            ScriptedArg::OvertakeRight => Placement::Right,
            ScriptedArg::Empty => Placement::Empty,
        };
        let scene = scene(&Script { seconds, ..Script::overtake(placement, seed) });
        if format == "nuscenes" {
            let Some(dir) = &out else { fail("--format nuscenes needs --out DIR") };
            let sum = liranet_tools::data::nuscenes::export::export(std::slice::from_ref(&scene), dir, &version).unwrap_or_else(|e| fail(e));
            println!("wrote {} ({version}, {} samples, {} sample_data)", dir.display(), sum[0].samples, sum[0].sample_data);
        } else if let Some(dir) = &out {
            scene.write(dir).unwrap_or_else(|e| fail(format!("{}: {e}", dir.display())));
            println!("wrote {} ({} events, {} lidar frames)", dir.display(), scene.events.len(), scene.labels.len());
        }
        if want_stats {
            print!("{}", stats::compute(&scene));
        }
        return;
    }
    let config = |seed: u64| {
        let mut cfg = SceneConfig::new(seed, seconds);
        cfg.traffic.parked_share = parked_share;
        cfg.traffic.density_per_km = density;
        cfg
    };
    match format.as_str() {
        "native" => {
            if scenes != 1 {
                fail("--scenes needs --format nuscenes");
            }
        }
        "nuscenes" => {
            let Some(dir) = &out else { fail("--format nuscenes needs --out DIR") };
            if scenes == 0 || scenes > 1000 {
                fail(format!("--scenes must be in 1..=1000, got {scenes}"));
            }
            let mut ex = Exporter::new(dir, &version).unwrap_or_else(|e| fail(e));
            for s in seed..seed + scenes {
                let cfg = config(s);
                let pb = bar((seconds / cfg.lidar.period) as u64, &format!("simulating seed {s}"));
                let scene = Scene::simulate_with_progress(&cfg, &mut |d, _| pb.set_position(d));
                pb.finish_and_clear();
                let sum = ex.add_scene(&scene).unwrap_or_else(|e| fail(e));
                println!("{}: seed {s}, {} samples, {} sample_data, global = world + ({}, {}) m", sum.name, sum.samples, sum.sample_data, sum.offset[0], sum.offset[1]);
                if want_stats {
                    print!("{}", stats::compute(&scene));
                }
            }
            ex.finish().unwrap_or_else(|e| fail(e));
            println!("wrote {} ({version}, {scenes} scene(s))", dir.display());
            return;
        }
        other => fail(format!("--format must be native or nuscenes, got {other:?}")),
    }
    let cfg = config(seed);
    let pb = bar((seconds / cfg.lidar.period) as u64, "simulating");
    let scene = Scene::simulate_with_progress(&cfg, &mut |d, _| pb.set_position(d));
    pb.finish_and_clear();
    if let Some(dir) = &out {
        scene.write(dir).unwrap_or_else(|e| fail(format!("{}: {e}", dir.display())));
        println!("wrote {} ({} events, {} lidar frames)", dir.display(), scene.events.len(), scene.labels.len());
    }
    if want_stats {
        print!("{}", stats::compute(&scene));
    }
}
