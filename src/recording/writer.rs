//! The recorder: a file, a writer thread, and the ordering lock under which the pipeline appends
//! to its buffers and hands the recorder a copy of what it appended.
//!
//! A pushing thread only encodes its record (the copy) and sends it down a channel; framing,
//! checksumming and writing happen on the writer thread, which flushes whenever its queue runs
//! empty, so a killed process leaves at most the records still queued unwritten and the file a
//! valid prefix. The queue is bounded in bytes ([`MAX_QUEUED_BYTES`]): beyond it records are
//! dropped and a [`Record::Gap`] says so, rather than blocking a sensor thread or growing memory
//! without bound.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;

use super::format::{Header, Record, frame, preamble};
use crate::error::{Error, Result};

/// Most bytes of encoded records waiting for the writer thread before records are dropped.
pub const MAX_QUEUED_BYTES: usize = 512 << 20;

enum Msg {
    Body(Vec<u8>),
    Stop,
}

/// What a stopped recording wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Summary {
    /// Records written, header and end record included.
    pub records: u64,
    /// Bytes written.
    pub bytes: u64,
    /// Records dropped because the queue was full.
    pub dropped: u64,
}

struct Shared {
    queued: AtomicUsize,
    dropped: AtomicU64,
}

/// A recording in progress. Dropping it stops it (as [`Recorder::stop`], ignoring errors).
pub struct Recorder {
    path: PathBuf,
    tx: Sender<Msg>,
    /// The ordering lock; holds the next run number.
    order: Mutex<u64>,
    shared: Arc<Shared>,
    thread: Mutex<Option<JoinHandle<std::result::Result<Summary, String>>>>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder").field("path", &self.path).finish_non_exhaustive()
    }
}

/// Sends a record to the recorder it came from, if that recording is still running (a run's
/// result arrives after the run's snapshot; the recording may have stopped in between).
#[derive(Clone)]
pub struct Sink {
    tx: Sender<Msg>,
    shared: Arc<Shared>,
}

impl std::fmt::Debug for Sink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Sink")
    }
}

impl Sink {
    /// Queues a record (dropped, and counted for a gap record, when the queue is full).
    pub fn send(&self, r: &Record) {
        send(&self.tx, &self.shared, r.encode());
    }
}

fn send(tx: &Sender<Msg>, shared: &Shared, body: Vec<u8>) {
    let n = body.len();
    if shared.queued.load(Ordering::Relaxed) + n > MAX_QUEUED_BYTES {
        shared.dropped.fetch_add(1, Ordering::Relaxed);
        return;
    }
    let dropped = shared.dropped.swap(0, Ordering::Relaxed);
    if dropped > 0 {
        let gap = Record::Gap { dropped }.encode();
        shared.queued.fetch_add(gap.len(), Ordering::Relaxed);
        let _ = tx.send(Msg::Body(gap));
    }
    shared.queued.fetch_add(n, Ordering::Relaxed);
    // A closed channel means the writer stopped (after a write error): nothing to do.
    let _ = tx.send(Msg::Body(body));
}

fn write_body(w: &mut impl Write, body: &[u8]) -> std::io::Result<()> {
    let [len, crc] = frame(body);
    w.write_all(&len)?;
    w.write_all(body)?;
    w.write_all(&crc)
}

fn writer_loop(mut w: BufWriter<File>, rx: Receiver<Msg>, shared: Arc<Shared>, path: PathBuf) -> std::result::Result<Summary, String> {
    let mut s = Summary { records: 1, bytes: 0, dropped: 0 };
    let mut failed: Option<String> = None;
    let fail = |e: std::io::Error, s: &Summary| {
        let m = format!("recording {}: write failed after {} records: {e}", path.display(), s.records);
        crate::log::error(("recording", 0), || format!("{m}; the recording stops here, pushes and runs go on"));
        m
    };
    loop {
        let msg = match rx.try_recv() {
            Ok(m) => m,
            Err(TryRecvError::Empty) => {
                // Idle: make everything so far reach the file before waiting.
                if failed.is_none() {
                    if let Err(e) = w.flush() {
                        failed = Some(fail(e, &s));
                    }
                }
                match rx.recv() {
                    Ok(m) => m,
                    Err(_) => Msg::Stop,
                }
            }
            Err(TryRecvError::Disconnected) => Msg::Stop,
        };
        match msg {
            Msg::Body(b) => {
                shared.queued.fetch_sub(b.len(), Ordering::Relaxed);
                if failed.is_none() {
                    match write_body(&mut w, &b) {
                        Ok(()) => {
                            s.records += 1;
                            s.bytes += 8 + b.len() as u64;
                        }
                        Err(e) => failed = Some(fail(e, &s)),
                    }
                }
            }
            Msg::Stop => break,
        }
    }
    s.dropped = shared.dropped.load(Ordering::Relaxed);
    if let Some(m) = failed {
        return Err(m);
    }
    let end = Record::End { records: s.records }.encode();
    let r = write_body(&mut w, &end).and_then(|_| w.flush()).and_then(|_| w.get_ref().sync_data());
    r.map_err(|e| format!("recording {}: finishing the file failed: {e}", path.display()))?;
    s.records += 1;
    s.bytes += 8 + end.len() as u64;
    Ok(s)
}

impl Recorder {
    /// Creates (truncates) `path`, writes the preamble and the header and flushes them, and
    /// starts the writer thread.
    pub fn start(path: &Path, header: &Header) -> Result<Recorder> {
        let io = |e: std::io::Error| Error::Recording(format!("cannot create the recording {}: {e}", path.display()));
        let f = File::create(path).map_err(io)?;
        let mut w = BufWriter::with_capacity(1 << 20, f);
        w.write_all(&preamble()).map_err(io)?;
        let h = header.encode();
        write_body(&mut w, &h.0).and_then(|_| w.flush()).map_err(io)?;
        let (tx, rx) = mpsc::channel();
        let shared = Arc::new(Shared { queued: AtomicUsize::new(0), dropped: AtomicU64::new(0) });
        let (sh, p) = (shared.clone(), path.to_path_buf());
        let thread = std::thread::Builder::new()
            .name("liranet-recorder".into())
            .spawn(move || writer_loop(w, rx, sh, p))
            .map_err(|e| Error::Recording(format!("cannot start the recording thread: {e}")))?;
        Ok(Recorder { path: path.to_path_buf(), tx, order: Mutex::new(0), shared, thread: Mutex::new(Some(thread)) })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The ordering lock (and the next run number): held by a push from before it touches a
    /// buffer until its record is queued, and by a run while it takes its snapshot.
    pub fn order(&self) -> MutexGuard<'_, u64> {
        self.order.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Queues a record.
    pub fn send(&self, r: &Record) {
        send(&self.tx, &self.shared, r.encode());
    }

    /// Queues an encoded record body.
    pub(crate) fn send_body(&self, body: Vec<u8>) {
        send(&self.tx, &self.shared, body);
    }

    /// A handle for sending a later record (a run's result).
    pub fn sink(&self) -> Sink {
        Sink { tx: self.tx.clone(), shared: self.shared.clone() }
    }

    /// Writes everything queued, the end record, flushes and syncs the file. Idempotent: a
    /// second call answers the first one's summary-less `Ok`.
    pub fn stop(&self) -> Result<Option<Summary>> {
        let Some(t) = self.thread.lock().unwrap_or_else(|e| e.into_inner()).take() else { return Ok(None) };
        let _ = self.tx.send(Msg::Stop);
        match t.join() {
            Ok(Ok(s)) => Ok(Some(s)),
            Ok(Err(m)) => Err(Error::Recording(m)),
            Err(_) => Err(Error::Recording(format!("recording {}: the writer thread panicked", self.path.display()))),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        let _ = self.stop();
    }
}
