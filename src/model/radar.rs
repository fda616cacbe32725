//! Radar feature learning (paper §3.2). Spatial: for each sweep `m` and radar cell `j`,
//! `h_j^m = Σ_{i ∈ A_j^m} g^m(f_i ⊕ (x_i − x_j))` — a per-sweep MLP `g^m` shared by all cells,
//! applied to each associated point's feature and offset, summed over the K associations (empty
//! slots masked out). Temporal: the per-sweep features concatenated and fused by an MLP.

use burn::nn::{Linear, LinearConfig, Relu};
use burn::prelude::*;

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
            t1: LinearConfig::new(self.sweeps * self.spatial_dim, self.output_dim).init(device),
            t2: LinearConfig::new(self.output_dim, self.output_dim).init(device),
            act: Relu::new(),
        }
    }
}

impl RadarFeatures {
    /// Spatial features of sweep `m`: `features [B, Hr, Wr, K, 7]`, `mask [B, Hr, Wr, K]` (1 where
    /// an association exists) → `[B, Hr, Wr, spatial_dim]`.
    pub fn spatial(&self, m: usize, features: Tensor<5>, mask: Tensor<4>) -> Tensor<4> {
        let [b, h, w, _k, _] = features.dims();
        let g = self.spatial[m].forward(features); // [B, Hr, Wr, K, C]
        let c = g.dims()[4];
        let masked = g * mask.unsqueeze_dim::<5>(4);
        masked.sum_dim(3).reshape([b, h, w, c])
    }

    /// Full module: `features [B, M, Hr, Wr, K, 7]`, `mask [B, M, Hr, Wr, K]` →
    /// `[B, output_dim, Hr, Wr]` (channels first, ready for the backbone).
    pub fn forward(&self, features: Tensor<6>, mask: Tensor<5>) -> Tensor<4> {
        let [b, m, h, w, k, f] = features.dims();
        let per_sweep: Vec<Tensor<4>> = (0..m)
            .map(|s| {
                let fs = features.clone().slice([0..b, s..s + 1, 0..h, 0..w, 0..k, 0..f]).reshape([b, h, w, k, f]);
                let ms = mask.clone().slice([0..b, s..s + 1, 0..h, 0..w, 0..k]).reshape([b, h, w, k]);
                self.spatial(s, fs, ms)
            })
            .collect();
        let cat = Tensor::cat(per_sweep, 3); // [B, Hr, Wr, M·C]
        let fused = self.t2.forward(self.act.forward(self.t1.forward(cat)));
        fused.permute([0, 3, 1, 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::module::Param;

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

    #[test]
    fn continuous_convolution_with_one_point_and_a_known_mlp() {
        let d = dev();
        let mut module = RadarFeaturesConfig::new(1).with_spatial_dim(2).with_hidden(2).init(&d);
        module.spatial[0] = known_mlp(&d);
        // A 1 × 2 radar grid, K = 2. Cell 0 has one point f = (3, 1, 10, 2, 0, 0.5, −0.2);
        // cell 1 has none (its slots hold garbage that the mask must remove).
        let mut f = vec![0f32; 2 * 2 * 7];
        f[..7].copy_from_slice(&[3.0, 1.0, 10.0, 2.0, 0.0, 0.5, -0.2]);
        for v in &mut f[14..] {
            *v = 9.0;
        }
        let feats = Tensor::<1>::from_floats(f.as_slice(), &d).reshape([1, 1, 2, 2, 7]);
        let mask = Tensor::<1>::from_floats([1.0, 0.0, 0.0, 0.0], &d).reshape([1, 1, 2, 2]);
        // By hand: hidden = ReLU(3 + 0, 2 + 0.5 − 1) = (3, 1.5); out = (3·1 + 1.5·0, 3·2 + 1.5·1) = (3, 7.5).
        let h = vals(module.spatial(0, feats.clone(), mask.clone()));
        assert_eq!(h, vec![3.0, 7.5, 0.0, 0.0]);
        // A second point in the same cell adds: f' = (1, …, v_x = 0, dx = 0) → hidden (1, 0) → out (1, 2).
        let mut f2 = f.clone();
        f2[7..14].copy_from_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let feats2 = Tensor::<1>::from_floats(f2.as_slice(), &d).reshape([1, 1, 2, 2, 7]);
        let mask2 = Tensor::<1>::from_floats([1.0, 1.0, 0.0, 0.0], &d).reshape([1, 1, 2, 2]);
        assert_eq!(vals(module.spatial(0, feats2, mask2)), vec![4.0, 9.5, 0.0, 0.0]);
    }

    #[test]
    fn full_module_shapes_and_empty_input() {
        let d = dev();
        let module = RadarFeaturesConfig::new(5).init(&d);
        let feats = Tensor::<6>::zeros([2, 5, 4, 3, 1, 7], &d);
        let mask = Tensor::<5>::zeros([2, 5, 4, 3, 1], &d);
        let out = module.forward(feats, mask);
        assert_eq!(out.dims(), [2, 32, 4, 3]);
        // With no radar points every cell gets the same value (the temporal MLP of zeros).
        let v = vals(out.slice([0..1, 0..1, 0..4, 0..3]));
        assert!(v.iter().all(|x| (x - v[0]).abs() < 1e-6));
    }
}
