//! The nuScenes point-cloud readers (`liranet_tools::data::nuscenes::pcd`): the radar `.pcd`
//! (PCD v0.7 header + binary ARS408 records) and the lidar `.pcd.bin` (float32 × 5 per point).
//!
//! Input: one selector byte (even: radar `.pcd`, odd: lidar `.pcd.bin`), the rest is the file.
//! Errors are fine; a panic, an abort, a hang or an out-of-memory is a crash. What parses must
//! survive the round trip through the matching encoder bit for bit, and the devkit filters and
//! the radial velocity must run on every point.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use liranet_tools::data::nuscenes::pcd::{RADAR_POINT_BYTES, encode_lidar_bin, encode_radar_pcd, parse_lidar_bin, parse_radar_pcd};
use liranet_tools::data::nuscenes::{RadarFilter, RadarPoint};

fn bits(p: &RadarPoint) -> Vec<u8> {
    encode_radar_pcd(std::slice::from_ref(p), b"")
}

fuzz_target!(|data: &[u8]| {
    let Some((&sel, file)) = data.split_first() else { return };
    let path = Path::new("fuzz.pcd");
    if sel % 2 == 0 {
        let Ok(points) = parse_radar_pcd(file, path) else { return };
        let filters = [RadarFilter::devkit_default(), RadarFilter::none(), RadarFilter::devkit_disabled()];
        let mut kept = [0usize; 3];
        for p in &points {
            for (k, f) in filters.iter().enumerate() {
                kept[k] += f.keeps(p) as usize;
            }
            std::hint::black_box((p.radial_velocity(true), p.radial_velocity(false)));
        }
        assert_eq!(kept[1], points.len(), "RadarFilter::none must keep every point");
        if points.is_empty() {
            return;
        }
        // Round trip: the canonical encoding parses back to the same points, bit for bit.
        let enc = encode_radar_pcd(&points, b"\n");
        let back = parse_radar_pcd(&enc, path).expect("an encoded cloud parses");
        assert_eq!(back.len(), points.len());
        for (a, b) in points.iter().zip(&back) {
            assert_eq!(bits(a), bits(b), "radar point changed in the round trip");
        }
        assert!(file.len() >= points.len() * RADAR_POINT_BYTES);
    } else {
        let Ok(points) = parse_lidar_bin(file, path) else {
            assert_ne!(file.len() % 20, 0, "a whole number of records was refused");
            return;
        };
        assert_eq!(points.len(), file.len() / 20);
        assert_eq!(encode_lidar_bin(&points), file, "lidar .pcd.bin round trip");
    }
});
