//! The weights loader on mutated safetensors files: `liranet::model::weights::load_bytes` for a
//! context with the compact config on the CPU (flex) device — the path `liranet_context_create`
//! takes with a weights file.
//!
//! Every failure must be an `Error::Weights` (`LIRANET_STATUS_WEIGHTS` at the C ABI) with a
//! message; a panic, an abort or another error kind is a crash. The seed corpus holds small,
//! valid weights files for the compact config (a narrow network, from `make-seeds`), which load.

#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use liranet::Config;
use liranet::config::DeviceKind;
use liranet::error::Error;
use liranet::model::device::device_for;
use liranet::model::weights::load_bytes;

fuzz_target!(|data: &[u8]| {
    static CFG: OnceLock<Config> = OnceLock::new();
    let cfg = CFG.get_or_init(Config::compact);
    let device = device_for(DeviceKind::Cpu).expect("the flex device");
    match load_bytes(data.to_vec(), "fuzz.safetensors", cfg, &device) {
        Ok((_net, net_cfg)) => {
            let want = liranet::model::network::LiRaNetConfig::for_runtime(cfg);
            assert_eq!((net_cfg.lidar_channels, net_cfg.map_channels, net_cfg.radar_sweeps, net_cfg.waypoints), (want.lidar_channels, want.map_channels, want.radar_sweeps, want.waypoints), "a loaded network must match the config's inputs");
        }
        Err(Error::Weights(m)) => assert!(!m.is_empty()),
        Err(e) => panic!("weights loader returned a non-weights error: {e:?}"),
    }
});
