//! The C ABI. The only module with `unsafe`: it turns C pointers into Rust references and slices
//! after NULL and size checks, and wraps every entry point in a panic boundary.
//!
//! One file per exported type family (after rustls-ffi): [`status`] (status codes, messages,
//! version), [`context`] (create / destroy / errors / config), [`push`] (sensor streams and the
//! map), [`inputs`] (the BEV tensors for a reference time), [`run`] (inference and results),
//! [`log`] (the host's log callback), [`recording`] (the flight recorder).
//!
//! Handles: `liranet_context*` values are opaque ids looked up in a registry, never dereferenced,
//! so a destroyed or forged handle is detected and answered with `LIRANET_STATUS_INVALID_CONTEXT`
//! instead of undefined behaviour; a call in flight keeps its context alive while another thread
//! destroys it.

pub mod context;
pub mod inputs;
pub mod log;
pub mod push;
pub mod recording;
pub mod run;
pub mod status;

use std::cell::RefCell;
use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use crate::error::Error;

pub use context::Context;
pub use status::liranet_status;

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// Records `msg` as this thread's last error.
pub(crate) fn set_thread_error(msg: &str) {
    LAST_ERROR.with(|e| *e.borrow_mut() = to_cstring(msg));
}

/// A pointer to this thread's last error message (valid until the next failing call on this thread).
pub(crate) fn thread_error_ptr() -> *const std::ffi::c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Runs `f` inside the panic boundary; maps its error (or a caught panic) to a status and records
/// the message for the thread and, when known, for the context.
pub(crate) fn guard<F>(ctx: Option<&Arc<Context>>, f: F) -> liranet_status
where
    F: FnOnce() -> Result<(), Error>,
{
    let r = catch_unwind(AssertUnwindSafe(f));
    let err = match r {
        Ok(Ok(())) => return liranet_status::LIRANET_STATUS_OK,
        Ok(Err(e)) => e,
        Err(p) => Error::Internal(format!("panic caught at the C boundary: {}", panic_message(p.as_ref()))),
    };
    let msg = err.to_string();
    set_thread_error(&msg);
    if let Some(c) = ctx {
        c.set_error(&msg);
    }
    status::from_error(&err)
}

/// Runs an entry point that first needs a context: resolves the handle, then runs `f` in the
/// panic boundary with the context's error slot. A failure is logged (see [`log_failure`]).
pub(crate) fn with_context<F>(handle: *const context::liranet_context, what: &'static str, f: F) -> liranet_status
where
    F: FnOnce(&Arc<Context>) -> Result<(), Error>,
{
    let ctx = match catch_unwind(|| context::lookup(handle, what)) {
        Ok(Ok(c)) => c,
        Ok(Err(e)) => return log_failure(what, guard(None, || Err(e))),
        Err(_) => return log_failure(what, guard(None, || Err(Error::Internal("panic while resolving the context handle".into())))),
    };
    log_failure(what, guard(Some(&ctx), || f(&ctx)))
}

/// Logs a failed entry point (rate-limited per entry point and status): a refused sensor frame
/// is a warning — "out of order" for a non-monotonic or duplicate timestamp, "dropped"
/// otherwise — and any other failure an error. Returns `status`.
pub(crate) fn log_failure(what: &'static str, status: liranet_status) -> liranet_status {
    use crate::log::{Level, emit};
    use liranet_status::*;
    if status == LIRANET_STATUS_OK {
        return status;
    }
    let push = what.starts_with("liranet_push_");
    let order = matches!(status, LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP | LIRANET_STATUS_DUPLICATE_TIMESTAMP);
    let (level, class) = match (push, order) {
        (true, true) => (Level::Warn, "frame out of order, dropped"),
        (true, false) => (Level::Warn, "frame dropped"),
        _ => (Level::Error, "failed"),
    };
    emit(level, (what, status as u64), || {
        let msg = LAST_ERROR.with(|e| e.borrow().to_string_lossy().into_owned());
        format!("{what}: {class} ({}): {msg}", status::status_name(status))
    });
    status
}

/// NULL check for a pointer argument.
pub(crate) fn non_null<T>(p: *const T, name: &str) -> Result<(), Error> {
    if p.is_null() { Err(Error::NullPointer(format!("{name} is NULL"))) } else { Ok(()) }
}

/// Copies `s` into a caller buffer of `cap` bytes, NUL-terminated and truncated to fit; returns
/// the full length of `s` (without the NUL).
pub(crate) fn copy_out(s: &str, buf: *mut std::ffi::c_char, cap: usize) -> usize {
    let bytes = s.as_bytes();
    if !buf.is_null() && cap > 0 {
        let n = bytes.len().min(cap - 1);
        // SAFETY: the caller promises `buf` points to `cap` writable bytes; we write n + 1 ≤ cap.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, n);
            *buf.add(n) = 0;
        }
    }
    bytes.len()
}

#[cfg(test)]
mod header_check;
