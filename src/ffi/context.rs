//! The context: create, destroy, error messages, effective config.

use std::collections::HashMap;
use std::ffi::{CStr, c_char};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Mutex};

use crate::config::Config;
use crate::error::Error;
use crate::pipeline::Pipeline;

use super::status::liranet_status;
use super::{copy_out, guard, non_null, with_context};

/// Opaque context handle. Create with `liranet_context_create`, release with
/// `liranet_context_destroy`. Thread-safe: any number of threads may call any function on one
/// context at the same time (pushes from sensor threads while another thread reads inputs).
#[allow(non_camel_case_types)]
pub struct liranet_context {
    _private: [u8; 0],
}

/// What a handle refers to.
#[derive(Debug)]
pub struct Context {
    /// The runtime.
    pub pipeline: Pipeline,
    last_error: Mutex<String>,
}

impl Context {
    pub(crate) fn set_error(&self, msg: &str) {
        *self.last_error.lock().unwrap_or_else(|e| e.into_inner()) = msg.to_string();
    }
    fn error(&self) -> String {
        self.last_error.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

static REGISTRY: LazyLock<Mutex<HashMap<usize, Arc<Context>>>> = LazyLock::new(|| Mutex::new(HashMap::new()));
/// Handle values are never reused, so a stale handle can never alias a newer context.
static NEXT_HANDLE: AtomicUsize = AtomicUsize::new(0x1000);

fn registry() -> std::sync::MutexGuard<'static, HashMap<usize, Arc<Context>>> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// Resolves a handle to its live context.
pub(crate) fn lookup(handle: *const liranet_context, what: &str) -> Result<Arc<Context>, Error> {
    non_null(handle, &format!("{what}: ctx"))?;
    registry().get(&(handle as usize)).cloned().ok_or_else(|| {
        Error::InvalidContext(format!("{what}: ctx {handle:p} is not a live context (destroyed or never created)"))
    })
}

/// Creates a context.
///
/// - `config_json`: a NUL-terminated JSON config (see docs/CONFIG.md), `{"preset":"compact"}`
///   or `{"preset":"nuscenes_paper"}`; NULL or "" selects the compact preset.
/// - `weights_path`: path to a model weights file, or NULL for a context without a model (inputs
///   only; `liranet_run` then answers `LIRANET_STATUS_NO_MODEL`).
/// - `out_ctx`: receives the new handle; set to NULL on failure.
///
/// The network runs on the config's `device`: `"cpu"` (default), `"gpu"` (wgpu's default
/// adapter; `LIRANET_STATUS_DEVICE_UNAVAILABLE` when there is none) or `"auto"` (a hardware GPU
/// when present, else the CPU). A weights file that does not match the config answers
/// `LIRANET_STATUS_WEIGHTS` with what differs.
///
/// On failure the message is available from `liranet_last_error()`.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_create(
    config_json: *const c_char,
    weights_path: *const c_char,
    out_ctx: *mut *mut liranet_context,
) -> liranet_status {
    guard(None, || {
        non_null(out_ctx, "liranet_context_create: out_ctx")?;
        // SAFETY: out_ctx is non-NULL and the caller promises it points to a writable pointer.
        unsafe { *out_ctx = std::ptr::null_mut() };
        let json = if config_json.is_null() {
            String::new()
        } else {
            // SAFETY: the caller promises a NUL-terminated string.
            unsafe { CStr::from_ptr(config_json) }
                .to_str()
                .map_err(|e| Error::ConfigParse(format!("config_json is not UTF-8: {e}")))?
                .to_string()
        };
        let cfg = Config::from_json(&json)?;
        let weights = if weights_path.is_null() {
            None
        } else {
            // SAFETY: the caller promises a NUL-terminated string.
            let p = unsafe { CStr::from_ptr(weights_path) }
                .to_str()
                .map_err(|e| Error::Weights(format!("weights_path is not UTF-8: {e}")))?;
            Some(std::path::PathBuf::from(p))
        };
        let pipeline = Pipeline::new(cfg)?;
        if let Some(p) = weights {
            pipeline.load_model(&p)?;
        }
        let ctx = Arc::new(Context { pipeline, last_error: Mutex::new(String::new()) });
        let id = NEXT_HANDLE.fetch_add(16, Ordering::Relaxed);
        let name = ctx.pipeline.config().name.clone();
        registry().insert(id, ctx);
        crate::log::info(("context", 0), || format!("context {id:#x} created (config {name:?})"));
        // SAFETY: checked non-NULL above.
        unsafe { *out_ctx = std::ptr::without_provenance_mut(id) };
        Ok(())
    })
}

/// Destroys a context. NULL is a no-op returning OK; a handle that is not live (already
/// destroyed) returns `LIRANET_STATUS_INVALID_CONTEXT`. Calls already running on other threads
/// finish safely; afterwards every call with this handle returns `LIRANET_STATUS_INVALID_CONTEXT`.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_destroy(ctx: *mut liranet_context) -> liranet_status {
    if ctx.is_null() {
        return liranet_status::LIRANET_STATUS_OK;
    }
    let s = guard(None, || {
        registry()
            .remove(&(ctx as usize))
            .map(|_| ())
            .ok_or_else(|| Error::InvalidContext(format!("liranet_context_destroy: ctx {ctx:p} is not a live context (destroyed twice?)")))
    });
    if s == liranet_status::LIRANET_STATUS_OK {
        crate::log::info(("context", 1), || format!("context {:#x} destroyed", ctx as usize));
    }
    super::log_failure("liranet_context_destroy", s)
}

/// Copies the context's last error message into `buf` (`capacity` bytes, NUL-terminated,
/// truncated to fit) and returns the message's full length in bytes. With `buf` NULL or
/// `capacity` 0 it only returns the length. Returns 0 for a handle that is not live.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_last_error(ctx: *const liranet_context, buf: *mut c_char, capacity: usize) -> usize {
    let r = std::panic::catch_unwind(|| match lookup(ctx, "liranet_context_last_error") {
        Ok(c) => copy_out(&c.error(), buf, capacity),
        Err(_) => copy_out("", buf, capacity),
    });
    r.unwrap_or(0)
}

/// Writes the context's effective config as JSON into `buf` (`capacity` bytes, NUL-terminated)
/// and its full length into `*out_len` (may be NULL). Returns `LIRANET_STATUS_BUFFER_TOO_SMALL`
/// (with `*out_len` set) when it does not fit.
#[unsafe(no_mangle)]
pub extern "C" fn liranet_context_get_config(
    ctx: *const liranet_context,
    buf: *mut c_char,
    capacity: usize,
    out_len: *mut usize,
) -> liranet_status {
    with_context(ctx, "liranet_context_get_config", |c| {
        let json = c.pipeline.config().to_json();
        if !out_len.is_null() {
            // SAFETY: non-NULL, caller promises writable.
            unsafe { *out_len = json.len() };
        }
        if buf.is_null() || capacity <= json.len() {
            return Err(Error::BufferTooSmall(format!("config needs {} bytes plus NUL, buffer has {capacity}", json.len())));
        }
        copy_out(&json, buf, capacity);
        Ok(())
    })
}
