//! Training (issue 4): the losses of paper §3.5 so far; the loop, schedule and checkpoints come
//! with the network.

pub mod losses;
pub mod run;
pub mod store;
pub mod targets;
pub mod trainer;
