#!/usr/bin/env bash
# RUSTC_WRAPPER for the coverage-guided fuzz build (scripts/fuzz.sh, docs/FUZZING.md).
#
# Cargo calls it as `fuzz-rustc-wrapper.sh <rustc> <args...>` for every crate it compiles. It adds
# the SanitizerCoverage instrumentation that libFuzzer needs (the flags cargo-fuzz passes, all of
# them stable `-C` options) and debug assertions + overflow checks, but ONLY for the project's own
# crates: `liranet`, `liranet_tools` and the fuzz targets of the `liranet-fuzz` package. burn,
# cubecl, wgpu and the other dependencies are compiled as in a plain release build, so the fuzzer's
# coverage map holds the code under test and nothing else, and the build stays fast.
set -euo pipefail
rustc=$1
shift

crate_name=""
prev=""
for a in "$@"; do
  if [ "$prev" = "--crate-name" ]; then crate_name=$a; fi
  prev=$a
done

# 2: the code under test (edge coverage + comparison tracing, which lets libFuzzer solve magic
#    values, lengths and checksums); 1: the harnesses of fuzz/ (edge coverage only: tracing
#    every comparison of the harness's own loops that lay out points would cost a third of the
#    run time and guide nothing); 0: everything else (build scripts, dependencies).
instrument=0
case "$crate_name" in
  liranet | liranet_tools) instrument=2 ;;
  build_script_* | "") instrument=0 ;;
  *) if [ "${CARGO_PKG_NAME:-}" = "liranet-fuzz" ]; then instrument=1; fi ;;
esac

if [ "$instrument" != 0 ]; then
  [ -n "${LIRANET_FUZZ_WRAPPER_LOG:-}" ] && echo "instrumented ($instrument): $crate_name" >> "$LIRANET_FUZZ_WRAPPER_LOG"
  trace=()
  [ "$instrument" = 2 ] && trace=(-Cllvm-args=-sanitizer-coverage-trace-compares)
  exec "$rustc" "$@" \
    -Cpasses=sancov-module \
    -Cllvm-args=-sanitizer-coverage-level=4 \
    -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
    -Cllvm-args=-sanitizer-coverage-pc-table \
    "${trace[@]}" \
    -Cdebug-assertions \
    -Coverflow-checks \
    --cfg fuzzing
fi
exec "$rustc" "$@"
