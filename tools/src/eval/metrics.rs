//! Matching and average precision.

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
}
