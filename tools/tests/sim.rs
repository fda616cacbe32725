//! Simulator behaviour against hand-computed geometry, analytic kinematics and invariants.

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet_tools::sim::road::{RoadNetwork, Warp};
use liranet_tools::sim::scene::{Event, Scene, SceneConfig, STEP_S};
use liranet_tools::sim::sensors::{self, Hit, LidarSpec, RadarSpec, ray_box};
use liranet_tools::sim::stats;
use liranet_tools::sim::world::{ActorInfo, Class, DT, State, World};

/// A world with no roads or statics and hand-placed actors moving at constant velocity
/// (`actors[i] = (x, y, yaw, speed, yaw_rate of the ego only, size)`).
fn handmade(actors: &[(f64, f64, f64, f64, [f64; 3])], ego_yaw_rate: f64, seconds: f64) -> World {
    let net = RoadNetwork { lanes: vec![], warp: Warp { amp: 0.0, len: 1.0, phase: [0.0, 0.0] }, half_extent: 500.0, lane_width: 3.5, statics: vec![], parking: vec![], roads: vec![] };
    let infos = actors.iter().enumerate().map(|(i, a)| ActorInfo { id: i as u32, class: Class::Car, size: a.4, parked: a.3 == 0.0 && i > 0 }).collect();
    let steps = (seconds / DT) as usize + 1;
    let states = (0..steps)
        .map(|k| {
            let t = k as f64 * DT;
            actors
                .iter()
                .enumerate()
                .map(|(i, &(x, y, yaw, v, _))| {
                    if i == 0 && ego_yaw_rate != 0.0 {
                        // the ego on a circle: yaw = yaw0 + ω t
                        let r = v / ego_yaw_rate;
                        let th = yaw + ego_yaw_rate * t;
                        State { pos: [x + r * (th.sin() - yaw.sin()), y - r * (th.cos() - yaw.cos())], yaw: th, speed: v, accel: 0.0, yaw_rate: ego_yaw_rate, alive: true }
                    } else {
                        State { pos: [x + v * t * yaw.cos(), y + v * t * yaw.sin()], yaw, speed: v, accel: 0.0, yaw_rate: 0.0, alive: true }
                    }
                })
                .collect()
        })
        .collect();
    World { net, actors: infos, states }
}

#[test]
fn rays_hit_boxes_where_the_geometry_says() {
    // A 4 × 2 × 1.5 box centred at (10, 0): a ray from (0, 0, 1) along +x enters at x = 8.
    assert!((ray_box([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).unwrap() - 8.0).abs() < 1e-12);
    // Above its roof: a miss. Beside it (y = 1.01): a miss; at y = 0.99: a hit at 8.
    assert!(ray_box([0.0, 0.0, 1.6], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).is_none());
    assert!(ray_box([0.0, 1.01, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).is_none());
    assert!(ray_box([0.0, 0.99, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).is_some());
    // The same box yawed 90°: now 2 m deep along x, so the ray enters at x = 9.
    let t = ray_box([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], std::f64::consts::FRAC_PI_2, [4.0, 2.0, 1.5]).unwrap();
    assert!((t - 9.0).abs() < 1e-9, "{t}");
    // Yawed 45°: along the ray (at −45° in the box frame) the boundary is reached where
    // |y'| = 1 (t = 1/sin 45° = √2) before |x'| = 2 (t = 2/cos 45° = 2√2): entry at 10 − √2.
    let t = ray_box([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], std::f64::consts::FRAC_PI_4, [4.0, 2.0, 1.5]).unwrap();
    assert!((t - (10.0 - 2f64.sqrt())).abs() < 1e-9, "{t}");
    // A downward ray hits the top face: from (10, 0, 5) straight down, at height 1.5 → t = 3.5.
    let t = ray_box([10.0, 0.0, 5.0], [0.0, 0.0, -1.0], [10.0, 0.0], 0.3, [4.0, 2.0, 1.5]).unwrap();
    assert!((t - 3.5).abs() < 1e-12);
    // Behind the origin: no hit.
    assert!(ray_box([20.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).is_none());
}

#[test]
fn lidar_points_lie_on_surfaces_and_a_hidden_vehicle_gets_none() {
    // Ego at the origin (static), a truck 12 m ahead, a car 25 m ahead hidden behind it, and a
    // car 15 m to the left in plain view.
    let w = handmade(
        &[(0.0, 0.0, 0.0, 0.0, [4.7, 1.9, 1.6]), (12.0, 0.0, 0.0, 0.0, [8.0, 2.5, 3.6]), (25.0, 0.0, 0.0, 0.0, [4.5, 1.9, 1.5]), (0.0, 15.0, 0.0, 0.0, [4.5, 1.9, 1.5])],
        0.0,
        1.0,
    );
    let spec = LidarSpec { range_sigma: 0.0, ..LidarSpec::default() };
    let out = sensors::lidar_sweep(&w, &spec, 0.5, 1, 1);
    let count = |a: u32| out.hits.iter().filter(|h| **h == Hit::Actor(a)).count();
    assert!(count(1) > 200, "truck points {}", count(1));
    assert_eq!(count(2), 0, "the hidden car must get no lidar points");
    assert!(count(3) > 50, "visible car points {}", count(3));
    // Every point on the visible car lies on its box surface (sensor at (0.94, 0, 1.84)).
    for (p, h) in out.points.iter().zip(&out.hits) {
        let (x, y, z) = (p[0] as f64 + 0.94, p[1] as f64, p[2] as f64 + 1.84);
        match h {
            Hit::Actor(3) => {
                let (dx, dy) = ((x - 0.0).abs() - 2.25, (y - 15.0).abs() - 0.95);
                let on_face = dx.abs() < 1e-4 || dy.abs() < 1e-4 || (z - 1.5).abs() < 1e-4;
                assert!(on_face && dx < 1e-4 && dy < 1e-4 && z < 1.5 + 1e-4, "({x}, {y}, {z}) off the box");
            }
            Hit::Ground => assert!(z.abs() < 1e-4, "ground point at z = {z}"),
            _ => {}
        }
    }
}

#[test]
fn radar_radial_velocity_is_the_projection_of_relative_velocity() {
    // Ego driving +x at 10 m/s; a car ahead-left driving +y at 6 m/s; another oncoming at −8 m/s.
    let w = handmade(&[(0.0, 0.0, 0.0, 10.0, [4.7, 1.9, 1.6]), (30.0, 8.0, std::f64::consts::FRAC_PI_2, 6.0, [4.5, 1.9, 1.5]), (50.0, -3.0, std::f64::consts::PI, 8.0, [4.5, 1.9, 1.5])], 0.0, 2.0);
    let spec = RadarSpec { clutter_rate: 0.0, false_alarm_rate: 0.0, ..sensors::default_radars()[0] };
    let mut rng = liranet_tools::sim::rng::Rng::new(3, 3);
    let mut checked = 0;
    for k in 0..20 {
        let t = 0.3 + k as f64 * 0.05;
        let out = sensors::radar_frame(&w, &spec, t, &mut rng, false);
        for (p, src) in out.points.iter().zip(&out.source) {
            let a = src.expect("no clutter here") as usize;
            // Back to the world: the front radar sits at (ego.x + 3.6, 0) looking along +x.
            let ego_x = 10.0 * t;
            let (px, py) = (ego_x + 3.6 + p[0] as f64, p[1] as f64);
            let u = [px - (ego_x + 3.6), py];
            let n = u[0].hypot(u[1]);
            let v_target = if a == 1 { [0.0, 6.0] } else { [-8.0, 0.0] };
            let want = ((v_target[0] - 10.0) * u[0] + v_target[1] * u[1]) / n;
            assert!((p[4] as f64 - want).abs() < 1e-4, "actor {a}: {} vs {want}", p[4]);
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked} detections checked");
}

#[test]
fn static_clutter_compensates_to_zero_through_the_runtime() {
    // The ego circles (10 m/s, 0.2 rad/s) among buildings; radars see only static clutter.
    let mut w = handmade(&[(0.0, 0.0, 0.0, 10.0, [4.7, 1.9, 1.6])], 0.2, 6.0);
    for k in 0..40 {
        let a = k as f64 * 0.157;
        w.net.statics.push(liranet_tools::sim::road::StaticBox { centre: [60.0 * a.cos(), 50.0 + 60.0 * a.sin()], yaw: a, size: [10.0, 6.0, 8.0] });
    }
    let p = Pipeline::new(Config::compact()).unwrap();
    let mut radars = sensors::default_radars();
    for r in &mut radars {
        r.false_alarm_rate = 0.0;
    }
    let mut rng = liranet_tools::sim::rng::Rng::new(1, 1);
    let mut events: Vec<(i64, u8, Event)> = Vec::new();
    for k in 0..=500 {
        let t = k as f64 * 0.01;
        let s = w.state_at(0, t);
        let pose = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(s.pos[0], s.pos[1], s.yaw));
        events.push(((t * 1e6) as i64, 0, Event::Pose { t: (t * 1e6) as i64, pose }));
    }
    for (si, spec) in radars.iter().enumerate() {
        let mut t = spec.phase + 1.0;
        while t < 4.9 {
            let out = sensors::radar_frame(&w, spec, t, &mut rng, true);
            if !out.points.is_empty() {
                let mut e = liranet::geometry::pose_xy_yaw(spec.mount[0], spec.mount[1], spec.yaw);
                e.translation.vector.z = spec.mount[2];
                let t_us = (t * 1e6).round() as i64;
                events.push((((t_us + 9_999) / 10_000) * 10_000, 1, Event::Radar { t: t_us, sensor: si as u32, extrinsic: liranet::geometry::pose_to_col_major(&e), points: out.points }));
            }
            t += spec.period;
        }
    }
    events.sort_by_key(|e| (e.0, e.1, e.2.t()));
    for (_, _, e) in &events {
        e.push(&p).unwrap();
    }
    let lidar = Event::Lidar { t: 4_900_000, extrinsic: liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0)), points: vec![[1.0, 0.0, 0.0, 0.0]] };
    lidar.push(&p).unwrap();
    let inputs = p.inputs(4_900_000).unwrap();
    let pts = &inputs.radar.points;
    let mut speeds: Vec<f32> = (0..pts.shape[0]).map(|i| pts.data[i * 5 + 3].hypot(pts.data[i * 5 + 4])).collect();
    assert!(speeds.len() > 30, "{} clutter detections", speeds.len());
    speeds.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med = speeds[speeds.len() / 2];
    let p95 = speeds[speeds.len() * 95 / 100];
    // Raw readings of static clutter are up to 10 m/s; compensated they are noise: 0.1 m/s in
    // Doppler plus 1.5° of azimuth noise × 10 m/s ≈ 0.26 m/s.
    assert!(med < 0.3 && p95 < 0.8, "compensated clutter speed median {med}, p95 {p95}");
}

#[test]
fn label_futures_follow_the_simulated_path() {
    let sc = Scene::simulate(&SceneConfig::new(5, 6.0));
    let w = sc.world.as_ref().unwrap();
    let mut checked = 0;
    for (fi, f) in sc.labels.iter().enumerate() {
        for o in &f.objects {
            for (k, fut) in o.future.iter().enumerate() {
                let step = ((f.t_us as f64 * 1e-6 + (k + 1) as f64 * STEP_S) / DT).round() as usize;
                let s = w.states[step][o.id as usize];
                match fut {
                    Some(p) => {
                        assert!((p[0] - s.pos[0]).abs() < 1e-9 && (p[1] - s.pos[1]).abs() < 1e-9);
                        // and equals the object's own label 10·(k+1) frames later, when that frame exists
                        if let Some(later) = sc.labels.get(fi + 10 * (k + 1)) {
                            if let Some(l) = later.objects.iter().find(|l| l.id == o.id) {
                                assert!((l.x - p[0]).abs() < 1e-9 && (l.y - p[1]).abs() < 1e-9);
                                checked += 1;
                            }
                        }
                    }
                    None => assert!(!s.alive),
                }
            }
        }
    }
    assert!(checked > 100, "{checked} futures checked against later labels");
}

#[test]
fn same_seed_same_bytes_other_seed_other_scene_and_the_format_round_trips() {
    let dir = std::env::temp_dir().join(format!("liranet-sim-{}", std::process::id()));
    let (a, b, c) = (dir.join("a"), dir.join("b"), dir.join("c"));
    Scene::simulate(&SceneConfig::new(7, 2.0)).write(&a).unwrap();
    let sb = Scene::simulate(&SceneConfig::new(7, 2.0));
    sb.write(&b).unwrap();
    Scene::simulate(&SceneConfig::new(8, 2.0)).write(&c).unwrap();
    for f in ["scene.json", "map.bin", "stream.bin", "labels.json"] {
        let (x, y, z) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), std::fs::read(c.join(f)).unwrap());
        assert!(x == y, "{f} differs between two runs of seed 7");
        if f != "scene.json" {
            assert!(x != z, "{f} is the same for seeds 7 and 8");
        }
    }
    let back = Scene::read(&b).unwrap();
    assert!(back.events == sb.events, "events differ after the round trip");
    assert!(back.labels == sb.labels, "labels differ after the round trip");
    assert!(back.map == sb.map, "map differs after the round trip");
    // A corrupted file is refused with a message, not a panic.
    let mut bytes = std::fs::read(b.join("stream.bin")).unwrap();
    bytes.truncate(bytes.len() - 3);
    std::fs::write(b.join("stream.bin"), bytes).unwrap();
    assert!(Scene::read(&b).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stats_fall_in_realistic_bands() {
    // Bands and their reasons: docs/SIMULATOR.md.
    let sc = Scene::simulate(&SceneConfig::new(1, 20.0));
    let s = stats::compute(&sc);
    println!("{s}");
    let lidar: Vec<f64> = s.by_range.iter().map(|b| b.1).collect();
    let radar: Vec<f64> = s.by_range.iter().map(|b| b.2).collect();
    for k in 1..lidar.len() {
        assert!(lidar[k] < lidar[k - 1], "lidar points per vehicle must fall with range: {lidar:?}");
    }
    assert!((300.0..6000.0).contains(&lidar[0]), "0–10 m: {}", lidar[0]);
    assert!((1.0..40.0).contains(&lidar[4]), "60–80 m: {}", lidar[4]);
    assert!(radar[0] > radar[4], "radar detections per vehicle must fall with range: {radar:?}");
    // Radar still sees distant vehicles: more than one detection per frame-window at 60–80 m,
    // and yet per vehicle far fewer than lidar points up close.
    assert!((2.0..40.0).contains(&radar[4]), "60–80 m radar: {}", radar[4]);
    assert!(radar[0] < lidar[0] / 10.0);
    // nuScenes v1.0-mini: ~200 radar points per keyframe over its five radars after the devkit's
    // default filters.
    assert!((150.0..260.0).contains(&s.radar_points_per_keyframe), "radar points per keyframe {}", s.radar_points_per_keyframe);
    assert!((0.15..0.65).contains(&s.static_share), "static {}", s.static_share);
    assert!((0.005..0.15).contains(&s.hard_accel_share), "|a| > 5: {}", s.hard_accel_share);
    assert!((5.0..80.0).contains(&s.labels_per_frame), "labels per frame {}", s.labels_per_frame);
}

#[test]
fn a_scene_streams_through_the_runtime() {
    let sc = Scene::simulate(&SceneConfig::new(2, 3.0));
    let p = Pipeline::new(Config::compact()).unwrap();
    let mut frames = 0;
    sc.replay(&p, |i, l| {
        if i >= 10 {
            let inp = p.inputs(l.t_us).unwrap();
            assert_eq!(inp.info.lidar_timestamps_us.iter().filter(|t| t.is_some()).count(), 5);
            assert!(inp.info.radar_points_per_sweep.iter().sum::<usize>() > 0);
            assert!(inp.info.map_present);
            frames += 1;
        }
    })
    .unwrap();
    assert_eq!(frames, sc.labels.len() - 10);
}

#[test]
fn the_dataset_view_yields_inputs_with_their_labels() {
    use liranet_tools::sim::dataset::Dataset;
    // Two 2 s scenes, 10 Hz samples after 0.5 s of history: frames 10, 12, …, 38 → 15 per scene.
    let samples: Vec<_> = Dataset::new(vec![21, 22], 2.0, Config::compact(), 2).collect::<Result<_, _>>().unwrap();
    assert_eq!(samples.len(), 30);
    assert_eq!(samples[0].seed, 21);
    assert_eq!(samples[29].seed, 22);
    for s in &samples {
        assert_eq!(s.inputs.info.t_ref_us, s.labels.t_us);
        assert_eq!(s.frame % 2, 0);
        assert_eq!(s.inputs.info.lidar_timestamps_us.iter().filter(|t| t.is_some()).count(), 5);
    }
}

#[test]
fn ray_box_reports_the_entry_face_normal() {
    // +x ray into an axis-aligned box: enters through the −x face.
    let (t, n) = sensors::ray_box_normal([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], 0.0, [4.0, 2.0, 1.5]).unwrap();
    assert!((t - 8.0).abs() < 1e-12 && (n[0] + 1.0).abs() < 1e-12 && n[1].abs() < 1e-12 && n[2] == 0.0);
    // Straight down onto the roof: normal +z.
    let (_, n) = sensors::ray_box_normal([10.0, 0.0, 5.0], [0.0, 0.0, -1.0], [10.0, 0.0], 0.3, [4.0, 2.0, 1.5]).unwrap();
    assert_eq!(n, [0.0, 0.0, 1.0]);
    // Box yawed 90°: the ray along +x meets its local −y... i.e. still the face facing −x in the world.
    let (_, n) = sensors::ray_box_normal([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [10.0, 0.0], std::f64::consts::FRAC_PI_2, [4.0, 2.0, 1.5]).unwrap();
    assert!((n[0] + 1.0).abs() < 1e-9 && n[1].abs() < 1e-9, "{n:?}");
}

#[test]
fn lidar_returns_thin_with_range_and_grazing_incidence() {
    use sensors::{LIDAR_R50, lidar_return_probability as p};
    // 0.5 reflectivity, normal incidence, at R50: half of the 0.98 ceiling.
    assert!((p(0.5, 1.0, LIDAR_R50) - 0.49).abs() < 1e-12);
    // Received power ρ·cos θ/r²: halving cos θ is the same as √2 × the range.
    assert!((p(0.5, 0.5, 30.0) - p(0.5, 1.0, 30.0 * 2f64.sqrt())).abs() < 1e-12);
    assert!(p(0.5, 1.0, 10.0) > 0.96 && p(0.5, 1.0, 60.0) > p(0.5, 1.0, 80.0));
    // Ground seen from 1.84 m: grazing, so far ground returns are rare.
    let ground = |r: f64| p(0.2, 1.84 / r, r);
    assert!(ground(5.0) > 0.9 && ground(40.0) < 0.15, "{} {}", ground(5.0), ground(40.0));
}

#[test]
fn radar_accuracy_and_detection_follow_the_data_sheet() {
    use sensors::{radar_azimuth_sigma as az, radar_detection_probability as pd};
    let deg = |x: f64| x.to_radians();
    assert!((az(0.0, 20.0) - deg(0.3)).abs() < 1e-12);
    assert!((az(deg(45.0), 20.0) - deg(1.0)).abs() < 1e-12);
    assert!((az(deg(-60.0), 20.0) - deg(5.0)).abs() < 1e-12);
    assert!((az(deg(22.5), 20.0) - deg(0.65)).abs() < 1e-12);
    // Far scan (within ±9°, beyond the near scan's 70 m): 0.1°.
    assert!((az(deg(5.0), 100.0) - deg(0.1)).abs() < 1e-12);
    // Radar equation: 10 dBsm at the scan's reach → 1/2; at half the reach 16/17; beyond → 0.
    assert!((pd(10.0, 70.0, deg(30.0), 120.0) - 0.5).abs() < 1e-12);
    assert!((pd(10.0, 35.0, deg(30.0), 120.0) - 16.0 / 17.0).abs() < 1e-12);
    assert_eq!(pd(30.0, 71.0, deg(30.0), 120.0), 0.0);
    assert!((pd(10.0, 200.0, deg(3.0), 200.0) - 0.5).abs() < 1e-12);
    // 20 dBsm reaches 10^(10/40) = 1.78 × further at the same probability.
    assert!((pd(20.0, 70.0 * 10f64.powf(0.25), deg(3.0), 500.0) - pd(10.0, 70.0, deg(3.0), 500.0)).abs() < 1e-12);
}

#[test]
fn radar_output_is_quantised_like_the_cluster_list() {
    let w = handmade(&[(0.0, 0.0, 0.0, 10.0, [4.7, 1.9, 1.6]), (30.0, 3.0, 0.0, 4.0, [4.5, 1.9, 1.5]), (20.0, -8.0, 3.0, 6.0, [4.5, 1.9, 1.5])], 0.0, 2.0);
    let spec = RadarSpec { false_alarm_rate: 3.0, ..sensors::default_radars()[0] };
    let mut rng = liranet_tools::sim::rng::Rng::new(5, 5);
    let mut n = 0;
    for k in 0..20 {
        let out = sensors::radar_frame(&w, &spec, 0.3 + 0.05 * k as f64, &mut rng, true);
        for p in &out.points {
            for (v, q) in [(p[0], 0.2f32), (p[1], 0.2), (p[3], 0.5)] {
                let m = v / q;
                assert!((m - m.round()).abs() < 1e-3, "{v} is not a multiple of {q}");
            }
            n += 1;
        }
    }
    assert!(n > 10, "{n} detections");
}

/// True velocity from the stored path: central difference of positions.
fn fd_velocity(w: &World, a: usize, k: usize) -> Option<[f64; 2]> {
    let (p, q) = (w.states.get(k.wrapping_sub(1))?[a], w.states.get(k + 1)?[a]);
    (p.alive && q.alive && w.states[k][a].alive).then(|| [(q.pos[0] - p.pos[0]) / (2.0 * DT), (q.pos[1] - p.pos[1]) / (2.0 * DT)])
}

#[test]
fn stored_velocity_is_the_motion_of_the_world_path() {
    // speed·(cos yaw, sin yaw) must be the derivative of the warped, lane-changing, turning path
    // for every actor (Doppler is computed from it), and the ego's sensor velocity the
    // derivative of the sensor's world position.
    let w = World::simulate(3, 20.0, 0.0, Default::default());
    let mut errs = Vec::new();
    for a in 0..w.actors.len() {
        if w.actors[a].parked {
            continue;
        }
        for k in 1..w.steps() - 1 {
            if let Some(fd) = fd_velocity(&w, a, k) {
                let s = w.states[k][a];
                errs.push((s.speed * s.yaw.cos() - fd[0]).hypot(s.speed * s.yaw.sin() - fd[1]));
            }
        }
    }
    errs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (med, p999, max) = (errs[errs.len() / 2], errs[errs.len() * 999 / 1000], errs[errs.len() - 1]);
    assert!(med < 0.01 && p999 < 0.1 && max < 0.25, "velocity error vs the path: median {med}, p99.9 {p999}, max {max}");
    let mount = sensors::default_radars()[1].mount;
    let mut worst: f64 = 0.0;
    for k in 1..1900 {
        let t = k as f64 * 0.01 + 0.005;
        let h = 0.005;
        let (a, _) = sensors::sensor_world(&w, t - h, mount, 0.0);
        let (b, _) = sensors::sensor_world(&w, t + h, mount, 0.0);
        let v = sensors::sensor_velocity(&w, t, mount);
        worst = worst.max((v[0] - (b[0] - a[0]) / (2.0 * h)).hypot(v[1] - (b[1] - a[1]) / (2.0 * h)));
    }
    assert!(worst < 0.15, "sensor velocity vs its path: {worst}");
}

#[test]
fn parked_cars_compensate_to_zero_during_ego_lane_changes_and_turns() {
    // A real scene; the moving traffic removed, so the radars see the parked cars only (exact
    // detections, no noise). Through the runtime's own compensation (ego motion from the pose
    // stream), their radial velocity must be ≈ 0 also while the ego changes lane or turns.
    let seed = 6;
    let mut w = World::simulate(seed, 20.0, 0.0, Default::default());
    for a in 1..w.actors.len() {
        if !w.actors[a].parked {
            for row in &mut w.states {
                row[a].alive = false;
            }
        }
    }
    let manoeuvring = |t: f64| w.state_at(0, t).yaw_rate.abs() > 0.03;
    let p = Pipeline::new(Config::compact()).unwrap();
    let mut events: Vec<(i64, u8, Event)> = Vec::new();
    for k in 0..=1990 {
        let t = k as f64 * 0.01;
        let s = w.state_at(0, t);
        let pose = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(s.pos[0], s.pos[1], s.yaw));
        events.push(((t * 1e6).round() as i64, 0, Event::Pose { t: (t * 1e6).round() as i64, pose }));
    }
    let mut rng = liranet_tools::sim::rng::Rng::new(1, 1);
    let mut frames = Vec::new();
    for (si, spec) in sensors::default_radars().iter().enumerate() {
        let mut t = spec.phase + 0.5;
        while t < 19.8 {
            let out = sensors::radar_frame(&w, spec, t, &mut rng, false);
            if !out.points.is_empty() {
                let mut e = liranet::geometry::pose_xy_yaw(spec.mount[0], spec.mount[1], spec.yaw);
                e.translation.vector.z = spec.mount[2];
                let t_us = (t * 1e6).round() as i64;
                events.push((t_us, 1, Event::Radar { t: t_us, sensor: si as u32, extrinsic: liranet::geometry::pose_to_col_major(&e), points: out.points }));
                frames.push(t);
            }
            t += spec.period;
        }
    }
    liranet_tools::sim::scene::push_order(&mut events, 100.0);
    let lidar_ext = liranet::geometry::pose_to_col_major(&liranet::geometry::pose_xy_yaw(0.0, 0.0, 0.0));
    let (mut during, mut speeds) = (0, Vec::new());
    let mut next_check = 1.0;
    for (_, _, e) in &events {
        e.push(&p).unwrap();
        if let Event::Pose { t, .. } = e {
            let ts = *t as f64 * 1e-6;
            if ts >= next_check && ts < 19.5 {
                next_check += 0.25;
                // only windows whose radar frames (the last 0.1 s) all fall inside a manoeuvre
                if !(0..=10).all(|k| manoeuvring(ts - 0.01 * k as f64)) {
                    continue;
                }
                Event::Lidar { t: *t, extrinsic: lidar_ext, points: vec![[1.0, 0.0, 0.0, 0.0]] }.push(&p).unwrap();
                let inputs = p.inputs(*t).unwrap();
                let pts = &inputs.radar.points;
                let k = inputs.radar.points.shape[0];
                for i in 0..k {
                    speeds.push(pts.data[i * 5 + 3].hypot(pts.data[i * 5 + 4]));
                }
                during += 1;
            }
        }
    }
    assert!(during >= 4 && speeds.len() > 100, "{during} manoeuvre windows, {} detections", speeds.len());
    speeds.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (p95, p99, max) = (speeds[speeds.len() * 95 / 100], speeds[speeds.len() * 99 / 100], speeds[speeds.len() - 1]);
    println!("{during} windows, {} detections: p95 {p95}, p99 {p99}, max {max} m/s", speeds.len());
    // The tail is the runtime's 50 ms pose-difference estimate of the yaw rate lagging where a
    // connector's curvature starts abruptly (ω × the 3.6 m lever arm of the front radars).
    assert!(p95 < 0.25 && p99 < 0.5 && max < 1.0, "parked cars' compensated speed during ego manoeuvres: p95 {p95}, p99 {p99}, max {max} m/s");
}

#[test]
fn sensor_frames_are_pushed_in_time_order_after_their_pose() {
    let sc = Scene::simulate(&SceneConfig::new(2, 3.0));
    let (mut last_sensor, mut last_pose) = (i64::MIN, i64::MIN);
    let mut radar = 0;
    for e in &sc.events {
        match e {
            Event::Pose { t, .. } => last_pose = *t,
            _ => {
                assert!(e.t() >= last_sensor, "sensor frame at {} after one at {last_sensor}", e.t());
                assert!(last_pose >= e.t(), "frame at {} pushed before a pose at or after it ({last_pose})", e.t());
                last_sensor = e.t();
                radar += matches!(e, Event::Radar { .. }) as usize;
            }
        }
    }
    assert!(radar > 100, "{radar} radar frames");
}

#[test]
fn scene_reader_refuses_huge_counts_without_overflow() {
    // Found by the `scene` fuzz target (fuzz/artifacts/scene/): a stream record's point count n
    // and floats per point k are u32s, and n·k·4 overflowed (a panic in a debug build; in a
    // release build it wrapped to 0, passed the length check and the read ran off the end).
    // The same for the map's width·height·3.
    let meta = br#"{"format_version": 1, "seed": 1, "seconds": 1.0}"#;
    let mut map = b"LRNMAP01".to_vec();
    map.extend_from_slice(&1u32.to_le_bytes());
    map.extend_from_slice(&1u32.to_le_bytes());
    map.extend_from_slice(&3u32.to_le_bytes());
    map.extend_from_slice(&[0u8; 8 + 128]);
    map.extend_from_slice(&[1, 2, 3]);
    let labels = b"[]";
    let record = |n: u32, k: u32| {
        let mut s = b"LRNSTRM1".to_vec();
        s.extend_from_slice(&[2, 0, 0, 0]);
        s.extend_from_slice(&[0u8; 4 + 8 + 128]);
        s.extend_from_slice(&n.to_le_bytes());
        s.extend_from_slice(&k.to_le_bytes());
        s
    };
    let ok = Scene::from_bytes(meta, &map, &record(0, 4), labels).expect("an empty sweep reads");
    assert_eq!(ok.events.len(), 1);
    for (n, k) in [(1u32 << 31, 1u32 << 31), (u32::MAX, u32::MAX), (1 << 30, 4), (3, 4)] {
        assert!(Scene::from_bytes(meta, &map, &record(n, k), labels).is_err(), "n {n} k {k}");
    }
    let mut big = map.clone();
    big[8..16].copy_from_slice(&[0xFF; 8]);
    assert!(Scene::from_bytes(meta, &big, &record(0, 4), labels).is_err());
}
