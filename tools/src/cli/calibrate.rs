//! `liranet calibrate`: fit the Laplace-scale calibration factors of a trained model on
//! calibration scenes (neither its training nor the evaluation seeds) and write a calibrated copy.

use std::path::PathBuf;

use liranet_tools::eval::calibration::{TARGET_SHARE, acceleration_share, factor, scale_ratios, within_share};
use liranet_tools::eval::metrics::threshold_for_recall;
use liranet_tools::eval::protocol::{CollectOptions, collect_with, match_all, multi_modal};
use liranet_tools::eval::records::{FrameRecord, TruePositive};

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
    /// First fit the decode stage's late radar fusion — the share of each detection's radar
    /// acceleration added to its forecast (`radar_acceleration_share`) — on the network's own
    /// forecasts, then the scale factors on the fused ones (two passes over the scenes).
    #[arg(long)]
    radar_acceleration: bool,
}

pub fn run(args: Args) {
    let Args { model, seeds, seconds, recall, out, radar_acceleration } = args;
    if !(recall > 0.0 && recall <= 1.0) {
        fail(format!("--recall must be in (0, 1], got {recall}"));
    }
    let seeds = parse_seeds(&seeds).unwrap_or_else(|e| fail(e));
    let (cfg, _) = liranet::model::weights::read_configs(&model).unwrap_or_else(|e| fail(e));
    let model = if radar_acceleration { fit_acceleration_share(&cfg, &model, &seeds, seconds, recall, &out) } else { model };
    let (frames, tps, threshold) = operating_point(&cfg, &model, &seeds, seconds, recall, CollectOptions::default(), "calibration scenes");
    let chosen = at_threshold(&tps, threshold);
    let (ru, rv) = scale_ratios(&frames, &chosen);
    // The same errors along the reference axes, as `liranet eval` reports them.
    let before = multi_modal(&frames, &cfg, &tps, threshold, &[1]);
    println!(
        "before: within one scale along reference x / y {:.1} % / {:.1} % ({} waypoints)",
        100.0 * before.calibration[0],
        100.0 * before.calibration[1],
        before.calibration_samples
    );
    let (Some(ku), Some(kv)) = (factor(&ru), factor(&rv)) else { fail(format!("too few true positives with futures to calibrate ({} waypoints)", ru.len())) };
    let k = [ku, kv];
    let (mut old, mut new) = ([1.0; 2], [1.0; 2]);
    rewrite(&cfg, &model, &out, &mut |net_cfg| {
        old = net_cfg.scale_calibration.unwrap_or([1.0, 1.0]);
        new = [old[0] * k[0], old[1] * k[1]];
        net_cfg.scale_calibration = Some(new);
    });
    println!(
        "{} true positives ({}), {} waypoints: within one scale along / across the heading {:.1} % / {:.1} % → factors {:.3} / {:.3} (target {:.1} %); scale_calibration {:?} → {:?}; wrote {}",
        chosen.len(),
        threshold.map_or("recall not reached: all".to_string(), |t| format!("score ≥ {t:.3}, recall {:.0} %", 100.0 * recall)),
        ru.len(),
        100.0 * within_share(&ru),
        100.0 * within_share(&rv),
        k[0],
        k[1],
        100.0 * TARGET_SHARE,
        old,
        new,
        out.display()
    );
}

/// Replays `model` over the scenes with `opts` and matches its detections: the frames, the true
/// positives and the score threshold of `recall` (`None` where it is not reached).
fn operating_point(cfg: &liranet::Config, model: &std::path::Path, seeds: &[u64], seconds: f64, recall: f64, opts: CollectOptions, what: &str) -> (Vec<FrameRecord>, Vec<TruePositive>, Option<f64>) {
    let pb = bar(seeds.len() as u64, what);
    let frames = collect_with(cfg, model, seeds, seconds, opts, &mut |k| pb.set_position(k as u64)).unwrap_or_else(|e| fail(e));
    pb.finish_and_clear();
    let (scored, tps, ngt) = match_all(&frames, 0.5);
    let threshold = threshold_for_recall(&scored, ngt, recall);
    (frames, tps, threshold)
}

/// The true positives at the operating point's threshold (all of them where it is not reached).
fn at_threshold(tps: &[TruePositive], threshold: Option<f64>) -> Vec<&TruePositive> {
    tps.iter().filter(|t| threshold.is_none_or(|th| t.score >= th)).collect()
}

/// Writes `model`'s tensors to `out` with its network config changed by `edit`.
fn rewrite(cfg: &liranet::Config, model: &std::path::Path, out: &std::path::Path, edit: &mut dyn FnMut(&mut liranet::model::network::LiRaNetConfig)) {
    let device = liranet::model::device::device_for(cfg.device).unwrap_or_else(|e| fail(e));
    let (net, mut net_cfg) = liranet::model::weights::load(model, cfg, &device).unwrap_or_else(|e| fail(e));
    edit(&mut net_cfg);
    liranet::model::weights::save(&net, &net_cfg, cfg, out).unwrap_or_else(|e| fail(e));
}

/// The first pass of `--radar-acceleration`: the network's own forecasts on the scenes (no late
/// fusion), the share fitted on the true positives at the operating point
/// ([`acceleration_share`]), written with the file's other settings to `out`; returns `out`
/// (the model the scale factors are then fitted for).
fn fit_acceleration_share(cfg: &liranet::Config, model: &std::path::Path, seeds: &[u64], seconds: f64, recall: f64, out: &std::path::Path) -> PathBuf {
    if !cfg.radar.enabled {
        fail(format!("{}: --radar-acceleration needs a model with radar (this one was trained with radar off)", model.display()));
    }
    let opts = CollectOptions { network_only: true, ..CollectOptions::default() };
    let (frames, tps, threshold) = operating_point(cfg, model, seeds, seconds, recall, opts, "calibration scenes (network only)");
    let chosen = at_threshold(&tps, threshold);
    let Some((n, share)) = acceleration_share(&frames, &chosen, cfg.prediction.step_s) else {
        fail(format!("too few moving true positives with a radar acceleration to fit the share ({} true positives)", chosen.len()))
    };
    let mut old = None;
    rewrite(cfg, model, out, &mut |net_cfg| old = net_cfg.radar_acceleration_share.replace(share));
    println!("radar acceleration: {n} moving true positives with one → share {share:.3} (was {old:?}); wrote {}", out.display());
    out.to_path_buf()
}
