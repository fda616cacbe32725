//! Radar kinematics of a detection (late fusion in the decode stage): the acceleration along a
//! detection's heading that its own radar points show over the sweeps, and the forecast moved by
//! a fitted share of it.
//!
//! The network reads radar's velocity but carries little of its change over the sweeps (RESULTS.md,
//! issue 9: the forecasts carry ~15 % of the along-track acceleration, the radar points' own
//! slope ~74 %). This step reads that slope per detection and adds `β · a · t²/2` along the
//! heading to every waypoint, `β` fitted on calibration scenes (`liranet calibrate
//! --radar-acceleration`) and stored in the weights file (`radar_acceleration_share`); a file
//! without it, or a model without radar, is decoded unchanged.
//!
//! A detection's speed samples: the radar graph's points (motion-compensated into the reference
//! frame, each with its ego-compensated radial velocity as the vector `w = v_r · u` along its
//! ray `u`) inside its box grown by [`BOX_MARGIN_M`], the box moved back along its heading `h` to
//! where the detection's own forecast speed puts it at the centre `τ` of the point's sweep window
//! (sweep m covers ages `[m, m + 1) · history / M`). A vehicle moving at speed `s` along `h`
//! gives `v_r = s (u·h)`, so `s = |w|² / (w·h)`; points with `|u·h|` below [`MIN_COS`] (near
//! broadside the quotient amplifies noise without bound) or `|w|` below [`MIN_RADIAL_SPEED`] are
//! left out. The acceleration is the least-squares slope over τ of each sweep's median speed.

use super::{BevBox, Detection};
use crate::features::radar::{RADAR_POINT_DIM, RadarGraph};

/// Margin around a detection's box within which a radar point is taken as its own, m: the
/// ARS408-21's position errors (0.2 m quantisation, range σ up to 0.4 m, azimuth σ 0.1–1° near
/// the boresight: ~0.7 m across at 40 m; docs/SIMULATOR.md).
pub const BOX_MARGIN_M: f64 = 1.0;

/// Smallest |cos| of the angle between a point's ray and the heading.
pub const MIN_COS: f64 = 0.7;

/// Smallest |radial velocity| with a direction to read, m/s.
pub const MIN_RADIAL_SPEED: f64 = 0.3;

/// The acceleration estimates are clamped to ± this, m/s² (the simulator's and the road's
/// physical range: IDM's comfortable limits are 1–3 m/s², emergency braking ~8).
pub const MAX_ACCELERATION: f64 = 8.0;

/// A detection's forecast below this final along-heading displacement, m, is taken as a vehicle
/// the model holds still: it is not moved.
pub const MIN_FORECAST_DISPLACEMENT_M: f64 = 0.5;

/// The radar graph's points as the decode stage reads them.
#[derive(Debug, Clone, Copy)]
pub struct RadarPoints<'a> {
    /// `[N, 5]`: x, y, RCS, w_x, w_y in the reference frame.
    pub points: &'a [f32],
    /// `[N]` sweep of each point (0 = the most recent).
    pub sweep: &'a [i32],
    /// Sweeps M of the graph.
    pub sweeps: usize,
    /// The radar history window, s (M sweeps cover it evenly).
    pub history_s: f64,
}

impl<'a> RadarPoints<'a> {
    /// The points of the features stage's radar graph, its sweeps covering `history_s`.
    pub fn of(graph: &'a RadarGraph, history_s: f64) -> Self {
        RadarPoints { points: &graph.points.data, sweep: &graph.point_sweep.data, sweeps: graph.sweeps(), history_s }
    }
}

/// The centre `τ ≤ 0` of sweep `m`'s age window, s.
pub fn sweep_time(sweeps: usize, history_s: f64, m: usize) -> f64 {
    -(m as f64 + 0.5) * history_s / sweeps.max(1) as f64
}

/// The `(τ, s)` speed samples of a vehicle with box `b` moving at `speed` (signed, along the
/// box's heading): the points in the box grown by [`BOX_MARGIN_M`] where the box was at each
/// sweep's `τ` (`centre_at(τ)`, or the box moved back by `speed · τ` when `None` is given), with
/// their speed along the heading (see the module's text).
pub fn speed_samples(r: &RadarPoints, b: &BevBox, centre_at: &dyn Fn(f64) -> Option<[f64; 2]>) -> Vec<(f64, f64)> {
    let h = [b.yaw.cos(), b.yaw.sin()];
    let (l2, w2) = (b.length / 2.0 + BOX_MARGIN_M, b.width / 2.0 + BOX_MARGIN_M);
    let centres: Vec<Option<[f64; 2]>> = (0..r.sweeps).map(|m| centre_at(sweep_time(r.sweeps, r.history_s, m))).collect();
    let mut out = Vec::new();
    if !(h[0].is_finite() && h[1].is_finite() && l2.is_finite() && w2.is_finite()) {
        return out;
    }
    for (p, &m) in r.points.chunks_exact(RADAR_POINT_DIM).zip(r.sweep) {
        let Some(Some(c)) = usize::try_from(m).ok().and_then(|m| centres.get(m)) else { continue };
        let (dx, dy) = (p[0] as f64 - c[0], p[1] as f64 - c[1]);
        // Written so that a non-finite centre or offset is outside, never inside. (The box test
        // first: most points are outside, and the finiteness test of the rest then reads only
        // the few inside.)
        if !((dx * h[0] + dy * h[1]).abs() <= l2 && (-dx * h[1] + dy * h[0]).abs() <= w2) {
            continue;
        }
        if !p.iter().all(|v| v.is_finite()) {
            continue;
        }
        let (wx, wy) = (p[3] as f64, p[4] as f64);
        let (ww, wh) = (wx * wx + wy * wy, wx * h[0] + wy * h[1]);
        if ww < MIN_RADIAL_SPEED * MIN_RADIAL_SPEED || wh.abs() < MIN_COS * ww.sqrt() {
            continue;
        }
        out.push((sweep_time(r.sweeps, r.history_s, m as usize), ww / wh));
    }
    out
}

/// The least-squares slope of `y` on `x` (cov / var); `None` without points or spread.
pub fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.is_empty() || y.len() != x.len() {
        return None;
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mx, my) = (mean(x), mean(y));
    let var: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    (var > 1e-12).then(|| x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum::<f64>() / var)
}

/// The acceleration of `(τ, s)` speed samples: per sweep (samples of equal τ) the median speed —
/// a ghost or a neighbour's point in the margin moves it little — then the least-squares slope
/// of those medians on τ, m/s². `None` with samples on fewer than two sweeps or over less than
/// 0.2 s. Not clamped.
pub fn acceleration(samples: &[(f64, f64)]) -> Option<f64> {
    let mut s = samples.to_vec();
    s.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let medians: Vec<(f64, f64)> = s
        .chunk_by(|a, b| (a.0 - b.0).abs() < 1e-9)
        .map(|g| {
            let k = g.len();
            (g[0].0, if k % 2 == 1 { g[k / 2].1 } else { 0.5 * (g[k / 2 - 1].1 + g[k / 2].1) })
        })
        .collect();
    let (lo, hi) = (medians.first()?.0, medians.last()?.0);
    if medians.len() < 2 || hi - lo < 0.2 - 1e-9 {
        return None;
    }
    let (taus, speeds): (Vec<f64>, Vec<f64>) = medians.into_iter().unzip();
    slope(&taus, &speeds)
}

/// A detection's speed along its heading as its most probable mode forecasts it: the first
/// waypoint's displacement along the heading over its time (0 without waypoints).
pub fn forecast_speed(d: &Detection) -> f64 {
    let h = [d.bbox.yaw.cos(), d.bbox.yaw.sin()];
    d.modes.first().and_then(|m| m.waypoints.first()).map_or(0.0, |w| ((w.x - d.bbox.x) * h[0] + (w.y - d.bbox.y) * h[1]) / w.t.max(1e-6))
}

/// The detection's radar acceleration along its heading, m/s², clamped to ±[`MAX_ACCELERATION`]:
/// [`acceleration`] of its [`speed_samples`] with the box moved back at its [`forecast_speed`]
/// (`None` where any of it is not finite).
pub fn detection_acceleration(r: &RadarPoints, d: &Detection) -> Option<f64> {
    let v = forecast_speed(d);
    let h = [d.bbox.yaw.cos(), d.bbox.yaw.sin()];
    let (x, y) = (d.bbox.x, d.bbox.y);
    let samples = speed_samples(r, &d.bbox, &|tau| Some([x + v * tau * h[0], y + v * tau * h[1]]));
    acceleration(&samples).filter(|a| a.is_finite()).map(|a| a.clamp(-MAX_ACCELERATION, MAX_ACCELERATION))
}

/// Moves every mode's waypoints along the detection's heading by `share · a · t²/2`, where the
/// vehicle is forecast to move (final along-heading displacement ≥
/// [`MIN_FORECAST_DISPLACEMENT_M`]): a shift backwards (against the direction it was forecast to
/// go) never takes a waypoint behind the furthest point the shifted forecast already reached —
/// a braking vehicle stops and stays — nor behind the network's own waypoint; the network's own
/// forecast is never clamped (a zero shift changes nothing). Scales are unchanged; a non-finite
/// `a · share` changes nothing.
pub fn apply_acceleration(d: &mut Detection, a: f64, share: f64) {
    if !(a * share).is_finite() {
        return;
    }
    let h = [d.bbox.yaw.cos(), d.bbox.yaw.sin()];
    let (x0, y0) = (d.bbox.x, d.bbox.y);
    for m in &mut d.modes {
        let along = |w: &super::Waypoint| (w.x - x0) * h[0] + (w.y - y0) * h[1];
        let Some(last) = m.waypoints.last() else { continue };
        let d_end = along(last);
        if d_end.abs() < MIN_FORECAST_DISPLACEMENT_M {
            continue;
        }
        let sign = d_end.signum();
        let mut reached = 0.0f64; // the furthest shifted displacement so far, times `sign`
        for w in &mut m.waypoints {
            let d0 = along(w);
            let shifted = sign * (d0 + share * a * w.t * w.t / 2.0);
            let kept = shifted.max(reached.min(sign * d0));
            reached = reached.max(kept);
            let delta = sign * kept - d0;
            w.x += delta * h[0];
            w.y += delta * h[1];
        }
    }
}

/// Annotates `dets` with their radar acceleration and, with `share`, moves their forecasts by it
/// ([`apply_acceleration`]).
pub fn fuse(dets: &mut [Detection], r: &RadarPoints, share: Option<f64>) {
    if r.points.is_empty() || r.sweeps == 0 {
        return;
    }
    for d in dets {
        d.radar_acceleration = detection_acceleration(r, d);
        if let (Some(a), Some(k)) = (d.radar_acceleration, share) {
            apply_acceleration(d, a, k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decode::{Mode, Waypoint};

    fn det(x: f64, y: f64, yaw: f64, speed: f64, steps: usize) -> Detection {
        let h = [yaw.cos(), yaw.sin()];
        let waypoints = (1..=steps)
            .map(|k| {
                let t = 0.5 * k as f64;
                Waypoint { t, x: x + speed * t * h[0], y: y + speed * t * h[1], sigma_x: 1.0, sigma_y: 1.0, sigma_u: 1.0, sigma_v: 1.0 }
            })
            .collect();
        Detection { bbox: BevBox { x, y, yaw, length: 4.5, width: 1.9 }, score: 0.9, class: 0, modes: vec![Mode { probability: 1.0, waypoints }], radar_acceleration: None }
    }

    /// Points of a car at (20, 5) heading 30° with speed `10 + a·τ` at each sweep's τ (5 sweeps
    /// over 0.5 s), where it was at τ (moved back along its heading at 10 m/s, its speed now),
    /// seen by a radar at the origin: each point's radial-velocity vector is the projection of
    /// the car's velocity on its ray.
    fn car_points(a: f64) -> (Vec<f32>, Vec<i32>) {
        let yaw = 30f64.to_radians();
        let h = [yaw.cos(), yaw.sin()];
        let (mut pts, mut sw) = (Vec::new(), Vec::new());
        for m in 0..5 {
            let tau = sweep_time(5, 0.5, m);
            let s = 10.0 + a * tau;
            let c = [20.0 + 10.0 * tau * h[0], 5.0 + 10.0 * tau * h[1]];
            for (du, dv) in [(-1.5, 0.3), (0.0, -0.5), (1.8, 0.6)] {
                let p = [c[0] + du * h[0] - dv * h[1], c[1] + du * h[1] + dv * h[0]];
                let r = p[0].hypot(p[1]);
                let u = [p[0] / r, p[1] / r];
                let vr = s * (u[0] * h[0] + u[1] * h[1]);
                pts.extend_from_slice(&[p[0] as f32, p[1] as f32, 5.0, (vr * u[0]) as f32, (vr * u[1]) as f32]);
                sw.push(m as i32);
            }
        }
        // Inside the newest sweep's box (at (19.5, 4.75), 0.5 m behind the centre): a point
        // with no Doppler (below MIN_RADIAL_SPEED: never a sample) and one whose radial-velocity
        // vector is across the heading (broadside: |cos| < MIN_COS, never a sample); a
        // non-finite point; and a far-away mover.
        let across = [-h[1], h[0]];
        let (bx, by) = (20.0 + 10.0 * -0.05 * h[0] - 0.5 * h[0], 5.0 + 10.0 * -0.05 * h[1] - 0.5 * h[1]);
        pts.extend_from_slice(&[bx as f32, by as f32, 5.0, 0.1, -0.1]);
        pts.extend_from_slice(&[bx as f32, by as f32, 5.0, (4.0 * across[0] + 0.5 * h[0]) as f32, (4.0 * across[1] + 0.5 * h[1]) as f32]);
        pts.extend_from_slice(&[f32::NAN, by as f32, 5.0, 10.0, 0.0]);
        pts.extend_from_slice(&[-20.0, -20.0, 5.0, 3.0, 3.0]);
        sw.extend_from_slice(&[0, 0, 0, 0]);
        (pts, sw)
    }

    #[test]
    fn sweep_times_are_window_centres() {
        assert!((sweep_time(5, 0.5, 0) + 0.05).abs() < 1e-12);
        assert!((sweep_time(5, 0.5, 4) + 0.45).abs() < 1e-12);
        assert!((sweep_time(2, 0.4, 1) + 0.3).abs() < 1e-12);
    }

    #[test]
    fn a_car_speeding_up_at_two_and_a_half_reads_two_and_a_half() {
        for a in [2.5, -3.0, 0.0] {
            let (pts, sw) = car_points(a);
            let r = RadarPoints { points: &pts, sweep: &sw, sweeps: 5, history_s: 0.5 };
            let d = det(20.0, 5.0, 30f64.to_radians(), 10.0, 6);
            let samples = speed_samples(&r, &d.bbox, &|tau| Some([20.0 + 10.0 * tau * 30f64.to_radians().cos(), 5.0 + 10.0 * tau * 30f64.to_radians().sin()]));
            // The car's three points on each sweep, nothing else.
            assert_eq!(samples.len(), 15, "a = {a}");
            for &(tau, s) in &samples {
                assert!((s - (10.0 + a * tau)).abs() < 1e-4, "a = {a}: τ {tau} speed {s}");
            }
            let got = detection_acceleration(&r, &d).unwrap();
            assert!((got - a).abs() < 1e-3, "a = {a}: got {got}");
        }
    }

    #[test]
    fn a_flipped_heading_reads_the_same_physics() {
        // Heading 210° (the box flipped): speeds along it are negative, the acceleration along
        // it the opposite of the true one, and the forecast (going backwards along the box) moves
        // the same way in the world.
        let (pts, sw) = car_points(2.0);
        let r = RadarPoints { points: &pts, sweep: &sw, sweeps: 5, history_s: 0.5 };
        let d = det(20.0, 5.0, 210f64.to_radians(), -10.0, 6);
        let a = detection_acceleration(&r, &d).unwrap();
        assert!((a + 2.0).abs() < 1e-3, "{a}");
        let mut flipped = d.clone();
        apply_acceleration(&mut flipped, a, 1.0);
        let mut straight = det(20.0, 5.0, 30f64.to_radians(), 10.0, 6);
        apply_acceleration(&mut straight, 2.0, 1.0);
        for (p, q) in flipped.modes[0].waypoints.iter().zip(&straight.modes[0].waypoints) {
            // The same to the estimate's f32 rounding (|a + 2| < 1e-3 → < 5 mm at 3 s).
            assert!((p.x - q.x).abs() < 5e-3 && (p.y - q.y).abs() < 5e-3, "{p:?} vs {q:?}");
        }
    }

    #[test]
    fn too_few_sweeps_or_too_short_give_none() {
        assert_eq!(acceleration(&[(-0.05, 10.0), (-0.15, 9.0)]), None); // 0.1 s apart
        assert_eq!(acceleration(&[(-0.05, 10.0), (-0.05, 9.0)]), None); // one sweep
        assert_eq!(acceleration(&[]), None);
        // Medians per sweep: (−0.45: 9.5), (−0.05: 11) → slope 1.5 / 0.4.
        assert!((acceleration(&[(-0.45, 9.0), (-0.45, 10.0), (-0.05, 12.0), (-0.05, 10.0)]).unwrap() - 3.75).abs() < 1e-9);
        // A ghost on one sweep moves the median of three little: (10, 10.5, 40) → 10.5.
        assert!((acceleration(&[(-0.45, 9.5), (-0.05, 10.0), (-0.05, 10.5), (-0.05, 40.0)]).unwrap() - 2.5).abs() < 1e-9);
    }

    #[test]
    fn shift_is_half_a_t_squared_along_the_heading() {
        let yaw = 0.3f64;
        let mut d = det(1.0, 2.0, yaw, 8.0, 6);
        let before = d.clone();
        apply_acceleration(&mut d, 2.0, 0.5);
        for (p, q) in d.modes[0].waypoints.iter().zip(&before.modes[0].waypoints) {
            let s = 0.5 * 2.0 * p.t * p.t / 2.0;
            assert!((p.x - q.x - s * yaw.cos()).abs() < 1e-12 && (p.y - q.y - s * yaw.sin()).abs() < 1e-12, "{p:?}");
            assert_eq!((p.sigma_x, p.sigma_y, p.sigma_u, p.sigma_v), (q.sigma_x, q.sigma_y, q.sigma_u, q.sigma_v));
        }
    }

    #[test]
    fn a_braking_car_stops_and_stays() {
        // 6 m/s along x, −4 m/s²: stops at t = 1.5 s after 4.5 m; the forecast at constant speed
        // plus the full shift would come back behind that.
        let mut d = det(0.0, 0.0, 0.0, 6.0, 6);
        apply_acceleration(&mut d, -4.0, 1.0);
        let xs: Vec<f64> = d.modes[0].waypoints.iter().map(|w| w.x).collect();
        let want = [2.5, 4.0, 4.5, 4.5, 4.5, 4.5];
        for (x, w) in xs.iter().zip(want) {
            assert!((x - w).abs() < 1e-12, "{xs:?}");
        }
    }

    #[test]
    fn the_filters_drop_still_broadside_and_non_finite_points() {
        // The same car without its own points: only the extra points remain, none a sample.
        let (pts, sw) = car_points(1.0);
        let extra = 15;
        let r = RadarPoints { points: &pts[extra * RADAR_POINT_DIM..], sweep: &sw[extra..], sweeps: 5, history_s: 0.5 };
        let d = det(20.0, 5.0, 30f64.to_radians(), 10.0, 6);
        let (x, y, h) = (20.0, 5.0, [30f64.to_radians().cos(), 30f64.to_radians().sin()]);
        // The still and broadside points lie inside the box: without the filters they would count.
        let inside = |p: &[f32]| {
            let c = [x + 10.0 * -0.05 * h[0], y + 10.0 * -0.05 * h[1]];
            let (dx, dy) = (p[0] as f64 - c[0], p[1] as f64 - c[1]);
            (dx * h[0] + dy * h[1]).abs() <= 2.25 + BOX_MARGIN_M && (-dx * h[1] + dy * h[0]).abs() <= 0.95 + BOX_MARGIN_M
        };
        assert!(inside(&r.points[0..5]) && inside(&r.points[5..10]));
        assert!(speed_samples(&r, &d.bbox, &|tau| Some([x + 10.0 * tau * h[0], y + 10.0 * tau * h[1]])).is_empty());
        // A detection with a non-finite heading or centre reads nothing; never a NaN acceleration.
        let (pts, sw) = car_points(1.0);
        let r = RadarPoints { points: &pts, sweep: &sw, sweeps: 5, history_s: 0.5 };
        for bad in [det(20.0, 5.0, f64::NAN, 10.0, 6), det(f64::NAN, 5.0, 0.5, 10.0, 6), det(20.0, 5.0, 0.5, f64::INFINITY, 6)] {
            assert_eq!(detection_acceleration(&r, &bad), None, "{bad:?}");
        }
        let mut d2 = det(20.0, 5.0, 0.5, 10.0, 6);
        let before = d2.clone();
        apply_acceleration(&mut d2, f64::NAN, 0.3);
        apply_acceleration(&mut d2, f64::INFINITY, 0.3);
        assert_eq!(d2, before);
    }

    #[test]
    fn a_zero_shift_leaves_even_a_wiggly_forecast_as_it_is() {
        // The network's forecast goes 0.2 m back first, then forward: a = 0 must not move it, and
        // a forward shift only adds.
        let mut d = det(0.0, 0.0, 0.0, 5.0, 6);
        d.modes[0].waypoints[0].x = -0.2;
        d.modes[0].waypoints[3].x = d.modes[0].waypoints[2].x - 0.3;
        let before = d.clone();
        apply_acceleration(&mut d, 0.0, 1.0);
        assert_eq!(d, before);
        apply_acceleration(&mut d, 1.0, 0.5);
        for (p, q) in d.modes[0].waypoints.iter().zip(&before.modes[0].waypoints) {
            assert!((p.x - q.x - 0.25 * p.t * p.t).abs() < 1e-12 && p.y == q.y, "{p:?} vs {q:?}");
        }
    }

    #[test]
    fn a_still_forecast_is_not_moved_and_no_radar_changes_nothing() {
        let mut d = det(3.0, 1.0, 1.0, 0.1, 6); // 0.3 m in 3 s
        let before = d.clone();
        apply_acceleration(&mut d, 3.0, 1.0);
        assert_eq!(d, before);
        let mut dets = vec![det(3.0, 1.0, 1.0, 8.0, 6)];
        let before = dets.clone();
        fuse(&mut dets, &RadarPoints { points: &[], sweep: &[], sweeps: 5, history_s: 0.5 }, Some(1.0));
        assert_eq!(dets, before);
    }

    #[test]
    fn fuse_annotates_and_moves_only_with_a_share() {
        let (pts, sw) = car_points(2.0);
        let r = RadarPoints { points: &pts, sweep: &sw, sweeps: 5, history_s: 0.5 };
        let mut dets = vec![det(20.0, 5.0, 30f64.to_radians(), 10.0, 6), det(-10.0, 3.0, 0.0, 5.0, 6)];
        let plain = dets.clone();
        fuse(&mut dets, &r, None);
        assert!((dets[0].radar_acceleration.unwrap() - 2.0).abs() < 1e-3);
        assert_eq!(dets[1].radar_acceleration, None); // no points of its own
        assert_eq!(dets[0].modes, plain[0].modes);
        fuse(&mut dets, &r, Some(0.5));
        let w = dets[0].modes[0].waypoints[5]; // t = 3 s: 0.5 · 2 · 9 / 2 = 4.5 m further
        let p = plain[0].modes[0].waypoints[5];
        assert!(((w.x - p.x).hypot(w.y - p.y) - 4.5).abs() < 1e-2, "{w:?}");
        assert_eq!(dets[1].modes, plain[1].modes);
    }
}
