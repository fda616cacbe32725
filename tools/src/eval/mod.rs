//! Evaluation: the sanity check of issue 4 and the paper's protocol (issue 5) — matching by
//! rotated IoU, AP by all-point interpolation of the precision–recall curve, ADE/FDE at fixed
//! recall (all and moving), minADE_k, Laplace calibration, the classical detect-track-predict
//! baseline, markdown tables and the Fig. 4 breakdown plots — with paired comparisons and
//! bootstrap intervals over scenes ([`stats`]) and the `--diagnostics` section
//! ([`diagnostics`]). Dependencies run one way: [`records`] ← [`baseline`] ← [`protocol`].

pub mod baseline;
pub mod calibration;
pub mod diagnostics;
pub mod metrics;
pub mod plots;
pub mod protocol;
pub mod records;
pub mod sanity;
pub mod stats;
pub mod tables;
