//! The reader's and exporter's error: one variant per kind of bad input, each naming the file or
//! token it is about. Nothing in this module tree panics on bad input.

use std::path::PathBuf;

/// Result of the nuScenes reader and exporter.
pub type Result<T> = std::result::Result<T, NuscError>;

/// Everything that can go wrong reading or writing a nuScenes-format dataset.
#[derive(Debug, thiserror::Error)]
pub enum NuscError {
    /// The dataroot has no such version folder.
    #[error("no version folder {path} (give the dataroot and a version such as v1.0-mini)")]
    MissingVersion {
        /// The folder looked for.
        path: PathBuf,
    },
    /// The version folder lacks a required table.
    #[error("missing table {table}: {path} does not exist")]
    MissingTable {
        /// Table name (`sample_data`, …).
        table: &'static str,
        /// The JSON file looked for.
        path: PathBuf,
    },
    /// A table is not valid JSON of the expected schema.
    #[error("{path}: bad JSON for table {table}: {message}")]
    BadTable {
        /// Table name.
        table: &'static str,
        /// The JSON file.
        path: PathBuf,
        /// serde_json's message (with line and column).
        message: String,
    },
    /// Two records of one table share a token.
    #[error("table {table}: duplicate token {token}")]
    DuplicateToken {
        /// Table name.
        table: &'static str,
        /// The token.
        token: String,
    },
    /// A record refers to a token that its target table does not hold.
    #[error("dangling token: {table} {owner}.{field} = {token} is not in table {target}")]
    DanglingToken {
        /// Table of the referring record.
        table: &'static str,
        /// Token of the referring record.
        owner: String,
        /// Field holding the reference.
        field: &'static str,
        /// The unresolved token.
        token: String,
        /// Table it should be in.
        target: &'static str,
    },
    /// A data file named by a record is missing.
    #[error("missing file {path} (named by {table} {token})")]
    MissingFile {
        /// The path looked for.
        path: PathBuf,
        /// Table of the record naming it.
        table: &'static str,
        /// Token of that record.
        token: String,
    },
    /// Any other I/O failure.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A lidar `.pcd.bin` whose size is not a multiple of 20 bytes (5 × float32 per point).
    #[error("truncated lidar file {path}: {len} bytes is not a multiple of 20 (x y z intensity ring as float32)")]
    TruncatedLidar {
        /// The file.
        path: PathBuf,
        /// Its size in bytes.
        len: usize,
    },
    /// A PCD file with `DATA ascii` (the nuScenes radar files are binary).
    #[error("{path}: ASCII PCD (DATA ascii) is not supported; nuScenes radar PCDs are DATA binary")]
    PcdAscii {
        /// The file.
        path: PathBuf,
    },
    /// A PCD header field the nuScenes radar layout does not have.
    #[error("{path}: unknown PCD field {field:?} (expected the 18 nuScenes radar fields)")]
    PcdUnknownField {
        /// The file.
        path: PathBuf,
        /// The field name.
        field: String,
    },
    /// A PCD header that is malformed or does not match the nuScenes radar layout.
    #[error("{path}: bad PCD header: {reason}")]
    PcdHeader {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A PCD whose data ends before WIDTH records.
    #[error("truncated PCD {path}: WIDTH {width} needs {need} bytes of data, the file has {have}")]
    PcdTruncated {
        /// The file.
        path: PathBuf,
        /// Points announced by WIDTH.
        width: usize,
        /// Bytes needed.
        need: usize,
        /// Bytes present after the header.
        have: usize,
    },
    /// A quaternion whose norm is not 1.
    #[error("non-unit quaternion in {table} {token}.{field}: {q:?} has norm {norm}")]
    NonUnitQuaternion {
        /// Table.
        table: &'static str,
        /// Record token.
        token: String,
        /// Field (`rotation`).
        field: &'static str,
        /// The quaternion (w, x, y, z).
        q: [f64; 4],
        /// Its norm.
        norm: f64,
    },
    /// A non-finite number (or wrong-length vector) where a coordinate is needed.
    #[error("bad value in {table} {token}.{field}: {reason}")]
    BadValue {
        /// Table.
        table: &'static str,
        /// Record token.
        token: String,
        /// Field.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A prev/next chain (sample_data per channel, samples per scene, annotations per instance)
    /// whose timestamps do not increase, or whose links do not match.
    #[error("chain out of time order in {table} ({chain}): {token} at {t_us} µs follows {prev_token} at {prev_t_us} µs")]
    ChainOutOfOrder {
        /// Table.
        table: &'static str,
        /// Which chain (channel name, scene or instance token).
        chain: String,
        /// The record that is out of order.
        token: String,
        /// Its timestamp.
        t_us: i64,
        /// The record before it in the chain.
        prev_token: String,
        /// Its timestamp.
        prev_t_us: i64,
    },
    /// A prev/next chain whose links are inconsistent (a.next = b but b.prev ≠ a, a cycle, …).
    #[error("broken chain in {table} at {token}: {reason}")]
    BrokenChain {
        /// Table.
        table: &'static str,
        /// The record.
        token: String,
        /// What is wrong.
        reason: String,
    },
    /// A basemap PNG that cannot be decoded.
    #[error("{path}: bad map image: {reason}")]
    BadMap {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A scene, sample or version that was asked for and does not exist, or an export input
    /// that cannot be written.
    #[error("{0}")]
    Invalid(String),
}

impl NuscError {
    /// An I/O error on `path`, mapping "not found" to [`NuscError::MissingFile`].
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error, table: &'static str, token: &str) -> NuscError {
        if source.kind() == std::io::ErrorKind::NotFound {
            NuscError::MissingFile { path: path.to_path_buf(), table, token: token.to_string() }
        } else {
            NuscError::Io { path: path.to_path_buf(), source }
        }
    }
}
