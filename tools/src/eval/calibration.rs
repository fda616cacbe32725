//! Post-hoc calibration of the predicted Laplace scales (`liranet calibrate`).
//!
//! A Laplace of scale b holds 1 − e⁻¹ = 63.2 % of its mass within one scale of its centre. A
//! network trained by (β-)NLL or KL need not meet that share on its own detections: the mean
//! absolute error it learns to predict is not the 63.2 % quantile of a heavy-tailed error, and
//! the KL pins the scales to the ground truth's. The fix is one factor per axis of the actor
//! frame, fitted on scenes that are neither training nor evaluation scenes: along the heading
//! (u) and across it (v), the 63.2 % quantile of |error| / b over the most probable mode's
//! waypoints of the true positives at the operating point. The factors are stored in the
//! network config (`scale_calibration`) and applied by the runtime's decoding.

use super::records::{FrameRecord, TruePositive};

/// The nominal share of a Laplace within one scale.
pub const TARGET_SHARE: f64 = 0.632_120_558_828_557_7;

/// Per-waypoint ratios `|e_u| / b_u` and `|e_v| / b_v` of the most probable mode of `tps`
/// (errors rotated into the detected box's frame; waypoints without a future skipped).
pub fn scale_ratios(frames: &[FrameRecord], tps: &[&TruePositive]) -> (Vec<f64>, Vec<f64>) {
    let (mut ru, mut rv) = (Vec::new(), Vec::new());
    for tp in tps {
        let d = &frames[tp.frame].dets[tp.det];
        let gt = &frames[tp.frame].gts[tp.gt];
        let Some((_, wp)) = d.modes.first() else { continue };
        let (c, s) = (d.bbox.yaw.cos(), d.bbox.yaw.sin());
        for ((w, b), t) in wp.iter().zip(&d.actor_scales).zip(&gt.future) {
            let Some(t) = t else { continue };
            let (ex, ey) = (w[0] - t[0], w[1] - t[1]);
            let (eu, ev) = (c * ex + s * ey, -s * ex + c * ey);
            if b[0] > 0.0 && b[1] > 0.0 {
                ru.push(eu.abs() / b[0]);
                rv.push(ev.abs() / b[1]);
            }
        }
    }
    (ru, rv)
}

/// The share of `ratios` at most 1 (errors within one scale); NaN for none.
pub fn within_share(ratios: &[f64]) -> f64 {
    if ratios.is_empty() { f64::NAN } else { ratios.iter().filter(|&&v| v <= 1.0).count() as f64 / ratios.len() as f64 }
}

/// The factor `k` that puts `TARGET_SHARE` of `ratios` within `k` (its empirical 63.2 %
/// quantile, linearly interpolated); `None` for fewer than 10 samples or a zero quantile.
pub fn factor(ratios: &[f64]) -> Option<f64> {
    let mut r: Vec<f64> = ratios.iter().copied().filter(|v| v.is_finite()).collect();
    if r.len() < 10 {
        return None;
    }
    r.sort_by(|a, b| a.total_cmp(b));
    let pos = TARGET_SHARE * (r.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos - pos.floor());
    let q = if i + 1 < r.len() { r[i] * (1.0 - f) + r[i + 1] * f } else { r[i] };
    (q > 0.0).then_some(q)
}

/// The calibration factors `[k_u, k_v]` for `tps` (multiply the current scales by them).
pub fn fit(frames: &[FrameRecord], tps: &[&TruePositive]) -> Option<[f64; 2]> {
    let (ru, rv) = scale_ratios(frames, tps);
    Some([factor(&ru)?, factor(&rv)?])
}

/// The share `β` of the detections' radar acceleration that the decode stage's late fusion
/// should add ([`liranet::decode::kinematics`]): on `tps` whose detection has a radar
/// acceleration `a` and a forecast that moves (the runtime's gate: a final along-heading
/// displacement ≥ [`liranet::decode::kinematics::MIN_FORECAST_DISPLACEMENT_M`]), the
/// least-squares factor through zero of the most probable mode's along-heading miss
/// `(truth − waypoint)·h` on `a · t²/2` over every waypoint with a future (waypoint `k` at
/// `(k + 1) · step_s`), clamped to `[0, 1]`. Returns `(detections used, β)`; `None` below 10
/// detections or without any acceleration.
pub fn acceleration_share(frames: &[FrameRecord], tps: &[&TruePositive], step_s: f64) -> Option<(usize, f64)> {
    let (mut n, mut xy, mut xx) = (0usize, 0.0f64, 0.0f64);
    for tp in tps {
        let d = &frames[tp.frame].dets[tp.det];
        let gt = &frames[tp.frame].gts[tp.gt];
        let (Some(a), Some((_, wp))) = (d.radar_acceleration.filter(|a| a.is_finite()), d.modes.first()) else { continue };
        let h = [d.bbox.yaw.cos(), d.bbox.yaw.sin()];
        let along = |p: [f64; 2]| (p[0] - d.bbox.x) * h[0] + (p[1] - d.bbox.y) * h[1];
        let Some(last) = wp.last() else { continue };
        if along([last[0], last[1]]).abs() < liranet::decode::kinematics::MIN_FORECAST_DISPLACEMENT_M {
            continue;
        }
        n += 1;
        for (k, (w, t)) in wp.iter().zip(&gt.future).enumerate() {
            let Some(t) = t else { continue };
            let tk = (k + 1) as f64 * step_s;
            let shift = a * tk * tk / 2.0;
            xy += ((t[0] - w[0]) * h[0] + (t[1] - w[1]) * h[1]) * shift;
            xx += shift * shift;
        }
    }
    (n >= 10 && xx > 0.0).then(|| (n, (xy / xx).clamp(0.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::protocol::tests::frames;
    use crate::eval::records::DetRecord;

    #[test]
    fn factor_is_the_632_quantile() {
        // 0, 1, …, 100: the quantile at 0.632 is 63.212…
        let r: Vec<f64> = (0..=100).map(|v| v as f64).collect();
        assert!((factor(&r).unwrap() - 63.212_055_882_855_77).abs() < 1e-9);
        // Scaling every ratio by 3 scales the factor by 3; order does not matter.
        let mut r3: Vec<f64> = r.iter().rev().map(|v| 3.0 * v).collect();
        r3.swap(3, 70);
        assert!((factor(&r3).unwrap() - 3.0 * 63.212_055_882_855_77).abs() < 1e-9);
        assert_eq!(factor(&[1.0; 5]), None, "too few samples");
        assert_eq!(factor(&[0.0; 20]), None, "zero quantile");
    }

    #[test]
    fn acceleration_share_by_hand() {
        // The moving car (10 m/s along +x), detected with a heading of 0.3 rad: forecasts short of
        // the truth by 0.5 · a · t²/2 along that heading with a radar acceleration a = 2 → β = 0.5
        // exactly (the misses are taken along the detection's heading, both components). The
        // parked car: a forecast that stays (not moved by the runtime, so not fitted) with a = 5.
        // 12 frames.
        let yaw = 0.3f64;
        let fr = frames(12, |_, gts| {
            gts.iter()
                .map(|g| {
                    let (a, still) = if g.moving { (2.0, false) } else { (5.0, true) };
                    let mut bbox = g.bbox;
                    if !still {
                        bbox.yaw = yaw;
                    }
                    let wp: Vec<[f64; 4]> = g
                        .future
                        .iter()
                        .enumerate()
                        .map(|(k, f)| {
                            let f = f.unwrap();
                            let t = 0.5 * (k + 1) as f64;
                            let s = if still { 0.0 } else { 0.5 * a * t * t / 2.0 };
                            [f[0] - s * yaw.cos(), f[1] - s * yaw.sin(), 1.0, 1.0]
                        })
                        .collect();
                    DetRecord { bbox, score: 0.9, actor_scales: vec![[1.0, 1.0]; wp.len()], modes: vec![(1.0, wp)], radar_acceleration: Some(a) }
                })
                .collect()
        });
        let (_, tps, _) = crate::eval::protocol::match_all(&fr, 0.1);
        let refs: Vec<&TruePositive> = tps.iter().collect();
        assert_eq!(refs.len(), 24);
        let (n, beta) = acceleration_share(&fr, &refs, 0.5).unwrap();
        assert_eq!(n, 12);
        assert!((beta - 0.5).abs() < 1e-12, "{beta}");
        // Fewer than ten moving detections: no fit.
        assert_eq!(acceleration_share(&fr, &refs[..18], 0.5), None);
        // A non-finite acceleration is left out, not fitted.
        let mut bad = fr.clone();
        bad[0].dets[0].radar_acceleration = Some(f64::NAN);
        let (n, beta) = acceleration_share(&bad, &refs, 0.5).unwrap();
        assert!(n == 11 && (beta - 0.5).abs() < 1e-12, "{n} {beta}");
    }

    #[test]
    fn ratios_are_taken_in_the_box_frame() {
        // One detection heading +90° (u = reference +y) at the truth's position, its 3 s
        // waypoint off the truth by (+1, −4) in the reference frame: e_u = −4 along the heading,
        // e_v = −1 across it (left of a +90° heading is −x). Scales b_u = 2, b_v = 0.5 → ratios
        // 2 and 2.
        let fr = frames(3, |_, gts| {
            gts.iter()
                .map(|g| {
                    let mut bbox = g.bbox;
                    bbox.yaw = std::f64::consts::FRAC_PI_2;
                    let wp: Vec<[f64; 4]> = g.future.iter().map(|f| { let f = f.unwrap(); [f[0] + 1.0, f[1] - 4.0, 9.0, 9.0] }).collect();
                    DetRecord { bbox, score: 0.9, actor_scales: vec![[2.0, 0.5]; wp.len()], modes: vec![(1.0, wp)], radar_acceleration: None }
                })
                .collect()
        });
        let (_, tps, _) = crate::eval::protocol::match_all(&fr, 0.1);
        assert!(!tps.is_empty());
        let refs: Vec<&TruePositive> = tps.iter().collect();
        let (ru, rv) = scale_ratios(&fr, &refs);
        assert!(!ru.is_empty() && ru.len() == rv.len());
        assert!(ru.iter().all(|r| (r - 2.0).abs() < 1e-9), "{ru:?}");
        assert!(rv.iter().all(|r| (r - 2.0).abs() < 1e-9), "{rv:?}");
        assert_eq!(ru.len(), 3 * 2 * 6, "3 frames × 2 vehicles × 6 waypoints");
        let k = fit(&fr, &refs).unwrap();
        assert!((k[0] - 2.0).abs() < 1e-9 && (k[1] - 2.0).abs() < 1e-9);
    }
}
