//! Markdown tables in the layout of the paper: Table 1 (ADE/FDE at 60 % and 80 % recall, all
//! and moving vehicles), the multi-hypothesis table (minADE_k, calibration), detection AP.

use super::metrics::LAPLACE_WITHIN_ONE_SCALE;
use super::protocol::{ModelReport, RecallPoint};

/// A distance in metres with two decimals, "—" when undefined.
pub fn metres(v: f64) -> String {
    if v.is_finite() { format!("{v:.2}") } else { "—".into() }
}

fn point_cells(p: &RecallPoint) -> String {
    let thr = p.threshold.map(|t| format!("{t:.2}")).unwrap_or_else(|| "not reached".into());
    format!("{} | {} | {} | {} | {} / {} | {}", metres(p.all.ade), metres(p.all.fde), metres(p.moving.ade), metres(p.moving.fde), p.all.n, p.moving.n, thr)
}

/// Table 1: one row per model, then the classical baseline on each model's detections.
pub fn trajectory_table(reports: &[ModelReport]) -> String {
    let mut s = String::new();
    s.push_str("| method | 60 %: ADE | FDE | ADE moving | FDE moving | TPs all / moving | score thr. | 80 %: ADE | FDE | ADE moving | FDE moving | TPs all / moving | score thr. |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in reports {
        s.push_str(&format!("| {} | {} | {} |\n", r.label, point_cells(&r.recall_points[0]), point_cells(&r.recall_points[1])));
    }
    for r in reports {
        s.push_str(&format!("| detect → track (Kalman CV) → predict, on {} detections | {} | {} |\n", r.label, point_cells(&r.baseline[0]), point_cells(&r.baseline[1])));
    }
    s
}

/// The multi-hypothesis table: minADE_k at 80 % recall and calibration of the most probable mode.
pub fn multi_table(reports: &[ModelReport]) -> String {
    let mut s = String::new();
    let ks: Vec<usize> = reports.first().map(|r| r.multi.min_ade.iter().map(|m| m.0).collect()).unwrap_or_default();
    s.push_str("| model | modes |");
    for k in &ks {
        s.push_str(&format!(" minADE_{k} |"));
    }
    s.push_str(&format!(" within 1 σ, x | within 1 σ, y (nominal {:.1} %) |\n|---|---|", 100.0 * LAPLACE_WITHIN_ONE_SCALE));
    for _ in &ks {
        s.push_str("---|");
    }
    s.push_str("---|---|\n");
    for r in reports {
        s.push_str(&format!("| {} | {} |", r.label, r.multi.modes));
        for (_, v, _) in &r.multi.min_ade {
            s.push_str(&format!(" {} |", metres(*v)));
        }
        s.push_str(&format!(" {:.1} % | {:.1} % |\n", 100.0 * r.multi.calibration[0], 100.0 * r.multi.calibration[1]));
    }
    s
}

/// Detection: AP at IoU 0.5 and 0.7.
pub fn detection_table(reports: &[ModelReport]) -> String {
    let mut s = String::from("| model | radar | frames | vehicles | AP@0.5 | AP@0.7 |\n|---|---|---|---|---|---|\n");
    for r in reports {
        s.push_str(&format!("| {} | {} | {} | {} | {:.3} | {:.3} |\n", r.label, if r.radar { "on" } else { "off" }, r.frames, r.ground_truth, r.ap[0], r.ap[1]));
    }
    s
}

/// Relative change `(a − b) / b` in percent, as text.
pub fn relative(a: f64, b: f64) -> String {
    if a.is_finite() && b.is_finite() && b != 0.0 { format!("{:+.1} %", 100.0 * (a - b) / b) } else { "—".into() }
}

/// The headline comparisons: radar against no radar, and the model against the baseline.
pub fn comparisons(radar: Option<&ModelReport>, off: Option<&ModelReport>) -> String {
    let mut s = String::from("| comparison | recall | FDE all | FDE moving |\n|---|---|---|---|\n");
    for (i, rec) in ["60 %", "80 %"].iter().enumerate() {
        if let (Some(r), Some(o)) = (radar, off) {
            let (a, b) = (&r.recall_points[i], &o.recall_points[i]);
            s.push_str(&format!("| {} vs {} | {rec} | {} | {} |\n", r.label, o.label, relative(a.all.fde, b.all.fde), relative(a.moving.fde, b.moving.fde)));
        }
        if let Some(r) = radar {
            let (a, b) = (&r.recall_points[i], &r.baseline[i]);
            s.push_str(&format!("| {} vs Kalman baseline on its detections | {rec} | {} | {} |\n", r.label, relative(a.all.fde, b.all.fde), relative(a.moving.fde, b.moving.fde)));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_change_text() {
        assert_eq!(relative(0.85, 1.0), "-15.0 %");
        assert_eq!(relative(1.2, 1.0), "+20.0 %");
        assert_eq!(relative(f64::NAN, 1.0), "—");
        assert_eq!(relative(1.0, 0.0), "—");
    }
}
