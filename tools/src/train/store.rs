//! Compact in-memory training samples: lidar occupancy as the list of occupied cells, the radar
//! as its motion-compensated points only (the graph is rebuilt from them, by the runtime's own
//! `build_graph_in`, when a batch is expanded), the map quantised to u8 — about 0.2 MB a sample
//! instead of 7 MB — expanded into dense batches on demand.

use std::sync::Arc;

use burn::prelude::*;

use liranet::features::radar::{build_graph_in, RADAR_FEATURE_DIM, RADAR_POINT_DIM};
use liranet::model::input::{ModelInputs, RadarSlots};
use liranet::motion::RadarSweepPoints;

use super::targets::{DetGrid, FrameTargets};
use crate::sim::dataset::Sample;
use crate::sim::scene::FrameLabels;

/// One compact sample.
#[derive(Debug, Clone)]
pub struct CompactSample {
    /// Scene seed.
    pub seed: u64,
    /// Lidar frame index.
    pub frame: usize,
    /// Labels.
    pub labels: FrameLabels,
    lidar_shape: [usize; 3],
    lidar_on: Vec<u32>,
    /// The graph's points by sweep, as the runtime's graph builder takes them (their ages at
    /// zero: the graph does not read them); no sweeps when the sample has no radar graph (radar
    /// off).
    radar_sweeps: Vec<RadarSweepPoints>,
    /// The configuration the graph is rebuilt under (the one that built it).
    cfg: Arc<liranet::Config>,
    map_shape: [usize; 3],
    map_q: Vec<u8>,
}

impl CompactSample {
    /// Compresses a sample made under `cfg`. Fails when its radar graph cannot be rebuilt from
    /// its points (points not sweep after sweep, or another association than `cfg`'s): the
    /// store would otherwise train on another graph than the runtime's.
    pub fn new(s: &Sample, cfg: &Arc<liranet::Config>) -> Result<Self, String> {
        let l = &s.inputs.lidar;
        let lidar_on = l.data.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, _)| i as u32).collect();
        let g = &s.inputs.radar;
        let mut radar_sweeps: Vec<RadarSweepPoints> = (0..g.sweeps()).map(|_| RadarSweepPoints::default()).collect();
        for (i, (&sweep, p)) in g.point_sweep.data.iter().zip(g.points.data.as_chunks::<RADAR_POINT_DIM>().0).enumerate() {
            let sweep = sweep as usize;
            if sweep >= g.sweeps() || (i > 0 && (sweep as i32) < g.point_sweep.data[i - 1]) {
                return Err(format!("sample {}/{}: radar points not stored sweep after sweep", s.seed, s.frame));
            }
            let r = &mut radar_sweeps[sweep];
            for (col, v) in [&mut r.x, &mut r.y, &mut r.rcs, &mut r.vx, &mut r.vy].into_iter().zip(p) {
                col.push(*v);
            }
            r.age_s.push(0.0);
        }
        let m = &s.inputs.map;
        let c = CompactSample {
            seed: s.seed,
            frame: s.frame,
            labels: s.labels.clone(),
            lidar_shape: [l.shape[0], l.shape[1], l.shape[2]],
            lidar_on,
            radar_sweeps,
            cfg: cfg.clone(),
            map_shape: [m.shape[0], m.shape[1], m.shape[2]],
            map_q: m.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect(),
        };
        if let Some(pairs) = c.radar_pairs() {
            if pairs != g.pairs {
                return Err(format!("sample {}/{}: its radar graph does not rebuild from its points under the training configuration", s.seed, s.frame));
            }
        }
        Ok(c)
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.lidar_on.len() * 4 + self.radar_point_count() * 4 * (RADAR_POINT_DIM + 1) + self.map_q.len()
    }

    /// Radar points held, over all sweeps.
    fn radar_point_count(&self) -> usize {
        self.radar_sweeps.iter().map(|s| s.len()).sum()
    }

    /// The radar graph's associations rebuilt from the points (None without radar).
    fn radar_pairs(&self) -> Option<Vec<liranet::features::radar::SweepPairs>> {
        if self.radar_sweeps.is_empty() {
            return None;
        }
        Some(build_graph_in(&self.cfg, &self.radar_sweeps, Vec::new(), Vec::new(), Vec::new(), false).pairs)
    }

    /// The radar grid `(sweeps, rows, columns)`.
    fn radar_grid(&self) -> (usize, usize, usize) {
        let d = self.cfg.dims();
        (self.radar_sweeps.len(), d.radar_height, d.radar_width)
    }
}

/// Expands compact samples into a dense batch on `device` (same layout as `model::input::batch`).
pub fn expand(samples: &[&CompactSample], device: &Device) -> ModelInputs {
    expand_mirrored(samples, &vec![false; samples.len()], device)
}

/// As [`expand`], with the samples flagged in `mirror` reflected across the vehicle's x axis
/// (y → −y): lidar and map rows reversed, radar cells reversed and their y, v_y and dy negated.
/// Exact on grids symmetric about y = 0 (`y_min = −y_max`, as both presets are). Right-hand
/// traffic becomes left-hand traffic, so a place prior (left of the ego = oncoming) cannot
/// replace the motion evidence; pair it with [`mirror_targets`].
pub fn expand_mirrored(samples: &[&CompactSample], mirror: &[bool], device: &Device) -> ModelInputs {
    expand_batch(samples, mirror, &vec![false; samples.len()], device)
}

/// As [`expand_mirrored`], with the map raster of the samples flagged in `no_map` left at zero
/// (what the runtime feeds the network without a map): the training side of
/// [`super::trainer::TrainSettings::map_dropout`].
pub fn expand_batch(samples: &[&CompactSample], mirror: &[bool], no_map: &[bool], device: &Device) -> ModelInputs {
    let b = samples.len();
    let [lc, lh, lw] = samples[0].lidar_shape;
    let mut lidar = vec![0f32; b * lc * lh * lw];
    for (k, s) in samples.iter().enumerate() {
        for &i in &s.lidar_on {
            let i = i as usize;
            let i = if mirror[k] { mirror_index(i, lh, lw) } else { i };
            lidar[k * lc * lh * lw + i] = 1.0;
        }
    }
    let [mc, mh, mw] = samples[0].map_shape;
    let mut map = vec![0f32; b * mc * mh * mw];
    for (k, s) in samples.iter().enumerate().filter(|&(k, _)| !no_map[k]) {
        for (i, &q) in s.map_q.iter().enumerate() {
            let j = if mirror[k] { mirror_index(i, mh, mw) } else { i };
            map[k * mc * mh * mw + j] = q as f32 / 255.0;
        }
    }
    let (m, hr, wr) = samples[0].radar_grid();
    let radar = (m > 0).then(|| {
        let mut slots = RadarSlots::new(b, m, hr, wr);
        for (k, s) in samples.iter().enumerate() {
            let Some(pairs) = s.radar_pairs() else { continue };
            for (sweep, p) in pairs.iter().enumerate() {
                for (&cell, f) in p.cell.iter().zip(p.features.as_chunks::<RADAR_FEATURE_DIM>().0) {
                    if mirror[k] {
                        // Features x, y, RCS, v_x, v_y, dx, dy: the lateral ones negated.
                        let g = [f[0], -f[1], f[2], f[3], -f[4], f[5], -f[6]];
                        slots.push(k, sweep, mirror_index(cell as usize, hr, wr), &g);
                    } else {
                        slots.push(k, sweep, cell as usize, f);
                    }
                }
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

/// Index `i` of a `[…, H, W]` row-major array with its row reversed (row r ↔ H − 1 − r).
fn mirror_index(i: usize, h: usize, w: usize) -> usize {
    let (plane, r, c) = (i / (h * w), (i / w) % h, i % w);
    (plane * h + (h - 1 - r)) * w + c
}

/// The targets of a frame reflected across the vehicle's x axis on a grid symmetric about
/// y = 0: rows reversed, box y and yaw negated (sin yaw and the row offset flip sign), futures'
/// lateral coordinates negated.
pub fn mirror_targets(t: &FrameTargets, grid: &DetGrid) -> FrameTargets {
    let (h, w) = (grid.height, grid.width);
    let mut cls = vec![0f32; t.cls.len()];
    for (i, &v) in t.cls.iter().enumerate() {
        cls[mirror_index(i, h, w)] = v;
    }
    let objects = t
        .objects
        .iter()
        .map(|o| {
            let mut m = o.clone();
            m.cell = mirror_index(o.cell, h, w);
            m.bbox[1] = -o.bbox[1];
            m.bbox[2] = -o.bbox[2];
            m.reg[1] = -o.reg[1];
            m.reg[2] = -o.reg[2];
            m.future = o.future.iter().map(|f| f.map(|p| [p[0], -p[1]])).collect();
            m
        })
        .collect();
    FrameTargets { cls, objects }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::dataset::samples;
    use crate::sim::scene::{Scene, SceneConfig};

    /// The samples of a short simulated scene (compact preset, every 4th frame) and the device.
    fn scene_samples() -> (Vec<Sample>, Device) {
        let scene = Scene::simulate(&SceneConfig::new(6, 1.5));
        (samples(&scene, &liranet::Config::compact(), 0.5, 4).unwrap(), Device::flex())
    }

    /// A sample compressed under the configuration that made it.
    fn compact(s: &Sample) -> CompactSample {
        CompactSample::new(s, &Arc::new(liranet::Config::compact())).unwrap()
    }

    #[test]
    fn compact_samples_expand_to_the_runtime_batch() {
        let (data, d) = scene_samples();
        let s = &data[0];
        let c = compact(s);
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

    /// The store keeps the graph's points and nothing per slot, and refuses a configuration
    /// under which those points associate otherwise than in the sample.
    #[test]
    fn the_store_keeps_the_radar_points_and_refuses_another_association() {
        let (data, _) = scene_samples();
        let s = &data[0];
        let c = compact(s);
        let g = &s.inputs.radar;
        assert_eq!(c.radar_sweeps.len(), g.sweeps());
        assert_eq!(c.radar_point_count(), g.points.shape[0]);
        // Sweep after sweep, the points as the graph holds them.
        let held: Vec<f32> = c.radar_sweeps.iter().flat_map(|s| (0..s.len()).flat_map(move |i| [s.x[i], s.y[i], s.rcs[i], s.vx[i], s.vy[i]])).collect();
        assert_eq!(held, g.points.data);
        let slots: usize = g.pairs.iter().map(|p| p.len()).sum();
        // (At the compact preset's 1.6 m radar cells a point reaches ~20 cells, most shared: 2–3
        // slots a point on a simulated frame; 4–9 at 0.8 m.)
        assert!(slots > 2 * g.points.shape[0], "{slots} slots of {} points: the slots are what was saved", g.points.shape[0]);
        assert_eq!(c.bytes(), c.lidar_on.len() * 4 + g.points.shape[0] * 24 + c.map_q.len());
        let mut other = liranet::Config::compact();
        other.radar.max_distance_cells = Some(2.0);
        let e = CompactSample::new(s, &Arc::new(other)).unwrap_err();
        assert!(e.contains("does not rebuild"), "{e}");
    }

    #[test]
    fn mirrored_targets_match_the_targets_of_mirrored_labels() {
        // Independent check: reflect the labels themselves in the world (about the ego's x axis,
        // ego at the origin heading 0, so world = ego frame) and build their targets from scratch.
        use crate::train::targets::frame_targets;
        use crate::sim::scene::Label;
        let grid = DetGrid { x_min: -40.0, y_min: -40.0, res: 0.8, height: 100, width: 100 };
        let lab = |y: f64, yaw: f64, fut: Vec<Option<[f64; 2]>>| Label { id: 1, class: 0, x: 12.3, y, yaw, length: 4.0, width: 2.0, height: 1.5, speed: 8.0, accel: 0.0, yaw_rate: 0.0, moving: true, future: fut, lidar_points: 20, radar_points: 3 };
        let pose = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0));
        let (y, yaw) = (5.3, 0.4);
        let fut = vec![Some([12.3 + 4.0, 5.3 + 1.0]), None];
        let a = FrameLabels { t_us: 0, ego_pose: pose, objects: vec![lab(y, yaw, fut.clone())] };
        let b = FrameLabels { t_us: 0, ego_pose: pose, objects: vec![lab(-y, -yaw, fut.iter().map(|f| f.map(|p| [p[0], -p[1]])).collect())] };
        let (ta, tb) = (frame_targets(&a, &grid), frame_targets(&b, &grid));
        let m = mirror_targets(&ta, &grid);
        assert_eq!(m.cls, tb.cls);
        let (x, y) = (&m.objects[0], &tb.objects[0]);
        assert_eq!(x.cell, y.cell);
        for k in 0..5 {
            assert!((x.bbox[k] - y.bbox[k]).abs() < 1e-9, "bbox[{k}]");
        }
        for k in 0..6 {
            assert!((x.reg[k] - y.reg[k]).abs() < 1e-5, "reg[{k}] {} vs {}", x.reg[k], y.reg[k]);
        }
        for (p, q) in x.future.iter().zip(&y.future) {
            match (p, q) {
                (Some(p), Some(q)) => assert!((p[0] - q[0]).abs() < 1e-5 && (p[1] - q[1]).abs() < 1e-5),
                (None, None) => {}
                _ => panic!("future validity differs"),
            }
        }
        // Twice is the identity.
        assert_eq!(mirror_targets(&m, &grid), ta);
    }

    #[test]
    fn mirrored_inputs_reverse_rows_and_negate_lateral_radar_features() {
        let (data, d) = scene_samples();
        let c = compact(&data[0]);
        let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
        let plain = expand(&[&c], &d);
        let mirr = expand_mirrored(&[&c], &[true], &d);
        let [_, lc, lh, lw] = plain.lidar.dims();
        let (a, b) = (v(plain.lidar), v(mirr.lidar));
        for ch in [0, lc / 2, lc - 1] {
            for r in [0, 3, lh / 2, lh - 1] {
                for col in [0, 7, lw - 1] {
                    assert_eq!(a[(ch * lh + r) * lw + col], b[(ch * lh + lh - 1 - r) * lw + col]);
                }
            }
        }
        assert_eq!(a.iter().sum::<f32>(), b.iter().sum::<f32>());
        // Radar: the same number of slots and cells; the y, v_y, dy feature sums flip sign.
        let (rp, rm) = (plain.radar.unwrap(), mirr.radar.unwrap());
        assert_eq!(rp.active, rm.active);
        for (p, m) in rp.sweeps.iter().zip(&rm.sweeps) {
            let (Some(p), Some(m)) = (p, m) else { assert_eq!(p.is_some(), m.is_some()); continue };
            let (fp, fm) = (p.features.clone().into_data().try_to_vec::<f32>().unwrap(), m.features.clone().into_data().try_to_vec::<f32>().unwrap());
            assert_eq!(fp.len(), fm.len());
            let col = |f: &[f32], k: usize| f.iter().skip(k).step_by(7).sum::<f32>();
            for k in 0..7 {
                let sign = if [1, 4, 6].contains(&k) { -1.0 } else { 1.0 };
                assert!((col(&fp, k) - sign * col(&fm, k)).abs() < 1e-3 * (1.0 + col(&fp, k).abs()), "feature {k}");
            }
            // Slot for slot: the same active cell of the same sweep, its lateral features negated.
            let ints = |t: &Tensor<1, Int>| t.clone().into_data().iter::<i64>().collect::<Vec<_>>();
            assert_eq!(ints(&p.cell), ints(&m.cell));
            for (a, b) in fp.chunks_exact(7).zip(fm.chunks_exact(7)) {
                assert_eq!([a[0], -a[1], a[2], a[3], -a[4], a[5], -a[6]], b);
            }
        }
        // Each active cell is the plain one's with its row reversed (one frame: flat = row · Wr + col).
        let ints = |t: &Option<Tensor<1, Int>>| t.clone().unwrap().into_data().iter::<i64>().collect::<Vec<_>>();
        let (hr, wr) = (rp.height as i64, rp.width as i64);
        let want: Vec<i64> = ints(&rp.cells).iter().map(|&f| (hr - 1 - f / wr) * wr + f % wr).collect();
        assert_eq!(ints(&rm.cells), want);
    }

    /// Map dropout: the flagged sample's map is all zeros, the other sample's map and every
    /// sample's lidar and radar are what `expand_mirrored` gives (a mirrored one included).
    #[test]
    fn a_dropped_map_is_zero_and_nothing_else_changes() {
        let (data, d) = scene_samples();
        let (a, b) = (compact(&data[0]), compact(&data[1]));
        let v = |t: Tensor<4>| t.into_data().try_to_vec::<f32>().unwrap();
        let want = expand_mirrored(&[&a, &b], &[false, true], &d);
        let got = expand_batch(&[&a, &b], &[false, true], &[true, false], &d);
        let (wm, gm) = (v(want.map), v(got.map));
        let half = wm.len() / 2;
        assert!(wm[..half].iter().any(|&x| x > 0.0), "the scene has a map");
        assert!(gm[..half].iter().all(|&x| x == 0.0), "the dropped sample's map is zero");
        assert_eq!(gm[half..], wm[half..], "the other sample's map is untouched");
        assert_eq!(v(got.lidar), v(want.lidar));
        let feats = |r: Option<liranet::model::input::RadarBatch>| r.unwrap().sweeps.into_iter().flatten().flat_map(|s| s.features.into_data().try_to_vec::<f32>().unwrap()).collect::<Vec<f32>>();
        assert_eq!(feats(got.radar), feats(want.radar));
    }
}
