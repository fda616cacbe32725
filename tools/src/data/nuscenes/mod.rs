//! The nuScenes format: reading a dataset exactly as the official devkit does (tables, sensor
//! chains, point clouds, calibration, poses, keyframe boxes and their futures), and writing
//! simulated scenes in it ([`export`]). See docs/NUSCENES.md.
//!
//! Reading: [`NuScenes::load`] parses and cross-checks the 13 tables of `DIR/VERSION/`;
//! [`NuScenes::scene_stream`] gives one scene as the time-ordered sensor stream (every lidar and
//! radar `sample_data` with its sensor → ego calibration and ego → global pose) plus its
//! keyframes' boxes (global and in the ego frame of the keyframe's LIDAR_TOP frame) with their
//! futures; [`SceneStream::events`] turns the stream into the simulator's [`Event`]s (the
//! runtime's push path) and [`Keyframe::to_frame_labels`] the boxes into its [`FrameLabels`].

pub mod error;
pub mod expansion;
pub mod export;
pub mod geom;
pub mod map;
pub mod pcd;
pub mod replay;
pub mod splits;
pub mod stats;
pub mod tables;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::sim::scene::{Event, FrameLabels, Label, HORIZON_S, MOVING_SPEED, STEP_S};

pub use error::{NuscError, Result};
pub use geom::Rigid;
pub use pcd::{RadarFilter, RadarPoint};
use tables::*;

/// The paper's "vehicle" class (LiRaNet's detection table on nuScenes): car, truck, bus (bendy
/// and rigid), trailer, construction vehicle. Not bicycles, motorcycles or emergency vehicles,
/// which the devkit's `vehicle.` prefix also matches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VehicleClass {
    /// `vehicle.car`.
    Car,
    /// `vehicle.truck`.
    Truck,
    /// `vehicle.bus.bendy`.
    BusBendy,
    /// `vehicle.bus.rigid`.
    BusRigid,
    /// `vehicle.trailer`.
    Trailer,
    /// `vehicle.construction`.
    Construction,
}

impl VehicleClass {
    /// The paper's vehicle class of a nuScenes category name (exact match), or `None`.
    pub fn from_category(name: &str) -> Option<VehicleClass> {
        Some(match name {
            "vehicle.car" => VehicleClass::Car,
            "vehicle.truck" => VehicleClass::Truck,
            "vehicle.bus.bendy" => VehicleClass::BusBendy,
            "vehicle.bus.rigid" => VehicleClass::BusRigid,
            "vehicle.trailer" => VehicleClass::Trailer,
            "vehicle.construction" => VehicleClass::Construction,
            _ => return None,
        })
    }

    /// The nuScenes category name.
    pub fn category(self) -> &'static str {
        match self {
            VehicleClass::Car => "vehicle.car",
            VehicleClass::Truck => "vehicle.truck",
            VehicleClass::BusBendy => "vehicle.bus.bendy",
            VehicleClass::BusRigid => "vehicle.bus.rigid",
            VehicleClass::Trailer => "vehicle.trailer",
            VehicleClass::Construction => "vehicle.construction",
        }
    }

    /// The simulator's class id ([`Label::class`]: 0 car, 1 truck, 2 bus); trailers and
    /// construction vehicles count as trucks.
    pub fn native_id(self) -> u8 {
        match self {
            VehicleClass::Car => 0,
            VehicleClass::Truck | VehicleClass::Trailer | VehicleClass::Construction => 1,
            VehicleClass::BusBendy | VehicleClass::BusRigid => 2,
        }
    }

    /// The exporter's category for a simulator class id.
    pub fn from_native_id(id: u8) -> VehicleClass {
        match id {
            1 => VehicleClass::Truck,
            2 => VehicleClass::BusRigid,
            _ => VehicleClass::Car,
        }
    }
}

/// Which sensor a frame comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorKind {
    /// A lidar (`LIDAR_TOP`).
    Lidar,
    /// A radar, with the runtime's sensor id: the index in [`tables::RADAR_CHANNELS`], or 5, 6, …
    /// for other radar channels in name order.
    Radar(u32),
}

/// One lidar or radar `sample_data` of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorFrame {
    /// `sample_data` token.
    pub token: String,
    /// Channel name.
    pub channel: String,
    /// Lidar or radar (with its sensor id).
    pub kind: SensorKind,
    /// µs.
    pub t_us: i64,
    /// Keyframe (the channel's frame of its sample) or sweep.
    pub is_key_frame: bool,
    /// The sample it belongs to.
    pub sample_token: String,
    /// Sensor → ego (calibrated_sensor).
    pub sensor_to_ego: Rigid,
    /// Ego → global at `t_us` (ego_pose).
    pub ego_to_global: Rigid,
    /// The data file.
    pub path: PathBuf,
}

/// How label futures are taken from an instance's later annotations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FutureSpec {
    /// Spacing of the future points, s.
    pub step_s: f64,
    /// Number of future points.
    pub steps: usize,
    /// Two consecutive annotations further apart than this are not interpolated between, s.
    pub max_gap_s: f64,
}

impl Default for FutureSpec {
    /// The simulator's labels: every 0.5 s over 3 s; gaps over 1 s not bridged.
    fn default() -> Self {
        FutureSpec { step_s: STEP_S, steps: (HORIZON_S / STEP_S).round() as usize, max_gap_s: 1.0 }
    }
}

/// One box of a keyframe.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxLabel {
    /// `sample_annotation` token.
    pub annotation_token: String,
    /// `instance` token.
    pub instance_token: String,
    /// Index of the instance in the instance table (a stable numeric id).
    pub instance_index: u32,
    /// Category name.
    pub category: String,
    /// The paper's vehicle class, if it is one.
    pub vehicle: Option<VehicleClass>,
    /// Centre, global frame, m.
    pub centre_global: [f64; 3],
    /// Box → global rotation (w, x, y, z), normalised.
    pub rotation_global: [f64; 4],
    /// Width, length, height, m (nuScenes order).
    pub size_wlh: [f64; 3],
    /// Centre in the ego frame of the keyframe's LIDAR_TOP frame, m.
    pub centre_ego: [f64; 3],
    /// Heading in that ego frame, rad.
    pub yaw_ego: f64,
    /// Heading in the global frame, rad.
    pub yaw_global: f64,
    /// `num_lidar_pts`.
    pub num_lidar_pts: i64,
    /// `num_radar_pts`.
    pub num_radar_pts: i64,
    /// Attribute names.
    pub attributes: Vec<String>,
    /// Visibility token.
    pub visibility: String,
    /// Centre x, y at `t + k·step_s` (k = 1..=steps), global frame, from the instance's later
    /// annotations (linear interpolation between the two bracketing ones); `None` past the
    /// instance's last annotation or across a gap over `max_gap_s`.
    pub future_global: Vec<Option<[f64; 2]>>,
    /// The same in the keyframe's ego frame.
    pub future_ego: Vec<Option<[f64; 2]>>,
    /// Velocity x, y (global) as the devkit's `box_velocity`: centre difference of the previous
    /// and next annotations (or one side at the ends), `None` alone or over 1.5 s apart.
    pub velocity_global: Option<[f64; 2]>,
    /// Acceleration along the heading from the velocities of the previous and next
    /// annotations, m/s² (0 where they are not available).
    pub accel: f64,
    /// Yaw rate from the previous and next annotations' headings, rad/s (0 where unavailable).
    pub yaw_rate: f64,
}

/// One keyframe (sample) of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframe {
    /// `sample` token.
    pub sample_token: String,
    /// The sample's timestamp, µs.
    pub t_us: i64,
    /// The LIDAR_TOP keyframe `sample_data` token.
    pub lidar_token: String,
    /// Its timestamp, µs.
    pub lidar_t_us: i64,
    /// Its ego pose (the frame the `*_ego` values are in).
    pub ego_to_global: Rigid,
    /// Every box of the sample, in the table's order.
    pub boxes: Vec<BoxLabel>,
}

impl Keyframe {
    /// The boxes of the paper's vehicle class.
    pub fn vehicles(&self) -> impl Iterator<Item = &BoxLabel> {
        self.boxes.iter().filter(|b| b.vehicle.is_some())
    }

    /// The vehicle boxes as the simulator's labels (global frame as "world"; `t_us` the
    /// LIDAR_TOP keyframe's timestamp; speed the norm of the devkit-style velocity; moving as
    /// the annotation's motion attribute says — `vehicle.moving` against `vehicle.stopped` /
    /// `vehicle.parked`, nuScenes' own label of it — and, for a box without one, when the speed
    /// exceeds `MOVING_SPEED`; `radar_points` is `num_radar_pts`).
    pub fn to_frame_labels(&self) -> FrameLabels {
        let objects = self
            .vehicles()
            .map(|b| {
                let speed = b.velocity_global.map(|v| v[0].hypot(v[1])).unwrap_or(0.0);
                Label {
                    id: b.instance_index,
                    class: b.vehicle.map(VehicleClass::native_id).unwrap_or(0),
                    x: b.centre_global[0],
                    y: b.centre_global[1],
                    yaw: b.yaw_global,
                    length: b.size_wlh[1],
                    width: b.size_wlh[0],
                    height: b.size_wlh[2],
                    speed,
                    accel: b.accel,
                    yaw_rate: b.yaw_rate,
                    moving: motion_attribute(&b.attributes).unwrap_or(speed > MOVING_SPEED),
                    future: b.future_global.clone(),
                    lidar_points: b.num_lidar_pts.max(0) as u32,
                    radar_points: b.num_radar_pts.max(0) as u32,
                }
            })
            .collect();
        FrameLabels { t_us: self.lidar_t_us, ego_pose: self.ego_to_global.to_col_major(), objects }
    }
}

/// A vehicle's motion attribute: `Some(true)` for `vehicle.moving`, `Some(false)` for
/// `vehicle.stopped` or `vehicle.parked`, `None` without any of them.
pub fn motion_attribute(attributes: &[String]) -> Option<bool> {
    attributes.iter().find_map(|a| match a.as_str() {
        "vehicle.moving" => Some(true),
        "vehicle.stopped" | "vehicle.parked" => Some(false),
        _ => None,
    })
}

/// How [`SceneStream::events`] reads radar frames.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayOptions {
    /// Which radar points to keep.
    pub radar_filter: RadarFilter,
    /// Radial velocity from `(vx_comp, vy_comp)` instead of the raw `(vx, vy)`.
    pub compensated: bool,
}

impl Default for ReplayOptions {
    /// Every point, raw radial velocity (what the simulator pushes).
    fn default() -> Self {
        ReplayOptions { radar_filter: RadarFilter::none(), compensated: false }
    }
}

/// One scene: its lidar and radar frames in time order and its keyframes.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStream {
    /// `scene` token.
    pub token: String,
    /// Scene name.
    pub name: String,
    /// Scene description.
    pub description: String,
    /// `log` token.
    pub log_token: String,
    /// The log's location.
    pub location: String,
    /// The `map` record listing this scene's log, if any.
    pub map_token: Option<String>,
    /// Lidar and radar frames, sorted by timestamp (ties: lidar first, then radars by id).
    pub frames: Vec<SensorFrame>,
    /// Keyframes in time order.
    pub keyframes: Vec<Keyframe>,
}

impl SceneStream {
    /// The stream as the simulator's events, in push order: before every sensor frame its ego
    /// pose (vehicle → global, skipped when a pose of the same timestamp was already given), then
    /// the frame (lidar x y z intensity in the sensor frame; radar x y z rcs radial-velocity with
    /// `opts`' filter and velocity), each with its sensor → ego extrinsic. Files are read lazily.
    pub fn events<'a>(&'a self, db: &'a NuScenes, opts: &'a ReplayOptions) -> impl Iterator<Item = Result<Event>> + 'a {
        let mut last_pose: Option<i64> = None;
        self.frames.iter().flat_map(move |f| {
            let mut out = Vec::with_capacity(2);
            if last_pose != Some(f.t_us) {
                out.push(Ok(Event::Pose { t: f.t_us, pose: f.ego_to_global.to_col_major() }));
                last_pose = Some(f.t_us);
            }
            let extrinsic = f.sensor_to_ego.to_col_major();
            out.push(match f.kind {
                SensorKind::Lidar => db.read_lidar(f).map(|p| Event::Lidar { t: f.t_us, extrinsic, points: p.iter().map(|q| [q[0], q[1], q[2], q[3]]).collect() }),
                SensorKind::Radar(sensor) => db.read_radar(f, &opts.radar_filter).map(|p| Event::Radar {
                    t: f.t_us,
                    sensor,
                    extrinsic,
                    points: p.iter().map(|q| [q.x, q.y, q.z, q.rcs, q.radial_velocity(opts.compensated)]).collect(),
                }),
            });
            out
        })
    }

    /// The keyframes' vehicle labels in the simulator's form.
    pub fn frame_labels(&self) -> Vec<FrameLabels> {
        self.keyframes.iter().map(Keyframe::to_frame_labels).collect()
    }
}

#[derive(Debug, Default, Clone)]
struct Index(HashMap<String, usize>);

impl Index {
    fn build<T>(table: &'static str, recs: &[T], tok: impl Fn(&T) -> &str) -> Result<Index> {
        let mut m = HashMap::with_capacity(recs.len());
        for (i, r) in recs.iter().enumerate() {
            if m.insert(tok(r).to_string(), i).is_some() {
                return Err(NuscError::DuplicateToken { table, token: tok(r).to_string() });
            }
        }
        Ok(Index(m))
    }

    fn get(&self, token: &str) -> Option<usize> {
        self.0.get(token).copied()
    }
}

/// A loaded, cross-checked nuScenes-format dataset.
#[derive(Debug, Clone)]
pub struct NuScenes {
    /// The dataroot.
    pub root: PathBuf,
    /// The version folder name (`v1.0-mini`).
    pub version: String,
    /// `scene.json`.
    pub scene: Vec<SceneRec>,
    /// `sample.json`.
    pub sample: Vec<SampleRec>,
    /// `sample_data.json`.
    pub sample_data: Vec<SampleDataRec>,
    /// `ego_pose.json`.
    pub ego_pose: Vec<EgoPoseRec>,
    /// `calibrated_sensor.json`.
    pub calibrated_sensor: Vec<CalibratedSensorRec>,
    /// `sensor.json`.
    pub sensor: Vec<SensorRec>,
    /// `log.json`.
    pub log: Vec<LogRec>,
    /// `map.json` (empty when the file is absent: no map).
    pub map: Vec<MapRec>,
    /// `sample_annotation.json`.
    pub sample_annotation: Vec<SampleAnnotationRec>,
    /// `instance.json`.
    pub instance: Vec<InstanceRec>,
    /// `category.json`.
    pub category: Vec<CategoryRec>,
    /// `attribute.json`.
    pub attribute: Vec<AttributeRec>,
    /// `visibility.json`.
    pub visibility: Vec<VisibilityRec>,
    idx: HashMap<&'static str, Index>,
    ego: Vec<Rigid>,
    calib: Vec<Rigid>,
    ann_rot: Vec<[f64; 4]>,
    ann_centre: Vec<[f64; 3]>,
    ann_size: Vec<[f64; 3]>,
    /// Per scene: its samples in chain order.
    scene_samples: Vec<Vec<usize>>,
    /// Per scene: per channel, its sample_data in time order.
    scene_channels: Vec<BTreeMap<String, Vec<usize>>>,
    /// Per sample: its annotations in table order.
    sample_anns: Vec<Vec<usize>>,
    /// Per sample: channel → keyframe sample_data.
    sample_key: Vec<HashMap<String, usize>>,
    /// Per sample_data: its sensor record.
    sd_sensor: Vec<usize>,
    /// Radar channel → sensor id.
    radar_ids: BTreeMap<String, u32>,
}

fn load_table<T: DeserializeOwned>(dir: &Path, table: &'static str) -> Result<Vec<T>> {
    let path = dir.join(format!("{table}.json"));
    let bytes = std::fs::read(&path).map_err(|e| if e.kind() == std::io::ErrorKind::NotFound { NuscError::MissingTable { table, path: path.clone() } } else { NuscError::Io { path: path.clone(), source: e } })?;
    serde_json::from_slice(&bytes).map_err(|e| NuscError::BadTable { table, path, message: e.to_string() })
}

impl NuScenes {
    /// Loads `dataroot/version/*.json` and checks it: every token reference resolves, every
    /// quaternion is unit, every prev/next chain is consistent and increasing in time. A missing
    /// `map.json` means "no map"; every other table is required. Data files are not opened.
    pub fn load(dataroot: &Path, version: &str) -> Result<NuScenes> {
        let dir = dataroot.join(version);
        if !dir.is_dir() {
            return Err(NuscError::MissingVersion { path: dir });
        }
        let map = match load_table::<MapRec>(&dir, "map") {
            Err(NuscError::MissingTable { .. }) => Vec::new(),
            other => other?,
        };
        let mut db = NuScenes {
            root: dataroot.to_path_buf(),
            version: version.to_string(),
            scene: load_table(&dir, "scene")?,
            sample: load_table(&dir, "sample")?,
            sample_data: load_table(&dir, "sample_data")?,
            ego_pose: load_table(&dir, "ego_pose")?,
            calibrated_sensor: load_table(&dir, "calibrated_sensor")?,
            sensor: load_table(&dir, "sensor")?,
            log: load_table(&dir, "log")?,
            map,
            sample_annotation: load_table(&dir, "sample_annotation")?,
            instance: load_table(&dir, "instance")?,
            category: load_table(&dir, "category")?,
            attribute: load_table(&dir, "attribute")?,
            visibility: load_table(&dir, "visibility")?,
            idx: HashMap::new(),
            ego: Vec::new(),
            calib: Vec::new(),
            ann_rot: Vec::new(),
            ann_centre: Vec::new(),
            ann_size: Vec::new(),
            scene_samples: Vec::new(),
            scene_channels: Vec::new(),
            sample_anns: Vec::new(),
            sample_key: Vec::new(),
            sd_sensor: Vec::new(),
            radar_ids: BTreeMap::new(),
        };
        db.index()?;
        db.check_references()?;
        db.check_values()?;
        db.build_chains()?;
        Ok(db)
    }

    fn index(&mut self) -> Result<()> {
        let i = &mut self.idx;
        i.insert("scene", Index::build("scene", &self.scene, |r| &r.token)?);
        i.insert("sample", Index::build("sample", &self.sample, |r| &r.token)?);
        i.insert("sample_data", Index::build("sample_data", &self.sample_data, |r| &r.token)?);
        i.insert("ego_pose", Index::build("ego_pose", &self.ego_pose, |r| &r.token)?);
        i.insert("calibrated_sensor", Index::build("calibrated_sensor", &self.calibrated_sensor, |r| &r.token)?);
        i.insert("sensor", Index::build("sensor", &self.sensor, |r| &r.token)?);
        i.insert("log", Index::build("log", &self.log, |r| &r.token)?);
        i.insert("map", Index::build("map", &self.map, |r| &r.token)?);
        i.insert("sample_annotation", Index::build("sample_annotation", &self.sample_annotation, |r| &r.token)?);
        i.insert("instance", Index::build("instance", &self.instance, |r| &r.token)?);
        i.insert("category", Index::build("category", &self.category, |r| &r.token)?);
        i.insert("attribute", Index::build("attribute", &self.attribute, |r| &r.token)?);
        i.insert("visibility", Index::build("visibility", &self.visibility, |r| &r.token)?);
        Ok(())
    }

    /// The index of `token` in `table`, or `None`.
    pub fn lookup(&self, table: &str, token: &str) -> Option<usize> {
        self.idx.get(table).and_then(|i| i.get(token))
    }

    fn resolve(&self, table: &'static str, owner: &str, field: &'static str, token: &str, target: &'static str, optional: bool) -> Result<Option<usize>> {
        if optional && token.is_empty() {
            return Ok(None);
        }
        self.lookup(target, token).map(Some).ok_or_else(|| NuscError::DanglingToken { table, owner: owner.into(), field, token: token.into(), target })
    }

    fn check_references(&self) -> Result<()> {
        for r in &self.scene {
            self.resolve("scene", &r.token, "log_token", &r.log_token, "log", false)?;
            self.resolve("scene", &r.token, "first_sample_token", &r.first_sample_token, "sample", false)?;
            self.resolve("scene", &r.token, "last_sample_token", &r.last_sample_token, "sample", false)?;
        }
        for r in &self.sample {
            self.resolve("sample", &r.token, "scene_token", &r.scene_token, "scene", false)?;
            self.resolve("sample", &r.token, "prev", &r.prev, "sample", true)?;
            self.resolve("sample", &r.token, "next", &r.next, "sample", true)?;
        }
        for r in &self.sample_data {
            self.resolve("sample_data", &r.token, "sample_token", &r.sample_token, "sample", false)?;
            self.resolve("sample_data", &r.token, "ego_pose_token", &r.ego_pose_token, "ego_pose", false)?;
            self.resolve("sample_data", &r.token, "calibrated_sensor_token", &r.calibrated_sensor_token, "calibrated_sensor", false)?;
            self.resolve("sample_data", &r.token, "prev", &r.prev, "sample_data", true)?;
            self.resolve("sample_data", &r.token, "next", &r.next, "sample_data", true)?;
        }
        for r in &self.calibrated_sensor {
            self.resolve("calibrated_sensor", &r.token, "sensor_token", &r.sensor_token, "sensor", false)?;
        }
        for r in &self.sample_annotation {
            self.resolve("sample_annotation", &r.token, "sample_token", &r.sample_token, "sample", false)?;
            self.resolve("sample_annotation", &r.token, "instance_token", &r.instance_token, "instance", false)?;
            self.resolve("sample_annotation", &r.token, "visibility_token", &r.visibility_token, "visibility", true)?;
            for a in &r.attribute_tokens {
                self.resolve("sample_annotation", &r.token, "attribute_tokens", a, "attribute", false)?;
            }
            self.resolve("sample_annotation", &r.token, "prev", &r.prev, "sample_annotation", true)?;
            self.resolve("sample_annotation", &r.token, "next", &r.next, "sample_annotation", true)?;
        }
        for r in &self.instance {
            self.resolve("instance", &r.token, "category_token", &r.category_token, "category", false)?;
            self.resolve("instance", &r.token, "first_annotation_token", &r.first_annotation_token, "sample_annotation", false)?;
            self.resolve("instance", &r.token, "last_annotation_token", &r.last_annotation_token, "sample_annotation", false)?;
        }
        for r in &self.map {
            for l in &r.log_tokens {
                self.resolve("map", &r.token, "log_tokens", l, "log", false)?;
            }
        }
        Ok(())
    }

    fn check_values(&mut self) -> Result<()> {
        use geom::{checked_quaternion, checked_vec3};
        let mut ego = Vec::with_capacity(self.ego_pose.len());
        for r in &self.ego_pose {
            let q = checked_quaternion(&r.rotation, "ego_pose", &r.token, "rotation")?;
            ego.push(Rigid::from_quaternion(q, checked_vec3(&r.translation, "ego_pose", &r.token, "translation")?));
        }
        let mut calib = Vec::with_capacity(self.calibrated_sensor.len());
        for r in &self.calibrated_sensor {
            let q = checked_quaternion(&r.rotation, "calibrated_sensor", &r.token, "rotation")?;
            calib.push(Rigid::from_quaternion(q, checked_vec3(&r.translation, "calibrated_sensor", &r.token, "translation")?));
        }
        let (mut rot, mut centre, mut size) = (Vec::new(), Vec::new(), Vec::new());
        for r in &self.sample_annotation {
            rot.push(checked_quaternion(&r.rotation, "sample_annotation", &r.token, "rotation")?);
            centre.push(checked_vec3(&r.translation, "sample_annotation", &r.token, "translation")?);
            let s = checked_vec3(&r.size, "sample_annotation", &r.token, "size")?;
            if s.iter().any(|v| *v < 0.0) {
                return Err(NuscError::BadValue { table: "sample_annotation", token: r.token.clone(), field: "size", reason: format!("negative size {s:?}") });
            }
            size.push(s);
        }
        (self.ego, self.calib, self.ann_rot, self.ann_centre, self.ann_size) = (ego, calib, rot, centre, size);
        Ok(())
    }

    /// Follows a prev/next chain from `head`, checking the links and strictly increasing times.
    fn follow(&self, table: &'static str, chain: &str, head: usize, next: impl Fn(usize) -> Option<usize>, prev_of: impl Fn(usize) -> Option<usize>, time: impl Fn(usize) -> i64, token: impl Fn(usize) -> String, limit: usize) -> Result<Vec<usize>> {
        let mut out = vec![head];
        let mut cur = head;
        while let Some(n) = next(cur) {
            if out.len() > limit {
                return Err(NuscError::BrokenChain { table, token: token(n), reason: "the next links form a cycle".into() });
            }
            if prev_of(n) != Some(cur) {
                return Err(NuscError::BrokenChain { table, token: token(n), reason: format!("its prev is not {}, whose next it is", token(cur)) });
            }
            if time(n) <= time(cur) {
                return Err(NuscError::ChainOutOfOrder { table, chain: chain.into(), token: token(n), t_us: time(n), prev_token: token(cur), prev_t_us: time(cur) });
            }
            out.push(n);
            cur = n;
        }
        Ok(out)
    }

    fn build_chains(&mut self) -> Result<()> {
        let opt = |idx: &Index, t: &str| if t.is_empty() { None } else { idx.get(t) };
        // Samples per scene.
        let si = &self.idx["sample"];
        let mut scene_samples = Vec::with_capacity(self.scene.len());
        for (k, sc) in self.scene.iter().enumerate() {
            let head = si.get(&sc.first_sample_token).unwrap_or(0);
            let chain = self.follow("sample", &sc.name, head, |i| opt(si, &self.sample[i].next), |i| opt(si, &self.sample[i].prev), |i| self.sample[i].timestamp, |i| self.sample[i].token.clone(), self.sample.len())?;
            for &s in &chain {
                if self.sample[s].scene_token != sc.token {
                    return Err(NuscError::BrokenChain { table: "sample", token: self.sample[s].token.clone(), reason: format!("in the chain of scene {} but its scene_token is {}", sc.token, self.sample[s].scene_token) });
                }
            }
            if self.sample[*chain.last().unwrap_or(&head)].token != sc.last_sample_token {
                return Err(NuscError::BrokenChain { table: "scene", token: sc.token.clone(), reason: format!("the sample chain ends at {}, last_sample_token is {}", self.sample[*chain.last().unwrap_or(&head)].token, sc.last_sample_token) });
            }
            let _ = k;
            scene_samples.push(chain);
        }
        // sample_data chains per channel.
        let sdi = &self.idx["sample_data"];
        let (ci, sni) = (&self.idx["calibrated_sensor"], &self.idx["sensor"]);
        let sd_sensor: Vec<usize> = self.sample_data.iter().map(|r| sni.get(&self.calibrated_sensor[ci.get(&r.calibrated_sensor_token).unwrap_or(0)].sensor_token).unwrap_or(0)).collect();
        let mut visited = vec![false; self.sample_data.len()];
        let mut scene_channels: Vec<BTreeMap<String, Vec<usize>>> = vec![BTreeMap::new(); self.scene.len()];
        let scene_of_sample = |s: usize| self.idx["scene"].get(&self.sample[s].scene_token).unwrap_or(0);
        for (h, r) in self.sample_data.iter().enumerate() {
            if !r.prev.is_empty() {
                continue;
            }
            let channel = self.sensor[sd_sensor[h]].channel.clone();
            let chain = self.follow("sample_data", &channel, h, |i| opt(sdi, &self.sample_data[i].next), |i| opt(sdi, &self.sample_data[i].prev), |i| self.sample_data[i].timestamp, |i| self.sample_data[i].token.clone(), self.sample_data.len())?;
            for &i in &chain {
                visited[i] = true;
                if sd_sensor[i] != sd_sensor[h] {
                    return Err(NuscError::BrokenChain { table: "sample_data", token: self.sample_data[i].token.clone(), reason: format!("in the {channel} chain but from channel {}", self.sensor[sd_sensor[i]].channel) });
                }
                let s = si.get(&self.sample_data[i].sample_token).unwrap_or(0);
                scene_channels[scene_of_sample(s)].entry(channel.clone()).or_default().push(i);
            }
        }
        if let Some(i) = visited.iter().position(|v| !v) {
            return Err(NuscError::BrokenChain { table: "sample_data", token: self.sample_data[i].token.clone(), reason: "not reachable from any chain start (prev = \"\")".into() });
        }
        // Keyframes per sample.
        let mut sample_key: Vec<HashMap<String, usize>> = vec![HashMap::new(); self.sample.len()];
        for (i, r) in self.sample_data.iter().enumerate() {
            if r.is_key_frame {
                let s = si.get(&r.sample_token).unwrap_or(0);
                let ch = self.sensor[sd_sensor[i]].channel.clone();
                if let Some(other) = sample_key[s].insert(ch.clone(), i) {
                    return Err(NuscError::BrokenChain { table: "sample_data", token: r.token.clone(), reason: format!("a second {ch} keyframe of sample {} (the first is {})", r.sample_token, self.sample_data[other].token) });
                }
            }
        }
        // Annotations per sample, and the instance chains.
        let mut sample_anns = vec![Vec::new(); self.sample.len()];
        for (i, r) in self.sample_annotation.iter().enumerate() {
            sample_anns[si.get(&r.sample_token).unwrap_or(0)].push(i);
        }
        let ai = &self.idx["sample_annotation"];
        let ann_time = |i: usize| self.sample[si.get(&self.sample_annotation[i].sample_token).unwrap_or(0)].timestamp;
        for inst in &self.instance {
            let head = ai.get(&inst.first_annotation_token).unwrap_or(0);
            let chain = self.follow("sample_annotation", &inst.token, head, |i| opt(ai, &self.sample_annotation[i].next), |i| opt(ai, &self.sample_annotation[i].prev), ann_time, |i| self.sample_annotation[i].token.clone(), self.sample_annotation.len())?;
            if let Some(&bad) = chain.iter().find(|&&i| self.sample_annotation[i].instance_token != inst.token) {
                return Err(NuscError::BrokenChain { table: "sample_annotation", token: self.sample_annotation[bad].token.clone(), reason: format!("in the chain of instance {} but its instance_token differs", inst.token) });
            }
        }
        // Radar sensor ids.
        let mut radar_ids = BTreeMap::new();
        let mut extra: Vec<&str> = self.sensor.iter().filter(|s| s.modality == "radar" && !RADAR_CHANNELS.contains(&s.channel.as_str())).map(|s| s.channel.as_str()).collect();
        extra.sort();
        extra.dedup();
        for (k, c) in RADAR_CHANNELS.iter().enumerate() {
            radar_ids.insert(c.to_string(), k as u32);
        }
        for (k, c) in extra.iter().enumerate() {
            radar_ids.insert(c.to_string(), (RADAR_CHANNELS.len() + k) as u32);
        }
        self.scene_samples = scene_samples;
        self.scene_channels = scene_channels;
        self.sample_key = sample_key;
        self.sample_anns = sample_anns;
        self.sd_sensor = sd_sensor;
        self.radar_ids = radar_ids;
        Ok(())
    }

    /// The index of the scene named `name` (or with that token).
    pub fn scene_index(&self, name_or_token: &str) -> Option<usize> {
        self.scene.iter().position(|s| s.name == name_or_token || s.token == name_or_token)
    }

    /// The channel of a sample_data.
    pub fn channel_of(&self, sample_data: usize) -> &str {
        &self.sensor[self.sd_sensor[sample_data]].channel
    }

    /// The modality (`lidar`, `radar`, `camera`) of a sample_data.
    pub fn modality_of(&self, sample_data: usize) -> &str {
        &self.sensor[self.sd_sensor[sample_data]].modality
    }

    /// Scene `k`'s sample_data per channel, each in time order.
    pub fn scene_channels(&self, scene: usize) -> &BTreeMap<String, Vec<usize>> {
        &self.scene_channels[scene]
    }

    /// Scene `k`'s samples in time order.
    pub fn scene_samples(&self, scene: usize) -> &[usize] {
        &self.scene_samples[scene]
    }

    /// Sample `s`'s annotations (table order).
    pub fn sample_annotations(&self, sample: usize) -> &[usize] {
        &self.sample_anns[sample]
    }

    /// Ego → global of an ego_pose record.
    pub fn ego_to_global(&self, ego_pose: usize) -> Rigid {
        self.ego[ego_pose]
    }

    /// Ego → global at a sample_data.
    pub fn sample_data_pose(&self, sample_data: usize) -> Rigid {
        self.ego[self.lookup("ego_pose", &self.sample_data[sample_data].ego_pose_token).unwrap_or(0)]
    }

    /// Sensor → ego of a sample_data.
    pub fn sample_data_calibration(&self, sample_data: usize) -> Rigid {
        self.calib[self.lookup("calibrated_sensor", &self.sample_data[sample_data].calibrated_sensor_token).unwrap_or(0)]
    }

    /// The data file of a sample_data.
    pub fn sample_data_path(&self, sample_data: usize) -> PathBuf {
        self.root.join(&self.sample_data[sample_data].filename)
    }

    /// The category name of an annotation.
    pub fn annotation_category(&self, ann: usize) -> &str {
        let inst = &self.instance[self.lookup("instance", &self.sample_annotation[ann].instance_token).unwrap_or(0)];
        &self.category[self.lookup("category", &inst.category_token).unwrap_or(0)].name
    }

    /// The map record of a log, if any.
    pub fn map_of_log(&self, log_token: &str) -> Option<&MapRec> {
        self.map.iter().find(|m| m.log_tokens.iter().any(|l| l == log_token))
    }

    /// Loads the basemap PNG of map record `map_token`.
    pub fn load_basemap(&self, map_token: &str) -> Result<map::BaseMap> {
        let m = self.lookup("map", map_token).map(|i| &self.map[i]).ok_or_else(|| NuscError::Invalid(format!("no map {map_token}")))?;
        map::BaseMap::read(&self.root.join(&m.filename), "map", &m.token)
    }

    /// The runtime's map raster for a scene at `mpp` m/px: the square around its ego path
    /// (plus `margin` m) cut from its log's basemap; `None` when the dataset has no map for the
    /// log (the runtime then runs with `map_present = false`).
    pub fn scene_map(&self, stream: &SceneStream, margin: f64, mpp: f64) -> Result<Option<crate::sim::scene::MapData>> {
        let Some(tok) = &stream.map_token else { return Ok(None) };
        if stream.frames.is_empty() {
            return Ok(None);
        }
        let bm = self.load_basemap(tok)?;
        let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for f in &stream.frames {
            let p = f.ego_to_global.t;
            (x0, y0, x1, y1) = (x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1]));
        }
        let half = 0.5 * (x1 - x0).max(y1 - y0) + margin;
        let centrelines = match self.load_expansion(&stream.location)? {
            Some(e) => e.centrelines(expansion::RESOLUTION_M),
            None => Vec::new(),
        };
        Ok(Some(bm.to_map_data([0.5 * (x0 + x1), 0.5 * (y0 + y1)], half, mpp, &centrelines)))
    }

    /// The map expansion of a location (`maps/expansion/<location>.json`), if the dataset has one.
    pub fn load_expansion(&self, location: &str) -> Result<Option<expansion::Expansion>> {
        if location.is_empty() || location.contains(['/', '\\']) || location.starts_with('.') {
            return Ok(None);
        }
        let path = self.root.join("maps").join("expansion").join(format!("{location}.json"));
        if !path.exists() {
            return Ok(None);
        }
        expansion::Expansion::read(&path).map(Some)
    }

    fn frame(&self, i: usize) -> Option<SensorFrame> {
        let r = &self.sample_data[i];
        let s = &self.sensor[self.sd_sensor[i]];
        let kind = match s.modality.as_str() {
            "lidar" => SensorKind::Lidar,
            "radar" => SensorKind::Radar(*self.radar_ids.get(&s.channel)?),
            _ => return None,
        };
        Some(SensorFrame {
            token: r.token.clone(),
            channel: s.channel.clone(),
            kind,
            t_us: r.timestamp,
            is_key_frame: r.is_key_frame,
            sample_token: r.sample_token.clone(),
            sensor_to_ego: self.sample_data_calibration(i),
            ego_to_global: self.sample_data_pose(i),
            path: self.sample_data_path(i),
        })
    }

    /// The sensor frame of a sample_data token (lidar or radar only).
    pub fn sensor_frame(&self, sample_data_token: &str) -> Result<SensorFrame> {
        let i = self.lookup("sample_data", sample_data_token).ok_or_else(|| NuscError::Invalid(format!("no sample_data {sample_data_token}")))?;
        self.frame(i).ok_or_else(|| NuscError::Invalid(format!("sample_data {sample_data_token} is not a lidar or radar frame")))
    }

    /// Opens every lidar and radar file of a stream and checks it (lidar size a multiple of
    /// 20 bytes, radar header and length), without keeping the points: the first bad file's
    /// error, so that a caller can skip the scene (`--skip-bad`) before replaying it.
    pub fn check_files(&self, stream: &SceneStream) -> Result<()> {
        for f in &stream.frames {
            match f.kind {
                SensorKind::Lidar => {
                    let len = std::fs::metadata(&f.path).map_err(|e| NuscError::io(&f.path, e, "sample_data", &f.token))?.len() as usize;
                    if len % pcd::LIDAR_POINT_BYTES != 0 {
                        return Err(NuscError::TruncatedLidar { path: f.path.clone(), len });
                    }
                }
                SensorKind::Radar(_) => {
                    self.read_radar(f, &RadarFilter::none())?;
                }
            }
        }
        Ok(())
    }

    /// Reads a lidar frame's `.pcd.bin`: x, y, z, intensity, ring in the sensor frame.
    pub fn read_lidar(&self, f: &SensorFrame) -> Result<Vec<[f32; 5]>> {
        let b = pcd::read_file(&f.path, "sample_data", &f.token)?;
        pcd::parse_lidar_bin(&b, &f.path)
    }

    /// Reads a radar frame's `.pcd`, keeping the points `filter` passes.
    pub fn read_radar(&self, f: &SensorFrame, filter: &RadarFilter) -> Result<Vec<RadarPoint>> {
        let b = pcd::read_file(&f.path, "sample_data", &f.token)?;
        Ok(pcd::parse_radar_pcd(&b, &f.path)?.into_iter().filter(|p| filter.keeps(p)).collect())
    }

    fn ann_time(&self, a: usize) -> i64 {
        self.sample[self.lookup("sample", &self.sample_annotation[a].sample_token).unwrap_or(0)].timestamp
    }

    fn ann_next(&self, a: usize) -> Option<usize> {
        let n = &self.sample_annotation[a].next;
        if n.is_empty() { None } else { self.lookup("sample_annotation", n) }
    }

    fn ann_prev(&self, a: usize) -> Option<usize> {
        let n = &self.sample_annotation[a].prev;
        if n.is_empty() { None } else { self.lookup("sample_annotation", n) }
    }

    /// Future centres (global x, y) of annotation `a` at `t + k·step` by linear interpolation
    /// between the instance's bracketing later annotations.
    pub fn annotation_future(&self, a: usize, spec: &FutureSpec) -> Vec<Option<[f64; 2]>> {
        let t0 = self.ann_time(a);
        let mut pts = vec![(t0, self.ann_centre[a])];
        let horizon = t0 + ((spec.steps as f64 * spec.step_s + spec.max_gap_s) * 1e6) as i64;
        let mut cur = a;
        while let Some(n) = self.ann_next(cur) {
            pts.push((self.ann_time(n), self.ann_centre[n]));
            if self.ann_time(n) > horizon {
                break;
            }
            cur = n;
        }
        let max_gap = (spec.max_gap_s * 1e6).round() as i64;
        (1..=spec.steps)
            .map(|k| {
                let tau = t0 + (k as f64 * spec.step_s * 1e6).round() as i64;
                pts.windows(2).find(|w| w[0].0 <= tau && tau <= w[1].0).and_then(|w| {
                    let ((ta, pa), (tb, pb)) = (w[0], w[1]);
                    if tb - ta > max_gap {
                        return None;
                    }
                    let s = (tau - ta) as f64 / (tb - ta) as f64;
                    Some([pa[0] + (pb[0] - pa[0]) * s, pa[1] + (pb[1] - pa[1]) * s])
                })
            })
            .collect()
    }

    /// The devkit's `box_velocity` (max_time_diff 1.5 s) of annotation `a`: global x, y velocity.
    pub fn annotation_velocity(&self, a: usize) -> Option<[f64; 2]> {
        let (p, n) = (self.ann_prev(a), self.ann_next(a));
        let (first, last) = match (p, n) {
            (None, None) => return None,
            (Some(p), Some(n)) => (p, n),
            (Some(p), None) => (p, a),
            (None, Some(n)) => (a, n),
        };
        let dt = (self.ann_time(last) - self.ann_time(first)) as f64 * 1e-6;
        let limit = if p.is_some() && n.is_some() { 3.0 } else { 1.5 };
        if dt <= 0.0 || dt > limit {
            return None;
        }
        let (c0, c1) = (self.ann_centre[first], self.ann_centre[last]);
        Some([(c1[0] - c0[0]) / dt, (c1[1] - c0[1]) / dt])
    }

    fn ann_yaw(&self, a: usize) -> f64 {
        Rigid::from_quaternion(self.ann_rot[a], [0.0; 3]).yaw()
    }

    fn accel_and_yaw_rate(&self, a: usize) -> (f64, f64) {
        let (Some(p), Some(n)) = (self.ann_prev(a), self.ann_next(a)) else { return (0.0, 0.0) };
        let dt = (self.ann_time(n) - self.ann_time(p)) as f64 * 1e-6;
        if dt <= 0.0 {
            return (0.0, 0.0);
        }
        let yaw = self.ann_yaw(a);
        let along = |v: Option<[f64; 2]>| v.map(|v| v[0] * yaw.cos() + v[1] * yaw.sin());
        let accel = match (along(self.annotation_velocity(p)), along(self.annotation_velocity(n))) {
            (Some(a0), Some(a1)) => (a1 - a0) / dt,
            _ => 0.0,
        };
        let mut dy = self.ann_yaw(n) - self.ann_yaw(p);
        dy = (dy + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        (accel, dy / dt)
    }

    /// Scene `k` as a sensor stream with its keyframes (futures per `spec`).
    pub fn scene_stream(&self, k: usize, spec: &FutureSpec) -> Result<SceneStream> {
        let sc = self.scene.get(k).ok_or_else(|| NuscError::Invalid(format!("no scene {k} (the dataset has {})", self.scene.len())))?;
        let log = &self.log[self.lookup("log", &sc.log_token).unwrap_or(0)];
        let mut frames: Vec<SensorFrame> = self.scene_channels[k].values().flatten().filter_map(|&i| self.frame(i)).collect();
        let rank = |f: &SensorFrame| match f.kind {
            SensorKind::Lidar => 0,
            SensorKind::Radar(id) => 1 + id,
        };
        frames.sort_by(|a, b| (a.t_us, rank(a), &a.channel).cmp(&(b.t_us, rank(b), &b.channel)));
        let mut keyframes = Vec::new();
        for &s in &self.scene_samples[k] {
            let sm = &self.sample[s];
            let &li = self.sample_key[s].get(LIDAR_CHANNEL).ok_or_else(|| NuscError::Invalid(format!("sample {} has no {LIDAR_CHANNEL} keyframe", sm.token)))?;
            let ego = self.sample_data_pose(li);
            let g2e = ego.inverse();
            let boxes = self.sample_anns[s]
                .iter()
                .map(|&a| {
                    let r = &self.sample_annotation[a];
                    let category = self.annotation_category(a).to_string();
                    let rot = Rigid::from_quaternion(self.ann_rot[a], self.ann_centre[a]);
                    let in_ego = g2e.compose(&rot);
                    let future_global = self.annotation_future(a, spec);
                    let future_ego = future_global.iter().map(|f| f.map(|p| {
                        let q = g2e.apply([p[0], p[1], self.ann_centre[a][2]]);
                        [q[0], q[1]]
                    })).collect();
                    let (accel, yaw_rate) = self.accel_and_yaw_rate(a);
                    BoxLabel {
                        annotation_token: r.token.clone(),
                        instance_token: r.instance_token.clone(),
                        instance_index: self.lookup("instance", &r.instance_token).unwrap_or(0) as u32,
                        vehicle: VehicleClass::from_category(&category),
                        category,
                        centre_global: self.ann_centre[a],
                        rotation_global: self.ann_rot[a],
                        size_wlh: self.ann_size[a],
                        centre_ego: in_ego.t,
                        yaw_ego: in_ego.yaw(),
                        yaw_global: rot.yaw(),
                        num_lidar_pts: r.num_lidar_pts,
                        num_radar_pts: r.num_radar_pts,
                        attributes: r.attribute_tokens.iter().filter_map(|t| self.lookup("attribute", t)).map(|i| self.attribute[i].name.clone()).collect(),
                        visibility: r.visibility_token.clone(),
                        future_global,
                        future_ego,
                        velocity_global: self.annotation_velocity(a),
                        accel,
                        yaw_rate,
                    }
                })
                .collect();
            keyframes.push(Keyframe { sample_token: sm.token.clone(), t_us: sm.timestamp, lidar_token: self.sample_data[li].token.clone(), lidar_t_us: self.sample_data[li].timestamp, ego_to_global: ego, boxes });
        }
        Ok(SceneStream {
            token: sc.token.clone(),
            name: sc.name.clone(),
            description: sc.description.clone(),
            log_token: sc.log_token.clone(),
            location: log.location.clone(),
            map_token: self.map_of_log(&sc.log_token).map(|m| m.token.clone()),
            frames,
            keyframes,
        })
    }
}

#[cfg(test)]
mod tests;
