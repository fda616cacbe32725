//! `liranet dataset stats` and `liranet dataset dump`: what the reader sees, as JSON.

use std::collections::BTreeMap;

use serde_json::{json, Value};

use super::error::{NuscError, Result};
use super::pcd::{self, RadarFilter, LIDAR_POINT_BYTES};
use super::{FutureSpec, NuScenes, SensorKind};

fn lidar_count(db: &NuScenes, sd: usize) -> Result<u64> {
    let path = db.sample_data_path(sd);
    let len = std::fs::metadata(&path).map_err(|e| NuscError::io(&path, e, "sample_data", &db.sample_data[sd].token))?.len() as usize;
    if len % LIDAR_POINT_BYTES != 0 {
        return Err(NuscError::TruncatedLidar { path, len });
    }
    Ok((len / LIDAR_POINT_BYTES) as u64)
}

fn radar_counts(db: &NuScenes, sd: usize) -> Result<(u64, u64)> {
    let path = db.sample_data_path(sd);
    let b = pcd::read_file(&path, "sample_data", &db.sample_data[sd].token)?;
    let pts = pcd::parse_radar_pcd(&b, &path)?;
    let f = RadarFilter::devkit_default();
    Ok((pts.len() as u64, pts.iter().filter(|p| f.keeps(p)).count() as u64))
}

/// The summary `liranet dataset stats` prints: `scenes`, `samples`, `annotations`,
/// `vehicle_annotations` (the paper's vehicle class), `instances`, `sample_data` (per channel,
/// keyframes and sweeps), `keyframes` (per channel), `radar_points` (per radar channel, summed
/// over its sample_data: `all` and `default_filtered`, the devkit's default filters),
/// `lidar_points` (LIDAR_TOP summed), `logs`, `maps`, `map_present`.
pub fn stats(db: &NuScenes) -> Result<Value> {
    let mut sd_count: BTreeMap<String, u64> = BTreeMap::new();
    let mut key_count: BTreeMap<String, u64> = BTreeMap::new();
    let mut radar: BTreeMap<String, (u64, u64)> = BTreeMap::new();
    let mut lidar = 0u64;
    for (i, r) in db.sample_data.iter().enumerate() {
        let ch = db.channel_of(i).to_string();
        *sd_count.entry(ch.clone()).or_default() += 1;
        if r.is_key_frame {
            *key_count.entry(ch.clone()).or_default() += 1;
        }
        match db.modality_of(i) {
            "radar" => {
                let (a, f) = radar_counts(db, i)?;
                let e = radar.entry(ch).or_default();
                e.0 += a;
                e.1 += f;
            }
            "lidar" if ch == super::tables::LIDAR_CHANNEL => lidar += lidar_count(db, i)?,
            _ => {}
        }
    }
    let vehicles = (0..db.sample_annotation.len()).filter(|&a| super::VehicleClass::from_category(db.annotation_category(a)).is_some()).count();
    let radar_json: BTreeMap<String, Value> = radar.into_iter().map(|(k, (a, f))| (k, json!({"all": a, "default_filtered": f}))).collect();
    Ok(json!({
        "version": db.version,
        "scenes": db.scene.len(),
        "samples": db.sample.len(),
        "annotations": db.sample_annotation.len(),
        "vehicle_annotations": vehicles,
        "instances": db.instance.len(),
        "sample_data": sd_count,
        "keyframes": key_count,
        "radar_points": radar_json,
        "lidar_points": lidar,
        "logs": db.log.len(),
        "maps": db.map.len(),
        "map_present": !db.map.is_empty(),
    }))
}

/// Everything `scripts/nuscenes_devkit_check.py` compares with the devkit: row counts per
/// table, sample_data per channel, per lidar/radar file its point counts (lidar; radar with the
/// default filters and with none), the column sums of all its points and its ego pose, and per keyframe its LIDAR_TOP ego pose and every
/// vehicle box in that ego frame (centre, size w l h, yaw) with its future (global x, y).
pub fn dump(db: &NuScenes) -> Result<Value> {
    let tables = json!({
        "scene": db.scene.len(), "sample": db.sample.len(), "sample_data": db.sample_data.len(), "ego_pose": db.ego_pose.len(),
        "calibrated_sensor": db.calibrated_sensor.len(), "sensor": db.sensor.len(), "log": db.log.len(), "map": db.map.len(),
        "sample_annotation": db.sample_annotation.len(), "instance": db.instance.len(), "category": db.category.len(),
        "attribute": db.attribute.len(), "visibility": db.visibility.len(),
    });
    let mut per_channel: BTreeMap<String, u64> = BTreeMap::new();
    for i in 0..db.sample_data.len() {
        *per_channel.entry(db.channel_of(i).to_string()).or_default() += 1;
    }
    let spec = FutureSpec::default();
    let mut files = Vec::new();
    let mut keyframes = Vec::new();
    for k in 0..db.scene.len() {
        let st = db.scene_stream(k, &spec)?;
        for f in &st.frames {
            let sd = db.lookup("sample_data", &f.token).unwrap_or(0);
            let pose = json!({"translation": f.ego_to_global.t, "rotation": super::geom::matrix_to_quaternion(&f.ego_to_global.r)});
            // Column sums (f64) of every point, so the devkit check compares values, not only counts.
            let (counts, sums) = match f.kind {
                SensorKind::Lidar => {
                    let pts = db.read_lidar(f)?;
                    let sums: Vec<f64> = (0..4).map(|c| pts.iter().map(|p| p[c] as f64).sum()).collect();
                    (json!({"points": pts.len()}), json!({"x y z intensity": sums}))
                }
                SensorKind::Radar(_) => {
                    let (a, d) = radar_counts(db, sd)?;
                    let pts = db.read_radar(f, &RadarFilter::none())?;
                    let col = |g: fn(&super::RadarPoint) -> f32| pts.iter().map(|p| g(p) as f64).sum::<f64>();
                    let sums = [col(|p| p.x), col(|p| p.y), col(|p| p.z), col(|p| p.rcs), col(|p| p.vx), col(|p| p.vy), col(|p| p.vx_comp), col(|p| p.vy_comp)];
                    (json!({"all": a, "default_filtered": d}), json!({"x y z rcs vx vy vx_comp vy_comp": sums}))
                }
            };
            files.push(json!({"token": f.token, "channel": f.channel, "filename": db.sample_data[sd].filename, "timestamp": f.t_us, "is_key_frame": f.is_key_frame, "counts": counts, "sums": sums, "ego_pose": pose}));
        }
        for kf in &st.keyframes {
            let vehicles: Vec<Value> = kf
                .vehicles()
                .map(|b| json!({"annotation_token": b.annotation_token, "instance_token": b.instance_token, "category": b.category, "centre_ego": b.centre_ego, "size_wlh": b.size_wlh, "yaw_ego": b.yaw_ego, "future_global": b.future_global, "num_lidar_pts": b.num_lidar_pts}))
                .collect();
            keyframes.push(json!({
                "scene": st.name, "sample_token": kf.sample_token, "timestamp": kf.t_us, "lidar_token": kf.lidar_token,
                "ego_pose": {"translation": kf.ego_to_global.t, "rotation": super::geom::matrix_to_quaternion(&kf.ego_to_global.r)},
                "vehicles": vehicles,
            }));
        }
    }
    // Map expansions of the logs' locations: every lane discretised as the reader does it.
    let mut expansions = serde_json::Map::new();
    for log in &db.log {
        if let Some(e) = db.load_expansion(&log.location)? {
            let lanes: serde_json::Map<String, Value> = e.lanes.iter().map(|(t, l)| (t.clone(), json!(super::expansion::discretize_lane(l, super::expansion::RESOLUTION_M)))).collect();
            expansions.insert(log.location.clone(), json!({"version": e.version, "resolution_m": super::expansion::RESOLUTION_M, "lanes": lanes}));
        }
    }
    Ok(json!({"version": db.version, "tables": tables, "sample_data_per_channel": per_channel, "files": files, "keyframes": keyframes, "future": {"step_s": spec.step_s, "steps": spec.steps}, "map_expansion": expansions}))
}
