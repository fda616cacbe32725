//! The recorder: a file, a writer thread, a fixed-size byte ring between them, and the ordering
//! lock under which the pipeline appends to its buffers and hands the recorder a copy of what it
//! appended.
//!
//! A pushing thread encodes its record, checksums it and copies the framed bytes into the ring
//! (a fixed number of blocks of [`BLOCK_BYTES`], allocated and touched when the recording starts,
//! `recording.queue_mib` of the config); the writer thread writes whole blocks to the file and
//! hands them back. Nothing is allocated for the queue after the start, so the recording's memory
//! does not depend on how far the writer falls behind. The writer takes a partly filled block
//! whenever it has nothing else to write, so the file follows the pushes closely and a killed
//! process leaves at most the ring's contents unwritten and the file a valid prefix. When the
//! ring is full, records are dropped rather than blocking a sensor thread, and a
//! [`Record::Gap`] says how many before the next record that fits.

use std::collections::VecDeque;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;

use super::format::{Header, Record, frame, preamble, recycle};
use crate::error::{Error, Result};

/// Size of one block of the ring, bytes.
pub(crate) const BLOCK_BYTES: usize = 1 << 20;

/// What a stopped recording wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Summary {
    /// Records written, header and end record included.
    pub records: u64,
    /// Bytes written after the preamble (each record's 8 framing bytes included).
    pub bytes: u64,
    /// Records dropped because the ring was full.
    pub dropped: u64,
}

/// The ring: blocks that are free, the one being filled, and the filled ones waiting for the
/// writer. Every block is allocated at the start with capacity [`BLOCK_BYTES`] and only ever
/// moved between these lists, never grown.
struct Ring {
    free: Vec<Vec<u8>>,
    open: Vec<u8>,
    sealed: VecDeque<Vec<u8>>,
    /// Blocks in all (fixed).
    blocks: usize,
    /// Records dropped since the last gap record.
    pending_gap: u64,
    /// Records accepted (framed into the ring), the header's included.
    records: u64,
    bytes: u64,
    dropped: u64,
    /// No more records are accepted; the writer drains the ring and stops.
    stop: bool,
    /// The writer thread has ended (stopped or panicked): nothing will make space again.
    writer_gone: bool,
}

impl Ring {
    /// Bytes that can be framed into the ring now.
    fn room(&self) -> usize {
        (BLOCK_BYTES - self.open.len()) + self.free.len() * BLOCK_BYTES
    }

    /// Appends `bytes`, sealing full blocks; the caller has checked the room.
    fn put(&mut self, mut bytes: &[u8]) {
        while !bytes.is_empty() {
            if self.open.len() == BLOCK_BYTES {
                let next = self.free.pop().expect("room checked before put");
                let full = std::mem::replace(&mut self.open, next);
                self.sealed.push_back(full);
            }
            let n = bytes.len().min(BLOCK_BYTES - self.open.len());
            self.open.extend_from_slice(&bytes[..n]);
            bytes = &bytes[n..];
        }
    }

    fn put_framed(&mut self, body: &[u8], [len, crc]: &[[u8; 4]; 2]) {
        self.put(len);
        self.put(body);
        self.put(crc);
        self.records += 1;
        self.bytes += 8 + body.len() as u64;
    }
}

struct Shared {
    ring: Mutex<Ring>,
    /// Signalled when there is something for the writer (or it should stop).
    work: Condvar,
    /// Signalled when the writer hands a block back.
    space: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Ring> {
        self.ring.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Frames `body` into the ring, or drops it (counted for the next gap record) when it does
    /// not fit. Never waits for the writer.
    fn send(&self, body: &[u8]) {
        let f = frame(body);
        let mut r = self.lock();
        if r.stop {
            return;
        }
        let need = 8 + body.len();
        let gap = (r.pending_gap > 0).then(|| Record::Gap { dropped: r.pending_gap }.encode());
        let gap_need = gap.as_ref().map_or(0, |g| 8 + g.len());
        if need + gap_need > r.room() {
            r.pending_gap += 1;
            r.dropped += 1;
            return;
        }
        if let Some(g) = gap {
            r.put_framed(&g, &frame(&g));
            r.pending_gap = 0;
        }
        r.put_framed(body, &f);
        drop(r);
        self.work.notify_one();
    }

    /// Frames `body` into the ring, waiting for the writer to make room, block by block (a record
    /// larger than the whole ring goes through in pieces). Only for the state copied when a
    /// recording starts, while nothing else can send: the pieces of one record must not
    /// interleave with another's. Returns false when the writer has gone (the record is lost).
    fn send_waiting(&self, body: &[u8]) -> bool {
        let [len, crc] = frame(body);
        let mut r = self.lock();
        for part in [&len[..], body, &crc[..]] {
            let mut rest = part;
            while !rest.is_empty() {
                while r.room() == 0 {
                    if r.writer_gone {
                        return false;
                    }
                    r = self.space.wait(r).unwrap_or_else(|e| e.into_inner());
                }
                let n = rest.len().min(r.room());
                r.put(&rest[..n]);
                rest = &rest[n..];
                self.work.notify_one();
            }
        }
        r.records += 1;
        r.bytes += 8 + body.len() as u64;
        true
    }
}

/// Marks the writer gone however its thread ends, so that a waiting sender never hangs.
struct Gone(Arc<Shared>);

impl Drop for Gone {
    fn drop(&mut self) {
        self.0.lock().writer_gone = true;
        self.0.space.notify_all();
    }
}

/// A recording in progress. Dropping it stops it (as [`Recorder::stop`], ignoring errors).
pub struct Recorder {
    path: PathBuf,
    /// The ordering lock; holds the next run number.
    order: Mutex<u64>,
    shared: Arc<Shared>,
    thread: Mutex<Option<JoinHandle<std::result::Result<(), String>>>>,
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
    shared: Arc<Shared>,
}

impl std::fmt::Debug for Sink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Sink")
    }
}

impl Sink {
    /// Queues a record (dropped, and counted for a gap record, when the ring is full).
    pub fn send(&self, r: &Record) {
        let b = r.encode();
        self.shared.send(&b);
        recycle(b);
    }
}

fn writer_loop(mut f: File, shared: Arc<Shared>, path: PathBuf) -> std::result::Result<(), String> {
    let _gone = Gone(shared.clone());
    let mut failed: Option<String> = None;
    loop {
        let block = {
            let mut r = shared.lock();
            loop {
                if let Some(b) = r.sealed.pop_front() {
                    break Some(b);
                }
                if !r.open.is_empty() {
                    // Nothing full to write: take the partly filled block, so that the file keeps
                    // up with the pushes. A free block exists: all others are free but this one.
                    let next = r.free.pop().expect("the writer holds no block while looking for one");
                    break Some(std::mem::replace(&mut r.open, next));
                }
                if r.stop {
                    break None;
                }
                r = shared.work.wait(r).unwrap_or_else(|e| e.into_inner());
            }
        };
        let Some(mut b) = block else { break };
        if failed.is_none() {
            if let Err(e) = f.write_all(&b) {
                let m = format!("recording {}: write failed: {e}", path.display());
                crate::log::error(("recording", 0), || format!("{m}; the recording stops here, pushes and runs go on"));
                failed = Some(m);
            }
        }
        b.clear();
        shared.lock().free.push(b);
        shared.space.notify_all();
    }
    if let Some(m) = failed {
        return Err(m);
    }
    let (records, dropped) = {
        let r = shared.lock();
        (r.records, r.pending_gap)
    };
    // Records dropped since the last gap record get one here, then the end record, which counts
    // the records before it (the header's included).
    let mut tail = Vec::new();
    let mut bodies = Vec::new();
    if dropped > 0 {
        bodies.push(Record::Gap { dropped }.encode());
    }
    bodies.push(Record::End { records: records + u64::from(dropped > 0) }.encode());
    for body in &bodies {
        let [len, crc] = frame(body);
        tail.extend_from_slice(&len);
        tail.extend_from_slice(body);
        tail.extend_from_slice(&crc);
        let mut r = shared.lock();
        r.records += 1;
        r.bytes += 8 + body.len() as u64;
    }
    f.write_all(&tail).and_then(|_| f.sync_data()).map_err(|e| format!("recording {}: finishing the file failed: {e}", path.display()))
}

impl Recorder {
    /// Creates (truncates) `path`, writes the preamble and the header, sets up the ring
    /// (`queue_mib` MiB, at least two blocks: the blocks of `spare`, a previous recording's
    /// [`Recorder::into_blocks`], first, then new ones, allocated and touched now) and starts the
    /// writer thread.
    pub fn start(path: &Path, header: &Header, queue_mib: usize, mut spare: Vec<Vec<u8>>) -> Result<Recorder> {
        let io = |e: std::io::Error| Error::Recording(format!("cannot create the recording {}: {e}", path.display()));
        let mut f = File::create(path).map_err(io)?;
        let h = header.encode();
        let [len, crc] = frame(&h.0);
        let mut head = preamble();
        head.extend_from_slice(&len);
        head.extend_from_slice(&h.0);
        head.extend_from_slice(&crc);
        f.write_all(&head).map_err(io)?;
        let blocks = (queue_mib * (1 << 20) / BLOCK_BYTES).max(2);
        spare.retain(|b| b.capacity() == BLOCK_BYTES);
        spare.truncate(blocks);
        let mut block = || match spare.pop() {
            Some(mut b) => {
                b.clear();
                b
            }
            None => {
                // Touched now (written), so that the ring's pages are resident from the start.
                let mut b = vec![0u8; BLOCK_BYTES];
                b.fill(1);
                b.clear();
                b
            }
        };
        let open = block();
        let ring = Ring {
            free: (1..blocks).map(|_| block()).collect(),
            open,
            sealed: VecDeque::with_capacity(blocks),
            blocks,
            pending_gap: 0,
            records: 1,
            bytes: 8 + h.0.len() as u64,
            dropped: 0,
            stop: false,
            writer_gone: false,
        };
        let shared = Arc::new(Shared { ring: Mutex::new(ring), work: Condvar::new(), space: Condvar::new() });
        let (sh, p) = (shared.clone(), path.to_path_buf());
        let thread = std::thread::Builder::new()
            .name("liranet-recorder".into())
            .spawn(move || writer_loop(f, sh, p))
            .map_err(|e| Error::Recording(format!("cannot start the recording thread: {e}")))?;
        Ok(Recorder { path: path.to_path_buf(), order: Mutex::new(0), shared, thread: Mutex::new(Some(thread)) })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The ring's size, bytes.
    pub fn queue_bytes(&self) -> usize {
        self.shared.lock().blocks * BLOCK_BYTES
    }

    /// The ordering lock (and the next run number): held by a push from before it touches a
    /// buffer until its record is queued, and by a run while it takes its snapshot.
    pub fn order(&self) -> MutexGuard<'_, u64> {
        self.order.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Queues a record (dropped when the ring is full).
    pub fn send(&self, r: &Record) {
        let b = r.encode();
        self.shared.send(&b);
        recycle(b);
    }

    /// Queues an encoded record body (dropped when the ring is full); its buffer goes back to
    /// this thread's encoding scratch.
    pub(crate) fn send_body(&self, body: Vec<u8>) {
        self.shared.send(&body);
        recycle(body);
    }

    /// Queues a record of the starting state, waiting for room (never dropped; see
    /// [`Shared::send_waiting`]): only while nothing else can send to this recorder.
    /// When the writer thread has gone, the record is lost; the writer logged why and
    /// [`Recorder::stop`] reports it.
    pub(crate) fn send_state(&self, body: Vec<u8>) {
        let _ = self.shared.send_waiting(&body);
        recycle(body);
    }

    /// The ring's blocks, once stopped, for the next recording to reuse (so that rotating
    /// recordings allocates nothing: blocks freed and allocated again would let other allocations
    /// take their place in between and the heap grow). Empty while still recording.
    pub fn into_blocks(self) -> Vec<Vec<u8>> {
        if self.thread.lock().unwrap_or_else(|e| e.into_inner()).is_some() {
            return Vec::new();
        }
        let mut r = self.shared.lock();
        let mut v: Vec<Vec<u8>> = std::mem::take(&mut r.free);
        v.extend(r.sealed.drain(..));
        v.push(std::mem::take(&mut r.open));
        v.retain(|b| b.capacity() == BLOCK_BYTES);
        v
    }

    /// A handle for sending a later record (a run's result).
    pub fn sink(&self) -> Sink {
        Sink { shared: self.shared.clone() }
    }

    /// Writes everything queued, a gap record for records dropped since the last one, the end
    /// record, and syncs the file. Idempotent: a second call answers `Ok(None)`.
    pub fn stop(&self) -> Result<Option<Summary>> {
        let Some(t) = self.thread.lock().unwrap_or_else(|e| e.into_inner()).take() else { return Ok(None) };
        self.shared.lock().stop = true;
        self.shared.work.notify_all();
        let joined = t.join();
        let r = self.shared.lock();
        let s = Summary { records: r.records, bytes: r.bytes, dropped: r.dropped };
        match joined {
            Ok(Ok(())) => Ok(Some(s)),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recording::format::{Stop, read};

    fn header() -> Header {
        Header { library_version: "t".into(), config_json: "{}".into(), weights_path: String::new(), weights_sha256: String::new(), started_unix_us: 0 }
    }

    fn tmp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("liranet-writer-{}-{name}", std::process::id()))
    }

    /// A record of about `4 n` bytes whose contents say which it is (a one-row map raster).
    fn result(seq: u64, n: usize) -> Record {
        Record::Map(crate::sensors::MapRaster {
            width: n.max(1),
            height: 1,
            channels: 1,
            meters_per_pixel: 0.5,
            pose: crate::geometry::Pose::identity(),
            data: (0..n.max(1)).map(|i| (seq * 100_000 + i as u64) as f32).collect(),
        })
    }

    /// The `seq` a record of [`result`] was made with, checking its contents.
    fn seq_of(r: &Record) -> u64 {
        let Record::Map(m) = r else { panic!("not a test record") };
        let seq = (m.data[0] as u64) / 100_000;
        for (i, v) in m.data.iter().enumerate() {
            assert_eq!(*v, (seq * 100_000 + i as u64) as f32, "record {seq} damaged at {i}");
        }
        seq
    }

    fn encoded(c: &[(u64, Record)]) -> Vec<Vec<u8>> {
        c.iter().map(|(_, r)| r.encode()).collect()
    }

    /// Records of many sizes (some several blocks long) come back whole and in order, the end
    /// record counts them, and the summary's byte count is the file's size after the preamble.
    #[test]
    fn records_cross_blocks_in_order() {
        let p = tmp("order");
        let r = Recorder::start(&p, &header(), 8, Vec::new()).unwrap();
        assert_eq!(r.queue_bytes(), 8 * BLOCK_BYTES);
        let mut sent = Vec::new();
        for i in 0..60u64 {
            let n = match i % 5 {
                0 => 3,
                1 => BLOCK_BYTES / 4 - 9,
                2 => BLOCK_BYTES / 12,
                3 => BLOCK_BYTES / 2 + 5,
                _ => 1000,
            };
            let rec = result(i, n);
            // Wait for room (the state path) so that nothing is dropped whatever the disk does.
            r.send_state(rec.encode());
            sent.push(rec.encode());
        }
        let s = r.stop().unwrap().unwrap();
        assert_eq!(s.dropped, 0);
        let c = read(&std::fs::read(&p).unwrap()).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        let got = encoded(&c.records);
        assert_eq!(got.len(), sent.len());
        assert!(got == sent, "records differ");
        assert_eq!(s.records, 62);
        assert_eq!(s.bytes + 12, std::fs::metadata(&p).unwrap().len());
        let _ = std::fs::remove_file(&p);
    }

    /// A full ring drops records without waiting and without allocating; the next record that
    /// fits is preceded by a gap record with the count, and so is the end record.
    #[test]
    fn a_full_ring_drops_and_says_so() {
        let p = tmp("full");
        let r = Recorder::start(&p, &header(), 2, Vec::new()).unwrap();
        // Records larger than the whole ring never fit, whatever the writer does.
        let too_big = result(0, BLOCK_BYTES / 2 + 1);
        r.send(&too_big);
        r.send(&too_big);
        let small = result(1, 10);
        r.send(&small);
        r.send(&too_big);
        let s = r.stop().unwrap().unwrap();
        assert_eq!(s.dropped, 3);
        let c = read(&std::fs::read(&p).unwrap()).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        let got = encoded(&c.records);
        let want = vec![Record::Gap { dropped: 2 }.encode(), small.encode(), Record::Gap { dropped: 1 }.encode()];
        assert!(got == want, "{} records, not the gap, the small one and the gap", got.len());
        // A record larger than the ring does go through the waiting path, in pieces.
        let p2 = tmp("big");
        let r = Recorder::start(&p2, &header(), 2, Vec::new()).unwrap();
        r.send_state(too_big.encode());
        r.stop().unwrap();
        let c = read(&std::fs::read(&p2).unwrap()).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        assert!(encoded(&c.records) == vec![too_big.encode()], "the large record did not come back whole");
        let _ = (std::fs::remove_file(&p), std::fs::remove_file(&p2));
    }

    /// A stopped recording's blocks serve the next one: the same allocations, nothing new.
    #[test]
    fn blocks_are_reused_by_the_next_recording() {
        let p = tmp("reuse");
        let r = Recorder::start(&p, &header(), 4, Vec::new()).unwrap();
        r.send(&result(1, 100));
        r.stop().unwrap();
        let blocks = r.into_blocks();
        assert_eq!(blocks.len(), 4);
        let addrs: std::collections::BTreeSet<usize> = blocks.iter().map(|b| b.as_ptr() as usize).collect();
        let r = Recorder::start(&p, &header(), 4, blocks).unwrap();
        r.send(&result(2, 100));
        r.stop().unwrap();
        let again: std::collections::BTreeSet<usize> = r.into_blocks().iter().map(|b| b.as_ptr() as usize).collect();
        assert_eq!(again, addrs);
        let c = read(&std::fs::read(&p).unwrap()).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        assert_eq!(c.records.iter().map(|(_, r)| seq_of(r)).collect::<Vec<_>>(), vec![2], "the second file holds only its own record");
        let _ = std::fs::remove_file(&p);
    }

    /// Many threads sending at once: every record arrives whole (none interleaved with another).
    #[test]
    fn concurrent_senders_never_interleave() {
        let p = tmp("threads");
        let r = Recorder::start(&p, &header(), 64, Vec::new()).unwrap();
        std::thread::scope(|sc| {
            for t in 0..4u64 {
                let r = &r;
                sc.spawn(move || {
                    for i in 0..200u64 {
                        r.send(&result(t * 1000 + i, 25 + (i as usize * 997) % 5_000));
                    }
                });
            }
        });
        let s = r.stop().unwrap().unwrap();
        let c = read(&std::fs::read(&p).unwrap()).unwrap();
        assert_eq!(c.stop, Stop::Complete);
        let mut per_thread = [0u64; 4];
        for (_, rec) in &c.records {
            if let Record::Map(_) = rec {
                let seq = seq_of(rec);
                let (t, i) = (seq / 1000, seq % 1000);
                assert_eq!(i, per_thread[t as usize], "thread {t} out of order");
                per_thread[t as usize] += 1;
            }
        }
        assert_eq!(s.dropped, 0);
        assert_eq!(per_thread, [200; 4]);
        let _ = std::fs::remove_file(&p);
    }
}
