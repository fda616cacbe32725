//! Matching, average precision, the fixed-recall operating point, displacement errors (paper
//! eq. 2), minADE over the top-k modes and Laplace calibration. Rotated IoU is the runtime's
//! `liranet::decode::rotated_iou` (hand-checked cases beside it: shifted, 45°, crossed, disjoint,
//! touching, nested).

use liranet::decode::{BevBox, rotated_iou};

/// Greedy matching of one frame's detections (sorted by score, highest first) to ground truth
/// boxes at IoU ≥ `iou`: returns, per detection, the matched ground-truth index.
pub fn match_frame(dets: &[(BevBox, f64)], gts: &[BevBox], iou: f64) -> Vec<Option<usize>> {
    let mut order: Vec<usize> = (0..dets.len()).collect();
    order.sort_by(|&a, &b| dets[b].1.partial_cmp(&dets[a].1).unwrap_or(std::cmp::Ordering::Equal));
    let mut taken = vec![false; gts.len()];
    let mut out = vec![None; dets.len()];
    for i in order {
        let mut best = (iou, None);
        for (g, gt) in gts.iter().enumerate() {
            if taken[g] {
                continue;
            }
            let v = rotated_iou(&dets[i].0, gt);
            if v >= best.0 {
                best = (v, Some(g));
            }
        }
        if let Some(g) = best.1 {
            taken[g] = true;
            out[i] = Some(g);
        }
    }
    out
}

/// Average precision from (score, is true positive) pairs over all frames and the number of
/// ground-truth objects: the area under the precision–recall curve with precision made
/// monotonically non-increasing (all-point interpolation, as VOC 2010+ and nuScenes-style AP).
pub fn average_precision(mut scored: Vec<(f64, bool)>, num_gt: usize) -> f64 {
    if num_gt == 0 {
        return 0.0;
    }
    scored.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
    let (mut tp, mut fp) = (0usize, 0usize);
    let mut pts = Vec::with_capacity(scored.len());
    for (_, t) in &scored {
        if *t {
            tp += 1;
        } else {
            fp += 1;
        }
        pts.push((tp as f64 / num_gt as f64, tp as f64 / (tp + fp) as f64));
    }
    // Make precision non-increasing from the right, then integrate over recall steps.
    for i in (0..pts.len().saturating_sub(1)).rev() {
        pts[i].1 = pts[i].1.max(pts[i + 1].1);
    }
    let mut ap = 0.0;
    let mut prev_r = 0.0;
    for (r, p) in pts {
        ap += (r - prev_r) * p;
        prev_r = r;
    }
    ap
}

/// The operating point that first reaches `recall`: the score of the detection (sorted by
/// score, highest first) at which the true positives reach `recall · num_gt`; `None` when all
/// detections together stay below that recall. Detections scoring at least the returned
/// threshold make up the operating point.
pub fn threshold_for_recall(scored: &[(f64, bool)], num_gt: usize, recall: f64) -> Option<f64> {
    if num_gt == 0 {
        return None;
    }
    let mut s: Vec<(f64, bool)> = scored.to_vec();
    s.sort_by(|a, b| b.0.total_cmp(&a.0));
    let need = (recall * num_gt as f64 - 1e-9).ceil().max(1.0) as usize;
    let mut tp = 0;
    for (score, t) in s {
        if t {
            tp += 1;
            if tp >= need {
                return Some(score);
            }
        }
    }
    None
}

/// Euclidean error of each predicted point against the truth; `None` where the truth is unknown.
pub fn displacement(pred: &[[f64; 2]], truth: &[Option<[f64; 2]>]) -> Vec<Option<f64>> {
    pred.iter().zip(truth).map(|(p, t)| t.map(|t| (p[0] - t[0]).hypot(p[1] - t[1]))).collect()
}

/// (ADE, FDE) of paper eq. 2 over the given time points (the runtime evaluation uses t = 0, 1,
/// 2, 3 s): ADE the mean error over the points, FDE the error at the last. `None` unless every
/// point has a truth.
pub fn ade_fde(pred: &[[f64; 2]], truth: &[Option<[f64; 2]>]) -> Option<(f64, f64)> {
    let d = displacement(pred, truth);
    if d.is_empty() || d.iter().any(Option::is_none) {
        return None;
    }
    let d: Vec<f64> = d.into_iter().flatten().collect();
    Some((d.iter().sum::<f64>() / d.len() as f64, *d.last().unwrap()))
}

/// minADE_k: the smallest ADE among the first `k` modes (`modes` sorted by probability, most
/// probable first; fewer than `k` modes use them all).
pub fn min_ade(modes: &[Vec<[f64; 2]>], truth: &[Option<[f64; 2]>], k: usize) -> Option<f64> {
    modes.iter().take(k.max(1)).filter_map(|m| ade_fde(m, truth).map(|(a, _)| a)).min_by(f64::total_cmp)
}

/// Laplace calibration counts: per axis, how many of the (error, scale) pairs have
/// `|error| ≤ scale`. For a calibrated Laplace the share is `1 − e⁻¹ ≈ 63.2 %`.
pub fn within_one_scale(pairs: &[(f64, f64)]) -> usize {
    pairs.iter().filter(|(e, b)| e.abs() <= *b).count()
}

/// The nominal share of a Laplace within one scale of its centre.
pub const LAPLACE_WITHIN_ONE_SCALE: f64 = 0.632_120_558_828_557_7;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ap_of_hand_made_curves() {
        // Perfect ranking: AP 1.
        assert!((average_precision(vec![(0.9, true), (0.8, true), (0.1, false)], 2) - 1.0).abs() < 1e-12);
        // TP, FP, TP with 2 GT: recall 0.5 at precision 1, recall 1 at precision 2/3 → 0.5 + 0.5·2/3.
        assert!((average_precision(vec![(0.9, true), (0.8, false), (0.7, true)], 2) - (0.5 + 1.0 / 3.0)).abs() < 1e-12);
        // FP first, then TP (1 GT): precision at recall 1 is 1/2 → AP 0.5.
        assert!((average_precision(vec![(0.9, false), (0.8, true)], 1) - 0.5).abs() < 1e-12);
        // A missed object caps recall: 1 of 2 found at precision 1 → AP 0.5.
        assert!((average_precision(vec![(0.9, true)], 2) - 0.5).abs() < 1e-12);
        assert_eq!(average_precision(vec![], 0), 0.0);
    }

    #[test]
    fn greedy_matching_prefers_higher_scores() {
        let g = BevBox { x: 0.0, y: 0.0, yaw: 0.0, length: 4.0, width: 2.0 };
        let near = BevBox { x: 0.2, ..g };
        let far = BevBox { x: 1.0, ..g };
        // The lower-score detection overlaps more, but the higher score claims the box first.
        let m = match_frame(&[(far, 0.9), (near, 0.5)], &[g], 0.5);
        assert_eq!(m, vec![Some(0), None]);
        // Below the IoU threshold nothing matches: IoU(far, g) = 3·2 / (8 + 8 − 6) = 0.6 < 0.7.
        assert_eq!(match_frame(&[(far, 0.9)], &[g], 0.7), vec![None]);
    }

    #[test]
    fn fixed_recall_threshold_on_a_hand_made_score_list() {
        // 4 ground truths; by score: 0.9 TP, 0.8 FP, 0.7 TP, 0.6 TP, 0.5 FP, 0.4 TP.
        let s = vec![(0.5, false), (0.9, true), (0.7, true), (0.4, true), (0.8, false), (0.6, true)];
        // 60 % of 4 = 2.4 → 3 TPs, reached at 0.6; 80 % → 3.2 → 4 TPs at 0.4; 50 % → 2 at 0.7.
        assert_eq!(threshold_for_recall(&s, 4, 0.6), Some(0.6));
        assert_eq!(threshold_for_recall(&s, 4, 0.8), Some(0.4));
        assert_eq!(threshold_for_recall(&s, 4, 0.5), Some(0.7));
        // 5 ground truths: 80 % needs 4 TPs — reached; 100 % needs 5 — never.
        assert_eq!(threshold_for_recall(&s, 5, 0.8), Some(0.4));
        assert_eq!(threshold_for_recall(&s, 5, 1.0), None);
        assert_eq!(threshold_for_recall(&s, 0, 0.5), None);
    }

    #[test]
    fn displacement_errors_by_hand() {
        let truth: Vec<Option<[f64; 2]>> = vec![Some([0.0, 0.0]), Some([10.0, 0.0]), Some([20.0, 1.0]), Some([30.0, 3.0])];
        let exact: Vec<[f64; 2]> = truth.iter().map(|t| t.unwrap()).collect();
        assert_eq!(ade_fde(&exact, &truth), Some((0.0, 0.0)));
        // A constant offset of (3, 4) m: every error 5 m → ADE = FDE = 5.
        let off: Vec<[f64; 2]> = exact.iter().map(|p| [p[0] + 3.0, p[1] + 4.0]).collect();
        let (a, f) = ade_fde(&off, &truth).unwrap();
        assert!((a - 5.0).abs() < 1e-12 && (f - 5.0).abs() < 1e-12);
        // Errors 0, 1, 2, 3 m along x: ADE 1.5, FDE 3.
        let grow: Vec<[f64; 2]> = exact.iter().enumerate().map(|(k, p)| [p[0] + k as f64, p[1]]).collect();
        assert_eq!(ade_fde(&grow, &truth), Some((1.5, 3.0)));
        // An unlabelled point: no figure.
        let mut partial = truth.clone();
        partial[3] = None;
        assert_eq!(ade_fde(&exact, &partial), None);
        // minADE over modes: the best of the first k.
        let modes = vec![off.clone(), grow.clone(), exact.clone()];
        assert_eq!(min_ade(&modes, &truth, 1), Some(5.0));
        assert_eq!(min_ade(&modes, &truth, 2), Some(1.5));
        assert_eq!(min_ade(&modes, &truth, 3), Some(0.0));
        assert_eq!(min_ade(&modes, &truth, 15), Some(0.0));
        // Calibration: 2 of 3 errors inside their scale.
        assert_eq!(within_one_scale(&[(0.5, 1.0), (-1.0, 1.0), (2.0, 1.0)]), 2);
        assert!((LAPLACE_WITHIN_ONE_SCALE - (1.0 - (-1f64).exp())).abs() < 1e-15);
    }
}
