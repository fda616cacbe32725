//! Bird's-eye-view renderer to PNG (tiny-skia): lidar points light blue, radar points orange with
//! their compensated velocity arrows, labels white, predictions gold — the paper's figures.
//! The view is the ego frame at the frame's time, x (forward) up.

use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

use liranet::pipeline::BevInputs;

use crate::sim::scene::FrameLabels;

/// A predicted object to draw in gold: box and trajectory, ego frame.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// Centre x, y; yaw; length; width.
    pub bbox: [f64; 5],
    /// Waypoints, ego frame.
    pub waypoints: Vec<[f64; 2]>,
}

/// Render settings.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Half side of the square view, m.
    pub half_extent: f64,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Extent of the BEV grid the inputs' map tensor covers: x_min, y_min and cell size, m.
    pub grid: [f64; 3],
}

impl Default for View {
    /// The compact preset's grid: [−40, 40)² at 0.4 m.
    fn default() -> Self {
        View { half_extent: 40.0, px_per_m: 10.0, grid: [-40.0, -40.0, 0.4] }
    }
}

impl View {
    /// A view of `cfg`'s whole lidar grid.
    pub fn for_config(cfg: &liranet::Config) -> Self {
        let l = &cfg.lidar;
        let half = (l.x_max - l.x_min).max(l.y_max - l.y_min) / 2.0;
        View { half_extent: half, px_per_m: 10.0, grid: [l.x_min, l.y_min, l.resolution_m] }
    }
}

/// Draws one frame: the lidar points of the reference sweep (ego frame, x, y), the radar points
/// with velocity vectors and the map from `inputs`, the labels and optional predictions.
pub fn render(inputs: &BevInputs, lidar_xy: &[[f32; 2]], labels: &FrameLabels, predictions: &[Prediction], view: View) -> Pixmap {
    let size = (2.0 * view.half_extent * view.px_per_m).round() as u32;
    let mut pm = Pixmap::new(size, size).expect("pixmap");
    pm.fill(Color::from_rgba8(18, 18, 22, 255));
    let k = view.px_per_m as f32;
    let e = view.half_extent as f32;
    // Ego (x forward, y left) → image: column from −y, row from −x.
    let to_px = |x: f32, y: f32| -> (f32, f32) { ((e - y) * k, (e - x) * k) };
    // Map: drivable area as a dim grey (channel 0 of the resampled map, lidar grid).
    let (mh, mw) = (inputs.map.shape[1], inputs.map.shape[2]);
    let (gx, gy, res) = (view.grid[0] as f32, view.grid[1] as f32, view.grid[2] as f32);
    let mut paint = Paint::default();
    paint.anti_alias = false;
    for r in 0..mh {
        for c in 0..mw {
            let v = inputs.map.data[r * mw + c];
            let line = inputs.map.data[2 * mh * mw + r * mw + c];
            if v > 0.5 || line > 0.5 {
                let (x, y) = (gx + (c as f32 + 0.5) * res, gy + (r as f32 + 0.5) * res);
                let (px, py) = to_px(x, y);
                let g = if line > 0.5 { 80 } else { 42 };
                paint.set_color_rgba8(g, g, g + 6, 255);
                let (x0, y0) = ((px - res * k / 2.0).floor(), (py - res * k / 2.0).floor());
                if let Some(rect) = Rect::from_xywh(x0, y0, (res * k).ceil() + 1.0, (res * k).ceil() + 1.0) {
                    pm.fill_rect(rect, &paint, Transform::identity(), None);
                }
            }
        }
    }
    // Lidar: light blue dots.
    paint.set_color_rgba8(135, 206, 250, 255);
    for p in lidar_xy {
        let (px, py) = to_px(p[0], p[1]);
        if let Some(rect) = Rect::from_xywh(px - 1.0, py - 1.0, 2.0, 2.0) {
            pm.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }
    paint.anti_alias = true;
    // Labels: white boxes.
    let stroke = Stroke { width: 2.0, ..Stroke::default() };
    let draw_box = |pm: &mut Pixmap, cx: f64, cy: f64, yaw: f64, l: f64, w: f64, rgb: (u8, u8, u8)| {
        let (c, s) = (yaw.cos(), yaw.sin());
        let corners = [(l / 2.0, w / 2.0), (l / 2.0, -w / 2.0), (-l / 2.0, -w / 2.0), (-l / 2.0, w / 2.0)];
        let mut pb = PathBuilder::new();
        for (i, (u, v)) in corners.iter().enumerate() {
            let (x, y) = to_px((cx + c * u - s * v) as f32, (cy + s * u + c * v) as f32);
            if i == 0 { pb.move_to(x, y) } else { pb.line_to(x, y) }
        }
        pb.close();
        // heading tick
        let (x0, y0) = to_px(cx as f32, cy as f32);
        let (x1, y1) = to_px((cx + c * l / 2.0) as f32, (cy + s * l / 2.0) as f32);
        pb.move_to(x0, y0);
        pb.line_to(x1, y1);
        if let Some(path) = pb.finish() {
            let mut p = Paint::default();
            p.set_color_rgba8(rgb.0, rgb.1, rgb.2, 255);
            p.anti_alias = true;
            pm.stroke_path(&path, &p, &stroke, Transform::identity(), None);
        }
    };
    let ego_yaw = labels.ego_yaw();
    for o in &labels.objects {
        let c = labels.world_to_ego([o.x, o.y]);
        draw_box(&mut pm, c[0], c[1], o.yaw - ego_yaw, o.length, o.width, (255, 255, 255));
    }
    // Radar: orange dots with velocity arrows (0.5 s of motion).
    let rp = &inputs.radar.points;
    let mut orange = Paint::default();
    orange.set_color_rgba8(255, 140, 0, 255);
    orange.anti_alias = true;
    for i in 0..rp.shape[0] {
        let v = &rp.data[i * 5..i * 5 + 5];
        let (px, py) = to_px(v[0], v[1]);
        if let Some(rect) = Rect::from_xywh(px - 2.5, py - 2.5, 5.0, 5.0) {
            pm.fill_rect(rect, &orange, Transform::identity(), None);
        }
        let (qx, qy) = to_px(v[0] + 0.5 * v[3], v[1] + 0.5 * v[4]);
        let mut pb = PathBuilder::new();
        pb.move_to(px, py);
        pb.line_to(qx, qy);
        if let Some(path) = pb.finish() {
            pm.stroke_path(&path, &orange, &Stroke { width: 1.5, ..Stroke::default() }, Transform::identity(), None);
        }
    }
    // Predictions: gold.
    for p in predictions {
        draw_box(&mut pm, p.bbox[0], p.bbox[1], p.bbox[2], p.bbox[3], p.bbox[4], (218, 165, 32));
        let mut pb = PathBuilder::new();
        let (x, y) = to_px(p.bbox[0] as f32, p.bbox[1] as f32);
        pb.move_to(x, y);
        for w in &p.waypoints {
            let (x, y) = to_px(w[0] as f32, w[1] as f32);
            pb.line_to(x, y);
        }
        if let Some(path) = pb.finish() {
            let mut gold = Paint::default();
            gold.set_color_rgba8(218, 165, 32, 255);
            pm.stroke_path(&path, &gold, &Stroke { width: 2.0, ..Stroke::default() }, Transform::identity(), None);
        }
    }
    // Ego: a small gold-free grey box.
    draw_box(&mut pm, 0.0, 0.0, 0.0, 4.7, 1.9, (120, 220, 120));
    pm
}
