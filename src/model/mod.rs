//! Model stage (paper §3.2–3.4), burn modules. So far: the radar spatio-temporal feature module
//! (eq. 1 and the temporal MLP) and the rotated actor-centred ROI crop; the lidar and map stems,
//! backbone, and heads arrive with issue 4.

pub mod input;
pub mod network;
pub mod radar;
pub mod roi;
pub mod weights;
