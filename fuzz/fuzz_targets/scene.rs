//! The simulator's on-disk scene reader (`liranet_tools::sim::scene::Scene::from_bytes`, what
//! `Scene::read(dir)` — `liranet render --scene`, the C demo's scene replays — runs on a scene
//! directory's four files).
//!
//! Input: three little-endian u32 lengths (each clamped to what is left), then `scene.json`,
//! `map.bin` and `labels.json` of those lengths; the rest is `stream.bin`. Any `InvalidData`
//! error is fine; a panic, an abort, a hang or an out-of-memory is a crash. A scene that parses
//! must be self-consistent (map size, point record widths).

#![no_main]

use libfuzzer_sys::fuzz_target;
use liranet_fuzz::Bytes;
use liranet_tools::sim::scene::{Event, Scene};

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let (a, m, l) = (b.u32() as usize, b.u32() as usize, b.u32() as usize);
    let scene_json = b.take(a);
    let map_bin = b.take(m);
    let labels_json = b.take(l);
    let stream_bin = b.rest();
    match Scene::from_bytes(scene_json, map_bin, stream_bin, labels_json) {
        Ok(s) => {
            assert_eq!(s.map.data.len(), s.map.width * s.map.height * 3, "map size");
            let mut floats = 0usize;
            for e in &s.events {
                floats += match e {
                    Event::Pose { .. } => 0,
                    Event::Lidar { points, .. } => points.len() * 4,
                    Event::Radar { points, .. } => points.len() * 5,
                };
            }
            assert!(floats * 4 <= stream_bin.len(), "more point data than the stream holds");
        }
        Err(e) => assert_eq!(e.kind(), std::io::ErrorKind::InvalidData, "{e}"),
    }
});
