#!/usr/bin/env bash
# The main job: build liranet (release), simulate a 10 s scene (lidar, five radars, poses, map),
# replay it from disk through the C ABI at 10 Hz with the C example, and render a frame to PNG.
# Needs only the Rust toolchain and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
# --all-targets: the same feature resolution as the tests, so the two share one build.
cargo build --release --workspace --all-targets
mkdir -p build
cc -std=c99 -O2 -Iinclude examples_c/demo.c -Ltarget/release -lliranet -Wl,-rpath,"$PWD/target/release" -lm -o build/demo_c
./target/release/liranet simulate --seed "${SEED:-1}" --seconds 10 --out build/demo_scene --stats
./build/demo_c --scene build/demo_scene
./target/release/liranet render --scene build/demo_scene --frame 100 --out build/demo_frame.png
echo "rendered build/demo_frame.png (lidar light blue, radar orange with velocity, labels white)"
