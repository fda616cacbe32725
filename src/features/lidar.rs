//! Lidar occupancy: `[L·Z, H, W]` f32 in {0, 1}. Channel `l·Z + k` is height bin `k` of sweep
//! slot `l` (slot 0 = the reference sweep). Cell `(row, col)` covers
//! `x ∈ [x_min + col·res, …)`, `y ∈ [y_min + row·res, …)`, bin `k` covers `z ∈ [z_min + k·zres, …)`.

use rayon::prelude::*;

use crate::config::Config;
use crate::geometry::{Pose, affine_f32};
use crate::sensors::Points;

use super::Tensor;

/// One sweep slot: the points (vehicle frame at capture) and the transform into the reference
/// frame; `None` for a slot with no sweep (left all zeros).
pub type SweepSlot<'a> = Option<(&'a Points, Pose)>;

/// Voxelises the sweep slots into the occupancy volume. Returns the tensor and, per slot, the
/// number of points that fell inside the grid.
pub fn voxelize(cfg: &Config, slots: &[SweepSlot<'_>]) -> (Tensor<f32>, Vec<usize>) {
    let mut t = Tensor { shape: vec![], data: Vec::new() };
    let counts = voxelize_into(cfg, slots, &mut t);
    (t, counts)
}

/// As [`voxelize`], writing into `t` and reusing its allocation (no page faults on a warm
/// buffer: at 10 Hz this is the difference between ~1 ms and ~2 ms on the compact grid).
pub fn voxelize_into(cfg: &Config, slots: &[SweepSlot<'_>], t: &mut Tensor<f32>) -> Vec<usize> {
    let d = cfg.dims();
    let (h, w, z) = (d.height, d.width, d.z_bins);
    let l = &cfg.lidar;
    let per_slot = z * h * w;
    t.shape = vec![slots.len() * z, h, w];
    let n = slots.len() * per_slot;
    if t.data.len() == n {
        t.data.par_chunks_mut(per_slot.max(1)).for_each(|c| c.fill(0.0));
    } else {
        t.data = vec![0.0; n];
    }
    let inv = (1.0 / l.resolution_m) as f32;
    let zinv = (1.0 / l.z_resolution_m) as f32;
    let (x0, y0, z0) = (l.x_min as f32, l.y_min as f32, l.z_min as f32);
    let counts: Vec<usize> = t
        .data
        .par_chunks_mut(per_slot.max(1))
        .zip(slots.par_iter())
        .map(|(out, slot)| {
            let Some((pts, tf)) = slot else { return 0 };
            let m = affine_f32(tf);
            let mut inside = 0usize;
            for i in 0..pts.len() {
                let (px, py, pz) = (pts.x[i], pts.y[i], pts.z[i]);
                let x = m[0][0] * px + m[0][1] * py + m[0][2] * pz + m[0][3];
                let y = m[1][0] * px + m[1][1] * py + m[1][2] * pz + m[1][3];
                let zz = m[2][0] * px + m[2][1] * py + m[2][2] * pz + m[2][3];
                let c = (x - x0) * inv;
                let r = (y - y0) * inv;
                let k = (zz - z0) * zinv;
                // Truncation equals floor for non-negative values, and avoids a libm call per
                // coordinate on the x86-64 baseline (no SSE4.1 `roundps`).
                if !(c >= 0.0 && r >= 0.0 && k >= 0.0) {
                    continue;
                }
                let (c, r, k) = (c as usize, r as usize, k as usize);
                if c >= w || r >= h || k >= z {
                    continue;
                }
                out[(k * h + r) * w + c] = 1.0;
                inside += 1;
            }
            inside
        })
        .collect();
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pose_xy_yaw;

    #[test]
    fn known_point_lands_in_known_cell_and_bin() {
        let cfg = Config::compact(); // x, y ∈ [−40, 40) at 0.4 m; z ∈ [−1.7, 4.3) at 1 m
        // (10.5, −3.3, 1.5): col = (10.5 + 40)/0.4 = 126.25 → 126; row = (−3.3 + 40)/0.4 = 91.75 → 91;
        // bin = (1.5 + 1.7)/1 = 3.2 → 3.
        let pts = Points { x: vec![10.5, 100.0], y: vec![-3.3, 0.0], z: vec![1.5, 0.0], value: vec![0.0, 0.0] };
        let id = pose_xy_yaw(0.0, 0.0, 0.0);
        let (t, counts) = voxelize(&cfg, &[Some((&pts, id)), None]);
        assert_eq!(t.shape, vec![12, 200, 200]);
        assert_eq!(counts, vec![1, 0]);
        let idx = (3 * 200 + 91) * 200 + 126;
        assert_eq!(t.data[idx], 1.0);
        assert_eq!(t.data.iter().sum::<f32>(), 1.0);
    }

    #[test]
    fn grid_edges_are_half_open() {
        let cfg = Config::compact();
        let pts = Points {
            x: vec![-40.0, 40.0, 0.0, 0.0],
            y: vec![-40.0, 0.0, 0.0, 0.0],
            z: vec![-1.7, 0.0, 4.3, -1.71],
            value: vec![0.0; 4],
        };
        let (t, counts) = voxelize(&cfg, &[Some((&pts, pose_xy_yaw(0.0, 0.0, 0.0)))]);
        assert_eq!(counts, vec![1]); // only the (−40, −40, −1.7) corner is inside
        assert_eq!(t.data[0], 1.0);
    }
}
