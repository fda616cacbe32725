//! Log messages for the host: one process-wide sink (the C ABI's `liranet_set_log_callback`),
//! a level filter, and a rate limit per message kind so that a broken sensor cannot flood the
//! host's logger. Default: no sink, so no output and (almost) no cost — a message is only
//! formatted when a sink is set and its level passes the filter.
//!
//! Shared vocabulary: any stage may log. The sink runs on the thread that produced the message,
//! so it may be called from several threads at once; a message produced while the sink runs on
//! the same thread (the sink calling back into the library) is dropped, never recursed into.

use std::cell::Cell;
use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::{Arc, LazyLock, Mutex, RwLock};
use std::time::{Duration, Instant};

/// Severity, most severe first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Level {
    /// A call failed for a reason other than a bad sensor frame.
    Error = 1,
    /// A frame was refused (dropped, out of order), arrived late, or a run was degraded.
    Warn = 2,
    /// Lifecycle events (context created or destroyed, model loaded, points skipped).
    Info = 3,
    /// Per-run details (timings).
    Debug = 4,
}

impl Level {
    /// The level for its number (1 = error … 4 = debug).
    pub fn from_u32(v: u32) -> Option<Level> {
        match v {
            1 => Some(Level::Error),
            2 => Some(Level::Warn),
            3 => Some(Level::Info),
            4 => Some(Level::Debug),
            _ => None,
        }
    }
}

/// A log sink: receives the level and the message (with a "(N similar messages suppressed)"
/// suffix when the rate limit held some back).
pub type Sink = dyn Fn(Level, &str) + Send + Sync;

/// Messages of one kind let through per window by default.
pub const DEFAULT_BURST: u32 = 10;
/// The rate-limit window by default, milliseconds.
pub const DEFAULT_WINDOW_MS: u32 = 10_000;

/// What identifies a message kind for the rate limit: a static name and a discriminator (a
/// status code, a flag set, a sensor kind).
pub type Kind = (&'static str, u64);

struct KindState {
    window_start: Instant,
    sent: u32,
    suppressed: u64,
}

struct Limiter {
    burst: u32,
    window: Duration,
    kinds: HashMap<Kind, KindState>,
}

static SINK: RwLock<Option<Arc<Box<Sink>>>> = RwLock::new(None);
static ACTIVE: AtomicBool = AtomicBool::new(false);
static MAX_LEVEL: AtomicU8 = AtomicU8::new(Level::Info as u8);
static LIMITER: LazyLock<Mutex<Limiter>> = LazyLock::new(|| {
    Mutex::new(Limiter { burst: DEFAULT_BURST, window: Duration::from_millis(DEFAULT_WINDOW_MS as u64), kinds: HashMap::new() })
});

thread_local! {
    static IN_SINK: Cell<bool> = const { Cell::new(false) };
}

fn limiter() -> std::sync::MutexGuard<'static, Limiter> {
    LIMITER.lock().unwrap_or_else(|e| e.into_inner())
}

/// Sets (or with `None` removes) the sink. When it returns, no other thread is still inside the
/// previous sink (it waits for calls in flight), unless it is called from inside a sink. Resets
/// the rate-limit counters.
pub fn set_sink(sink: Option<Box<Sink>>) {
    let new = sink.map(Arc::new);
    let active = new.is_some();
    let old = {
        let mut g = SINK.write().unwrap_or_else(|e| e.into_inner());
        ACTIVE.store(active, Ordering::SeqCst);
        std::mem::replace(&mut *g, new)
    };
    limiter().kinds.clear();
    if let Some(old) = old {
        if !IN_SINK.with(|f| f.get()) {
            // Emitters clone the Arc under the read lock and drop it after the call; no new clone
            // of `old` can be taken now, so the count falls to 1 once the calls in flight return.
            while Arc::strong_count(&old) > 1 {
                std::thread::yield_now();
            }
        }
    }
}

/// Messages above `level` (less severe) are not emitted. Default: `Info`.
pub fn set_max_level(level: Level) {
    MAX_LEVEL.store(level as u8, Ordering::SeqCst);
}

/// At most `burst` messages of one kind per `window` (`burst` 0: no limit). Resets the counters.
pub fn set_rate_limit(burst: u32, window: Duration) {
    let mut l = limiter();
    l.burst = burst;
    l.window = window;
    l.kinds.clear();
}

/// True when a message at `level` would reach a sink (before the rate limit).
pub fn enabled(level: Level) -> bool {
    ACTIVE.load(Ordering::Relaxed) && level as u8 <= MAX_LEVEL.load(Ordering::Relaxed)
}

/// Emits the message `msg()` at `level` under the rate limit of `kind`. `msg` is only called
/// when the message goes out.
pub fn emit(level: Level, kind: Kind, msg: impl FnOnce() -> String) {
    if !enabled(level) || IN_SINK.with(|f| f.get()) {
        return;
    }
    let suppressed = {
        let mut l = limiter();
        let (burst, window) = (l.burst, l.window);
        let now = Instant::now();
        let st = l.kinds.entry(kind).or_insert(KindState { window_start: now, sent: 0, suppressed: 0 });
        if now.duration_since(st.window_start) >= window {
            st.window_start = now;
            st.sent = 0;
        }
        if burst != 0 && st.sent >= burst {
            st.suppressed += 1;
            return;
        }
        st.sent += 1;
        std::mem::take(&mut st.suppressed)
    };
    let Some(sink) = SINK.read().unwrap_or_else(|e| e.into_inner()).clone() else {
        return;
    };
    let mut text = msg();
    if suppressed > 0 {
        text.push_str(&format!(" ({suppressed} similar message(s) suppressed)"));
    }
    IN_SINK.with(|f| f.set(true));
    let _ = catch_unwind(AssertUnwindSafe(|| sink(level, &text)));
    IN_SINK.with(|f| f.set(false));
}

/// `emit` at `Error`.
pub fn error(kind: Kind, msg: impl FnOnce() -> String) {
    emit(Level::Error, kind, msg)
}

/// `emit` at `Warn`.
pub fn warn(kind: Kind, msg: impl FnOnce() -> String) {
    emit(Level::Warn, kind, msg)
}

/// `emit` at `Info`.
pub fn info(kind: Kind, msg: impl FnOnce() -> String) {
    emit(Level::Info, kind, msg)
}

/// `emit` at `Debug`.
pub fn debug(kind: Kind, msg: impl FnOnce() -> String) {
    emit(Level::Debug, kind, msg)
}

/// Serialises the tests (in this crate and its integration tests) that change the process-wide
/// sink.
#[doc(hidden)]
pub fn test_lock() -> std::sync::MutexGuard<'static, ()> {
    static L: Mutex<()> = Mutex::new(());
    L.lock().unwrap_or_else(|e| e.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect() -> (Arc<Mutex<Vec<(Level, String)>>>, Box<Sink>) {
        let got = Arc::new(Mutex::new(Vec::new()));
        let g = got.clone();
        (got, Box::new(move |l, m| g.lock().unwrap().push((l, m.to_string()))))
    }

    #[test]
    fn levels_filter_and_rate_limit_per_kind() {
        let _l = test_lock();
        let (got, sink) = collect();
        set_sink(Some(sink));
        set_max_level(Level::Warn);
        set_rate_limit(3, Duration::from_millis(300));
        emit(Level::Debug, ("t", 0), || "debug".into());
        emit(Level::Info, ("t", 0), || "info".into());
        emit(Level::Error, ("t", 0), || "error".into());
        for i in 0..10 {
            warn(("t", 1), || format!("w{i}"));
        }
        warn(("t", 2), || "other kind".into());
        {
            let g = got.lock().unwrap();
            let texts: Vec<&str> = g.iter().map(|(_, m)| m.as_str()).collect();
            assert_eq!(texts, vec!["error", "w0", "w1", "w2", "other kind"]);
            assert_eq!(g[0].0, Level::Error);
            assert_eq!(g[1].0, Level::Warn);
        }
        std::thread::sleep(Duration::from_millis(350));
        warn(("t", 1), || "after".into());
        assert_eq!(got.lock().unwrap().last().unwrap().1, "after (7 similar message(s) suppressed)");
        set_sink(None);
        warn(("t", 3), || "nobody listens".into());
        assert_eq!(got.lock().unwrap().len(), 6);
        set_max_level(Level::Info);
        set_rate_limit(DEFAULT_BURST, Duration::from_millis(DEFAULT_WINDOW_MS as u64));
    }
}
