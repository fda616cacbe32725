//! The native CPU engine against burn, on the shipped default model and a simulated scene nobody
//! tuned on: the dense outputs within 1e-5 of burn-flex's, and whole runs through the pipeline
//! (`cpu_engine` native vs burn) giving the same vehicles, boxes and trajectories.

use std::path::PathBuf;

use burn::prelude::*;
use liranet::Config;
use liranet::config::CpuEngine;
use liranet::model::native::NativeDense;
use liranet::pipeline::Pipeline;
use liranet_tools::sim::scene::{Event, Scene, SceneConfig};

fn model() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/liranet-compact.safetensors")
}

fn pipeline(engine: CpuEngine) -> Pipeline {
    let mut cfg = Config::compact();
    cfg.cpu_engine = engine;
    let p = Pipeline::new(cfg).unwrap();
    p.load_model(&model()).unwrap();
    p
}

fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

#[test]
fn native_dense_forward_equals_burns_on_the_shipped_model() {
    let sc = Scene::simulate(&SceneConfig::new(9107, 2.0));
    let p = pipeline(CpuEngine::Burn);
    sc.set_map(&p).unwrap();
    let mut first = None;
    let mut t_ref = None;
    for e in &sc.events {
        e.push(&p).unwrap();
        if let Event::Lidar { t, .. } = e {
            if *t - *first.get_or_insert(*t) >= 1_000_000 {
                t_ref = Some(*t);
                break;
            }
        }
    }
    let inputs = p.inputs(t_ref.expect("a sweep 1 s in")).unwrap();
    let device = Device::flex();
    let (net, _) = liranet::model::weights::load(&model(), &Config::compact(), &device).unwrap();
    let batch = liranet::model::input::batch(&[&inputs], &device);
    assert!(batch.radar.as_ref().and_then(|rb| net.radar_features(rb)).is_some(), "the shipped model fuses radar");
    let (det, feats) = net.forward(batch.lidar, batch.radar.as_ref(), batch.map);
    let want_det = det.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
    let want_feats = feats.into_data().convert::<f32>().try_into_vec::<f32>().unwrap();
    let native = NativeDense::new(&net).expect("every layer of the shipped model is native");
    let out = native.forward_bev(&inputs);
    let (dd, df) = (max_diff(&out.det.to_chw(), &want_det), max_diff(&out.features.to_chw(), &want_feats));
    let scale = want_det.iter().fold(0f32, |a, v| a.max(v.abs()));
    println!("native vs burn on the shipped model: detection map max |diff| {dd:e} (values up to {scale}), features {df:e}");
    assert!(dd <= 1e-5 && df <= 1e-5, "detection map differs by {dd}, features by {df}");
}

#[test]
fn runs_on_either_engine_give_the_same_vehicles_and_trajectories() {
    let sc = Scene::simulate(&SceneConfig::new(9108, 2.5));
    let (a, b) = (pipeline(CpuEngine::Native), pipeline(CpuEngine::Burn));
    sc.set_map(&a).unwrap();
    sc.set_map(&b).unwrap();
    let mut first = None;
    let mut compared = 0;
    let mut vehicles = 0;
    for e in &sc.events {
        e.push(&a).unwrap();
        e.push(&b).unwrap();
        let Event::Lidar { t, .. } = e else { continue };
        if *t - *first.get_or_insert(*t) < 700_000 {
            continue;
        }
        let (ra, rb) = (a.run(*t).unwrap(), b.run(*t).unwrap());
        assert_eq!(ra.detections.len(), rb.detections.len(), "at {t} µs");
        for (x, y) in ra.detections.iter().zip(&rb.detections) {
            assert!((x.score - y.score).abs() < 1e-5, "score {} vs {}", x.score, y.score);
            let (bx, by) = (&x.bbox, &y.bbox);
            for (u, v) in [(bx.x, by.x), (bx.y, by.y), (bx.yaw, by.yaw), (bx.length, by.length), (bx.width, by.width)] {
                assert!((u - v).abs() < 1e-4, "box {bx:?} vs {by:?}");
            }
            for (ma, mb) in x.modes.iter().zip(&y.modes) {
                assert!((ma.probability - mb.probability).abs() < 1e-4);
                for (wa, wb) in ma.waypoints.iter().zip(&mb.waypoints) {
                    assert!((wa.x - wb.x).abs() < 1e-3 && (wa.y - wb.y).abs() < 1e-3, "waypoint {wa:?} vs {wb:?}");
                }
            }
        }
        vehicles += ra.detections.len();
        compared += 1;
    }
    assert!(compared >= 10 && vehicles > 0, "{compared} runs, {vehicles} vehicles compared");
}

/// The slots of a frame's radar graph as the native module and the batch upload read them
/// (`radar_slots`, gathered sweep by sweep in parallel): the same slots, features, active cells
/// and numbering as pushing every associated slot one by one in (frame, sweep, slot) order —
/// for one frame and for a batch of two different frames.
#[test]
fn radar_slots_equal_pushing_each_slot_in_order() {
    use liranet::features::radar::RADAR_FEATURE_DIM;
    use liranet::model::input::{radar_slots, RadarSlots};
    let sc = Scene::simulate(&SceneConfig::new(9107, 2.5));
    let p = pipeline(CpuEngine::Native);
    sc.set_map(&p).unwrap();
    // Two frames 0.4 s apart, each built when its sweep arrives (the buffers keep only the
    // history window).
    let (mut first, mut frames) = (None, Vec::new());
    for e in &sc.events {
        e.push(&p).unwrap();
        if let Event::Lidar { t, .. } = e {
            let dt = *t - *first.get_or_insert(*t);
            if (frames.is_empty() && dt >= 1_000_000) || (frames.len() == 1 && dt >= 1_400_000) {
                frames.push(p.inputs(*t).unwrap());
            }
        }
    }
    assert_eq!(frames.len(), 2, "two reference times in the scene");
    for batch in [vec![&frames[0]], vec![&frames[0], &frames[1]]] {
        let got = radar_slots(&batch).expect("a radar graph");
        let idx = &batch[0].radar.index.shape;
        let [ms, hr, wr, k] = [idx[0], idx[1], idx[2], idx[3]];
        let mut want = RadarSlots::new(batch.len(), ms, hr, wr);
        for (bi, f) in batch.iter().enumerate() {
            for (slot, &j) in f.radar.index.data.iter().enumerate() {
                if j >= 0 {
                    want.push_flat(bi, slot, k, f.radar.features.data[slot * RADAR_FEATURE_DIM..(slot + 1) * RADAR_FEATURE_DIM].try_into().unwrap());
                }
            }
        }
        assert!(want.slots() > 100, "a frame with radar slots ({})", want.slots());
        assert_eq!(got.grid(), want.grid());
        assert_eq!(got.slots(), want.slots());
        assert_eq!(got.active_cells(), want.active_cells(), "active cells, in order");
        for m in 0..ms {
            let (gf, gc) = got.sweep(m);
            let (wf, wc) = want.sweep(m);
            assert_eq!(gc, wc, "sweep {m}: each slot's active cell");
            assert_eq!(gf, wf, "sweep {m}: features");
        }
    }
}
