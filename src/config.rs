//! Configuration: grid geometry, sensor history, association, map and prediction settings.
//!
//! Serialised as JSON (serde). Every field is documented here and in `docs/CONFIG.md`; `validate`
//! names the offending field in its message. Two presets: [`Config::nuscenes_paper`] (the paper's
//! appendix) and [`Config::compact`] (the shipped default, sized for ≤ 50 ms a run on 2 CPU cores).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The format version written into serialised configs and weights metadata.
pub const CONFIG_VERSION: u32 = 1;

/// Which compute device runs the network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum DeviceKind {
    /// burn's `flex` CPU backend.
    #[default]
    Cpu,
    /// burn's `wgpu` backend on wgpu's default adapter (hardware first, else a software one such
    /// as lavapipe); loading weights fails with `DeviceUnavailable` when there is no adapter.
    Gpu,
    /// `wgpu` on a discrete or integrated GPU when one exists, else `flex` (software adapters
    /// are skipped).
    Auto,
}

/// Which engine runs the dense network when it runs on the CPU (`device` `cpu`, or `auto`
/// without a GPU).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum CpuEngine {
    /// The native channels-last path (`model::native`): the dense layers and the trajectory
    /// header on the same weights, equal to burn's within 1e-5, faster on the CPU (BENCHMARKS.md).
    #[default]
    Native,
    /// burn's `flex` backend for every layer (the reference).
    Burn,
}

/// The lidar BEV grid. Cell `(row, col)` covers
/// `x ∈ [x_min + col·res, x_min + (col+1)·res)`, `y ∈ [y_min + row·res, y_min + (row+1)·res)`
/// in the reference vehicle frame (x forward, y left, z up, metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LidarConfig {
    /// Grid extent along x (forward), metres: `[x_min, x_max)`.
    pub x_min: f64,
    /// See `x_min`.
    pub x_max: f64,
    /// Grid extent along y (left), metres: `[y_min, y_max)`.
    pub y_min: f64,
    /// See `y_min`.
    pub y_max: f64,
    /// BEV cell size in metres (the paper's 10 cells/m is 0.1).
    pub resolution_m: f64,
    /// Height range in metres, `[z_min, z_max)`; points outside are dropped.
    pub z_min: f64,
    /// See `z_min`.
    pub z_max: f64,
    /// Height bin size in metres (the paper's 5 cells/m is 0.2).
    pub z_resolution_m: f64,
    /// Number of lidar sweeps L stacked into the input (slot 0 = the reference sweep).
    pub sweeps: usize,
    /// Spacing between the target times of consecutive sweep slots, seconds. Slot `l` takes the
    /// sweep nearest `t_ref − l·sweep_interval_s`, within half an interval.
    pub sweep_interval_s: f64,
    /// Most points accepted in one sweep; more is refused with `TOO_MANY_POINTS`.
    pub max_points_per_sweep: usize,
    /// When true, points with a NaN or infinite field (x, y, z or intensity) are skipped instead
    /// of refusing the whole sweep with `NON_FINITE` (non-dense or organised clouds); how many
    /// were skipped is reported per slot in the inputs info. Default false.
    #[serde(default)]
    pub skip_non_finite: bool,
}

/// The radar feature grid and the graph that associates radar points to its cells (paper §3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadarConfig {
    /// Set false to drop radar entirely (the paper's lidar + map MultiXNet* baseline).
    pub enabled: bool,
    /// Radar grid resolution as a ratio of the lidar resolution (paper: 0.25, i.e. cells 4× larger).
    pub grid_ratio: f64,
    /// Number of radar sweeps M.
    pub sweeps: usize,
    /// Radar history in seconds: sweep `m` holds the detections of all radars with timestamps in
    /// `(t_ref − (m+1)·h/M, t_ref − m·h/M]`.
    pub history_s: f64,
    /// K: number of nearest radar points associated with each cell (paper final: 1).
    pub neighbors: usize,
    /// d: association distance threshold in radar cells, from the cell centre (paper final: 10);
    /// `null` means unbounded.
    pub max_distance_cells: Option<f64>,
    /// Most detections accepted in one radar frame.
    pub max_points_per_frame: usize,
    /// Most detections held per radar sweep at inference; the newest are kept.
    pub max_points_per_sweep: usize,
    /// A radar is *stale* at a reference time when its newest frame at or before that time
    /// (frames with zero detections count: they say "alive, nothing seen") is older than this,
    /// seconds. Reported in the inputs info and as `LIRANET_DEGRADED_RADAR_STALE`. Default 0.3 s
    /// (about four cycles of a 13 Hz radar).
    #[serde(default = "default_stale_after_s")]
    pub stale_after_s: f64,
}

fn default_stale_after_s() -> f64 {
    0.3
}

fn default_score_threshold() -> f64 {
    0.1
}

/// Detection decoding settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Objects scoring below this (sigmoid of the detection logit, in [0, 1)) are not returned.
    /// Default 0.1.
    #[serde(default = "default_score_threshold")]
    pub score_threshold: f64,
}

impl Default for DetectionConfig {
    fn default() -> Self {
        DetectionConfig { score_threshold: default_score_threshold() }
    }
}

fn default_queue_mib() -> usize {
    32
}

/// Flight-recorder settings (`liranet_context_start_recording`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingConfig {
    /// Size of the ring of encoded records between the pushing threads and the recorder's writer
    /// thread, MiB, allocated and touched when a recording starts (so a recording's memory does
    /// not grow however far the disk falls behind). When it is full, records are dropped and a gap
    /// record counts them. In [2, 4096]; default 32 (3.5 s of the compact preset's streams at
    /// 9 MB/s).
    #[serde(default = "default_queue_mib")]
    pub queue_mib: usize,
}

impl Default for RecordingConfig {
    fn default() -> Self {
        RecordingConfig { queue_mib: default_queue_mib() }
    }
}

/// The HD-map raster input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapConfig {
    /// Number of raster channels the model takes; a map with another count is refused.
    pub channels: usize,
    /// Most pixels (width × height) accepted in one raster.
    pub max_pixels: usize,
}

/// Trajectory prediction horizon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionConfig {
    /// Horizon in seconds (paper: 3).
    pub horizon_s: f64,
    /// Waypoint spacing in seconds.
    pub step_s: f64,
}

/// Buffering and pose-coverage settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BufferConfig {
    /// A sensor frame newer than the latest pose by at most this much is accepted and its pose
    /// extrapolated at constant velocity (and re-interpolated once later poses arrive), seconds.
    pub max_pose_extrapolation_s: f64,
    /// Most poses held; with the time window this bounds memory whatever the pose rate.
    pub max_poses: usize,
    /// Half-width of the window over which ego velocity is differentiated from poses, seconds.
    pub velocity_window_s: f64,
    /// How long the pose history keeps poses, seconds before the newest pose (a sensor frame or
    /// reference time older than that is answered `POSE_NOT_COVERED`). `null` (the default): the
    /// minimum the features need, [`Config::min_pose_history_s`] (1.6 s on both presets); a
    /// number must be at least that and at most 3600. `max_poses` bounds the count as well.
    #[serde(default)]
    pub pose_history_s: Option<f64>,
}

/// The whole configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Format version; must equal [`CONFIG_VERSION`].
    pub version: u32,
    /// Human-readable preset name (free text).
    pub name: String,
    /// Lidar grid and history.
    pub lidar: LidarConfig,
    /// Radar grid, history and association.
    pub radar: RadarConfig,
    /// Map raster.
    pub map: MapConfig,
    /// Prediction horizon.
    pub prediction: PredictionConfig,
    /// Buffering.
    pub buffer: BufferConfig,
    /// Compute device for the network.
    pub device: DeviceKind,
    /// The dense network's engine on the CPU (optional; default `native`).
    #[serde(default)]
    pub cpu_engine: CpuEngine,
    /// Detection decoding (score threshold).
    #[serde(default)]
    pub detection: DetectionConfig,
    /// Flight recorder.
    #[serde(default)]
    pub recording: RecordingConfig,
}

/// Derived grid sizes (cells, bins, tensor shapes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridDims {
    /// Lidar grid rows (along y).
    pub height: usize,
    /// Lidar grid columns (along x).
    pub width: usize,
    /// Height bins.
    pub z_bins: usize,
    /// Radar grid rows.
    pub radar_height: usize,
    /// Radar grid columns.
    pub radar_width: usize,
}

impl Default for Config {
    fn default() -> Self {
        Self::compact()
    }
}

fn count(extent: f64, res: f64) -> usize {
    // Extents are chosen as whole multiples of the resolution; round away float noise.
    (extent / res - 1e-6).ceil().max(0.0) as usize
}

impl Config {
    /// The paper's nuScenes setting (appendix): 100 m square centred on the ego, 10 cells/m in x
    /// and y, 5 cells/m in z, 0.5 s of lidar and radar history, radar grid 0.25× with K = 1,
    /// d = 10 cells, 3 s horizon. Heavy: 1000 × 1000 cells.
    pub fn nuscenes_paper() -> Self {
        Config {
            version: CONFIG_VERSION,
            name: "nuscenes_paper".into(),
            lidar: LidarConfig {
                x_min: -50.0,
                x_max: 50.0,
                y_min: -50.0,
                y_max: 50.0,
                resolution_m: 0.1,
                z_min: -1.0,
                z_max: 4.0,
                z_resolution_m: 0.2,
                sweeps: 5,
                sweep_interval_s: 0.1,
                max_points_per_sweep: 400_000,
                skip_non_finite: false,
            },
            radar: RadarConfig {
                enabled: true,
                grid_ratio: 0.25,
                sweeps: 5,
                history_s: 0.5,
                neighbors: 1,
                max_distance_cells: Some(10.0),
                max_points_per_frame: 4096,
                max_points_per_sweep: 8192,
                stale_after_s: default_stale_after_s(),
            },
            map: MapConfig { channels: 3, max_pixels: 64 << 20 },
            prediction: PredictionConfig { horizon_s: 3.0, step_s: 0.5 },
            buffer: BufferConfig { max_pose_extrapolation_s: 0.05, max_poses: 4096, velocity_window_s: 0.05, pose_history_s: None },
            device: DeviceKind::Cpu,
            detection: DetectionConfig::default(),
            recording: RecordingConfig::default(),
            cpu_engine: CpuEngine::default(),
        }
    }

    /// The shipped default: 80 m square centred on the ego at 0.4 m cells (200 × 200), 1 m height
    /// bins over [−1.7, 4.3) m, 5 lidar sweeps 0.1 s apart; radar grid 0.25× (the paper's final
    /// model: 1.6 m cells, 50 × 50), 5 radar sweeps over 0.5 s, K = 1, d = 2.5 cells (4 m: the
    /// paper's reach in metres). Models trained before 2026-12-24 carry 0.5× (0.8 m, d = 5).
    ///
    /// FLOP budget (2 cores, flex measured at ~36 GFLOP/s): network ≤ 1.4 GFLOP (≈ 40 ms),
    /// features ≤ 3 ms (voxelisation 1.2 M input cells, radar graph over 2.5 k cells × 5 sweeps),
    /// decode ≤ 5 ms: ≤ 50 ms a run.
    pub fn compact() -> Self {
        Config {
            version: CONFIG_VERSION,
            name: "compact".into(),
            lidar: LidarConfig {
                x_min: -40.0,
                x_max: 40.0,
                y_min: -40.0,
                y_max: 40.0,
                resolution_m: 0.4,
                // Bin edges at −0.7, 0.3, 1.3, 2.3, 3.3 m: the ground (z ≈ 0 in the vehicle
                // frame) has a bin to itself, and vehicle bodies (0.3–2 m) fill the two above it
                // (edges at whole metres split the ground's returns between two bins that every
                // road cell lights). Models trained before this carry z ∈ [−2, 4) in their files.
                z_min: -1.7,
                z_max: 4.3,
                z_resolution_m: 1.0,
                sweeps: 5,
                sweep_interval_s: 0.1,
                max_points_per_sweep: 400_000,
                skip_non_finite: false,
            },
            radar: RadarConfig {
                enabled: true,
                grid_ratio: 0.25,
                sweeps: 5,
                history_s: 0.5,
                neighbors: 1,
                max_distance_cells: Some(2.5),
                max_points_per_frame: 4096,
                max_points_per_sweep: 8192,
                stale_after_s: default_stale_after_s(),
            },
            map: MapConfig { channels: 3, max_pixels: 64 << 20 },
            prediction: PredictionConfig { horizon_s: 3.0, step_s: 0.5 },
            buffer: BufferConfig { max_pose_extrapolation_s: 0.05, max_poses: 4096, velocity_window_s: 0.05, pose_history_s: None },
            device: DeviceKind::Cpu,
            detection: DetectionConfig::default(),
            recording: RecordingConfig::default(),
            cpu_engine: CpuEngine::default(),
        }
    }

    /// A preset by name (`compact`, `nuscenes_paper`).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "compact" => Some(Self::compact()),
            "nuscenes_paper" => Some(Self::nuscenes_paper()),
            _ => None,
        }
    }

    /// Parses and validates a JSON config: a full config object, `{"preset": "<name>"}` for a
    /// preset, or an empty string / `null` for the compact preset.
    pub fn from_json(json: &str) -> Result<Self> {
        let trimmed = json.trim();
        if trimmed.is_empty() || trimmed == "null" {
            return Ok(Self::compact());
        }
        let value: serde_json::Value =
            serde_json::from_str(trimmed).map_err(|e| Error::ConfigParse(format!("{e}")))?;
        // A bare preset name: {"preset": "nuscenes_paper"}.
        if let Some(obj) = value.as_object() {
            if obj.len() == 1 {
                if let Some(p) = obj.get("preset") {
                    let name = p
                        .as_str()
                        .ok_or_else(|| Error::ConfigInvalid("preset: must be a string".into()))?;
                    return Self::preset(name).ok_or_else(|| {
                        Error::ConfigInvalid(format!(
                            "preset: unknown preset {name:?} (known: compact, nuscenes_paper)"
                        ))
                    });
                }
            }
        }
        let cfg: Config = serde_json::from_value(value).map_err(|e| Error::ConfigParse(format!("{e}")))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The config as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("config serialises")
    }

    /// Checks every field; the message names the first bad one.
    pub fn validate(&self) -> Result<()> {
        fn bad(field: &str, why: String) -> Error {
            Error::ConfigInvalid(format!("{field}: {why}"))
        }
        fn pos(field: &str, v: f64) -> Result<()> {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, format!("must be a finite number > 0, got {v}")));
            }
            Ok(())
        }
        fn fin(field: &str, v: f64) -> Result<()> {
            if !v.is_finite() {
                return Err(bad(field, format!("must be finite, got {v}")));
            }
            Ok(())
        }
        if self.version != CONFIG_VERSION {
            return Err(bad("version", format!("must be {CONFIG_VERSION}, got {}", self.version)));
        }
        let l = &self.lidar;
        for (f, v) in [("lidar.x_min", l.x_min), ("lidar.x_max", l.x_max), ("lidar.y_min", l.y_min), ("lidar.y_max", l.y_max), ("lidar.z_min", l.z_min), ("lidar.z_max", l.z_max)] {
            fin(f, v)?;
        }
        pos("lidar.resolution_m", l.resolution_m)?;
        pos("lidar.z_resolution_m", l.z_resolution_m)?;
        pos("lidar.sweep_interval_s", l.sweep_interval_s)?;
        if l.x_max <= l.x_min {
            return Err(bad("lidar.x_max", format!("must exceed lidar.x_min ({} ≤ {})", l.x_max, l.x_min)));
        }
        if l.y_max <= l.y_min {
            return Err(bad("lidar.y_max", format!("must exceed lidar.y_min ({} ≤ {})", l.y_max, l.y_min)));
        }
        if l.z_max <= l.z_min {
            return Err(bad("lidar.z_max", format!("must exceed lidar.z_min ({} ≤ {})", l.z_max, l.z_min)));
        }
        if !(1..=32).contains(&l.sweeps) {
            return Err(bad("lidar.sweeps", format!("must be in 1..=32, got {}", l.sweeps)));
        }
        if l.max_points_per_sweep == 0 || l.max_points_per_sweep > 10_000_000 {
            return Err(bad("lidar.max_points_per_sweep", format!("must be in 1..=10000000, got {}", l.max_points_per_sweep)));
        }
        let w = count(l.x_max - l.x_min, l.resolution_m);
        let h = count(l.y_max - l.y_min, l.resolution_m);
        let z = count(l.z_max - l.z_min, l.z_resolution_m);
        // Checked: an extent of 2^32 cells each way would wrap `w * h` to 0 (found by the
        // `config` fuzz target).
        if w.checked_mul(h).is_none_or(|cells| cells > 16_000_000) {
            return Err(bad("lidar.resolution_m", format!("grid of {h}×{w} cells exceeds 16 M cells")));
        }
        if z > 256 {
            return Err(bad("lidar.z_resolution_m", format!("{z} height bins exceeds 256")));
        }
        if (w * h * z * l.sweeps) as u64 > 1_500_000_000 {
            return Err(bad("lidar.sweeps", format!("occupancy volume {}×{z}×{h}×{w} exceeds 1.5 G cells", l.sweeps)));
        }
        let r = &self.radar;
        if !(r.grid_ratio.is_finite() && r.grid_ratio > 0.0 && r.grid_ratio <= 1.0) {
            return Err(bad("radar.grid_ratio", format!("must be in (0, 1], got {}", r.grid_ratio)));
        }
        if !(1..=32).contains(&r.sweeps) {
            return Err(bad("radar.sweeps", format!("must be in 1..=32, got {}", r.sweeps)));
        }
        pos("radar.history_s", r.history_s)?;
        if r.history_s > 10.0 {
            return Err(bad("radar.history_s", format!("must be ≤ 10 s, got {}", r.history_s)));
        }
        if !(1..=16).contains(&r.neighbors) {
            return Err(bad("radar.neighbors", format!("must be in 1..=16, got {}", r.neighbors)));
        }
        if let Some(d) = r.max_distance_cells {
            pos("radar.max_distance_cells", d)?;
        }
        if r.max_points_per_frame == 0 || r.max_points_per_frame > 1_000_000 {
            return Err(bad("radar.max_points_per_frame", format!("must be in 1..=1000000, got {}", r.max_points_per_frame)));
        }
        if r.max_points_per_sweep == 0 || r.max_points_per_sweep > 1_000_000 {
            return Err(bad("radar.max_points_per_sweep", format!("must be in 1..=1000000, got {}", r.max_points_per_sweep)));
        }
        if self.map.channels == 0 || self.map.channels > 64 {
            return Err(bad("map.channels", format!("must be in 1..=64, got {}", self.map.channels)));
        }
        if self.map.max_pixels == 0 || self.map.max_pixels > (1usize << 30) {
            return Err(bad("map.max_pixels", format!("must be in 1..=2^30, got {}", self.map.max_pixels)));
        }
        pos("prediction.horizon_s", self.prediction.horizon_s)?;
        pos("prediction.step_s", self.prediction.step_s)?;
        if self.prediction.step_s > self.prediction.horizon_s {
            return Err(bad("prediction.step_s", format!("must not exceed prediction.horizon_s ({} > {})", self.prediction.step_s, self.prediction.horizon_s)));
        }
        let steps = self.prediction.horizon_s / self.prediction.step_s;
        if (steps - steps.round()).abs() > 1e-6 || steps.round() > 100.0 {
            return Err(bad("prediction.step_s", format!("horizon / step must be a whole number ≤ 100, got {steps}")));
        }
        let b = &self.buffer;
        if !(b.max_pose_extrapolation_s.is_finite() && (0.0..=1.0).contains(&b.max_pose_extrapolation_s)) {
            return Err(bad("buffer.max_pose_extrapolation_s", format!("must be in [0, 1] s, got {}", b.max_pose_extrapolation_s)));
        }
        if !(2..=1_000_000).contains(&b.max_poses) {
            return Err(bad("buffer.max_poses", format!("must be in 2..=1000000, got {}", b.max_poses)));
        }
        pos("buffer.velocity_window_s", b.velocity_window_s)?;
        if let Some(h) = b.pose_history_s {
            let min = self.min_pose_history_s();
            if !(h.is_finite() && h >= min && h <= 3600.0) {
                return Err(bad("buffer.pose_history_s", format!("must be null or in [{min}, 3600] s (the features need {min} s), got {h}")));
            }
        }
        if !(r.stale_after_s.is_finite() && r.stale_after_s > 0.0 && r.stale_after_s <= 60.0) {
            return Err(bad("radar.stale_after_s", format!("must be in (0, 60] s, got {}", r.stale_after_s)));
        }
        let st = self.detection.score_threshold;
        if !(st.is_finite() && (0.0..1.0).contains(&st)) {
            return Err(bad("detection.score_threshold", format!("must be in [0, 1), got {st}")));
        }
        let q = self.recording.queue_mib;
        if !(2..=4096).contains(&q) {
            return Err(bad("recording.queue_mib", format!("must be in 2..=4096 MiB, got {q}")));
        }
        Ok(())
    }

    /// Derived grid sizes.
    pub fn dims(&self) -> GridDims {
        let l = &self.lidar;
        let rres = self.radar_resolution_m();
        GridDims {
            width: count(l.x_max - l.x_min, l.resolution_m),
            height: count(l.y_max - l.y_min, l.resolution_m),
            z_bins: count(l.z_max - l.z_min, l.z_resolution_m),
            radar_width: count(l.x_max - l.x_min, rres),
            radar_height: count(l.y_max - l.y_min, rres),
        }
    }

    /// Radar cell size in metres (`lidar.resolution_m / radar.grid_ratio`).
    pub fn radar_resolution_m(&self) -> f64 {
        self.lidar.resolution_m / self.radar.grid_ratio
    }

    /// Number of future waypoints.
    pub fn waypoints(&self) -> usize {
        (self.prediction.horizon_s / self.prediction.step_s).round() as usize
    }

    /// How far back any stage looks, seconds: buffers keep this much (plus a margin).
    pub fn history_window_s(&self) -> f64 {
        let lidar = self.lidar.sweep_interval_s * (self.lidar.sweeps as f64 - 0.5);
        lidar.max(self.radar.history_s)
    }

    /// How long the lidar and radar buffers keep frames before the newest one, seconds: the
    /// history window plus a 0.5 s margin.
    pub fn sensor_retention_s(&self) -> f64 {
        self.history_window_s() + 0.5
    }

    /// The least pose history the features need, seconds: the sensor retention, the velocity
    /// window on both sides and a 0.5 s margin (1.6 s on both presets).
    pub fn min_pose_history_s(&self) -> f64 {
        self.sensor_retention_s() + 2.0 * self.buffer.velocity_window_s + 0.5
    }

    /// The pose history's retention: `buffer.pose_history_s`, or the minimum when it is null.
    pub fn pose_history_s(&self) -> f64 {
        self.buffer.pose_history_s.unwrap_or_else(|| self.min_pose_history_s())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_validate_and_have_expected_grids() {
        let p = Config::nuscenes_paper();
        p.validate().unwrap();
        let d = p.dims();
        assert_eq!((d.height, d.width), (1000, 1000)); // 100 m at 10 cells/m
        assert_eq!(d.z_bins, 25); // 5 m at 5 cells/m
        assert_eq!((d.radar_height, d.radar_width), (250, 250)); // 0.25× the lidar resolution
        let c = Config::compact();
        c.validate().unwrap();
        let d = c.dims();
        assert_eq!((d.height, d.width, d.z_bins), (200, 200, 6));
        assert_eq!((d.radar_height, d.radar_width), (50, 50)); // 1.6 m cells over 80 m
        assert_eq!(c.radar.max_distance_cells.unwrap() * c.radar_resolution_m(), 4.0); // the paper's 4 m reach
        assert_eq!(c.waypoints(), 6);
    }

    #[test]
    fn json_round_trip_and_presets_by_name() {
        let c = Config::nuscenes_paper();
        assert_eq!(Config::from_json(&c.to_json()).unwrap(), c);
        assert_eq!(Config::from_json(r#"{"preset":"nuscenes_paper"}"#).unwrap(), c);
        assert_eq!(Config::from_json("").unwrap(), Config::compact());
    }

    #[test]
    fn errors_name_the_field() {
        let mut c = Config::compact();
        c.radar.grid_ratio = 2.0;
        let e = c.validate().unwrap_err();
        assert!(matches!(&e, Error::ConfigInvalid(m) if m.starts_with("radar.grid_ratio")), "{e}");
        let mut c = Config::compact();
        c.lidar.x_max = c.lidar.x_min;
        assert!(matches!(c.validate(), Err(Error::ConfigInvalid(m)) if m.starts_with("lidar.x_max")));
        let e = Config::from_json("{not json").unwrap_err();
        assert!(matches!(e, Error::ConfigParse(_)));
        let mut v: serde_json::Value = serde_json::from_str(&Config::compact().to_json()).unwrap();
        v["lidar"]["bogus"] = 1.into();
        let e = Config::from_json(&v.to_string()).unwrap_err();
        assert!(matches!(&e, Error::ConfigParse(m) if m.contains("bogus")), "{e}");
        let e = Config::from_json(r#"{"preset":"nope"}"#).unwrap_err();
        assert!(matches!(e, Error::ConfigInvalid(_)));
    }

    #[test]
    fn huge_grids_are_refused_without_overflow() {
        // Found by the `config` fuzz target: 2^32 × 2^32 cells made `w * h` wrap to 0 in a
        // release build, so the grid passed the 16 M-cell limit (and overflowed in a debug one).
        for (extent, res) in [(4_294_967_296.0, 1.0), (1e17, 0.1), (1e300, 1e-300)] {
            let mut c = Config::compact();
            (c.lidar.x_min, c.lidar.x_max, c.lidar.y_min, c.lidar.y_max, c.lidar.resolution_m) = (0.0, extent, 0.0, extent, res);
            let e = c.validate().unwrap_err();
            assert!(matches!(&e, Error::ConfigInvalid(m) if m.starts_with("lidar.resolution_m")), "{extent} / {res}: {e}");
        }
    }
}
