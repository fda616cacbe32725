//! liranet tools: the scene simulator and the BEV renderer (training and evaluation to come).
//! Beside the runtime crate, which never imports this one.

pub mod eval;
pub mod render;
pub mod sim;
pub mod train;
