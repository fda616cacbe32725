//! BEV input tensors → burn tensors for the network, batched, with the radar edge features
//! normalised to unit-ish ranges.

use burn::prelude::*;

use crate::features::radar::RADAR_FEATURE_DIM;
use crate::pipeline::BevInputs;

/// Scales applied to the radar edge features x, y, RCS, v_x, v_y, dx, dy before the MLP.
pub const RADAR_FEATURE_SCALE: [f32; RADAR_FEATURE_DIM] = [1.0 / 50.0, 1.0 / 50.0, 1.0 / 20.0, 1.0 / 10.0, 1.0 / 10.0, 1.0 / 5.0, 1.0 / 5.0];

/// A batch of network inputs.
#[derive(Debug, Clone)]
pub struct ModelInputs {
    /// `[B, L·Z, H, W]`.
    pub lidar: Tensor<4>,
    /// `[B, M, Hr, Wr, K, 7]` edge features and `[B, M, Hr, Wr, K]` mask; `None` when radar is off.
    pub radar: Option<(Tensor<6>, Tensor<5>)>,
    /// `[B, C, H, W]`.
    pub map: Tensor<4>,
}

/// Stacks `inputs` (all from one config) into a batch on `device`.
pub fn batch(inputs: &[&BevInputs], device: &Device) -> ModelInputs {
    let b = inputs.len();
    let l = &inputs[0].lidar.shape;
    let m = &inputs[0].map.shape;
    let lidar: Vec<f32> = inputs.iter().flat_map(|i| i.lidar.data.iter().copied()).collect();
    let map: Vec<f32> = inputs.iter().flat_map(|i| i.map.data.iter().copied()).collect();
    let lidar = Tensor::<4>::from_data(TensorData::new(lidar, [b, l[0], l[1], l[2]]), device);
    let map = Tensor::<4>::from_data(TensorData::new(map, [b, m[0], m[1], m[2]]), device);
    let idx = &inputs[0].radar.index.shape; // [M, Hr, Wr, K]
    let radar = (idx[0] > 0).then(|| {
        let mut feats = Vec::with_capacity(b * inputs[0].radar.features.len());
        let mut mask = Vec::with_capacity(b * inputs[0].radar.index.len());
        for i in inputs {
            for (k, v) in i.radar.features.data.iter().enumerate() {
                feats.push(v * RADAR_FEATURE_SCALE[k % RADAR_FEATURE_DIM]);
            }
            mask.extend(i.radar.index.data.iter().map(|&j| if j >= 0 { 1.0f32 } else { 0.0 }));
        }
        (
            Tensor::<6>::from_data(TensorData::new(feats, [b, idx[0], idx[1], idx[2], idx[3], RADAR_FEATURE_DIM]), device),
            Tensor::<5>::from_data(TensorData::new(mask, [b, idx[0], idx[1], idx[2], idx[3]]), device),
        )
    });
    ModelInputs { lidar, radar, map }
}
