//! Compact in-memory training samples: lidar occupancy as the list of occupied cells, the radar
//! graph as its associated slots only, the map quantised to u8 — about 1 MB a sample instead of
//! 7 MB — expanded into dense batches on demand.

use burn::prelude::*;

use liranet::features::radar::RADAR_FEATURE_DIM;
use liranet::model::input::{ModelInputs, RadarSlots};

use crate::sim::dataset::Sample;
use crate::sim::scene::FrameLabels;

/// One compact sample.
#[derive(Debug, Clone)]
pub struct CompactSample {
    /// Scene seed and lidar frame.
    pub seed: u64,
    /// Lidar frame index.
    pub frame: usize,
    /// Labels.
    pub labels: FrameLabels,
    lidar_shape: [usize; 3],
    lidar_on: Vec<u32>,
    radar_shape: [usize; 4],
    radar_slots: Vec<u32>,
    radar_feats: Vec<[f32; RADAR_FEATURE_DIM]>,
    map_shape: [usize; 3],
    map_q: Vec<u8>,
}

impl CompactSample {
    /// Compresses a sample.
    pub fn new(s: &Sample) -> Self {
        let l = &s.inputs.lidar;
        let lidar_on = l.data.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, _)| i as u32).collect();
        let g = &s.inputs.radar;
        let rs = &g.index.shape;
        let radar_shape = if rs.len() == 4 { [rs[0], rs[1], rs[2], rs[3]] } else { [0, 0, 0, 0] };
        let mut radar_slots = Vec::new();
        let mut radar_feats = Vec::new();
        for (slot, &j) in g.index.data.iter().enumerate() {
            if j >= 0 {
                radar_slots.push(slot as u32);
                let f = &g.features.data[slot * RADAR_FEATURE_DIM..(slot + 1) * RADAR_FEATURE_DIM];
                radar_feats.push(f.try_into().unwrap());
            }
        }
        let m = &s.inputs.map;
        CompactSample {
            seed: s.seed,
            frame: s.frame,
            labels: s.labels.clone(),
            lidar_shape: [l.shape[0], l.shape[1], l.shape[2]],
            lidar_on,
            radar_shape,
            radar_slots,
            radar_feats,
            map_shape: [m.shape[0], m.shape[1], m.shape[2]],
            map_q: m.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect(),
        }
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.lidar_on.len() * 4 + self.radar_slots.len() * (4 + 4 * RADAR_FEATURE_DIM) + self.map_q.len()
    }
}

/// Expands compact samples into a dense batch on `device` (same layout as `model::input::batch`).
pub fn expand(samples: &[&CompactSample], device: &Device) -> ModelInputs {
    let b = samples.len();
    let [lc, lh, lw] = samples[0].lidar_shape;
    let mut lidar = vec![0f32; b * lc * lh * lw];
    for (k, s) in samples.iter().enumerate() {
        for &i in &s.lidar_on {
            lidar[k * lc * lh * lw + i as usize] = 1.0;
        }
    }
    let [mc, mh, mw] = samples[0].map_shape;
    let map: Vec<f32> = samples.iter().flat_map(|s| s.map_q.iter().map(|&q| q as f32 / 255.0)).collect();
    let [m, hr, wr, kk] = samples[0].radar_shape;
    let radar = (m > 0).then(|| {
        let mut slots = RadarSlots::new(b, m, hr, wr);
        for (k, s) in samples.iter().enumerate() {
            for (&slot, f) in s.radar_slots.iter().zip(&s.radar_feats) {
                slots.push_flat(k, slot as usize, kk, f);
            }
        }
        slots.into_batch(device)
    });
    ModelInputs {
        lidar: Tensor::<4>::from_data(TensorData::new(lidar, [b, lc, lh, lw]), device),
        radar,
        map: Tensor::<4>::from_data(TensorData::new(map, [b, mc, mh, mw]), device),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::dataset::samples;
    use crate::sim::scene::{Scene, SceneConfig};

    #[test]
    fn compact_samples_expand_to_the_runtime_batch() {
        let scene = Scene::simulate(&SceneConfig::new(6, 1.5));
        let cfg = liranet::Config::compact();
        let data = samples(&scene, &cfg, 0.5, 4).unwrap();
        let d = Device::flex();
        let s = &data[0];
        let c = CompactSample::new(s);
        assert!(c.bytes() < 2_000_000, "{} bytes", c.bytes());
        let dense = liranet::model::input::batch(&[&s.inputs], &d);
        let back = expand(&[&c], &d);
        let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
        assert_eq!(v(dense.lidar), v(back.lidar));
        let (a, b) = (v(dense.map), v(back.map));
        assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 0.5 / 255.0 + 1e-6), "map within quantisation");
        let (ra, rb) = (dense.radar.unwrap(), back.radar.unwrap());
        assert!(ra.active > 0);
        assert_eq!((ra.active, ra.sweeps.len()), (rb.active, rb.sweeps.len()));
        let ints = |t: &Option<Tensor<1, Int>>| t.clone().map(|t| t.into_data().iter::<i64>().collect::<Vec<_>>());
        assert_eq!(ints(&ra.cells), ints(&rb.cells));
        for (a, b) in ra.sweeps.iter().zip(&rb.sweeps) {
            assert_eq!(a.as_ref().map(|s| s.features.clone().into_data().try_to_vec::<f32>().unwrap()), b.as_ref().map(|s| s.features.clone().into_data().try_to_vec::<f32>().unwrap()));
            assert_eq!(ints(&a.as_ref().map(|s| s.cell.clone())), ints(&b.as_ref().map(|s| s.cell.clone())));
        }
    }
}
