#!/usr/bin/env bash
# The main job: build libliranet (release) and run the C example on synthetic frames through the
# C ABI. Needs only the Rust toolchain and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --workspace
mkdir -p build
cc -std=c99 -O2 -Iinclude examples_c/demo.c -Ltarget/release -lliranet -Wl,-rpath,"$PWD/target/release" -lm -o build/demo_c
./build/demo_c "$@"
