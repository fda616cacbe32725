//! The host's log callback: `liranet_set_log_callback`, the level filter and the rate limit.

use std::ffi::{CString, c_char, c_void};
use std::time::Duration;

use crate::error::Error;
use crate::log::{self, Level};

use super::guard;
use super::status::liranet_status;

/// Log level: a call failed for a reason other than a refused sensor frame.
pub const LIRANET_LOG_ERROR: u32 = 1;
/// Log level: a sensor frame was refused (dropped, or out of order), arrived late (after a run
/// at or past its timestamp), or a run's inputs were degraded (`LIRANET_DEGRADED_*`).
pub const LIRANET_LOG_WARN: u32 = 2;
/// Log level: lifecycle events (context created or destroyed, model loaded, non-finite lidar
/// points skipped).
pub const LIRANET_LOG_INFO: u32 = 3;
/// Log level: per-run details (object count, stage timings).
pub const LIRANET_LOG_DEBUG: u32 = 4;
/// Messages of one kind let through per rate-limit window by default.
pub const LIRANET_LOG_DEFAULT_BURST: u32 = 10;
/// The default rate-limit window, milliseconds.
pub const LIRANET_LOG_DEFAULT_WINDOW_MS: u32 = 10_000;

/// A log callback: `level` is a `LIRANET_LOG_*` value, `message` a NUL-terminated UTF-8 string
/// valid only during the call (copy it to keep it), `user_data` what was passed to
/// `liranet_set_log_callback`. It runs on the thread that produced the message — any thread
/// that calls into liranet — so it may run on several threads at once and must be thread-safe.
/// liranet calls made from inside it log nothing (no recursion).
#[allow(non_camel_case_types)]
pub type liranet_log_callback = Option<unsafe extern "C" fn(user_data: *mut c_void, level: u32, message: *const c_char)>;

struct HostSink {
    cb: unsafe extern "C" fn(*mut c_void, u32, *const c_char),
    user_data: *mut c_void,
}

// SAFETY: the host promises (header contract) that the callback and its user_data may be used
// from any thread.
unsafe impl Send for HostSink {}
// SAFETY: as above.
unsafe impl Sync for HostSink {}

impl HostSink {
    fn call(&self, level: Level, msg: &str) {
        let c = CString::new(msg.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the host's callback with its own user_data; the string lives through the call.
        unsafe { (self.cb)(self.user_data, level as u32, c.as_ptr()) }
    }
}

/// Sets the process-wide log callback (one for all contexts), or with `callback` NULL removes
/// it. Default: none, so the library prints nothing. `user_data` is passed back unchanged and
/// must stay valid until the callback is replaced or removed. When this returns, no other
/// thread is still inside the previous callback (it waits for calls in flight to return; called
/// from inside a callback it does not wait), so the old `user_data` may then be freed. Resets
/// the rate-limit counters. Safe to call from any thread at any time.
///
/// What is logged (each message kind — one entry point and status, one flag set, … — at most
/// `LIRANET_LOG_DEFAULT_BURST` times per `LIRANET_LOG_DEFAULT_WINDOW_MS`, see
/// `liranet_set_log_rate_limit`; the next message after a window says how many were held back):
/// `LIRANET_LOG_WARN` for every refused push ("frame dropped", "frame out of order"), a lidar
/// sweep or radar frame at or before a reference time inputs were already built for ("late
/// frame"), and inputs or runs with `degraded` flags; `LIRANET_LOG_ERROR` for any other failed
/// call on a context; `LIRANET_LOG_INFO`, `LIRANET_LOG_DEBUG` as their constants say.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_set_log_callback(callback: liranet_log_callback, user_data: *mut c_void) -> liranet_status {
    guard(None, || {
        match callback {
            Some(cb) => {
                let sink = HostSink { cb, user_data };
                log::set_sink(Some(Box::new(move |level, msg| sink.call(level, msg))));
            }
            None => log::set_sink(None),
        }
        Ok(())
    })
}

/// Messages less severe than `level` (`LIRANET_LOG_ERROR` … `LIRANET_LOG_DEBUG`) are not passed
/// to the callback (nor formatted). Default `LIRANET_LOG_INFO`. Any other value answers
/// `LIRANET_STATUS_INVALID_ARGUMENT` and changes nothing. Process-wide; any thread.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_set_log_level(level: u32) -> liranet_status {
    guard(None, || {
        let l = Level::from_u32(level).ok_or_else(|| Error::InvalidArgument(format!("liranet_set_log_level: unknown level {level} (1 = error … 4 = debug)")))?;
        log::set_max_level(l);
        Ok(())
    })
}

/// Lets at most `max_per_window` messages of one kind through per `window_ms` milliseconds
/// (`max_per_window` 0: no limit); the first message of a kind after messages were held back
/// ends with "(N similar message(s) suppressed)". Default `LIRANET_LOG_DEFAULT_BURST` per
/// `LIRANET_LOG_DEFAULT_WINDOW_MS`. `window_ms` 0 with a limit answers
/// `LIRANET_STATUS_INVALID_ARGUMENT`. Resets the counters. Process-wide; any thread.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_set_log_rate_limit(max_per_window: u32, window_ms: u32) -> liranet_status {
    guard(None, || {
        if max_per_window != 0 && window_ms == 0 {
            return Err(Error::InvalidArgument("liranet_set_log_rate_limit: window_ms is 0".into()));
        }
        log::set_rate_limit(max_per_window, Duration::from_millis(window_ms as u64));
        Ok(())
    })
}

#[test]
fn defaults_match_the_log_module() {
    assert_eq!((LIRANET_LOG_DEFAULT_BURST, LIRANET_LOG_DEFAULT_WINDOW_MS), (log::DEFAULT_BURST, log::DEFAULT_WINDOW_MS));
    assert_eq!([LIRANET_LOG_ERROR, LIRANET_LOG_WARN, LIRANET_LOG_INFO, LIRANET_LOG_DEBUG], [Level::Error as u32, Level::Warn as u32, Level::Info as u32, Level::Debug as u32]);
}
