//! Training (issue 4): losses of paper §3.5, targets, the step, MultiPath anchors, and the
//! checkpointed run.

pub mod ablation;
pub mod anchors;
pub mod losses;
pub mod run;
pub mod store;
pub mod targets;
pub mod trainer;
