//! `liranet`: the project's command-line tool. The simulator, training, evaluation and rendering
//! arrive here (beside the runtime, which never imports this crate); for now it inspects configs.

use clap::{Parser, Subcommand};
use liranet::Config;

#[derive(Parser)]
#[command(name = "liranet", version, about = "LiRaNet tools: configs (simulate, train, eval and render to come)")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Print a preset's config JSON, or validate a config file and print its input tensor shapes.
    Config {
        /// Preset name (compact, nuscenes_paper).
        #[arg(long, default_value = "compact")]
        preset: String,
        /// A config JSON file to validate instead of a preset.
        #[arg(long)]
        file: Option<std::path::PathBuf>,
        /// Print the derived tensor shapes instead of the JSON.
        #[arg(long)]
        shapes: bool,
    },
}

fn main() {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Config { preset, file, shapes } => {
            let cfg = match file {
                Some(f) => std::fs::read_to_string(&f)
                    .map_err(|e| format!("{}: {e}", f.display()))
                    .and_then(|s| Config::from_json(&s).map_err(|e| e.to_string())),
                None => Config::preset(&preset).ok_or_else(|| format!("unknown preset {preset:?} (compact, nuscenes_paper)")),
            };
            let cfg = match cfg {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    std::process::exit(2);
                }
            };
            if shapes {
                let d = cfg.dims();
                let (l, m, k) = (cfg.lidar.sweeps, cfg.radar.sweeps, cfg.radar.neighbors);
                println!("{}:", cfg.name);
                println!("  lidar_occupancy [{}, {}, {}]  ({} sweeps × {} z bins)", l * d.z_bins, d.height, d.width, l, d.z_bins);
                println!("  radar_index     [{m}, {}, {}, {k}]  (radar cells {:.2} m)", d.radar_height, d.radar_width, cfg.radar_resolution_m());
                println!("  radar_features  [{m}, {}, {}, {k}, 7]", d.radar_height, d.radar_width);
                println!("  map             [{}, {}, {}]", cfg.map.channels, d.height, d.width);
            } else {
                println!("{}", cfg.to_json());
            }
        }
    }
}
