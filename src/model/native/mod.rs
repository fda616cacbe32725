//! The native CPU path of the dense network (issue 12): the same layers as
//! [`super::network::LiRaNet::forward`], on channels-last activations, with the weights copied out
//! of the burn module once and laid out for the gemm.
//!
//! Why: burn-flex makes every convolution's input contiguous NCHW, copies it to NHWC, runs im2col
//! and a gemm and scatters the result back to NCHW — per layer (docs/PROFILE.md: the copies,
//! im2col and allocations were half the forward). Here activations stay NHWC from the inputs to
//! the outputs; the first lidar stem reads the channels-first occupancy as it is, value by value
//! over its set voxels ([`ConvLayer::forward_sparse_chw`]); the other 3×3 convolutions read a
//! zero-padded slab of their input rows as a sliding window (no im2col), the rest tile their
//! im2col so that each tile is still in cache for the product; the product (`gemm.rs`) reads
//! its left operand where it lies (no packing), applies bias and ReLU as it stores, and writes
//! straight into a channel slice of its destination — up-sampled, for a block's coarser
//! branches — so the concatenations and the nearest up-samplings of the blocks cost no pass of
//! their own. The activation buffers come from a [`Pool`] that the previous forward gave them
//! back to. SIMD through `pulp` (runtime dispatch), no `unsafe` here; rows split across rayon's
//! threads.
//!
//! The trajectory header runs here too ([`NativeHeader`]): rotated bilinear crops of the
//! channels-last features, the crops' convolutions, the linear layers as gemms.
//!
//! The radar feature module runs here too ([`NativeRadar`]): its MLPs on the radar graph's
//! associated pairs where the features stage left them, no upload, the output channels-last.
//!
//! burn stays the reference (the tests hold this path within 1e-5 of it), the training path and
//! the GPU path. The config's `cpu_engine` picks the path for `device: cpu` (`native`, the
//! default, or `burn`).

mod conv;
mod gemm;
mod header;
mod radar;
mod small;

pub use conv::{Act, ConvLayer, Pool, View};
pub use header::{HeaderOutput, NativeHeader};
pub use radar::NativeRadar;

use conv::{NearestMaps, add_resized, copy_run, relu, resize_into};
use small::SmallConv;

use super::network::LiRaNet;
use crate::features::BevInputs;

/// A burn tensor's values as f32 (`None` when they cannot be read back).
pub(crate) fn floats<const D: usize>(t: burn::prelude::Tensor<D>) -> Option<Vec<f32>> {
    t.into_data().convert::<f32>().try_into_vec::<f32>().ok()
}

/// Conv + ReLU, or a plain conv.
#[derive(Debug, Clone)]
struct Layer {
    conv: ConvLayer,
    relu: bool,
}

impl Layer {
    fn out_hw(&self, h: usize, w: usize) -> (usize, usize) {
        self.conv.out_hw(h, w)
    }
    fn forward(&self, x: View<'_>, pool: &Pool) -> Act {
        let (h, w) = self.out_hw(x.h, x.w);
        self.conv.forward_in(x, self.relu, pool.act(h, w, self.conv.cout))
    }
    fn forward_into(&self, x: View<'_>, dst: &mut Act, off: usize) {
        let ldc = dst.c;
        self.conv.forward_into(x, &mut dst.data, ldc, off, self.relu);
    }
    /// Into channels `off ..` of `dst` (`[h, w, ·]`), the output nearest-resized to `[h, w]` as
    /// it is stored (no larger than `dst`).
    fn forward_into_resized(&self, x: View<'_>, dst: &mut Act, off: usize, to: (usize, usize)) {
        let ldc = dst.c;
        self.conv.forward_into_resized(x, &mut dst.data, ldc, off, self.relu, to);
    }
}

#[derive(Debug, Clone)]
struct Block {
    b1: Layer,
    b2: Layer,
    b4a: Layer,
    b4b: Option<Layer>,
    fuse: Layer,
    branch: usize,
}

impl Block {
    /// The block on its three inputs (the same view three times but for block 1), at `x1`'s size.
    /// `names` are its layers' names for `mark` (b1, b2, b4a, b4b, fuse: [`NativeDense::forward_marked`]).
    /// `x1_extra`: more channels of `x1` kept apart (the radar features beside the first
    /// scale's stems: the first branch reads `[x1 | x1_extra]`).
    #[allow(clippy::too_many_arguments)]
    fn forward(&self, x1: View<'_>, x1_extra: Option<View<'_>>, x2: View<'_>, x4: View<'_>, pool: &Pool, names: [&'static str; 5], mark: &mut dyn FnMut(&'static str, &'static str)) -> Act {
        let (h, w) = self.b1.out_hw(x1.h, x1.w);
        let b = self.branch;
        // Every channel of the concatenation is written by one of the three branches.
        let mut cat = pool.act(h, w, 3 * b);
        match x1_extra {
            Some(e) => {
                let ldc = cat.c;
                self.b1.conv.forward_into_cat(x1, e, &mut cat.data, ldc, 0, self.b1.relu);
            }
            None => self.b1.forward_into(x1, &mut cat, 0),
        }
        mark(names[0], "conv");
        let mut branch_into = |layers: &[(&Layer, &'static str)], x: View<'_>, cat: &mut Act, off: usize| {
            // The last layer writes straight into the slice, up-sampled to the block's size as
            // it stores (the branches at a coarser scale); the ones before it through
            // temporaries.
            let mut t: Option<Act> = None;
            for (i, &(l, name)) in layers.iter().enumerate() {
                let input = t.as_ref().map_or(x, |a| a.view());
                if i + 1 == layers.len() {
                    let (oh, ow) = l.out_hw(input.h, input.w);
                    if oh <= h && ow <= w {
                        l.forward_into_resized(input, cat, off, (h, w));
                        mark(name, "conv+resize");
                    } else {
                        let next = l.forward(input, pool);
                        mark(name, "conv");
                        let ldc = cat.c;
                        resize_into(next.view(), h, w, &mut cat.data, ldc, off);
                        mark(name, "resize");
                        pool.give_act(next);
                    }
                } else {
                    let next = l.forward(input, pool);
                    mark(name, "conv");
                    if let Some(t) = t.replace(next) {
                        pool.give_act(t);
                    }
                    continue;
                }
            }
            if let Some(t) = t {
                pool.give_act(t);
            }
        };
        branch_into(&[(&self.b2, names[1])], x2, &mut cat, b);
        match &self.b4b {
            Some(l) => branch_into(&[(&self.b4a, names[2]), (l, names[3])], x4, &mut cat, 2 * b),
            None => branch_into(&[(&self.b4a, names[2])], x4, &mut cat, 2 * b),
        }
        let out = self.fuse.forward(cat.view(), pool);
        mark(names[4], "fuse.conv");
        pool.give_act(cat);
        out
    }
}

/// The dense network's weights in the native layout.
#[derive(Debug, Clone)]
pub struct NativeDense {
    lidar: [Layer; 3],
    map: [Layer; 3],
    radar: Option<NativeRadar>,
    radar_down: Vec<Layer>,
    /// The radar down-convolutions on the direct path ([`SmallConv`]; empty when they are too
    /// wide for it, then `radar_down` runs them).
    radar_small: Vec<SmallConv>,
    block1: Block,
    down2: Layer,
    block2: Block,
    down3: Layer,
    block3: Block,
    lateral: [Layer; 3],
    det_hidden: Layer,
    det_out: Layer,
    radar_channels: usize,
    /// Whether the radar features join the first scale ([`LiRaNetConfig::radar_in_first_scale`]:
    /// block 1's first branch then reads `[lidar | map | radar]`, else `[lidar | map]`).
    ///
    /// [`LiRaNetConfig::radar_in_first_scale`]: crate::model::network::LiRaNetConfig::radar_in_first_scale
    radar_first_scale: bool,
    header: NativeHeader,
    /// Activation buffers reused from one forward to the next.
    pool: Pool,
}

/// Where the dense forward's radar features come from.
enum RadarIn<'a> {
    /// No radar.
    None,
    /// The module's output, computed by the caller.
    Ready(&'a Act),
    /// The module on this graph, run here beside the first stems (the graph checked there too).
    Graph(&'a NativeRadar, &'a crate::features::radar::RadarGraph),
}

/// The input of a radar down-convolution.
#[derive(Clone, Copy)]
enum RadarDown<'a> {
    /// At the previous scale's size.
    Full(View<'a>),
    /// At half the previous scale's size (the module's output on the compact preset's radar
    /// grid), standing for its 2× nearest up-sampling ([`SmallConv::rows_into`], `upsampled`).
    Upsampled(View<'a>),
}

/// The dense network's outputs, channels-last.
#[derive(Debug, Clone)]
pub struct DenseOutput {
    /// `[h/2, w/2, 7]`: the detection map.
    pub det: Act,
    /// `[h/2, w/2, F]`: the backbone features the trajectory header crops.
    pub features: Act,
}

impl NativeDense {
    /// Copies the weights out of `net`; `None` when a layer is of a kind this path does not
    /// implement (then the caller keeps burn's path).
    pub fn new(net: &LiRaNet) -> Option<NativeDense> {
        let p = net.parts();
        let layer = |c: &burn::nn::conv::Conv2d, relu: bool| Some(Layer { conv: ConvLayer::from_burn(c)?, relu });
        let three = |v: [&burn::nn::conv::Conv2d; 3], relu: bool| -> Option<[Layer; 3]> { Some([layer(v[0], relu)?, layer(v[1], relu)?, layer(v[2], relu)?]) };
        let block = |b: super::network::InceptionParts<'_>| -> Option<Block> {
            Some(Block {
                b1: layer(b.b1, true)?,
                b2: layer(b.b2, true)?,
                b4a: layer(b.b4a, true)?,
                b4b: match b.b4b {
                    Some(c) => Some(layer(c, true)?),
                    None => None,
                },
                fuse: layer(b.fuse, true)?,
                branch: b.b1.weight.val().dims()[0],
            })
        };
        let radar_down = p.radar_down.iter().map(|c| layer(*c, true)).collect::<Option<Vec<_>>>()?;
        let radar_small = p.radar_down.iter().map(|c| SmallConv::from_burn(c)).collect::<Option<Vec<_>>>().unwrap_or_default();
        let radar_channels = radar_down.first().map_or(0, |l| l.conv.cin);
        let radar = match p.radar {
            Some(m) => Some(NativeRadar::from_burn(m)?),
            None => None,
        };
        if radar.as_ref().map_or(0, NativeRadar::output_dim) != radar_channels {
            return None;
        }
        let lidar_map1 = p.lidar[0].weight.val().dims()[0] + p.map[0].weight.val().dims()[0];
        let b1_in = p.block1.b1.weight.val().dims()[1];
        let radar_first_scale = match radar_channels {
            0 => false,
            r if b1_in == lidar_map1 + r => true,
            _ if b1_in == lidar_map1 => false,
            _ => return None,
        };
        let header = {
            let hp = net.header_parts();
            let c1 = ConvLayer::from_burn(hp.c1)?;
            let c2 = ConvLayer::from_burn(hp.c2)?;
            let (h1, w1) = c1.out_hw(hp.roi_samples, hp.roi_samples);
            let (h2, w2) = c2.out_hw(h1, w1);
            let dense = header::Dense::from_burn;
            let mut fc = dense(hp.fc)?;
            if fc.d_in != h2 * w2 * c2.cout {
                return None;
            }
            fc = header::Dense::new(NativeHeader::permute_fc_rows(&fc.w, fc.d_out, c2.cout, h2, w2), fc.b, fc.d_in, fc.d_out);
            let anchors = match hp.anchors {
                Some(a) => Some(floats(a)?),
                None => None,
            };
            NativeHeader { c1, c2, fc, out: dense(hp.out)?, anchors, modes: hp.modes, waypoints: hp.waypoints, roi_size_m: hp.roi_size_m, roi_samples: hp.roi_samples, kept: Default::default() }
        };
        Some(NativeDense {
            lidar: three(p.lidar, true)?,
            map: three(p.map, true)?,
            radar,
            radar_down,
            radar_small,
            block1: block(p.block1)?,
            down2: layer(p.down2, true)?,
            block2: block(p.block2)?,
            down3: layer(p.down3, true)?,
            block3: block(p.block3)?,
            lateral: three(p.lateral, false)?,
            det_hidden: layer(p.det_hidden, true)?,
            det_out: layer(p.det_out, false)?,
            radar_channels,
            radar_first_scale,
            header,
            pool: Pool::default(),
        })
    }

    /// The trajectory header.
    pub fn header(&self) -> &NativeHeader {
        &self.header
    }

    /// Radar feature channels the network takes (0 without radar).
    pub fn radar_channels(&self) -> usize {
        self.radar_channels
    }

    /// Scale `i` (1 or 2) of the stems' concatenation `[lidar | map | radar]` from scale `i − 1`'s:
    /// each modality's stem convolves its own part of the previous scale into its slice (the
    /// lidar and map parts in `prev`, the radar part `radar` in `prev` or kept apart; marked as
    /// one step, `("scale2" | "scale3", "stems")`).
    fn next_scale(&self, i: usize, prev: &Act, radar: Option<RadarDown<'_>>, mark: &mut dyn FnMut(&'static str, &'static str)) -> Act {
        let r = radar.map_or(0, |v| match v {
            RadarDown::Full(v) | RadarDown::Upsampled(v) => v.c,
        });
        let (lp, mp) = (self.lidar[i - 1].conv.cout, self.map[i - 1].conv.cout);
        let (lc, mc) = (self.lidar[i].conv.cout, self.map[i].conv.cout);
        let (h, w) = self.lidar[i].out_hw(prev.h, prev.w);
        // Every channel written by one of the stems.
        let mut x = self.pool.act(h, w, lc + mc + r);
        // The map stem on one thread, into a small activation of its own, beside the lidar
        // stem's tiles on the others; then copied into its slice of the concatenation. The
        // radar down-convolution (4 → 4 channels on the compact preset) runs in the lidar stem's
        // tiles, each tile's rows right after it stores them ([`SmallConv::rows_into`]): run
        // after the map stem on that one thread (as until 2026-12-25) it held the lidar tiles'
        // last round up by its whole time (`radar_share --as-run`: scale-2 stems +0.06 ms over
        // the radar-off network's, now +0.00–0.02). A layer the direct path does not take runs
        // after the map stem as before.
        let tiled = radar.and_then(|rd| self.radar_small.get(i - 1).map(|s| (rd, s)));
        let sc = mc + if tiled.is_some() { 0 } else { r };
        let mut side = self.pool.act(h, w, sc);
        let ldc = x.c;
        rayon::join(
            || match tiled {
                Some((rd, small)) => {
                    let (v, up) = match rd {
                        RadarDown::Full(v) => (v, false),
                        RadarDown::Upsampled(v) => (v, true),
                    };
                    assert_eq!(SmallConv::out_hw_of(v, up), (h, w), "the radar down-convolution's output differs from the lidar stem's");
                    let (lidar, relu) = (&self.lidar[i], self.radar_down[i - 1].relu);
                    let into = |y0: usize, rows: usize, dst: &mut [f32]| small.rows_into(v, up, y0, rows, dst, ldc, lc + mc, relu);
                    lidar.conv.forward_into_then(prev.slice(0, lp), &mut x.data, ldc, 0, lidar.relu, &into);
                }
                None => self.lidar[i].forward_into(prev.slice(0, lp), &mut x, 0),
            },
            || {
                let (ldc, map) = (side.c, &self.map[i]);
                map.conv.forward_into_here(prev.slice(lp, mp), &mut side.data, ldc, 0, map.relu);
                match radar.filter(|_| tiled.is_none()) {
                    Some(RadarDown::Full(v)) => {
                        let down = &self.radar_down[i - 1];
                        down.conv.forward_into_here(v, &mut side.data, ldc, mc, down.relu);
                    }
                    Some(RadarDown::Upsampled(_)) => unreachable!("an up-sampled radar input only goes to the direct path"),
                    None => {}
                }
            },
        );
        // (`copy_run`: a fixed-size copy for the usual widths, 8 + 4 on the compact preset, not a
        // `memcpy` call a pixel.)
        for (d, s) in x.data.chunks_exact_mut(ldc).zip(side.data.chunks_exact(sc)) {
            copy_run(&mut d[lc..lc + sc], s);
        }
        self.pool.give_act(side);
        const NAMES: [&str; 2] = ["scale2", "scale3"];
        mark(NAMES[i - 1], "stems");
        x
    }

    /// The radar feature module (`None` when the network has no radar).
    pub fn radar(&self) -> Option<&NativeRadar> {
        self.radar.as_ref()
    }

    /// The dense forward of one frame's built inputs, as `Pipeline::run` does it: the radar
    /// module on the inputs' radar graph, then [`Self::forward`] on the rasters.
    pub fn forward_bev(&self, inputs: &BevInputs) -> DenseOutput {
        self.forward_bev_marked(inputs, &mut |_, _| {})
    }

    /// [`Self::forward_bev`] calling `mark(layer, op)` as each step ends ([`Self::forward_marked`]'s
    /// steps, the first two stems and the radar module as one, `overlapped`: they run side by
    /// side), for per-layer timing (`tools/examples/forward_layers.rs --engine native`); the same
    /// computation.
    pub fn forward_bev_marked(&self, inputs: &BevInputs, mark: &mut dyn FnMut(&'static str, &'static str)) -> DenseOutput {
        self.forward_inputs(inputs, None, mark)
    }

    /// [`Self::forward_bev`] with the radar module's output on the inputs' graph computed by
    /// the caller when given (`radar`: [`NativeRadar::forward_graph`]'s, as `Pipeline::run`
    /// computes it in the features step); without it, as [`Self::forward_bev`].
    pub fn forward_bev_with(&self, inputs: &BevInputs, radar: Option<&Act>) -> DenseOutput {
        self.forward_inputs(inputs, radar, &mut |_, _| {})
    }

    /// [`Self::forward_bev_with`] calling `mark(layer, op)` as each step ends
    /// ([`Self::forward_bev_marked`]'s steps; with `radar` given, the first stems one after the
    /// other as `Pipeline::run` runs them): for `tools/examples/radar_share.rs --as-run`.
    #[doc(hidden)]
    pub fn forward_bev_with_marked(&self, inputs: &BevInputs, radar: Option<&Act>, mark: &mut dyn FnMut(&'static str, &'static str)) -> DenseOutput {
        self.forward_inputs(inputs, radar, mark)
    }

    /// The dense forward of built inputs: the radar features `radar` when given, else the
    /// radar module on the graph as the features stage left it (none when the inputs were
    /// built with radar off).
    fn forward_inputs(&self, inputs: &BevInputs, radar: Option<&Act>, mark: &mut dyn FnMut(&'static str, &'static str)) -> DenseOutput {
        let radar = match (&self.radar, radar) {
            (None, _) => RadarIn::None,
            (Some(_), Some(a)) => RadarIn::Ready(a),
            (Some(module), None) if inputs.radar.sweeps() > 0 => RadarIn::Graph(module, &inputs.radar),
            _ => RadarIn::None,
        };
        let (l, m) = (&inputs.lidar, &inputs.map);
        self.forward_from(&l.data, [l.shape[0], l.shape[1], l.shape[2]], &m.data, [m.shape[0], m.shape[1], m.shape[2]], radar, mark)
    }

    /// Gives a forward's outputs back for the next forward to reuse (optional: without it the
    /// next forward allocates two buffers afresh).
    pub fn recycle(&self, out: DenseOutput) {
        self.pool.give_act(out.det);
        self.pool.give_act(out.features);
    }

    /// Buffers kept for the next forward now.
    pub fn pooled_buffers(&self) -> usize {
        self.pool.kept()
    }

    /// The dense forward of [`LiRaNet::forward`] for one frame: `lidar` `[L·Z, h, w]` and `map`
    /// `[C, h, w]` channels-first (as the features stage makes them), `radar` the radar feature
    /// module's output `[hr, wr, R]` ([`NativeRadar::forward`]; `None` without radar).
    pub fn forward(&self, lidar: &[f32], lidar_chw: [usize; 3], map: &[f32], map_chw: [usize; 3], radar: Option<&Act>) -> DenseOutput {
        self.forward_marked(lidar, lidar_chw, map, map_chw, radar, &mut |_, _| {})
    }

    /// [`Self::forward`] calling `mark(layer, op)` as each step ends — the layer names of burn's
    /// `LiRaNet::forward_profiled` (`lidar_stem1`, `block1.b2`, `fpn.lateral1`, …) — for
    /// per-layer timing; the same computation.
    pub fn forward_marked(&self, lidar: &[f32], lidar_chw: [usize; 3], map: &[f32], map_chw: [usize; 3], radar: Option<&Act>, mark: &mut dyn FnMut(&'static str, &'static str)) -> DenseOutput {
        self.forward_from(lidar, lidar_chw, map, map_chw, radar.map_or(RadarIn::None, RadarIn::Ready), mark)
    }

    /// [`Self::forward_marked`] with the radar features given or computed here.
    fn forward_from(&self, lidar: &[f32], lidar_chw: [usize; 3], map: &[f32], map_chw: [usize; 3], radar: RadarIn<'_>, mark: &mut dyn FnMut(&'static str, &'static str)) -> DenseOutput {
        let pool = &self.pool;
        let chw = |data: &[f32], [c, h, w]: [usize; 3]| Act::from_chw_in(data, c, h, w, pool.take(c * h * w));
        // The lidar occupancy goes into the first lidar stem as it is (channels-first, mostly
        // zeros: `ConvLayer::forward_sparse_chw`); only the map is converted.
        let xm = chw(map, map_chw);
        mark("input", "to_channels_last");
        let r = if matches!(radar, RadarIn::None) { 0 } else { self.radar_channels };
        // The radar channels of the first scale's concatenation (none when the radar features
        // join the second and third scales only).
        let r1 = if self.radar_first_scale { r } else { 0 };
        let (l1c, m1c) = (self.lidar[0].conv.cout, self.map[0].conv.cout);
        // The three scales' concatenations [lidar | map | radar], each stem writing its slice.
        let (h1, w1) = self.lidar[0].out_hw(lidar_chw[1], lidar_chw[2]);
        // The radar features at the first scale's size stay where the module (or the caller)
        // left them: the first block's first branch reads `[x1 | radar]` through its slab and
        // radar_down1 reads them alone, so they are never copied into the concatenation.
        let radar_hw = match &radar {
            RadarIn::None => None,
            RadarIn::Ready(a) => Some((a.h, a.w)),
            RadarIn::Graph(_, graph) => Some(graph.grid),
        };
        let apart = r1 > 0 && radar_hw == Some((h1, w1)) && self.block1.b1.conv.takes_two_parts(w1);
        let n1 = l1c + m1c + if apart { 0 } else { r1 };
        let mut x1 = pool.act(h1, w1, n1); // every channel written below
        let ldc1 = x1.c;
        // With the module's output given and not kept apart, the map stem's tiles resize it into
        // the concatenation; computed here (beside the stems), a pass of its own does after.
        let resize_in_map_stem = matches!(radar, RadarIn::Ready(_)) && !apart && r1 > 0;
        let computed = match radar {
            // The radar module beside the first two stems (neither reads the other's output):
            // each is split across the threads, and what one leaves idle (the radar bands'
            // uneven ends, the stems' row bands) the other's tasks fill.
            RadarIn::Graph(module, graph) => {
                let stems = |x1: &mut Act| {
                    self.lidar[0].conv.forward_sparse_chw(lidar, lidar_chw, &mut x1.data, ldc1, 0, self.lidar[0].relu);
                    self.map[0].forward_into(xm.view(), x1, l1c);
                };
                // (The graph's check is on the module's side too: `forward_graph`.)
                let (out, ()) = rayon::join(|| module.forward_graph(graph), || stems(&mut x1));
                mark("stems+radar_module", "overlapped");
                Some((module, out))
            }
            _ => {
                self.lidar[0].conv.forward_sparse_chw(lidar, lidar_chw, &mut x1.data, ldc1, 0, self.lidar[0].relu);
                mark("lidar_stem1", "sparse_conv");
                match radar {
                    // The radar features resized into their slice of the concatenation by each
                    // of the map stem's tiles right after it stores its rows (the same pixels,
                    // still in that core's cache; a pass of its own over the 1.8 MB
                    // concatenation cost ~0.04 ms).
                    RadarIn::Ready(ra) if resize_in_map_stem => {
                        let maps = NearestMaps::new(ra.view(), h1, w1);
                        let map = &self.map[0];
                        let into = |y0: usize, rows: usize, dst: &mut [f32]| maps.rows_into(ra.view(), y0, rows, dst, ldc1, l1c + m1c);
                        map.conv.forward_into_then(xm.view(), &mut x1.data, ldc1, l1c, map.relu, &into);
                        mark("map_stem1", "conv"); // (the resize included)
                    }
                    _ => {
                        self.map[0].forward_into(xm.view(), &mut x1, l1c);
                        mark("map_stem1", "conv");
                    }
                }
                None
            }
        };
        let ra = match (&radar, &computed) {
            (RadarIn::Ready(a), _) => Some(*a),
            (_, Some((_, a))) => Some(a),
            _ => None,
        };
        if let Some(ra) = ra {
            assert_eq!(ra.c, r, "radar features have {} channels, the network takes {r}", ra.c);
            if r1 > 0 && !apart && !resize_in_map_stem {
                resize_into(ra.view(), h1, w1, &mut x1.data, ldc1, l1c + m1c);
                mark("radar_module", "resize");
            }
        }
        // radar_down1 reads the module's output at its own size when the first scale is its 2×
        // up-sampling (the compact preset's 0.25× grid) and the direct path takes the layer.
        let upsampled = |ra: &Act| !self.radar_small.is_empty() && (2 * ra.h, 2 * ra.w) == (h1, w1);
        // Without radar in the first scale's concatenation and on another grid, radar_down1
        // reads the features resized to the first scale on their own.
        let alone1 = match ra {
            Some(ra) if r1 == 0 && !upsampled(ra) => {
                let mut a = pool.act(h1, w1, r);
                resize_into(ra.view(), h1, w1, &mut a.data, r, 0);
                mark("radar_module", "resize");
                Some(a)
            }
            _ => None,
        };
        let radar1 = match ra {
            Some(ra) if apart => Some(RadarDown::Full(ra.view())),
            Some(ra) if upsampled(ra) => Some(RadarDown::Upsampled(ra.view())),
            Some(_) => Some(match &alone1 {
                Some(a) => RadarDown::Full(a.view()),
                None => RadarDown::Full(x1.slice(l1c + m1c, r)),
            }),
            None => None,
        };
        let x2 = self.next_scale(1, &x1, radar1, mark);
        if let Some(a) = alone1 {
            pool.give_act(a);
        }
        let (l2c, m2c) = (self.lidar[1].conv.cout, self.map[1].conv.cout);
        let x3 = self.next_scale(2, &x2, (r > 0).then(|| RadarDown::Full(x2.slice(l2c + m2c, r))), mark);
        let give = |a: Act| pool.give_act(a);
        give(xm);
        let (n2, n3) = (l2c + m2c + r, self.lidar[2].conv.cout + self.map[2].conv.cout + r);
        let b1 = self.block1.forward(x1.slice(0, n1), ra.filter(|_| apart).map(|a| a.view()), x2.slice(0, n2), x3.slice(0, n3), pool, ["block1.b1", "block1.b2", "block1.b4a", "block1.b4b", "block1"], mark);
        [x1, x2, x3].into_iter().for_each(give);
        if let Some((module, a)) = computed {
            module.recycle(a);
        }
        let d2 = self.down2.forward(b1.view(), pool);
        mark("down2", "conv");
        let b2 = self.block2.forward(d2.view(), None, d2.view(), d2.view(), pool, ["block2.b1", "block2.b2", "block2.b4a", "block2.b4b", "block2"], mark);
        give(d2);
        let d3 = self.down3.forward(b2.view(), pool);
        mark("down3", "conv");
        let b3 = self.block3.forward(d3.view(), None, d3.view(), d3.view(), pool, ["block3.b1", "block3.b2", "block3.b4a", "block3.b4b", "block3"], mark);
        give(d3);
        // Feature pyramid: p2 = lateral2(b2) + up(lateral3(b3)); p1 = relu(lateral1(b1) + up(p2)).
        let p3 = self.lateral[2].forward(b3.view(), pool);
        mark("fpn.lateral3", "conv");
        let mut p2 = self.lateral[1].forward(b2.view(), pool);
        mark("fpn.lateral2", "conv");
        add_resized(&mut p2, &p3);
        mark("fpn.lateral2", "add_up");
        let mut p1 = self.lateral[0].forward(b1.view(), pool);
        mark("fpn.lateral1", "conv");
        add_resized(&mut p1, &p2);
        relu(&mut p1);
        mark("fpn.lateral1", "add_up_relu");
        [b1, b2, b3, p3, p2].into_iter().for_each(give);
        let hidden = self.det_hidden.forward(p1.view(), pool);
        mark("det_hidden", "conv");
        let det = self.det_out.forward(hidden.view(), pool);
        mark("det_out", "conv");
        give(hidden);
        DenseOutput { det, features: p1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::network::LiRaNetConfig;
    use burn::prelude::*;

    fn rand(n: usize, seed: u64, scale: f32) -> Vec<f32> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 40) as f32 / (1u64 << 24) as f32) * scale
            })
            .collect()
    }

    fn max_diff(a: &[f32], b: &[f32]) -> f32 {
        assert_eq!(a.len(), b.len());
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
    }

    /// The whole dense network, with and without radar, on odd grid sizes (every up-sampling then
    /// has to pick burn's pixels): detection map and features within 1e-5 of burn's forward.
    #[test]
    fn dense_forward_equals_burns() {
        let d = Device::flex();
        // The radar grid at the first scale's size (kept apart from the concatenation), at half
        // of it (the compact preset's 0.25×) and at a third (both resized into the concatenation);
        // then the same three grids with the radar features in the second and third scales only
        // (radar_down1 then reads the module's output folded, or resized on its own).
        let (h, w) = (44, 40);
        let grids = [(h / 2, w / 2), (h / 4, w / 4), (h / 3, w / 3)];
        let cases = std::iter::once((0usize, (h / 2, w / 2), true)).chain(grids.map(|g| (3, g, true))).chain(grids.map(|g| (3, g, false)));
        for (radar, (rh, rw), first_scale) in cases {
            let cfg = LiRaNetConfig::new(10, 3, radar).with_lidar_stem([8, 12, 16]).with_map_stem(4).with_blocks([8, 12, 16]).with_branch(6).with_features(8).with_radar_channels(4).with_radar_spatial(8).with_radar_first_scale(Some(first_scale));
            let net = cfg.init(&d);
            let native = NativeDense::new(&net).expect("every layer is native");
            let lidar = rand(10 * h * w, 1, 1.0);
            let map = rand(3 * h * w, 2, 1.0);
            let lt = Tensor::<4>::from_data(TensorData::new(lidar.clone(), [1, 10, h, w]), &d);
            let mt = Tensor::<4>::from_data(TensorData::new(map.clone(), [1, 3, h, w]), &d);
            let mut slots = crate::model::input::RadarSlots::new(1, radar, rh, rw);
            if radar > 0 {
                for cell in [0, 5, 77, 150, 300, 398].into_iter().filter(|&c| c < rh * rw) {
                    slots.push(0, cell % radar, cell, &[10.0, -4.0, 3.0, 5.0, -2.5, 1.0, 0.2]);
                }
            }
            let rb = slots.into_batch(&d);
            let (det, feats) = net.forward(lt, (radar > 0).then_some(&rb), mt);
            let want_det = det.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let want_feats = feats.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let radar_out = net.radar_features(&rb).map(|(v, [c, rh, rw])| Act::from_chw(&v, c, rh, rw));
            let radar_in = if radar > 0 { radar_out.as_ref() } else { None };
            // A first forward on other inputs, its outputs recycled: the pool then hands the
            // second forward buffers full of the first one's values, none of which may survive.
            let other: Vec<f32> = lidar.iter().map(|v| 3.0 - 2.0 * v).collect();
            let first = native.forward(&other, [10, h, w], &map, [3, h, w], radar_in);
            native.recycle(first);
            assert!(native.pooled_buffers() >= 2, "the outputs went back to the pool ({} kept)", native.pooled_buffers());
            let out = native.forward(&lidar, [10, h, w], &map, [3, h, w], radar_in);
            let (dd, df) = (max_diff(&out.det.to_chw(), &want_det), max_diff(&out.features.to_chw(), &want_feats));
            assert!(dd <= 1e-5 && df <= 1e-5, "radar {radar} on {rh} × {rw} (first scale {first_scale}): detection map differs by {dd}, features by {df}");
            assert!(want_det.iter().any(|v| v.abs() > 1e-3), "a network that outputs zeros tests nothing");
        }
    }

    /// The trajectory header on the same features and ROIs (inside, across the edge, outside the
    /// grid), single, MTP and MultiPath: waypoints and mode logits within 1e-5 of burn's. With
    /// an odd crop (9 samples: 9 → 5 → 3) the crops go through the convolutions stacked; with
    /// an even one (8: 8 → 4 → 2) one by one.
    #[test]
    fn trajectory_header_equals_burns() {
        use crate::model::network::TrajectoryFormulation;
        use crate::model::roi::{GridExtent, Roi};
        let d = Device::flex();
        for (modes, form, samples) in [(1, None, 9), (1, None, 8), (3, Some(TrajectoryFormulation::Mtp), 9), (2, Some(TrajectoryFormulation::Multipath), 9)] {
            let cfg = LiRaNetConfig::new(10, 3, 0).with_lidar_stem([8, 8, 8]).with_map_stem(4).with_blocks([8, 8, 8]).with_branch(4).with_features(8).with_roi_samples(samples).with_roi_size_m(8.0).with_modes(modes).with_trajectory(form);
            let mut net = cfg.init(&d);
            if form == Some(TrajectoryFormulation::Multipath) {
                let a: Vec<f32> = (0..modes * 6 * 2).map(|i| i as f32 * 0.3 - 2.0).collect();
                assert!(net.set_anchors(Tensor::<1>::from_floats(a.as_slice(), &d).reshape([modes, 6, 2])));
            }
            let native = NativeDense::new(&net).unwrap();
            let (h, w, f) = (20, 24, 8);
            let feats = rand(h * w * f, 9, 2.0);
            let act = Act { h, w, c: f, data: feats.clone() };
            let t = Tensor::<4>::from_data(TensorData::new(act.to_chw(), [1, f, h, w]), &d);
            let ext = GridExtent { x_min: -9.6, x_max: 9.6, y_min: -8.0, y_max: 8.0 };
            let rois = [Roi { batch: 0, x: 1.0, y: 0.5, yaw: 0.3 }, Roi { batch: 0, x: -8.5, y: 7.0, yaw: -2.0 }, Roi { batch: 0, x: 30.0, y: 0.0, yaw: 1.0 }];
            let want = net.trajectories(t, ext, &rois);
            let ww = want.waypoints.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let wl = want.mode_logits.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
            let got = native.header().forward(&act, ext, &rois);
            let (dw, dl) = (max_diff(&got.waypoints, &ww), max_diff(&got.mode_logits, &wl));
            assert!(dw <= 1e-5 && dl <= 1e-5, "{modes} modes, {samples} samples: waypoints differ by {dw}, logits by {dl}");
            assert!(native.header().forward(&act, ext, &[]).waypoints.is_empty());
            // Again on two of the ROIs in another order, with the buffers the first call left:
            // each ROI's outputs as before, bit for bit.
            let again = native.header().forward(&act, ext, &[rois[2], rois[0]]);
            let per = got.waypoints.len() / 3;
            assert_eq!(&again.waypoints[..per], &got.waypoints[2 * per..], "{modes} modes, {samples} samples: ROI 2 on the second call");
            assert_eq!(&again.waypoints[per..], &got.waypoints[..per], "{modes} modes, {samples} samples: ROI 0 on the second call");
        }
    }
}
