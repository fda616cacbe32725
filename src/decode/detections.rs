//! From network outputs to objects: per-cell scores and boxes (dense detection header), the top
//! cells by score, rotated NMS, and the trajectory header's waypoints turned into the reference
//! frame with their Laplace scales and mode probabilities.

use super::boxes::{BevBox, nms_rotated};

/// A waypoint of one mode, reference vehicle frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time after the reference time, s.
    pub t: f64,
    /// Position, m.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Laplace scale along the reference x axis, m (marginal of the actor-frame scales rotated
    /// into the reference frame: `sqrt((cos ψ·b_u)² + (sin ψ·b_v)²)`).
    pub sigma_x: f64,
    /// Along the reference y axis, m.
    pub sigma_y: f64,
    /// Laplace scale along the actor's heading (the box's yaw), m.
    pub sigma_u: f64,
    /// Across the actor's heading (to its left), m.
    pub sigma_v: f64,
}

/// One trajectory hypothesis.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Probability (softmax over the modes).
    pub probability: f64,
    /// Waypoints at `step, 2·step, …`.
    pub waypoints: Vec<Waypoint>,
}

/// A detected vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Box, reference frame.
    pub bbox: BevBox,
    /// Detection score in (0, 1).
    pub score: f64,
    /// Class (0 = vehicle).
    pub class: u32,
    /// Trajectory modes, most probable first.
    pub modes: Vec<Mode>,
    /// Acceleration along the box's heading that the detection's own radar points show over the
    /// sweeps, m/s² (`None` without radar or without enough points; [`super::kinematics`]).
    pub radar_acceleration: Option<f64>,
}

/// Decoding settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecodeConfig {
    /// Cells kept before NMS (paper: 200).
    pub top_k: usize,
    /// Minimum score.
    pub score_threshold: f64,
    /// NMS IoU threshold.
    pub nms_iou: f64,
    /// Most detections returned.
    pub max_detections: usize,
}

impl Default for DecodeConfig {
    fn default() -> Self {
        DecodeConfig { top_k: 200, score_threshold: 0.1, nms_iou: 0.1, max_detections: 100 }
    }
}

fn sigmoid(x: f32) -> f64 {
    1.0 / (1.0 + (-(x as f64)).exp())
}

/// Boxes from the dense detection map `det [7, H, W]` (logit, dx, dy, sin, cos, ln l, ln w) of a
/// grid whose cell (row, col) covers `x ∈ [x_min + col·res, …)`, `y ∈ [y_min + row·res, …)`.
pub fn decode_boxes(det: &[f32], h: usize, w: usize, x_min: f64, y_min: f64, res: f64, cfg: &DecodeConfig) -> Vec<(BevBox, f64)> {
    let plane = h * w;
    assert_eq!(det.len(), 7 * plane, "det map must be [7, H, W]");
    let scores = &det[..plane];
    // The `top_k` highest-scoring cells that pass the threshold: the cells that pass, ordered as
    // `top_k` orders (score descending, then index), cut to `top_k`. The same cells in the same
    // order as the `top_k` of all cells with the failing ones dropped (when `top_k` or more pass,
    // the `top_k` highest all pass), without sorting the whole grid: at the paper's 0.1 threshold
    // a few dozen cells of 10⁴ pass.
    // A logit below the threshold's (less a margin far above the sigmoid's rounding) cannot pass,
    // so most cells skip the exponential; the sigmoid decides at the edge.
    let thr = cfg.score_threshold;
    let lo = if thr > 0.0 && thr < 1.0 { (thr / (1.0 - thr)).ln() - 1e-6 } else { f64::NEG_INFINITY };
    let mut cand: Vec<usize> = (0..plane).filter(|&c| scores[c] as f64 >= lo && sigmoid(scores[c]) >= thr).collect();
    cand.sort_by(|&i, &j| scores[j].partial_cmp(&scores[i]).unwrap_or(std::cmp::Ordering::Equal).then(i.cmp(&j)));
    cand.truncate(cfg.top_k);
    let mut boxes = Vec::new();
    let mut sc = Vec::new();
    for cell in cand {
        let s = sigmoid(scores[cell]);
        let (row, col) = (cell / w, cell % w);
        let ch = |k: usize| det[k * plane + cell] as f64;
        let yaw = ch(3).atan2(ch(4));
        let b = BevBox {
            x: x_min + (col as f64 + 0.5) * res + ch(1),
            y: y_min + (row as f64 + 0.5) * res + ch(2),
            yaw,
            length: ch(5).clamp(-3.0, 4.0).exp(),
            width: ch(6).clamp(-3.0, 3.0).exp(),
        };
        boxes.push(b);
        sc.push(s as f32);
    }
    let keep = nms_rotated(&boxes, &sc, cfg.nms_iou, cfg.max_detections);
    keep.into_iter().map(|i| (boxes[i], sc[i] as f64)).collect()
}

/// Detections from boxes and the trajectory header's output for them: `waypoints [N, M, T, 4]`
/// (actor frame: u, v, ln b_u, ln b_v) and `mode_logits [N, M]`; the scales b_u, b_v are
/// multiplied by `scale` (the network's calibration factors, `[1, 1]` uncalibrated).
pub fn decode_trajectories(boxes: &[(BevBox, f64)], waypoints: &[f32], mode_logits: &[f32], modes: usize, steps: usize, step_s: f64, scale: [f64; 2]) -> Vec<Detection> {
    let n = boxes.len();
    assert_eq!(waypoints.len(), n * modes * steps * 4);
    assert_eq!(mode_logits.len(), n * modes);
    (0..n)
        .map(|i| {
            let (b, score) = boxes[i];
            let (c, s) = (b.yaw.cos(), b.yaw.sin());
            let logits = &mode_logits[i * modes..(i + 1) * modes];
            let mx = logits.iter().cloned().fold(f32::NEG_INFINITY, f32::max) as f64;
            let ex: Vec<f64> = logits.iter().map(|&l| (l as f64 - mx).exp()).collect();
            let z: f64 = ex.iter().sum();
            let mut ms: Vec<Mode> = (0..modes)
                .map(|m| {
                    let wps = (0..steps)
                        .map(|k| {
                            let o = ((i * modes + m) * steps + k) * 4;
                            let (u, v) = (waypoints[o] as f64, waypoints[o + 1] as f64);
                            let (bu, bv) = (scale[0] * (waypoints[o + 2] as f64).clamp(-5.0, 5.0).exp(), scale[1] * (waypoints[o + 3] as f64).clamp(-5.0, 5.0).exp());
                            Waypoint {
                                t: (k + 1) as f64 * step_s,
                                x: b.x + c * u - s * v,
                                y: b.y + s * u + c * v,
                                sigma_x: ((c * bu).powi(2) + (s * bv).powi(2)).sqrt(),
                                sigma_y: ((s * bu).powi(2) + (c * bv).powi(2)).sqrt(),
                                sigma_u: bu,
                                sigma_v: bv,
                            }
                        })
                        .collect();
                    Mode { probability: ex[m] / z, waypoints: wps }
                })
                .collect();
            ms.sort_by(|a, b| b.probability.partial_cmp(&a.probability).unwrap_or(std::cmp::Ordering::Equal));
            Detection { bbox: b, score, class: 0, modes: ms, radar_acceleration: None }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decode::boxes::top_k;

    /// Against the definition — the `top_k` highest cells of the whole grid, then those below the
    /// threshold dropped — on random maps where fewer than, about as many as, and more than
    /// `top_k` cells pass: the same boxes, scores and order.
    #[test]
    fn candidates_equal_top_k_of_all_cells_then_threshold() {
        let (h, w) = (30, 40);
        let plane = h * w;
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        for (spread, top) in [(2.0f32, 50usize), (6.0, 50), (6.0, 400), (12.0, 200)] {
            let mut det: Vec<f32> = (0..7 * plane).map(|_| rnd() * 2.0 - 1.0).collect();
            for v in &mut det[..plane] {
                *v = (*v - 0.6) * spread; // logits; quantised so that ties occur
                *v = (*v * 4.0).round() / 4.0;
            }
            let cfg = DecodeConfig { top_k: top, score_threshold: 0.3, nms_iou: 0.1, max_detections: 1000 };
            let got = decode_boxes(&det, h, w, -20.0, -15.0, 1.0, &cfg);
            // The definition, step by step.
            let scores = &det[..plane];
            let mut boxes = Vec::new();
            let mut sc = Vec::new();
            for cell in top_k(scores, top) {
                let s = sigmoid(scores[cell]);
                if s < cfg.score_threshold {
                    continue;
                }
                let (row, col) = (cell / w, cell % w);
                let ch = |k: usize| det[k * plane + cell] as f64;
                boxes.push(BevBox { x: -20.0 + (col as f64 + 0.5) + ch(1), y: -15.0 + (row as f64 + 0.5) + ch(2), yaw: ch(3).atan2(ch(4)), length: ch(5).clamp(-3.0, 4.0).exp(), width: ch(6).clamp(-3.0, 3.0).exp() });
                sc.push(s as f32);
            }
            let want: Vec<(BevBox, f64)> = nms_rotated(&boxes, &sc, cfg.nms_iou, cfg.max_detections).into_iter().map(|i| (boxes[i], sc[i] as f64)).collect();
            let passing = scores.iter().filter(|&&v| sigmoid(v) >= 0.3).count();
            assert!(!want.is_empty(), "spread {spread}: nothing detected ({passing} cells pass)");
            assert_eq!(got, want, "spread {spread}, top_k {top}: {passing} cells pass");
        }
    }

    #[test]
    fn boxes_and_trajectories_by_hand() {
        // A 4 × 5 grid at 1 m from (−2, −2); one confident cell at (row 2, col 3) with offsets
        // (0.2, −0.1), heading 90° (sin 1, cos 0), ln l = ln 4, ln w = ln 2; a weaker duplicate in
        // the next cell (suppressed by NMS) and a low-score cell (below the threshold).
        let (h, w) = (4, 5);
        let mut det = vec![0f32; 7 * h * w];
        let set = |det: &mut Vec<f32>, cell: usize, v: [f32; 7]| {
            for k in 0..7 {
                det[k * h * w + cell] = v[k];
            }
        };
        for cell in 0..h * w {
            det[cell] = -10.0;
        }
        set(&mut det, 2 * w + 3, [3.0, 0.2, -0.1, 1.0, 0.0, 4f32.ln(), 2f32.ln()]);
        set(&mut det, 2 * w + 4, [1.0, -0.6, -0.1, 1.0, 0.0, 4f32.ln(), 2f32.ln()]);
        set(&mut det, 0, [-3.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let boxes = decode_boxes(&det, h, w, -2.0, -2.0, 1.0, &DecodeConfig::default());
        assert_eq!(boxes.len(), 1);
        let (b, s) = boxes[0];
        // centre: (−2 + 3.5 + 0.2, −2 + 2.5 − 0.1) = (1.7, 0.4)
        assert!((b.x - 1.7).abs() < 1e-6 && (b.y - 0.4).abs() < 1e-6, "{b:?}");
        assert!((b.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-6 && (b.length - 4.0).abs() < 1e-5 && (b.width - 2.0).abs() < 1e-5);
        assert!((s - 1.0 / (1.0 + (-3f64).exp())).abs() < 1e-6);
        // Two modes; mode 1 more likely (logits 0 and ln 3 → probabilities 0.25, 0.75). Waypoint
        // (u, v) = (5, 1) in the actor frame (heading 90°) is (1.7 − 1, 0.4 + 5) in the reference
        // frame; scales b_u = e^0 = 1, b_v = e^{ln 0.5} = 0.5 rotated by 90°: σx = 0.5, σy = 1.
        let (modes, steps) = (2, 1);
        let wp = [0.0f32, 0.0, 0.0, 0.0, 5.0, 1.0, 0.0, 0.5f32.ln()];
        let d = decode_trajectories(&boxes, &wp, &[0.0, 3f32.ln()], modes, steps, 0.5, [1.0, 1.0]);
        let m = &d[0].modes[0];
        assert!((m.probability - 0.75).abs() < 1e-6);
        let p = m.waypoints[0];
        assert!((p.x - 0.7).abs() < 1e-5 && (p.y - 5.4).abs() < 1e-5 && (p.t - 0.5).abs() < 1e-12, "{p:?}");
        assert!((p.sigma_x - 0.5).abs() < 1e-5 && (p.sigma_y - 1.0).abs() < 1e-5, "{p:?}");
        assert!((p.sigma_u - 1.0).abs() < 1e-5 && (p.sigma_v - 0.5).abs() < 1e-5, "{p:?}");
        assert!((d[0].modes[1].probability - 0.25).abs() < 1e-6);
        // Calibration factors (2, 3) scale b_u to 2 and b_v to 1.5; rotated by 90°: σx = 1.5,
        // σy = 2; positions unchanged.
        let c = decode_trajectories(&boxes, &wp, &[0.0, 3f32.ln()], modes, steps, 0.5, [2.0, 3.0]);
        let q = c[0].modes[0].waypoints[0];
        assert!((q.sigma_u - 2.0).abs() < 1e-5 && (q.sigma_v - 1.5).abs() < 1e-5, "{q:?}");
        assert!((q.sigma_x - 1.5).abs() < 1e-5 && (q.sigma_y - 2.0).abs() < 1e-5, "{q:?}");
        assert!((q.x - p.x).abs() < 1e-12 && (q.y - p.y).abs() < 1e-12);
    }
}
