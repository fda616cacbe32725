#!/usr/bin/env bash
# The main job: build liranet (release), simulate a 10 s scene (lidar, five radars, poses, map),
# replay it from disk through the C ABI with the shipped default model — liranet_run at 10 Hz,
# printing the vehicles and their trajectories — and render a frame with the predictions in gold.
# Needs only the Rust toolchain and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
# --all-targets: the same feature resolution as the tests, so the two share one build.
cargo build --release --workspace --all-targets
mkdir -p build
cc -std=c99 -O2 -Iinclude examples_c/demo.c -Ltarget/release -lliranet -Wl,-rpath,"$PWD/target/release" -lm -o build/demo_c
MODEL=models/liranet-compact.safetensors
# Seed 77 is neither a training (1000–1007) nor an evaluation (5000–5003) seed.
./target/release/liranet simulate --seed "${SEED:-77}" --seconds 10 --out build/demo_scene --stats
./build/demo_c --scene build/demo_scene "" "$MODEL"
./target/release/liranet render --scene build/demo_scene --frame 150 --model "$MODEL" --out build/demo_frame.png
echo "rendered build/demo_frame.png (lidar light blue, radar orange with velocity, labels white, predictions gold)"
