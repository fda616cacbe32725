//! Rotated BEV boxes and exact polygon-clipping IoU.

/// An oriented box in the ground plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BevBox {
    /// Centre x, m.
    pub x: f64,
    /// Centre y, m.
    pub y: f64,
    /// Heading, rad (counter-clockwise from x).
    pub yaw: f64,
    /// Extent along the heading, m.
    pub length: f64,
    /// Extent across the heading, m.
    pub width: f64,
}

impl BevBox {
    /// Corners in counter-clockwise order.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (c, s) = (self.yaw.cos(), self.yaw.sin());
        let (hl, hw) = (self.length / 2.0, self.width / 2.0);
        [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]].map(|[u, v]| [self.x + c * u - s * v, self.y + s * u + c * v])
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        self.length.max(0.0) * self.width.max(0.0)
    }
}

/// Area of a simple polygon (shoelace; positive for counter-clockwise order).
pub fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    if n < 3 {
        return 0.0;
    }
    (0..n).map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1]).sum::<f64>() / 2.0
}

/// Clips the convex polygon `subject` by the convex counter-clockwise polygon `clip`
/// (Sutherland–Hodgman).
fn clip_convex(subject: &[[f64; 2]], clip: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
        let side = |p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t]);
            }
        }
    }
    out
}

/// Intersection over union of two rotated boxes, exact up to floating point.
pub fn rotated_iou(a: &BevBox, b: &BevBox) -> f64 {
    let (aa, ab) = (a.area(), b.area());
    if aa <= 0.0 || ab <= 0.0 {
        return 0.0;
    }
    // Quick reject by bounding circles.
    let r = 0.5 * (a.length.hypot(a.width) + b.length.hypot(b.width));
    if (a.x - b.x).hypot(a.y - b.y) > r {
        return 0.0;
    }
    let inter = polygon_area(&clip_convex(&a.corners(), &b.corners())).max(0.0);
    let union = aa + ab - inter;
    if union <= 0.0 { 0.0 } else { (inter / union).clamp(0.0, 1.0) }
}

/// Indices of the `k` highest scores, highest first (ties: lower index first); NaN scores last.
pub fn top_k(scores: &[f32], k: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..scores.len()).collect();
    idx.sort_by(|&i, &j| scores[j].partial_cmp(&scores[i]).unwrap_or_else(|| scores[i].is_nan().cmp(&scores[j].is_nan())).then(i.cmp(&j)));
    idx.truncate(k);
    idx
}

/// Greedy rotated-box NMS: visits boxes by descending score and keeps a box unless it overlaps an
/// already kept one with IoU above `iou_threshold`; returns at most `max_keep` indices.
pub fn nms_rotated(boxes: &[BevBox], scores: &[f32], iou_threshold: f64, max_keep: usize) -> Vec<usize> {
    assert_eq!(boxes.len(), scores.len(), "one score per box");
    let order = top_k(scores, scores.len());
    let mut keep: Vec<usize> = Vec::new();
    for i in order {
        if keep.len() >= max_keep {
            break;
        }
        if keep.iter().all(|&k| rotated_iou(&boxes[i], &boxes[k]) <= iou_threshold) {
            keep.push(i);
        }
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, SQRT_2};

    fn bx(x: f64, y: f64, yaw: f64, l: f64, w: f64) -> BevBox {
        BevBox { x, y, yaw, length: l, width: w }
    }

    #[test]
    fn iou_by_hand() {
        let a = bx(0.0, 0.0, 0.0, 2.0, 2.0);
        // identical
        assert!((rotated_iou(&a, &a) - 1.0).abs() < 1e-12);
        // shifted by 1 m: intersection 1 × 2 = 2, union 4 + 4 − 2 = 6
        assert!((rotated_iou(&a, &bx(1.0, 0.0, 0.0, 2.0, 2.0)) - 1.0 / 3.0).abs() < 1e-12);
        // shifted diagonally by (1, 1): intersection 1, union 7
        assert!((rotated_iou(&a, &bx(1.0, 1.0, 0.0, 2.0, 2.0)) - 1.0 / 7.0).abs() < 1e-12);
        // the same square turned 45°: intersection = 4 − 4·(2 − √2)²/2 (four corner triangles
        // cut off), union = 8 − intersection, IoU = 1/√2
        assert!((rotated_iou(&a, &bx(0.0, 0.0, FRAC_PI_4, 2.0, 2.0)) - 1.0 / SQRT_2).abs() < 1e-12);
        // a 4 × 1 box and the same box turned 90° about the same centre: a 1 × 1 cross, IoU 1/7
        assert!((rotated_iou(&bx(0.0, 0.0, 0.0, 4.0, 1.0), &bx(0.0, 0.0, FRAC_PI_2, 4.0, 1.0)) - 1.0 / 7.0).abs() < 1e-12);
        // yaw and yaw + π describe the same box
        assert!((rotated_iou(&bx(3.0, 2.0, 0.3, 4.5, 1.9), &bx(3.0, 2.0, 0.3 + std::f64::consts::PI, 4.5, 1.9)) - 1.0).abs() < 1e-12);
        // disjoint, and merely touching
        assert_eq!(rotated_iou(&a, &bx(5.0, 0.0, 0.7, 2.0, 2.0)), 0.0);
        assert!(rotated_iou(&a, &bx(2.0, 0.0, 0.0, 2.0, 2.0)).abs() < 1e-12);
        // a small box inside a big one: IoU = small / big
        assert!((rotated_iou(&bx(0.0, 0.0, 0.0, 4.0, 4.0), &bx(0.5, 0.5, 0.9, 1.0, 1.0)) - 1.0 / 16.0).abs() < 1e-12);
        // symmetric
        let (p, q) = (bx(0.3, -0.2, 0.4, 4.6, 1.9), bx(1.1, 0.4, -0.5, 4.4, 1.8));
        assert!((rotated_iou(&p, &q) - rotated_iou(&q, &p)).abs() < 1e-12);
    }

    #[test]
    fn nms_on_overlapping_rotated_boxes() {
        // Two detections of one car (the second slightly shifted and turned), a car right next
        // to it (touching, IoU 0), and a third detection of the first car turned 45°.
        let boxes = [
            bx(10.0, 0.0, 0.0, 4.0, 2.0),
            bx(10.3, 0.1, 0.1, 4.0, 2.0),
            bx(10.0, 2.0, 0.0, 4.0, 2.0),
            bx(10.0, 0.0, FRAC_PI_4, 4.0, 2.0),
        ];
        let scores = [0.9, 0.95, 0.8, 0.7];
        // box 1 (0.95) is kept first; box 0 overlaps it (IoU ≈ 0.8) and goes; box 2 only touches
        // box 0's row and overlaps box 1 a little (the 0.1 m shift and turn); box 3 overlaps box 1.
        let keep = nms_rotated(&boxes, &scores, 0.5, 200);
        assert_eq!(keep[0], 1);
        assert!(!keep.contains(&0));
        assert!(keep.contains(&2));
        let iou13 = rotated_iou(&boxes[1], &boxes[3]);
        assert_eq!(keep.contains(&3), iou13 <= 0.5, "IoU(1, 3) = {iou13}");
        // A cap on the number kept.
        assert_eq!(nms_rotated(&boxes, &scores, 0.5, 1), vec![1]);
        // With a threshold of 1 nothing is suppressed; order is by score.
        assert_eq!(nms_rotated(&boxes, &scores, 1.0, 200), vec![1, 0, 2, 3]);
    }

    #[test]
    fn top_k_orders_by_score_then_index() {
        assert_eq!(top_k(&[0.1, 0.9, 0.5, 0.9, f32::NAN], 3), vec![1, 3, 2]);
        assert_eq!(top_k(&[0.1, f32::NAN, 0.2], 5), vec![2, 0, 1]);
    }
}
