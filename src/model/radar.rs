//! Radar feature learning (paper §3.2). Spatial: for each sweep `m` and radar cell `j`,
//! `h_j^m = Σ_{i ∈ A_j^m} g^m(f_i ⊕ (x_i − x_j))` — a per-sweep MLP `g^m` shared by all cells,
//! applied to each associated point's feature and offset, summed over the K associations (empty
//! slots masked out). Temporal: the per-sweep features concatenated and fused by an MLP.

use burn::nn::{Linear, LinearConfig, Relu};
use burn::prelude::*;
use burn::tensor::IndexingUpdateOp;

use super::input::RadarBatch;

/// Configuration of [`RadarFeatures`].
#[derive(Config, Debug)]
pub struct RadarFeaturesConfig {
    /// Number of radar sweeps M.
    pub sweeps: usize,
    /// Width of a graph edge's input (x, y, RCS, v_x, v_y, dx, dy).
    #[config(default = 7)]
    pub input_dim: usize,
    /// Hidden width of each spatial MLP.
    #[config(default = 32)]
    pub hidden: usize,
    /// Output width of each spatial MLP.
    #[config(default = 32)]
    pub spatial_dim: usize,
    /// Output channels after temporal fusion.
    #[config(default = 32)]
    pub output_dim: usize,
    /// Hidden width of the temporal MLP (`None`: `output_dim`).
    #[config(default = "None")]
    pub temporal_hidden: Option<usize>,
}

/// One sweep's spatial MLP `g^m`: Linear → ReLU → Linear.
#[derive(Module, Debug)]
pub struct SpatialMlp {
    /// First layer.
    pub l1: Linear,
    /// Second layer.
    pub l2: Linear,
    act: Relu,
}

impl SpatialMlp {
    /// `[…, input_dim] → […, spatial_dim]`.
    pub fn forward<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        self.l2.forward(self.act.forward(self.l1.forward(x)))
    }
}

/// The radar spatio-temporal feature module.
#[derive(Module, Debug)]
pub struct RadarFeatures {
    /// `g^m`, one per sweep.
    pub spatial: Vec<SpatialMlp>,
    /// Temporal fusion, first layer (over the concatenated per-sweep features).
    pub t1: Linear,
    /// Temporal fusion, second layer.
    pub t2: Linear,
    act: Relu,
}

impl RadarFeaturesConfig {
    /// Builds the module on `device`.
    pub fn init(&self, device: &Device) -> RadarFeatures {
        let spatial = (0..self.sweeps)
            .map(|_| SpatialMlp {
                l1: LinearConfig::new(self.input_dim, self.hidden).init(device),
                l2: LinearConfig::new(self.hidden, self.spatial_dim).init(device),
                act: Relu::new(),
            })
            .collect();
        RadarFeatures {
            spatial,
            t1: LinearConfig::new(self.sweeps * self.spatial_dim, self.temporal_hidden.unwrap_or(self.output_dim)).init(device),
            t2: LinearConfig::new(self.temporal_hidden.unwrap_or(self.output_dim), self.output_dim).init(device),
            act: Relu::new(),
        }
    }
}

impl RadarFeatures {
    /// Spatial features of sweep `m` on the `active` cells: `features [S, 7]` of the associated
    /// slots, `cell [S]` the row of each slot's cell → `[active, spatial_dim]`, the sum of
    /// `g^m` over each cell's slots (zero for cells without any).
    pub fn spatial(&self, m: usize, features: Tensor<2>, cell: Tensor<1, Int>, active: usize) -> Tensor<2> {
        let g = self.spatial[m].forward(features); // [S, C]
        let c = g.dims()[1];
        Tensor::<2>::zeros([active, c], &g.device()).select_assign(0, cell, g, IndexingUpdateOp::Add)
    }

    /// Temporal fusion of the concatenated per-sweep features `[N, M · C] → [N, output_dim]`.
    fn temporal(&self, x: Tensor<2>) -> Tensor<2> {
        self.t2.forward(self.act.forward(self.t1.forward(x)))
    }

    /// Full module on a sparse batch → `[B, output_dim, Hr, Wr]` (channels first, ready for the
    /// backbone). The MLPs run on the associated slots and active cells only; every other cell
    /// takes the temporal MLP's value for an all-zero input, exactly what the dense formulation
    /// gives there.
    pub fn forward(&self, radar: &RadarBatch) -> Tensor<4> {
        let device = self.t1.weight.device();
        let sweeps = self.spatial.len();
        assert_eq!(radar.sweeps.len(), sweeps, "radar batch has {} sweeps, the module {}", radar.sweeps.len(), sweeps);
        let c = self.t1.weight.dims()[0] / sweeps; // burn's Linear weight is [in, out]
        let (b, h, w) = (radar.batch, radar.height, radar.width);
        let background = self.temporal(Tensor::<2>::zeros([1, sweeps * c], &device)); // [1, R]
        let r = background.dims()[1];
        let dense = Tensor::<2>::zeros([b * h * w, r], &device) + background.clone();
        let dense = match &radar.cells {
            Some(cells) if radar.active > 0 => {
                let u = radar.active;
                let per_sweep: Vec<Tensor<2>> = radar
                    .sweeps
                    .iter()
                    .enumerate()
                    .map(|(m, s)| match s {
                        Some(s) => self.spatial(m, s.features.clone(), s.cell.clone(), u),
                        None => Tensor::<2>::zeros([u, c], &device),
                    })
                    .collect();
                let fused = self.temporal(Tensor::cat(per_sweep, 1)); // [U, R]
                dense.select_assign(0, cells.clone(), fused - background, IndexingUpdateOp::Add)
            }
            _ => dense,
        };
        dense.reshape([b, h, w, r]).permute([0, 3, 1, 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::module::Param;
    use crate::model::input::{RADAR_FEATURE_SCALE, RadarSlots};

    fn dev() -> Device {
        Device::flex()
    }

    fn vals<const D: usize>(t: Tensor<D>) -> Vec<f32> {
        t.into_data().try_to_vec::<f32>().unwrap()
    }

    /// `g` with known weights: l1 picks (x, v_x + dx) → hidden 2 with bias (0, −1), ReLU, l2 = [[1, 2], [0, 1]].
    fn known_mlp(d: &Device) -> SpatialMlp {
        let mut w1 = vec![0f32; 7 * 2];
        w1[0 * 2 + 0] = 1.0; // x → h0
        w1[3 * 2 + 1] = 1.0; // v_x → h1
        w1[5 * 2 + 1] = 1.0; // dx → h1
        let l1 = Linear {
            weight: Param::from_tensor(Tensor::<1>::from_floats(w1.as_slice(), d).reshape([7, 2])),
            bias: Some(Param::from_tensor(Tensor::<1>::from_floats([0.0, -1.0], d))),
        };
        let l2 = Linear {
            weight: Param::from_tensor(Tensor::<1>::from_floats([1.0, 2.0, 0.0, 1.0], d).reshape([2, 2])),
            bias: Some(Param::from_tensor(Tensor::<1>::from_floats([0.0, 0.0], d))),
        };
        SpatialMlp { l1, l2, act: Relu::new() }
    }

    /// One slot of the sparse batch from already-scaled features (undoes the builder's scaling).
    fn push_scaled(slots: &mut RadarSlots, b: usize, sweep: usize, cell: usize, f: &[f32]) {
        let raw: [f32; 7] = std::array::from_fn(|i| f[i] / RADAR_FEATURE_SCALE[i]);
        slots.push(b, sweep, cell, &raw);
    }

    #[test]
    fn continuous_convolution_with_one_point_and_a_known_mlp() {
        let d = dev();
        let mut module = RadarFeaturesConfig::new(1).with_spatial_dim(2).with_hidden(2).init(&d);
        module.spatial[0] = known_mlp(&d);
        // Two active cells; cell 0 has one point f = (3, 1, 10, 2, 0, 0.5, −0.2), cell 1 none.
        let f = Tensor::<1>::from_floats([3.0, 1.0, 10.0, 2.0, 0.0, 0.5, -0.2], &d).reshape([1, 7]);
        let cell = Tensor::<1, Int>::from_ints([0], &d);
        // By hand: hidden = ReLU(3 + 0, 2 + 0.5 − 1) = (3, 1.5); out = (3·1 + 1.5·0, 3·2 + 1.5·1) = (3, 7.5).
        let h = vals(module.spatial(0, f.clone(), cell, 2));
        assert_eq!(h, vec![3.0, 7.5, 0.0, 0.0]);
        // A second point in the same cell adds: f' = (1, …, v_x = 0, dx = 0) → hidden (1, 0) → out (1, 2).
        let f2 = Tensor::cat(vec![f, Tensor::<1>::from_floats([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &d).reshape([1, 7])], 0);
        let cell2 = Tensor::<1, Int>::from_ints([0, 0], &d);
        assert_eq!(vals(module.spatial(0, f2, cell2, 2)), vec![4.0, 9.5, 0.0, 0.0]);
    }

    /// The dense formulation of eq. 1 on `[B, M, Hr, Wr, K, 7]` features and a `[B, M, Hr, Wr, K]`
    /// mask: every slot through `g^m`, masked, summed over K, sweeps concatenated, temporal MLP.
    fn dense_reference(module: &RadarFeatures, features: Tensor<6>, mask: Tensor<5>) -> Tensor<4> {
        let [b, m, h, w, k, f] = features.dims();
        let per_sweep: Vec<Tensor<4>> = (0..m)
            .map(|s| {
                let fs = features.clone().slice([0..b, s..s + 1, 0..h, 0..w, 0..k, 0..f]).reshape([b, h, w, k, f]);
                let ms = mask.clone().slice([0..b, s..s + 1, 0..h, 0..w, 0..k]).reshape([b, h, w, k]);
                let g = module.spatial[s].forward(fs);
                let c = g.dims()[4];
                (g * ms.unsqueeze_dim::<5>(4)).sum_dim(3).reshape([b, h, w, c])
            })
            .collect();
        let cat = Tensor::cat(per_sweep, 3);
        module.t2.forward(module.act.forward(module.t1.forward(cat))).permute([0, 3, 1, 2])
    }

    #[test]
    fn sparse_module_equals_the_dense_formulation() {
        let d = dev();
        let module = RadarFeaturesConfig::new(3).with_hidden(6).with_spatial_dim(5).with_output_dim(4).with_temporal_hidden(Some(7)).init(&d);
        assert_eq!(module.t1.weight.dims(), [15, 7], "temporal MLP M·C → 7 → 4");
        let (b, m, h, w, k) = (2, 3, 4, 5, 2);
        let mut feats = vec![0f32; b * m * h * w * k * 7];
        let mut mask = vec![0f32; b * m * h * w * k];
        let mut slots = RadarSlots::new(b, m, h, w);
        let mut state = 12345u64;
        let mut rnd = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) as f32 / (1u64 << 31) as f32) * 2.0 - 1.0
        };
        for bi in 0..b {
            for s in 0..m {
                for cell in 0..h * w {
                    for kk in 0..k {
                        let slot = (((bi * m + s) * h * w) + cell) * k + kk;
                        let f: Vec<f32> = (0..7).map(|_| rnd()).collect();
                        if rnd() > 0.4 {
                            mask[slot] = 1.0;
                            feats[slot * 7..slot * 7 + 7].copy_from_slice(&f);
                            push_scaled(&mut slots, bi, s, cell, &f);
                        } else {
                            // Garbage in masked slots must not leak into the result.
                            feats[slot * 7..slot * 7 + 7].copy_from_slice(&[9.0; 7]);
                        }
                    }
                }
            }
        }
        assert!(slots.slots() > 0 && slots.slots() < b * m * h * w * k);
        let dense = dense_reference(
            &module,
            Tensor::<1>::from_floats(feats.as_slice(), &d).reshape([b, m, h, w, k, 7]),
            Tensor::<1>::from_floats(mask.as_slice(), &d).reshape([b, m, h, w, k]),
        );
        let sparse = module.forward(&slots.into_batch(&d));
        assert_eq!(sparse.dims(), [b, 4, h, w]);
        let (x, y) = (vals(dense), vals(sparse));
        let worst = x.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0f32, f32::max);
        assert!(worst < 1e-5, "sparse vs dense: {worst}");
    }

    #[test]
    fn full_module_shapes_and_empty_input() {
        let d = dev();
        let module = RadarFeaturesConfig::new(5).init(&d);
        let out = module.forward(&RadarSlots::new(2, 5, 4, 3).into_batch(&d));
        assert_eq!(out.dims(), [2, 32, 4, 3]);
        // With no radar points every cell gets the same value (the temporal MLP of zeros).
        let v = vals(out.slice([0..1, 0..1, 0..4, 0..3]));
        assert!(v.iter().all(|x| (x - v[0]).abs() < 1e-6));
    }
}
