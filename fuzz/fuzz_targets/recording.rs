//! The flight-recorder file reader (`liranet::recording::read`, what `liranet replay` runs on a
//! recording; format in docs/RECORDING.md).
//!
//! Input: one mode byte, then the file.
//! - mode % 3 == 0: the bytes as they are.
//! - mode % 3 == 1: the bytes with every record's CRC-32 recomputed first (walking the length
//!   fields), so that mutations reach the record parsers instead of stopping at the checksum.
//! - mode % 3 == 2: the bytes as one record body for `parse_record`.
//!
//! Errors and early stops are fine; a panic, an abort, a hang or an out-of-memory is a crash.
//! What is read must be self-consistent: every record re-encodes to the very bytes it was
//! parsed from (the format promises a bit-for-bit round trip), offsets increase and stay inside
//! the file, the stop offset is where the last whole record ends (for a truncation), and the
//! file cut at that offset reads back to the same records.

#![no_main]

use libfuzzer_sys::fuzz_target;
use liranet::recording::format::parse_record;
use liranet::recording::{Record, Stop, read};

fn fix_crcs(b: &mut [u8]) {
    let mut o = 12usize;
    while o + 4 <= b.len() {
        let n = u32::from_le_bytes(b[o..o + 4].try_into().unwrap()) as usize;
        let Some(end) = (o + 4).checked_add(n) else { return };
        if n == 0 || end + 4 > b.len() {
            return;
        }
        let crc = crc32fast::hash(&b[o + 4..end]);
        b[end..end + 4].copy_from_slice(&crc.to_le_bytes());
        o = end + 4;
    }
}

fn round_trip(body: &[u8], r: &Record) {
    assert_eq!(r.encode(), body, "record does not re-encode to its bytes: {r:?}");
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, file)) = data.split_first() else { return };
    if mode % 3 == 2 {
        if let Ok(r) = parse_record(file) {
            round_trip(file, &r);
        }
        return;
    }
    let mut bytes = file.to_vec();
    if mode % 3 == 1 {
        fix_crcs(&mut bytes);
    }
    let Ok(c) = read(&bytes) else { return };
    let mut prev = 0u64;
    let mut end = None;
    for (at, r) in &c.records {
        assert!(*at > prev && *at < bytes.len() as u64, "record offset {at} after {prev}, file {}", bytes.len());
        let at = *at as usize;
        let n = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        round_trip(&bytes[at + 4..at + 4 + n], r);
        prev = at as u64;
        end = Some(at + 8 + n);
    }
    match &c.stop {
        Stop::Complete => {}
        Stop::Truncated { offset, .. } | Stop::Corrupt { offset, .. } => {
            assert!(*offset as usize <= bytes.len(), "stop offset {offset} beyond the file ({})", bytes.len());
            if let Some(e) = end {
                assert_eq!(*offset as usize, e, "stop offset is not the end of the last whole record");
            }
            // Cut there, the file reads to the same records and stops cleanly at the cut.
            let again = read(&bytes[..*offset as usize]).expect("a prefix with the header reads");
            assert_eq!(again.records.len(), c.records.len(), "the cut file has other records");
            assert!(matches!(again.stop, Stop::Truncated { offset: o, .. } if o == *offset), "cut file stops at {:?}", again.stop);
        }
    }
});
