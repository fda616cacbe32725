//! `liranet eval`: the paper's evaluation protocol on held-out seeds, as a markdown report.

use std::path::PathBuf;

use liranet::Config;
use liranet_tools::sim::scene::{Scene, SceneConfig};

use super::{bar, fail, parse_seeds};

// The flags of the subcommand; its help text is the doc comment of `Cmd::Eval` in main.rs.
#[derive(clap::Args)]
pub struct Args {
    /// Weights files, `PATH` or `PATH=LABEL`, repeated; each runs with the config it was
    /// trained for. Labels `ARM@SEED` (e.g. `radar@s1`, `radar@s2`) group training seeds
    /// into arms (per-seed figures, mean and spread, paired comparison of arm means). The
    /// first radar and the first no-radar arm are compared.
    #[arg(long = "model", required = true)]
    models: Vec<String>,
    /// Held-out scene seeds: "A..B" or "a,b,c" (disjoint from the training seeds).
    #[arg(long, default_value = "5000..5010")]
    seeds: String,
    /// Seconds per scene.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Folder for the breakdown PNGs (needs a radar and a no-radar model).
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Also write the markdown report to this file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Add the diagnostics section: oracle CV/CA ceiling, heading flips, ground-truth vs
    /// detected ROIs, recall moving/static, the radar model with radar zeroed, and the
    /// motion-evidence probes with the empty-road false positives.
    #[arg(long)]
    diagnostics: bool,
    /// Withhold the map from every model (no map raster is set: each run reports NO_MAP and
    /// the map channels are zero), as a car without an HD map runs. The diagnostics' probe
    /// scenes keep their own map / no-map variants.
    #[arg(long, conflicts_with = "nuscenes")]
    no_map: bool,
    /// Evaluate on the keyframes (2 Hz, after the history warm-up) of a nuScenes-format dataset
    /// (this dataroot) instead of simulated held-out seeds; --seeds and --seconds are then not
    /// used.
    #[arg(long)]
    nuscenes: Option<PathBuf>,
    /// The other nuScenes options.
    #[command(flatten)]
    ns: super::NuscenesOptions,
    /// A flight recording as the data source: refused with an explanation, since a recording
    /// holds what the car pushed but no ground truth to score against (`liranet replay` re-runs
    /// it, `liranet render --recording` draws it).
    #[arg(long, conflicts_with = "nuscenes")]
    recording: Option<PathBuf>,
    /// Score the network's forecasts as it gives them, without the decode stage's late radar
    /// fusion (a weights file's `radar_acceleration_share`, set by `liranet calibrate
    /// --radar-acceleration`): what the network alone reads of radar.
    #[arg(long)]
    network_only: bool,
}

pub fn run(args: Args) {
    let Args { models, seeds, seconds, plots, out, diagnostics, no_map, nuscenes, ns, recording, network_only } = args;
    if let Some(r) = recording {
        // Read it first, so that a file that is not a recording gets that message instead.
        let f = std::fs::File::open(&r).unwrap_or_else(|e| fail(format!("{}: {e}", r.display())));
        liranet::recording::Reader::new(std::io::BufReader::new(f)).unwrap_or_else(|e| fail(format!("{}: {e}", r.display())));
        fail(format!(
            "{}: a recording holds the sensor data and the results of a drive but no ground-truth labels, so there is nothing to evaluate it against; re-run it with `liranet replay --recording FILE`, draw it with `liranet render --recording FILE`, or evaluate on labelled data (--seeds or --nuscenes)",
            r.display()
        ));
    }
    let super::NuscenesOptions { version, split, skip_bad, radar_compensated, radar_devkit_filters } = ns;
    use liranet_tools::data::nuscenes::replay as nr;
    use liranet_tools::eval::{diagnostics as dg, plots as pl, protocol, tables};
    let source = nuscenes.map(|root| nr::Source { root, version, split, skip_bad, radar_compensated, radar_devkit_filters });
    let dataset = source.as_ref().map(|src| nr::open(src, &mut |w| eprintln!("{w}")).unwrap_or_else(|e| fail(e)));
    let seeds = if dataset.is_some() { Vec::new() } else { parse_seeds(&seeds).unwrap_or_else(|e| fail(e)) };
    // (path, label, arm): the arm is the label before '@' ("radar@s1" → "radar").
    let models: Vec<(PathBuf, String, String)> = models
        .iter()
        .map(|m| {
            let (p, l) = match m.split_once('=') {
                Some((p, l)) => (PathBuf::from(p), l.to_string()),
                None => (PathBuf::from(m), PathBuf::from(m).file_stem().and_then(|s| s.to_str()).unwrap_or("model").to_string()),
            };
            let arm = l.split_once('@').map(|(a, _)| a.to_string()).unwrap_or_else(|| l.clone());
            (p, l, arm)
        })
        .collect();
    let (cfgs, net_cfgs): (Vec<Config>, Vec<liranet::model::network::LiRaNetConfig>) = models.iter().map(|(p, _, _)| liranet::model::weights::read_configs(p).unwrap_or_else(|e| fail(e))).unzip();
    let zero_idx = if diagnostics { cfgs.iter().position(|c| c.radar.enabled) } else { None };
    let map = if no_map { protocol::MapInput::Withheld } else { protocol::MapInput::AsRecorded };
    let runs_per_seed = models.len() + zero_idx.is_some() as usize;
    let scene_count = dataset.as_ref().map(|d| d.streams.len()).unwrap_or(seeds.len());
    let pb = bar((runs_per_seed * scene_count) as u64, "evaluating");
    let mut frames: Vec<Vec<protocol::FrameRecord>> = vec![Vec::new(); models.len()];
    let mut zeroed: Vec<protocol::FrameRecord> = Vec::new();
    // A nuScenes-format dataset: each scene replayed by every model.
    if let (Some(src), Some(ds)) = (&source, &dataset) {
        let ro = src.replay_options();
        for (k, st) in &ds.streams {
            for (mi, (path, label, _)) in models.iter().enumerate() {
                pb.set_message(format!("{}: {label}", st.name));
                let opts = protocol::CollectOptions { radar: protocol::RadarInput::AsRecorded, gt_rois: diagnostics, map, network_only };
                frames[mi].extend(protocol::collect_nuscenes_scene(&cfgs[mi], path, &ds.db, st, &ro, opts, *k as u64).unwrap_or_else(|e| fail(e)));
                pb.inc(1);
            }
            if let Some(zi) = zero_idx {
                pb.set_message(format!("{}: {} (radar zeroed)", st.name, models[zi].1));
                let opts = protocol::CollectOptions { radar: protocol::RadarInput::Dropped, gt_rois: false, map, network_only };
                zeroed.extend(protocol::collect_nuscenes_scene(&cfgs[zi], &models[zi].0, &ds.db, st, &ro, opts, *k as u64).unwrap_or_else(|e| fail(e)));
                pb.inc(1);
            }
        }
    }
    // Each scene is simulated once and replayed by every model.
    for &seed in &seeds {
        pb.set_message(format!("simulating {seed}"));
        let scene = Scene::simulate(&SceneConfig::new(seed, seconds));
        for (mi, (path, label, _)) in models.iter().enumerate() {
            pb.set_message(format!("{seed}: {label}"));
            let opts = protocol::CollectOptions { radar: protocol::RadarInput::AsRecorded, gt_rois: diagnostics, map, network_only };
            frames[mi].extend(protocol::collect_scene(&cfgs[mi], path, &scene, opts).unwrap_or_else(|e| fail(e)));
            pb.inc(1);
        }
        if let Some(zi) = zero_idx {
            pb.set_message(format!("{seed}: {} (radar zeroed)", models[zi].1));
            let opts = protocol::CollectOptions { radar: protocol::RadarInput::Dropped, gt_rois: false, map, network_only };
            zeroed.extend(protocol::collect_scene(&cfgs[zi], &models[zi].0, &scene, opts).unwrap_or_else(|e| fail(e)));
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    let reports: Vec<protocol::ModelReport> = models.iter().enumerate().map(|(mi, (_, label, _))| protocol::report(label, &cfgs[mi], &frames[mi])).collect();
    let evaluated: Vec<tables::Evaluated> = reports.iter().zip(&frames).map(|(r, f)| (r, f.as_slice())).collect();
    // Arms in order of first appearance, each with its models.
    let mut arms: Vec<(String, Vec<usize>)> = Vec::new();
    for (mi, (_, _, arm)) in models.iter().enumerate() {
        match arms.iter_mut().find(|a| &a.0 == arm) {
            Some(a) => a.1.push(mi),
            None => arms.push((arm.clone(), vec![mi])),
        }
    }
    let radar_arm = arms.iter().find(|a| reports[a.1[0]].radar);
    let off_arm = arms.iter().find(|a| !reports[a.1[0]].radar);
    let radar = radar_arm.map(|a| evaluated[a.1[0]]);
    let off = off_arm.map(|a| evaluated[a.1[0]]);
    let evaluated_on = match (&source, &dataset) {
        (Some(src), Some(ds)) => format!(
            "nuScenes-format dataset {}: {} scene(s) ({}{}), keyframes (2 Hz) after the history warm-up{}",
            src.describe(),
            ds.streams.len(),
            ds.streams.iter().take(10).map(|(_, st)| st.name.as_str()).collect::<Vec<_>>().join(", "),
            if ds.streams.len() > 10 { ", …" } else { "" },
            if ds.skipped.is_empty() { String::new() } else { format!("; {} scene(s) skipped for bad files ({})", ds.skipped.len(), ds.skipped.iter().map(|s| s.0.as_str()).collect::<Vec<_>>().join(", ")) }
        ),
        _ => format!("Held-out seeds {:?}, {} s each, 10 Hz frames after the history warm-up{}", seeds, seconds, if no_map { ", **the map withheld** from every model (no map raster set: every run NO_MAP)" } else { "" }),
    };
    // Which models' forecasts went through the decode stage's late radar fusion, and with what
    // share (a report says so: the network's own radar fusion and the late step are told apart).
    let fusion: Vec<String> = models
        .iter()
        .zip(&net_cfgs)
        .filter_map(|((_, l, _), n)| {
            let share = n.radar_acceleration_share?;
            Some(format!("{l}: share {share:.3}{}", if network_only { ", **off** (`--network-only`)" } else { ", on" }))
        })
        .collect();
    let evaluated_on = if fusion.is_empty() { evaluated_on } else { format!("{evaluated_on}. Late radar fusion (the decode stage's radar acceleration, `radar_acceleration_share`): {}", fusion.join("; ")) };
    let mut md = format!(
        "{}. Intervals: 95 % percentile bootstrap over scenes ({} resamples, fixed seed).\n\n### Detection\n\n{}\n### Trajectories at fixed recall (most probable mode; ADE over t = 0, 1, 2, 3 s, FDE at 3 s, metres)\n\n{}\n{}",
        evaluated_on,
        liranet_tools::eval::stats::BOOTSTRAP_RESAMPLES,
        tables::detection_table(&reports),
        tables::trajectory_table(&reports),
        tables::comparisons(radar, off),
    );
    if let (Some(ra), Some(oa)) = (radar_arm, off_arm) {
        let a: Vec<tables::Evaluated> = ra.1.iter().map(|&i| evaluated[i]).collect();
        let b: Vec<tables::Evaluated> = oa.1.iter().map(|&i| evaluated[i]).collect();
        md.push_str(&format!(
            "\n### Paired: {} vs {} ({} / {} training seeds; the vehicles every model of both arms matched, each at its own threshold; arm value = mean over its seeds)\n\n{}",
            ra.0,
            oa.0,
            a.len(),
            b.len(),
            tables::paired_table(&ra.0, &a, &oa.0, &b)
        ));
    }
    if arms.iter().any(|a| a.1.len() > 1) {
        let groups: Vec<(String, Vec<&protocol::ModelReport>)> = arms.iter().map(|(n, v)| (n.clone(), v.iter().map(|&i| &reports[i]).collect())).collect();
        md.push_str(&format!("\n### Training seeds per arm\n\n{}", tables::seeds_table(&groups)));
    }
    md.push_str(&format!("\n### Multiple hypotheses (80 % recall)\n\n{}", tables::multi_table(&reports)));
    if let (Some(dir), Some(r), Some(o)) = (&plots, radar, off) {
        std::fs::create_dir_all(dir).unwrap_or_else(|e| fail(format!("{}: {e}", dir.display())));
        md.push_str(&format!(
            "\n### Breakdowns: FDE change with radar ({} vs {}, 80 % recall)\n\nUnpaired: each model over its own true positives; paired: the vehicles of the bin both models matched, with the 95 % interval over scenes (the plots' bars and error bars).\n\n| attribute | bin | FDE radar (n) | FDE no radar (n) | change | paired n | paired FDE radar / no radar | paired change [95 % CI] |\n|---|---|---|---|---|---|---|---|\n",
            r.0.label, o.0.label
        ));
        for a in &pl::ATTRIBUTES {
            let bins = pl::breakdown(a, (r.1, &r.0.recall_points[1]), (o.1, &o.0.recall_points[1]));
            let path = dir.join(format!("breakdown_{}.png", a.name));
            pl::draw(a, &bins, &path).unwrap_or_else(|e| fail(e));
            for b in &bins {
                md.push_str(&format!(
                    "| {} | {} | {} ({}) | {} ({}) | {} | {} | {} / {} | {} |\n",
                    a.name,
                    b.label,
                    tables::metres(b.radar.0),
                    b.radar.1,
                    tables::metres(b.no_radar.0),
                    b.no_radar.1,
                    tables::relative(b.radar.0, b.no_radar.0),
                    b.paired.2,
                    tables::metres(b.paired.0),
                    tables::metres(b.paired.1),
                    b.paired_change.percent()
                ));
            }
            eprintln!("wrote {}", path.display());
        }
    }
    if diagnostics {
        let zrep = zero_idx.map(|zi| protocol::report(&format!("{} (radar zeroed)", reports[zi].label), &cfgs[zi], &zeroed));
        let dmodels: Vec<dg::Model> = models.iter().enumerate().map(|(mi, (p, _, _))| (&cfgs[mi], p.as_path(), &reports[mi], frames[mi].as_slice())).collect();
        eprintln!("diagnostics: simulating the probe scenes");
        let probes = dg::probe_scenes();
        let z = zero_idx.zip(zrep.as_ref()).map(|(zi, r)| (zi, r, zeroed.as_slice()));
        md.push_str(&dg::section(&dmodels, z, &probes, network_only, &mut |m| eprintln!("diagnostics: {m}")).unwrap_or_else(|e| fail(e)));
    }
    println!("{md}");
    if let Some(o) = out {
        std::fs::write(&o, &md).unwrap_or_else(|e| fail(format!("{}: {e}", o.display())));
    }
}
