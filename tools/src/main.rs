//! `liranet`: the project's command-line tool — simulate, render, train, evaluate, ablate,
//! replay recordings, inspect configs. Each command's flags and handler live in `cli/<command>.rs`; this file holds the command
//! list and the dispatch.

use clap::{Parser, Subcommand};

mod cli;

#[derive(Parser)]
#[command(name = "liranet", version, about = "LiRaNet tools: simulate, render, config")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate a scene (lidar, five radars, poses, map, labels) and write it to a directory, in
    /// the native format or (`--format nuscenes`) as a nuScenes-format dataset.
    Simulate(cli::simulate::Args),
    /// Render lidar frames of a scene to PNG (bird's-eye view, ego frame).
    Render(cli::render::Args),
    /// Train LiRaNet end to end on simulated scenes or a nuScenes-format dataset (resumes from
    /// OUT's checkpoint).
    Train(cli::train::Args),
    /// Print parameter counts and FLOPs of the presets' networks.
    Info,
    /// Trained-model sanity on held-out seeds: AP@0.5/0.7 and FDE against constant velocity.
    Sanity(cli::sanity::Args),
    /// The paper's evaluation protocol on held-out seeds: detection AP, ADE/FDE at 60/80 % recall
    /// (all, moving), minADE_k, calibration, the Kalman detect-track-predict baseline, and the
    /// Fig. 4 breakdown plots (radar model against no-radar model).
    Eval(cli::eval::Args),
    /// Fit the Laplace-scale calibration factors of a trained model on calibration scenes (63.2 %
    /// of the errors within one scale, along and across the heading) and write a calibrated copy;
    /// with --radar-acceleration, first the share of the detections' radar acceleration that the
    /// decode stage adds to their forecasts.
    Calibrate(cli::calibrate::Args),
    /// The paper's radar ablations (history, K and d, radar-grid resolution) by short training
    /// runs on the compact preset, each evaluated on held-out seeds; prints the plan and its cost
    /// first.
    Ablate(cli::ablate::Args),
    /// Print a preset's config JSON, or validate a config file, or print tensor shapes.
    Config(cli::config::Args),
    /// Re-run a flight recording (`liranet_context_start_recording`) through a fresh pipeline:
    /// every result as JSON, compared byte for byte with the recorded one.
    Replay(cli::replay::Args),
    /// Inspect a nuScenes-format dataset as liranet reads it (`stats`, `dump`).
    Dataset(cli::dataset::Args),
}

fn main() {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Simulate(args) => cli::simulate::run(args),
        Cmd::Render(args) => cli::render::run(args),
        Cmd::Train(args) => cli::train::run(args),
        Cmd::Info => cli::info::run(),
        Cmd::Sanity(args) => cli::sanity::run(args),
        Cmd::Eval(args) => cli::eval::run(args),
        Cmd::Ablate(args) => cli::ablate::run(args),
        Cmd::Calibrate(args) => cli::calibrate::run(args),
        Cmd::Config(args) => cli::config::run(args),
        Cmd::Dataset(args) => cli::dataset::run(args),
        Cmd::Replay(args) => cli::replay::run(args),
    }
}
