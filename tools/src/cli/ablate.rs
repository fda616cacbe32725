//! `liranet ablate`: the paper's radar ablations by short training runs, each evaluated on held-out seeds.

use std::path::PathBuf;

use liranet::Config;
use liranet::model::network::TrajectoryFormulation;

use super::{bar, fail, parse_seeds};

// The flags of the subcommand; its help text is the doc comment of `Cmd::Ablate` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// Optimisation steps per variant.
    #[arg(long, default_value_t = 600)]
    steps: usize,
    /// Training scene seeds.
    #[arg(long, default_value = "1000..1008")]
    train_seeds: String,
    /// Held-out evaluation seeds.
    #[arg(long, default_value = "5000..5004")]
    seeds: String,
    /// Seconds per evaluation scene.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Only these variants (comma-separated names); default all.
    #[arg(long)]
    only: Option<String>,
    /// Where the runs go (each variant resumes from its own checkpoint).
    #[arg(long, default_value = "runs/ablate")]
    out: PathBuf,
    /// Print the plan and the estimated cost, train nothing.
    #[arg(long)]
    dry_run: bool,
}

pub fn run(args: Args) {
    let Args { steps, train_seeds, seeds, seconds, only, out, dry_run } = args;
    use liranet_tools::eval::protocol;
    use liranet_tools::train::ablation;
    let train_seeds = parse_seeds(&train_seeds).unwrap_or_else(|e| fail(e));
    let seeds = parse_seeds(&seeds).unwrap_or_else(|e| fail(e));
    let mut variants = ablation::variants(&Config::compact());
    if let Some(o) = &only {
        let keep: Vec<&str> = o.split(',').map(str::trim).collect();
        if let Some(bad) = keep.iter().find(|k| !variants.iter().any(|v| v.name == **k)) {
            fail(format!("--only: no variant {bad:?} (have: {})", variants.iter().map(|v| v.name).collect::<Vec<_>>().join(", ")));
        }
        variants.retain(|v| keep.contains(&v.name));
    }
    println!("| variant | what | radar sweeps / history | K | d (cells) | radar grid |\n|---|---|---|---|---|---|");
    for v in &variants {
        let r = &v.config.radar;
        println!("| {} | {} | {} / {} s | {} | {} | {} × lidar |", v.name, v.what, r.sweeps, (r.history_s * 1000.0).round() / 1000.0, r.neighbors, r.max_distance_cells.map(|d| d.to_string()).unwrap_or("∞".into()), r.grid_ratio);
    }
    let per_step = ablation::seconds_per_step(&variants[0].config).unwrap_or_else(|e| fail(e));
    let per_eval = 2.5 * seeds.len() as f64 * seconds / 20.0 * 10.0;
    let total = variants.len() as f64 * (steps as f64 * per_step + 60.0 + per_eval);
    println!(
        "\ncost: {} variants × ({steps} steps × {per_step:.2} s measured + ~60 s simulating the training scenes + ~{per_eval:.0} s evaluating) ≈ {:.0} min on this machine",
        variants.len(),
        total / 60.0
    );
    if dry_run {
        return;
    }
    println!("\n| variant | AP@0.5 | AP@0.7 | FDE all, 80 % | FDE moving, 80 % | steps |\n|---|---|---|---|---|---|");
    for v in &variants {
        let dir = out.join(v.name);
        let recipe = liranet_tools::train::run::Recipe {
            config: v.config.clone(),
            seeds: train_seeds.clone(),
            seconds: 20.0,
            every: 4,
            steps,
            batch: 2,
            lr: 4e-4,
            seed: 1,
            checkpoint_every: 50,
            trajectory: TrajectoryFormulation::Single,
            modes: 1,
            settings: Default::default(),
            network: Default::default(),
            keep_empty_frames: true,
            mirror_share: 0.5,
            world_size: 1,
            init: None,
        };
        let pb = bar(steps as u64, v.name);
        let model = liranet_tools::train::run::train(&recipe, &dir, &mut |s, _| pb.set_position(s as u64), &mut |m| pb.set_message(m.to_string())).unwrap_or_else(|e| fail(e));
        pb.finish_and_clear();
        let frames = protocol::collect(&v.config, &model, &seeds, seconds, &mut |_| {}).unwrap_or_else(|e| fail(e));
        let r = protocol::report(v.name, &v.config, &frames);
        println!("| {} | {:.3} | {:.3} | {:.2} | {:.2} | {steps} |", v.name, r.ap[0], r.ap[1], r.recall_points[1].all.fde, r.recall_points[1].moving.fde);
    }
}
