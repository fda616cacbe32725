#!/usr/bin/env bash
# Coverage-guided fuzzing on stable Rust (docs/FUZZING.md).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#
# Builds the libFuzzer targets of fuzz/ with SanitizerCoverage on the project's own crates (the
# RUSTC_WRAPPER scripts/fuzz-rustc-wrapper.sh; no nightly needed) into target/fuzz-build — the
# main target/ is not touched — then runs each target for SECONDS_PER_TARGET seconds (default:
# 60 s shared between the targets) over a scratch copy of its committed corpus fuzz/corpus/<t>
# (the committed corpus is never modified). Fails when any target crashes, hangs (> 10 s on one
# input), runs out of memory (> 4096 MB) or fails to start; the input is saved under
# fuzz/artifacts/<target>/ and the log tail is printed.
#
# Environment:
#   LIRANET_FUZZ_TARGET_DIR  build directory (default target/fuzz-build)
#   LIRANET_FUZZ_KEEP=DIR    keep the scratch corpora and logs in DIR (default: a temp dir, removed)
#   LIRANET_FUZZ_ARGS        extra libFuzzer flags for every target (e.g. "-max_len=65536")
#   LIRANET_FUZZ_NO_BUILD=1  skip the cargo build (use what is built)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

ALL_TARGETS=(push config weights scene pcd)
if grep -q '^name = "recording"' fuzz/Cargo.toml; then ALL_TARGETS+=(recording); fi

SECS=""
if [ $# -gt 0 ] && [[ $1 =~ ^[0-9]+$ ]]; then SECS=$1; shift; fi
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL_TARGETS[@]}")
[ -n "$SECS" ] || SECS=$(( (60 + ${#TARGETS[@]} - 1) / ${#TARGETS[@]} ))

export CARGO_TARGET_DIR=${LIRANET_FUZZ_TARGET_DIR:-$ROOT/target/fuzz-build}
BIN=$CARGO_TARGET_DIR/release

if [ "${LIRANET_FUZZ_NO_BUILD:-0}" != 1 ]; then
  echo "== building the instrumented fuzz targets into $CARGO_TARGET_DIR"
  start=$(date +%s)
  (cd fuzz && RUSTC_WRAPPER="$ROOT/scripts/fuzz-rustc-wrapper.sh" cargo build --locked --release --bins)
  echo "   built in $(( $(date +%s) - start )) s"
fi

if [ -n "${LIRANET_FUZZ_KEEP:-}" ]; then
  WORK=$LIRANET_FUZZ_KEEP
  mkdir -p "$WORK"
else
  WORK=$(mktemp -d)
  trap 'rm -rf "$WORK"' EXIT
fi

failed=0
total_execs=0
summary=()
for t in "${TARGETS[@]}"; do
  [ -x "$BIN/$t" ] || { echo "no fuzz target binary $BIN/$t" >&2; exit 2; }
  corpus=$WORK/corpus-$t
  rm -rf "$WORK/artifacts-$t"
  mkdir -p "$corpus" "$WORK/artifacts-$t"
  if [ -d "fuzz/corpus/$t" ]; then cp -r "fuzz/corpus/$t/." "$corpus/"; fi
  dict=()
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  log=$WORK/$t.log
  echo "== fuzz $t for ${SECS} s ($(ls "$corpus" | wc -l) corpus inputs)"
  set +e
  # shellcheck disable=SC2086
  "$BIN/$t" -max_total_time="$SECS" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$WORK/artifacts-$t/" "${dict[@]}" ${LIRANET_FUZZ_ARGS:-} "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  execs=${execs:-0}
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  total_execs=$((total_execs + execs))
  if [ $rc -ne 0 ] || ls "$WORK/artifacts-$t/" | grep -q .; then
    failed=1
    mkdir -p "fuzz/artifacts/$t"
    cp "$WORK/artifacts-$t/"* "fuzz/artifacts/$t/" 2>/dev/null || true
    echo "!! $t failed (exit $rc); inputs saved under fuzz/artifacts/$t/:" >&2
    ls "fuzz/artifacts/$t/" >&2 || true
    tail -n 40 "$log" >&2
    summary+=("$t: FAILED (exit $rc) after $execs executions")
  else
    summary+=("$t: $execs executions (${rate:-?} exec/s), cov ${cov:-?}, ft ${ft:-?}, corpus $(ls "$corpus" | wc -l)")
  fi
done

echo "== fuzz summary (${SECS} s per target)"
printf '   %s\n' "${summary[@]}"
echo "   total: $total_execs executions"
if [ $failed -ne 0 ]; then
  echo "fuzz: FAILED" >&2
  exit 1
fi
echo "fuzz: ok (no crash, hang or out-of-memory)"
