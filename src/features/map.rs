//! The HD-map raster resampled into the reference lidar BEV grid, `[C, H, W]`, bilinear, channels
//! kept, zero outside the raster.

use nalgebra::Point3;
use rayon::prelude::*;

use crate::config::Config;
use crate::geometry::Pose;
use crate::sensors::MapRaster;

use super::Tensor;

/// Samples channel `c` of the raster at fractional pixel coordinates (column `u`, row `v`),
/// bilinear, treating pixels outside the raster as 0.
#[inline]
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

/// [`resample`] into `buf`'s memory (a buffer of an earlier call, [`super::Spare`]).
pub fn resample_in(cfg: &Config, map: &MapRaster, reference: &Pose, buf: Vec<f32>) -> Tensor<f32> {
    let d = cfg.dims();
    let (h, w, ch) = (d.height, d.width, map.channels);
    let mut t = Tensor::filled_in(&[ch, h, w], 0f32, buf);
    // vehicle (reference) → raster frame, then metres → pixels.
    let to_raster = map.pose.inverse() * reference;
    let inv_mpp = 1.0 / map.meters_per_pixel;
    let res = cfg.lidar.resolution_m;
    let plane = h * w;
    // Parallel over rows of the output grid; each task writes its row in every channel.
    let rows: Vec<Vec<f32>> = (0..h)
        .into_par_iter()
        .map(|row| {
            let mut out = vec![0f32; ch * w];
            let y = cfg.lidar.y_min + (row as f64 + 0.5) * res;
            for col in 0..w {
                let x = cfg.lidar.x_min + (col as f64 + 0.5) * res;
                let p = to_raster * Point3::new(x, y, 0.0);
                let (u, v) = (p.x * inv_mpp, p.y * inv_mpp);
                for c in 0..ch {
                    out[c * w + col] = sample(map, c, u, v);
                }
            }
            out
        })
        .collect();
    for (row, vals) in rows.iter().enumerate() {
        for c in 0..ch {
            t.data[c * plane + row * w..c * plane + (row + 1) * w].copy_from_slice(&vals[c * w..(c + 1) * w]);
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pose_to_col_major, pose_xy_yaw};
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
}
