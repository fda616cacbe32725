//! The LiRaNet network (paper §3.3–3.4, appendix): per-modality stems with multi-scale features
//! from single strided convolutions, concatenated per scale; three inception blocks (branches at
//! 1×, 2×, 4× down-sampling) at successively coarser resolution and a feature pyramid that brings
//! them back to the backbone grid; a dense single-stage detection header; and a trajectory header
//! on rotated actor-centred ROIs predicting a 2D Laplace per waypoint for each mode.
//!
//! The backbone grid is the lidar grid at stride 2. Radar features (computed on the radar grid by
//! [`super::radar::RadarFeatures`]) are resampled to it with nearest interpolation when the grids
//! differ (nearest: it has a backward on every backend).

use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::module::Param;
use burn::nn::{Linear, LinearConfig, PaddingConfig2d, Relu};
use burn::prelude::*;
use burn::tensor::module::interpolate;
use burn::tensor::ops::{InterpolateMode, InterpolateOptions};

use super::input::RadarBatch;
use super::radar::{RadarFeatures, RadarFeaturesConfig};
use super::roi::{GridExtent, Roi, rotated_roi_crop};

/// Channels of the dense detection output: logit, dx, dy, sin, cos, ln l, ln w.
pub const DET_CHANNELS: usize = 7;

/// The trajectory header's formulation (paper §3.4 and its multi-hypothesis table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryFormulation {
    /// One trajectory per actor.
    Single,
    /// MTP (Cui et al.): `modes` anchor-free trajectories with mode probabilities.
    Mtp,
    /// MultiPath (Chai et al.): `modes` fixed anchor trajectories (k-means over training
    /// futures, stored in the weights) plus predicted offsets, with probabilities.
    Multipath,
}

/// Network configuration.
#[derive(Config, Debug)]
pub struct LiRaNetConfig {
    /// Lidar occupancy channels (L·Z).
    pub lidar_channels: usize,
    /// Map channels.
    pub map_channels: usize,
    /// Radar sweeps M; 0 turns radar off (the MultiXNet* baseline).
    pub radar_sweeps: usize,
    /// Radar feature channels after temporal fusion.
    #[config(default = 4)]
    pub radar_channels: usize,
    /// Output width of each per-sweep spatial MLP g^m (and its hidden width unless
    /// `radar_hidden` is set).
    #[config(default = 8)]
    pub radar_spatial: usize,
    /// Hidden width of each g^m; absent (files written before it existed) = `radar_spatial`.
    #[config(default = "None")]
    pub radar_hidden: Option<usize>,
    /// Hidden width of the temporal MLP; absent (older files) = `radar_channels`, the old
    /// bottleneck of M·C → R → R.
    #[config(default = "None")]
    pub radar_temporal: Option<usize>,
    /// Whether the radar features join the first scale's concatenation (block 1's first
    /// branch reads `[lidar | map | radar]`). `false`: they join the second and third scales'
    /// only. On the paper's 0.25× radar grid the second scale is the radar grid's own
    /// resolution and the first scale's radar part is its 2× nearest up-sampling, so the
    /// second scale's branch already sees every radar cell; leaving the first scale out takes
    /// the radar channels off block 1's largest convolution. Absent (and in files written before
    /// it existed) = `true` ([`Self::radar_in_first_scale`]).
    #[config(default = "None")]
    pub radar_first_scale: Option<bool>,
    /// Lidar stem channels at the three scales.
    #[config(default = "[32, 48, 64]")]
    pub lidar_stem: [usize; 3],
    /// Map stem channels.
    #[config(default = 8)]
    pub map_stem: usize,
    /// Inception block widths at 1/2, 1/4, 1/8 of the lidar grid.
    #[config(default = "[32, 48, 64]")]
    pub blocks: [usize; 3],
    /// Channels of each inception branch.
    #[config(default = 24)]
    pub branch: usize,
    /// Feature pyramid / backbone output channels.
    #[config(default = 32)]
    pub features: usize,
    /// Future waypoints T.
    #[config(default = 6)]
    pub waypoints: usize,
    /// Trajectory modes (1 for the single hypothesis; the paper uses 16 for MTP and MultiPath).
    #[config(default = 1)]
    pub modes: usize,
    /// Trajectory formulation; absent (files written before formulations existed) reads as
    /// [`TrajectoryFormulation::Single`] for one mode and MTP for more.
    #[config(default = "None")]
    pub trajectory: Option<TrajectoryFormulation>,
    /// ROI side, m (paper: 40).
    #[config(default = 40.0)]
    pub roi_size_m: f64,
    /// ROI samples per side. Odd counts put the centre sample on the actor's own position
    /// (even counts straddle it at ±half a pitch).
    #[config(default = 21)]
    pub roi_samples: usize,
    /// Calibration factors on the predicted Laplace scales along and across the actor's heading
    /// (b_u, b_v), fitted after training so that 63.2 % of the errors fall within one scale
    /// (`liranet calibrate`); absent = 1, 1 (the scales as trained).
    #[config(default = "None")]
    pub scale_calibration: Option<[f64; 2]>,
    /// The share `β` of each detection's radar acceleration (the slope of its own radar points'
    /// speeds over the sweeps) that the decode stage adds to its forecast as `β · a · t²/2` along
    /// its heading, fitted after training on calibration scenes (`liranet calibrate
    /// --radar-acceleration`; [`crate::decode::kinematics`]); absent = none (the forecasts as the
    /// network gives them).
    #[config(default = "None")]
    pub radar_acceleration_share: Option<f64>,
}

/// Conv + ReLU.
#[derive(Module, Debug)]
pub struct ConvRelu {
    conv: Conv2d,
    act: Relu,
}

impl ConvRelu {
    fn new(cin: usize, cout: usize, k: usize, stride: usize, device: &Device) -> Self {
        let p = k / 2;
        ConvRelu {
            conv: Conv2dConfig::new([cin, cout], [k, k]).with_stride([stride, stride]).with_padding(PaddingConfig2d::Explicit(p, p, p, p)).init(device),
            act: Relu::new(),
        }
    }
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.act.forward(self.conv.forward(x))
    }
    /// [`Self::forward`], reporting `(layer, "conv")` and `(layer, "relu")` as each op ends.
    fn forward_profiled(&self, x: Tensor<4>, layer: &'static str, on_op: &mut dyn FnMut(&'static str, &'static str)) -> Tensor<4> {
        let y = self.conv.forward(x);
        on_op(layer, "conv");
        let y = self.act.forward(y);
        on_op(layer, "relu");
        y
    }
}

fn upsample(x: Tensor<4>, hw: [usize; 2]) -> Tensor<4> {
    if x.dims()[2] == hw[0] && x.dims()[3] == hw[1] {
        return x;
    }
    interpolate(x, InterpolateOptions::new(InterpolateMode::Nearest).with_output_size(hw))
}

/// An inception block: branches at 1×, 2× and 4× down-sampling of its input, up-sampled back,
/// concatenated and fused by a 1×1 convolution. The first block takes its three branch inputs from
/// the multi-scale stem features directly.
#[derive(Module, Debug)]
pub struct Inception {
    b1: ConvRelu,
    b2: ConvRelu,
    b4a: ConvRelu,
    b4b: Option<ConvRelu>,
    fuse: Conv2d,
    act: Relu,
}

impl Inception {
    fn new(cin: [usize; 3], branch: usize, cout: usize, multi_scale_input: bool, device: &Device) -> Self {
        let s = if multi_scale_input { 1 } else { 2 };
        Inception {
            b1: ConvRelu::new(cin[0], branch, 3, 1, device),
            b2: ConvRelu::new(cin[1], branch, 3, s, device),
            b4a: ConvRelu::new(cin[2], branch, 3, s, device),
            b4b: (!multi_scale_input).then(|| ConvRelu::new(branch, branch, 3, 2, device)),
            fuse: Conv2dConfig::new([3 * branch, cout], [1, 1]).init(device),
            act: Relu::new(),
        }
    }

    fn forward(&self, x1: Tensor<4>, x2: Tensor<4>, x4: Tensor<4>) -> Tensor<4> {
        let hw = [x1.dims()[2], x1.dims()[3]];
        let a = self.b1.forward(x1);
        let b = upsample(self.b2.forward(x2), hw);
        let c = self.b4a.forward(x4);
        let c = match &self.b4b {
            Some(m) => m.forward(c),
            None => c,
        };
        let c = upsample(c, hw);
        self.act.forward(self.fuse.forward(Tensor::cat(vec![a, b, c], 1)))
    }

    /// [`Self::forward`], reporting each op as it ends; `names`: the layer names of b1, b2, b4a,
    /// b4b and the block itself (its up-sampling, concatenation and fuse).
    fn forward_profiled(&self, x1: Tensor<4>, x2: Tensor<4>, x4: Tensor<4>, names: [&'static str; 5], on_op: &mut dyn FnMut(&'static str, &'static str)) -> Tensor<4> {
        let hw = [x1.dims()[2], x1.dims()[3]];
        let a = self.b1.forward_profiled(x1, names[0], on_op);
        let b = self.b2.forward_profiled(x2, names[1], on_op);
        let b = upsample(b, hw);
        on_op(names[1], "upsample");
        let c = self.b4a.forward_profiled(x4, names[2], on_op);
        let c = match &self.b4b {
            Some(m) => m.forward_profiled(c, names[3], on_op),
            None => c,
        };
        let c = upsample(c, hw);
        on_op(names[2], "upsample");
        let x = Tensor::cat(vec![a, b, c], 1);
        on_op(names[4], "cat");
        let x = self.fuse.forward(x);
        on_op(names[4], "fuse.conv");
        let x = self.act.forward(x);
        on_op(names[4], "fuse.relu");
        x
    }
}

/// The whole network.
#[derive(Module, Debug)]
pub struct LiRaNet {
    lidar: Vec<ConvRelu>,
    map: Vec<ConvRelu>,
    radar: Option<RadarFeatures>,
    radar_down: Vec<ConvRelu>,
    block1: Inception,
    down2: ConvRelu,
    block2: Inception,
    down3: ConvRelu,
    block3: Inception,
    lateral: Vec<Conv2d>,
    det_hidden: ConvRelu,
    det_out: Conv2d,
    traj_c1: ConvRelu,
    traj_c2: ConvRelu,
    traj_fc: Linear,
    traj_out: Linear,
    /// MultiPath anchors `[modes, T, 2]` (actor frame, m); not trained.
    anchors: Option<Param<Tensor<3>>>,
    act: Relu,
    modes: usize,
    waypoints: usize,
    roi_size_m: f64,
    roi_samples: usize,
    /// [`LiRaNetConfig::radar_first_scale`].
    radar_first_scale: bool,
}

/// The convolutions of one inception block, for the native CPU path ([`crate::model::native`]).
pub(crate) struct InceptionParts<'a> {
    pub b1: &'a Conv2d,
    pub b2: &'a Conv2d,
    pub b4a: &'a Conv2d,
    pub b4b: Option<&'a Conv2d>,
    pub fuse: &'a Conv2d,
}

/// The dense network's convolutions, for the native CPU path.
pub(crate) struct DenseParts<'a> {
    pub lidar: [&'a Conv2d; 3],
    pub map: [&'a Conv2d; 3],
    pub radar: Option<&'a RadarFeatures>,
    pub radar_down: Vec<&'a Conv2d>,
    pub block1: InceptionParts<'a>,
    pub down2: &'a Conv2d,
    pub block2: InceptionParts<'a>,
    pub down3: &'a Conv2d,
    pub block3: InceptionParts<'a>,
    pub lateral: [&'a Conv2d; 3],
    pub det_hidden: &'a Conv2d,
    pub det_out: &'a Conv2d,
}

/// The trajectory header's layers, for the native CPU path.
pub(crate) struct HeaderParts<'a> {
    pub c1: &'a Conv2d,
    pub c2: &'a Conv2d,
    pub fc: &'a Linear,
    pub out: &'a Linear,
    pub anchors: Option<Tensor<3>>,
    pub modes: usize,
    pub waypoints: usize,
    pub roi_size_m: f64,
    pub roi_samples: usize,
}

impl Inception {
    fn parts(&self) -> InceptionParts<'_> {
        InceptionParts { b1: &self.b1.conv, b2: &self.b2.conv, b4a: &self.b4a.conv, b4b: self.b4b.as_ref().map(|c| &c.conv), fuse: &self.fuse }
    }
}

/// Trajectory header output for N ROIs.
#[derive(Debug, Clone)]
pub struct TrajectoryOutput {
    /// `[N, modes, T, 4]`: x, y (actor frame, m), ln σx, ln σy.
    pub waypoints: Tensor<4>,
    /// `[N, modes]` mode logits.
    pub mode_logits: Tensor<2>,
}

impl LiRaNetConfig {
    /// The effective trajectory formulation.
    pub fn formulation(&self) -> TrajectoryFormulation {
        match self.trajectory {
            Some(f) => f,
            None if self.modes > 1 => TrajectoryFormulation::Mtp,
            None => TrajectoryFormulation::Single,
        }
    }

    /// Whether the radar features join the first scale ([`Self::radar_first_scale`]).
    pub fn radar_in_first_scale(&self) -> bool {
        self.radar_first_scale.unwrap_or(true)
    }

    /// The radar channels of the first scale's concatenation (0 without radar, or with the radar
    /// features in the second and third scales only).
    fn first_scale_radar_channels(&self) -> usize {
        if self.radar_sweeps > 0 && self.radar_in_first_scale() { self.radar_channels } else { 0 }
    }

    /// Builds the network on `device`.
    pub fn init(&self, device: &Device) -> LiRaNet {
        let [l1, l2, l3] = self.lidar_stem;
        let r = if self.radar_sweeps > 0 { self.radar_channels } else { 0 };
        let m = self.map_stem;
        let r1 = self.first_scale_radar_channels();
        let c_in = [l1 + m + r1, l2 + m + r, l3 + m + r];
        let [c1, c2, c3] = self.blocks;
        let f = self.features;
        let s = self.roi_samples;
        LiRaNet {
            lidar: vec![ConvRelu::new(self.lidar_channels, l1, 3, 2, device), ConvRelu::new(l1, l2, 3, 2, device), ConvRelu::new(l2, l3, 3, 2, device)],
            map: vec![ConvRelu::new(self.map_channels, m, 3, 2, device), ConvRelu::new(m, m, 3, 2, device), ConvRelu::new(m, m, 3, 2, device)],
            radar: (self.radar_sweeps > 0).then(|| RadarFeaturesConfig::new(self.radar_sweeps)
                    .with_output_dim(self.radar_channels)
                    .with_hidden(self.radar_hidden.unwrap_or(self.radar_spatial))
                    .with_spatial_dim(self.radar_spatial)
                    .with_temporal_hidden(self.radar_temporal)
                    .init(device)),
            radar_down: if self.radar_sweeps > 0 { vec![ConvRelu::new(r, r, 3, 2, device), ConvRelu::new(r, r, 3, 2, device)] } else { vec![] },
            block1: Inception::new(c_in, self.branch, c1, true, device),
            down2: ConvRelu::new(c1, c2, 3, 2, device),
            block2: Inception::new([c2, c2, c2], self.branch, c2, false, device),
            down3: ConvRelu::new(c2, c3, 3, 2, device),
            block3: Inception::new([c3, c3, c3], self.branch, c3, false, device),
            lateral: vec![Conv2dConfig::new([c1, f], [1, 1]).init(device), Conv2dConfig::new([c2, f], [1, 1]).init(device), Conv2dConfig::new([c3, f], [1, 1]).init(device)],
            det_hidden: ConvRelu::new(f, f, 3, 1, device),
            det_out: {
                // RetinaNet prior: the class logit starts at σ⁻¹(0.01) so that the focal loss of
                // the ~10⁴ background cells does not swamp the first steps.
                let mut c = Conv2dConfig::new([f, DET_CHANNELS], [1, 1]).init(device);
                let mut b = vec![0f32; DET_CHANNELS];
                b[0] = -(99f32.ln());
                c.bias = Some(burn::module::Param::from_tensor(Tensor::<1>::from_floats(b.as_slice(), device)));
                c
            },
            traj_c1: ConvRelu::new(f, f, 3, 2, device),
            traj_c2: ConvRelu::new(f, 2 * f, 3, 2, device),
            traj_fc: LinearConfig::new(2 * f * s.div_ceil(4) * s.div_ceil(4), 256).init(device),
            traj_out: LinearConfig::new(256, self.modes * (self.waypoints * 4 + 1)).init(device),
            anchors: (self.formulation() == TrajectoryFormulation::Multipath).then(|| Param::from_tensor(Tensor::<3>::zeros([self.modes, self.waypoints, 2], device)).set_require_grad(false)),
            act: Relu::new(),
            modes: self.modes,
            waypoints: self.waypoints,
            roi_size_m: self.roi_size_m,
            roi_samples: s,
            radar_first_scale: self.radar_in_first_scale(),
        }
    }

    /// Forward FLOPs (multiply-add = 2) of the dense part for a `[H, W]` lidar grid, a radar grid
    /// `[Hr, Wr]` with K neighbours, plus `objects` trajectory ROIs. The radar MLPs are counted
    /// as if every slot were associated (an upper bound: they run on the associated slots only).
    pub fn flops(&self, lidar_hw: [usize; 2], radar_hw: [usize; 2], k: usize, objects: usize) -> u64 {
        let conv = |cin: usize, cout: usize, kk: usize, hw: [usize; 2]| 2 * (cin * cout * kk * kk * hw[0] * hw[1]) as u64;
        let half = |hw: [usize; 2]| [hw[0].div_ceil(2), hw[1].div_ceil(2)];
        let s1 = half(lidar_hw);
        let s2 = half(s1);
        let s3 = half(s2);
        let [l1, l2, l3] = self.lidar_stem;
        let m = self.map_stem;
        let r = if self.radar_sweeps > 0 { self.radar_channels } else { 0 };
        let mut f = conv(self.lidar_channels, l1, 3, s1) + conv(l1, l2, 3, s2) + conv(l2, l3, 3, s3);
        f += conv(self.map_channels, m, 3, s1) + conv(m, m, 3, s2) + conv(m, m, 3, s3);
        if r > 0 {
            let slots = (self.radar_sweeps * radar_hw[0] * radar_hw[1] * k) as u64;
            let (g, gh) = (self.radar_spatial, self.radar_hidden.unwrap_or(self.radar_spatial));
            f += slots * 2 * (7 * gh + gh * g) as u64;
            let cells = (radar_hw[0] * radar_hw[1]) as u64;
            let th = self.radar_temporal.unwrap_or(r);
            f += cells * 2 * (self.radar_sweeps * g * th + th * r) as u64;
            f += conv(r, r, 3, s2) + conv(r, r, 3, s3);
        }
        let (b, [c1, c2, c3]) = (self.branch, self.blocks);
        let r1 = self.first_scale_radar_channels();
        f += conv(l1 + m + r1, b, 3, s1) + conv(l2 + m + r, b, 3, s2) + conv(l3 + m + r, b, 3, s3) + conv(3 * b, c1, 1, s1);
        let s4 = half(s3);
        let s5 = half(s4);
        f += conv(c1, c2, 3, s2) + conv(c2, b, 3, s2) + conv(c2, b, 3, s3) + conv(c2, b, 3, s3) + conv(b, b, 3, s4) + conv(3 * b, c2, 1, s2);
        f += conv(c2, c3, 3, s3) + conv(c3, b, 3, s3) + conv(c3, b, 3, s4) + conv(c3, b, 3, s4) + conv(b, b, 3, s5) + conv(3 * b, c3, 1, s3);
        let ft = self.features;
        f += conv(c1, ft, 1, s1) + conv(c2, ft, 1, s2) + conv(c3, ft, 1, s3);
        f += conv(ft, ft, 3, s1) + conv(ft, DET_CHANNELS, 1, s1);
        let s = self.roi_samples;
        let q = s.div_ceil(2);
        let per_obj = conv(ft, ft, 3, [q, q]) + conv(ft, 2 * ft, 3, [q.div_ceil(2), q.div_ceil(2)]) + 2 * (2 * ft * q.div_ceil(2) * q.div_ceil(2) * 256) as u64 + 2 * (256 * self.modes * (self.waypoints * 4 + 1)) as u64;
        f + objects as u64 * per_obj
    }
}

impl LiRaNet {
    /// The dense network's convolutions (for the native CPU path).
    pub(crate) fn parts(&self) -> DenseParts<'_> {
        fn c3(v: &[ConvRelu]) -> [&Conv2d; 3] {
            [&v[0].conv, &v[1].conv, &v[2].conv]
        }
        DenseParts {
            lidar: c3(&self.lidar),
            map: c3(&self.map),
            radar: self.radar.as_ref(),
            radar_down: self.radar_down.iter().map(|c| &c.conv).collect(),
            block1: self.block1.parts(),
            down2: &self.down2.conv,
            block2: self.block2.parts(),
            down3: &self.down3.conv,
            block3: self.block3.parts(),
            lateral: [&self.lateral[0], &self.lateral[1], &self.lateral[2]],
            det_hidden: &self.det_hidden.conv,
            det_out: &self.det_out,
        }
    }

    /// The trajectory header's layers (for the native CPU path).
    pub(crate) fn header_parts(&self) -> HeaderParts<'_> {
        HeaderParts {
            c1: &self.traj_c1.conv,
            c2: &self.traj_c2.conv,
            fc: &self.traj_fc,
            out: &self.traj_out,
            anchors: self.anchors(),
            modes: self.modes,
            waypoints: self.waypoints,
            roi_size_m: self.roi_size_m,
            roi_samples: self.roi_samples,
        }
    }

    /// Whether the radar features join the first scale ([`LiRaNetConfig::radar_first_scale`]).
    pub fn radar_first_scale(&self) -> bool {
        self.radar_first_scale
    }

    /// The same network with the radar features left out of the first scale: block 1's first
    /// branch keeps its weights on the lidar and map channels and drops those on the radar
    /// channels (the last `radar_channels` of its input); every other weight is unchanged. The
    /// start of a fine-tune to the narrower shape. `None` when the network has no radar or its
    /// first scale has none already.
    pub fn without_first_scale_radar(mut self) -> Option<LiRaNet> {
        if self.radar.is_none() || !self.radar_first_scale {
            return None;
        }
        let r = self.radar_down.first()?.conv.weight.val().dims()[0];
        let w = self.block1.b1.conv.weight.val();
        let [co, ci, kh, kw] = w.dims();
        let keep = ci.checked_sub(r)?;
        // (Detached: the slice of a tracked weight is not a leaf, and a parameter must be one.)
        self.block1.b1.conv.weight = Param::from_tensor(w.slice([0..co, 0..keep, 0..kh, 0..kw]).detach());
        self.radar_first_scale = false;
        Some(self)
    }

    /// The radar feature module's output for one frame, channels-first `[R, Hr, Wr]` (`None`
    /// when the network has no radar or the batch is not one frame).
    pub fn radar_features(&self, input: &RadarBatch) -> Option<(Vec<f32>, [usize; 3])> {
        let radar = self.radar.as_ref()?;
        let t = radar.forward(input);
        let [b, c, h, w] = t.dims();
        if b != 1 {
            return None;
        }
        let v = t.into_data().convert::<f32>().try_into_vec::<f32>().ok()?;
        Some((v, [c, h, w]))
    }

    /// Trajectory modes.
    pub fn modes(&self) -> usize {
        self.modes
    }

    /// The MultiPath anchors `[modes, T, 2]`, when the network has them.
    pub fn anchors(&self) -> Option<Tensor<3>> {
        self.anchors.as_ref().map(|a| a.val())
    }

    /// Replaces the MultiPath anchors (`[modes, T, 2]`, actor frame, m). Refused (returns
    /// `false`) when the network is not MultiPath or the shape differs.
    pub fn set_anchors(&mut self, anchors: Tensor<3>) -> bool {
        match &self.anchors {
            Some(a) if a.val().dims() == anchors.dims() => {
                self.anchors = Some(Param::from_tensor(anchors).set_require_grad(false));
                true
            }
            _ => false,
        }
    }

    /// Dense forward: `lidar [B, L·Z, H, W]`, the sparse radar slots (ignored when radar is
    /// off), `map [B, C, H, W]` →
    /// (detection map `[B, 7, H/2, W/2]`, backbone features `[B, F, H/2, W/2]`).
    pub fn forward(&self, lidar: Tensor<4>, radar_input: Option<&RadarBatch>, map: Tensor<4>) -> (Tensor<4>, Tensor<4>) {
        let l1 = self.lidar[0].forward(lidar);
        let l2 = self.lidar[1].forward(l1.clone());
        let l3 = self.lidar[2].forward(l2.clone());
        let m1 = self.map[0].forward(map);
        let m2 = self.map[1].forward(m1.clone());
        let m3 = self.map[2].forward(m2.clone());
        let hw1 = [l1.dims()[2], l1.dims()[3]];
        let (mut x1, mut x2, mut x3) = (vec![l1, m1], vec![l2, m2], vec![l3, m3]);
        if let (Some(radar), Some(input)) = (&self.radar, radar_input) {
            let r1 = upsample(radar.forward(input), hw1);
            let r2 = self.radar_down[0].forward(r1.clone());
            let r3 = self.radar_down[1].forward(r2.clone());
            if self.radar_first_scale {
                x1.push(r1);
            }
            x2.push(r2);
            x3.push(r3);
        }
        let b1 = self.block1.forward(Tensor::cat(x1, 1), Tensor::cat(x2, 1), Tensor::cat(x3, 1));
        let d2 = self.down2.forward(b1.clone());
        let b2 = self.block2.forward(d2.clone(), d2.clone(), d2);
        let d3 = self.down3.forward(b2.clone());
        let b3 = self.block3.forward(d3.clone(), d3.clone(), d3);
        // Feature pyramid: top-down, nearest up-sampling, lateral 1×1 convolutions.
        let p3 = self.lateral[2].forward(b3);
        let p2 = self.lateral[1].forward(b2.clone()) + upsample(p3, [b2.dims()[2], b2.dims()[3]]);
        let p1 = self.act.forward(self.lateral[0].forward(b1) + upsample(p2, hw1));
        let det = self.det_out.forward(self.det_hidden.forward(p1.clone()));
        (det, p1)
    }

    /// [`Self::forward`] with the same ops in the same order (outputs bit-identical, see the
    /// tests), calling `on_op(layer, op)` as each op ends: for per-layer profiling
    /// (`tools/examples/forward_layers.rs`). On an eager backend (flex), the time between two
    /// calls is that op's time.
    #[doc(hidden)]
    pub fn forward_profiled(&self, lidar: Tensor<4>, radar_input: Option<&RadarBatch>, map: Tensor<4>, on_op: &mut dyn FnMut(&'static str, &'static str)) -> (Tensor<4>, Tensor<4>) {
        let l1 = self.lidar[0].forward_profiled(lidar, "lidar_stem1", on_op);
        let l2 = self.lidar[1].forward_profiled(l1.clone(), "lidar_stem2", on_op);
        let l3 = self.lidar[2].forward_profiled(l2.clone(), "lidar_stem3", on_op);
        let m1 = self.map[0].forward_profiled(map, "map_stem1", on_op);
        let m2 = self.map[1].forward_profiled(m1.clone(), "map_stem2", on_op);
        let m3 = self.map[2].forward_profiled(m2.clone(), "map_stem3", on_op);
        let hw1 = [l1.dims()[2], l1.dims()[3]];
        let (mut x1, mut x2, mut x3) = (vec![l1, m1], vec![l2, m2], vec![l3, m3]);
        if let (Some(radar), Some(input)) = (&self.radar, radar_input) {
            let r = radar.forward(input);
            on_op("radar_mlp", "radar");
            let r1 = upsample(r, hw1);
            on_op("radar_mlp", "upsample");
            let r2 = self.radar_down[0].forward_profiled(r1.clone(), "radar_down1", on_op);
            let r3 = self.radar_down[1].forward_profiled(r2.clone(), "radar_down2", on_op);
            if self.radar_first_scale {
                x1.push(r1);
            }
            x2.push(r2);
            x3.push(r3);
        }
        let (x1, x2, x3) = (Tensor::cat(x1, 1), Tensor::cat(x2, 1), Tensor::cat(x3, 1));
        on_op("stem_cat", "cat");
        let b1 = self.block1.forward_profiled(x1, x2, x3, ["block1.b1", "block1.b2", "block1.b4a", "block1.b4b", "block1"], on_op);
        let d2 = self.down2.forward_profiled(b1.clone(), "down2", on_op);
        let b2 = self.block2.forward_profiled(d2.clone(), d2.clone(), d2, ["block2.b1", "block2.b2", "block2.b4a", "block2.b4b", "block2"], on_op);
        let d3 = self.down3.forward_profiled(b2.clone(), "down3", on_op);
        let b3 = self.block3.forward_profiled(d3.clone(), d3.clone(), d3, ["block3.b1", "block3.b2", "block3.b4a", "block3.b4b", "block3"], on_op);
        let p3 = self.lateral[2].forward(b3);
        on_op("fpn.lateral3", "conv");
        let l2 = self.lateral[1].forward(b2.clone());
        on_op("fpn.lateral2", "conv");
        let u3 = upsample(p3, [b2.dims()[2], b2.dims()[3]]);
        on_op("fpn.lateral2", "upsample");
        let p2 = l2 + u3;
        on_op("fpn.lateral2", "add");
        let l1 = self.lateral[0].forward(b1);
        on_op("fpn.lateral1", "conv");
        let u2 = upsample(p2, hw1);
        on_op("fpn.lateral1", "upsample");
        let p1 = l1 + u2;
        on_op("fpn.lateral1", "add");
        let p1 = self.act.forward(p1);
        on_op("fpn.lateral1", "relu");
        let h = self.det_hidden.forward_profiled(p1.clone(), "det_hidden", on_op);
        let det = self.det_out.forward(h);
        on_op("det_out", "conv");
        (det, p1)
    }

    /// Trajectory header on rotated ROIs of the backbone features (`extent`: the backbone grid's
    /// metric extent).
    pub fn trajectories(&self, features: Tensor<4>, extent: GridExtent, rois: &[Roi]) -> TrajectoryOutput {
        let device = features.device();
        let n = rois.len();
        let (m, t) = (self.modes, self.waypoints);
        if n == 0 {
            return TrajectoryOutput { waypoints: Tensor::zeros([0, m, t, 4], &device), mode_logits: Tensor::zeros([0, m], &device) };
        }
        let crops = rotated_roi_crop(features, extent, rois, self.roi_size_m, self.roi_samples);
        let x = self.traj_c2.forward(self.traj_c1.forward(crops));
        let [_, c, h, w] = x.dims();
        let x = self.act.forward(self.traj_fc.forward(x.reshape([n, c * h * w])));
        let out = self.traj_out.forward(x); // [N, m·(4T + 1)]
        let wp = out.clone().slice([0..n, 0..m * t * 4]).reshape([n, m, t, 4]);
        let wp = match &self.anchors {
            // MultiPath: the header regresses offsets from the fixed anchors.
            Some(a) => {
                let xy = wp.clone().slice([0..n, 0..m, 0..t, 0..2]) + a.val().detach().reshape([1, m, t, 2]);
                Tensor::cat(vec![xy, wp.slice([0..n, 0..m, 0..t, 2..4])], 3)
            }
            None => wp,
        };
        let logits = out.slice([0..n, m * t * 4..m * (t * 4 + 1)]);
        TrajectoryOutput { waypoints: wp, mode_logits: logits }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny(radar: usize) -> LiRaNetConfig {
        LiRaNetConfig::new(10, 3, radar).with_lidar_stem([8, 8, 8]).with_map_stem(4).with_blocks([8, 8, 8]).with_branch(4).with_features(8).with_radar_channels(4).with_roi_samples(8)
    }

    #[test]
    fn dense_and_trajectory_shapes_with_and_without_radar() {
        let d = Device::flex();
        for radar in [0, 2] {
            let net = tiny(radar).init(&d);
            let lidar = Tensor::<4>::zeros([1, 10, 32, 32], &d);
            let map = Tensor::<4>::zeros([1, 3, 32, 32], &d);
            let mut slots = crate::model::input::RadarSlots::new(1, radar, 8, 8);
            if radar > 0 {
                slots.push(0, 1, 9, &[1.0, 2.0, 3.0, 0.5, -0.5, 0.1, 0.2]);
            }
            let rf = slots.into_batch(&d);
            let (det, feats) = net.forward(lidar, (radar > 0).then_some(&rf), map);
            assert_eq!(det.dims(), [1, DET_CHANNELS, 16, 16]);
            assert_eq!(feats.dims(), [1, 8, 16, 16]);
            let ext = GridExtent { x_min: -6.4, x_max: 6.4, y_min: -6.4, y_max: 6.4 };
            let out = net.trajectories(feats, ext, &[Roi { batch: 0, x: 1.0, y: 0.5, yaw: 0.3 }, Roi { batch: 0, x: -2.0, y: 0.0, yaw: 2.0 }]);
            assert_eq!(out.waypoints.dims(), [2, 1, 6, 4]);
            assert_eq!(out.mode_logits.dims(), [2, 1]);
        }
    }

    /// Leaving the radar out of the first scale drops block 1's first-branch weights on the
    /// radar channels and nothing else: with those weights zero in the original, the converted
    /// network gives the original's outputs; its shape is that of a network built without radar
    /// in the first scale; its FLOPs are lower by exactly that part of the branch.
    #[test]
    fn without_first_scale_radar_drops_block_1s_radar_weights_and_nothing_else() {
        let d = Device::flex();
        let cfg = tiny(2); // lidar stem 8 + map stem 4 + radar 4 into block 1's first branch
        let mut net = cfg.init(&d);
        let w = net.block1.b1.conv.weight.val();
        let [co, ci, kh, kw] = w.dims();
        assert_eq!(ci, 8 + 4 + 4);
        let mask: Vec<f32> = (0..co * ci * kh * kw).map(|i| if (i / (kh * kw)) % ci >= 12 { 0.0 } else { 1.0 }).collect();
        net.block1.b1.conv.weight = Param::from_tensor(w * Tensor::<1>::from_floats(mask.as_slice(), &d).reshape([co, ci, kh, kw]));
        let lidar = Tensor::<4>::random([1, 10, 32, 32], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
        let map = Tensor::<4>::random([1, 3, 32, 32], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
        let mut slots = crate::model::input::RadarSlots::new(1, 2, 8, 8);
        for cell in [0, 9, 27, 63] {
            slots.push(0, cell % 2, cell, &[1.0, 2.0, 3.0, 0.5, -0.5, 0.1, 0.2]);
        }
        let rf = slots.into_batch(&d);
        let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
        let max_diff = |a: &[f32], b: &[f32]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0f32, f32::max);
        let (det, feats) = net.forward(lidar.clone(), Some(&rf), map.clone());
        let narrow = net.clone().without_first_scale_radar().expect("a radar network with radar in its first scale");
        assert!(net.radar_first_scale() && !narrow.radar_first_scale());
        let nw = narrow.block1.b1.conv.weight.val();
        assert_eq!(nw.dims(), [co, 12, kh, kw]);
        assert_eq!(nw.into_data().try_to_vec::<f32>().unwrap(), net.block1.b1.conv.weight.val().slice([0..co, 0..12, 0..kh, 0..kw]).into_data().try_to_vec::<f32>().unwrap());
        let (det_n, feats_n) = narrow.forward(lidar, Some(&rf), map);
        let (dd, df) = (max_diff(&v(det.clone()), &v(det_n)), max_diff(&v(feats), &v(feats_n)));
        assert!(dd <= 1e-5 && df <= 1e-5, "detection map differs by {dd}, features by {df}");
        assert!(v(det).iter().any(|x| x.abs() > 1e-3), "a network that outputs zeros tests nothing");
        assert_eq!(narrow.num_params(), cfg.clone().with_radar_first_scale(Some(false)).init(&d).num_params());
        assert_eq!(net.num_params() - narrow.num_params(), co * 4 * kh * kw);
        assert!(narrow.without_first_scale_radar().is_none(), "a second conversion");
        assert!(tiny(0).init(&d).without_first_scale_radar().is_none(), "a network without radar");
        // FLOPs: a 32 × 32 lidar grid, its first scale 16 × 16; the 4 radar channels' part of
        // the 3 × 3 branch (4 outputs) there.
        let (wide, thin) = (cfg.flops([32, 32], [8, 8], 1, 0), cfg.with_radar_first_scale(Some(false)).flops([32, 32], [8, 8], 1, 0));
        assert_eq!(wide - thin, 2 * 4 * 4 * 9 * 16 * 16);
    }

    #[test]
    fn profiled_forward_is_bit_identical_to_forward() {
        let d = Device::flex();
        for radar in [0, 2] {
            let net = tiny(radar).init(&d);
            let lidar = Tensor::<4>::random([1, 10, 32, 32], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
            let map = Tensor::<4>::random([1, 3, 32, 32], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
            let mut slots = crate::model::input::RadarSlots::new(1, radar, 8, 8);
            if radar > 0 {
                slots.push(0, 1, 9, &[1.0, 2.0, 3.0, 0.5, -0.5, 0.1, 0.2]);
            }
            let rf = slots.into_batch(&d);
            let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
            let (det, feats) = net.forward(lidar.clone(), (radar > 0).then_some(&rf), map.clone());
            let mut ops = Vec::new();
            let (det_p, feats_p) = net.forward_profiled(lidar, (radar > 0).then_some(&rf), map, &mut |l, o| ops.push((l, o)));
            assert_eq!(v(det), v(det_p));
            assert_eq!(v(feats), v(feats_p));
            assert_eq!(ops.iter().filter(|(_, o)| *o == "conv" || *o == "fuse.conv" || *o == "radar").count(), if radar > 0 { 30 } else { 27 });
        }
    }

    #[test]
    fn multipath_waypoints_are_the_anchors_plus_the_regressed_offsets() {
        let d = Device::flex();
        let mut net = tiny(0).with_modes(2).with_trajectory(Some(TrajectoryFormulation::Multipath)).init(&d);
        let feats = Tensor::<4>::random([1, 8, 16, 16], burn::tensor::Distribution::Uniform(0.0, 1.0), &d);
        let ext = GridExtent { x_min: -6.4, x_max: 6.4, y_min: -6.4, y_max: 6.4 };
        let rois = [Roi { batch: 0, x: 1.0, y: 0.5, yaw: 0.3 }, Roi { batch: 0, x: -2.0, y: 0.0, yaw: 2.0 }];
        let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
        let base = v(net.trajectories(feats.clone(), ext, &rois).waypoints); // zero anchors
        let a: Vec<f32> = (0..2 * 6 * 2).map(|i| i as f32 - 7.0).collect();
        assert!(net.set_anchors(Tensor::<1>::from_floats(a.as_slice(), &d).reshape([2, 6, 2])));
        assert!(!net.set_anchors(Tensor::<3>::zeros([3, 6, 2], &d)), "wrong shape refused");
        let shifted = v(net.trajectories(feats, ext, &rois).waypoints);
        for n in 0..2 {
            for m in 0..2 {
                for t in 0..6 {
                    let i = ((n * 2 + m) * 6 + t) * 4;
                    let anchor = [a[(m * 6 + t) * 2], a[(m * 6 + t) * 2 + 1]];
                    assert!((shifted[i] - base[i] - anchor[0]).abs() < 1e-5 && (shifted[i + 1] - base[i + 1] - anchor[1]).abs() < 1e-5);
                    assert_eq!((shifted[i + 2], shifted[i + 3]), (base[i + 2], base[i + 3]), "scales do not depend on the anchors");
                }
            }
        }
        // Single and MTP networks have no anchors to set.
        assert!(!tiny(0).with_modes(2).init(&d).set_anchors(Tensor::<3>::zeros([2, 6, 2], &d)));
    }

    #[test]
    fn compact_preset_network_fits_the_flop_budget() {
        // The compact preset: 30 occupancy channels on 200 × 200, radar 100 × 100 × K = 1, 3 map
        // channels; budget 1.4 GFLOP (≈ 40 ms at the 36 GFLOP/s measured for flex on 2 cores).
        let with = LiRaNetConfig::new(30, 3, 5).flops([200, 200], [100, 100], 1, 30);
        let without = LiRaNetConfig::new(30, 3, 0).flops([200, 200], [100, 100], 1, 30);
        println!("compact network: {with} FLOP with radar, {without} without");
        assert!(with < 1_400_000_000, "{with} FLOP");
        assert!(with > without && (with - without) as f64 / (without as f64) < 0.15, "radar adds {}", with - without);
    }
}
