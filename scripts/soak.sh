#!/usr/bin/env bash
# Soak (issue 11, point 7): builds tests/c/soak.c against the installed liranet and streams
# MINUTES (default 60) of sensor data through the C ABI in real time — lidar 20 Hz, five radars at
# ~13 Hz, poses 100 Hz, one thread each, a map tile every 5 s — while a planner thread runs the
# shipped model at 10 Hz (docs/SOAK.md).
#
#   scripts/soak.sh [MINUTES]
#
# Fails (exit 1) when malloc's live bytes grow by >= 1 % after the first minute, when — for runs
# of 30 minutes or more — resident memory does (tests/c/soak.c says how both are sampled), on any
# error, or — again for runs of 30 minutes or more — when the p50 or p99 of
# liranet_run's wall time in the last 10 minutes differs by more than 5 % from the first 10.
# Shorter runs (the two-minute version of the test command) report latency without gating it: a
# 24 s window on a shared CI machine measures the machine's other load more than the library
# (docs/SOAK.md). LIRANET_SOAK_LATENCY_GATE (a percentage, or "off") overrides either default.
#
# When the installed header declares liranet_context_start_recording, the soak records all the
# time, rotating the file every 5 minutes of stream time (every minute in runs under 10 minutes;
# the previous file deleted) in LIRANET_SOAK_RECORD_DIR; LIRANET_SOAK_RECORDING=0 leaves it off.
#
# Environment: LIRANET_PREFIX (the installed package, default build/prefix, where scripts/test.sh
# installs it), LIRANET_SOAK_BUILD (build folder and logs, default build/soak),
# LIRANET_SOAK_RECORD_DIR (default $LIRANET_SOAK_BUILD/recordings), LIRANET_MODEL (default
# models/liranet-compact.safetensors), LIRANET_CONFIG (config JSON, default: the library's default),
# LIRANET_SOAK_MALLOC (realtime, the default: glibc set as a real-time host sets it, no mmap'd
# blocks and no heap trimming; or default: glibc's defaults; docs/SOAK.md).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
MINUTES=${1:-60}
PREFIX=${LIRANET_PREFIX:-$ROOT/build/prefix}
BUILD=${LIRANET_SOAK_BUILD:-$ROOT/build/soak}
RECORD_DIR=${LIRANET_SOAK_RECORD_DIR:-$BUILD/recordings}
MODEL=${LIRANET_MODEL:-$ROOT/models/liranet-compact.safetensors}
HEADER=$PREFIX/include/liranet.h
[ -f "$HEADER" ] || { echo "no installed liranet at $PREFIX (set LIRANET_PREFIX)" >&2; exit 2; }
LONG=0
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) >= 30 else 1)" "$MINUTES" && LONG=1
if [ "$LONG" = 1 ]; then GATE=5 RSS_GATE=1; else GATE=off RSS_GATE=off; fi
GATE=${LIRANET_SOAK_LATENCY_GATE:-$GATE}
# Resident memory: gated at 1 % for runs of 30 minutes or more; shorter runs report it and gate
# malloc's live bytes (always gated at 1 %) instead: a two-minute run cannot tell one step of the
# heap's high-water mark (a stalled host, more blocks live at once than before) from growth, and
# the live bytes are what a leak moves (docs/SOAK.md). LIRANET_SOAK_RSS_GATE overrides either.
RSS_GATE=${LIRANET_SOAK_RSS_GATE:-$RSS_GATE}
RECORDING=OFF
if [ "${LIRANET_SOAK_RECORDING:-1}" != 0 ] && grep -q liranet_context_start_recording "$HEADER"; then
  RECORDING=ON
fi

cmake -S tests/c -B "$BUILD/cmake" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release -DLIRANET_SANITIZE=OFF \
  -DLIRANET_SOAK_RECORDING=$RECORDING >/dev/null
cmake --build "$BUILD/cmake" --target soak >/dev/null
# The heap churn in steady state (tests/c/alloc_trace.c): on by default, gated at
# LIRANET_SOAK_ALLOC_GATE MB/s of allocations of 32 kB or more after the first minute (64; the
# native path made 420 before its buffers were kept, 13–20 after: docs/SOAK.md); "off" reports only,
# LIRANET_SOAK_ALLOC_TRACE=0 runs without the tracer.
TRACE=""
if [ "${LIRANET_SOAK_ALLOC_TRACE:-1}" != 0 ]; then
  if cmake --build "$BUILD/cmake" --target lr_alloc_trace >"$BUILD/alloc_trace_build.log" 2>&1 && [ -f "$BUILD/cmake/liblr_alloc_trace.so" ]; then
    TRACE=$BUILD/cmake/liblr_alloc_trace.so
  elif [ "${LIRANET_SOAK_ALLOC_TRACE:-}" = 1 ]; then
    echo "soak.sh: the allocation tracer did not build ($BUILD/alloc_trace_build.log)" >&2; exit 2
  else
    echo "soak.sh: warning: the allocation tracer did not build, running without it ($BUILD/alloc_trace_build.log)" >&2
  fi
fi
rm -f "$BUILD/soak-${MINUTES}min_alloc."*
ARGS=(--model "$MODEL" --minutes "$MINUTES" --latency-gate "$GATE" --rss-gate "$RSS_GATE" --csv "$BUILD/soak-${MINUTES}min" --malloc "${LIRANET_SOAK_MALLOC:-realtime}")
[ -n "${LIRANET_CONFIG:-}" ] && ARGS+=(--config "$LIRANET_CONFIG")
if [ "$RECORDING" = ON ]; then
  rm -rf "$RECORD_DIR"
  mkdir -p "$RECORD_DIR"
  ARGS+=(--record-dir "$RECORD_DIR")
  # Runs under 10 minutes rotate every minute, so that the short version exercises the rotation.
  python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 10 else 1)" "$MINUTES" && ARGS+=(--rotate-every 60)
else
  echo "soak.sh: no recording (LIRANET_SOAK_RECORDING=0, or the installed header has no liranet_context_start_recording)"
fi
echo "soak.sh: $MINUTES min, latency gate $GATE, RSS gate $RSS_GATE, recording $RECORDING, log $BUILD/soak-${MINUTES}min.log"
set +e
if [ -n "$TRACE" ]; then
  LIRANET_ALLOC_TRACE_OUT="$BUILD/soak-${MINUTES}min_alloc" LD_PRELOAD="$TRACE" "$BUILD/cmake/soak" "${ARGS[@]}" 2>&1 | tee "$BUILD/soak-${MINUTES}min.log"
else
  "$BUILD/cmake/soak" "${ARGS[@]}" 2>&1 | tee "$BUILD/soak-${MINUTES}min.log"
fi
rc=${PIPESTATUS[0]}
if [ -n "$TRACE" ]; then
  ALLOC_GATE=${LIRANET_SOAK_ALLOC_GATE:-64}
  GATE_ARGS=()
  [ "$ALLOC_GATE" != off ] && GATE_ARGS=(--gate-mb-s "$ALLOC_GATE")
  SYMS=()
  [ -f "$ROOT/target/release/libliranet.so" ] && SYMS=(--symbols "$ROOT/target/release/libliranet.so" --traced "$(readlink -f "$PREFIX"/lib/libliranet.so)")
  TRACE_FILE=$(ls "$BUILD/soak-${MINUTES}min_alloc."* 2>/dev/null | head -1)
  if [ -z "$TRACE_FILE" ]; then
    echo "alloc_trace: no trace written"; rc=1
  else
    python3 "$ROOT/scripts/alloc_report.py" "$TRACE_FILE" "${SYMS[@]}" "${GATE_ARGS[@]}" 2>&1 | tee -a "$BUILD/soak-${MINUTES}min.log"
    [ "${PIPESTATUS[0]}" = 0 ] || rc=1
  fi
fi
set -e
[ "$RECORDING" = ON ] && rm -rf "$RECORD_DIR"
exit "$rc"
