//! Sensor inputs as the runtime receives them: lidar sweeps and radar frames read from raw bytes
//! through a byte stride and field offsets, ego poses, and the HD-map raster. Decoding and
//! validation happen here, before anything is buffered, so a bad frame never touches held data.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::geometry::{Pose, pose_from_col_major};

/// Scalar type of a point field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    /// IEEE 754 single precision, native endianness.
    F32,
    /// IEEE 754 double precision, native endianness.
    F64,
}

impl ScalarType {
    /// Size in bytes.
    pub fn size(self) -> usize {
        match self {
            ScalarType::F32 => 4,
            ScalarType::F64 => 8,
        }
    }
}

/// Where one field sits inside a point record; `None` for an absent optional field.
pub type FieldOffset = Option<usize>;

/// The byte layout of a point record: stride and field offsets, all fields of one scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PointLayout {
    /// Bytes from one point to the next.
    pub stride: usize,
    /// Scalar type of every field.
    pub scalar: ScalarType,
    /// Offsets of the fields, in the order the point kind defines (see [`LIDAR_FIELDS`], [`RADAR_FIELDS`]).
    pub offsets: [FieldOffset; 5],
}

/// Lidar point fields: x, y, z are required, intensity optional, the fifth slot unused.
pub const LIDAR_FIELDS: [(&str, bool); 5] = [("x", true), ("y", true), ("z", true), ("intensity", false), ("unused", false)];
/// Radar point fields: x, y, radial velocity required; z and RCS optional.
pub const RADAR_FIELDS: [(&str, bool); 5] = [("x", true), ("y", true), ("z", false), ("rcs", false), ("radial_velocity", true)];

impl PointLayout {
    /// PCL's `pcl::PointXYZI` (32 bytes: x, y, z, padding, intensity, padding).
    pub const PCL_XYZI: PointLayout = PointLayout {
        stride: 32,
        scalar: ScalarType::F32,
        offsets: [Some(0), Some(4), Some(8), Some(16), None],
    };
    /// Packed `float[4]` x, y, z, intensity.
    pub const PACKED_XYZI: PointLayout = PointLayout {
        stride: 16,
        scalar: ScalarType::F32,
        offsets: [Some(0), Some(4), Some(8), Some(12), None],
    };
    /// Packed `float[5]` radar x, y, z, rcs, radial velocity.
    pub const PACKED_RADAR: PointLayout = PointLayout {
        stride: 20,
        scalar: ScalarType::F32,
        offsets: [Some(0), Some(4), Some(8), Some(12), Some(16)],
    };

    /// Checks the layout against the field list: required fields present, every field inside
    /// the stride, no two fields overlapping.
    pub fn validate(&self, fields: &[(&str, bool); 5], what: &str) -> Result<()> {
        let sz = self.scalar.size();
        if self.stride == 0 {
            return Err(Error::BadLayout(format!("{what}: stride is 0")));
        }
        let mut used: Vec<(usize, &str)> = Vec::new();
        for (i, (name, required)) in fields.iter().enumerate() {
            match self.offsets[i] {
                None if *required => {
                    return Err(Error::BadLayout(format!("{what}: required field {name} has no offset")));
                }
                None => {}
                Some(off) => {
                    if *name == "unused" {
                        continue;
                    }
                    if off + sz > self.stride {
                        return Err(Error::BadLayout(format!(
                            "{what}: stride {} bytes is smaller than field {name} needs (offset {off} + {sz} bytes)",
                            self.stride
                        )));
                    }
                    if off % sz != 0 {
                        // Unaligned is readable (we copy bytes) but is almost always a mistake.
                        return Err(Error::BadLayout(format!("{what}: field {name} offset {off} is not a multiple of {sz}")));
                    }
                    for (o, n) in &used {
                        if off < o + sz && *o < off + sz {
                            return Err(Error::BadLayout(format!("{what}: fields {n} and {name} overlap at offsets {o} and {off}")));
                        }
                    }
                    used.push((off, name));
                }
            }
        }
        Ok(())
    }

    /// Bytes a buffer of `n` points must hold: `(n − 1)·stride + end of the last field`.
    pub fn required_bytes(&self, n: usize) -> usize {
        if n == 0 {
            return 0;
        }
        let end = self.offsets.iter().flatten().map(|o| o + self.scalar.size()).max().unwrap_or(0);
        (n - 1) * self.stride + end.max(1)
    }

    #[inline]
    fn read(&self, bytes: &[u8], base: usize, field: usize) -> Option<f64> {
        let off = self.offsets[field]?;
        let p = base + off;
        Some(match self.scalar {
            ScalarType::F32 => f32::from_ne_bytes(bytes[p..p + 4].try_into().unwrap()) as f64,
            ScalarType::F64 => f64::from_ne_bytes(bytes[p..p + 8].try_into().unwrap()),
        })
    }
}

/// Structure-of-arrays points, always f32 (what the grids consume).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Points {
    /// x per point.
    pub x: Vec<f32>,
    /// y per point.
    pub y: Vec<f32>,
    /// z per point.
    pub z: Vec<f32>,
    /// Intensity (lidar) or RCS (radar) per point; 0 when the field is absent.
    pub value: Vec<f32>,
}

impl Points {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Room for at least `n` points, rounded up to a [`size_class`]: sweeps of slightly
    /// different sizes then take blocks of the same few sizes, which a long-running heap reuses
    /// exactly instead of splitting and growing (docs/SOAK.md).
    fn with_capacity(n: usize) -> Self {
        let n = size_class(n);
        Points { x: Vec::with_capacity(n), y: Vec::with_capacity(n), z: Vec::with_capacity(n), value: Vec::with_capacity(n) }
    }
}

/// `n` rounded up to one of eight steps per power of two (at most 12.5 % more; exact up to 16).
pub(crate) fn size_class(n: usize) -> usize {
    if n <= 16 {
        return n;
    }
    let step = 1usize << (usize::BITS - 1 - n.leading_zeros() - 3);
    n.div_ceil(step) * step
}

fn check_count(n: usize, max: usize, what: &str) -> Result<()> {
    if n == 0 {
        return Err(Error::EmptyInput(format!("{what}: point count is 0")));
    }
    if n > max {
        return Err(Error::TooManyPoints(format!("{what}: {n} points exceed the limit of {max}")));
    }
    Ok(())
}

fn check_bytes(layout: &PointLayout, bytes: &[u8], n: usize, what: &str) -> Result<()> {
    let need = layout.required_bytes(n);
    if bytes.len() < need {
        return Err(Error::InvalidArgument(format!("{what}: buffer holds {} bytes, {n} points need {need}", bytes.len())));
    }
    Ok(())
}

/// Points are held as f32: a field must be finite as an f32, not only as the f64 it was read
/// as (an f64 field of 1e300 would be held as infinity — found by the `push` fuzz target).
fn representable(v: f64) -> bool {
    (v as f32).is_finite()
}

fn finite(v: f64, what: &str, i: usize, field: &str) -> Result<f64> {
    if representable(v) {
        Ok(v)
    } else if v.is_finite() {
        Err(Error::NonFinite(format!("{what}: point {i} field {field} is {v}, beyond the range of the 32-bit floats points are held in (±{:e})", f32::MAX)))
    } else {
        Err(Error::NonFinite(format!("{what}: point {i} field {field} is {v}")))
    }
}

/// A lidar sweep as pushed: timestamp, sensor→vehicle extrinsic, points in the sensor frame.
#[derive(Debug, Clone)]
pub struct LidarSweep {
    /// Capture time, µs.
    pub timestamp_us: i64,
    /// Sensor → vehicle.
    pub extrinsic: Pose,
    /// Points in the sensor frame; `value` is intensity.
    pub points: Points,
    /// Points skipped for a non-finite field (only with `lidar.skip_non_finite`).
    pub skipped_non_finite: usize,
}

impl LidarSweep {
    /// Decodes and validates a sweep from raw bytes.
    pub fn decode(
        cfg: &Config,
        timestamp_us: i64,
        extrinsic: &[f64; 16],
        bytes: &[u8],
        count: usize,
        layout: &PointLayout,
    ) -> Result<Self> {
        let what = "lidar sweep";
        let extrinsic = pose_from_col_major(extrinsic, "lidar extrinsic")?;
        check_count(count, cfg.lidar.max_points_per_sweep, what)?;
        layout.validate(&LIDAR_FIELDS, "lidar layout")?;
        check_bytes(layout, bytes, count, what)?;
        let mut pts = Points::with_capacity(count);
        let mut skipped = 0usize;
        for i in 0..count {
            let b = i * layout.stride;
            if cfg.lidar.skip_non_finite {
                let f = [layout.read(bytes, b, 0), layout.read(bytes, b, 1), layout.read(bytes, b, 2), layout.read(bytes, b, 3)];
                if f.iter().flatten().any(|v| !representable(*v)) {
                    skipped += 1;
                    continue;
                }
            }
            let x = finite(layout.read(bytes, b, 0).unwrap(), what, i, "x")?;
            let y = finite(layout.read(bytes, b, 1).unwrap(), what, i, "y")?;
            let z = finite(layout.read(bytes, b, 2).unwrap(), what, i, "z")?;
            let v = finite(layout.read(bytes, b, 3).unwrap_or(0.0), what, i, "intensity")?;
            pts.x.push(x as f32);
            pts.y.push(y as f32);
            pts.z.push(z as f32);
            pts.value.push(v as f32);
        }
        Ok(LidarSweep { timestamp_us, extrinsic, points: pts, skipped_non_finite: skipped })
    }
}

/// A radar frame as pushed: one sensor's detections at one time.
#[derive(Debug, Clone)]
pub struct RadarFrame {
    /// Capture time, µs.
    pub timestamp_us: i64,
    /// Which radar (any id; each id is its own time-ordered stream).
    pub sensor_id: u32,
    /// Sensor → vehicle.
    pub extrinsic: Pose,
    /// Detections in the sensor frame; `value` is RCS.
    pub points: Points,
    /// Radial velocity, m/s, positive away from the sensor.
    pub radial_velocity: Vec<f32>,
    /// True when `radial_velocity` is already ego-motion compensated.
    pub compensated: bool,
}

impl RadarFrame {
    /// Decodes and validates a frame from raw bytes. A frame with zero detections is valid (a
    /// radar cycle that saw nothing: the radar is alive, see `radar.stale_after_s`).
    #[allow(clippy::too_many_arguments)]
    pub fn decode(
        cfg: &Config,
        timestamp_us: i64,
        sensor_id: u32,
        extrinsic: &[f64; 16],
        bytes: &[u8],
        count: usize,
        layout: &PointLayout,
        compensated: bool,
    ) -> Result<Self> {
        let what = format!("radar frame (sensor {sensor_id})");
        let extrinsic = pose_from_col_major(extrinsic, &format!("radar {sensor_id} extrinsic"))?;
        if count > 0 {
            check_count(count, cfg.radar.max_points_per_frame, &what)?;
        }
        layout.validate(&RADAR_FIELDS, "radar layout")?;
        check_bytes(layout, bytes, count, &what)?;
        let mut pts = Points::with_capacity(count);
        let mut vr = Vec::with_capacity(count);
        for i in 0..count {
            let b = i * layout.stride;
            let x = finite(layout.read(bytes, b, 0).unwrap(), &what, i, "x")?;
            let y = finite(layout.read(bytes, b, 1).unwrap(), &what, i, "y")?;
            let z = finite(layout.read(bytes, b, 2).unwrap_or(0.0), &what, i, "z")?;
            let rcs = finite(layout.read(bytes, b, 3).unwrap_or(0.0), &what, i, "rcs")?;
            let v = finite(layout.read(bytes, b, 4).unwrap(), &what, i, "radial_velocity")?;
            if x * x + y * y + z * z < 1e-6 {
                return Err(Error::InvalidArgument(format!("{what}: point {i} is at the sensor origin, so it has no ray direction")));
            }
            pts.x.push(x as f32);
            pts.y.push(y as f32);
            pts.z.push(z as f32);
            pts.value.push(rcs as f32);
            vr.push(v as f32);
        }
        Ok(RadarFrame { timestamp_us, sensor_id, extrinsic, points: pts, radial_velocity: vr, compensated })
    }
}

/// Element type of a map raster.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapDtype {
    /// u8, scaled to [0, 1] by /255.
    U8,
    /// f32, used as is.
    F32,
}

/// Memory layout of a map raster.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapLayout {
    /// Interleaved: `data[(row·width + col)·channels + ch]` (image style).
    Hwc,
    /// Planar: `data[(ch·height + row)·width + col]`.
    Chw,
}

/// An HD-map raster in the world frame. Pixel (row `i`, column `j`) has its centre at raster-frame
/// coordinates `(j·mpp, i·mpp, 0)`; `pose` places the raster frame (pixel (0, 0)'s centre, columns
/// along its x axis, rows along its y axis) in the world.
#[derive(Debug, Clone)]
pub struct MapRaster {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Channels.
    pub channels: usize,
    /// Metres per pixel.
    pub meters_per_pixel: f64,
    /// Raster frame → world.
    pub pose: Pose,
    /// Planar f32 data `[channels, height, width]` (u8 input already scaled to [0, 1]).
    pub data: Vec<f32>,
}

impl MapRaster {
    /// Decodes and validates a raster from raw bytes.
    #[allow(clippy::too_many_arguments)]
    pub fn decode(
        cfg: &Config,
        width: usize,
        height: usize,
        channels: usize,
        dtype: MapDtype,
        layout: MapLayout,
        bytes: &[u8],
        meters_per_pixel: f64,
        pose: &[f64; 16],
    ) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(Error::InvalidMap(format!("map size is {width}×{height}: width and height must be > 0")));
        }
        if channels != cfg.map.channels {
            return Err(Error::MapChannelMismatch(format!("map has {channels} channels, the config expects {}", cfg.map.channels)));
        }
        let pixels = width.checked_mul(height).unwrap_or(usize::MAX);
        if pixels > cfg.map.max_pixels {
            return Err(Error::InvalidMap(format!("map of {width}×{height} = {pixels} pixels exceeds map.max_pixels {}", cfg.map.max_pixels)));
        }
        if !(meters_per_pixel.is_finite() && meters_per_pixel > 0.0) {
            return Err(Error::InvalidMap(format!("meters_per_pixel must be finite and > 0, got {meters_per_pixel}")));
        }
        let pose = pose_from_col_major(pose, "map pose")?;
        let n = pixels * channels;
        let esz = match dtype {
            MapDtype::U8 => 1,
            MapDtype::F32 => 4,
        };
        if bytes.len() < n * esz {
            return Err(Error::InvalidMap(format!("map data holds {} bytes, {width}×{height}×{channels} needs {}", bytes.len(), n * esz)));
        }
        let mut data = vec![0f32; n];
        for (k, out) in data.iter_mut().enumerate() {
            // k indexes the planar output: (c, i, j).
            let c = k / pixels;
            let ij = k % pixels;
            let src = match layout {
                MapLayout::Chw => k,
                MapLayout::Hwc => ij * channels + c,
            };
            *out = match dtype {
                MapDtype::U8 => bytes[src] as f32 / 255.0,
                MapDtype::F32 => {
                    let v = f32::from_ne_bytes(bytes[src * 4..src * 4 + 4].try_into().unwrap());
                    if !v.is_finite() {
                        return Err(Error::NonFinite(format!("map value at channel {c}, row {}, column {} is {v}", ij / width, ij % width)));
                    }
                    v
                }
            };
        }
        Ok(MapRaster { width, height, channels, meters_per_pixel, pose, data })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity() -> [f64; 16] {
        let mut m = [0.0; 16];
        for i in 0..4 {
            m[i * 5] = 1.0;
        }
        m
    }

    /// Eight classes per octave, never below `n`, at most 12.5 % above it.
    #[test]
    fn size_classes() {
        assert_eq!([size_class(0), size_class(5), size_class(16)], [0, 5, 16]);
        // 17..=31 in steps of 2 (2^4 / 8), 32..=63 in steps of 4.
        assert_eq!([size_class(17), size_class(18), size_class(31), size_class(33), size_class(63)], [18, 18, 32, 36, 64]);
        // 28 000 points: steps of 2^14 / 8 = 2048 → 28 672; all of 26 625..=28 672 share it.
        assert_eq!([size_class(26_625), size_class(28_000), size_class(28_672), size_class(28_673)], [28_672, 28_672, 28_672, 30_720]);
        for n in 1..5000 {
            let c = size_class(n);
            assert!(c >= n && c as f64 <= n as f64 * 1.125, "{n} -> {c}");
        }
    }

    #[test]
    fn pcl_xyzi_layout_decodes() {
        // Two PointXYZI records written by hand, with garbage in the padding.
        let mut bytes = vec![0xAAu8; 64];
        for (i, p) in [[1.0f32, 2.0, 3.0, 7.0], [-4.0, 5.5, 0.25, 9.0]].iter().enumerate() {
            let b = i * 32;
            bytes[b..b + 4].copy_from_slice(&p[0].to_ne_bytes());
            bytes[b + 4..b + 8].copy_from_slice(&p[1].to_ne_bytes());
            bytes[b + 8..b + 12].copy_from_slice(&p[2].to_ne_bytes());
            bytes[b + 16..b + 20].copy_from_slice(&p[3].to_ne_bytes());
        }
        let s = LidarSweep::decode(&Config::compact(), 1, &identity(), &bytes, 2, &PointLayout::PCL_XYZI).unwrap();
        assert_eq!(s.points.x, vec![1.0, -4.0]);
        assert_eq!(s.points.y, vec![2.0, 5.5]);
        assert_eq!(s.points.z, vec![3.0, 0.25]);
        assert_eq!(s.points.value, vec![7.0, 9.0]);
        // The last record may end right after its last field: 32 + 20 bytes suffice.
        assert!(LidarSweep::decode(&Config::compact(), 1, &identity(), &bytes[..52], 2, &PointLayout::PCL_XYZI).is_ok());
        assert!(LidarSweep::decode(&Config::compact(), 1, &identity(), &bytes[..51], 2, &PointLayout::PCL_XYZI).is_err());
    }

    #[test]
    fn f64_fields_beyond_the_f32_range_are_non_finite() {
        // Found by the `push` fuzz target: finite f64 fields beyond ±f32::MAX became infinities
        // in the held f32 points (a radar velocity of 1e300 reached the radar features as inf).
        let layout = |n: usize| {
            let mut l = PointLayout { stride: 8 * n, scalar: ScalarType::F64, offsets: [None; 5] };
            for k in 0..n {
                l.offsets[k] = Some(8 * k);
            }
            l
        };
        let rec = |v: &[f64]| v.iter().flat_map(|x| x.to_ne_bytes()).collect::<Vec<u8>>();
        for big in [1e300, -1e39, f64::MAX] {
            let e = RadarFrame::decode(&Config::compact(), 1, 0, &identity(), &rec(&[5.0, 1.0, 0.0, 2.0, big]), 1, &layout(5), false).unwrap_err();
            assert!(matches!(&e, Error::NonFinite(m) if m.contains("radial_velocity") && m.contains("32-bit")), "{e}");
            let e = LidarSweep::decode(&Config::compact(), 1, &identity(), &rec(&[big, 1.0, 0.0, 2.0]), 1, &layout(4)).unwrap_err();
            assert!(matches!(&e, Error::NonFinite(m) if m.contains("field x")), "{e}");
            // With skip_non_finite such a point is skipped like a NaN one.
            let mut cfg = Config::compact();
            cfg.lidar.skip_non_finite = true;
            let s = LidarSweep::decode(&cfg, 1, &identity(), &rec(&[big, 1.0, 0.0, 2.0, 1.0, 2.0, 3.0, 4.0]), 2, &layout(4)).unwrap();
            assert_eq!((s.points.len(), s.skipped_non_finite), (1, 1));
        }
        // The largest f32 itself is fine.
        assert!(RadarFrame::decode(&Config::compact(), 1, 0, &identity(), &rec(&[5.0, 1.0, 0.0, 2.0, f32::MAX as f64]), 1, &layout(5), false).is_ok());
    }

    #[test]
    fn layout_errors() {
        let mut l = PointLayout::PACKED_XYZI;
        l.stride = 12; // intensity at 12 does not fit
        assert!(matches!(l.validate(&LIDAR_FIELDS, "l"), Err(Error::BadLayout(m)) if m.contains("intensity")));
        let mut l = PointLayout::PACKED_XYZI;
        l.offsets[1] = Some(0);
        assert!(matches!(l.validate(&LIDAR_FIELDS, "l"), Err(Error::BadLayout(m)) if m.contains("overlap")));
        let mut l = PointLayout::PACKED_RADAR;
        l.offsets[4] = None;
        assert!(matches!(l.validate(&RADAR_FIELDS, "r"), Err(Error::BadLayout(m)) if m.contains("radial_velocity")));
    }

    #[test]
    fn map_hwc_and_chw_agree() {
        let cfg = Config::compact(); // 3 channels
        let (w, h, c) = (4usize, 2usize, 3usize);
        let mut hwc = vec![0u8; w * h * c];
        let mut chw = vec![0u8; w * h * c];
        for i in 0..h {
            for j in 0..w {
                for k in 0..c {
                    let v = (i * 100 + j * 10 + k) as u8;
                    hwc[(i * w + j) * c + k] = v;
                    chw[(k * h + i) * w + j] = v;
                }
            }
        }
        let a = MapRaster::decode(&cfg, w, h, c, MapDtype::U8, MapLayout::Hwc, &hwc, 0.5, &identity()).unwrap();
        let b = MapRaster::decode(&cfg, w, h, c, MapDtype::U8, MapLayout::Chw, &chw, 0.5, &identity()).unwrap();
        assert_eq!(a.data, b.data);
        // channel 2, row 1, column 3 → 100 + 30 + 2
        assert_eq!(a.data[(2 * h + 1) * w + 3], 132.0 / 255.0);
        assert!(matches!(
            MapRaster::decode(&cfg, w, h, 2, MapDtype::U8, MapLayout::Hwc, &hwc, 0.5, &identity()),
            Err(Error::MapChannelMismatch(_))
        ));
        assert!(matches!(
            MapRaster::decode(&cfg, 0, h, c, MapDtype::U8, MapLayout::Hwc, &hwc, 0.5, &identity()),
            Err(Error::InvalidMap(_))
        ));
    }
}
