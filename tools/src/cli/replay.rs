//! `liranet replay`: re-run a flight recording through a fresh pipeline and compare every result
//! with the one recorded.

use std::collections::BTreeMap;
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

use liranet::Config;
use liranet::pipeline::Pipeline;
use liranet::recording::{Reader, Record, ResultView, Stop, decode_result, encode_result};

use super::fail;

#[derive(clap::Args)]
pub struct Args {
    /// The recording (`liranet_context_start_recording`).
    #[arg(long)]
    recording: PathBuf,
    /// Weights to run with (default: the recorded weights path; a file whose SHA-256 differs
    /// from the recorded one gives different results, and the report says so).
    #[arg(long, conflicts_with = "no_model")]
    model: Option<PathBuf>,
    /// Replay without weights: every push is applied and every inputs call made, runs answer
    /// "no model" (a quick check of a recording's records, e.g. one cut short).
    #[arg(long)]
    no_model: bool,
    /// Every replayed result (objects, modes, waypoints; no timings) as JSON, with whether it is
    /// identical to the recorded one.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The replayed results in the canonical binary encoding (docs/RECORDING.md), concatenated
    /// in run order: what a C program builds from the result accessors, for a byte comparison.
    #[arg(long)]
    out_bin: Option<PathBuf>,
    /// Exit with status 1 unless every run's replayed result is identical, byte for byte, to
    /// the recorded one, and every record replayed without error.
    #[arg(long)]
    verify: bool,
}

/// One replayed run.
pub struct ReplayedRun {
    /// Run number in the recording.
    pub seq: u64,
    /// Canonical bytes of the replayed result.
    pub replayed: Vec<u8>,
    /// Canonical bytes of the recorded result, when the recording holds it.
    pub recorded: Option<Vec<u8>>,
}

/// What a replay found.
pub struct Replay {
    /// The header's weights hash and the hash of the weights replayed with.
    pub weights: (String, String),
    /// Whole records read (header included).
    pub records: u64,
    /// Where reading stopped.
    pub stop: Stop,
    /// Runs, in run order.
    pub runs: Vec<ReplayedRun>,
    /// Records the pipeline refused: (offset, message).
    pub refused: Vec<(u64, String)>,
    /// Records dropped by the recorder (gap records).
    pub dropped: u64,
    /// Results recorded for runs whose run record is not in the file.
    pub orphan_results: usize,
}

/// Replays `path` with `model` (or the recorded weights).
pub fn replay(path: &Path, model: Option<&Path>, with_model: bool) -> Result<Replay, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut rd = Reader::new(BufReader::with_capacity(1 << 20, f)).map_err(|e| format!("{}: {e}", path.display()))?;
    let h = rd.header().clone();
    let cfg = Config::from_json(&h.config_json).map_err(|e| format!("{}: the recorded config: {e}", path.display()))?;
    let p = Pipeline::new(cfg).map_err(|e| e.to_string())?;
    let weights = model.map(Path::to_path_buf).or_else(|| (!h.weights_path.is_empty()).then(|| PathBuf::from(&h.weights_path))).filter(|_| with_model);
    if let Some(w) = &weights {
        p.load_model(w).map_err(|e| e.to_string())?;
    }
    let used = p.weights_sha256().unwrap_or_default();
    let mut replayed: BTreeMap<u64, Vec<u8>> = BTreeMap::new();
    let mut recorded: BTreeMap<u64, Vec<u8>> = BTreeMap::new();
    let mut refused = Vec::new();
    let mut dropped = 0u64;
    let mut records = 1u64;
    while let Some((at, rec)) = rd.next_record() {
        records += 1;
        match &rec {
            Record::Result { seq, bytes } => {
                recorded.insert(*seq, bytes.clone());
            }
            Record::Gap { dropped: d } => dropped += d,
            _ => {}
        }
        match p.apply_record(&rec) {
            Ok(Some((seq, out))) => {
                let msg;
                let outcome = match &out {
                    Ok(o) => Ok(o.detections.as_slice()),
                    Err(e) => {
                        msg = e.to_string();
                        Err(msg.as_str())
                    }
                };
                replayed.insert(seq, encode_result(match rec {
                    Record::Run { t_ref_us, .. } => t_ref_us,
                    _ => unreachable!("apply_record runs only Run records"),
                }, outcome));
            }
            Ok(None) => {}
            Err(e) => refused.push((at, e.to_string())),
        }
    }
    let stop = rd.stop().cloned().expect("set at the end");
    let orphan_results = recorded.keys().filter(|k| !replayed.contains_key(k)).count();
    let runs = replayed.into_iter().map(|(seq, replayed)| ReplayedRun { seq, replayed, recorded: recorded.remove(&seq) }).collect();
    Ok(Replay { weights: (h.weights_sha256, used), records, stop, runs, refused, dropped, orphan_results })
}

fn view_json(v: &ResultView) -> serde_json::Value {
    match &v.outcome {
        Ok(objs) => serde_json::json!({ "t_ref_us": v.t_ref_us, "objects": objs }),
        Err(m) => serde_json::json!({ "t_ref_us": v.t_ref_us, "error": m }),
    }
}

pub fn run(args: Args) {
    let Args { recording, model, no_model, out, out_bin, verify } = args;
    let r = replay(&recording, model.as_deref(), !no_model).unwrap_or_else(|e| fail(e));
    let identical = r.runs.iter().filter(|x| x.recorded.as_ref() == Some(&x.replayed)).count();
    let without = r.runs.iter().filter(|x| x.recorded.is_none()).count();
    let different = r.runs.len() - identical - without;
    let same_weights = r.weights.0 == r.weights.1 || no_model;
    if let Some(path) = &out {
        let runs: Vec<serde_json::Value> = r
            .runs
            .iter()
            .map(|x| {
                let v = decode_result(&x.replayed).expect("encoded here");
                let mut j = view_json(&v);
                j["seq"] = x.seq.into();
                j["identical_to_recorded"] = match &x.recorded {
                    Some(b) => (b == &x.replayed).into(),
                    None => serde_json::Value::Null,
                };
                j
            })
            .collect();
        let doc = serde_json::json!({
            "recording": recording.display().to_string(),
            "stopped": r.stop,
            "records": r.records,
            "weights_sha256": { "recorded": r.weights.0, "replayed": r.weights.1 },
            "summary": { "runs": r.runs.len(), "identical": identical, "different": different, "without_recorded_result": without, "refused_records": r.refused.len(), "dropped_records": r.dropped },
            "runs": runs,
        });
        let text = serde_json::to_string_pretty(&doc).expect("json");
        std::fs::write(path, text).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    }
    if let Some(path) = &out_bin {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap_or_else(|e| fail(format!("{}: {e}", path.display()))));
        for x in &r.runs {
            f.write_all(&x.replayed).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
        }
        f.flush().unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    }
    println!("{}: {} records, {}", recording.display(), r.records, r.stop);
    if !same_weights {
        println!("note: replayed with weights {} but recorded with {}: results are not expected to be identical", short(&r.weights.1), short(&r.weights.0));
    }
    if r.dropped > 0 {
        println!("note: the recorder dropped {} records (its queue was full): runs after the gap are not comparable", r.dropped);
    }
    for (at, e) in r.refused.iter().take(5) {
        println!("refused record at byte {at}: {e}");
    }
    println!(
        "runs: {} replayed, {identical} identical to the recorded result, {different} different, {without} without a recorded result; {} refused records; {} results without their run",
        r.runs.len(),
        r.refused.len(),
        r.orphan_results
    );
    // A run without its recorded result is a failure only in a complete recording (one cut
    // short may end between a run and its result).
    let missing = without > 0 && r.stop == Stop::Complete;
    if verify && (different > 0 || missing || !r.refused.is_empty() || r.dropped > 0) {
        std::process::exit(1);
    }
}

fn short(h: &str) -> &str {
    if h.is_empty() { "(none)" } else { &h[..h.len().min(12)] }
}
