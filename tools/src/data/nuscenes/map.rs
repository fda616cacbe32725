//! Basemaps: the `map` table's semantic-prior PNG (8-bit grey, 255 drivable, 0 not), at the
//! devkit's 0.1 m/px with its `MapMask` convention: global (x, y) is pixel
//! (column round(x/0.1), row round(H − y/0.1)) — the image's bottom-left corner at the global
//! origin, rows growing southwards.

use std::io::BufWriter;
use std::path::Path;

use crate::sim::scene::MapData;
use liranet::geometry::{pose_to_col_major, pose_xy_yaw};

use super::error::{NuscError, Result};

/// The basemaps' resolution, m/px (the devkit's `MapMask` native resolution).
pub const BASEMAP_MPP: f64 = 0.1;

/// A single-channel basemap as stored (row 0 the northern edge).
#[derive(Debug, Clone, PartialEq)]
pub struct BaseMap {
    /// Pixels.
    pub width: usize,
    /// Pixels.
    pub height: usize,
    /// m/px.
    pub mpp: f64,
    /// `height × width` grey values, row-major, row 0 first in the file.
    pub mask: Vec<u8>,
}

impl BaseMap {
    /// Decodes a PNG (grey, grey+alpha, RGB or RGBA, 8 or 16 bit; the first channel is used).
    pub fn read(path: &Path, table: &'static str, token: &str) -> Result<BaseMap> {
        let bad = |reason: String| NuscError::BadMap { path: path.to_path_buf(), reason };
        let f = std::fs::File::open(path).map_err(|e| NuscError::io(path, e, table, token))?;
        let mut dec = png::Decoder::new_with_limits(std::io::BufReader::new(f), png::Limits { bytes: usize::MAX });
        dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = dec.read_info().map_err(|e| bad(e.to_string()))?;
        let size = reader.output_buffer_size().ok_or_else(|| bad("image too large".into()))?;
        let mut buf = vec![0u8; size];
        let info = reader.next_frame(&mut buf).map_err(|e| bad(e.to_string()))?;
        let ch = info.color_type.samples();
        let (w, h) = (info.width as usize, info.height as usize);
        let mask = (0..w * h).map(|i| buf[(i / w) * info.line_size + (i % w) * ch]).collect();
        Ok(BaseMap { width: w, height: h, mpp: BASEMAP_MPP, mask })
    }

    /// Writes the mask as an 8-bit grey PNG.
    pub fn write_png(&self, path: &Path) -> Result<()> {
        let io = |e: std::io::Error| NuscError::Io { path: path.to_path_buf(), source: e };
        let enc_err = |e: png::EncodingError| NuscError::Io { path: path.to_path_buf(), source: std::io::Error::other(e.to_string()) };
        let f = std::fs::File::create(path).map_err(io)?;
        let mut enc = png::Encoder::new(BufWriter::new(f), self.width as u32, self.height as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        let mut w = enc.write_header().map_err(enc_err)?;
        w.write_image_data(&self.mask).map_err(enc_err)?;
        w.finish().map_err(enc_err)
    }

    /// The value at global (x, y) as the devkit's `MapMask.is_on_mask` reads it (0 outside).
    pub fn value_at(&self, x: f64, y: f64) -> u8 {
        let col = (x / self.mpp).round();
        let row = (self.height as f64 - y / self.mpp).round();
        if col < 0.0 || row < 0.0 || col >= self.width as f64 || row >= self.height as f64 {
            return 0;
        }
        self.mask[row as usize * self.width + col as usize]
    }

    /// The runtime's 3-channel raster (HWC u8, rows along +y) of the square of half side
    /// `half_extent` m around global `centre` at `mpp` m/px, in the simulator's map style:
    /// channel 0 the drivable area (nearest basemap pixel > 0); channel 1 the lane centrelines
    /// given (the map expansion's, discretised; none without one), drawn 0.3 m wide as the
    /// simulator draws its own; channel 2 the road boundaries, the drivable pixels with a
    /// non-drivable 4-neighbour (or the raster's edge is not one: only a real transition counts).
    pub fn to_map_data(&self, centre: [f64; 2], half_extent: f64, mpp: f64, centrelines: &[Vec<[f64; 2]>]) -> MapData {
        let n = (2.0 * half_extent / mpp).ceil().max(1.0) as usize;
        let origin = [centre[0] - half_extent, centre[1] - half_extent];
        let mut data = vec![0u8; n * n * 3];
        for j in 0..n {
            for i in 0..n {
                if self.value_at(origin[0] + i as f64 * mpp, origin[1] + j as f64 * mpp) > 0 {
                    data[(j * n + i) * 3] = 255;
                }
            }
        }
        let drivable = |i: usize, j: usize| data[(j * n + i) * 3] > 0;
        let mut edges = Vec::new();
        for j in 0..n {
            for i in 0..n {
                if drivable(i, j) && ((i > 0 && !drivable(i - 1, j)) || (i + 1 < n && !drivable(i + 1, j)) || (j > 0 && !drivable(i, j - 1)) || (j + 1 < n && !drivable(i, j + 1))) {
                    edges.push(j * n + i);
                }
            }
        }
        for k in edges {
            data[k * 3 + 2] = 255;
        }
        for line in centrelines {
            for w in line.windows(2) {
                // Points about every half pixel, as the simulator steps along its lanes.
                let len = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
                let steps = (len / (0.5 * mpp)).ceil().max(1.0) as usize;
                for s in 0..=steps {
                    let f = s as f64 / steps as f64;
                    let p = [w[0][0] + f * (w[1][0] - w[0][0]), w[0][1] + f * (w[1][1] - w[0][1])];
                    crate::sim::road::stamp_disc(&mut data, n, n, origin, mpp, p, 0.15, 1);
                }
            }
        }
        MapData { width: n, height: n, mpp, pose: pose_to_col_major(&pose_xy_yaw(origin[0], origin[1], 0.0)), data }
    }
}
