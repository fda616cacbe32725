//! The 13 JSON tables of a nuScenes version folder (`DIR/VERSION/<table>.json`), with serde.
//! Fields the schema defines and this project does not use are kept where cheap; unknown fields
//! (as in derived schemas such as TIER IV's T4) are ignored.

use serde::{Deserialize, Serialize};

/// `scene.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneRec {
    /// Token.
    pub token: String,
    /// Log it was recorded in.
    pub log_token: String,
    /// Number of keyframes.
    pub nbr_samples: u32,
    /// First keyframe.
    pub first_sample_token: String,
    /// Last keyframe.
    pub last_sample_token: String,
    /// Name (`scene-0061`).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// `sample.json`: a keyframe (2 Hz).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRec {
    /// Token.
    pub token: String,
    /// µs.
    pub timestamp: i64,
    /// Previous keyframe of the scene, or "".
    pub prev: String,
    /// Next keyframe of the scene, or "".
    pub next: String,
    /// Scene.
    pub scene_token: String,
}

/// `sample_data.json`: one sensor frame (keyframe or sweep).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleDataRec {
    /// Token.
    pub token: String,
    /// The keyframe it belongs to.
    pub sample_token: String,
    /// Ego pose at this frame's timestamp.
    pub ego_pose_token: String,
    /// Calibration of the sensor.
    pub calibrated_sensor_token: String,
    /// µs.
    pub timestamp: i64,
    /// `pcd`, `jpg`, …
    pub fileformat: String,
    /// Whether this is the channel's frame of its sample.
    pub is_key_frame: bool,
    /// Image height (0 for point clouds).
    #[serde(default)]
    pub height: u32,
    /// Image width (0 for point clouds).
    #[serde(default)]
    pub width: u32,
    /// Path relative to the dataroot.
    pub filename: String,
    /// Previous frame of the channel, or "".
    pub prev: String,
    /// Next frame of the channel, or "".
    pub next: String,
}

/// `ego_pose.json`: ego → global.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EgoPoseRec {
    /// Token.
    pub token: String,
    /// µs.
    pub timestamp: i64,
    /// w, x, y, z.
    pub rotation: Vec<f64>,
    /// m.
    pub translation: Vec<f64>,
}

/// `calibrated_sensor.json`: sensor → ego.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibratedSensorRec {
    /// Token.
    pub token: String,
    /// Sensor.
    pub sensor_token: String,
    /// m.
    pub translation: Vec<f64>,
    /// w, x, y, z.
    pub rotation: Vec<f64>,
    /// 3×3 for cameras, `[]` otherwise.
    #[serde(default)]
    pub camera_intrinsic: Vec<Vec<f64>>,
}

/// `sensor.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorRec {
    /// Token.
    pub token: String,
    /// `LIDAR_TOP`, `RADAR_FRONT`, …
    pub channel: String,
    /// `lidar`, `radar`, `camera`.
    pub modality: String,
}

/// `log.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogRec {
    /// Token.
    pub token: String,
    /// Log file name.
    #[serde(default)]
    pub logfile: String,
    /// Vehicle name.
    #[serde(default)]
    pub vehicle: String,
    /// `YYYY-MM-DD`.
    #[serde(default)]
    pub date_captured: String,
    /// `boston-seaport`, …
    #[serde(default)]
    pub location: String,
}

/// `map.json`: one basemap (semantic prior PNG) and the logs recorded on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapRec {
    /// Token.
    pub token: String,
    /// Logs on this map.
    pub log_tokens: Vec<String>,
    /// `semantic_prior`.
    #[serde(default)]
    pub category: String,
    /// PNG path relative to the dataroot.
    pub filename: String,
}

/// `sample_annotation.json`: one box at one keyframe (global frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleAnnotationRec {
    /// Token.
    pub token: String,
    /// Keyframe.
    pub sample_token: String,
    /// Object.
    pub instance_token: String,
    /// Visibility bin ("" allowed).
    #[serde(default)]
    pub visibility_token: String,
    /// Attributes.
    #[serde(default)]
    pub attribute_tokens: Vec<String>,
    /// Box centre, global, m.
    pub translation: Vec<f64>,
    /// Width, length, height, m (nuScenes order).
    pub size: Vec<f64>,
    /// w, x, y, z (box → global).
    pub rotation: Vec<f64>,
    /// Previous annotation of the instance, or "".
    pub prev: String,
    /// Next annotation of the instance, or "".
    pub next: String,
    /// Lidar points inside the box.
    #[serde(default)]
    pub num_lidar_pts: i64,
    /// Radar points inside the box.
    #[serde(default)]
    pub num_radar_pts: i64,
}

/// `instance.json`: one tracked object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstanceRec {
    /// Token.
    pub token: String,
    /// Category.
    pub category_token: String,
    /// Number of annotations.
    pub nbr_annotations: u32,
    /// First annotation.
    pub first_annotation_token: String,
    /// Last annotation.
    pub last_annotation_token: String,
}

/// `category.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CategoryRec {
    /// Token.
    pub token: String,
    /// `vehicle.car`, …
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// `attribute.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttributeRec {
    /// Token.
    pub token: String,
    /// `vehicle.moving`, …
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// `visibility.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VisibilityRec {
    /// Token (`1` … `4`).
    pub token: String,
    /// `v0-40`, …
    pub level: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// The table names, in the order the exporter writes them.
pub const TABLES: [&str; 13] = [
    "attribute",
    "calibrated_sensor",
    "category",
    "ego_pose",
    "instance",
    "log",
    "map",
    "sample",
    "sample_annotation",
    "sample_data",
    "scene",
    "sensor",
    "visibility",
];

/// The radar channels in the simulator's sensor order (`sim::sensors::default_radars`: front,
/// front-left, front-right, rear-left, rear-right); the index is the runtime's radar sensor id.
pub const RADAR_CHANNELS: [&str; 5] = ["RADAR_FRONT", "RADAR_FRONT_LEFT", "RADAR_FRONT_RIGHT", "RADAR_BACK_LEFT", "RADAR_BACK_RIGHT"];
/// The lidar channel.
pub const LIDAR_CHANNEL: &str = "LIDAR_TOP";

/// The nuScenes v1.0 categories (23), as the exporter writes them.
pub const CATEGORIES: [&str; 23] = [
    "animal",
    "human.pedestrian.adult",
    "human.pedestrian.child",
    "human.pedestrian.construction_worker",
    "human.pedestrian.personal_mobility",
    "human.pedestrian.police_officer",
    "human.pedestrian.stroller",
    "human.pedestrian.wheelchair",
    "movable_object.barrier",
    "movable_object.debris",
    "movable_object.pushable_pullable",
    "movable_object.trafficcone",
    "static_object.bicycle_rack",
    "vehicle.bicycle",
    "vehicle.bus.bendy",
    "vehicle.bus.rigid",
    "vehicle.car",
    "vehicle.construction",
    "vehicle.emergency.ambulance",
    "vehicle.emergency.police",
    "vehicle.motorcycle",
    "vehicle.trailer",
    "vehicle.truck",
];

/// The nuScenes v1.0 attributes (8).
pub const ATTRIBUTES: [&str; 8] = [
    "cycle.with_rider",
    "cycle.without_rider",
    "pedestrian.moving",
    "pedestrian.sitting_lying_down",
    "pedestrian.standing",
    "vehicle.moving",
    "vehicle.parked",
    "vehicle.stopped",
];

/// The nuScenes visibility bins: (token, level, description).
pub const VISIBILITIES: [(&str, &str, &str); 4] = [
    ("1", "v0-40", "visibility of whole object is between 0 and 40%"),
    ("2", "v40-60", "visibility of whole object is between 40 and 60%"),
    ("3", "v60-80", "visibility of whole object is between 60 and 80%"),
    ("4", "v80-100", "visibility of whole object is between 80 and 100%"),
];
