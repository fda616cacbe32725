//! `liranet dataset`: inspect a nuScenes-format dataset as liranet reads it.

use std::io::Write;
use std::path::PathBuf;

use liranet_tools::data::nuscenes::{stats, NuScenes};

use super::fail;

// The flags of the subcommand; its help text is the doc comment of `Cmd::Dataset` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    cmd: Sub,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// One JSON object: scenes, samples, annotations, vehicle_annotations, sample_data per
    /// channel, radar_points per radar channel (all / devkit default filters), lidar_points.
    Stats(Source),
    /// Everything liranet reads, as JSON (the devkit comparison's input): counts per table and
    /// channel, point counts and ego pose per file, every vehicle box in the ego frame of each
    /// keyframe with its future.
    Dump(Source),
}

#[derive(clap::Args)]
struct Source {
    /// The dataroot (the folder holding VERSION/, samples/, sweeps/, maps/).
    #[arg(long)]
    nuscenes: PathBuf,
    /// The version folder, e.g. v1.0-mini.
    #[arg(long, default_value = "v1.0-mini")]
    version: String,
}

pub fn run(args: Args) {
    let (src, dump) = match args.cmd {
        Sub::Stats(s) => (s, false),
        Sub::Dump(s) => (s, true),
    };
    let db = NuScenes::load(&src.nuscenes, &src.version).unwrap_or_else(|e| fail(e));
    let v = if dump { stats::dump(&db) } else { stats::stats(&db) }.unwrap_or_else(|e| fail(e));
    let text = if dump { serde_json::to_string(&v) } else { serde_json::to_string_pretty(&v) }.unwrap_or_else(|e| fail(e));
    let mut out = std::io::stdout().lock();
    // A closed pipe (`| head`) ends the output quietly.
    let _ = writeln!(out, "{text}");
}
