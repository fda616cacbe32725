//! Training targets from simulator labels (paper §3.5 and appendix): a BEV cell is positive when
//! it contains an object's centre; positives regress the centre offset from the cell centre,
//! heading as (sin, cos), and log length / width; trajectories are the future centres expressed in
//! the actor's own frame at the frame time (x along its heading), matching the rotated
//! actor-centred ROI. Only vehicles with at least one lidar point are trained on (appendix).

use crate::sim::scene::FrameLabels;

/// The detection grid: cell (row, col) covers x ∈ [x_min + col·res, …), y ∈ [y_min + row·res, …)
/// in the reference vehicle frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetGrid {
    /// Left edge, m.
    pub x_min: f64,
    /// Bottom edge, m.
    pub y_min: f64,
    /// Cell size, m.
    pub res: f64,
    /// Rows.
    pub height: usize,
    /// Columns.
    pub width: usize,
}

/// One positive object.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectTarget {
    /// Index of the label in the frame.
    pub label: usize,
    /// Its cell (row · width + col).
    pub cell: usize,
    /// Box in the reference frame: x, y, yaw, length, width.
    pub bbox: [f64; 5],
    /// Regression target: dx, dy (from the cell centre, m), sin yaw, cos yaw, ln length, ln width.
    pub reg: [f32; 6],
    /// Future centres in the actor frame at t (None where the label has none).
    pub future: Vec<Option<[f32; 2]>>,
    /// Whether the object moves.
    pub moving: bool,
}

/// Targets of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameTargets {
    /// `[H·W]` 1 at positive cells.
    pub cls: Vec<f32>,
    /// Positives, one per object (two objects in one cell: the one nearer the cell centre wins).
    pub objects: Vec<ObjectTarget>,
}

/// Builds the targets of a frame on `grid`.
pub fn frame_targets(labels: &FrameLabels, grid: &DetGrid) -> FrameTargets {
    let ego_yaw = labels.ego_yaw();
    let mut cls = vec![0f32; grid.height * grid.width];
    let mut best: std::collections::HashMap<usize, (f64, ObjectTarget)> = std::collections::HashMap::new();
    for (li, o) in labels.objects.iter().enumerate() {
        if o.lidar_points == 0 {
            continue;
        }
        let c = labels.world_to_ego([o.x, o.y]);
        let (fc, fr) = ((c[0] - grid.x_min) / grid.res, (c[1] - grid.y_min) / grid.res);
        if fc < 0.0 || fr < 0.0 || fc >= grid.width as f64 || fr >= grid.height as f64 {
            continue;
        }
        let (col, row) = (fc as usize, fr as usize);
        let (cx, cy) = (grid.x_min + (col as f64 + 0.5) * grid.res, grid.y_min + (row as f64 + 0.5) * grid.res);
        let yaw = crate::sim::world::wrap(o.yaw - ego_yaw);
        let (cs, sn) = (o.yaw.cos(), o.yaw.sin());
        let future = o
            .future
            .iter()
            .map(|f| {
                f.map(|p| {
                    let (dx, dy) = (p[0] - o.x, p[1] - o.y);
                    [(cs * dx + sn * dy) as f32, (-sn * dx + cs * dy) as f32]
                })
            })
            .collect();
        let t = ObjectTarget {
            label: li,
            cell: row * grid.width + col,
            bbox: [c[0], c[1], yaw, o.length, o.width],
            reg: [(c[0] - cx) as f32, (c[1] - cy) as f32, yaw.sin() as f32, yaw.cos() as f32, o.length.ln() as f32, o.width.ln() as f32],
            future,
            moving: o.moving,
        };
        let d = (c[0] - cx).hypot(c[1] - cy);
        match best.get(&t.cell) {
            Some((bd, _)) if *bd <= d => {}
            _ => {
                best.insert(t.cell, (d, t));
            }
        }
    }
    let mut objects: Vec<ObjectTarget> = best.into_values().map(|(_, t)| t).collect();
    objects.sort_by_key(|t| t.label);
    for t in &objects {
        cls[t.cell] = 1.0;
    }
    FrameTargets { cls, objects }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scene::Label;
    use liranet::geometry::{pose_to_col_major, pose_xy_yaw};

    fn label(x: f64, y: f64, yaw: f64, future: Vec<Option<[f64; 2]>>, lidar_points: u32) -> Label {
        Label { id: 1, class: 0, x, y, yaw, length: 4.0, width: 2.0, height: 1.5, speed: 10.0, accel: 0.0, yaw_rate: 0.0, moving: true, future, lidar_points, radar_points: 0 }
    }

    #[test]
    fn targets_by_hand() {
        // Ego at (100, 50) heading 90° (north). An object at world (95, 62) heading 180° (west),
        // moving west at 10 m/s: its futures at +0.5 s, +1 s are (90, 62), (85, 62).
        // In the ego frame (x = north, y = west): (62 − 50, −(95 − 100)) = (12, 5), yaw 90°.
        // Grid: [−40, 40)² at 0.8 m: col ⌊52/0.8⌋ = 65 (centre 12.4), row ⌊45/0.8⌋ = 56 (centre 5.2).
        let grid = DetGrid { x_min: -40.0, y_min: -40.0, res: 0.8, height: 100, width: 100 };
        let frame = FrameLabels {
            t_us: 0,
            ego_pose: pose_to_col_major(&pose_xy_yaw(100.0, 50.0, std::f64::consts::FRAC_PI_2)),
            objects: vec![
                label(95.0, 62.0, std::f64::consts::PI, vec![Some([90.0, 62.0]), Some([85.0, 62.0]), None], 12),
                label(96.0, 62.0, 0.0, vec![], 0), // no lidar points: not a training target
            ],
        };
        let t = frame_targets(&frame, &grid);
        assert_eq!(t.objects.len(), 1);
        let o = &t.objects[0];
        assert_eq!(o.cell, 56 * 100 + 65);
        assert_eq!(t.cls.iter().sum::<f32>(), 1.0);
        assert_eq!(t.cls[56 * 100 + 65], 1.0);
        assert!((o.bbox[0] - 12.0).abs() < 1e-9 && (o.bbox[1] - 5.0).abs() < 1e-9);
        assert!((o.bbox[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        let want = [12.0 - 12.4, 5.0 - 5.2, 1.0, 0.0, 4f32.ln() as f64, 2f32.ln() as f64];
        for k in 0..6 {
            assert!((o.reg[k] as f64 - want[k]).abs() < 1e-5, "reg[{k}] = {} vs {}", o.reg[k], want[k]);
        }
        // Futures in the actor frame: straight ahead, 5 m and 10 m.
        let f: Vec<_> = o.future.iter().map(|p| p.map(|q| [q[0].round(), q[1].round()])).collect();
        assert_eq!(f, vec![Some([5.0, 0.0]), Some([10.0, 0.0]), None]);
    }
}
