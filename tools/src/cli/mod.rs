//! The subcommands' handlers, one module each, and the helpers they share. Each module holds its
//! command's flags (`Args`, whose help text is the doc comment of its `Cmd` variant in main.rs) and
//! its `run`.

use indicatif::{ProgressBar, ProgressStyle};

use liranet::Config;

pub mod ablate;
pub mod calibrate;
pub mod config;
pub mod dataset;
pub mod eval;
pub mod info;
pub mod render;
pub mod replay;
pub mod sanity;
pub mod simulate;
pub mod train;

/// The nuScenes options `train` and `eval` share (each has its own `--nuscenes DIR`).
#[derive(clap::Args)]
pub struct NuscenesOptions {
    /// With --nuscenes: the version folder.
    #[arg(long, default_value = "v1.0-mini", requires = "nuscenes")]
    pub version: String,
    /// With --nuscenes: an official split (train, val, test, mini_train, mini_val, train_detect,
    /// train_track); the scenes of the version named in it.
    #[arg(long, requires = "nuscenes")]
    pub split: Option<String>,
    /// With --nuscenes: skip a scene with a bad table entry or file (with a warning) instead of
    /// failing.
    #[arg(long, requires = "nuscenes")]
    pub skip_bad: bool,
    /// With --nuscenes: radial velocity from the radar's (vx_comp, vy_comp), pushed as already
    /// compensated (LIRANET_RADAR_COMPENSATED), instead of the raw (vx, vy).
    #[arg(long, requires = "nuscenes")]
    pub radar_compensated: bool,
    /// With --nuscenes: keep only the radar points the devkit's default filters keep
    /// (invalid_state 0, dyn_prop 0–6, ambig_state 3); default: every point.
    #[arg(long, requires = "nuscenes")]
    pub radar_devkit_filters: bool,
}

pub fn fail(msg: impl std::fmt::Display) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(2);
}

pub fn bar(total: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(total);
    pb.set_style(ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} {elapsed_precise}").unwrap().progress_chars("=> "));
    pb.set_message(what.to_string());
    pb
}

/// A preset name, or a JSON config file.
pub fn load_config(name_or_path: &str) -> Config {
    Config::preset(name_or_path)
        .map(Ok)
        .unwrap_or_else(|| {
            std::fs::read_to_string(name_or_path).map_err(|e| format!("{name_or_path}: {e}")).and_then(|s| Config::from_json(&s).map_err(|e| e.to_string()))
        })
        .unwrap_or_else(|e| fail(e))
}

pub fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    if let Some((a, b)) = s.split_once("..") {
        let (a, b): (u64, u64) = (a.trim().parse().map_err(|e| format!("--seeds {s:?}: {e}"))?, b.trim().parse().map_err(|e| format!("--seeds {s:?}: {e}"))?);
        if b <= a {
            return Err(format!("--seeds {s:?}: empty range"));
        }
        return Ok((a..b).collect());
    }
    s.split(',').map(|x| x.trim().parse::<u64>().map_err(|e| format!("--seeds {s:?}: {e}"))).collect()
}
