//! Writes simulated scenes as a complete nuScenes-format dataset: the 13 tables of a
//! `v1.0-mini`-style version folder, `samples/` and `sweeps/` with LIDAR_TOP `.pcd.bin` and the
//! five radars' binary PCDs, one basemap PNG per log under `maps/`. See docs/NUSCENES.md for
//! what each field holds.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::sim::scene::{Event, Scene};
use crate::sim::sensors::LidarSpec;

use super::error::{NuscError, Result};
use super::geom::{matrix_to_quaternion, yaw_quaternion, Rigid};
use super::map::{BaseMap, BASEMAP_MPP};
use super::pcd::{encode_lidar_bin, encode_radar_pcd, RadarPoint};
use super::tables::*;
use super::VehicleClass;

/// Keyframe period, µs (2 Hz).
pub const KEYFRAME_US: i64 = 500_000;
/// Map margin around the ego's path, m (labels reach 80 m).
pub const MAP_MARGIN_M: f64 = 100.0;
/// Bytes written after the last radar record (real files carry some; the devkit's reader
/// fails without).
pub const RADAR_TRAILER: [u8; 4] = [0; 4];

/// A 32-hex-digit token from a description (two FNV-1a 64-bit hashes): deterministic, so the same
/// scenes give the same dataset.
pub fn token(what: &str) -> String {
    let h = |seed: u64| what.bytes().fold(seed, |a, b| (a ^ b as u64).wrapping_mul(0x100000001b3));
    format!("{:016x}{:016x}", h(0xcbf29ce484222325), h(0x84222325cbf29ce4 ^ 0x9e3779b97f4a7c15))
}

fn hash_u32(what: &str) -> u32 {
    (what.bytes().fold(0x811c9dc5u32, |a, b| (a ^ b as u32).wrapping_mul(0x01000193)) >> 3) ^ 0x5bd1e995
}

/// What one exported scene became.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSummary {
    /// Scene token.
    pub token: String,
    /// Scene name.
    pub name: String,
    /// global = simulator world + `offset` (x, y), m: the basemap's bottom-left corner sits at
    /// the global origin, as nuScenes' maps do.
    pub offset: [f64; 2],
    /// Keyframes written.
    pub samples: usize,
    /// sample_data written.
    pub sample_data: usize,
}

/// Accumulates scenes and writes the tables at [`Exporter::finish`].
#[derive(Debug)]
pub struct Exporter {
    root: PathBuf,
    version: String,
    scene: Vec<SceneRec>,
    sample: Vec<SampleRec>,
    sample_data: Vec<SampleDataRec>,
    ego_pose: Vec<EgoPoseRec>,
    calibrated_sensor: Vec<CalibratedSensorRec>,
    log: Vec<LogRec>,
    map: Vec<MapRec>,
    sample_annotation: Vec<SampleAnnotationRec>,
    instance: Vec<InstanceRec>,
}

fn pose_parts(m: &[f64; 16]) -> ([f64; 3], f64) {
    ([m[12], m[13], m[14]], m[1].atan2(m[0]))
}

/// Ego pose (x, y, z, yaw) at `t` from the 100 Hz pose stream: linear in position, shortest-arc
/// linear in yaw; held constant beyond the ends.
fn pose_at(poses: &[(i64, [f64; 3], f64)], t: i64) -> ([f64; 3], f64) {
    let k = poses.partition_point(|p| p.0 <= t);
    if k == 0 {
        return (poses[0].1, poses[0].2);
    }
    if k == poses.len() {
        let p = poses[k - 1];
        return (p.1, p.2);
    }
    let (a, b) = (poses[k - 1], poses[k]);
    let s = (t - a.0) as f64 / (b.0 - a.0) as f64;
    let mut dy = b.2 - a.2;
    dy = (dy + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    ([0, 1, 2].map(|i| a.1[i] + (b.1[i] - a.1[i]) * s), a.2 + dy * s)
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|e| NuscError::Io { path: d.to_path_buf(), source: e })?;
    }
    std::fs::write(path, bytes).map_err(|e| NuscError::Io { path: path.to_path_buf(), source: e })
}

impl Exporter {
    /// An exporter writing under `root` (the dataroot) with version folder `version`.
    pub fn new(root: &Path, version: &str) -> Result<Exporter> {
        if version.is_empty() || version.contains(['/', '\\']) {
            return Err(NuscError::Invalid(format!("bad version folder name {version:?}")));
        }
        std::fs::create_dir_all(root.join(version)).map_err(|e| NuscError::Io { path: root.join(version), source: e })?;
        Ok(Exporter {
            root: root.to_path_buf(),
            version: version.to_string(),
            scene: vec![],
            sample: vec![],
            sample_data: vec![],
            ego_pose: vec![],
            calibrated_sensor: vec![],
            log: vec![],
            map: vec![],
            sample_annotation: vec![],
            instance: vec![],
        })
    }

    /// Adds one simulated scene (its own log and map): keyframes at the lidar frames on the
    /// 0.5 s grid; every lidar and radar frame a sample_data with its own ego pose.
    pub fn add_scene(&mut self, sc: &Scene) -> Result<SceneSummary> {
        let si = self.scene.len();
        // v1.0-mini's names first (mini_train, then mini_val), so that the splits select them.
        let name = super::splits::export_scene_name(si);
        let logname = format!("liranet-sim-seed{}-{}", sc.seed, si);
        let poses: Vec<(i64, [f64; 3], f64)> = sc.events.iter().filter_map(|e| if let Event::Pose { t, pose } = e { let (p, y) = pose_parts(pose); Some((*t, p, y)) } else { None }).collect();
        if poses.is_empty() {
            return Err(NuscError::Invalid(format!("{name}: the scene has no poses")));
        }
        // Map crop around the ego's path, and the world → global offset.
        let m = &sc.map;
        let (ox, oy) = (m.pose[12], m.pose[13]);
        let (wx0, wy0, wx1, wy1) = (ox, oy, ox + (m.width as f64 - 1.0) * m.mpp, oy + (m.height as f64 - 1.0) * m.mpp);
        let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for (_, p, _) in &poses {
            (x0, y0, x1, y1) = (x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1]));
        }
        let (x0, y0) = ((x0 - MAP_MARGIN_M).max(wx0).floor(), (y0 - MAP_MARGIN_M).max(wy0).floor());
        let (x1, y1) = ((x1 + MAP_MARGIN_M).min(wx1).max(x0 + 1.0), (y1 + MAP_MARGIN_M).min(wy1).max(y0 + 1.0));
        let offset = [-x0, -y0];
        let (bw, bh) = (((x1 - x0) / BASEMAP_MPP).ceil() as usize + 1, ((y1 - y0) / BASEMAP_MPP).ceil() as usize + 1);
        let mut mask = vec![0u8; bw * bh];
        for row in 0..bh {
            let wy = (bh - row) as f64 * BASEMAP_MPP - offset[1];
            let sy = ((wy - oy) / m.mpp).round();
            if sy < 0.0 || sy >= m.height as f64 {
                continue;
            }
            for col in 0..bw {
                let wx = col as f64 * BASEMAP_MPP - offset[0];
                let sx = ((wx - ox) / m.mpp).round();
                if sx >= 0.0 && sx < m.width as f64 && m.data[(sy as usize * m.width + sx as usize) * 3] > 0 {
                    mask[row * bw + col] = 255;
                }
            }
        }
        let map_token = token(&format!("map/{si}"));
        let map_file = format!("maps/{map_token}.png");
        let map_path = self.root.join(&map_file);
        if let Some(d) = map_path.parent() {
            std::fs::create_dir_all(d).map_err(|e| NuscError::Io { path: d.to_path_buf(), source: e })?;
        }
        BaseMap { width: bw, height: bh, mpp: BASEMAP_MPP, mask }.write_png(&map_path)?;
        if let Some(world) = &sc.world {
            write_expansion(&self.root, &logname, si, &world.net, offset, [bw as f64 * BASEMAP_MPP, bh as f64 * BASEMAP_MPP])?;
        }
        let log_token = token(&format!("log/{si}"));
        self.log.push(LogRec { token: log_token.clone(), logfile: logname.clone(), vehicle: "liranet-sim".into(), date_captured: "2020-01-01".into(), location: logname.clone() });
        self.map.push(MapRec { token: map_token, log_tokens: vec![log_token.clone()], category: "semantic_prior".into(), filename: map_file });
        let global = |p: [f64; 3]| [p[0] + offset[0], p[1] + offset[1], p[2]];

        // Calibrated sensors (one per sensor of this log), from the events' extrinsics.
        let mut calib: HashMap<String, (String, Rigid)> = HashMap::new();
        for e in &sc.events {
            let (ch, ext) = match e {
                Event::Lidar { extrinsic, .. } => (LIDAR_CHANNEL.to_string(), extrinsic),
                Event::Radar { sensor, extrinsic, .. } => match RADAR_CHANNELS.get(*sensor as usize) {
                    Some(c) => (c.to_string(), extrinsic),
                    None => return Err(NuscError::Invalid(format!("{name}: radar sensor {sensor} has no nuScenes channel (at most {})", RADAR_CHANNELS.len()))),
                },
                Event::Pose { .. } => continue,
            };
            if !calib.contains_key(&ch) {
                let r = Rigid::from_col_major(ext);
                let tok = token(&format!("calibrated_sensor/{si}/{ch}"));
                self.calibrated_sensor.push(CalibratedSensorRec { token: tok.clone(), sensor_token: token(&format!("sensor/{ch}")), translation: r.t.to_vec(), rotation: matrix_to_quaternion(&r.r).to_vec(), camera_intrinsic: vec![] });
                calib.insert(ch, (tok, r));
            }
        }

        // Keyframes: lidar frames on the 0.5 s grid.
        let lidar_times: Vec<i64> = sc.events.iter().filter_map(|e| if let Event::Lidar { t, .. } = e { Some(*t) } else { None }).collect();
        let key_times: Vec<i64> = lidar_times.iter().copied().filter(|t| t % KEYFRAME_US == 0).collect();
        if key_times.is_empty() {
            return Err(NuscError::Invalid(format!("{name}: no lidar frame on the 0.5 s keyframe grid (the scene is too short)")));
        }
        let scene_token = token(&format!("scene/{si}"));
        let sample_tokens: Vec<String> = key_times.iter().map(|t| token(&format!("sample/{si}/{t}"))).collect();
        for (k, &t) in key_times.iter().enumerate() {
            self.sample.push(SampleRec {
                token: sample_tokens[k].clone(),
                timestamp: t,
                prev: if k > 0 { sample_tokens[k - 1].clone() } else { String::new() },
                next: sample_tokens.get(k + 1).cloned().unwrap_or_default(),
                scene_token: scene_token.clone(),
            });
        }
        // Radar keyframes: per sample, the channel's frame nearest the sample time.
        let mut radar_times: HashMap<u32, Vec<i64>> = HashMap::new();
        for e in &sc.events {
            if let Event::Radar { t, sensor, .. } = e {
                radar_times.entry(*sensor).or_default().push(*t);
            }
        }
        let mut radar_key: HashMap<(u32, i64), usize> = HashMap::new();
        for (s, ts) in &radar_times {
            for (k, &kt) in key_times.iter().enumerate() {
                if let Some(&best) = ts.iter().min_by_key(|&&t| (t - kt).abs()) {
                    radar_key.entry((*s, best)).or_insert(k);
                }
            }
        }

        // sample_data, ego_pose and the files, channel chains linked afterwards.
        let sample_of = |t: i64| key_times.partition_point(|&k| k < t).min(key_times.len() - 1);
        let first_sd = self.sample_data.len();
        let mut chains: HashMap<String, Vec<usize>> = HashMap::new();
        let lidar_spec = LidarSpec::default();
        let el_step = (lidar_spec.elevation[1] - lidar_spec.elevation[0]) / (lidar_spec.beams as f64 - 1.0);
        let mut radar_frame_no: HashMap<u32, usize> = HashMap::new();
        for e in &sc.events {
            let (t, ch, key_sample) = match e {
                Event::Pose { .. } => continue,
                Event::Lidar { t, .. } => (*t, LIDAR_CHANNEL.to_string(), (t % KEYFRAME_US == 0).then(|| sample_of(*t))),
                Event::Radar { t, sensor, .. } => (*t, RADAR_CHANNELS[*sensor as usize].to_string(), radar_key.get(&(*sensor, *t)).copied()),
            };
            let is_key = key_sample.is_some();
            let sample_idx = key_sample.unwrap_or_else(|| sample_of(t));
            let sd_token = token(&format!("sample_data/{si}/{ch}/{t}"));
            let ext = if ch == LIDAR_CHANNEL { ".pcd.bin" } else { ".pcd" };
            let filename = format!("{}/{ch}/{logname}__{ch}__{t:016}{ext}", if is_key { "samples" } else { "sweeps" });
            let bytes = match e {
                Event::Lidar { points, .. } => {
                    let pts: Vec<[f32; 5]> = points
                        .iter()
                        .map(|p| {
                            let el = (p[2] as f64).atan2((p[0] as f64).hypot(p[1] as f64));
                            let ring = ((el - lidar_spec.elevation[0]) / el_step).round().clamp(0.0, lidar_spec.beams as f64 - 1.0);
                            [p[0], p[1], p[2], p[3], ring as f32]
                        })
                        .collect();
                    encode_lidar_bin(&pts)
                }
                Event::Radar { sensor, points, .. } => {
                    let no = radar_frame_no.entry(*sensor).or_default();
                    *no += 1;
                    let (_, mount) = &calib[&ch];
                    let pts = radar_points(points, &poses, t, mount, &format!("{si}/{ch}/{no}"));
                    encode_radar_pcd(&pts, &RADAR_TRAILER)
                }
                Event::Pose { .. } => unreachable!(),
            };
            write_file(&self.root.join(&filename), &bytes)?;
            let (p, yaw) = pose_at(&poses, t);
            let ego_token = token(&format!("ego_pose/{si}/{ch}/{t}"));
            self.ego_pose.push(EgoPoseRec { token: ego_token.clone(), timestamp: t, rotation: yaw_quaternion(yaw).to_vec(), translation: global(p).to_vec() });
            chains.entry(ch.clone()).or_default().push(self.sample_data.len());
            self.sample_data.push(SampleDataRec {
                token: sd_token,
                sample_token: sample_tokens[sample_idx].clone(),
                ego_pose_token: ego_token,
                calibrated_sensor_token: calib[&ch].0.clone(),
                timestamp: t,
                fileformat: "pcd".into(),
                is_key_frame: is_key,
                height: 0,
                width: 0,
                filename,
                prev: String::new(),
                next: String::new(),
            });
        }
        for chain in chains.values() {
            for w in chain.windows(2) {
                let (a, b) = (w[0], w[1]);
                self.sample_data[a].next = self.sample_data[b].token.clone();
                self.sample_data[b].prev = self.sample_data[a].token.clone();
            }
        }

        // Annotations: the native labels of the keyframes; an instance per run of consecutive
        // keyframes an object is labelled in.
        let parked: HashMap<u32, bool> = sc.world.as_ref().map(|w| w.actors.iter().map(|a| (a.id, a.parked)).collect()).unwrap_or_default();
        let mut open: HashMap<u32, (usize, usize, usize)> = HashMap::new(); // id → (instance, last annotation, keyframe)
        for (k, &kt) in key_times.iter().enumerate() {
            let Some(labels) = sc.labels.iter().find(|l| l.t_us == kt) else {
                return Err(NuscError::Invalid(format!("{name}: no labels at keyframe {kt} µs")));
            };
            for o in &labels.objects {
                let ai = self.sample_annotation.len();
                let atok = token(&format!("sample_annotation/{si}/{kt}/{}", o.id));
                let cont = open.get(&o.id).filter(|(_, _, kk)| kk + 1 == k).copied();
                let inst = match cont {
                    Some((inst, prev_ann, _)) => {
                        self.sample_annotation[prev_ann].next = atok.clone();
                        let i = &mut self.instance[inst];
                        i.nbr_annotations += 1;
                        i.last_annotation_token = atok.clone();
                        inst
                    }
                    None => {
                        let cat = VehicleClass::from_native_id(o.class).category();
                        self.instance.push(InstanceRec {
                            token: token(&format!("instance/{si}/{}/{kt}", o.id)),
                            category_token: token(&format!("category/{cat}")),
                            nbr_annotations: 1,
                            first_annotation_token: atok.clone(),
                            last_annotation_token: atok.clone(),
                        });
                        self.instance.len() - 1
                    }
                };
                let prev = cont.map(|(_, pa, _)| self.sample_annotation[pa].token.clone()).unwrap_or_default();
                open.insert(o.id, (inst, ai, k));
                let attr = if o.moving {
                    "vehicle.moving"
                } else if parked.get(&o.id).copied().unwrap_or(false) {
                    "vehicle.parked"
                } else {
                    "vehicle.stopped"
                };
                let vis = match o.lidar_points {
                    0 => "1",
                    1..=9 => "2",
                    10..=49 => "3",
                    _ => "4",
                };
                self.sample_annotation.push(SampleAnnotationRec {
                    token: atok,
                    sample_token: sample_tokens[k].clone(),
                    instance_token: self.instance[inst].token.clone(),
                    visibility_token: vis.into(),
                    attribute_tokens: vec![token(&format!("attribute/{attr}"))],
                    translation: global([o.x, o.y, o.height / 2.0]).to_vec(),
                    size: vec![o.width, o.length, o.height],
                    rotation: yaw_quaternion(o.yaw).to_vec(),
                    prev,
                    next: String::new(),
                    num_lidar_pts: o.lidar_points as i64,
                    num_radar_pts: o.radar_points as i64,
                });
            }
        }
        self.scene.push(SceneRec {
            token: scene_token.clone(),
            log_token,
            nbr_samples: key_times.len() as u32,
            first_sample_token: sample_tokens[0].clone(),
            last_sample_token: sample_tokens[key_times.len() - 1].clone(),
            name: name.clone(),
            description: format!("liranet simulator, seed {}, {} s; global = simulator world + ({}, {}) m", sc.seed, sc.seconds, offset[0], offset[1]),
        });
        Ok(SceneSummary { token: scene_token, name, offset, samples: key_times.len(), sample_data: self.sample_data.len() - first_sd })
    }

    /// Writes the 13 tables.
    pub fn finish(self) -> Result<()> {
        let dir = self.root.join(&self.version);
        let sensors: Vec<SensorRec> = std::iter::once(LIDAR_CHANNEL).chain(RADAR_CHANNELS).map(|c| SensorRec { token: token(&format!("sensor/{c}")), channel: c.into(), modality: if c == LIDAR_CHANNEL { "lidar" } else { "radar" }.into() }).collect();
        let categories: Vec<CategoryRec> = CATEGORIES.iter().map(|c| CategoryRec { token: token(&format!("category/{c}")), name: c.to_string(), description: String::new() }).collect();
        let attributes: Vec<AttributeRec> = ATTRIBUTES.iter().map(|a| AttributeRec { token: token(&format!("attribute/{a}")), name: a.to_string(), description: String::new() }).collect();
        let visibility: Vec<VisibilityRec> = VISIBILITIES.iter().map(|(t, l, d)| VisibilityRec { token: t.to_string(), level: l.to_string(), description: d.to_string() }).collect();
        put(&dir, "attribute", &attributes)?;
        put(&dir, "calibrated_sensor", &self.calibrated_sensor)?;
        put(&dir, "category", &categories)?;
        put(&dir, "ego_pose", &self.ego_pose)?;
        put(&dir, "instance", &self.instance)?;
        put(&dir, "log", &self.log)?;
        put(&dir, "map", &self.map)?;
        put(&dir, "sample", &self.sample)?;
        put(&dir, "sample_annotation", &self.sample_annotation)?;
        put(&dir, "sample_data", &self.sample_data)?;
        put(&dir, "scene", &self.scene)?;
        put(&dir, "sensor", &sensors)?;
        put(&dir, "visibility", &visibility)?;
        Ok(())
    }
}

fn put<T: Serialize>(dir: &Path, table: &str, v: &[T]) -> Result<()> {
    let path = dir.join(format!("{table}.json"));
    let bytes = serde_json::to_vec_pretty(v).map_err(|e| NuscError::Io { path: path.clone(), source: std::io::Error::other(e) })?;
    write_file(&path, &bytes)
}

/// The 18-field records of one simulated radar frame: `vx, vy` the raw radial velocity split
/// along the ray; `vx_comp, vy_comp` the radial velocity plus the sensor's own velocity along the
/// ray (finite difference of the ego poses, in the sensor frame), split the same way; `dyn_prop`
/// from the compensated radial velocity (1 stationary under 0.4 m/s, else 2 oncoming or
/// 0 moving); quality fields from the range; and, hashed per point, ~4 % `invalid_state` ≠ 0,
/// ~2 % `ambig_state` 1 and ~2 % `dyn_prop` 7 so that the devkit's default filters have
/// something to remove.
fn radar_points(points: &[[f32; 5]], poses: &[(i64, [f64; 3], f64)], t: i64, mount: &Rigid, key: &str) -> Vec<RadarPoint> {
    let h_us = 10_000;
    let world_of = |tt: i64| {
        let (p, yaw) = pose_at(poses, tt);
        let ego = Rigid::from_yaw(yaw, p);
        ego.compose(mount)
    };
    let (a, b) = (world_of(t - h_us), world_of(t + h_us));
    let vw = [(b.t[0] - a.t[0]) / (2.0 * h_us as f64 * 1e-6), (b.t[1] - a.t[1]) / (2.0 * h_us as f64 * 1e-6), 0.0];
    let vs = world_of(t).inverse().rotate(vw); // sensor velocity in the sensor frame
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (x, y, vr) = (p[0] as f64, p[1] as f64, p[4] as f64);
            let n = x.hypot(y).max(1e-6);
            let (ux, uy) = (x / n, y / n);
            let vc = vr + vs[0] * ux + vs[1] * uy;
            let h = hash_u32(&format!("{key}/{i}"));
            let dyn_prop = if h % 100 < 2 {
                7
            } else if vc.abs() < 0.4 {
                1
            } else if vc < 0.0 {
                2
            } else {
                0
            };
            let far = n > 70.0;
            RadarPoint {
                x: p[0],
                y: p[1],
                z: p[2],
                dyn_prop,
                id: (i % 32768) as i16,
                rcs: p[3],
                vx: (vr * ux) as f32,
                vy: (vr * uy) as f32,
                vx_comp: (vc * ux) as f32,
                vy_comp: (vc * uy) as f32,
                is_quality_valid: 1,
                ambig_state: if (h / 100) % 100 < 2 { 1 } else { 3 },
                x_rms: if far { 10 } else { 3 },
                y_rms: if far { 10 } else { 3 },
                invalid_state: if (h / 10_000) % 100 < 4 { 1 + ((h / 1_000_000) % 17) as i8 } else { 0 },
                pdh0: 1,
                vx_rms: 0,
                vy_rms: 0,
            }
        })
        .collect()
}

/// Writes `scenes` under `root` as version `version` (the tables and every file).
pub fn export(scenes: &[Scene], root: &Path, version: &str) -> Result<Vec<SceneSummary>> {
    let mut ex = Exporter::new(root, version)?;
    let out = scenes.iter().map(|s| ex.add_scene(s)).collect::<Result<Vec<_>>>()?;
    ex.finish()?;
    Ok(out)
}

/// Spacing of the exported centreline pieces, m.
const EXPANSION_STEP_M: f64 = 2.0;

/// Writes `maps/expansion/<location>.json` (version 1.3) from the simulator's lanes: each lane
/// within the basemap's extent (`canvas`, m) a `lane` (road lanes) or `lane_connector`
/// (intersection paths) with the polygon of its strip, its centreline as straight arcline pieces
/// about `EXPANSION_STEP_M` long in global coordinates (world + `offset`), and the lanes'
/// connectivity; every other layer the devkit loads present and empty.
fn write_expansion(root: &Path, location: &str, si: usize, net: &crate::sim::road::RoadNetwork, offset: [f64; 2], canvas: [f64; 2]) -> Result<()> {
    use crate::sim::road::{LaneKind, add};
    use serde_json::{Value, json};
    let g = |p: [f64; 2]| {
        let q = net.warp.apply(p);
        [q[0] + offset[0], q[1] + offset[1]]
    };
    let inside = |p: [f64; 2]| p[0] >= 0.0 && p[1] >= 0.0 && p[0] <= canvas[0] && p[1] <= canvas[1];
    let lane_tok = |id: usize| token(&format!("expansion/{si}/lane/{id}"));
    let (mut nodes, mut polygons, mut lanes, mut connectors) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut arclines = serde_json::Map::new();
    let mut kept = std::collections::HashSet::new();
    for lane in &net.lanes {
        let len = lane.length();
        let n = (len / EXPANSION_STEP_M).ceil().max(1.0) as usize;
        let samples: Vec<([f64; 2], [f64; 2])> = (0..=n).map(|k| lane.at(len * k as f64 / n as f64)).collect();
        let centre: Vec<[f64; 2]> = samples.iter().map(|(p, _)| g(*p)).collect();
        if !centre.iter().any(|p| inside(*p)) {
            continue;
        }
        kept.insert(lane.id);
        let tok = lane_tok(lane.id);
        let half = net.lane_width / 2.0;
        let left: Vec<[f64; 2]> = samples.iter().map(|(p, t)| g(add(*p, [-t[1], t[0]], half))).collect();
        let right: Vec<[f64; 2]> = samples.iter().map(|(p, t)| g(add(*p, [t[1], -t[0]], half))).collect();
        let mut ring = Vec::new();
        for (k, q) in left.iter().chain(right.iter().rev()).enumerate() {
            let nt = token(&format!("expansion/{si}/node/{}/{k}", lane.id));
            nodes.push(json!({ "token": nt, "x": q[0], "y": q[1] }));
            ring.push(Value::String(nt));
        }
        let pt = token(&format!("expansion/{si}/polygon/{}", lane.id));
        polygons.push(json!({ "token": pt, "exterior_node_tokens": ring, "holes": [] }));
        let paths: Vec<Value> = centre.windows(2).map(|w| serde_json::to_value(super::expansion::straight(w[0], w[1])).expect("json")).collect();
        arclines.insert(tok.clone(), Value::Array(paths));
        match lane.kind {
            LaneKind::Road => lanes.push(json!({
                "token": tok, "polygon_token": pt, "lane_type": "CAR", "from_edge_line_token": null, "to_edge_line_token": null,
                "left_lane_divider_segments": [], "right_lane_divider_segments": []
            })),
            LaneKind::Connector => connectors.push(json!({ "token": tok, "polygon_token": pt })),
        }
    }
    let mut connectivity = serde_json::Map::new();
    for lane in net.lanes.iter().filter(|l| kept.contains(&l.id)) {
        let incoming: Vec<String> = net.lanes.iter().filter(|m| kept.contains(&m.id) && m.next.contains(&lane.id)).map(|m| lane_tok(m.id)).collect();
        let outgoing: Vec<String> = lane.next.iter().filter(|n| kept.contains(n)).map(|&n| lane_tok(n)).collect();
        connectivity.insert(lane_tok(lane.id), json!({ "incoming": incoming, "outgoing": outgoing }));
    }
    let doc = json!({
        "version": "1.3",
        "canvas_edge": canvas,
        "node": nodes, "line": [], "polygon": polygons,
        "drivable_area": [], "road_segment": [], "road_block": [], "lane": lanes, "ped_crossing": [], "walkway": [],
        "stop_line": [], "carpark_area": [], "road_divider": [], "lane_divider": [], "traffic_light": [],
        "lane_connector": connectors, "arcline_path_3": arclines, "connectivity": connectivity,
    });
    let dir = root.join("maps").join("expansion");
    std::fs::create_dir_all(&dir).map_err(|e| NuscError::Io { path: dir.clone(), source: e })?;
    let path = dir.join(format!("{location}.json"));
    std::fs::write(&path, serde_json::to_vec(&doc).expect("json")).map_err(|e| NuscError::Io { path, source: e })
}
