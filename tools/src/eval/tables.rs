//! Markdown tables in the layout of the paper: Table 1 (ADE/FDE at 60 % and 80 % recall, all
//! and moving vehicles), the multi-hypothesis table (minADE_k, calibration), detection AP.

use super::metrics::LAPLACE_WITHIN_ONE_SCALE;
use super::protocol::{ModelReport, RecallPoint};
use super::records::FrameRecord;
use super::stats::{paired_arms, seeds_of, spread, unpaired_fde};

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
    s.push_str(&format!(" within 1 σ, along heading | across heading (nominal {:.1} %) | reference x | reference y |\n|---|---|", 100.0 * LAPLACE_WITHIN_ONE_SCALE));
    for _ in &ks {
        s.push_str("---|");
    }
    s.push_str("---|---|---|---|\n");
    for r in reports {
        s.push_str(&format!("| {} | {} |", r.label, r.multi.modes));
        for (_, v, _) in &r.multi.min_ade {
            s.push_str(&format!(" {} |", metres(*v)));
        }
        s.push_str(&format!(
            " {:.1} % | {:.1} % | {:.1} % | {:.1} % |\n",
            100.0 * r.multi.calibration_actor[0],
            100.0 * r.multi.calibration_actor[1],
            100.0 * r.multi.calibration[0],
            100.0 * r.multi.calibration[1]
        ));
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

/// A model's report with its records.
pub type Evaluated<'a> = (&'a ModelReport, &'a [FrameRecord]);

/// The headline comparisons with 95 % bootstrap intervals over scenes: radar against no radar
/// (each over its own true positives, and paired on the vehicles both matched), and each model
/// against the Kalman baseline on its own detections (the same true positives).
pub fn comparisons(radar: Option<Evaluated>, off: Option<Evaluated>) -> String {
    let mut s = String::from("| comparison | recall | FDE all [95 % CI] | FDE moving [95 % CI] |\n|---|---|---|---|\n");
    for (i, rec) in ["60 %", "80 %"].iter().enumerate() {
        if let (Some((r, rf)), Some((o, of))) = (radar, off) {
            let seeds = seeds_of(rf);
            let (a, b) = (&r.recall_points[i], &o.recall_points[i]);
            let (all, mov) = (unpaired_fde((rf, a), (of, b), false, &seeds), unpaired_fde((rf, a), (of, b), true, &seeds));
            s.push_str(&format!("| {} vs {}, each on its own TPs | {rec} | {} | {} |\n", r.label, o.label, all.percent(), mov.percent()));
            let [pa, pm] = paired_arms(&[(rf, a)], &[(of, b)], &seeds);
            s.push_str(&format!("| {} vs {}, paired (TPs of both: {} / {} moving) | {rec} | {} | {} |\n", r.label, o.label, pa.n, pm.n, pa.fde_change.percent(), pm.fde_change.percent()));
        }
        for (m, mf) in [radar, off].into_iter().flatten() {
            let seeds = seeds_of(mf);
            let (a, b) = (&m.recall_points[i], &m.baseline[i]);
            s.push_str(&format!("| {} vs Kalman baseline on its detections | {rec} | {} | {} |\n", m.label, unpaired_fde((mf, a), (mf, b), false, &seeds).percent(), unpaired_fde((mf, a), (mf, b), true, &seeds).percent()));
        }
    }
    s
}

/// The paired comparison of arm A against arm B (one or more training seeds each) at 60 % and
/// 80 % recall, all and moving vehicles: the vehicles every model of both arms matched, each
/// arm's mean over its models, the relative change with its 95 % interval over scenes.
pub fn paired_table(a_label: &str, a: &[Evaluated], b_label: &str, b: &[Evaluated]) -> String {
    let mut s = format!("| recall | vehicles | n | ADE {a_label} | ADE {b_label} | ADE change [95 % CI] | FDE {a_label} | FDE {b_label} | FDE change [95 % CI] |\n|---|---|---|---|---|---|---|---|---|\n");
    let Some(first) = a.first() else { return s };
    let seeds = seeds_of(first.1);
    for (i, rec) in ["60 %", "80 %"].iter().enumerate() {
        let pa: Vec<(&[FrameRecord], &RecallPoint)> = a.iter().map(|(r, f)| (*f, &r.recall_points[i])).collect();
        let pb: Vec<(&[FrameRecord], &RecallPoint)> = b.iter().map(|(r, f)| (*f, &r.recall_points[i])).collect();
        let rows = paired_arms(&pa, &pb, &seeds);
        for (name, r) in ["all", "moving"].iter().zip(rows) {
            s.push_str(&format!("| {rec} | {name} | {} | {} | {} | {} | {} | {} | {} |\n", r.n, metres(r.ade[0]), metres(r.ade[1]), r.ade_change.percent(), metres(r.fde[0]), metres(r.fde[1]), r.fde_change.percent()));
        }
    }
    s
}

/// Several training seeds per arm: each seed's figures, then per arm the mean, the sample
/// standard deviation and the range (min–max) over its seeds.
pub fn seeds_table(arms: &[(String, Vec<&ModelReport>)]) -> String {
    let mut s = String::from("| arm | model | AP@0.5 | AP@0.7 | FDE all, 60 % | FDE moving, 60 % | FDE all, 80 % | FDE moving, 80 % |\n|---|---|---|---|---|---|---|---|\n");
    let figs = |r: &ModelReport| [r.ap[0], r.ap[1], r.recall_points[0].all.fde, r.recall_points[0].moving.fde, r.recall_points[1].all.fde, r.recall_points[1].moving.fde];
    for (arm, reps) in arms {
        for r in reps {
            let f = figs(r);
            s.push_str(&format!("| {arm} | {} | {:.3} | {:.3} | {} | {} | {} | {} |\n", r.label, f[0], f[1], metres(f[2]), metres(f[3]), metres(f[4]), metres(f[5])));
        }
        let cols: Vec<(f64, f64, f64, f64)> = (0..6).map(|j| spread(&reps.iter().map(|r| figs(r)[j]).collect::<Vec<_>>())).collect();
        let cell = |j: usize, c: &(f64, f64, f64, f64)| {
            let d = if j < 2 { 3 } else { 2 };
            let sd = if c.1.is_finite() { format!("{:.*}", d, c.1) } else { "—".into() };
            format!("{:.*} ± {sd} ({:.*}–{:.*})", d, c.0, d, c.2, d, c.3)
        };
        s.push_str(&format!("| **{arm}: mean ± sd (min–max), {} seeds** | | {} |\n", reps.len(), cols.iter().enumerate().map(|(j, c)| cell(j, c)).collect::<Vec<_>>().join(" | ")));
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

    #[test]
    fn seed_spread_rows() {
        use crate::eval::protocol::{DisplacementStats, RecallPoint};
        let rep = |label: &str, ap: f64, fde: f64| ModelReport {
            label: label.into(),
            ap: [ap, ap / 2.0],
            recall_points: vec![RecallPoint { all: DisplacementStats { n: 1, ade: 0.0, fde }, moving: DisplacementStats { n: 1, ade: 0.0, fde: 2.0 * fde }, ..Default::default() }; 2],
            ..Default::default()
        };
        let (a, b, c) = (rep("radar@s1", 0.5, 1.0), rep("radar@s2", 0.6, 2.0), rep("radar@s3", 0.7, 3.0));
        let t = seeds_table(&[("radar".into(), vec![&a, &b, &c])]);
        // AP mean 0.6, sd 0.1, range 0.5–0.7; FDE all 2 ± 1 (1–3), moving 4 ± 2 (2–6).
        assert!(t.contains("| **radar: mean ± sd (min–max), 3 seeds** | | 0.600 ± 0.100 (0.500–0.700) | 0.300 ± 0.050 (0.250–0.350) | 2.00 ± 1.00 (1.00–3.00) | 4.00 ± 2.00 (2.00–6.00) |"), "{t}");
        assert_eq!(t.lines().count(), 2 + 3 + 1);
    }
}
