//! `liranet eval --diagnostics`: why the model predicts what it predicts.
//!
//! - **Predictability ceiling**: oracle constant-velocity (CV) and constant-acceleration (CA)
//!   predictors from the ground-truth history (the labelled centres of the same instance over the
//!   0.5 s history window, [`super::records::GtRecord::history`]): per axis, a least-squares
//!   polynomial of degree 1 (CV) or 2 (CA) in τ ≤ 0 through the history points, and the forecast
//!   `p(t) = p_now + f(t) − f(0)`; evaluated with eq. 2 (t = 0, 1, 2, 3 s) on the ground-truth
//!   vehicles the protocol evaluates (all, and moving), and on the model's moving true positives
//!   beside the model's own error; and the **acceleration read-out**: how much of the
//!   along-heading displacement beyond constant speed the model's 3 s forecast carries (a
//!   least-squares slope on the truth's; [`acceleration_readout`]).
//! - **Heading**: |Δψ| = |wrap(ψ_det − ψ_gt)| of true positives (moving and static), histogram and
//!   flip rate (|Δψ| > 90°), with the FDE of flipped and unflipped moving true positives.
//! - **ROIs**: FDE of the trajectory header on ROIs at the ground-truth boxes against the
//!   detected ROIs (the runtime's), on the same true positives, with a paired interval.
//! - **Recall** on moving and on static vehicles, at the 60 % / 80 % thresholds and at the
//!   lowest evaluated score.
//! - **Radar zeroed**: the radar model replayed without any radar frame (the radar graph is
//!   empty): AP and FDE against the same model with radar.
//! - **Motion-evidence probes** ([`crate::sim::scripted`]): one car at 8 m/s overtaken by the ego
//!   at 10 m/s, left or right of the ego, with or without its radar Doppler negated; the forecast
//!   3 s displacement along the car's true heading against the truth (24 m). And the false
//!   positives per run on the empty road.

use liranet::Config;
use liranet::decode::kinematics;

use super::protocol::{CollectOptions, HISTORY_WINDOW_S, ModelReport, RECALLS, RecallPoint, collect_scene, match_all};
use super::records::{FrameRecord, GtRecord, TruePositive, eq2_points, eq2_truth, whole_second_indices};
use super::metrics::ade_fde;
use super::plots::{ATTRIBUTES, Attribute};
use super::stats::{Interval, ci, scene_sums, seeds_of};
use super::tables::metres;
use crate::sim::scene::{Scene, SceneConfig};
use crate::sim::scripted::{self, Placement, Script};

/// Least-squares polynomial of degree `degree` (≤ 2, lowered to what the points support) per
/// axis through `history` ((τ, position), τ ≤ 0, the last at τ = 0), extrapolated to `times` as
/// `p_now + f(t) − f(0)` with `p_now` the last history position; only the points of the last
/// [`HISTORY_WINDOW_S`] count (a record's history may reach further back, for a longer radar
/// history). `None` without history.
pub fn oracle(history: &[(f64, [f64; 2])], degree: usize, times: &[f64]) -> Option<Vec<[f64; 2]>> {
    let history = &history[history.partition_point(|h| h.0 < -HISTORY_WINDOW_S - 1e-9)..];
    let now = history.last()?.1;
    let d = degree.min(history.len() - 1).min(2);
    if d == 0 {
        return Some(vec![now; times.len()]);
    }
    // Normal equations Σ τ^(i+j) c_j = Σ τ^i p.
    let n = d + 1;
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [[0.0f64; 2]; 3];
    for &(t, p) in history {
        for i in 0..n {
            for j in 0..n {
                m[i][j] += t.powi((i + j) as i32);
            }
            r[i][0] += t.powi(i as i32) * p[0];
            r[i][1] += t.powi(i as i32) * p[1];
        }
    }
    // Gaussian elimination with partial pivoting.
    for c in 0..n {
        let piv = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs())).unwrap();
        m.swap(c, piv);
        r.swap(c, piv);
        if m[c][c].abs() < 1e-15 {
            return Some(vec![now; times.len()]);
        }
        for rr in 0..n {
            if rr != c {
                let f = m[rr][c] / m[c][c];
                for k in 0..n {
                    m[rr][k] -= f * m[c][k];
                }
                for a in 0..2 {
                    r[rr][a] -= f * r[c][a];
                }
            }
        }
    }
    let coef: Vec<[f64; 2]> = (0..n).map(|i| [r[i][0] / m[i][i], r[i][1] / m[i][i]]).collect();
    // f(t) − f(0) drops the constant term.
    Some(times.iter().map(|&t| {
        let mut q = now;
        for (i, c) in coef.iter().enumerate().skip(1) {
            q[0] += c[0] * t.powi(i as i32);
            q[1] += c[1] * t.powi(i as i32);
        }
        q
    }).collect())
}

/// Mean (ADE, FDE) and count.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Errors {
    /// Count.
    pub n: usize,
    /// Mean ADE, m.
    pub ade: f64,
    /// Mean FDE, m.
    pub fde: f64,
}

impl Errors {
    fn of(v: &[(f64, f64)]) -> Self {
        let n = v.len();
        if n == 0 {
            return Errors { n, ade: f64::NAN, fde: f64::NAN };
        }
        Errors { n, ade: v.iter().map(|e| e.0).sum::<f64>() / n as f64, fde: v.iter().map(|e| e.1).sum::<f64>() / n as f64 }
    }
}

/// The times (s) of the waypoints at 1, 2, 3 s.
fn eq2_times(cfg: &Config) -> Vec<f64> {
    whole_second_indices(cfg).iter().map(|&k| (k + 1) as f64 * cfg.prediction.step_s).collect()
}

/// Oracle (ADE, FDE) of ground truth `g` of `frames[fi]` with polynomial degree `degree`.
pub fn oracle_error(cfg: &Config, frames: &[FrameRecord], fi: usize, g: usize, degree: usize) -> Option<(f64, f64)> {
    let gt = &frames[fi].gts[g];
    let idx = whole_second_indices(cfg);
    let fut = oracle(&gt.history, degree, &eq2_times(cfg))?;
    let pts: Vec<[f64; 2]> = std::iter::once([gt.bbox.x, gt.bbox.y]).chain(fut).collect();
    ade_fde(&pts, &eq2_truth(gt, &idx))
}

/// The predictability ceiling: oracle CV and CA over every evaluated ground-truth vehicle with a
/// 3 s truth — [CV, CA] × [all, moving].
pub fn ceiling(cfg: &Config, frames: &[FrameRecord]) -> [[Errors; 2]; 2] {
    let mut out = [[Errors::default(); 2]; 2];
    for (di, degree) in [1usize, 2].into_iter().enumerate() {
        let (mut all, mut mov) = (Vec::new(), Vec::new());
        for (fi, f) in frames.iter().enumerate() {
            for (g, gt) in f.gts.iter().enumerate() {
                if let Some(e) = oracle_error(cfg, frames, fi, g, degree) {
                    all.push(e);
                    if gt.moving {
                        mov.push(e);
                    }
                }
            }
        }
        out[di] = [Errors::of(&all), Errors::of(&mov)];
    }
    out
}

/// The ceiling on the moving evaluated ground truth by bin of `a` (the breakdowns' bins): per
/// bin its label and [CV, CA]. Says whether a bin's error is the model's or the benchmark's: a
/// bin where the oracle CA is no better than CV holds motion that 0.5 s of history cannot
/// foretell, even from perfect labels.
pub fn ceiling_by(cfg: &Config, frames: &[FrameRecord], a: &Attribute) -> Vec<(String, [Errors; 2])> {
    let mut bins: Vec<[Vec<(f64, f64)>; 2]> = vec![[Vec::new(), Vec::new()]; a.edges.len()];
    for (fi, f) in frames.iter().enumerate() {
        for (g, gt) in f.gts.iter().enumerate() {
            let v = (a.value)(gt);
            // The last edge at or below the value (below the first edge: no bin).
            let Some(b) = a.edges.iter().rposition(|&e| v >= e) else { continue };
            if !gt.moving {
                continue;
            }
            for (di, degree) in [1usize, 2].into_iter().enumerate() {
                if let Some(e) = oracle_error(cfg, frames, fi, g, degree) {
                    bins[b][di].push(e);
                }
            }
        }
    }
    bins.iter()
        .enumerate()
        .map(|(i, [cv, ca])| {
            let label = match a.edges.get(i + 1) {
                Some(hi) => format!("{}–{}", a.edges[i], hi),
                None => format!("≥ {}", a.edges[i]),
            };
            (label, [Errors::of(cv), Errors::of(ca)])
        })
        .collect()
}

/// |Δψ| histogram edges, degrees (the last bin ends at 180°).
pub const HEADING_EDGES: [f64; 6] = [0.0, 5.0, 15.0, 45.0, 90.0, 135.0];

/// Heading errors of a set of true positives.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeadingStats {
    /// True positives.
    pub n: usize,
    /// Counts per [`HEADING_EDGES`] bin.
    pub counts: Vec<usize>,
    /// |Δψ| > 90°.
    pub flips: usize,
    /// Mean FDE of flipped and of unflipped ones (those with a 3 s truth), m, and their counts.
    pub fde_flipped: (f64, usize),
    /// See `fde_flipped`.
    pub fde_unflipped: (f64, usize),
}

impl HeadingStats {
    /// Flip share.
    pub fn flip_rate(&self) -> f64 {
        if self.n == 0 { f64::NAN } else { self.flips as f64 / self.n as f64 }
    }
}

/// How much of the along-heading motion beyond constant speed a forecast carries, over the
/// moving true positives `pairs` whose 3 s truth stays within 1 m of the heading line (straight
/// tracks: the projection then measures acceleration, not curvature). For each, with `c` the
/// true centre, `u` the true heading and `v` the labelled speed, the residual of a 3 s point
/// `p` is `r(p) = (p − c)·u − 3v`: zero for constant speed, `a·t²/2` for a constant
/// acceleration `a`. Returns `(n, slope of the model's r on the truth's, the same for the oracle
/// CA predictor, the truth's mean |r|)`, slopes as least-squares cov / var: 1 reads the
/// acceleration fully, 0 not at all. With `history_band` `(lo, hi)`: only the vehicles whose
/// history-mean |a| lies in `[lo, hi)`. `None` below 3 vehicles or without spread.
pub fn acceleration_readout(cfg: &Config, frames: &[FrameRecord], pairs: &[(TruePositive, f64, f64)], history_band: Option<(f64, f64)>) -> Option<(usize, f64, f64, f64)> {
    let (k3, t3) = (*whole_second_indices(cfg).last()?, *eq2_times(cfg).last()?);
    let (mut truth, mut model, mut ca) = (Vec::new(), Vec::new(), Vec::new());
    for (tp, _, _) in pairs {
        let f = &frames[tp.frame];
        let gt = &f.gts[tp.gt];
        if !gt.moving || history_band.is_some_and(|(lo, hi)| !(lo..hi).contains(&gt.accel_history_mean.abs())) {
            continue;
        }
        let Some(Some(p_true)) = gt.future.get(k3).copied() else { continue };
        let Some(wp) = f.dets[tp.det].modes.first().and_then(|m| m.1.get(k3)) else { continue };
        let Some(p_ca) = oracle(&gt.history, 2, &[t3]).map(|v| v[0]) else { continue };
        let (c, u) = ([gt.bbox.x, gt.bbox.y], [gt.bbox.yaw.cos(), gt.bbox.yaw.sin()]);
        let along = |p: [f64; 2]| (p[0] - c[0]) * u[0] + (p[1] - c[1]) * u[1];
        let across = (p_true[0] - c[0]) * -u[1] + (p_true[1] - c[1]) * u[0];
        if across.abs() > 1.0 {
            continue;
        }
        let r = |p: [f64; 2]| along(p) - t3 * gt.speed;
        truth.push(r(p_true));
        model.push(r([wp[0], wp[1]]));
        ca.push(r(p_ca));
    }
    let n = truth.len();
    let (sm, sca) = (ls_slope(&truth, &model)?, ls_slope(&truth, &ca)?);
    Some((n, sm, sca, truth.iter().map(|x| x.abs()).sum::<f64>() / n as f64))
}

/// Margin around a vehicle's box within which a radar point is taken as its own in
/// [`radar_speed_samples`], m: the runtime's ([`kinematics::BOX_MARGIN_M`]).
pub const RADAR_BOX_MARGIN_M: f64 = kinematics::BOX_MARGIN_M;

/// Smallest |cos| of the angle between a radar point's ray and the vehicle's heading for
/// [`radar_speed_samples`]: the runtime's ([`kinematics::MIN_COS`]).
pub const RADAR_MIN_COS: f64 = kinematics::MIN_COS;

/// The labelled centre of `history` ((τ, centre), oldest first, τ ≤ 0) at `tau`, linear
/// between the two labels around it; `None` before the oldest one or without history.
fn centre_at(history: &[(f64, [f64; 2])], tau: f64) -> Option<[f64; 2]> {
    let (&(t0, c0), rest) = history.split_first()?;
    if tau < t0 - 1e-9 {
        return None;
    }
    let mut prev = (t0, c0);
    for &(t, c) in rest {
        if tau <= t {
            let w = if t > prev.0 { (tau - prev.0) / (t - prev.0) } else { 1.0 };
            return Some([prev.1[0] + w * (c[0] - prev.1[0]), prev.1[1] + w * (c[1] - prev.1[1])]);
        }
        prev = (t, c);
    }
    Some(prev.1)
}

/// What the radar input tells of each vehicle's speed over the history window: for each of
/// `gts`, the points of the frame's radar graph (motion-compensated into the reference frame,
/// each with its ego-compensated radial velocity as the vector `w = v_r · u` along its ray `u`)
/// that lie within its box grown by [`RADAR_BOX_MARGIN_M`], the box placed where the labels had
/// it at the centre `τ` of the point's sweep window (sweep m covers ages `[m, m + 1) ·
/// history / M`) with its current heading `h`. A vehicle moving at speed `s` along `h` gives
/// `v_r = s (u·h)`, so `s = v_r / (u·h) = |w|² / (w·h)`; points with `|u·h|` below
/// [`RADAR_MIN_COS`] or `|w|` under 0.3 m/s (no direction to read) are left out. Returns, per
/// vehicle, its `(τ, s)` samples.
pub fn radar_speed_samples(cfg: &Config, graph: &liranet::features::radar::RadarGraph, gts: &[GtRecord]) -> Vec<Vec<(f64, f64)>> {
    // The config's sweep count (a graph built from points alone, as in the tests, has no pairs).
    let r = kinematics::RadarPoints { sweeps: cfg.radar.sweeps.max(1), ..kinematics::RadarPoints::of(graph, cfg.radar.history_s) };
    gts.iter().map(|g| kinematics::speed_samples(&r, &g.bbox, &|tau| centre_at(&g.history, tau))).collect()
}

/// A vehicle's acceleration from its radar speed samples ([`radar_speed_samples`]): the
/// runtime's estimate ([`kinematics::acceleration`]: per sweep the median speed, then the
/// least-squares slope of those medians on τ, m/s²; `None` with samples on fewer than two sweeps
/// or over less than 0.2 s).
pub use kinematics::acceleration as radar_acceleration;

/// The least-squares factor `β` of `y ≈ β · x` through zero (0 when `x` is all zero).
fn share_through_zero(y: &[f64], x: &[f64]) -> f64 {
    let xx: f64 = x.iter().map(|a| a * a).sum();
    if xx > 0.0 { y.iter().zip(x).map(|(b, a)| a * b).sum::<f64>() / xx } else { 0.0 }
}

/// The least-squares slope of `y` on `x` (cov / var); `None` below 3 points or without spread.
fn ls_slope(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 3 {
        return None;
    }
    slope_of(x, y)
}

/// The least-squares slope of `y` on `x` (cov / var); `None` without points or spread.
use kinematics::slope as slope_of;

/// The acceleration read-out of the radar input itself: how much of the 3 s displacement along
/// the heading beyond constant speed (as in [`acceleration_readout`]) a constant-acceleration
/// forecast from the truth's speed and the vehicle's **radar** acceleration
/// ([`radar_acceleration`]) carries — `r = a_radar · t²/2` against the truth's — on the moving
/// evaluated ground truth whose 3 s truth stays within 1 m of its heading line (with
/// `history_band`, only those whose history-mean |a| lies in it). Beside it the oracle CA
/// predictor's slope on the same vehicles. A slope says how much of the truth's residual a
/// forecast carries on average, not how closely: the mean |r_truth − r| says that (for a
/// constant-speed forecast, r = 0, it is the truth's mean |r|). Returns a [`RadarReadout`];
/// `None` below 3 vehicles with a radar acceleration or without spread.
pub fn radar_input_readout(cfg: &Config, frames: &[FrameRecord], history_band: Option<(f64, f64)>) -> Option<RadarReadout> {
    let (k3, t3) = (*whole_second_indices(cfg).last()?, *eq2_times(cfg).last()?);
    let (mut eligible, mut truth, mut radar, mut ca) = (0, Vec::new(), Vec::new(), Vec::new());
    for g in frames.iter().flat_map(|f| &f.gts) {
        if !g.moving || history_band.is_some_and(|(lo, hi)| !(lo..hi).contains(&g.accel_history_mean.abs())) {
            continue;
        }
        let Some(Some(p_true)) = g.future.get(k3).copied() else { continue };
        let (c, u) = ([g.bbox.x, g.bbox.y], [g.bbox.yaw.cos(), g.bbox.yaw.sin()]);
        if ((p_true[0] - c[0]) * -u[1] + (p_true[1] - c[1]) * u[0]).abs() > 1.0 {
            continue;
        }
        eligible += 1;
        let (Some(a), Some(p_ca)) = (radar_acceleration(&g.radar_speeds), oracle(&g.history, 2, &[t3]).map(|v| v[0])) else { continue };
        let r = |p: [f64; 2]| (p[0] - c[0]) * u[0] + (p[1] - c[1]) * u[1] - t3 * g.speed;
        truth.push(r(p_true));
        radar.push(0.5 * a * t3 * t3);
        ca.push(r(p_ca));
    }
    let (slope_radar, slope_oracle) = (ls_slope(&truth, &radar)?, ls_slope(&truth, &ca)?);
    // The radar forecast's residual scaled by the least-squares factor through zero (fitted on
    // these vehicles): the closest a read-out of this estimate that trusts it by a fixed share
    // comes to the truth.
    let scale = share_through_zero(&truth, &radar);
    let mean_abs = |v: &mut dyn Iterator<Item = f64>| {
        let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x.abs(), n + 1));
        s / n as f64
    };
    Some(RadarReadout {
        n: truth.len(),
        eligible,
        slope_radar,
        slope_oracle,
        truth_mean_abs: mean_abs(&mut truth.iter().copied()),
        radar_mean_abs_error: mean_abs(&mut truth.iter().zip(&radar).map(|(t, r)| t - r)),
        scale,
        scaled_mean_abs_error: mean_abs(&mut truth.iter().zip(&radar).map(|(t, r)| t - scale * r)),
        oracle_mean_abs_error: mean_abs(&mut truth.iter().zip(&ca).map(|(t, r)| t - r)),
    })
}

/// How much the radar input's acceleration could still add to a model's forecasts: on the
/// model's moving true positives in `pairs` with a 3 s truth and a radar acceleration `a`
/// ([`radar_acceleration`] of the ground truth's samples), its 3 s waypoint moved along the
/// true heading `u` by `β · a · t²/2`, `β` the least-squares share (through zero) of the
/// model's along-heading miss `(p_true − p_model)·u` that `a · t²/2` explains, fitted on these
/// vehicles (an upper bound for any fixed share). Returns `(n, the model's FDE, β, the FDE
/// after the shift)`; `None` below 3 vehicles.
pub fn radar_correction(cfg: &Config, frames: &[FrameRecord], pairs: &[(TruePositive, f64, f64)]) -> Option<(usize, f64, f64, f64)> {
    let (k3, t3) = (*whole_second_indices(cfg).last()?, *eq2_times(cfg).last()?);
    let mut v = Vec::new();
    for (tp, _, _) in pairs {
        let f = &frames[tp.frame];
        let g = &f.gts[tp.gt];
        if !g.moving {
            continue;
        }
        let (Some(Some(p_true)), Some(wp), Some(a)) = (g.future.get(k3).copied(), f.dets[tp.det].modes.first().and_then(|m| m.1.get(k3)), radar_acceleration(&g.radar_speeds)) else { continue };
        v.push((p_true, [wp[0], wp[1]], [g.bbox.yaw.cos(), g.bbox.yaw.sin()], 0.5 * a * t3 * t3));
    }
    if v.len() < 3 {
        return None;
    }
    let miss: Vec<f64> = v.iter().map(|(p, w, u, _)| (p[0] - w[0]) * u[0] + (p[1] - w[1]) * u[1]).collect();
    let shift: Vec<f64> = v.iter().map(|x| x.3).collect();
    let beta = share_through_zero(&miss, &shift);
    let fde = |b: f64| v.iter().map(|(p, w, u, s)| (p[0] - w[0] - b * s * u[0]).hypot(p[1] - w[1] - b * s * u[1])).sum::<f64>() / v.len() as f64;
    Some((v.len(), fde(0.0), beta, fde(beta)))
}

/// [`radar_input_readout`]'s figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadarReadout {
    /// Vehicles with a radar acceleration.
    pub n: usize,
    /// Moving, straight vehicles with a 3 s truth (with or without one).
    pub eligible: usize,
    /// Slope of the radar CA forecast's residual on the truth's.
    pub slope_radar: f64,
    /// The same for the oracle CA predictor.
    pub slope_oracle: f64,
    /// The truth's mean |residual|, m (a constant-speed forecast's mean error in it).
    pub truth_mean_abs: f64,
    /// Mean |truth − radar CA| residual, m.
    pub radar_mean_abs_error: f64,
    /// Mean |truth − oracle CA| residual, m.
    pub oracle_mean_abs_error: f64,
    /// The least-squares factor `β` of the truth's residual on the radar forecast's (through
    /// zero), fitted on the same vehicles.
    pub scale: f64,
    /// Mean |truth − β · radar CA| residual, m.
    pub scaled_mean_abs_error: f64,
}

/// |wrap(a − b)| in degrees.
pub fn heading_error_deg(a: f64, b: f64) -> f64 {
    crate::sim::world::wrap(a - b).abs().to_degrees()
}

/// Heading statistics of the true positives at `point` (those scoring at least its threshold)
/// whose ground truth is moving (`moving` true) or static; FDE from `point.pairs`.
pub fn heading(frames: &[FrameRecord], tps: &[TruePositive], point: &RecallPoint, moving: bool) -> HeadingStats {
    let mut s = HeadingStats { counts: vec![0; HEADING_EDGES.len()], ..Default::default() };
    for tp in tps.iter().filter(|t| point.threshold.is_none_or(|th| t.score >= th)) {
        let gt = &frames[tp.frame].gts[tp.gt];
        if gt.moving != moving {
            continue;
        }
        let e = heading_error_deg(frames[tp.frame].dets[tp.det].bbox.yaw, gt.bbox.yaw);
        s.n += 1;
        s.counts[HEADING_EDGES.iter().rposition(|&x| e >= x).unwrap_or(0)] += 1;
        s.flips += (e > 90.0) as usize;
    }
    let (mut fl, mut un) = (Vec::new(), Vec::new());
    for (tp, _, fde) in &point.pairs {
        let gt = &frames[tp.frame].gts[tp.gt];
        if gt.moving != moving {
            continue;
        }
        if heading_error_deg(frames[tp.frame].dets[tp.det].bbox.yaw, gt.bbox.yaw) > 90.0 { fl.push(*fde) } else { un.push(*fde) }
    }
    let m = |v: &[f64]| (if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }, v.len());
    s.fde_flipped = m(&fl);
    s.fde_unflipped = m(&un);
    s
}

/// Recall on moving and on static vehicles at `threshold` (None: every evaluated detection):
/// ((TPs, GTs) moving, (TPs, GTs) static).
pub fn recall_split(frames: &[FrameRecord], tps: &[TruePositive], threshold: Option<f64>) -> [(usize, usize); 2] {
    let mut out = [(0, 0); 2];
    for f in frames {
        for g in &f.gts {
            out[(!g.moving) as usize].1 += 1;
        }
    }
    for tp in tps.iter().filter(|t| threshold.is_none_or(|th| t.score >= th)) {
        out[(!frames[tp.frame].gts[tp.gt].moving) as usize].0 += 1;
    }
    out
}

/// The trajectory header on ground-truth ROIs against detected ROIs, on the same true positives
/// (those of `point` whose ground truth has an ROI prediction): [all, moving] × (n, FDE detected
/// ROI, FDE ground-truth ROI, relative change GT vs detected with its interval).
pub fn roi_comparison(cfg: &Config, frames: &[FrameRecord], point: &RecallPoint) -> [(usize, f64, f64, Interval); 2] {
    let idx = whole_second_indices(cfg);
    let seeds = seeds_of(frames);
    let mut items: Vec<(u64, bool, f64, f64)> = Vec::new();
    for (tp, _, fde_det) in &point.pairs {
        let gt = &frames[tp.frame].gts[tp.gt];
        let Some(wp) = &gt.roi_prediction else { continue };
        let xy: Vec<[f64; 2]> = wp.iter().map(|w| [w[0], w[1]]).collect();
        if let Some((_, f)) = ade_fde(&eq2_points(&gt.bbox, &xy, &idx), &eq2_truth(gt, &idx)) {
            items.push((frames[tp.frame].seed, gt.moving, *fde_det, f));
        }
    }
    let row = |moving_only: bool| {
        let v: Vec<&(u64, bool, f64, f64)> = items.iter().filter(|x| !moving_only || x.1).collect();
        let n = v.len();
        let mean = |f: fn(&(u64, bool, f64, f64)) -> f64| if n > 0 { v.iter().map(|x| f(x)).sum::<f64>() / n as f64 } else { f64::NAN };
        let sums = scene_sums(&seeds, v.iter().map(|x| (x.0, x.3)), v.iter().map(|x| (x.0, x.2)));
        (n, mean(|x| x.2), mean(|x| x.3), ci(&sums))
    };
    [row(false), row(true)]
}

/// One motion-evidence probe's result for one model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProbeResult {
    /// Evaluated frames.
    pub frames: usize,
    /// Frames where the car was detected (a detection centre within 2.5 m of the truth).
    pub detected: usize,
    /// Mean forecast 3 s displacement along the car's true heading, m.
    pub forecast: f64,
    /// Mean true 3 s displacement, m.
    pub truth: f64,
    /// Mean |Δψ| of the detection, degrees.
    pub heading_error: f64,
    /// Mean detection score.
    pub score: f64,
    /// Mean detections per frame scoring at least the model's 60 % threshold (false positives on
    /// the empty road).
    pub above_threshold: f64,
    /// The threshold used.
    pub threshold: f64,
    /// Mean detections per frame scoring at least the runtime's default threshold (0.1).
    pub above_default: f64,
}

/// Runs `model` over a probe scene and measures the forecast of the scripted car (instance 1).
pub fn probe(cfg: &Config, model: &std::path::Path, scene: &Scene, threshold: f64, network_only: bool) -> Result<ProbeResult, String> {
    let frames = collect_scene(cfg, model, scene, CollectOptions { network_only, ..CollectOptions::default() })?;
    let last = cfg.waypoints() - 1;
    let mut r = ProbeResult { frames: frames.len(), threshold, ..Default::default() };
    let (mut fc, mut tr, mut he, mut sc, mut above, mut above_default) = (0.0, 0.0, 0.0, 0.0, 0usize, 0usize);
    let default = liranet::decode::DecodeConfig::default().score_threshold;
    for f in &frames {
        above += f.dets.iter().filter(|d| d.score >= threshold).count();
        above_default += f.dets.iter().filter(|d| d.score >= default).count();
        // The scripted car (instance 1), when it is evaluated ground truth (≥ 1 lidar point).
        let Some(g) = f.gts.iter().find(|g| g.id == 1) else { continue };
        let Some(d) = f.dets.iter().filter(|d| (d.bbox.x - g.bbox.x).hypot(d.bbox.y - g.bbox.y) < 2.5).max_by(|a, b| a.score.total_cmp(&b.score)) else { continue };
        let (Some((_, wp)), Some(Some(t))) = (d.modes.first(), g.future.get(last)) else { continue };
        let dir = [g.bbox.yaw.cos(), g.bbox.yaw.sin()];
        r.detected += 1;
        fc += (wp[last][0] - d.bbox.x) * dir[0] + (wp[last][1] - d.bbox.y) * dir[1];
        tr += (t[0] - g.bbox.x) * dir[0] + (t[1] - g.bbox.y) * dir[1];
        he += heading_error_deg(d.bbox.yaw, g.bbox.yaw);
        sc += d.score;
    }
    let k = r.detected.max(1) as f64;
    r.forecast = if r.detected > 0 { fc / k } else { f64::NAN };
    r.truth = if r.detected > 0 { tr / k } else { f64::NAN };
    r.heading_error = if r.detected > 0 { he / k } else { f64::NAN };
    r.score = if r.detected > 0 { sc / k } else { f64::NAN };
    r.above_threshold = above as f64 / frames.len().max(1) as f64;
    r.above_default = above_default as f64 / frames.len().max(1) as f64;
    Ok(r)
}

/// The probe scenes: (name, scene). The first five on the scripted road with its map and
/// buildings; then the plain scene of the issue (no map, no buildings: lidar and radar only) with
/// the car left and right; then the empty road, with and without map and buildings.
pub fn probe_scenes() -> Vec<(String, Scene)> {
    let seed = 424_242;
    let mut out = Vec::new();
    for (name, placement, negate, ego, plain) in [
        ("car left of the ego", Placement::Left, false, 10.0, false),
        ("car right of the ego", Placement::Right, false, 10.0, false),
        ("car left, radar Doppler negated", Placement::Left, true, 10.0, false),
        ("car right, radar Doppler negated", Placement::Right, true, 10.0, false),
        ("car left, ego at 4 m/s (the car pulls away)", Placement::Left, false, 4.0, false),
        ("car left, no map, no buildings", Placement::Left, false, 10.0, true),
        ("car right, no map, no buildings", Placement::Right, false, 10.0, true),
        ("empty road (ego alone)", Placement::Empty, false, 10.0, false),
        ("empty road (ego alone), no map, no buildings", Placement::Empty, false, 10.0, true),
    ] {
        let mut s = Script::overtake(placement, seed);
        s.ego_speed = ego;
        s.buildings = !plain;
        let mut sc = scripted::scene(&s);
        if negate {
            scripted::negate_doppler(&mut sc, &SceneConfig::new(s.seed, s.seconds));
        }
        if plain {
            scripted::blank_map(&mut sc);
        }
        out.push((name.to_string(), sc));
    }
    out
}

/// One evaluated model for the diagnostics: config, weights, report, records.
pub type Model<'a> = (&'a Config, &'a std::path::Path, &'a ModelReport, &'a [FrameRecord]);

/// The `--diagnostics` section of the report. `models` are every evaluated model (the first
/// one's records give the ground truth for the ceiling); `zeroed` is the radar model (index into
/// `models`) replayed without radar; `probes` the scenes of [`probe_scenes`].
pub fn section(models: &[Model], zeroed: Option<(usize, &ModelReport, &[FrameRecord])>, probes: &[(String, Scene)], network_only: bool, log: &mut dyn FnMut(&str)) -> Result<String, String> {
    let mut md = String::from("\n## Diagnostics\n");
    let Some(first) = models.first() else { return Ok(md) };
    let cfg = first.0;
    // 1. The predictability ceiling.
    let c = ceiling(cfg, first.3);
    let [h_heading, h_recall, h_roi, h_ceiling] = headers();
    md.push_str("\n### Predictability ceiling: oracle predictors from the ground-truth history (0.5 s)\n\nLeast-squares polynomial per axis through the labelled centres of the same instance over the history window (degree 1: constant velocity, degree 2: constant acceleration), extrapolated from the true current centre; eq. 2 (t = 0, 1, 2, 3 s).\n\n");
    md.push_str(&h_ceiling);
    for (name, k) in [("all evaluated ground truth", 0), ("moving evaluated ground truth", 1)] {
        md.push_str(&format!("| {name} | {} | — | {} / {} | {} / {} |\n", c[0][k].n, metres(c[0][k].ade), metres(c[0][k].fde), metres(c[1][k].ade), metres(c[1][k].fde)));
    }
    for a in ATTRIBUTES.iter().filter(|a| a.name.starts_with("acceleration")) {
        for (label, [cv, ca]) in ceiling_by(cfg, first.3, a) {
            let what = if a.name == "acceleration" { "\\|a\\|" } else { "history-mean \\|a\\|" };
            md.push_str(&format!("| moving, {what} {label} m/s² | {} | — | {} / {} | {} / {} |\n", cv.n, metres(cv.ade), metres(cv.fde), metres(ca.ade), metres(ca.fde)));
        }
    }
    let (mut heading_md, mut recall_md, mut roi_md, mut ceiling_md, mut readout_md) = (String::new(), String::new(), String::new(), String::new(), String::new());
    for m in models {
        model_sections(m.0, m.2, m.3, &mut heading_md, &mut recall_md, &mut roi_md, &mut ceiling_md, &mut readout_md);
    }
    md.push_str(&ceiling_md);
    md.push_str("\n**Acceleration read-out**: on the moving true positives whose 3 s truth stays within 1 m of their heading line, the 3 s displacement along the heading beyond constant speed (`(p − c)·u − 3v`: zero at constant speed, `a·t²/2` at constant acceleration), as a least-squares slope of the forecast's on the truth's — 1 carries the acceleration fully, 0 forecasts constant speed — beside the oracle CA predictor's from the labelled history.\n\n| model | recall | vehicles | n | truth's mean \\|residual\\| | slope, model | slope, oracle CA |\n|---|---|---|---|---|---|---|\n");
    md.push_str(&readout_md);
    // What the radar input itself carries of the same acceleration.
    let mut radar_md = String::new();
    for m in models {
        for (band, name) in [(None, "all"), (Some((1.0, 3.0)), "history-mean \\|a\\| 1–3 m/s²")] {
            if let Some(r) = radar_input_readout(m.0, m.3, band) {
                radar_md.push_str(&format!(
                    "| {} | {name} | {} | {} | {} | **{:.2}** | {:.2} | {} | {:.2}, {} | {} |\n",
                    m.2.label,
                    r.eligible,
                    r.n,
                    metres(r.truth_mean_abs),
                    r.slope_radar,
                    r.slope_oracle,
                    metres(r.radar_mean_abs_error),
                    r.scale,
                    metres(r.scaled_mean_abs_error),
                    metres(r.oracle_mean_abs_error)
                ));
            }
        }
    }
    let mut corr_md = String::new();
    for m in models {
        for (i, rp) in m.2.recall_points.iter().enumerate() {
            if let Some((n, fde, beta, fde_b)) = radar_correction(m.0, m.3, &rp.pairs) {
                corr_md.push_str(&format!("| {} | {:.0} % | {n} | {} | {beta:.2} | {} ({}) |\n", m.2.label, 100.0 * RECALLS[i], metres(fde), metres(fde_b), super::tables::relative(fde_b, fde)));
            }
        }
    }
    if !corr_md.is_empty() {
        radar_md.push_str("\n**The model's forecasts with the radar's acceleration added**: on the model's moving true positives with a radar acceleration, the 3 s waypoint moved along the true heading by β · a · t²/2, β the least-squares share of the model's along-heading miss that it explains (fitted on these vehicles: an upper bound for a fixed share).\n\n| model | recall | n | FDE, model | β | FDE, model + β · radar CA (change) |\n|---|---|---|---|---|---|\n");
        radar_md.push_str(&corr_md);
    }
    if !radar_md.is_empty() {
        md.push_str(&format!("\n**The radar input's read-out**: the same residual at 3 s for a constant-acceleration forecast from the truth's speed and the acceleration the vehicle's own radar points give — the least-squares slope over the sweeps of their speed along its heading, `|w|² / (w·h)` for a point's radial-velocity vector `w` (rays within {:.0}° of the heading), the points within {RADAR_BOX_MARGIN_M} m of its box where the labels had it at the sweep's time — on the moving evaluated ground truth whose 3 s truth stays within 1 m of its heading line, with radar points on two sweeps or more over ≥ 0.2 s; the inputs are the model's pipeline's. The oracle CA's slope on the same vehicles beside it. A slope near the oracle's: the sensor carries the acceleration the model does not read; near 0: it does not. The mean \\|truth − forecast\\| residuals say how closely (a constant-speed forecast's is the truth's mean \\|residual\\|); β is the share of the radar's acceleration a forecast would best trust (least squares, fitted on these vehicles). The radar acceleration is the slope over the sweeps of each sweep's median speed.\n\n| inputs of | vehicles | moving, straight | with a radar acceleration | truth's mean \\|residual\\| | slope, radar CA | slope, oracle CA | mean \\|truth − radar CA\\| | β, mean \\|truth − β · radar CA\\| | mean \\|truth − oracle CA\\| |\n|---|---|---|---|---|---|---|---|---|---|\n", RADAR_MIN_COS.acos().to_degrees()));
        md.push_str(&radar_md);
    }
    md.push_str("\n### Heading of true positives (|Δψ| = |ψ_det − ψ_gt|; flip = |Δψ| > 90°)\n\n");
    md.push_str(&h_heading);
    md.push_str(&heading_md);
    md.push_str("\n### Trajectory header on ground-truth ROIs vs detected ROIs (same true positives, FDE at 3 s)\n\n");
    md.push_str(&h_roi);
    md.push_str(&roi_md);
    md.push_str("\n### Recall on moving vs static vehicles (IoU 0.5)\n\n");
    md.push_str(&h_recall);
    md.push_str(&recall_md);
    // 5. Radar zeroed.
    if let Some((ri, z, zf)) = zeroed {
        let r = models[ri];
        md.push_str(&format!("\n### {} with its radar input zeroed (no radar frame pushed)\n\n| run | AP@0.5 | AP@0.7 | FDE all, 60 % | FDE moving, 60 % | FDE all, 80 % | FDE moving, 80 % | score thr. 60 % / 80 % |\n|---|---|---|---|---|---|---|---|\n", r.2.label));
        for (name, rep) in [("radar as recorded", r.2), ("radar zeroed", z)] {
            let thr = |p: &RecallPoint| p.threshold.map(|t| format!("{t:.2}")).unwrap_or("not reached".into());
            md.push_str(&format!(
                "| {name} | {:.3} | {:.3} | {} | {} | {} | {} | {} / {} |\n",
                rep.ap[0], rep.ap[1], metres(rep.recall_points[0].all.fde), metres(rep.recall_points[0].moving.fde), metres(rep.recall_points[1].all.fde), metres(rep.recall_points[1].moving.fde), thr(&rep.recall_points[0]), thr(&rep.recall_points[1])
            ));
        }
        md.push_str(&format!("\nAP@0.5 change with radar zeroed: {}; paired (vehicles both runs matched, each at its own threshold), radar as recorded vs zeroed:\n\n", super::tables::relative(z.ap[0], r.2.ap[0])));
        md.push_str(&super::tables::paired_table("radar", &[(r.2, r.3)], "zeroed", &[(z, zf)]));
    }
    // 6. Probes.
    if !probes.is_empty() {
        md.push_str("\n### Motion-evidence probes (scripted straight road: a car at 8 m/s, same direction, starting 20 m ahead; the ego at 10 m/s overtaking it unless stated)\n\nForecast = the most probable mode's 3 s displacement along the car's true heading, from the detection nearest the car (centre within 2.5 m, any score ≥ 0.02), averaged over the frames where it is detected; truth = the same for the label.\n\n| model | probe | frames | detected | mean score | mean \\|Δψ\\| | forecast 3 s (m) | truth (m) |\n|---|---|---|---|---|---|---|---|\n");
        let mut fp = String::from("\n**False positives on the empty road** (ego alone on the scripted straight road, 5 s, 45 runs):\n\n| model | road | detections per run ≥ 60 % recall threshold | ≥ 0.1 (runtime default) |\n|---|---|---|---|\n");
        for m in models {
            let thr = m.2.recall_points[0].threshold.unwrap_or(super::protocol::EVAL_SCORE_THRESHOLD);
            for (name, sc) in probes {
                log(&format!("probe {name} with {}", m.2.label));
                let r = probe(m.0, m.1, sc, thr, network_only)?;
                if name.starts_with("empty") {
                    let road = if name.contains("no map") { "no map, no buildings" } else { "map and buildings" };
                    fp.push_str(&format!("| {} | {road} | {:.2} (thr. {:.2}) | {:.2} |\n", m.2.label, r.above_threshold, thr, r.above_default));
                } else {
                    let f1 = |v: f64| if v.is_finite() { format!("{v:+.1}") } else { "—".into() };
                    md.push_str(&format!("| {} | {name} | {} | {} | {} | {} | {} | {} |\n", m.2.label, r.frames, r.detected, if r.score.is_finite() { format!("{:.2}", r.score) } else { "—".into() }, if r.heading_error.is_finite() { format!("{:.0}°", r.heading_error) } else { "—".into() }, f1(r.forecast), f1(r.truth)));
                }
            }
        }
        md.push_str(&fp);
    }
    Ok(md)
}

/// The heading / recall / ROI tables for one model.
pub fn model_sections(cfg: &Config, rep: &ModelReport, frames: &[FrameRecord], heading_md: &mut String, recall_md: &mut String, roi_md: &mut String, ceiling_md: &mut String, readout_md: &mut String) {
    let (_, tps, _) = match_all(frames, 0.5);
    for (i, rp) in rep.recall_points.iter().enumerate() {
        let rec = format!("{:.0} %", 100.0 * RECALLS[i]);
        for moving in [true, false] {
            let h = heading(frames, &tps, rp, moving);
            let share = |c: usize| if h.n > 0 { format!("{:.1} %", 100.0 * c as f64 / h.n as f64) } else { "—".into() };
            heading_md.push_str(&format!(
                "| {} | {rec} | {} | {} | {} | {:.1} % | {} ({}) | {} ({}) |\n",
                rep.label,
                if moving { "moving" } else { "static" },
                h.n,
                h.counts.iter().map(|&c| share(c)).collect::<Vec<_>>().join(" | "),
                100.0 * h.flip_rate(),
                metres(h.fde_flipped.0),
                h.fde_flipped.1,
                metres(h.fde_unflipped.0),
                h.fde_unflipped.1
            ));
        }
        let [all, mov] = roi_comparison(cfg, frames, rp);
        for (name, r) in [("all", all), ("moving", mov)] {
            roi_md.push_str(&format!("| {} | {rec} | {name} | {} | {} | {} | {} |\n", rep.label, r.0, metres(r.1), metres(r.2), r.3.percent()));
        }
        // The model against the oracles on its own moving TPs.
        let (mut m, mut cv, mut ca) = (Vec::new(), Vec::new(), Vec::new());
        for (tp, a, f) in &rp.pairs {
            if !frames[tp.frame].gts[tp.gt].moving {
                continue;
            }
            if let (Some(x), Some(y)) = (oracle_error(cfg, frames, tp.frame, tp.gt, 1), oracle_error(cfg, frames, tp.frame, tp.gt, 2)) {
                m.push((*a, *f));
                cv.push(x);
                ca.push(y);
            }
        }
        let (m, cv, ca) = (Errors::of(&m), Errors::of(&cv), Errors::of(&ca));
        ceiling_md.push_str(&format!("| {}'s moving TPs at {rec} | {} | {} / {} | {} / {} | {} / {} |\n", rep.label, m.n, metres(m.ade), metres(m.fde), metres(cv.ade), metres(cv.fde), metres(ca.ade), metres(ca.fde)));
        for (band, name) in [(None, "all"), (Some((1.0, 3.0)), "history-mean \\|a\\| 1–3 m/s²")] {
            if let Some((n, sm, sca, r)) = acceleration_readout(cfg, frames, &rp.pairs, band) {
                readout_md.push_str(&format!("| {} | {rec} | {name} | {n} | {} | **{sm:.2}** | {sca:.2} |\n", rep.label, metres(r)));
            }
        }
    }
    let thresholds: Vec<(String, Option<f64>)> = rep.recall_points.iter().enumerate().map(|(i, rp)| (format!("{:.0} % thr. ({})", 100.0 * RECALLS[i], rp.threshold.map(|t| format!("{t:.2}")).unwrap_or("not reached".into())), rp.threshold)).chain(std::iter::once(("lowest score (0.02)".to_string(), None))).collect();
    for (name, th) in thresholds {
        let [m, s] = recall_split(frames, &tps, th);
        let pct = |x: (usize, usize)| if x.1 > 0 { format!("{:.1} % ({} / {})", 100.0 * x.0 as f64 / x.1 as f64, x.0, x.1) } else { "—".into() };
        recall_md.push_str(&format!("| {} | {name} | {} | {} |\n", rep.label, pct(m), pct(s)));
    }
}

/// Table headers of the sections.
pub fn headers() -> [String; 4] {
    let mut h = String::from("| model | recall | vehicles | TPs |");
    for (i, e) in HEADING_EDGES.iter().enumerate() {
        let hi = HEADING_EDGES.get(i + 1).copied().unwrap_or(180.0);
        h.push_str(&format!(" {e:.0}–{hi:.0}° |"));
    }
    h.push_str(" flip rate (> 90°) | FDE flipped (n) | FDE unflipped (n) |\n|---|---|---|---|");
    for _ in HEADING_EDGES {
        h.push_str("---|");
    }
    h.push_str("---|---|---|\n");
    [
        h,
        "| model | operating point | recall, moving | recall, static |\n|---|---|---|---|\n".into(),
        "| model | recall | vehicles | TPs | FDE, detected ROI | FDE, ground-truth ROI | change (GT vs detected ROI) [95 % CI] |\n|---|---|---|---|---|---|---|\n".into(),
        "| vehicles | n | ADE / FDE model | ADE / FDE oracle CV | ADE / FDE oracle CA |\n|---|---|---|---|---|\n".into(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::protocol::tests::{frames, perfect};
    use crate::eval::protocol::report;

    #[test]
    fn oracles_are_exact_on_analytic_tracks() {
        let times = [1.0, 2.0, 3.0];
        // Constant velocity (3, −1) m/s through (10, 5): history at 20 Hz over 0.5 s.
        let cv: Vec<(f64, [f64; 2])> = (0..=10).map(|k| { let t = -0.05 * (10 - k) as f64; (t, [10.0 + 3.0 * t, 5.0 - t]) }).collect();
        for degree in [1, 2] {
            let f = oracle(&cv, degree, &times).unwrap();
            for (p, &t) in f.iter().zip(&times) {
                assert!((p[0] - (10.0 + 3.0 * t)).abs() < 1e-9 && (p[1] - (5.0 - t)).abs() < 1e-9, "degree {degree}: {p:?} at {t}");
            }
        }
        // Constant acceleration: x = 2 + 8 t + ½·4 t², y = −1 − ½·2 t². CA is exact, CV is not.
        let ca: Vec<(f64, [f64; 2])> = (0..=10).map(|k| { let t = -0.05 * (10 - k) as f64; (t, [2.0 + 8.0 * t + 2.0 * t * t, -1.0 - t * t]) }).collect();
        let f = oracle(&ca, 2, &times).unwrap();
        for (p, &t) in f.iter().zip(&times) {
            assert!((p[0] - (2.0 + 8.0 * t + 2.0 * t * t)).abs() < 1e-8 && (p[1] - (-1.0 - t * t)).abs() < 1e-8, "{p:?} at {t}");
        }
        // CV fits the window's mean velocity (≈ 7 m/s along x, not the 8 m/s now) and misses
        // the ½·4·3² = 18 m the acceleration adds by 3 s.
        let g = oracle(&ca, 1, &times).unwrap();
        assert!((g[2][0] - (2.0 + 24.0 + 18.0)).abs() > 10.0, "CV cannot follow the acceleration");
        // Short histories: one point stays put, two points give CV even when CA is asked.
        assert_eq!(oracle(&[(0.0, [1.0, 2.0])], 2, &times).unwrap(), vec![[1.0, 2.0]; 3]);
        let two = oracle(&[(-0.5, [0.0, 0.0]), (0.0, [5.0, 0.0])], 2, &times).unwrap();
        assert!((two[2][0] - 35.0).abs() < 1e-9);
        assert_eq!(oracle(&[], 1, &times), None);
        // Labels older than the 0.5 s window (a longer radar history keeps them) do not count:
        // a point at τ = −0.9 far off the track leaves the forecast as it was.
        let longer = oracle(&[(-0.9, [-50.0, 30.0]), (-0.5, [0.0, 0.0]), (0.0, [5.0, 0.0])], 2, &times).unwrap();
        assert_eq!(longer, two);
    }

    #[test]
    fn the_ceiling_on_hand_made_records() {
        // The protocol test's frames: a car at 10 m/s along x (history and future exact) and a
        // parked one: both oracles are exact on both.
        let cfg = Config::compact();
        let f = frames(5, |_, g| perfect(g));
        let c = ceiling(&cfg, &f);
        for d in c {
            assert_eq!((d[0].n, d[1].n), (10, 5));
            assert!(d[0].fde.abs() < 1e-9 && d[1].ade.abs() < 1e-9);
        }
    }

    #[test]
    fn the_ceiling_by_acceleration_bins_the_moving_vehicles_by_their_value() {
        // The moving car of the protocol test's frames with its acceleration set per frame:
        // 0.5, 2, 7, 7 m/s² cycling; the parked car (0 m/s²) is left out as not moving. The
        // tracks are exact, so both oracles are too: only the counts carry information.
        let cfg = Config::compact();
        let accels = [0.5, 2.0, 7.0, 7.0];
        let mut f = frames(8, |_, g| perfect(g));
        for (k, fr) in f.iter_mut().enumerate() {
            for g in &mut fr.gts {
                if g.moving {
                    g.accel = -accels[k % 4];
                }
            }
        }
        let acc = ATTRIBUTES.iter().find(|a| a.name == "acceleration").unwrap();
        let bins = ceiling_by(&cfg, &f, acc);
        let counts: Vec<(String, usize, usize)> = bins.iter().map(|(l, [cv, ca])| (l.clone(), cv.n, ca.n)).collect();
        // Only the frames with a 3 s truth count (the ceiling's rule): 8 frames give the
        // whole-scene ceiling's n for the moving car.
        let whole = ceiling(&cfg, &f)[0][1].n;
        assert_eq!(counts.iter().map(|c| c.1).sum::<usize>(), whole);
        assert_eq!(counts[0].0, "0–1");
        assert_eq!(counts[3].0, "≥ 5");
        assert_eq!(counts[2].1, 0, "no car at 3–5 m/s²");
        // The |a| ≥ 5 bin has half of them (two of every four frames), the others a quarter each.
        assert_eq!(counts[3].1 * 2, whole);
        assert_eq!(counts[0].1 * 4, whole);
        assert_eq!(counts[1].1 * 4, whole);
        assert!(bins.iter().all(|(_, [cv, ca])| cv.n == ca.n && (cv.n == 0 || cv.fde.abs() < 1e-9)));
    }

    /// The accelerations the read-out tests give the moving car, frame by frame.
    const ACCELS: [f64; 5] = [-2.0, -1.0, 0.0, 1.0, 2.0];

    /// The car's centre at time `t` from `x0`, at 10 m/s now and a constant `a`.
    fn track(x0: f64, a: f64, t: f64) -> [f64; 2] {
        [x0 + 10.0 * t + 0.5 * a * t * t, 2.0]
    }

    /// The protocol test's 10 frames with the moving car at a constant acceleration
    /// `ACCELS[k % 5]` over its history (0.5 s at 20 Hz) and its future; `each(k, a, x0,
    /// frame)` finishes frame k.
    fn accelerating_frames(each: impl Fn(usize, f64, f64, &mut FrameRecord)) -> Vec<FrameRecord> {
        let mut f = frames(10, |_, g| perfect(g));
        for (k, fr) in f.iter_mut().enumerate() {
            let a = ACCELS[k % 5];
            let g = &mut fr.gts[0];
            assert!(g.moving);
            let x0 = g.bbox.x;
            g.history = (0..=10).map(|j| { let tau = -0.05 * (10 - j) as f64; (tau, track(x0, a, tau)) }).collect();
            g.future = (1..=6).map(|s| Some(track(x0, a, 0.5 * s as f64))).collect();
            each(k, a, x0, fr);
        }
        f
    }

    #[test]
    fn the_acceleration_readout_is_one_for_the_truth_and_zero_for_constant_speed() {
        // The protocol test's moving car given, frame by frame, a constant acceleration of
        // −2, −1, 0, 1, 2 m/s² over its history and its future (the parked car is left out as
        // not moving). A forecast of the true future reads it fully (slope 1), one at the true
        // constant speed not at all (0), the average of both half; the oracle CA is exact on
        // these tracks (1). The truth's residual at 3 s is a·t²/2 = 4.5·|a| m: mean 4.5·1.2.
        let cfg = Config::compact();
        let accels = ACCELS;
        let make = |share: f64| {
            accelerating_frames(|_, a, x0, fr| {
                let d = &mut fr.dets[0];
                for (s, w) in d.modes[0].1.iter_mut().enumerate() {
                    let t = 0.5 * (s + 1) as f64;
                    let (truth, cv) = (track(x0, a, t), track(x0, 0.0, t));
                    w[0] = share * truth[0] + (1.0 - share) * cv[0];
                    w[1] = 2.0;
                }
            })
        };
        for (share, want) in [(1.0, 1.0), (0.0, 0.0), (0.5, 0.5)] {
            let f = make(share);
            let rep = report("m", &cfg, &f);
            let rp = &rep.recall_points[0];
            let (n, sm, sca, r) = acceleration_readout(&cfg, &f, &rp.pairs, None).unwrap();
            assert_eq!(n, rp.pairs.iter().filter(|(tp, _, _)| f[tp.frame].gts[tp.gt].moving).count());
            assert!(n >= 5, "{n}");
            assert!((sm - want).abs() < 1e-9, "share {share}: slope {sm}");
            assert!((sca - 1.0).abs() < 1e-9, "oracle CA slope {sca}");
            let mean_abs = rp.pairs.iter().filter(|(tp, _, _)| f[tp.frame].gts[tp.gt].moving).map(|(tp, _, _)| 4.5 * accels[tp.frame % 5].abs()).sum::<f64>() / n as f64;
            assert!((r - mean_abs).abs() < 1e-9, "{r} vs {mean_abs}");
        }
        // The band keeps the vehicles by their history-mean |a| (set here from the frame's a):
        // 1–3 m/s² keeps the ±1 and ±2 frames, 4 of every 5; the slopes are unchanged.
        let mut f = make(1.0);
        for (k, fr) in f.iter_mut().enumerate() {
            fr.gts[0].accel_history_mean = accels[k % 5];
        }
        let rp = report("m", &cfg, &f).recall_points[0].clone();
        let all = acceleration_readout(&cfg, &f, &rp.pairs, None).unwrap();
        let band = acceleration_readout(&cfg, &f, &rp.pairs, Some((1.0, 3.0))).unwrap();
        let want = rp.pairs.iter().filter(|(tp, _, _)| f[tp.frame].gts[tp.gt].moving && tp.frame % 5 != 2).count();
        assert_eq!(band.0, want);
        assert!(band.0 < all.0 && (band.1 - 1.0).abs() < 1e-9 && (band.2 - 1.0).abs() < 1e-9);
    }

    /// A radar graph of `points` (`[x, y, RCS, v_x, v_y]`, each with its sweep), without pairs.
    fn radar_graph(points: &[([f32; 5], i32)]) -> liranet::features::radar::RadarGraph {
        use liranet::features::Tensor;
        let n = points.len();
        liranet::features::radar::RadarGraph {
            points: Tensor { shape: vec![n, 5], data: points.iter().flat_map(|p| p.0).collect() },
            point_sweep: Tensor { shape: vec![n], data: points.iter().map(|p| p.1).collect() },
            index: Tensor { shape: vec![0], data: Vec::new() },
            features: Tensor { shape: vec![0], data: Vec::new() },
            pairs: Vec::new(),
            grid: (100, 100),
            cells_associated: 0,
        }
    }

    #[test]
    fn radar_speed_samples_read_a_vehicles_own_points_where_it_was() {
        // The protocol test's moving car (made 4.5 × 1.9 m, heading 0) at x = 10 with labels at 10
        // m/s: x = 5 at τ = −0.5 s, 10 at 0. Compact preset: 5 sweeps over 0.5 s, so sweep k's
        // centre is τ = −(k + 0.5)·0.1 and the box sits at x = 10 + 10τ there (9.5 for sweep 0,
        // 5.5 for sweep 4). The parked car has a label at τ = 0 only: no box in any sweep.
        let cfg = Config::compact();
        let f = frames(1, |_, g| perfect(g));
        let mut gts = f[0].gts.clone();
        gts[0].bbox.x = 10.0;
        gts[0].bbox.y = 0.0;
        (gts[0].bbox.length, gts[0].bbox.width) = (4.5, 1.9);
        gts[0].history = vec![(-0.5, [5.0, 0.0]), (0.0, [10.0, 0.0])];
        let (c30, s30, c60, s60) = (30f32.to_radians().cos(), 30f32.to_radians().sin(), 0.5f32, 60f32.to_radians().sin());
        let g = radar_graph(&[
            // Sweep 0, 1 m ahead of the box centre, a ray 30° off the heading: v_r = 10·cos 30°,
            // w = v_r·u = (7.5, 4.33); |w|²/(w·h) = 75 / 7.5 = 10 m/s.
            ([10.5, 0.4, 5.0, 10.0 * c30 * c30, 10.0 * c30 * s30], 0),
            // Sweep 0, 2.0 m to the side: past half the width plus the margin (0.95 + 1.0).
            ([9.5, 2.0, 5.0, 10.0, 0.0], 0),
            // Sweep 0, a ray 60° off the heading: |cos| 0.5 < 0.7, left out.
            ([9.5, 0.0, 5.0, 10.0 * c60 * c60, 10.0 * c60 * s60], 0),
            // Sweep 0, |w| = 0.2 m/s: no direction to read.
            ([10.0, 0.0, 5.0, 0.2, 0.0], 0),
            // Sweep 4 (τ = −0.45, box at x = 5.5), along the heading at 9 m/s.
            ([5.5, -0.5, 5.0, 9.0, 0.0], 4),
            // Sweep 4 at the car's current place: 4 m ahead of where its box was then (> 2.25 + 1).
            ([9.5, 0.0, 5.0, 10.0, 0.0], 4),
        ]);
        let s = radar_speed_samples(&cfg, &g, &gts);
        assert_eq!(s.len(), 2);
        assert!(s[1].is_empty(), "{:?}", s[1]);
        assert_eq!(s[0].len(), 2, "{:?}", s[0]);
        assert!((s[0][0].0 + 0.05).abs() < 1e-9 && (s[0][0].1 - 10.0).abs() < 1e-4, "{:?}", s[0]);
        assert!((s[0][1].0 + 0.45).abs() < 1e-9 && (s[0][1].1 - 9.0).abs() < 1e-6, "{:?}", s[0]);
        // From 9 to 10 m/s over the 0.4 s between the two sweeps' centres: 2.5 m/s².
        assert!((radar_acceleration(&s[0]).unwrap() - 2.5).abs() < 1e-3);
        // Two adjacent sweeps (0.1 s apart) or one: no acceleration.
        assert_eq!(radar_acceleration(&[(-0.05, 10.0), (-0.15, 9.0)]), None);
        assert_eq!(radar_acceleration(&[(-0.05, 10.0), (-0.05, 9.0)]), None);
        assert_eq!(radar_acceleration(&[]), None);
        // Per sweep the median: a ghost at 30 m/s in the newest sweep moves nothing. Medians
        // 10.1 (of 10, 10.1, 30) and 9.0 (of 8.9, 9, 9.1) over 0.4 s: 2.75 m/s².
        let ghost = [(-0.05, 10.0), (-0.05, 30.0), (-0.05, 10.1), (-0.45, 9.1), (-0.45, 8.9), (-0.45, 9.0)];
        assert!((radar_acceleration(&ghost).unwrap() - 2.75).abs() < 1e-9);
        // An even count: the mean of the middle two (9.5 of 9 and 10; 11 of 10 and 12): 1.5 / 0.4.
        assert!((radar_acceleration(&[(-0.45, 9.0), (-0.45, 10.0), (-0.05, 12.0), (-0.05, 10.0)]).unwrap() - 3.75).abs() < 1e-9);
    }

    #[test]
    fn the_radar_input_readout_is_one_for_exact_doppler_and_zero_for_constant() {
        // The acceleration read-out's tracks (a = −2, −1, 0, 1, 2 m/s² frame by frame, 10 m/s
        // now), with radar speed samples 10 + a·τ on three sweeps: the radar's acceleration is
        // the truth's (slope 1); samples at a constant 10 m/s read none (0). The oracle CA is
        // exact (1). Frames whose samples span under 0.2 s count as eligible, not read.
        let cfg = Config::compact();
        let make = |exact: bool| {
            accelerating_frames(|k, a, _, fr| {
                let taus: &[f64] = if k == 9 { &[-0.05, -0.15] } else { &[-0.05, -0.25, -0.45] };
                fr.gts[0].radar_speeds = taus.iter().map(|&t| (t, if exact { 10.0 + a * t } else { 10.0 })).collect();
            })
        };
        let r = radar_input_readout(&cfg, &make(true), None).unwrap();
        assert_eq!((r.n, r.eligible), (9, 10));
        assert!((r.slope_radar - 1.0).abs() < 1e-9 && (r.slope_oracle - 1.0).abs() < 1e-9, "{r:?}");
        // Frames 0–8: |a| = 2, 1, 0, 1, 2, 2, 1, 0, 1 → residuals 4.5·|a|, mean 4.5 · 10 / 9;
        // both forecasts exact.
        assert!((r.truth_mean_abs - 5.0).abs() < 1e-9, "{r:?}");
        assert!(r.radar_mean_abs_error < 1e-9 && r.oracle_mean_abs_error < 1e-9, "{r:?}");
        assert!((r.scale - 1.0).abs() < 1e-9 && r.scaled_mean_abs_error < 1e-9, "{r:?}");
        // Constant speed read from the radar: slope 0, its error the truth's whole residual.
        let c = radar_input_readout(&cfg, &make(false), None).unwrap();
        assert!(c.slope_radar.abs() < 1e-12 && (c.slope_oracle - 1.0).abs() < 1e-9, "{c:?}");
        assert!((c.radar_mean_abs_error - 5.0).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn the_radar_correction_adds_what_a_constant_speed_forecast_misses() {
        // The accelerating car forecast at constant speed, with exact radar samples: its miss
        // at 3 s is a·t²/2 along the heading (4.5·|a|), which the radar's a explains fully: β
        // = 1 and no error left. Forecast exactly instead: nothing to explain, β = 0.
        let cfg = Config::compact();
        let make = |exact_forecast: bool| {
            accelerating_frames(|_, a, x0, fr| {
                for (s, w) in fr.dets[0].modes[0].1.iter_mut().enumerate() {
                    let t = 0.5 * (s + 1) as f64;
                    w[0] = track(x0, if exact_forecast { a } else { 0.0 }, t)[0];
                }
                fr.gts[0].radar_speeds = [-0.05, -0.25, -0.45].iter().map(|&t| (t, 10.0 + a * t)).collect();
            })
        };
        let f = make(false);
        let rp = report("m", &cfg, &f).recall_points[0].clone();
        let (n, fde, beta, after) = radar_correction(&cfg, &f, &rp.pairs).unwrap();
        let moving = rp.pairs.iter().filter(|(tp, _, _)| f[tp.frame].gts[tp.gt].moving).count();
        assert_eq!(n, moving);
        let want = rp.pairs.iter().filter(|(tp, _, _)| f[tp.frame].gts[tp.gt].moving).map(|(tp, _, _)| 4.5 * ACCELS[tp.frame % 5].abs()).sum::<f64>() / n as f64;
        assert!((fde - want).abs() < 1e-9 && (beta - 1.0).abs() < 1e-9 && after < 1e-9, "{fde} {want} {beta} {after}");
        let f = make(true);
        let rp = report("m", &cfg, &f).recall_points[0].clone();
        let (_, fde, beta, after) = radar_correction(&cfg, &f, &rp.pairs).unwrap();
        assert!(fde < 1e-9 && beta.abs() < 1e-9 && after < 1e-9, "{fde} {beta} {after}");
    }

    #[test]
    fn flip_rate_and_heading_histogram_on_hand_made_records() {
        let cfg = Config::compact();
        // Moving car (yaw 0) detected with heading errors cycling 0°, 10°, 170° (a flip), 100°
        // (a flip); the parked car (yaw 0.5) always with 3°.
        let errs = [0.0f64, 10.0, 170.0, 100.0];
        let f = frames(8, |k, g| {
            let mut d = perfect(g);
            d[0].bbox.yaw = g[0].bbox.yaw + errs[k % 4].to_radians();
            d[1].bbox.yaw = g[1].bbox.yaw - 3f64.to_radians();
            d
        });
        let r = report("h", &cfg, &f);
        let (_, tps, _) = match_all(&f, 0.5);
        // Rotated boxes at 100° / 170° still overlap their truth at IoU ≥ 0.5? A 4 × 2 box turned by
        // 170° does (it is nearly the same rectangle); by 100° it does not → not a TP.
        let m = heading(&f, &tps, &r.recall_points[1], true);
        let s = heading(&f, &tps, &r.recall_points[1], false);
        assert_eq!(s.n, 8);
        assert_eq!(s.counts, vec![8, 0, 0, 0, 0, 0]);
        assert_eq!(s.flips, 0);
        assert_eq!(m.n, 6, "0°, 10°, 170° twice each");
        assert_eq!(m.counts, vec![2, 2, 0, 0, 0, 2]);
        assert_eq!(m.flips, 2);
        assert!((m.flip_rate() - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(heading_error_deg(3.0, -3.0), (6.0 - std::f64::consts::TAU).abs().to_degrees());
        // Recall split: moving 6 of 8, static 8 of 8.
        assert_eq!(recall_split(&f, &tps, None), [(6, 8), (8, 8)]);
    }

    #[test]
    fn roi_comparison_uses_the_same_true_positives() {
        let cfg = Config::compact();
        // Detected-ROI trajectories are exact; GT-ROI ones are offset by 5 m on the moving car.
        let mut f = frames(6, |_, g| perfect(g));
        for fr in &mut f {
            for g in &mut fr.gts {
                let off = if g.moving { [3.0, 4.0] } else { [0.0, 0.0] };
                g.roi_prediction = Some(g.future.iter().map(|p| { let p = p.unwrap(); [p[0] + off[0], p[1] + off[1], 1.0, 1.0] }).collect());
            }
        }
        let r = report("roi", &cfg, &f);
        let [all, mov] = roi_comparison(&cfg, &f, &r.recall_points[0]);
        assert_eq!((all.0, mov.0), (12, 6));
        assert!((mov.1 - 0.0).abs() < 1e-12 && (mov.2 - 5.0).abs() < 1e-12 && (all.2 - 2.5).abs() < 1e-12);
        // Relative change against a zero error is undefined.
        assert!(mov.3.value.is_nan());
    }
}
