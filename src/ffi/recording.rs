//! The flight recorder: `liranet_context_start_recording`, `liranet_context_stop_recording`.

use std::ffi::{CStr, c_char};

use crate::error::Error;

use super::context::liranet_context;
use super::status::liranet_status;
use super::{non_null, with_context};

/// Starts recording everything the context is given to the file at `path` (created, or
/// truncated if it exists): a header (library version, the context's config, the weights file's
/// path and SHA-256), the state the context already holds, then every successful push (pose,
/// lidar, radar, map) and every `liranet_compute_inputs` / `liranet_run` call with its reference
/// time and each run's result, until `liranet_context_stop_recording` or
/// `liranet_context_destroy`. `liranet replay --recording FILE` re-runs it bit for bit on the
/// same weights and device. Format: docs/RECORDING.md.
///
/// - `path`: NUL-terminated UTF-8; copied, the caller keeps ownership.
/// - Threading: any thread. It waits for pushes and runs in flight to reach a consistent point;
///   afterwards a push blocks its thread only while its data is copied (a writer thread does the
///   file I/O). Records go through a fixed ring of `recording.queue_mib` MiB (config; default
///   32), allocated when the recording starts; when it is full (a disk slower than the sensors),
///   records are dropped (a gap record says how many) rather than blocking a sensor thread.
/// - A failure while writing (disk full) stops the recording but never a push or a run; it is
///   logged and reported by `liranet_context_stop_recording`.
/// - Errors: `LIRANET_STATUS_RECORDING` when the context is already recording or the file cannot
///   be created (the message names the path and the reason); `LIRANET_STATUS_NULL_POINTER`,
///   `LIRANET_STATUS_INVALID_ARGUMENT` (path not UTF-8 or empty).
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_start_recording(ctx: *mut liranet_context, path: *const c_char) -> liranet_status {
    with_context(ctx, "liranet_context_start_recording", |c| {
        non_null(path, "liranet_context_start_recording: path")?;
        // SAFETY: non-NULL; the caller promises a NUL-terminated string.
        let p = unsafe { CStr::from_ptr(path) }
            .to_str()
            .map_err(|e| Error::InvalidArgument(format!("liranet_context_start_recording: path is not UTF-8: {e}")))?;
        if p.is_empty() {
            return Err(Error::InvalidArgument("liranet_context_start_recording: path is empty".into()));
        }
        c.pipeline.start_recording(std::path::Path::new(p))
    })
}

/// Stops the context's recording: waits for pushes in flight, writes every queued record and
/// the end record, and syncs the file; then returns. OK (a no-op) when the context is not
/// recording. `LIRANET_STATUS_RECORDING` when writing failed (the file holds every record before
/// the failure; the message says how many). Any thread. `liranet_context_destroy` stops a
/// recording the same way.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_stop_recording(ctx: *mut liranet_context) -> liranet_status {
    with_context(ctx, "liranet_context_stop_recording", |c| c.pipeline.stop_recording().map(|_| ()))
}
