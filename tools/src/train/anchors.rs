//! MultiPath anchors: k-means over the training futures (each actor's T waypoints in its own
//! frame, flattened to 2T numbers), k-means++ seeding, Lloyd iterations to convergence.

use crate::sim::rng::Rng;

fn dist2(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// `k` cluster centres of `points` (all of one length); deterministic given `seed`. Fewer points
/// than `k` repeat the points.
pub fn kmeans(points: &[Vec<f32>], k: usize, iters: usize, seed: u64) -> Vec<Vec<f32>> {
    assert!(!points.is_empty() && k > 0);
    if points.len() <= k {
        return (0..k).map(|i| points[i % points.len()].clone()).collect();
    }
    let mut rng = Rng::new(seed, 0xA4C4_0125);
    // k-means++: the first centre uniformly, the others with probability ∝ squared distance.
    let mut centres = vec![points[rng.below(points.len())].clone()];
    let mut near: Vec<f32> = points.iter().map(|p| dist2(p, &centres[0])).collect();
    while centres.len() < k {
        let total: f64 = near.iter().map(|&d| d as f64).sum();
        let mut r = rng.f64() * total;
        let mut pick = points.len() - 1;
        for (i, &d) in near.iter().enumerate() {
            r -= d as f64;
            if r <= 0.0 {
                pick = i;
                break;
            }
        }
        centres.push(points[pick].clone());
        for (n, p) in near.iter_mut().zip(points) {
            *n = n.min(dist2(p, centres.last().unwrap()));
        }
    }
    let dim = points[0].len();
    let mut assign = vec![usize::MAX; points.len()];
    for _ in 0..iters {
        let mut changed = false;
        for (a, p) in assign.iter_mut().zip(points) {
            let best = (0..k).min_by(|&i, &j| dist2(p, &centres[i]).total_cmp(&dist2(p, &centres[j]))).unwrap();
            if *a != best {
                (*a, changed) = (best, true);
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![vec![0f64; dim]; k];
        let mut counts = vec![0usize; k];
        for (&a, p) in assign.iter().zip(points) {
            counts[a] += 1;
            for (s, v) in sums[a].iter_mut().zip(p) {
                *s += *v as f64;
            }
        }
        for c in 0..k {
            if counts[c] > 0 {
                centres[c] = sums[c].iter().map(|s| (s / counts[c] as f64) as f32).collect();
            }
        }
    }
    centres
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kmeans_recovers_three_separated_clusters() {
        // Three clusters of 2D points around (0, 0), (10, 0), (0, 10), ±0.5.
        let mut pts = Vec::new();
        for (cx, cy) in [(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)] {
            for i in 0..20 {
                let (dx, dy) = ((i % 5) as f32 * 0.25 - 0.5, (i / 5) as f32 * 0.25 - 0.375);
                pts.push(vec![cx + dx, cy + dy]);
            }
        }
        let mut c = kmeans(&pts, 3, 50, 1);
        c.sort_by(|a, b| (a[0] + 2.0 * a[1]).total_cmp(&(b[0] + 2.0 * b[1])));
        // Each cluster's mean: offsets −0.5..0.5 in x average to 0, −0.375..0.375 in y to 0.
        for (got, want) in c.iter().zip([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]]) {
            assert!((got[0] - want[0]).abs() < 1e-5 && (got[1] - want[1]).abs() < 1e-5, "{got:?} vs {want:?}");
        }
        // Fewer points than clusters: the points repeat.
        assert_eq!(kmeans(&pts[..2], 3, 10, 1), vec![pts[0].clone(), pts[1].clone(), pts[0].clone()]);
    }
}
