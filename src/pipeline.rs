//! The runtime pipeline: owns the buffers and the map, accepts pushes from any thread, and builds
//! the network inputs for a reference time (buffering → motion → features). This is the safe Rust
//! API that `crate::ffi` wraps one to one, and that the simulator and tools drive directly.
//!
//! Locking: each buffer has its own lock, held only to validate-and-append or to take a snapshot
//! of `Arc`s; the feature stages run without any lock, so a long `inputs` call never blocks a
//! sensor driver's push. A push is atomic: it is decoded and validated completely before the
//! buffer is touched, so a bad frame leaves the held data as it was.

use std::sync::atomic::{AtomicBool, AtomicI64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};
use std::time::Instant;

use crate::buffer::{LidarBuffer, PoseBuffer, RadarBuffer, StoredLidar, StoredRadar, us};
use crate::config::Config;
use crate::error::{Error, Result};
use crate::features::{RadarStatus, Tensor, degraded, lidar, map, radar};
use crate::log;
use crate::geometry::{Pose, pose_from_col_major};
use crate::motion::{self, RadarSweepPoints};
use crate::sensors::{LidarSweep, MapDtype, MapLayout, MapRaster, PointLayout, RadarFrame};
use crate::decode::{DecodeConfig, Detection, decode_boxes, decode_trajectories, kinematics};
use crate::model::native::{Act, NativeRadar};
use crate::model::network::{LiRaNet, LiRaNetConfig};
use crate::model::roi::{GridExtent, Roi};
use crate::recording::{Header, Recorder, Record, Sink, encode_result};
use burn::prelude::Device;

// The features stage's product, re-exported here where the pipeline hands it out.
pub use crate::features::{BevInputs, InputsInfo, StageTimings};

/// A loaded model: network, its config, the device it runs on.
#[derive(Debug)]
pub struct Model {
    /// The network.
    pub net: LiRaNet,
    /// Its config.
    pub net_cfg: LiRaNetConfig,
    /// Where it runs.
    pub device: Device,
    /// The weights file it came from.
    pub weights_path: std::path::PathBuf,
    /// SHA-256 of that file's bytes, lowercase hex (the weights' identity in a recording).
    pub weights_sha256: String,
    /// The dense network's native CPU path (`cpu_engine: native` on a CPU device), with the
    /// weights copied out of `net`; `None`: burn runs every layer.
    pub native: Option<crate::model::native::NativeDense>,
}

/// Per-stage wall times of one run, milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunTimings {
    /// Buffer snapshots and sweep selection.
    pub buffering_ms: f64,
    /// Motion compensation and BEV features (on the native engine also the network's radar
    /// feature module: `StageTimings::radar_module_ms`).
    pub features_ms: f64,
    /// Network forward: the dense layers and the trajectory header (not the box decoding
    /// between them).
    pub network_ms: f64,
    /// Box decoding and NMS (run between the dense layers and the header, which crops at the
    /// boxes) and trajectory decoding.
    pub decode_ms: f64,
}

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// The reference time, µs.
    pub t_ref_us: i64,
    /// Vehicles with their trajectories, reference frame.
    pub detections: Vec<Detection>,
    /// Stage timings.
    pub timings: RunTimings,
    /// What went into the run: sensors present and missing, the `degraded` flags.
    pub info: InputsInfo,
}

/// Memory held by the buffers (for bounding tests and diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferStats {
    /// Poses held.
    pub poses: usize,
    /// Lidar sweeps held.
    pub lidar_sweeps: usize,
    /// Lidar points held.
    pub lidar_points: usize,
    /// Radar frames held.
    pub radar_frames: usize,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic while holding the lock cannot leave a buffer half-written (appends are single
    // operations), so a poisoned lock is still safe to use.
    m.lock().unwrap_or_else(|e| e.into_inner())
}
fn read<T>(m: &RwLock<T>) -> RwLockReadGuard<'_, T> {
    m.read().unwrap_or_else(|e| e.into_inner())
}
fn write<T>(m: &RwLock<T>) -> RwLockWriteGuard<'_, T> {
    m.write().unwrap_or_else(|e| e.into_inner())
}

/// The runtime: buffers, map and configuration. `Send + Sync`; share it with `Arc`.
#[derive(Debug)]
pub struct Pipeline {
    cfg: Config,
    poses: RwLock<PoseBuffer>,
    lidar: Mutex<LidarBuffer>,
    radar: Mutex<RadarBuffer>,
    map: RwLock<Option<Arc<MapRaster>>>,
    /// The feature tensors' buffers handed back by [`Pipeline::recycle`] (occupancy, radar
    /// graph, map raster), reused by the next call: a warm buffer avoids the page faults of a
    /// fresh allocation (8× faster voxelisation on the paper grid) and the heap's churn.
    spare: Mutex<crate::features::Spare>,
    model: RwLock<Option<Arc<Model>>>,
    decode: RwLock<DecodeConfig>,
    /// Whether the decode stage moves forecasts by the model's radar-acceleration share (on
    /// unless [`Pipeline::set_radar_acceleration`] turned it off; the detections are annotated
    /// with their radar acceleration either way).
    radar_acceleration: AtomicBool,
    /// The newest reference time inputs were built for (`i64::MIN` before the first): a sensor
    /// frame at or before it arrived too late for that run.
    newest_ref_us: AtomicI64,
    /// The recording in progress. A push holds the read lock for its whole duration (so that
    /// starting or stopping a recording never splits a push), and, while recording, the
    /// recorder's ordering lock from before it touches a buffer until its copy is queued.
    recorder: RwLock<Option<Recorder>>,
    /// The last recording's ring blocks, kept for the next recording (rotation allocates nothing).
    spare_blocks: Mutex<Vec<Vec<u8>>>,
}

/// What `inputs` takes from the buffers under their locks.
struct Snapshot {
    poses: PoseBuffer,
    reference: Pose,
    slots: Vec<Option<Arc<StoredLidar>>>,
    ref_sweep: Arc<StoredLidar>,
    radar_frames: Vec<Vec<Arc<StoredRadar>>>,
    radars_known: Vec<(u32, Option<i64>)>,
    map: Option<Arc<MapRaster>>,
    t0: Instant,
}

/// Runs `f` on a thread of rayon's pool (at once when the caller is one). From any other thread
/// (a C caller's) each of a run's parallel steps — a few dozen: the features' join, every
/// layer's tiles — would be handed to the pool and waited for, the calling thread woken and put
/// to sleep each time; from inside, they are the workers' own, and the caller sleeps once.
/// Measured on the compact preset: p50 −0.2 to −0.4 ms frame by frame in one process
/// (`tools/examples/run_frames --compare-pool`), −1.3 to −1.7 ms by turns against the build
/// before it (BENCHMARKS.md, "The run from rayon's pool").
fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Timestamps are accepted within ±2⁶⁰ µs (±36 000 years), so that no time arithmetic can
/// overflow.
pub const MAX_ABS_TIMESTAMP_US: i64 = 1 << 60;

fn check_time(t: i64, what: &str) -> Result<()> {
    if t.unsigned_abs() > MAX_ABS_TIMESTAMP_US as u64 {
        return Err(Error::InvalidArgument(format!("{what}: timestamp {t} µs is outside ±2^60 µs")));
    }
    Ok(())
}

/// A tensor's elements as f32, on the host.
fn to_vec<const D: usize>(t: burn::prelude::Tensor<D>) -> Result<Vec<f32>> {
    t.into_data().convert::<f32>().try_into_vec::<f32>().map_err(|e| Error::Internal(format!("tensor readback: {e:?}")))
}

impl Pipeline {
    /// A pipeline for a validated config.
    pub fn new(cfg: Config) -> Result<Self> {
        cfg.validate()?;
        let window = cfg.sensor_retention_s();
        let lidar_slots = cfg.lidar.sweeps;
        Ok(Pipeline {
            poses: RwLock::new(PoseBuffer::new(cfg.buffer.max_poses, cfg.pose_history_s(), cfg.buffer.max_pose_extrapolation_s)),
            // Sweeps arrive at most ~100 Hz in practice; the count cap bounds memory regardless.
            lidar: Mutex::new(LidarBuffer::new(window, (lidar_slots * 8).max(16))),
            radar: Mutex::new(RadarBuffer::new(window, 4096)),
            map: RwLock::new(None),
            spare: Mutex::new(crate::features::Spare::default()),
            model: RwLock::new(None),
            decode: RwLock::new(DecodeConfig { score_threshold: cfg.detection.score_threshold, ..DecodeConfig::default() }),
            radar_acceleration: AtomicBool::new(true),
            newest_ref_us: AtomicI64::new(i64::MIN),
            recorder: RwLock::new(None),
            spare_blocks: Mutex::new(Vec::new()),
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// Pushes an ego pose (vehicle → world) at `t` µs.
    pub fn push_pose(&self, t: i64, pose: Pose) -> Result<()> {
        check_time(t, "ego pose")?;
        let rec = read(&self.recorder);
        let Some(r) = rec.as_ref() else { return write(&self.poses).push(t, pose) };
        let _order = r.order();
        write(&self.poses).push(t, pose)?;
        r.send(&Record::Pose { t_us: t, pose });
        Ok(())
    }

    /// Pushes an ego pose given as a column-major `double[16]`.
    pub fn push_pose_col_major(&self, t: i64, m: &[f64; 16]) -> Result<()> {
        let p = pose_from_col_major(m, "ego pose")?;
        self.push_pose(t, p)
    }

    fn pose_for_push(&self, t: i64, what: &str) -> Result<Pose> {
        read(&self.poses).pose_at(t).map_err(|e| match e {
            Error::PoseNotCovered(m) => Error::PoseNotCovered(format!("{what}: {m}; push poses covering a sensor frame before the frame")),
            other => other,
        })
    }

    /// Pushes a decoded lidar sweep.
    pub fn push_lidar(&self, sweep: LidarSweep) -> Result<()> {
        check_time(sweep.timestamp_us, "lidar sweep")?;
        let rec = read(&self.recorder);
        let _order = rec.as_ref().map(|r| r.order());
        lock(&self.lidar).check_append(sweep.timestamp_us)?;
        let pose = self.pose_for_push(sweep.timestamp_us, &format!("lidar sweep at {} µs", sweep.timestamp_us))?;
        let (t, skipped) = (sweep.timestamp_us, sweep.skipped_non_finite);
        let stored = StoredLidar::from_sweep(sweep, pose);
        // The copy for the recording is its encoding, made before the sweep moves into the
        // buffer and queued only once the buffer took it.
        let body = rec.as_ref().map(|_| crate::recording::format::lidar_body(&stored).0);
        lock(&self.lidar).push(stored)?;
        if let (Some(r), Some(b)) = (rec.as_ref(), body) {
            r.send_body(b);
        }
        drop(_order);
        drop(rec);
        if skipped > 0 {
            log::info(("lidar points skipped", 0), || format!("lidar sweep at {t} µs: skipped {skipped} point(s) with a non-finite field (lidar.skip_non_finite)"));
        }
        self.warn_if_late(t, "lidar sweep", 0);
        Ok(())
    }

    /// Warns when a frame at `t` arrived after inputs were already built for a reference time at
    /// or after it (it missed that run).
    fn warn_if_late(&self, t: i64, what: &str, kind: u64) {
        let r = self.newest_ref_us.load(Ordering::Relaxed);
        if t <= r {
            log::warn(("late frame", kind), || format!("late frame: {what} at {t} µs arrived after a run at {r} µs ({} ms late)", (r - t) as f64 / 1e3));
        }
    }

    /// Decodes and pushes a lidar sweep from raw bytes (points in the sensor frame).
    pub fn push_lidar_bytes(&self, t: i64, extrinsic: &[f64; 16], bytes: &[u8], count: usize, layout: &PointLayout) -> Result<()> {
        self.push_lidar(LidarSweep::decode(&self.cfg, t, extrinsic, bytes, count, layout)?)
    }

    /// Pushes a decoded radar frame.
    pub fn push_radar(&self, frame: RadarFrame) -> Result<()> {
        check_time(frame.timestamp_us, "radar frame")?;
        let rec = read(&self.recorder);
        let _order = rec.as_ref().map(|r| r.order());
        lock(&self.radar).check_append(frame.sensor_id, frame.timestamp_us)?;
        let pose = self.pose_for_push(frame.timestamp_us, &format!("radar frame from sensor {} at {} µs", frame.sensor_id, frame.timestamp_us))?;
        let (t, id) = (frame.timestamp_us, frame.sensor_id);
        let stored = StoredRadar::from_frame(frame, pose);
        let body = rec.as_ref().map(|_| crate::recording::format::radar_body(&stored).0);
        lock(&self.radar).push(stored)?;
        if let (Some(r), Some(b)) = (rec.as_ref(), body) {
            r.send_body(b);
        }
        drop(_order);
        drop(rec);
        self.warn_if_late(t, &format!("radar frame from sensor {id}"), 1);
        Ok(())
    }

    /// Decodes and pushes a radar frame from raw bytes.
    #[allow(clippy::too_many_arguments)]
    pub fn push_radar_bytes(&self, t: i64, sensor_id: u32, extrinsic: &[f64; 16], bytes: &[u8], count: usize, layout: &PointLayout, compensated: bool) -> Result<()> {
        self.push_radar(RadarFrame::decode(&self.cfg, t, sensor_id, extrinsic, bytes, count, layout, compensated)?)
    }

    /// Sets (replaces) the map raster.
    pub fn set_map(&self, map: MapRaster) -> Result<()> {
        if map.channels != self.cfg.map.channels {
            return Err(Error::MapChannelMismatch(format!("map has {} channels, the config expects {}", map.channels, self.cfg.map.channels)));
        }
        let rec = read(&self.recorder);
        let _order = rec.as_ref().map(|r| r.order());
        if let Some(r) = rec.as_ref() {
            r.send_body(crate::recording::format::map_body(&map).0);
        }
        *write(&self.map) = Some(Arc::new(map));
        Ok(())
    }

    /// Decodes and sets the map raster from raw bytes.
    #[allow(clippy::too_many_arguments)]
    pub fn set_map_bytes(&self, width: usize, height: usize, channels: usize, dtype: MapDtype, layout: MapLayout, bytes: &[u8], mpp: f64, pose: &[f64; 16]) -> Result<()> {
        self.set_map(MapRaster::decode(&self.cfg, width, height, channels, dtype, layout, bytes, mpp, pose)?)
    }

    /// What the buffers hold.
    pub fn buffer_stats(&self) -> BufferStats {
        let l = lock(&self.lidar);
        BufferStats { poses: read(&self.poses).len(), lidar_sweeps: l.len(), lidar_points: l.points_held(), radar_frames: lock(&self.radar).len() }
    }

    /// Loads model weights for this pipeline's config (see `model::weights`) onto the configured
    /// device and makes them the model that [`Pipeline::run`] uses.
    pub fn load_model(&self, path: &std::path::Path) -> Result<()> {
        let device = crate::model::device::device_for(self.cfg.device)?;
        let bytes = std::fs::read(path).map_err(|e| Error::Weights(format!("cannot read weights file {}: {e}", path.display())))?;
        let weights_sha256 = sha256_hex(&bytes);
        let (net, net_cfg) = crate::model::weights::load_bytes(bytes, &path.display().to_string(), &self.cfg, &device)?;
        let native = (self.cfg.cpu_engine == crate::config::CpuEngine::Native && device == Device::flex()).then(|| crate::model::native::NativeDense::new(&net)).flatten();
        *write(&self.model) = Some(Arc::new(Model { net, net_cfg, device, weights_path: path.to_path_buf(), weights_sha256, native }));
        log::info(("model loaded", 0), || format!("model loaded from {}", path.display()));
        Ok(())
    }

    /// Replaces the decoding settings (score threshold, top-k, NMS IoU, most detections).
    pub fn set_decode_config(&self, d: DecodeConfig) {
        let rec = read(&self.recorder);
        let _order = rec.as_ref().map(|r| r.order());
        if let Some(r) = rec.as_ref() {
            r.send(&Record::Decode(d));
        }
        *write(&self.decode) = d;
    }

    /// The decoding settings in use.
    pub fn decode_config(&self) -> DecodeConfig {
        *read(&self.decode)
    }

    /// Turns the decode stage's late radar fusion on or off ([`crate::decode::kinematics`]: the
    /// forecasts moved by the weights file's `radar_acceleration_share` times each detection's
    /// radar acceleration; on by default, and a no-op for a file without the share). For
    /// diagnostics — the evaluation's network-only figures. A recording does not carry this
    /// switch (the C ABI cannot turn it off), so a change while recording is refused, and so is
    /// a recording started with the fusion off ([`Pipeline::start_recording`]): its replay would
    /// decode differently.
    pub fn set_radar_acceleration(&self, on: bool) -> Result<()> {
        let slot = read(&self.recorder);
        if let Some(r) = slot.as_ref() {
            if on != self.radar_acceleration.load(Ordering::Relaxed) {
                return Err(Error::Recording(format!("cannot switch the late radar fusion {} while recording to {}: a recording does not carry that switch; stop the recording first", if on { "on" } else { "off" }, r.path().display())));
            }
        }
        self.radar_acceleration.store(on, Ordering::Relaxed);
        Ok(())
    }

    /// SHA-256 (lowercase hex) of the loaded weights file, when a model is loaded.
    pub fn weights_sha256(&self) -> Option<String> {
        read(&self.model).as_ref().map(|m| m.weights_sha256.clone())
    }

    /// True when a model is loaded.
    pub fn has_model(&self) -> bool {
        read(&self.model).is_some()
    }

    /// Starts recording to `path` (created or truncated): the header (library version, this
    /// pipeline's config, the weights file's path and SHA-256), then the state already held (poses,
    /// lidar sweeps, radar frames and known radars, the map, the decoding settings) and from then
    /// on every successful push and every `inputs`/`run` call, each run's result included (see
    /// [`crate::recording`] and docs/RECORDING.md). Waits for pushes in flight to finish. Fails with
    /// `Error::Recording` when already recording or the file cannot be created.
    pub fn start_recording(&self, path: &std::path::Path) -> Result<()> {
        let mut slot = write(&self.recorder);
        if let Some(r) = slot.as_ref() {
            return Err(Error::Recording(format!("already recording to {}; stop that recording first", r.path().display())));
        }
        if !self.radar_acceleration.load(Ordering::Relaxed) {
            return Err(Error::Recording("the late radar fusion is switched off (set_radar_acceleration(false)); a recording does not carry that switch, so its replay would decode differently: switch it back on before recording".into()));
        }
        let (weights_path, weights_sha256) = match read(&self.model).as_ref() {
            Some(m) => (m.weights_path.display().to_string(), m.weights_sha256.clone()),
            None => (String::new(), String::new()),
        };
        let started_unix_us = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_micros() as i64).unwrap_or(0);
        let header = Header { library_version: crate::VERSION.to_string(), config_json: self.cfg.to_json(), weights_path, weights_sha256, started_unix_us };
        let spare = std::mem::take(&mut *lock(&self.spare_blocks));
        let r = Recorder::start(path, &header, self.cfg.recording.queue_mib, spare)?;
        // The write lock keeps every push and snapshot out while the held state is copied.
        // The state goes in whole (waiting for the writer when it is larger than the ring): no
        // other thread can send to this recorder yet.
        for &(t, pose) in read(&self.poses).iter() {
            r.send_state(Record::Pose { t_us: t, pose }.encode());
        }
        for s in lock(&self.lidar).iter() {
            r.send_state(crate::recording::format::lidar_body(s).0);
        }
        {
            let rb = lock(&self.radar);
            for f in rb.iter() {
                r.send_state(crate::recording::format::radar_body(f).0);
            }
            for (sensor_id, first_us, last_us) in rb.sensors() {
                r.send_state(Record::RadarSensor { sensor_id, first_us, last_us }.encode());
            }
        }
        if let Some(m) = read(&self.map).as_ref() {
            r.send_state(crate::recording::format::map_body(m).0);
        }
        r.send_state(Record::Decode(*read(&self.decode)).encode());
        r.send_state(Record::StateEnd.encode());
        log::info(("recording", 0), || format!("recording to {}", path.display()));
        *slot = Some(r);
        Ok(())
    }

    /// Stops the recording (if any): waits for pushes in flight, writes what is queued and the end
    /// record, and syncs the file. `Ok(None)` when not recording; `Error::Recording` when writing
    /// failed (the file then holds every record up to the failure).
    pub fn stop_recording(&self) -> Result<Option<crate::recording::Summary>> {
        let r = write(&self.recorder).take();
        let Some(r) = r else { return Ok(None) };
        let s = r.stop();
        if let Ok(Some(s)) = &s {
            log::info(("recording", 1), || format!("recording to {} stopped: {} records, {} bytes, {} dropped", r.path().display(), s.records, s.bytes, s.dropped));
        }
        *lock(&self.spare_blocks) = r.into_blocks();
        s
    }

    /// The file being recorded to, if any.
    pub fn recording_path(&self) -> Option<std::path::PathBuf> {
        read(&self.recorder).as_ref().map(|r| r.path().to_path_buf())
    }

    /// Applies one record of a recording to this pipeline (replay): pushes go straight into the
    /// buffers as they were held, `Inputs` builds the inputs, `Run` runs. Returns the run's number
    /// and output for a `Run` record, `None` otherwise. Records that carry no state (results,
    /// gaps, the end of the state snapshot) are ignored. An invalid record (one that the buffers
    /// refuse, e.g. out of time order) is an error and changes nothing.
    pub fn apply_record(&self, rec: &Record) -> Result<Option<(u64, Result<RunOutput>)>> {
        match rec {
            Record::Pose { t_us, pose } => self.push_pose(*t_us, *pose)?,
            Record::Lidar(s) => {
                check_time(s.timestamp_us, "lidar sweep")?;
                lock(&self.lidar).push(s.clone())?;
            }
            Record::Radar(f) => {
                check_time(f.timestamp_us, "radar frame")?;
                lock(&self.radar).push(f.clone())?;
            }
            Record::Map(m) => self.set_map(m.clone())?,
            Record::RadarSensor { sensor_id, first_us, last_us } => lock(&self.radar).restore_sensor(*sensor_id, *first_us, *last_us)?,
            Record::Decode(d) => self.set_decode_config(*d),
            Record::Inputs { t_ref_us } => {
                if let Ok(i) = self.inputs(*t_ref_us) {
                    self.recycle(i);
                }
            }
            Record::Run { seq, t_ref_us } => return Ok(Some((*seq, self.run(*t_ref_us)))),
            Record::Result { .. } | Record::Gap { .. } | Record::StateEnd | Record::End { .. } => {}
        }
        Ok(None)
    }

    /// Runs buffers → features → network → decode for `t_ref` (µs).
    pub fn run(&self, t_ref: i64) -> Result<RunOutput> {
        let Some(model) = read(&self.model).clone() else {
            return Err(Error::NoModel("this context was created without weights; pass a weights file to liranet_context_create".into()));
        };
        let (snap, ticket) = self.snapshot_recorded(t_ref, true);
        // The native engine's radar module runs in the features step, on the graph as soon as
        // it is built (`build`).
        let module = model.native.as_ref().and_then(|n| n.radar());
        let out = snap.and_then(|s| on_pool(|| self.build(t_ref, s, false, module).and_then(|(inputs, radar)| self.infer(&model, t_ref, inputs, radar))));
        if let Some((sink, seq)) = ticket {
            let msg;
            let outcome = match &out {
                Ok(o) => Ok(o.detections.as_slice()),
                Err(e) => {
                    msg = e.to_string();
                    Err(msg.as_str())
                }
            };
            sink.send(&Record::Result { seq, bytes: encode_result(t_ref, outcome) });
        }
        out
    }

    /// Network and decoding on built inputs.
    fn infer(&self, model: &Model, t_ref: i64, inputs: BevInputs, radar: Option<Act>) -> Result<RunOutput> {
        let t0 = Instant::now();
        let cfg = &self.cfg;
        let res = 2.0 * cfg.lidar.resolution_m;
        let dcfg = *read(&self.decode);
        let extent_of = |h: usize, w: usize| GridExtent { x_min: cfg.lidar.x_min, x_max: cfg.lidar.x_min + w as f64 * res, y_min: cfg.lidar.y_min, y_max: cfg.lidar.y_min + h as f64 * res };
        let rois_of = |boxes: &[(crate::decode::BevBox, f64)]| -> Vec<Roi> { boxes.iter().map(|(b, _)| Roi { batch: 0, x: b.x, y: b.y, yaw: b.yaw }).collect() };
        // The boxes are decoded between the dense layers and the trajectory header (the header
        // crops at them): their time is the decode stage's, not the network's.
        let (boxes, wp, logits, box_decoding) = match &model.native {
            Some(native) => {
                // The dense layers and the trajectory header native, channels-last, on the
                // radar module's output of the features step (or the module here, beside the
                // first stems, when that did not run it).
                let out = native.forward_bev_with(&inputs, radar.as_ref());
                if let (Some(m), Some(r)) = (native.radar(), radar) {
                    m.recycle(r);
                }
                let (h, w) = (out.det.h, out.det.w);
                let tb = Instant::now();
                let boxes = decode_boxes(&out.det.to_chw(), h, w, cfg.lidar.x_min, cfg.lidar.y_min, res, &dcfg);
                let box_decoding = tb.elapsed();
                let traj = native.header().forward(&out.features, extent_of(h, w), &rois_of(&boxes));
                native.recycle(out);
                (boxes, traj.waypoints, traj.mode_logits, box_decoding)
            }
            None => {
                let batch = crate::model::input::batch(&[&inputs], &model.device);
                let (det, feats) = model.net.forward(batch.lidar, batch.radar.as_ref(), batch.map);
                let [_, _, h, w] = det.dims();
                let det = to_vec(det)?;
                let tb = Instant::now();
                let boxes = decode_boxes(&det, h, w, cfg.lidar.x_min, cfg.lidar.y_min, res, &dcfg);
                let box_decoding = tb.elapsed();
                let traj = model.net.trajectories(feats, extent_of(h, w), &rois_of(&boxes));
                (boxes, to_vec(traj.waypoints)?, to_vec(traj.mode_logits)?, box_decoding)
            }
        };
        let t1 = Instant::now();
        let mut detections = decode_trajectories(&boxes, &wp, &logits, model.net_cfg.modes, model.net_cfg.waypoints, cfg.prediction.step_s, model.net_cfg.scale_calibration.unwrap_or([1.0, 1.0]));
        let points = kinematics::RadarPoints::of(&inputs.radar, cfg.radar.history_s);
        let share = model.net_cfg.radar_acceleration_share.filter(|_| self.radar_acceleration.load(Ordering::Relaxed));
        kinematics::fuse(&mut detections, &points, share);
        let t2 = Instant::now();
        let info = inputs.info.timings;
        let full_info = inputs.info.clone();
        self.recycle(inputs);
        let timings = RunTimings {
            buffering_ms: info.buffering_ms,
            features_ms: info.motion_ms + info.features_ms,
            network_ms: (t1 - t0).saturating_sub(box_decoding).as_secs_f64() * 1e3,
            decode_ms: (box_decoding + (t2 - t1)).as_secs_f64() * 1e3,
        };
        log::debug(("run", 0), || {
            format!(
                "run at {t_ref} µs: {} object(s); buffering {:.2} ms, features {:.2} ms, network {:.2} ms, decode {:.2} ms",
                detections.len(),
                timings.buffering_ms,
                timings.features_ms,
                timings.network_ms,
                timings.decode_ms
            )
        });
        Ok(RunOutput { t_ref_us: t_ref, detections, timings, info: full_info })
    }

    /// Hands a used set of inputs back so that its large buffers are reused by the next call.
    pub fn recycle(&self, inputs: BevInputs) {
        let mut spare = lock(&self.spare);
        spare.give_f32s(inputs.lidar.data);
        spare.give_i32s(inputs.radar.index.data);
        spare.give_f32s(inputs.radar.features.data);
        spare.give_pairs(inputs.radar.pairs);
        spare.give_f32s(inputs.map.data);
    }

    /// Builds the network inputs for reference time `t_ref` (µs).
    pub fn inputs(&self, t_ref: i64) -> Result<BevInputs> {
        let (snap, _) = self.snapshot_recorded(t_ref, false);
        let snap = snap?;
        on_pool(|| self.build(t_ref, snap, true, None).map(|(inputs, _)| inputs))
    }

    /// Takes the buffers' snapshot for `t_ref`; while recording, under the ordering lock, with the
    /// run (and its number, for the result) or the inputs call recorded at that point.
    fn snapshot_recorded(&self, t_ref: i64, run: bool) -> (Result<Snapshot>, Option<(Sink, u64)>) {
        let rec = read(&self.recorder);
        let Some(r) = rec.as_ref() else { return (self.snapshot(t_ref), None) };
        let mut order = r.order();
        let snap = self.snapshot(t_ref);
        if run {
            let seq = *order;
            *order += 1;
            r.send(&Record::Run { seq, t_ref_us: t_ref });
            (snap, Some((r.sink(), seq)))
        } else {
            r.send(&Record::Inputs { t_ref_us: t_ref });
            (snap, None)
        }
    }

    /// Buffering: the snapshots and the selection of sweeps and frames for `t_ref`.
    fn snapshot(&self, t_ref: i64) -> Result<Snapshot> {
        check_time(t_ref, "reference time")?;
        let cfg = &self.cfg;
        let t0 = Instant::now();
        // --- buffering: snapshots and selection -------------------------------------------
        let poses = read(&self.poses).clone();
        let reference = poses.pose_at(t_ref).map_err(|e| match e {
            Error::PoseNotCovered(m) => Error::PoseNotCovered(format!("reference time: {m}")),
            other => other,
        })?;
        let dl = us(cfg.lidar.sweep_interval_s);
        let tol = dl / 2;
        let slots: Vec<Option<Arc<StoredLidar>>> = {
            let lb = lock(&self.lidar);
            (0..cfg.lidar.sweeps).map(|l| lb.nearest(t_ref - l as i64 * dl, tol, t_ref + tol)).collect()
        };
        let Some(ref_sweep) = slots[0].clone() else {
            return Err(Error::NoData(format!("no lidar sweep within {tol} µs of the reference time {t_ref} µs")));
        };
        // Two slots must not share one sweep (possible when sweeps are sparser than the slots).
        let mut used: Vec<i64> = Vec::new();
        let slots: Vec<Option<Arc<StoredLidar>>> = slots
            .into_iter()
            .map(|s| match s {
                Some(s) if !used.contains(&s.timestamp_us) => {
                    used.push(s.timestamp_us);
                    Some(s)
                }
                _ => None,
            })
            .collect();
        let m = if cfg.radar.enabled { cfg.radar.sweeps } else { 0 };
        let dr = us(cfg.radar.history_s) / cfg.radar.sweeps as i64;
        let radar_frames: Vec<Vec<Arc<StoredRadar>>> = {
            let rb = lock(&self.radar);
            (0..m).map(|k| rb.window(t_ref - (k as i64 + 1) * dr, t_ref - k as i64 * dr)).collect()
        };
        let radars_known = if cfg.radar.enabled { lock(&self.radar).radars_at(t_ref) } else { Vec::new() };
        let map = read(&self.map).clone();
        Ok(Snapshot { poses, reference, slots, ref_sweep, radar_frames, radars_known, map, t0 })
    }

    /// Motion compensation and features on a snapshot; the radar graph's dense tensors only
    /// when `dense_radar` (the network reads its sparse pairs). With `radar_module` (the native
    /// engine's), also the module's output on the graph, computed in the radar branch right
    /// after the map, its bands sharing the two threads with the voxelisation's and the map's
    /// tasks (beside the network's first stems it added ~0.3 ms to their 0.73).
    fn build(&self, t_ref: i64, s: Snapshot, dense_radar: bool, radar_module: Option<&NativeRadar>) -> Result<(BevInputs, Option<Act>)> {
        let cfg = &self.cfg;
        let Snapshot { poses, reference, slots, ref_sweep, radar_frames, radars_known, map, t0 } = s;
        let m = radar_frames.len();
        let t1 = Instant::now();
        // --- motion compensation ----------------------------------------------------------
        let transforms: Vec<Option<Pose>> =
            slots.iter().map(|s| s.as_ref().map(|s| motion::lidar_to_reference(&poses, s, &reference))).collect();
        // The radar's motion compensation runs in the features step's radar branch, beside the
        // lidar voxelisation (neither reads the other's output); here only which frames each
        // sweep keeps: the newest ones when a sweep holds more than the limit.
        let mut sensors: Vec<u32> = Vec::new();
        let firsts: Vec<usize> = radar_frames
            .iter()
            .map(|frames| {
                let mut total = 0usize;
                let mut first = frames.len();
                while first > 0 && total + frames[first - 1].points.len() <= cfg.radar.max_points_per_sweep {
                    first -= 1;
                    total += frames[first].points.len();
                }
                for f in &frames[first..] {
                    if !sensors.contains(&f.sensor_id) {
                        sensors.push(f.sensor_id);
                    }
                }
                first
            })
            .collect();
        sensors.sort_unstable();
        let radar_motion = || -> Result<Vec<RadarSweepPoints>> {
            let mut sweeps = Vec::with_capacity(m);
            for (frames, &first) in radar_frames.iter().zip(&firsts) {
                let mut pts = RadarSweepPoints::default();
                motion::radar_to_reference(&poses, &frames[first..], &reference, t_ref, cfg.buffer.velocity_window_s, &mut pts)?;
                sweeps.push(pts);
            }
            Ok(sweeps)
        };
        let t2 = Instant::now();
        // --- features -----------------------------------------------------------------------
        let lidar_slots: Vec<lidar::SweepSlot<'_>> =
            slots.iter().zip(&transforms).map(|(s, t)| s.as_ref().map(|s| (&s.points, t.unwrap()))).collect();
        // The spare buffers are taken out here, not locked through the join: its closures run on
        // rayon's workers, and one waiting inside them may start another run's join.
        let d = cfg.dims();
        let (index_len, features_len) = radar::graph_tensor_sizes(cfg, m);
        let (occ_buf, index_buf, features_buf, pairs_buf, map_buf) = {
            let mut spare = lock(&self.spare);
            let occ_len = lidar_slots.len() * d.z_bins * d.height * d.width;
            let (index_buf, features_buf) = if dense_radar { (spare.i32s(index_len), spare.f32s(features_len)) } else { (Vec::new(), Vec::new()) };
            (spare.f32s(occ_len), index_buf, features_buf, spare.pairs(), spare.f32s(cfg.map.channels * d.height * d.width))
        };
        let mut occ = Tensor { shape: Vec::new(), data: occ_buf };
        let since = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
        // Three branches on the pool: the lidar voxelisation, the map resampling, and the radar
        // chain (motion compensation, graph, module). The map comes first in the inner join and
        // the radar chain waits on that worker's deque for whichever thread is free first: with a
        // map, the lidar's (the map and the voxelisation take about as long, the radar a fifth of
        // either); without one, the map's. Run after the map on one thread (as before
        // 2026-12-24), the radar chain made that branch the features step's longest.
        let ((in_grid, lidar_ms), ((map_t, map_ms), radar_part)) = rayon::join(
            || {
                let t = Instant::now();
                (lidar::voxelize_into(cfg, &lidar_slots, &mut occ), since(t))
            },
            || {
                rayon::join(
                    || {
                        let t = Instant::now();
                        let mt = match &map {
                            Some(mp) => map::resample_in(cfg, mp, &reference, map_buf),
                            None => Tensor::filled_in(&[cfg.map.channels, d.height, d.width], 0.0, map_buf),
                        };
                        (mt, since(t))
                    },
                    || -> Result<_> {
                        let t = Instant::now();
                        let radar_sweeps = radar_motion()?;
                        let radar_motion_ms = since(t);
                        let t = Instant::now();
                        let g = radar::build_graph_in(cfg, &radar_sweeps, index_buf, features_buf, pairs_buf, dense_radar);
                        let tg = since(t);
                        let t = Instant::now();
                        let radar_features = radar_module.filter(|_| g.sweeps() > 0).map(|m| m.forward_graph(&g));
                        Ok((radar_sweeps, radar_motion_ms, (g, tg), (radar_features, since(t))))
                    },
                )
            },
        );
        let (radar_sweeps, radar_motion_ms, (graph, radar_graph_ms), (radar_features, radar_module_ms)) = radar_part?;
        let t3 = Instant::now();
        // --- what was missing ---------------------------------------------------------------
        let stale_us = us(cfg.radar.stale_after_s);
        let radars: Vec<RadarStatus> = radars_known
            .iter()
            .map(|&(id, newest)| RadarStatus { sensor_id: id, newest_us: newest, stale: newest.is_none_or(|n| t_ref - n > stale_us) })
            .collect();
        let newest_pose = poses.span().map(|s| s.1).unwrap_or(t_ref);
        let latest_needed = slots
            .iter()
            .flatten()
            .map(|s| s.timestamp_us)
            .chain(radar_frames.iter().flatten().map(|f| f.timestamp_us))
            .fold(t_ref, i64::max);
        let pose_extrapolated_us = (latest_needed - newest_pose).max(0);
        let mut flags = 0u32;
        if cfg.radar.enabled && sensors.is_empty() {
            flags |= degraded::NO_RADAR;
        }
        if radars.iter().any(|r| r.stale) {
            flags |= degraded::RADAR_STALE;
        }
        if slots.iter().any(|s| s.is_none()) {
            flags |= degraded::LIDAR_SLOTS_MISSING;
        }
        if map.is_none() {
            flags |= degraded::NO_MAP;
        }
        if pose_extrapolated_us > 0 {
            flags |= degraded::POSE_EXTRAPOLATED;
        }
        self.newest_ref_us.fetch_max(t_ref, Ordering::Relaxed);
        if flags != 0 {
            log::warn(("degraded", flags as u64), || {
                let stale: Vec<String> = radars.iter().filter(|r| r.stale).map(|r| r.sensor_id.to_string()).collect();
                let missing = slots.iter().filter(|s| s.is_none()).count();
                format!(
                    "degraded inputs at {t_ref} µs: {} (radars present {:?}, stale {:?}; lidar slots missing {missing} of {}; pose extrapolated {pose_extrapolated_us} µs)",
                    degraded::describe(flags),
                    sensors,
                    stale,
                    slots.len()
                )
            });
        }
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        let cells_associated = graph.cells_associated;
        Ok((BevInputs {
            lidar: occ,
            radar: graph,
            map: map_t,
            reference_pose: reference,
            info: InputsInfo {
                t_ref_us: t_ref,
                lidar_timestamps_us: slots.iter().map(|s| s.as_ref().map(|s| s.timestamp_us)).collect(),
                lidar_points_in_grid: in_grid,
                radar_points_per_sweep: radar_sweeps.iter().map(|s| s.len()).collect(),
                radar_sensors: sensors,
                lidar_offset_us: t_ref - ref_sweep.timestamp_us,
                map_present: map.is_some(),
                lidar_points_skipped: slots.iter().map(|s| s.as_ref().map_or(0, |s| s.skipped_non_finite)).collect(),
                radar_cells_associated: cells_associated,
                radars,
                pose_extrapolated_us,
                degraded: flags,
                timings: StageTimings { buffering_ms: ms(t0, t1), motion_ms: ms(t1, t2) + radar_motion_ms, features_ms: (ms(t2, t3) - radar_motion_ms).max(0.0), lidar_ms, radar_graph_ms, map_ms, radar_module_ms },
            },
        }, radar_features))
    }
}
