//! The recording file format (specified in `docs/RECORDING.md`): an 8-byte magic and a format
//! version, then records, each `u32 length | body | u32 CRC-32 of the body`, where the body is a
//! one-byte kind and its payload. All numbers little-endian; floats as their IEEE-754 bits, so a
//! record round-trips bit for bit.
//!
//! The first record is the [`Header`]; a cleanly stopped recording ends with [`Record::End`]. The
//! reader stops at the first record that is cut off (a process killed mid-write) or fails its
//! checksum or its own validation, and says where ([`Stop`]); everything before it is whole.

use std::io::Read;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use crate::buffer::{StoredLidar, StoredRadar};
use crate::decode::{DecodeConfig, Detection};
use crate::geometry::Pose;
use crate::sensors::{MapRaster, Points};

/// The file's first eight bytes.
pub const MAGIC: [u8; 8] = *b"LIRAREC\0";
/// The format version this library writes and reads.
pub const FORMAT_VERSION: u32 = 1;
/// Largest record body the reader accepts (a larger length field is corruption), bytes.
pub const MAX_RECORD_BYTES: u64 = 1 << 31;

/// Record kinds (the body's first byte).
mod kind {
    pub(super) const HEADER: u8 = 1;
    pub(super) const POSE: u8 = 2;
    pub(super) const LIDAR: u8 = 3;
    pub(super) const RADAR: u8 = 4;
    pub(super) const MAP: u8 = 5;
    pub(super) const RADAR_SENSOR: u8 = 6;
    pub(super) const DECODE: u8 = 7;
    pub(super) const INPUTS: u8 = 8;
    pub(super) const RUN: u8 = 9;
    pub(super) const RESULT: u8 = 10;
    pub(super) const GAP: u8 = 11;
    pub(super) const STATE_END: u8 = 12;
    pub(super) const END: u8 = 13;
}

/// What a recording was made with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Header {
    /// `liranet_version()` of the recording library.
    pub library_version: String,
    /// The context's effective config (`liranet_context_get_config`).
    pub config_json: String,
    /// The weights file the context loaded ("" without a model).
    pub weights_path: String,
    /// SHA-256 of the weights file's bytes, lowercase hex ("" without a model).
    pub weights_sha256: String,
    /// Wall-clock start, µs since the Unix epoch (informational only).
    pub started_unix_us: i64,
}

/// One recorded event. Pushes are recorded after they succeeded, in the order they changed the
/// buffers; a run is recorded when it took its snapshot of the buffers, its result when it
/// finished (possibly after later pushes).
#[derive(Debug, Clone)]
pub enum Record {
    /// An ego pose.
    Pose {
        /// Timestamp, µs.
        t_us: i64,
        /// Vehicle → world.
        pose: Pose,
    },
    /// A lidar sweep as held (vehicle frame of its capture time, with the pose found at push).
    Lidar(StoredLidar),
    /// A radar frame as held.
    Radar(StoredRadar),
    /// The map raster (decoded, planar f32).
    Map(MapRaster),
    /// A radar known to the buffer: its first and newest frame times (part of the state
    /// snapshot at the start, after the held frames, so that radars whose frames have aged out
    /// still count as known).
    RadarSensor {
        /// Sensor id.
        sensor_id: u32,
        /// First frame, µs.
        first_us: i64,
        /// Newest frame, µs.
        last_us: i64,
    },
    /// Decoding settings.
    Decode(DecodeConfig),
    /// `compute_inputs` at a reference time.
    Inputs {
        /// Reference time, µs.
        t_ref_us: i64,
    },
    /// `run` at a reference time; `seq` numbers the runs of the recording from 0.
    Run {
        /// Run number.
        seq: u64,
        /// Reference time, µs.
        t_ref_us: i64,
    },
    /// The result of run `seq` in the canonical result encoding ([`encode_result`]).
    Result {
        /// Run number.
        seq: u64,
        /// Canonical result bytes.
        bytes: Vec<u8>,
    },
    /// Records the recorder had to drop (its queue was over its byte limit): replay after a
    /// gap is not comparable.
    Gap {
        /// Records dropped.
        dropped: u64,
    },
    /// End of the snapshot of the state held when recording started.
    StateEnd,
    /// Clean end (`liranet_context_stop_recording` or context destroyed).
    End {
        /// Records written before it, the header included.
        records: u64,
    },
}

/// Why reading stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Stop {
    /// At the end record of a cleanly stopped recording.
    Complete,
    /// The file ends inside the record starting at `offset` (or exactly after a whole record,
    /// without an end record): everything before `offset` was read.
    Truncated {
        /// Byte offset of the first byte not read.
        offset: u64,
        /// What was cut.
        detail: String,
    },
    /// The record at `offset` is damaged (checksum, length, kind or content).
    Corrupt {
        /// Byte offset of the damaged record.
        offset: u64,
        /// What is wrong.
        detail: String,
    },
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Complete => write!(f, "complete (end record)"),
            Stop::Truncated { offset, detail } => write!(f, "truncated at byte {offset}: {detail}"),
            Stop::Corrupt { offset, detail } => write!(f, "corrupt record at byte {offset}: {detail}"),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Encoding

/// A record body under construction.
#[derive(Debug, Default)]
pub(crate) struct Body(pub Vec<u8>);

thread_local! {
    /// This thread's buffer for encoding record bodies: [`Body::new`] takes it, [`recycle`] hands
    /// it back once the record is in the recorder's ring. A pushing thread so encodes every record
    /// into the same memory; a fresh block per record (a lidar sweep's is ~0.5 MB, 20 times a
    /// second) would let the heap fragment and grow over hours.
    static SCRATCH: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Hands an encoded body's buffer back to this thread's scratch (kept when it is the larger).
pub(crate) fn recycle(mut v: Vec<u8>) {
    SCRATCH.with_borrow_mut(|s| {
        if v.capacity() > s.capacity() {
            v.clear();
            *s = v;
        }
    });
}

impl Body {
    fn new(kind: u8, capacity: usize) -> Self {
        let mut v = SCRATCH.with_borrow_mut(std::mem::take);
        v.clear();
        v.reserve(capacity + 1);
        v.push(kind);
        Body(v)
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn f32s(&mut self, v: &[f32]) {
        self.u64(v.len() as u64);
        for x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }
    fn pose(&mut self, p: &Pose) {
        let q = p.rotation.quaternion().coords;
        for v in [q.x, q.y, q.z, q.w, p.translation.x, p.translation.y, p.translation.z] {
            self.f64(v);
        }
    }
    fn points(&mut self, p: &Points) {
        self.f32s(&p.x);
        self.f32s(&p.y);
        self.f32s(&p.z);
        self.f32s(&p.value);
    }
}

/// Frames a body: `u32 length | body | u32 CRC-32(body)`.
pub(crate) fn frame(body: &[u8]) -> [[u8; 4]; 2] {
    [(body.len() as u32).to_le_bytes(), crc32fast::hash(body).to_le_bytes()]
}

/// The file's first bytes: magic and version.
pub(crate) fn preamble() -> Vec<u8> {
    let mut v = MAGIC.to_vec();
    v.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    v
}

impl Header {
    pub(crate) fn encode(&self) -> Body {
        let mut b = Body::new(kind::HEADER, 64 + self.config_json.len());
        b.str(&self.library_version);
        b.str(&self.config_json);
        b.str(&self.weights_path);
        b.str(&self.weights_sha256);
        b.i64(self.started_unix_us);
        b
    }
}

impl Record {
    /// The record's body (kind byte and payload): what [`Reader`] parses back into an equal
    /// record.
    pub fn encode(&self) -> Vec<u8> {
        self.body().0
    }

    pub(crate) fn body(&self) -> Body {
        match self {
            Record::Pose { t_us, pose } => {
                let mut b = Body::new(kind::POSE, 64);
                b.i64(*t_us);
                b.pose(pose);
                b
            }
            Record::Lidar(s) => lidar_body(s),
            Record::Radar(f) => radar_body(f),
            Record::Map(m) => map_body(m),
            Record::RadarSensor { sensor_id, first_us, last_us } => {
                let mut b = Body::new(kind::RADAR_SENSOR, 20);
                b.u32(*sensor_id);
                b.i64(*first_us);
                b.i64(*last_us);
                b
            }
            Record::Decode(d) => {
                let mut b = Body::new(kind::DECODE, 32);
                b.u64(d.top_k as u64);
                b.f64(d.score_threshold);
                b.f64(d.nms_iou);
                b.u64(d.max_detections as u64);
                b
            }
            Record::Inputs { t_ref_us } => {
                let mut b = Body::new(kind::INPUTS, 8);
                b.i64(*t_ref_us);
                b
            }
            Record::Run { seq, t_ref_us } => {
                let mut b = Body::new(kind::RUN, 16);
                b.u64(*seq);
                b.i64(*t_ref_us);
                b
            }
            Record::Result { seq, bytes } => {
                let mut b = Body::new(kind::RESULT, 16 + bytes.len());
                b.u64(*seq);
                b.u64(bytes.len() as u64);
                b.0.extend_from_slice(bytes);
                b
            }
            Record::Gap { dropped } => {
                let mut b = Body::new(kind::GAP, 8);
                b.u64(*dropped);
                b
            }
            Record::StateEnd => Body::new(kind::STATE_END, 0),
            Record::End { records } => {
                let mut b = Body::new(kind::END, 8);
                b.u64(*records);
                b
            }
        }
    }
}

/// The body of a [`Record::Lidar`], encoded from a borrowed sweep (no copy besides the encoding).
pub(crate) fn lidar_body(s: &StoredLidar) -> Body {
    let mut b = Body::new(kind::LIDAR, 96 + 16 * s.points.len());
    b.i64(s.timestamp_us);
    b.pose(&s.pose_at_push);
    b.u64(s.skipped_non_finite as u64);
    b.points(&s.points);
    b
}

/// The body of a [`Record::Radar`].
pub(crate) fn radar_body(f: &StoredRadar) -> Body {
    let n = f.points.len();
    let mut b = Body::new(kind::RADAR, 128 + 32 * n);
    b.i64(f.timestamp_us);
    b.u32(f.sensor_id);
    for v in [f.mount.x, f.mount.y, f.mount.z] {
        b.f64(v);
    }
    b.u8(f.compensated as u8);
    b.pose(&f.pose_at_push);
    b.points(&f.points);
    b.u64(3 * n as u64);
    for r in &f.rays {
        for x in r {
            b.0.extend_from_slice(&x.to_le_bytes());
        }
    }
    b.f32s(&f.radial_velocity);
    b
}

/// The body of a [`Record::Map`].
pub(crate) fn map_body(m: &MapRaster) -> Body {
    let mut b = Body::new(kind::MAP, 96 + 4 * m.data.len());
    b.u64(m.width as u64);
    b.u64(m.height as u64);
    b.u64(m.channels as u64);
    b.f64(m.meters_per_pixel);
    b.pose(&m.pose);
    b.f32s(&m.data);
    b
}

/// The canonical encoding of a run's result: exactly what the C ABI hands out, in the order it
/// hands it out, so that a C program can build the same bytes from `liranet_result_get_object`
/// and `liranet_result_get_mode` (docs/RECORDING.md, "Canonical result"):
///
/// `i64 t_ref_us | u8 ok` then, when ok, `u32 objects` and per object `f64 x, y, yaw, length,
/// width, score | u32 class_id | u32 modes`, per mode `f64 probability | u32 waypoints`, per
/// waypoint `f64 t, x, y, sigma_x, sigma_y`; when not ok, `u32 length | message bytes` (the
/// message `liranet_last_error()` gives).
pub fn encode_result(t_ref_us: i64, outcome: std::result::Result<&[Detection], &str>) -> Vec<u8> {
    let mut v = Vec::with_capacity(256);
    v.extend_from_slice(&t_ref_us.to_le_bytes());
    match outcome {
        Ok(dets) => {
            v.push(1);
            v.extend_from_slice(&(dets.len() as u32).to_le_bytes());
            for d in dets {
                for x in [d.bbox.x, d.bbox.y, d.bbox.yaw, d.bbox.length, d.bbox.width, d.score] {
                    v.extend_from_slice(&x.to_le_bytes());
                }
                v.extend_from_slice(&d.class.to_le_bytes());
                v.extend_from_slice(&(d.modes.len() as u32).to_le_bytes());
                for m in &d.modes {
                    v.extend_from_slice(&m.probability.to_le_bytes());
                    v.extend_from_slice(&(m.waypoints.len() as u32).to_le_bytes());
                    for w in &m.waypoints {
                        for x in [w.t, w.x, w.y, w.sigma_x, w.sigma_y] {
                            v.extend_from_slice(&x.to_le_bytes());
                        }
                    }
                }
            }
        }
        Err(msg) => {
            v.push(0);
            v.extend_from_slice(&(msg.len() as u32).to_le_bytes());
            v.extend_from_slice(msg.as_bytes());
        }
    }
    v
}

/// A canonical result decoded (for JSON reports and comparisons).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResultView {
    /// Reference time, µs.
    pub t_ref_us: i64,
    /// Objects, or the error message of a failed run.
    pub outcome: std::result::Result<Vec<ObjectView>, String>,
}

/// One object of a [`ResultView`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectView {
    /// Box centre x, m.
    pub x: f64,
    /// Box centre y, m.
    pub y: f64,
    /// Heading, rad.
    pub yaw: f64,
    /// Length, m.
    pub length: f64,
    /// Width, m.
    pub width: f64,
    /// Score.
    pub score: f64,
    /// Class.
    pub class_id: u32,
    /// Trajectory modes, most probable first.
    pub modes: Vec<ModeView>,
}

/// One mode of an [`ObjectView`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeView {
    /// Probability.
    pub probability: f64,
    /// Waypoints.
    pub waypoints: Vec<WaypointView>,
}

/// One waypoint of a [`ModeView`] (as `liranet_waypoint`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WaypointView {
    /// Seconds after the reference time.
    pub t: f64,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Laplace scale along x, m.
    pub sigma_x: f64,
    /// Laplace scale along y, m.
    pub sigma_y: f64,
}

/// Decodes a canonical result ([`encode_result`]).
pub fn decode_result(bytes: &[u8]) -> std::result::Result<ResultView, String> {
    let mut c = Cursor { b: bytes, p: 0 };
    let t_ref_us = c.i64()?;
    let outcome = match c.u8()? {
        1 => {
            let n = c.u32()? as usize;
            let mut objs = Vec::with_capacity(n.min(4096));
            for _ in 0..n {
                let f = [c.f64()?, c.f64()?, c.f64()?, c.f64()?, c.f64()?, c.f64()?];
                let class_id = c.u32()?;
                let nm = c.u32()? as usize;
                let mut modes = Vec::with_capacity(nm.min(64));
                for _ in 0..nm {
                    let probability = c.f64()?;
                    let nw = c.u32()? as usize;
                    let mut waypoints = Vec::with_capacity(nw.min(256));
                    for _ in 0..nw {
                        waypoints.push(WaypointView { t: c.f64()?, x: c.f64()?, y: c.f64()?, sigma_x: c.f64()?, sigma_y: c.f64()? });
                    }
                    modes.push(ModeView { probability, waypoints });
                }
                objs.push(ObjectView { x: f[0], y: f[1], yaw: f[2], length: f[3], width: f[4], score: f[5], class_id, modes });
            }
            Ok(objs)
        }
        0 => {
            let n = c.u32()? as usize;
            Err(String::from_utf8(c.take(n)?.to_vec()).map_err(|_| "result message is not UTF-8".to_string())?)
        }
        k => return Err(format!("result flag {k} is neither 0 nor 1")),
    };
    if c.p != bytes.len() {
        return Err(format!("{} bytes after the result", bytes.len() - c.p));
    }
    Ok(ResultView { t_ref_us, outcome })
}

// ---------------------------------------------------------------------------------------------
// Decoding

struct Cursor<'a> {
    b: &'a [u8],
    p: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> std::result::Result<&'a [u8], String> {
        if self.b.len() - self.p < n {
            return Err(format!("payload ends {} bytes early", n - (self.b.len() - self.p)));
        }
        let s = &self.b[self.p..self.p + n];
        self.p += n;
        Ok(s)
    }
    fn arr<const N: usize>(&mut self) -> std::result::Result<[u8; N], String> {
        Ok(self.take(N)?.try_into().expect("length checked"))
    }
    fn u8(&mut self) -> std::result::Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.arr()?))
    }
    fn u64(&mut self) -> std::result::Result<u64, String> {
        Ok(u64::from_le_bytes(self.arr()?))
    }
    fn i64(&mut self) -> std::result::Result<i64, String> {
        Ok(i64::from_le_bytes(self.arr()?))
    }
    fn f64(&mut self) -> std::result::Result<f64, String> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
    fn len(&mut self, elem: usize, what: &str) -> std::result::Result<usize, String> {
        let n = self.u64()?;
        let left = (self.b.len() - self.p) as u64;
        if n.saturating_mul(elem as u64) > left {
            return Err(format!("{what}: {n} elements do not fit in the {left} bytes left"));
        }
        Ok(n as usize)
    }
    fn str(&mut self, what: &str) -> std::result::Result<String, String> {
        let n = self.len(1, what)?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| format!("{what} is not UTF-8"))
    }
    fn finite_f32s(&mut self, what: &str) -> std::result::Result<Vec<f32>, String> {
        let n = self.len(4, what)?;
        let raw = self.take(4 * n)?;
        let v: Vec<f32> = raw.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes"))).collect();
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!("{what}[{i}] is not finite"));
        }
        Ok(v)
    }
    fn finite_f64(&mut self, what: &str) -> std::result::Result<f64, String> {
        let v = self.f64()?;
        if v.is_finite() { Ok(v) } else { Err(format!("{what} is not finite")) }
    }
    fn pose(&mut self, what: &str) -> std::result::Result<Pose, String> {
        let mut v = [0.0; 7];
        for x in &mut v {
            *x = self.finite_f64(what)?;
        }
        let q = Quaternion::new(v[3], v[0], v[1], v[2]);
        if (q.norm() - 1.0).abs() > 1e-6 {
            return Err(format!("{what}: rotation quaternion has norm {}", q.norm()));
        }
        Ok(Isometry3::from_parts(Translation3::new(v[4], v[5], v[6]), UnitQuaternion::new_unchecked(q)))
    }
    fn points(&mut self, what: &str) -> std::result::Result<Points, String> {
        let x = self.finite_f32s(what)?;
        let y = self.finite_f32s(what)?;
        let z = self.finite_f32s(what)?;
        let value = self.finite_f32s(what)?;
        if y.len() != x.len() || z.len() != x.len() || value.len() != x.len() {
            return Err(format!("{what}: x, y, z, value have {}, {}, {}, {} elements", x.len(), y.len(), z.len(), value.len()));
        }
        Ok(Points { x, y, z, value })
    }
}

fn parse_header(body: &[u8]) -> std::result::Result<Header, String> {
    let mut c = Cursor { b: body, p: 0 };
    if c.u8()? != kind::HEADER {
        return Err("the first record is not a header".into());
    }
    let h = Header {
        library_version: c.str("library version")?,
        config_json: c.str("config")?,
        weights_path: c.str("weights path")?,
        weights_sha256: c.str("weights hash")?,
        started_unix_us: c.i64()?,
    };
    if c.p != body.len() {
        return Err(format!("{} bytes after the header", body.len() - c.p));
    }
    Ok(h)
}

/// Parses one record body (kind byte and payload), validating its content.
pub fn parse_record(body: &[u8]) -> std::result::Result<Record, String> {
    let mut c = Cursor { b: body, p: 0 };
    let k = c.u8()?;
    let r = match k {
        kind::POSE => Record::Pose { t_us: c.i64()?, pose: c.pose("pose")? },
        kind::LIDAR => {
            let timestamp_us = c.i64()?;
            let pose_at_push = c.pose("lidar pose")?;
            let skipped_non_finite = c.u64()? as usize;
            let points = c.points("lidar points")?;
            if points.is_empty() {
                return Err("lidar sweep without points".into());
            }
            Record::Lidar(StoredLidar { timestamp_us, points, pose_at_push, skipped_non_finite })
        }
        kind::RADAR => {
            let timestamp_us = c.i64()?;
            let sensor_id = c.u32()?;
            let mount = Vector3::new(c.finite_f64("mount")?, c.finite_f64("mount")?, c.finite_f64("mount")?);
            let compensated = match c.u8()? {
                0 => false,
                1 => true,
                v => return Err(format!("radar compensated flag {v}")),
            };
            let pose_at_push = c.pose("radar pose")?;
            let points = c.points("radar points")?;
            let rays_flat = c.finite_f32s("radar rays")?;
            let radial_velocity = c.finite_f32s("radial velocity")?;
            let n = points.len();
            if rays_flat.len() != 3 * n || radial_velocity.len() != n {
                return Err(format!("radar frame: {n} points but {} ray values and {} velocities", rays_flat.len(), radial_velocity.len()));
            }
            let rays = rays_flat.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect();
            Record::Radar(StoredRadar { timestamp_us, sensor_id, mount, points, rays, radial_velocity, compensated, pose_at_push })
        }
        kind::MAP => {
            let width = c.u64()? as usize;
            let height = c.u64()? as usize;
            let channels = c.u64()? as usize;
            let meters_per_pixel = c.finite_f64("map resolution")?;
            let pose = c.pose("map pose")?;
            let data = c.finite_f32s("map data")?;
            let need = width.checked_mul(height).and_then(|v| v.checked_mul(channels));
            if width == 0 || height == 0 || channels == 0 || need != Some(data.len()) || meters_per_pixel <= 0.0 {
                return Err(format!("map {width}×{height}×{channels} at {meters_per_pixel} m/px with {} values", data.len()));
            }
            Record::Map(MapRaster { width, height, channels, meters_per_pixel, pose, data })
        }
        kind::RADAR_SENSOR => Record::RadarSensor { sensor_id: c.u32()?, first_us: c.i64()?, last_us: c.i64()? },
        kind::DECODE => {
            let top_k = c.u64()? as usize;
            let score_threshold = c.finite_f64("score threshold")?;
            let nms_iou = c.finite_f64("NMS IoU")?;
            let max_detections = c.u64()? as usize;
            Record::Decode(DecodeConfig { top_k, score_threshold, nms_iou, max_detections })
        }
        kind::INPUTS => Record::Inputs { t_ref_us: c.i64()? },
        kind::RUN => Record::Run { seq: c.u64()?, t_ref_us: c.i64()? },
        kind::RESULT => {
            let seq = c.u64()?;
            let n = c.len(1, "result")?;
            let bytes = c.take(n)?.to_vec();
            decode_result(&bytes).map_err(|e| format!("result of run {seq}: {e}"))?;
            Record::Result { seq, bytes }
        }
        kind::GAP => Record::Gap { dropped: c.u64()? },
        kind::STATE_END => Record::StateEnd,
        kind::END => Record::End { records: c.u64()? },
        kind::HEADER => return Err("a second header".into()),
        k => return Err(format!("unknown record kind {k}")),
    };
    if c.p != body.len() {
        return Err(format!("{} bytes after the record's payload", body.len() - c.p));
    }
    Ok(r)
}

/// Reads a recording record by record from any byte source.
pub struct Reader<R: Read> {
    src: R,
    offset: u64,
    header: Header,
    stop: Option<Stop>,
    records: u64,
}

/// Reads the framed body at the current position: `Ok(None)` at a clean end of the source.
fn read_framed<R: Read>(src: &mut R, offset: u64) -> std::result::Result<Option<Vec<u8>>, Stop> {
    let mut len = [0u8; 4];
    let got = read_up_to(src, &mut len).map_err(|e| Stop::Corrupt { offset, detail: format!("read error: {e}") })?;
    if got == 0 {
        return Ok(None);
    }
    if got < 4 {
        return Err(Stop::Truncated { offset, detail: format!("the file ends inside a record's length field ({got} of 4 bytes)") });
    }
    let n = u32::from_le_bytes(len) as u64;
    if n == 0 || n > MAX_RECORD_BYTES {
        return Err(Stop::Corrupt { offset, detail: format!("record length {n}") });
    }
    let mut body = Vec::new();
    src.by_ref().take(n).read_to_end(&mut body).map_err(|e| Stop::Corrupt { offset, detail: format!("read error: {e}") })?;
    if (body.len() as u64) < n {
        return Err(Stop::Truncated { offset, detail: format!("the file ends inside a record ({} of {n} body bytes)", body.len()) });
    }
    let mut crc = [0u8; 4];
    let got = read_up_to(src, &mut crc).map_err(|e| Stop::Corrupt { offset, detail: format!("read error: {e}") })?;
    if got < 4 {
        return Err(Stop::Truncated { offset, detail: format!("the file ends inside a record's checksum ({got} of 4 bytes)") });
    }
    if u32::from_le_bytes(crc) != crc32fast::hash(&body) {
        return Err(Stop::Corrupt { offset, detail: "checksum mismatch".into() });
    }
    Ok(Some(body))
}

fn read_up_to<R: Read>(src: &mut R, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match src.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

impl<R: Read> Reader<R> {
    /// Reads the magic, the version and the header record. Fails (with what is wrong) when the
    /// source is not a recording of this format version or is cut inside its header.
    pub fn new(mut src: R) -> std::result::Result<Self, String> {
        let mut pre = [0u8; 12];
        let got = read_up_to(&mut src, &mut pre).map_err(|e| format!("read error: {e}"))?;
        if got < 12 {
            return Err(format!("not a liranet recording: {got} bytes, shorter than the 12-byte preamble"));
        }
        if pre[..8] != MAGIC {
            return Err("not a liranet recording (bad magic)".into());
        }
        let v = u32::from_le_bytes(pre[8..12].try_into().expect("4 bytes"));
        if v != FORMAT_VERSION {
            return Err(format!("recording format version {v}; this library reads version {FORMAT_VERSION}"));
        }
        let body = match read_framed(&mut src, 12) {
            Ok(Some(b)) => b,
            Ok(None) => return Err("the recording ends before its header".into()),
            Err(s) => return Err(format!("header: {s}")),
        };
        let header = parse_header(&body).map_err(|e| format!("header: {e}"))?;
        Ok(Reader { offset: 12 + 8 + body.len() as u64, src, header, stop: None, records: 1 })
    }

    /// The recording's header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Offset of the next record, bytes.
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// Why reading stopped, once [`Reader::next_record`] has returned `None`.
    pub fn stop(&self) -> Option<&Stop> {
        self.stop.as_ref()
    }

    /// The next whole, valid record with its byte offset, or `None` at the end (see
    /// [`Reader::stop`]).
    pub fn next_record(&mut self) -> Option<(u64, Record)> {
        if self.stop.is_some() {
            return None;
        }
        let at = self.offset;
        let body = match read_framed(&mut self.src, at) {
            Ok(Some(b)) => b,
            Ok(None) => {
                self.stop = Some(Stop::Truncated { offset: at, detail: "the file ends after a whole record, without an end record (the recording was not stopped)".into() });
                return None;
            }
            Err(s) => {
                self.stop = Some(s);
                return None;
            }
        };
        match parse_record(&body) {
            Ok(Record::End { records }) => {
                self.stop = Some(if records == self.records {
                    Stop::Complete
                } else {
                    Stop::Corrupt { offset: at, detail: format!("the end record counts {records} records, the file has {}", self.records) }
                });
                self.offset = at + 8 + body.len() as u64;
                None
            }
            Ok(r) => {
                self.offset = at + 8 + body.len() as u64;
                self.records += 1;
                Some((at, r))
            }
            Err(e) => {
                self.stop = Some(Stop::Corrupt { offset: at, detail: e });
                None
            }
        }
    }
}

/// A whole recording read from memory.
#[derive(Debug, Clone)]
pub struct Contents {
    /// The header.
    pub header: Header,
    /// Every whole record with its byte offset.
    pub records: Vec<(u64, Record)>,
    /// Where and why reading stopped.
    pub stop: Stop,
}

/// Reads a recording held in memory: the header, every whole record, and where it stopped.
/// Fails only when the bytes are not a recording or end inside the header.
pub fn read(bytes: &[u8]) -> std::result::Result<Contents, String> {
    let mut r = Reader::new(bytes)?;
    let mut records = Vec::new();
    while let Some(rec) = r.next_record() {
        records.push(rec);
    }
    let stop = r.stop.clone().expect("set when next_record returns None");
    Ok(Contents { header: r.header, records, stop })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decode::{Mode, Waypoint};
    use crate::decode::BevBox;
    use crate::geometry::pose_xy_yaw;

    fn file(records: &[Record], end: bool) -> (Vec<u8>, Vec<u64>) {
        let h = Header { library_version: "0.1.0".into(), config_json: "{}".into(), weights_path: "w".into(), weights_sha256: "ab".into(), started_unix_us: 7 };
        let mut v = preamble();
        let push = |v: &mut Vec<u8>, body: &[u8]| {
            let [l, c] = frame(body);
            v.extend_from_slice(&l);
            v.extend_from_slice(body);
            v.extend_from_slice(&c);
        };
        push(&mut v, &h.encode().0);
        let mut ends = vec![v.len() as u64];
        for r in records {
            push(&mut v, &r.encode());
            ends.push(v.len() as u64);
        }
        if end {
            push(&mut v, &Record::End { records: records.len() as u64 + 1 }.encode());
        }
        (v, ends)
    }

    fn sample() -> Vec<Record> {
        let pts = Points { x: vec![1.0, -2.5], y: vec![0.25, 3.0], z: vec![0.0, 1.5], value: vec![0.5, 0.1] };
        vec![
            Record::Pose { t_us: 10, pose: pose_xy_yaw(1.0, 2.0, 0.3) },
            Record::Lidar(StoredLidar { timestamp_us: 11, points: pts.clone(), pose_at_push: pose_xy_yaw(-1.0, 0.5, -2.0), skipped_non_finite: 3 }),
            Record::Radar(StoredRadar {
                timestamp_us: 12,
                sensor_id: 4,
                mount: Vector3::new(3.5, 0.0, 0.6),
                points: pts,
                rays: vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                radial_velocity: vec![-3.0, 7.25],
                compensated: true,
                pose_at_push: pose_xy_yaw(0.0, 0.0, 1.0),
            }),
            Record::Map(MapRaster { width: 2, height: 1, channels: 1, meters_per_pixel: 0.5, pose: pose_xy_yaw(5.0, 5.0, 0.0), data: vec![0.0, 1.0] }),
            Record::RadarSensor { sensor_id: 4, first_us: 2, last_us: 12 },
            Record::Decode(DecodeConfig::default()),
            Record::Inputs { t_ref_us: 13 },
            Record::Run { seq: 0, t_ref_us: 14 },
            Record::Result { seq: 0, bytes: encode_result(14, Err("no data: none")) },
            Record::Gap { dropped: 2 },
            Record::StateEnd,
        ]
    }

    #[test]
    fn every_record_round_trips_bit_for_bit() {
        let recs = sample();
        let (bytes, _) = file(&recs, true);
        let c = read(&bytes).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        assert_eq!(c.header.weights_sha256, "ab");
        assert_eq!(c.records.len(), recs.len());
        for ((_, got), want) in c.records.iter().zip(&recs) {
            assert_eq!(got.encode(), want.encode());
        }
        // Poses come back with the very same quaternion and translation bits.
        let Record::Pose { pose, .. } = &c.records[0].1 else { panic!() };
        assert_eq!(pose.rotation.quaternion().coords, pose_xy_yaw(1.0, 2.0, 0.3).rotation.quaternion().coords);
    }

    #[test]
    fn a_cut_anywhere_reads_up_to_the_last_whole_record() {
        let recs = sample();
        let (bytes, ends) = file(&recs, true);
        let header_end = ends[0] as usize;
        for cut in header_end..bytes.len() {
            let c = read(&bytes[..cut]).unwrap();
            let whole = ends.iter().filter(|&&e| e as usize <= cut).count() - 1;
            assert_eq!(c.records.len(), whole, "cut at {cut}");
            match c.stop {
                Stop::Truncated { offset, .. } => assert_eq!(offset, ends[whole], "cut at {cut}"),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
        // Inside the header there is nothing to replay; the reader says so instead of guessing.
        for cut in 0..header_end {
            assert!(read(&bytes[..cut]).is_err());
        }
    }

    #[test]
    fn damaged_records_are_reported_where_they_are() {
        let recs = sample();
        let (bytes, ends) = file(&recs, true);
        // Flip one payload bit of the third record: the checksum catches it.
        let mut b = bytes.clone();
        b[ends[2] as usize + 6] ^= 0x10;
        let c = read(&b).unwrap();
        assert_eq!(c.records.len(), 2);
        assert_eq!(c.stop, Stop::Corrupt { offset: ends[2], detail: "checksum mismatch".into() });
        // A length field beyond the limit.
        let mut b = bytes.clone();
        b[ends[1] as usize..ends[1] as usize + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(read(&b).unwrap().stop, Stop::Corrupt { offset, .. } if offset == ends[1]));
        // A non-finite point inside a record with a valid checksum is refused by validation.
        let mut bad = sample();
        if let Record::Lidar(s) = &mut bad[1] {
            s.points.z[1] = f32::NAN;
        }
        let (b, ends) = file(&bad, true);
        let c = read(&b).unwrap();
        assert_eq!(c.records.len(), 1);
        assert!(matches!(&c.stop, Stop::Corrupt { offset, detail } if *offset == ends[1] && detail.contains("not finite")));
        // Not a recording at all.
        assert!(read(b"PK\x03\x04 not a recording").unwrap_err().contains("magic"));
    }

    #[test]
    fn canonical_result_layout_is_the_documented_one() {
        let d = Detection {
            bbox: BevBox { x: 1.0, y: 2.0, yaw: 0.5, length: 4.5, width: 1.9 },
            score: 0.75,
            class: 0,
            modes: vec![Mode { probability: 1.0, waypoints: vec![Waypoint { t: 0.5, x: 3.0, y: 2.0, sigma_x: 0.2, sigma_y: 0.1, sigma_u: 0.2, sigma_v: 0.1 }] }],
            radar_acceleration: None,
        };
        let b = encode_result(-5, Ok(std::slice::from_ref(&d)));
        // 8 (t) + 1 (ok) + 4 (n) + 6·8 + 4 + 4 + 8 (p) + 4 (n wp) + 5·8.
        assert_eq!(b.len(), 8 + 1 + 4 + 48 + 8 + 8 + 4 + 40);
        assert_eq!(&b[..8], &(-5i64).to_le_bytes());
        assert_eq!(b[8], 1);
        assert_eq!(&b[13..21], &1.0f64.to_le_bytes());
        assert_eq!(&b[b.len() - 8..], &0.1f64.to_le_bytes());
        let v = decode_result(&b).unwrap();
        assert_eq!(v.outcome.as_ref().unwrap()[0].modes[0].waypoints[0], WaypointView { t: 0.5, x: 3.0, y: 2.0, sigma_x: 0.2, sigma_y: 0.1 });
        let e = encode_result(9, Err("no data: x"));
        assert_eq!(decode_result(&e).unwrap().outcome, Err("no data: x".to_string()));
        assert!(decode_result(&e[..e.len() - 1]).is_err());
    }
}
