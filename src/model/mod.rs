//! Model stage (paper §3.2–3.4), burn modules: the radar spatio-temporal feature module (eq. 1
//! and the temporal MLP, evaluated on the associated slots only), the network (stems, inception
//! backbone, FPN, detection and trajectory headers), the rotated actor-centred ROI crop, the
//! batched network inputs, weights files, and the compute device; and [`native`], the dense
//! network's channels-last CPU path on the same weights (burn stays the reference, the training
//! and the GPU path).

pub mod device;
pub mod input;
pub mod native;
pub mod network;
pub mod radar;
pub mod roi;
pub mod weights;
