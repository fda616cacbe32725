//! Model weights: safetensors files written through burn-store, whose metadata carries a format
//! version, the runtime config the model was trained for and the network config. Loading refuses
//! — with a message saying what differs, never a panic, never a partial load taken as success — a
//! file whose format, config, tensor names, shapes or dtypes do not match.

use burn::prelude::*;
use burn::store::{ModuleSnapshot, SafetensorsStore};

use crate::config::Config as RuntimeConfig;
use crate::error::{Error, Result};

use super::network::{LiRaNet, LiRaNetConfig};

/// Weights file format version (metadata key `liranet.format_version`).
pub const WEIGHTS_FORMAT_VERSION: u32 = 1;

impl LiRaNetConfig {
    /// The network shape a runtime config implies (input channels, radar on/off, waypoints).
    pub fn for_runtime(cfg: &RuntimeConfig) -> Self {
        let d = cfg.dims();
        let radar = if cfg.radar.enabled { cfg.radar.sweeps } else { 0 };
        LiRaNetConfig::new(cfg.lidar.sweeps * d.z_bins, cfg.map.channels, radar).with_waypoints(cfg.waypoints())
    }
}

/// The part of a runtime config a trained model depends on (grids, history, association,
/// prediction), as JSON; buffer limits, device, CPU engine, recorder settings, detection
/// threshold and name may differ freely.
fn model_relevant(cfg: &RuntimeConfig) -> serde_json::Value {
    let mut v = serde_json::to_value(cfg).expect("config serialises");
    for k in ["name", "device", "cpu_engine", "buffer", "detection", "recording"] {
        v.as_object_mut().unwrap().remove(k);
    }
    for (section, keys) in [
        ("lidar", &["max_points_per_sweep", "skip_non_finite"][..]),
        ("radar", &["max_points_per_frame", "max_points_per_sweep", "stale_after_s"][..]),
        ("map", &["max_pixels"][..]),
    ] {
        for k in keys {
            v[section].as_object_mut().unwrap().remove(*k);
        }
    }
    // A model without radar never reads the radar grid, graph or history: with `enabled`
    // false on both sides, those fields do not make two configs different.
    if v["radar"]["enabled"] == serde_json::Value::Bool(false) {
        v["radar"].as_object_mut().unwrap().retain(|k, _| k == "enabled");
    }
    v
}

fn differences(a: &serde_json::Value, b: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            for (k, va) in x {
                let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                match y.get(k) {
                    Some(vb) => differences(va, vb, &p, out),
                    None => out.push(format!("{p} (missing in the context config)")),
                }
            }
        }
        _ if a != b => out.push(format!("{path}: weights {a}, context {b}")),
        _ => {}
    }
}

/// Saves `net` with its configs in the metadata.
pub fn save(net: &LiRaNet, net_cfg: &LiRaNetConfig, cfg: &RuntimeConfig, path: &std::path::Path) -> Result<()> {
    let mut store = SafetensorsStore::from_file(path)
        .metadata("liranet.format_version", WEIGHTS_FORMAT_VERSION.to_string())
        .metadata("liranet.config", serde_json::to_string(cfg).expect("config serialises"))
        .metadata("liranet.network", serde_json::to_string(net_cfg).map_err(|e| Error::Internal(e.to_string()))?)
        .overwrite(true);
    net.save_into(&mut store).map_err(|e| Error::Weights(format!("cannot write {}: {e}", path.display())))
}

/// Loads weights for a context with config `cfg` onto `device`.
pub fn load(path: &std::path::Path, cfg: &RuntimeConfig, device: &Device) -> Result<(LiRaNet, LiRaNetConfig)> {
    let bytes = std::fs::read(path).map_err(|e| Error::Weights(format!("cannot read weights file {}: {e}", path.display())))?;
    load_bytes(bytes, &path.display().to_string(), cfg, device)
}

/// Largest JSON header accepted, bytes (safetensors' own limit).
const MAX_HEADER_BYTES: u64 = 100 << 20;

/// Checks the safetensors container before anything reads it, each fault with its own message:
/// a file too short for the header length, a header length of 0 or beyond the limit, a header
/// cut off by the end of the file, a header that is not JSON, a tensor entry without dtype,
/// shape or offsets, a tensor of another dtype than F32, a tensor whose bytes lie past the end
/// of the file, offsets that do not hold the shape, and any NaN or infinite value.
fn check_container(bytes: &[u8], what: &str) -> Result<()> {
    let bad = |m: String| Error::Weights(format!("{what}: {m}"));
    if bytes.len() < 8 {
        return Err(bad(format!("truncated file: {} bytes, a safetensors file starts with an 8-byte header length", bytes.len())));
    }
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap());
    let after = (bytes.len() - 8) as u64;
    if n < 2 || n > MAX_HEADER_BYTES {
        return Err(bad(format!("bad header length {n}: a safetensors JSON header has 2 to {MAX_HEADER_BYTES} bytes")));
    }
    if n > after {
        return Err(bad(format!("truncated file: the header length says {n} bytes of JSON header, only {after} bytes follow it")));
    }
    let n = n as usize;
    let header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + n]).map_err(|e| bad(format!("bad header: the {n}-byte header is not valid JSON ({e})")))?;
    let obj = header.as_object().ok_or_else(|| bad("bad header: not a JSON object".into()))?;
    let data = &bytes[8 + n..];
    for (name, t) in obj.iter().filter(|(k, _)| k.as_str() != "__metadata__") {
        let dtype = t.get("dtype").and_then(|d| d.as_str()).ok_or_else(|| bad(format!("bad header: tensor {name} has no dtype")))?;
        let shape: Option<Vec<u64>> = t.get("shape").and_then(|s| s.as_array()).and_then(|a| a.iter().map(|d| d.as_u64()).collect());
        let shape = shape.ok_or_else(|| bad(format!("bad header: tensor {name} has no valid shape")))?;
        let offs: Option<Vec<u64>> = t.get("data_offsets").and_then(|s| s.as_array()).and_then(|a| a.iter().map(|d| d.as_u64()).collect());
        let [a, b] = offs.as_deref().and_then(|o| <[u64; 2]>::try_from(o).ok()).ok_or_else(|| bad(format!("bad header: tensor {name} has no valid data_offsets")))?;
        if dtype != "F32" {
            return Err(bad(format!("wrong dtype: tensor {name} is {dtype}, liranet weights are F32")));
        }
        if b > data.len() as u64 {
            return Err(bad(format!("truncated file: tensor {name} needs bytes [{a}, {b}) of the data section, which holds {} bytes", data.len())));
        }
        let elems = shape.iter().try_fold(1u64, |acc, d| acc.checked_mul(*d));
        if a > b || elems.and_then(|e| e.checked_mul(4)) != Some(b - a) {
            return Err(bad(format!("bad header: tensor {name}: data_offsets [{a}, {b}) do not hold the {shape:?} F32 values of its shape")));
        }
        for (i, c) in data[a as usize..b as usize].chunks_exact(4).enumerate() {
            let v = f32::from_le_bytes(c.try_into().unwrap());
            if !v.is_finite() {
                return Err(bad(format!("non-finite value: tensor {name} element {i} is {v}")));
            }
        }
    }
    safetensors::SafeTensors::deserialize(bytes).map_err(|e| bad(format!("bad header: {e:?}")))?;
    Ok(())
}

/// As [`load`], from bytes; `what` names the source in messages. Checks, in order: the container
/// (see `check_container`), the metadata, the tensors against the file's own network config
/// (missing, unexpected, shapes), then the file's runtime config against `cfg`.
pub fn load_bytes(bytes: Vec<u8>, what: &str, cfg: &RuntimeConfig, device: &Device) -> Result<(LiRaNet, LiRaNetConfig)> {
    check_container(&bytes, what)?;
    let (trained, net_cfg) = configs_of(&bytes, what)?;
    if let Some(k) = net_cfg.scale_calibration {
        if !k.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(Error::Weights(format!("{what}: scale_calibration {k:?} must be two positive finite factors")));
        }
    }
    if let Some(b) = net_cfg.radar_acceleration_share {
        if !(b.is_finite() && (0.0..=1.0).contains(&b)) {
            return Err(Error::Weights(format!("{what}: radar_acceleration_share {b} must be a finite share in [0, 1]")));
        }
        if net_cfg.radar_sweeps == 0 {
            return Err(Error::Weights(format!("{what}: radar_acceleration_share {b} is set on a model without radar (radar_sweeps 0)")));
        }
    }
    let mut net = net_cfg.init(device);
    // allow_partial: missing tensors come back in the result (reported below) instead of as one
    // hard failure.
    let mut store = SafetensorsStore::from_bytes(Some(bytes)).allow_partial(true);
    let r = net.load_from(&mut store).map_err(|e| Error::Weights(format!("{what}: {e}")))?;
    let mut problems: Vec<String> = r.errors.iter().map(|e| e.to_string()).collect();
    problems.extend(r.missing.iter().map(|(p, _)| format!("missing tensor {p}")));
    problems.extend(r.unused.iter().map(|p| format!("unexpected tensor {p}")));
    if !problems.is_empty() {
        let n = problems.len();
        problems.truncate(5);
        return Err(Error::Weights(format!("{what}: {n} problem(s): {}", problems.join("; "))));
    }
    let mut diffs = Vec::new();
    differences(&model_relevant(&trained), &model_relevant(cfg), "", &mut diffs);
    if !diffs.is_empty() {
        return Err(Error::Weights(format!("{what}: trained for another config: {}", diffs.join("; "))));
    }
    let want = LiRaNetConfig::for_runtime(cfg);
    if (net_cfg.lidar_channels, net_cfg.map_channels, net_cfg.radar_sweeps, net_cfg.waypoints) != (want.lidar_channels, want.map_channels, want.radar_sweeps, want.waypoints) {
        return Err(Error::Weights(format!(
            "{what}: network inputs (lidar {}, map {}, radar sweeps {}, waypoints {}) do not match the config's ({}, {}, {}, {})",
            net_cfg.lidar_channels, net_cfg.map_channels, net_cfg.radar_sweeps, net_cfg.waypoints, want.lidar_channels, want.map_channels, want.radar_sweeps, want.waypoints
        )));
    }
    Ok((net, net_cfg))
}

/// The format version, runtime config and network config in a weights file's metadata.
fn configs_of(bytes: &[u8], what: &str) -> Result<(RuntimeConfig, LiRaNetConfig)> {
    let (_, meta) = safetensors::SafeTensors::read_metadata(bytes).map_err(|e| Error::Weights(format!("{what}: not a safetensors file: {e}")))?;
    let md = meta.metadata().clone().unwrap_or_default();
    let get = |k: &str| md.get(k).ok_or_else(|| Error::Weights(format!("{what}: metadata lacks {k} (not a liranet weights file?)")));
    let ver = get("liranet.format_version")?;
    if ver.parse::<u32>().ok() != Some(WEIGHTS_FORMAT_VERSION) {
        return Err(Error::Weights(format!("{what}: weights format version {ver}, this library reads {WEIGHTS_FORMAT_VERSION}")));
    }
    let cfg: RuntimeConfig = serde_json::from_str(get("liranet.config")?).map_err(|e| Error::Weights(format!("{what}: bad liranet.config metadata: {e}")))?;
    let net: LiRaNetConfig = serde_json::from_str(get("liranet.network")?).map_err(|e| Error::Weights(format!("{what}: bad liranet.network metadata: {e}")))?;
    Ok((cfg, net))
}

/// What a weights file was trained for: its runtime config and network config (from the
/// metadata only; no tensor is read).
pub fn read_configs(path: &std::path::Path) -> Result<(RuntimeConfig, LiRaNetConfig)> {
    let bytes = std::fs::read(path).map_err(|e| Error::Weights(format!("cannot read weights file {}: {e}", path.display())))?;
    configs_of(&bytes, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(cfg: &RuntimeConfig) -> LiRaNetConfig {
        LiRaNetConfig::for_runtime(cfg).with_lidar_stem([4, 4, 4]).with_blocks([4, 4, 4]).with_branch(2).with_features(4).with_roi_samples(4)
    }

    fn tiny_runtime() -> RuntimeConfig {
        let mut c = RuntimeConfig::compact();
        (c.lidar.x_min, c.lidar.x_max, c.lidar.y_min, c.lidar.y_max) = (-6.4, 6.4, -6.4, 6.4);
        c
    }

    #[test]
    fn a_model_without_radar_ignores_the_radar_grid_and_one_with_radar_does_not() {
        let d = Device::flex();
        let mut cfg = tiny_runtime();
        cfg.radar.enabled = false;
        let ncfg = small(&cfg);
        let dir = std::env::temp_dir().join(format!("liranet-w-off-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("off.safetensors");
        save(&ncfg.init(&d), &ncfg, &cfg, &p).unwrap();
        // Another radar grid, graph and history: a model without radar reads none of them.
        let mut other = cfg.clone();
        (other.radar.grid_ratio, other.radar.max_distance_cells, other.radar.sweeps, other.radar.history_s) = (0.125, None, 3, 0.3);
        assert!(load(&p, &other, &d).is_ok());
        // Radar on in the context: refused, naming `radar.enabled`.
        other.radar.enabled = true;
        let e = load(&p, &other, &d).unwrap_err();
        assert!(matches!(&e, Error::Weights(m) if m.contains("radar.enabled: weights false, context true")), "{e}");
        // A radar model still refuses another radar grid, naming the field.
        let mut on = tiny_runtime();
        let ncfg = small(&on);
        save(&ncfg.init(&d), &ncfg, &on, &p).unwrap();
        on.radar.grid_ratio = 0.5;
        let e = load(&p, &on, &d).unwrap_err();
        assert!(matches!(&e, Error::Weights(m) if m.contains("radar.grid_ratio")), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn save_load_gives_identical_outputs_and_mismatches_are_refused() {
        let d = Device::flex();
        let cfg = tiny_runtime();
        let ncfg = small(&cfg);
        let net = ncfg.init(&d);
        let dir = std::env::temp_dir().join(format!("liranet-w-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("w.safetensors");
        save(&net, &ncfg, &cfg, &p).unwrap();
        let (back, _) = load(&p, &cfg, &d).unwrap();
        let (rc, nc) = read_configs(&p).unwrap();
        assert_eq!((serde_json::to_value(&rc).unwrap(), nc.lidar_stem, nc.modes), (serde_json::to_value(&cfg).unwrap(), ncfg.lidar_stem, ncfg.modes));
        let dims = cfg.dims();
        let lidar = Tensor::<4>::random([1, ncfg.lidar_channels, dims.height, dims.width], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
        let map = Tensor::<4>::random([1, 3, dims.height, dims.width], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
        let mut slots = crate::model::input::RadarSlots::new(1, 5, dims.radar_height, dims.radar_width);
        for (s, cell) in [(0, 0), (0, 5), (2, 5), (4, dims.radar_height * dims.radar_width - 1)] {
            slots.push(0, s, cell, &[1.0, 2.0, 3.0, 4.0, 5.0, 0.5, -0.5]);
        }
        let rf = slots.into_batch(&d);
        let a = net.forward(lidar.clone(), Some(&rf), map.clone()).0.into_data().try_to_vec::<f32>().unwrap();
        let b = back.forward(lidar, Some(&rf), map).0.into_data().try_to_vec::<f32>().unwrap();
        assert_eq!(a, b, "save → load must give identical outputs");
        // Another grid: refused, naming the field.
        let mut other = cfg.clone();
        other.lidar.resolution_m = 0.2;
        let e = load(&p, &other, &d).unwrap_err();
        assert!(matches!(&e, Error::Weights(m) if m.contains("lidar.resolution_m")), "{e}");
        // Buffer limits and the device may differ.
        let mut same = cfg.clone();
        same.buffer.max_poses = 100;
        same.lidar.max_points_per_sweep = 10;
        same.recording.queue_mib = 64;
        same.cpu_engine = crate::config::CpuEngine::Burn;
        assert!(load(&p, &same, &d).is_ok());
        // Radar off: the network inputs differ (and the config's radar.enabled).
        let mut off = cfg.clone();
        off.radar.enabled = false;
        assert!(matches!(load(&p, &off, &d), Err(Error::Weights(_))));
        // Calibration factors travel in the metadata; non-positive ones are refused (JSON cannot
        // carry a non-finite number: such a file fails as bad metadata).
        let cal = small(&cfg).with_scale_calibration(Some([1.5, 0.75]));
        save(&net, &cal, &cfg, &dir.join("cal")).unwrap();
        assert_eq!(load(&dir.join("cal"), &cfg, &d).unwrap().1.scale_calibration, Some([1.5, 0.75]));
        for bad in [[0.0, 1.0], [1.0, -0.0], [-2.0, 1.0]] {
            save(&net, &small(&cfg).with_scale_calibration(Some(bad)), &cfg, &dir.join("cal-bad")).unwrap();
            let e = load(&dir.join("cal-bad"), &cfg, &d).unwrap_err();
            assert!(matches!(&e, Error::Weights(m) if m.contains("scale_calibration")), "{e}");
        }
        // The radar-acceleration share travels in the metadata too; outside [0, 1] it is refused.
        save(&net, &small(&cfg).with_radar_acceleration_share(Some(0.25)), &cfg, &dir.join("share")).unwrap();
        assert_eq!(load(&dir.join("share"), &cfg, &d).unwrap().1.radar_acceleration_share, Some(0.25));
        for bad in [-0.1, 1.5] {
            save(&net, &small(&cfg).with_radar_acceleration_share(Some(bad)), &cfg, &dir.join("share-bad")).unwrap();
            let e = load(&dir.join("share-bad"), &cfg, &d).unwrap_err();
            assert!(matches!(&e, Error::Weights(m) if m.contains("radar_acceleration_share")), "{e}");
        }
        // A file of garbage, and a truncated file.
        std::fs::write(dir.join("bad"), b"not a model").unwrap();
        assert!(matches!(load(&dir.join("bad"), &cfg, &d), Err(Error::Weights(_))));
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(dir.join("trunc"), &bytes[..bytes.len() / 2]).unwrap();
        assert!(matches!(load(&dir.join("trunc"), &cfg, &d), Err(Error::Weights(_))));
        // A file whose tensors have other shapes under the same names: widths changed in the metadata.
        let wide = small(&cfg).with_features(6);
        save(&wide.init(&d), &ncfg, &cfg, &dir.join("shapes")).unwrap();
        let e = load(&dir.join("shapes"), &cfg, &d).unwrap_err();
        assert!(matches!(&e, Error::Weights(m) if m.contains("hape")), "{e}");
        // A tensor renamed in the header (same length: every offset stays) is missing under its
        // name and unexpected under the new one; a tensor added is unexpected alone.
        let hlen = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
        let at = bytes[8..8 + hlen].windows(8).position(|w| w == b".weight\"").unwrap() + 8;
        let start = bytes[8..at].iter().rposition(|&c| c == b'"').unwrap() + 9;
        let name = String::from_utf8(bytes[start..at + 7].to_vec()).unwrap();
        let mut renamed = bytes.clone();
        renamed[at + 6] = b'X';
        std::fs::write(dir.join("renamed"), &renamed).unwrap();
        let e = load(&dir.join("renamed"), &cfg, &d).unwrap_err().to_string();
        assert!(e.contains(&format!("missing tensor {name}")) && e.contains(&format!("unexpected tensor {}X", &name[..name.len() - 1])), "{e}");
        let data_len = bytes.len() - 8 - hlen;
        let entry = format!("\"extra.t\":{{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[{data_len},{}]}},", data_len + 4);
        let mut extra = ((hlen + entry.len()) as u64).to_le_bytes().to_vec();
        extra.push(b'{');
        extra.extend_from_slice(entry.as_bytes());
        extra.extend_from_slice(&bytes[9..]);
        extra.extend_from_slice(&1f32.to_le_bytes());
        std::fs::write(dir.join("extra"), &extra).unwrap();
        let e = load(&dir.join("extra"), &cfg, &d).unwrap_err().to_string();
        assert!(e.contains("1 problem(s): unexpected tensor extra.t"), "{e}");
        // A non-finite value, and a tensor of another dtype.
        let mut nan = bytes.clone();
        let n = nan.len();
        nan[n - 4..].copy_from_slice(&f32::NAN.to_le_bytes());
        std::fs::write(dir.join("nan"), &nan).unwrap();
        let e = load(&dir.join("nan"), &cfg, &d).unwrap_err().to_string();
        assert!(e.contains("non-finite value: tensor") && e.contains("is NaN"), "{e}");
        let mut f64s = bytes.clone();
        let p = f64s[8..8 + hlen].windows(13).position(|w| w == b"\"dtype\":\"F32\"").unwrap() + 8;
        f64s[p + 10..p + 12].copy_from_slice(b"64");
        std::fs::write(dir.join("f64"), &f64s).unwrap();
        let e = load(&dir.join("f64"), &cfg, &d).unwrap_err().to_string();
        assert!(e.contains("wrong dtype: tensor") && e.contains("is F64"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
