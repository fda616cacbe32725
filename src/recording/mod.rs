//! The flight recorder: everything a context was given, in the order it changed the buffers,
//! written to one file that replays bit for bit (`liranet replay`).
//!
//! Beside the pipeline, not a stage of it: the pipeline owns at most one [`Recorder`] and hands
//! it a copy of every successful push and every run; this module knows the buffers' and the
//! decoder's types (to encode them) and nothing above them. The format is in [`format`] and
//! `docs/RECORDING.md`.

pub mod format;
mod writer;

pub use format::{Contents, Header, ModeView, ObjectView, Reader, WaypointView, Record, ResultView, Stop, decode_result, encode_result, read};
pub use writer::{Recorder, Sink, Summary};
