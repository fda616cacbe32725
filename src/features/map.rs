//! The HD-map raster resampled into the reference lidar BEV grid, `[C, H, W]`, bilinear, channels
//! kept, zero outside the raster.

use rayon::prelude::*;

use crate::config::Config;
use crate::geometry::Pose;
use crate::sensors::MapRaster;

use super::Tensor;

/// Samples channel `c` of the raster at fractional pixel coordinates (column `u`, row `v`),
/// bilinear, treating pixels outside the raster as 0: the definition [`sample_all`] is tested
/// against.
#[cfg(test)]
fn sample(m: &MapRaster, c: usize, u: f64, v: f64) -> f32 {
    // Far outside the raster (or NaN, from a degenerate resolution): 0. Clamping to just outside
    // keeps `u0 + 1` from overflowing isize (found by the `push` fuzz target) and changes no
    // sample: every pixel such a (u, v) touches is outside the raster.
    if !(u.is_finite() && v.is_finite()) {
        return 0.0;
    }
    let (u, v) = (u.clamp(-2.0, m.width as f64 + 1.0), v.clamp(-2.0, m.height as f64 + 1.0));
    let (w, h) = (m.width as isize, m.height as isize);
    let (u0, v0) = (u.floor(), v.floor());
    let (fu, fv) = ((u - u0) as f32, (v - v0) as f32);
    let (u0, v0) = (u0 as isize, v0 as isize);
    let plane = &m.data[c * m.width * m.height..(c + 1) * m.width * m.height];
    let px = |i: isize, j: isize| -> f32 {
        if i < 0 || j < 0 || i >= h || j >= w { 0.0 } else { plane[i as usize * m.width + j as usize] }
    };
    let a = px(v0, u0) * (1.0 - fu) + px(v0, u0 + 1) * fu;
    let b = px(v0 + 1, u0) * (1.0 - fu) + px(v0 + 1, u0 + 1) * fu;
    a * (1.0 - fv) + b * fv
}

/// Resamples the raster at every lidar BEV cell centre of the reference frame `reference`
/// (vehicle → world).
pub fn resample(cfg: &Config, map: &MapRaster, reference: &Pose) -> Tensor<f32> {
    resample_in(cfg, map, reference, Vec::new())
}

/// `floor` of a value already clamped to a small range (no libm call on the x86-64 baseline,
/// which has no rounding instruction; equal to `f64::floor` for every finite value in `i64`'s
/// range).
#[inline]
fn floor_small(z: f64) -> f64 {
    let t = z as i64 as f64;
    if t > z { t - 1.0 } else { t }
}

/// Every channel of the raster at fractional pixel coordinates (`u`, `v`), as [`sample`] does
/// channel by channel (the same arithmetic: the same values), the taps' positions and weights
/// found once; `put(c, value)` receives each channel's value.
#[inline]
fn sample_all(m: &MapRaster, u: f64, v: f64, mut put: impl FnMut(usize, f32)) {
    let ch = m.channels;
    if !(u.is_finite() && v.is_finite()) {
        (0..ch).for_each(|c| put(c, 0.0));
        return;
    }
    let (u, v) = (u.clamp(-2.0, m.width as f64 + 1.0), v.clamp(-2.0, m.height as f64 + 1.0));
    let (u0, v0) = (floor_small(u), floor_small(v));
    let (fu, fv) = ((u - u0) as f32, (v - v0) as f32);
    let (u0, v0) = (u0 as isize, v0 as isize);
    let (w, h) = (m.width as isize, m.height as isize);
    let plane = m.width * m.height;
    if u0 >= 0 && v0 >= 0 && u0 + 1 < w && v0 + 1 < h {
        // All four taps inside: no bounds test per tap.
        let at = v0 as usize * m.width + u0 as usize;
        for c in 0..ch {
            let p = &m.data[c * plane + at..];
            let (p00, p01, p10, p11) = (p[0], p[1], p[m.width], p[m.width + 1]);
            let a = p00 * (1.0 - fu) + p01 * fu;
            let b = p10 * (1.0 - fu) + p11 * fu;
            put(c, a * (1.0 - fv) + b * fv);
        }
        return;
    }
    let tap = |c: usize, i: isize, j: isize| -> f32 {
        if i < 0 || j < 0 || i >= h || j >= w { 0.0 } else { m.data[c * plane + i as usize * m.width + j as usize] }
    };
    for c in 0..ch {
        let a = tap(c, v0, u0) * (1.0 - fu) + tap(c, v0, u0 + 1) * fu;
        let b = tap(c, v0 + 1, u0) * (1.0 - fu) + tap(c, v0 + 1, u0 + 1) * fu;
        put(c, a * (1.0 - fv) + b * fv);
    }
}

/// [`resample`] into `buf`'s memory (a buffer of an earlier call, [`super::Spare`]).
///
/// The reference cell centres lie on the plane z = 0, so the raster coordinates are an affine
/// function of the cell's (x, y): the transform's matrix is read once, and each output row is
/// written in place in every channel plane (rows in parallel; no per-row buffers, no copy).
pub fn resample_in(cfg: &Config, map: &MapRaster, reference: &Pose, buf: Vec<f32>) -> Tensor<f32> {
    let d = cfg.dims();
    let (h, w, ch) = (d.height, d.width, map.channels);
    let mut t = Tensor::filled_in(&[ch, h, w], 0f32, buf);
    if h == 0 || w == 0 || ch == 0 {
        return t;
    }
    // vehicle (reference) → raster frame, then metres → pixels.
    let m = (map.pose.inverse() * reference).to_homogeneous();
    let inv_mpp = 1.0 / map.meters_per_pixel;
    let res = cfg.lidar.resolution_m;
    // The output's rows, (row, channel) in row-major order: each task writes one row of every plane.
    let mut rows: Vec<&mut [f32]> = Vec::with_capacity(h * ch);
    {
        let mut planes: Vec<_> = t.data.chunks_mut(h * w).map(|p| p.chunks_mut(w)).collect();
        for _ in 0..h {
            for p in planes.iter_mut() {
                rows.push(p.next().expect("h rows per plane"));
            }
        }
    }
    rows.par_chunks_mut(ch).enumerate().for_each(|(row, outs)| {
        let y = cfg.lidar.y_min + (row as f64 + 0.5) * res;
        let (bu, bv) = (m[(0, 1)] * y + m[(0, 3)], m[(1, 1)] * y + m[(1, 3)]);
        for col in 0..w {
            let x = cfg.lidar.x_min + (col as f64 + 0.5) * res;
            let (u, v) = ((m[(0, 0)] * x + bu) * inv_mpp, (m[(1, 0)] * x + bv) * inv_mpp);
            sample_all(map, u, v, |c, val| outs[c][col] = val);
        }
    });
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pose_to_col_major, pose_xy_yaw};
    use nalgebra::Point3;
    use crate::sensors::{MapDtype, MapLayout};

    fn small_cfg() -> Config {
        let mut cfg = Config::compact();
        cfg.lidar.x_min = -2.0;
        cfg.lidar.x_max = 2.0;
        cfg.lidar.y_min = -2.0;
        cfg.lidar.y_max = 2.0;
        cfg.lidar.resolution_m = 1.0; // 4 × 4 grid, centres at ±0.5, ±1.5
        cfg
    }

    #[test]
    fn linear_ramp_is_reproduced_exactly_under_rotation() {
        // A raster whose channel 0 is 10·(world x) + 100, channel 1 is world y + 50, channel 2 is 1.
        // Bilinear interpolation reproduces affine functions exactly, so every BEV cell must read
        // the value of its own world position.
        let cfg = small_cfg();
        let (w, h) = (200usize, 200usize);
        let mpp = 0.25;
        let origin = pose_xy_yaw(-20.0, -30.0, 0.3); // the raster is rotated in the world
        let mut data = vec![0f32; 3 * w * h];
        for i in 0..h {
            for j in 0..w {
                let pw = origin * Point3::new(j as f64 * mpp, i as f64 * mpp, 0.0);
                data[i * w + j] = (10.0 * pw.x + 100.0) as f32;
                data[w * h + i * w + j] = (pw.y + 50.0) as f32;
                data[2 * w * h + i * w + j] = 1.0;
            }
        }
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let m = MapRaster::decode(&cfg, w, h, 3, MapDtype::F32, MapLayout::Chw, &bytes, mpp, &pose_to_col_major(&origin)).unwrap();
        let reference = pose_xy_yaw(3.0, -4.0, -0.7);
        let t = resample(&cfg, &m, &reference);
        assert_eq!(t.shape, vec![3, 4, 4]);
        for row in 0..4 {
            for col in 0..4 {
                let pv = Point3::new(-2.0 + col as f64 + 0.5, -2.0 + row as f64 + 0.5, 0.0);
                let pw = reference * pv;
                let got0 = t.data[row * 4 + col];
                let got1 = t.data[16 + row * 4 + col];
                assert!((got0 as f64 - (10.0 * pw.x + 100.0)).abs() < 1e-3, "({row},{col}) {got0} vs {}", 10.0 * pw.x + 100.0);
                assert!((got1 as f64 - (pw.y + 50.0)).abs() < 1e-3);
                assert!((t.data[32 + row * 4 + col] - 1.0).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn outside_the_raster_is_zero_and_edges_blend() {
        let cfg = small_cfg();
        // A 1-pixel raster of value 1 at world (0.5, 0.5) with 1 m pixels.
        let m = MapRaster::decode(&cfg, 1, 1, 3, MapDtype::U8, MapLayout::Hwc, &[255, 255, 255], 1.0, &pose_to_col_major(&pose_xy_yaw(0.5, 0.5, 0.0))).unwrap();
        let t = resample(&cfg, &m, &pose_xy_yaw(0.0, 0.0, 0.0));
        // Cell (row 2, col 2) has centre (0.5, 0.5): exactly on the pixel → 1; neighbours 1 m away → 0.
        assert_eq!(t.data[2 * 4 + 2], 1.0);
        assert_eq!(t.data[2 * 4 + 3], 0.0);
        assert_eq!(t.data[0], 0.0);
    }

    #[test]
    fn far_away_and_nan_coordinates_sample_zero() {
        // Found by the `push` fuzz target: a raster coordinate beyond isize (a tiny resolution or
        // a far-away raster) overflowed `u0 + 1`, and a NaN one (1 / a subnormal resolution ×
        // 0) sampled pixel 0 with NaN weights.
        let cfg = small_cfg();
        let m = MapRaster::decode(&cfg, 2, 2, 3, MapDtype::U8, MapLayout::Hwc, &[255; 12], 1.0, &pose_to_col_major(&pose_xy_yaw(0.0, 0.0, 0.0))).unwrap();
        for (u, v) in [(f64::NAN, 0.5), (0.5, f64::NAN), (1e300, 0.5), (0.5, -1e300), (f64::MAX, f64::MAX), (-f64::MAX, 1.0), (f64::INFINITY, 0.0)] {
            assert_eq!(sample(&m, 0, u, v), 0.0, "({u}, {v})");
        }
        // Just inside and at the borders, unchanged.
        assert_eq!(sample(&m, 0, 0.0, 0.0), 1.0);
        assert_eq!(sample(&m, 0, 1.0, 1.0), 1.0);
        assert_eq!(sample(&m, 0, -1.0, 0.0), 0.0);
        assert_eq!(sample(&m, 0, -0.5, 0.0), 0.5);
    }
    /// The resampling equals its definition — each cell centre moved into the raster by the
    /// pose product, then [`sample`] channel by channel — on a rotated random raster that covers
    /// part of the grid (inside cells, the raster's edges, and cells off it).
    #[test]
    fn resampling_equals_the_per_channel_definition() {
        let mut cfg = small_cfg();
        cfg.lidar.x_min = -6.0;
        cfg.lidar.x_max = 6.0;
        cfg.lidar.y_min = -5.0;
        cfg.lidar.y_max = 5.0;
        cfg.lidar.resolution_m = 0.4;
        let (w, h, ch) = (23usize, 17usize, 3usize);
        let mut state = 5u64;
        let data: Vec<f32> = (0..w * h * ch)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 40) as f32 / (1u64 << 24) as f32
            })
            .collect();
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let origin = pose_xy_yaw(-3.0, -2.5, 0.4);
        let m = MapRaster::decode(&cfg, w, h, ch, MapDtype::F32, MapLayout::Chw, &bytes, 0.3, &pose_to_col_major(&origin)).unwrap();
        let reference = pose_xy_yaw(1.0, -0.5, -0.9);
        let t = resample(&cfg, &m, &reference);
        let d = cfg.dims();
        assert_eq!(t.shape, vec![ch, d.height, d.width]);
        let to_raster = m.pose.inverse() * reference;
        let (mut inside, mut outside) = (0, 0);
        for row in 0..d.height {
            for col in 0..d.width {
                let p = to_raster * Point3::new(-6.0 + (col as f64 + 0.5) * 0.4, -5.0 + (row as f64 + 0.5) * 0.4, 0.0);
                let (u, v) = (p.x / 0.3, p.y / 0.3);
                for c in 0..ch {
                    let want = sample(&m, c, u, v);
                    let got = t.data[(c * d.height + row) * d.width + col];
                    assert!((got - want).abs() <= 1e-5, "channel {c} ({row}, {col}): {got} vs {want}");
                }
                if u > 1.0 && v > 1.0 && u < w as f64 - 2.0 && v < h as f64 - 2.0 {
                    inside += 1;
                } else if u < -2.0 || v < -2.0 || u > w as f64 + 1.0 || v > h as f64 + 1.0 {
                    outside += 1;
                }
            }
        }
        assert!(inside > 50 && outside > 50, "the grid covers the raster ({inside} cells) and goes past it ({outside})");
    }
}
