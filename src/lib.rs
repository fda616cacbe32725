//! # liranet
//!
//! LiRaNet (Shah et al., CoRL 2020): end-to-end detection and trajectory prediction from lidar,
//! radar and an HD map, as a Rust library with a stable C ABI.
//!
//! The runtime is one straight pipeline, one module per stage:
//! `ffi → pipeline → buffer → motion → features (lidar, radar graph, map) → model → decode`.
//! `config`, `error`, `geometry` and `sensors` are the shared vocabulary every stage may use.
//! Only `ffi` contains `unsafe`. See `docs/ARCHITECTURE.md`.
//!
//! Conventions: vehicle frame x forward, y left, z up; yaw counter-clockwise from x; metres,
//! seconds, radians; timestamps `i64` microseconds; poses vehicle → world.

#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod buffer;
pub mod config;
pub mod decode;
pub mod error;
pub mod features;
#[allow(unsafe_code)]
pub mod ffi;
pub mod geometry;
pub mod log;
pub mod model;
pub mod motion;
pub mod pipeline;
pub mod recording;
pub mod sensors;

pub use config::Config;
pub use error::{Error, Result};
pub use pipeline::{BevInputs, Pipeline};

/// The crate version (`CARGO_PKG_VERSION`), also `liranet_version()` in C.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
