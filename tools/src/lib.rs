//! liranet tools: the scene simulator, training (single, MTP, MultiPath), the paper's evaluation
//! protocol and its ablations, and the BEV renderer.
//! Beside the runtime crate, which never imports this one.

pub mod data;
pub mod eval;
pub mod render;
pub mod sim;
pub mod train;
