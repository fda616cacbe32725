//! Helpers shared by the fuzz targets (`fuzz_targets/*.rs`) and the seed generator
//! (`seeds/make_seeds.rs`): a byte reader that never fails (the fuzz input is consumed as a little
//! program; past its end every read gives zeros), its mirror-image writer for crafting seeds, a
//! buffer that ends exactly at an inaccessible page (so a read past what the harness handed to
//! the library faults at once, even without AddressSanitizer), and the status checks.
//!
//! See docs/FUZZING.md.

use std::ffi::CStr;

use liranet::ffi::status::liranet_status;

/// Reads the fuzz input front to back; every read past the end yields zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// Over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data }
    }
    /// True when the input is used up.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Bytes left.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// Up to `n` bytes (fewer at the end).
    pub fn take(&mut self, n: usize) -> &'a [u8] {
        let n = n.min(self.data.len());
        let (a, b) = self.data.split_at(n);
        self.data = b;
        a
    }
    /// Everything left.
    pub fn rest(&mut self) -> &'a [u8] {
        let r = self.data;
        self.data = &[];
        r
    }
    fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        let t = self.take(N);
        a[..t.len()].copy_from_slice(t);
        a
    }
    /// One byte.
    pub fn u8(&mut self) -> u8 {
        self.array::<1>()[0]
    }
    /// Little-endian u16.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.array())
    }
    /// Little-endian u32.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }
    /// Little-endian u64.
    pub fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.array())
    }
    /// Little-endian i16.
    pub fn i16(&mut self) -> i16 {
        i16::from_le_bytes(self.array())
    }
    /// Little-endian i32.
    pub fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.array())
    }
    /// Little-endian i64.
    pub fn i64(&mut self) -> i64 {
        i64::from_le_bytes(self.array())
    }
    /// Little-endian f32 (any bit pattern: NaN, infinities, subnormals).
    pub fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.array())
    }
    /// Little-endian f64 (any bit pattern).
    pub fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.array())
    }
}

/// Builds inputs in the format [`Bytes`] reads (for the seed corpora).
#[derive(Default)]
pub struct Writer {
    /// The bytes so far.
    pub out: Vec<u8>,
}

impl Writer {
    /// Empty.
    pub fn new() -> Self {
        Writer::default()
    }
    /// One byte.
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.out.push(v);
        self
    }
    /// Little-endian u16.
    pub fn u16(&mut self, v: u16) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian u32.
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian u64.
    pub fn u64(&mut self, v: u64) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian i16.
    pub fn i16(&mut self, v: i16) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian i32.
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian i64.
    pub fn i64(&mut self, v: i64) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian f32.
    pub fn f32(&mut self, v: f32) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Little-endian f64.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.out.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Raw bytes.
    pub fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.out.extend_from_slice(b);
        self
    }
}

/// A heap buffer of exactly `len` bytes whose end touches a `PROT_NONE` page: a read of even one
/// byte past `len` is a SIGSEGV, which libFuzzer reports as a crash (a stable-Rust stand-in for
/// AddressSanitizer's heap-overflow check on the one buffer that matters, the caller's points).
pub struct GuardedBuf {
    base: *mut u8,
    map_len: usize,
    len: usize,
}

fn page_size() -> usize {
    // SAFETY: sysconf has no preconditions.
    let p = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    if p > 0 { p as usize } else { 4096 }
}

impl GuardedBuf {
    /// `len` zero bytes followed by an inaccessible page.
    pub fn new(len: usize) -> GuardedBuf {
        let page = page_size();
        let data_pages = len.div_ceil(page);
        let map_len = (data_pages + 1) * page;
        // SAFETY: an anonymous private mapping; checked below.
        let base = unsafe { libc::mmap(std::ptr::null_mut(), map_len, libc::PROT_READ | libc::PROT_WRITE, libc::MAP_PRIVATE | libc::MAP_ANONYMOUS, -1, 0) };
        assert!(base != libc::MAP_FAILED, "mmap of {map_len} bytes failed");
        let base = base as *mut u8;
        // SAFETY: the last page lies inside the mapping.
        let r = unsafe { libc::mprotect(base.add(data_pages * page) as *mut libc::c_void, page, libc::PROT_NONE) };
        assert_eq!(r, 0, "mprotect of the guard page failed");
        GuardedBuf { base, map_len, len }
    }
    /// The buffer's start (`len` bytes before the guard page; for `len` 0 the guard page itself).
    pub fn ptr(&self) -> *const u8 {
        // SAFETY: the offset stays inside the mapping.
        unsafe { self.base.add(self.map_len - page_size() - self.len) }
    }
    /// Length in bytes.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The bytes, writable.
    pub fn as_mut_slice(&mut self) -> &mut [u8] {
        // SAFETY: `len` bytes from `ptr()` are mapped read-write and owned by self.
        unsafe { std::slice::from_raw_parts_mut(self.ptr() as *mut u8, self.len) }
    }
}

impl Drop for GuardedBuf {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `new`.
        unsafe { libc::munmap(self.base as *mut libc::c_void, self.map_len) };
    }
}

/// The calling thread's last error message (`liranet_last_error`).
pub fn last_error() -> String {
    // SAFETY: liranet_last_error never returns NULL; the string is NUL-terminated.
    unsafe { CStr::from_ptr(liranet::ffi::status::liranet_last_error()) }.to_string_lossy().into_owned()
}

/// A status from the library: any is acceptable except `LIRANET_STATUS_INTERNAL`, which means a
/// panic was caught at the C boundary — a bug, turned into a crash here so libFuzzer reports it.
/// (libfuzzer-sys's panic hook normally aborts at the panic itself, before the boundary catches
/// it; this check also covers a panic hook replaced by the library.) Returns `s`.
#[track_caller]
pub fn check(what: &str, s: liranet_status) -> liranet_status {
    if s == liranet_status::LIRANET_STATUS_INTERNAL {
        panic!("{what}: LIRANET_STATUS_INTERNAL (a panic caught at the C boundary): {}", last_error());
    }
    s
}

/// The log callback the targets install: checks the header's contract for every message (a valid
/// level, NUL-terminated UTF-8) and reads it whole.
///
/// # Safety
/// Called by liranet with a NUL-terminated string.
pub unsafe extern "C" fn log_sink(_user: *mut std::ffi::c_void, level: u32, message: *const std::ffi::c_char) {
    assert!((1..=4).contains(&level), "log callback got level {level}");
    assert!(!message.is_null(), "log callback got a NULL message");
    // SAFETY: the header promises a NUL-terminated string valid during the call.
    let m = unsafe { CStr::from_ptr(message) };
    if let Err(e) = m.to_str() {
        panic!("log message is not UTF-8 ({e}): {:?}", m.to_bytes());
    }
    std::hint::black_box(m.to_bytes().len());
}

/// Installs [`log_sink`] at the most verbose level with no rate limit, so that every message the
/// library can produce is formatted and checked (and runs stay deterministic).
pub fn install_log_sink() {
    use liranet::ffi::log::*;
    assert_eq!(liranet_set_log_callback(Some(log_sink), std::ptr::null_mut()), liranet_status::LIRANET_STATUS_OK);
    assert_eq!(liranet_set_log_level(LIRANET_LOG_DEBUG), liranet_status::LIRANET_STATUS_OK);
    assert_eq!(liranet_set_log_rate_limit(0, 1000), liranet_status::LIRANET_STATUS_OK);
}
