//! A simulated scene: the sensor stream (poses, lidar sweeps, radar frames in time order), the
//! map raster, and per-lidar-frame labels; streaming through the runtime's own Rust API, and the
//! on-disk format.
//!
//! On-disk format, version 1 (a directory; all binary data little-endian):
//! - `scene.json`: `{format_version, seed, seconds, lidar: {...}, radars: [...], frames, events}`.
//! - `map.bin`: magic `LRNMAP01`, u32 width, u32 height, u32 channels (3), f64 metres per pixel,
//!   f64[16] raster → world pose (column-major), then width·height·channels u8, HWC.
//! - `stream.bin`: magic `LRNSTRM1`, then records in push order (sensor frames in timestamp
//!   order, each after the first pose at or after its timestamp): u8 kind (1 pose, 2 lidar,
//!   3 radar), u8[3] zero, u32 sensor id, i64 timestamp µs, f64[16] (ego pose vehicle → world for
//!   poses, sensor → vehicle extrinsic otherwise, column-major), u32 n points, u32 floats per point
//!   (0 pose, 4 lidar x y z intensity, 5 radar x y z rcs radial velocity), n·floats f32.
//! - `labels.json`: one entry per lidar frame (see [`FrameLabels`]).

use std::io::{Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use liranet::geometry::{pose_to_col_major, pose_xy_yaw};
use liranet::pipeline::Pipeline;
use liranet::sensors::{MapDtype, MapLayout, PointLayout};

use super::rng::Rng;
use super::sensors::{self, Hit, LidarSpec, RadarSpec};
use super::world::{DT, TrafficConfig, World};

/// On-disk format version.
pub const FORMAT_VERSION: u32 = 1;
/// Label futures: horizon and step, s (the runtime's compact preset).
pub const HORIZON_S: f64 = 3.0;
/// See `HORIZON_S`.
pub const STEP_S: f64 = 0.5;
/// Speed above which an object is "moving", m/s.
pub const MOVING_SPEED: f64 = 0.5;
/// Labels are kept within this distance of the ego, m.
pub const LABEL_RADIUS: f64 = 80.0;

/// Scene generation settings.
#[derive(Debug, Clone)]
pub struct SceneConfig {
    /// Seed: the same seed gives bit-identical output.
    pub seed: u64,
    /// Length of the stream, s.
    pub seconds: f64,
    /// Traffic density and events.
    pub traffic: TrafficConfig,
    /// Lidar.
    pub lidar: LidarSpec,
    /// Radars.
    pub radars: Vec<RadarSpec>,
    /// Pose rate, Hz.
    pub pose_hz: f64,
    /// Map raster resolution, m/px.
    pub map_mpp: f64,
}

impl SceneConfig {
    /// Defaults for `seed` and `seconds`.
    pub fn new(seed: u64, seconds: f64) -> Self {
        SceneConfig { seed, seconds, traffic: TrafficConfig::default(), lidar: LidarSpec::default(), radars: sensors::default_radars(), pose_hz: 100.0, map_mpp: 0.5 }
    }
}

/// One sensor event, in push order.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// Ego pose, vehicle → world.
    Pose {
        /// µs.
        t: i64,
        /// Column-major.
        pose: [f64; 16],
    },
    /// Lidar sweep, points in the sensor frame.
    Lidar {
        /// µs.
        t: i64,
        /// Sensor → vehicle.
        extrinsic: [f64; 16],
        /// x, y, z, intensity.
        points: Vec<[f32; 4]>,
    },
    /// Radar frame, detections in the sensor frame.
    Radar {
        /// µs.
        t: i64,
        /// Sensor index.
        sensor: u32,
        /// Sensor → vehicle.
        extrinsic: [f64; 16],
        /// x, y, z, rcs, raw radial velocity.
        points: Vec<[f32; 5]>,
    },
}

impl Event {
    /// Timestamp, µs.
    pub fn t(&self) -> i64 {
        match self {
            Event::Pose { t, .. } | Event::Lidar { t, .. } | Event::Radar { t, .. } => *t,
        }
    }

    /// Pushes the event into a runtime pipeline.
    pub fn push(&self, p: &Pipeline) -> liranet::Result<()> {
        match self {
            Event::Pose { t, pose } => p.push_pose_col_major(*t, pose),
            Event::Lidar { t, extrinsic, points } => {
                let bytes: Vec<u8> = points.iter().flat_map(|q| q.iter().flat_map(|v| v.to_ne_bytes())).collect();
                p.push_lidar_bytes(*t, extrinsic, &bytes, points.len(), &PointLayout::PACKED_XYZI)
            }
            Event::Radar { t, sensor, extrinsic, points } => {
                let bytes: Vec<u8> = points.iter().flat_map(|q| q.iter().flat_map(|v| v.to_ne_bytes())).collect();
                p.push_radar_bytes(*t, *sensor, extrinsic, &bytes, points.len(), &PointLayout::PACKED_RADAR, false)
            }
        }
    }
}

/// One labelled object at a lidar frame (world frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Label {
    /// Instance id, stable over the scene.
    pub id: u32,
    /// 0 car, 1 truck, 2 bus (all "vehicle").
    pub class: u8,
    /// Box centre, world frame, m.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Heading, rad.
    pub yaw: f64,
    /// Box length, m.
    pub length: f64,
    /// Box width, m.
    pub width: f64,
    /// Box height, m.
    pub height: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Longitudinal acceleration, m/s².
    pub accel: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// `speed > MOVING_SPEED`.
    pub moving: bool,
    /// Future centres at `t + k·STEP_S`, k = 1..=HORIZON_S/STEP_S, world frame; `None` once the
    /// object has left the simulated region.
    pub future: Vec<Option<[f64; 2]>>,
    /// Lidar points on the object in this sweep.
    pub lidar_points: u32,
    /// Radar detections of the object in the 0.5 s before the frame.
    pub radar_points: u32,
}

/// The labels of one lidar frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameLabels {
    /// The lidar sweep's timestamp, µs.
    pub t_us: i64,
    /// Ego pose at that time, vehicle → world, column-major.
    pub ego_pose: [f64; 16],
    /// Vehicles within `LABEL_RADIUS`.
    pub objects: Vec<Label>,
}

impl FrameLabels {
    /// Heading of the ego at this frame, rad.
    pub fn ego_yaw(&self) -> f64 {
        self.ego_pose[1].atan2(self.ego_pose[0])
    }

    /// A world point in the ego (reference vehicle) frame of this frame.
    pub fn world_to_ego(&self, p: [f64; 2]) -> [f64; 2] {
        let m = &self.ego_pose;
        let (dx, dy) = (p[0] - m[12], p[1] - m[13]);
        [m[0] * dx + m[1] * dy, m[4] * dx + m[5] * dy]
    }

    /// An ego-frame point in the world.
    pub fn ego_to_world(&self, p: [f64; 2]) -> [f64; 2] {
        let m = &self.ego_pose;
        [m[12] + m[0] * p[0] + m[4] * p[1], m[13] + m[1] * p[0] + m[5] * p[1]]
    }
}

/// The map raster of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct MapData {
    /// Width, height (pixels).
    pub width: usize,
    /// See `width`.
    pub height: usize,
    /// Metres per pixel.
    pub mpp: f64,
    /// Raster → world.
    pub pose: [f64; 16],
    /// HWC u8, 3 channels.
    pub data: Vec<u8>,
}

/// A simulated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Seed.
    pub seed: u64,
    /// Seconds of stream.
    pub seconds: f64,
    /// Events in push order.
    pub events: Vec<Event>,
    /// Labels per lidar frame, in time order.
    pub labels: Vec<FrameLabels>,
    /// Map.
    pub map: MapData,
    /// The world it came from (absent when loaded from disk).
    pub world: Option<World>,
}

fn us(t: f64) -> i64 {
    (t * 1e6).round() as i64
}

fn extrinsic(mount: [f64; 3], yaw: f64) -> [f64; 16] {
    let mut p = pose_xy_yaw(mount[0], mount[1], yaw);
    p.translation.vector.z = mount[2];
    pose_to_col_major(&p)
}

/// Sorts `(timestamp µs, kind, event)` records (kind 0 for poses) into push order: each sensor
/// frame right after the first pose at or after its timestamp, so that the pose history brackets
/// it (as a localisation stream slightly ahead of the sensors), and the sensor frames — lidar and
/// the five radars alike — in timestamp order (ties: lidar before radar, radars by sensor).
pub fn push_order(timed: &mut [(i64, u8, Event)], pose_hz: f64) {
    let pose_us = us(1.0 / pose_hz);
    let sensor = |e: &Event| if let Event::Radar { sensor, .. } = e { *sensor } else { 0 };
    timed.sort_by_key(|(t, k, e)| if *k == 0 { (*t, 0, *t, 0, 0) } else { (((*t + pose_us - 1) / pose_us) * pose_us, 1, *t, *k, sensor(e)) });
}

impl Scene {
    /// Simulates a scene.
    pub fn simulate(cfg: &SceneConfig) -> Scene {
        Self::simulate_with_progress(cfg, &mut |_, _| {})
    }

    /// Simulates a scene, reporting (lidar sweeps done, total) as it goes.
    pub fn simulate_with_progress(cfg: &SceneConfig, progress: &mut dyn FnMut(u64, u64)) -> Scene {
        let world = World::simulate(cfg.seed, cfg.seconds, HORIZON_S + 0.5, cfg.traffic);
        Self::from_world(world, cfg, progress)
    }

    /// The sensor streams, map and labels of an already simulated (or scripted) `world`, with
    /// `cfg`'s sensors, reporting (lidar sweeps done, total) as it goes. `world` must hold
    /// states to `cfg.seconds + HORIZON_S`.
    pub fn from_world(world: World, cfg: &SceneConfig, progress: &mut dyn FnMut(u64, u64)) -> Scene {
        let (img, w, h, origin) = world.net.rasterize(cfg.map_mpp);
        let map = MapData { width: w, height: h, mpp: cfg.map_mpp, pose: pose_to_col_major(&pose_xy_yaw(origin[0], origin[1], 0.0)), data: img };
        let mut timed: Vec<(i64, u8, Event)> = Vec::new();
        // Poses.
        let np = (cfg.seconds * cfg.pose_hz).floor() as i64;
        for k in 0..=np {
            let t = k as f64 / cfg.pose_hz;
            let s = world.state_at(0, t);
            timed.push((us(t), 0, Event::Pose { t: us(t), pose: pose_to_col_major(&pose_xy_yaw(s.pos[0], s.pos[1], s.yaw)) }));
        }
        // Lidar sweeps (timestamp = end of the revolution), with labels.
        let lidar_ext = extrinsic(cfg.lidar.mount, 0.0);
        let nl = (cfg.seconds / cfg.lidar.period).floor() as u64;
        let mut sweeps = Vec::new();
        for k in 1..=nl {
            let t = k as f64 * cfg.lidar.period;
            let out = sensors::lidar_sweep(&world, &cfg.lidar, t, cfg.seed, k);
            sweeps.push((t, out));
            progress(k, nl);
        }
        // Radar frames.
        let mut radar_hits: Vec<(f64, u32)> = Vec::new(); // (time, actor)
        for (si, spec) in cfg.radars.iter().enumerate() {
            let mut rng = Rng::new(cfg.seed, 0x4AD0 + si as u64);
            let ext = extrinsic(spec.mount, spec.yaw);
            let mut t = spec.phase;
            while t <= cfg.seconds {
                let tj = t + rng.gauss(0.0005);
                let out = sensors::radar_frame(&world, spec, tj, &mut rng, true);
                for s in out.source.iter().flatten() {
                    radar_hits.push((tj, *s));
                }
                if !out.points.is_empty() {
                    timed.push((us(tj), 2, Event::Radar { t: us(tj), sensor: si as u32, extrinsic: ext, points: out.points }));
                }
                t += spec.period;
            }
        }
        let mut labels = Vec::new();
        for (t, out) in sweeps {
            let mut counts = std::collections::HashMap::<u32, u32>::new();
            for h in &out.hits {
                if let Hit::Actor(a) = h {
                    *counts.entry(*a).or_default() += 1;
                }
            }
            let ego = world.state_at(0, t);
            let mut objects = Vec::new();
            for (i, a) in world.actors.iter().enumerate().skip(1) {
                let s = world.state_at(i, t);
                if !s.alive || (s.pos[0] - ego.pos[0]).hypot(s.pos[1] - ego.pos[1]) > LABEL_RADIUS {
                    continue;
                }
                let steps = (HORIZON_S / STEP_S).round() as usize;
                let future = (1..=steps)
                    .map(|k| {
                        let f = world.state_at(i, t + k as f64 * STEP_S);
                        f.alive.then_some(f.pos)
                    })
                    .collect();
                let radar_points = radar_hits.iter().filter(|&&(tt, aa)| aa == i as u32 && tt <= t && tt > t - 0.5).count() as u32;
                objects.push(Label {
                    id: a.id,
                    class: a.class.id(),
                    x: s.pos[0],
                    y: s.pos[1],
                    yaw: s.yaw,
                    length: a.size[0],
                    width: a.size[1],
                    height: a.size[2],
                    speed: s.speed,
                    accel: s.accel,
                    yaw_rate: s.yaw_rate,
                    moving: s.speed > MOVING_SPEED,
                    future,
                    lidar_points: counts.get(&(i as u32)).copied().unwrap_or(0),
                    radar_points,
                });
            }
            labels.push(FrameLabels { t_us: us(t), ego_pose: pose_to_col_major(&pose_xy_yaw(ego.pos[0], ego.pos[1], ego.yaw)), objects });
            timed.push((us(t), 1, Event::Lidar { t: us(t), extrinsic: lidar_ext, points: out.points }));
        }
        push_order(&mut timed, cfg.pose_hz);
        let _ = DT;
        Scene { seed: cfg.seed, seconds: cfg.seconds, events: timed.into_iter().map(|(_, _, e)| e).collect(), labels, map, world: Some(world) }
    }

    /// Sets the map on a pipeline.
    pub fn set_map(&self, p: &Pipeline) -> liranet::Result<()> {
        let m = &self.map;
        p.set_map_bytes(m.width, m.height, 3, MapDtype::U8, MapLayout::Hwc, &m.data, m.mpp, &m.pose)
    }

    /// Streams the scene into `p` (map first, then events in order), calling `on_lidar` after
    /// each lidar sweep with its label index.
    pub fn replay(&self, p: &Pipeline, mut on_lidar: impl FnMut(usize, &FrameLabels)) -> liranet::Result<()> {
        self.set_map(p)?;
        let mut frame = 0;
        for e in &self.events {
            e.push(p)?;
            if let Event::Lidar { .. } = e {
                on_lidar(frame, &self.labels[frame]);
                frame += 1;
            }
        }
        Ok(())
    }

    /// Streams the scene's events into `p` up to the first lidar sweep at least `at_s` seconds
    /// after the first one (that sweep included) and returns its time, or `None` when the scene
    /// ends before (the examples' reference frame: set the map first).
    pub fn push_until(&self, p: &Pipeline, at_s: f64) -> liranet::Result<Option<i64>> {
        let mut first = None;
        for e in &self.events {
            e.push(p)?;
            if let Event::Lidar { t, .. } = e {
                let f = *first.get_or_insert(*t);
                if (t - f) as f64 >= at_s * 1e6 {
                    return Ok(Some(*t));
                }
            }
        }
        Ok(None)
    }

    /// Writes the scene to `dir` in the documented format.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        let meta = serde_json::json!({
            "format_version": FORMAT_VERSION,
            "seed": self.seed,
            "seconds": self.seconds,
            "frames": self.labels.len(),
            "events": self.events.len(),
            "map": {"width": self.map.width, "height": self.map.height, "channels": 3, "meters_per_pixel": self.map.mpp,
                     "channel_meaning": ["drivable area", "lane centrelines", "road boundaries"]},
            "label_futures": {"horizon_s": HORIZON_S, "step_s": STEP_S},
            "moving_speed_threshold": MOVING_SPEED,
        });
        std::fs::write(dir.join("scene.json"), serde_json::to_string_pretty(&meta).unwrap())?;
        let mut m = Vec::new();
        m.extend_from_slice(b"LRNMAP01");
        m.extend_from_slice(&(self.map.width as u32).to_le_bytes());
        m.extend_from_slice(&(self.map.height as u32).to_le_bytes());
        m.extend_from_slice(&3u32.to_le_bytes());
        m.extend_from_slice(&self.map.mpp.to_le_bytes());
        for v in self.map.pose {
            m.extend_from_slice(&v.to_le_bytes());
        }
        m.extend_from_slice(&self.map.data);
        std::fs::write(dir.join("map.bin"), m)?;
        let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join("stream.bin"))?);
        f.write_all(b"LRNSTRM1")?;
        for e in &self.events {
            let (kind, sensor, t, mat, n, k, floats): (u8, u32, i64, [f64; 16], usize, u32, Vec<f32>) = match e {
                Event::Pose { t, pose } => (1, 0, *t, *pose, 0, 0, vec![]),
                Event::Lidar { t, extrinsic, points } => (2, 0, *t, *extrinsic, points.len(), 4, points.iter().flatten().copied().collect()),
                Event::Radar { t, sensor, extrinsic, points } => (3, *sensor, *t, *extrinsic, points.len(), 5, points.iter().flatten().copied().collect()),
            };
            f.write_all(&[kind, 0, 0, 0])?;
            f.write_all(&sensor.to_le_bytes())?;
            f.write_all(&t.to_le_bytes())?;
            for v in mat {
                f.write_all(&v.to_le_bytes())?;
            }
            f.write_all(&(n as u32).to_le_bytes())?;
            f.write_all(&k.to_le_bytes())?;
            for v in floats {
                f.write_all(&v.to_le_bytes())?;
            }
        }
        f.flush()?;
        std::fs::write(dir.join("labels.json"), serde_json::to_string(&self.labels).unwrap())?;
        Ok(())
    }

    /// Reads a scene written by [`Scene::write`].
    pub fn read(dir: &Path) -> std::io::Result<Scene> {
        let scene_json = std::fs::read(dir.join("scene.json"))?;
        let map_bin = std::fs::read(dir.join("map.bin"))?;
        let mut stream_bin = Vec::new();
        std::fs::File::open(dir.join("stream.bin"))?.read_to_end(&mut stream_bin)?;
        let labels_json = std::fs::read(dir.join("labels.json"))?;
        Self::from_bytes(&scene_json, &map_bin, &stream_bin, &labels_json)
    }

    /// Parses a scene from the contents of its four files (`scene.json`, `map.bin`,
    /// `stream.bin`, `labels.json`; see [`Scene::read`]). Malformed contents give an
    /// `InvalidData` error, never a panic (the `scene` fuzz target checks this).
    pub fn from_bytes(scene_json: &[u8], map_bin: &[u8], stream_bin: &[u8], labels_json: &[u8]) -> std::io::Result<Scene> {
        let bad = |m: &str| std::io::Error::new(std::io::ErrorKind::InvalidData, m.to_string());
        let text = |b: &[u8], f: &str| std::str::from_utf8(b).map(str::to_owned).map_err(|e| bad(&format!("{f}: not UTF-8 ({e})")));
        let meta: serde_json::Value = serde_json::from_str(&text(scene_json, "scene.json")?).map_err(|e| bad(&e.to_string()))?;
        if meta["format_version"].as_u64() != Some(FORMAT_VERSION as u64) {
            return Err(bad(&format!("unsupported scene format version {}", meta["format_version"])));
        }
        let m = map_bin;
        if m.len() < 8 + 12 + 8 + 128 || &m[..8] != b"LRNMAP01" {
            return Err(bad("map.bin: bad magic"));
        }
        let u32at = |b: &[u8], o: usize| u32::from_le_bytes(b[o..o + 4].try_into().unwrap());
        let f64at = |b: &[u8], o: usize| f64::from_le_bytes(b[o..o + 8].try_into().unwrap());
        let (w, h) = (u32at(&m, 8) as usize, u32at(&m, 12) as usize);
        let mpp = f64at(&m, 20);
        let mut pose = [0.0; 16];
        for (k, v) in pose.iter_mut().enumerate() {
            *v = f64at(&m, 28 + 8 * k);
        }
        let data = m[156..].to_vec();
        // Checked: width and height are any u32 (w·h·3 overflows usize for large ones).
        if w.checked_mul(h).and_then(|p| p.checked_mul(3)) != Some(data.len()) {
            return Err(bad("map.bin: size mismatch"));
        }
        let s = stream_bin;
        if s.len() < 8 || &s[..8] != b"LRNSTRM1" {
            return Err(bad("stream.bin: bad magic"));
        }
        let mut o = 8;
        let mut events = Vec::new();
        while o < s.len() {
            if o + 4 + 4 + 8 + 128 + 8 > s.len() {
                return Err(bad("stream.bin: truncated record"));
            }
            let kind = s[o];
            let sensor = u32at(&s, o + 4);
            let t = i64::from_le_bytes(s[o + 8..o + 16].try_into().unwrap());
            let mut mat = [0.0; 16];
            for (k, v) in mat.iter_mut().enumerate() {
                *v = f64at(&s, o + 16 + 8 * k);
            }
            let n = u32at(&s, o + 144) as usize;
            let k = u32at(&s, o + 148) as usize;
            o += 152;
            // Checked: n and k are any u32 (n·k·4 overflows usize for large ones).
            let Some(bytes) = n.checked_mul(k).and_then(|v| v.checked_mul(4)).filter(|b| *b <= s.len() - o) else {
                return Err(bad("stream.bin: truncated points"));
            };
            let fl: Vec<f32> = s[o..o + bytes].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
            o += bytes;
            events.push(match (kind, k) {
                (1, 0) => Event::Pose { t, pose: mat },
                (2, 4) => Event::Lidar { t, extrinsic: mat, points: fl.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect() },
                (3, 5) => Event::Radar { t, sensor, extrinsic: mat, points: fl.chunks(5).map(|c| [c[0], c[1], c[2], c[3], c[4]]).collect() },
                _ => return Err(bad(&format!("stream.bin: unknown record kind {kind} with {k} floats"))),
            });
        }
        let labels: Vec<FrameLabels> = serde_json::from_str(&text(labels_json, "labels.json")?).map_err(|e| bad(&e.to_string()))?;
        Ok(Scene {
            seed: meta["seed"].as_u64().unwrap_or(0),
            seconds: meta["seconds"].as_f64().unwrap_or(0.0),
            events,
            labels,
            map: MapData { width: w, height: h, mpp, pose, data },
            world: None,
        })
    }
}
