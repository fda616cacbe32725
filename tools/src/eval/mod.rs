//! Evaluation (sanity level for issue 4; the paper's full protocol is issue 5): detections are
//! matched to labels by rotated IoU, AP by all-point interpolation of the precision–recall curve,
//! FDE at the horizon over true positives against a constant-velocity extrapolation of the same
//! detections (velocity from matching the previous run's detections).

pub mod metrics;
pub mod sanity;
