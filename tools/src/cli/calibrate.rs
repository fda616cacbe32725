//! `liranet calibrate`: fit the Laplace-scale calibration factors of a trained model on
//! calibration scenes (neither its training nor the evaluation seeds) and write a calibrated copy.

use std::path::PathBuf;

use liranet_tools::eval::calibration::{TARGET_SHARE, fit, scale_ratios};
use liranet_tools::eval::metrics::threshold_for_recall;
use liranet_tools::eval::protocol::{collect, match_all};

use super::{bar, fail, parse_seeds};

// The flags of the subcommand; its help text is the doc comment of `Cmd::Calibrate` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// Weights file to calibrate.
    #[arg(long)]
    model: PathBuf,
    /// Calibration scene seeds: "A..B" or "a,b,c" — disjoint from the training seeds
    /// (1000–1099 by convention) and from the evaluation seeds (5000–5099).
    #[arg(long, default_value = "3000..3006")]
    seeds: String,
    /// Seconds per scene.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Operating point: the true positives at the score threshold of this recall (all true
    /// positives where it is not reached), as `liranet eval`'s calibration column.
    #[arg(long, default_value_t = 0.8)]
    recall: f64,
    /// Output weights file (the same tensors; the factors in its network config).
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) {
    let Args { model, seeds, seconds, recall, out } = args;
    if !(recall > 0.0 && recall <= 1.0) {
        fail(format!("--recall must be in (0, 1], got {recall}"));
    }
    let seeds = parse_seeds(&seeds).unwrap_or_else(|e| fail(e));
    let (cfg, _) = liranet::model::weights::read_configs(&model).unwrap_or_else(|e| fail(e));
    let pb = bar(seeds.len() as u64, "calibration scenes");
    let frames = collect(&cfg, &model, &seeds, seconds, &mut |k| pb.set_position(k as u64)).unwrap_or_else(|e| fail(e));
    pb.finish_and_clear();
    let (scored, tps, ngt) = match_all(&frames, 0.5);
    let threshold = threshold_for_recall(&scored, ngt, recall);
    let chosen: Vec<_> = tps.iter().filter(|t| threshold.is_none_or(|th| t.score >= th)).collect();
    let (ru, rv) = scale_ratios(&frames, &chosen);
    let share = |r: &[f64]| if r.is_empty() { f64::NAN } else { r.iter().filter(|&&v| v <= 1.0).count() as f64 / r.len() as f64 };
    // The same errors along the reference axes, as `liranet eval` reports them.
    let (mut inx, mut iny, mut nxy) = (0usize, 0usize, 0usize);
    for tp in &chosen {
        let (d, gt) = (&frames[tp.frame].dets[tp.det], &frames[tp.frame].gts[tp.gt]);
        let Some((_, wp)) = d.modes.first() else { continue };
        for (w, t) in wp.iter().zip(&gt.future) {
            if let Some(t) = t {
                nxy += 1;
                inx += usize::from((w[0] - t[0]).abs() <= w[2]);
                iny += usize::from((w[1] - t[1]).abs() <= w[3]);
            }
        }
    }
    println!("before: within one scale along reference x / y {:.1} % / {:.1} % ({nxy} waypoints)", 100.0 * inx as f64 / nxy.max(1) as f64, 100.0 * iny as f64 / nxy.max(1) as f64);
    let Some(k) = fit(&frames, &chosen) else { fail(format!("too few true positives with futures to calibrate ({} waypoints)", ru.len())) };
    let device = liranet::model::device::device_for(cfg.device).unwrap_or_else(|e| fail(e));
    let (net, mut net_cfg) = liranet::model::weights::load(&model, &cfg, &device).unwrap_or_else(|e| fail(e));
    let old = net_cfg.scale_calibration.unwrap_or([1.0, 1.0]);
    net_cfg.scale_calibration = Some([old[0] * k[0], old[1] * k[1]]);
    liranet::model::weights::save(&net, &net_cfg, &cfg, &out).unwrap_or_else(|e| fail(e));
    println!(
        "{} true positives ({}), {} waypoints: within one scale along / across the heading {:.1} % / {:.1} % → factors {:.3} / {:.3} (target {:.1} %); scale_calibration {:?} → {:?}; wrote {}",
        chosen.len(),
        threshold.map_or("recall not reached: all".to_string(), |t| format!("score ≥ {t:.3}, recall {:.0} %", 100.0 * recall)),
        ru.len(),
        100.0 * share(&ru),
        100.0 * share(&rv),
        k[0],
        k[1],
        100.0 * TARGET_SHARE,
        old,
        net_cfg.scale_calibration.unwrap_or([1.0, 1.0]),
        out.display()
    );
}
