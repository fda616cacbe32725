//! Training on the CPU is deterministic given the recipe's seed: two runs of one recipe give the
//! same losses and bit-identical tensors. Its own test binary: burn's device RNG is global to the
//! process, so tests training beside it in the same process would draw from it too.

use liranet::Config as RuntimeConfig;
use liranet::model::network::TrajectoryFormulation;
use liranet_tools::train::run::{Recipe, train};

#[test]
fn training_is_deterministic_given_the_seed() {
    let mut cfg = RuntimeConfig::compact();
    (cfg.lidar.x_min, cfg.lidar.x_max, cfg.lidar.y_min, cfg.lidar.y_max) = (-12.0, 12.0, -12.0, 12.0);
    let recipe = Recipe { seeds: vec![liranet_tools::train::busy_seed(&cfg, 3.0, 4, 2)], config: cfg, seconds: 3.0, every: 4, steps: 3, batch: 2, lr: 1e-3, seed: 7, checkpoint_every: 10, trajectory: TrajectoryFormulation::Mtp, modes: 2, settings: Default::default(), network: Default::default(), keep_empty_frames: true, mirror_share: 0.5, world_size: 1, init: None };
    let base = std::env::temp_dir().join(format!("liranet-det-{}", std::process::id()));
    let run = |name: &str| {
        let dir = base.join(name);
        let _ = std::fs::remove_dir_all(&dir);
        let mut losses = Vec::new();
        let model = train(&recipe, &dir, &mut |_, p| losses.push(p.total), &mut |_| {}).unwrap();
        (std::fs::read(model).unwrap(), losses)
    };
    let (a, la) = run("a");
    let (b, lb) = run("b");
    assert_eq!(la, lb, "same losses step by step");
    // The files' JSON headers order their metadata freely; the tensors must be bit-identical.
    let (ta, tb) = (safetensors::SafeTensors::deserialize(&a).unwrap(), safetensors::SafeTensors::deserialize(&b).unwrap());
    let mut names = ta.names();
    names.sort();
    assert!(names.len() > 10);
    for n in names {
        assert!(ta.tensor(n).unwrap().data() == tb.tensor(n).unwrap().data(), "tensor {n} differs");
    }
    std::fs::remove_dir_all(&base).ok();
}
