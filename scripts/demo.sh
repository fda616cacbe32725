#!/usr/bin/env bash
# The main job: build liranet (release), simulate a 10 s scene (lidar, five radars, poses, map),
# replay it from disk through the C ABI with the shipped default model — liranet_run at 10 Hz,
# printing the vehicles and their trajectories — and render a frame with the predictions in gold.
# Needs only the Rust toolchain and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
# --all-targets: the same feature resolution as the tests, so the two share one build.
cargo build --release --workspace --all-targets
mkdir -p build/lib
# The library's SONAME is versioned (libliranet.so.<major>, build.rs) and cargo writes only
# libliranet.so: the links the installed package has (cmake/) are made here for the demo.
major=$(sed -n 's/^version = "\([0-9]*\)\..*/\1/p' Cargo.toml | head -n 1)
ln -sf "$PWD/target/release/libliranet.so" "build/lib/libliranet.so.$major"
ln -sf "$PWD/target/release/libliranet.so" build/lib/libliranet.so
cc -std=c99 -O2 -Iinclude examples_c/demo.c -Lbuild/lib -lliranet -Wl,-rpath,"$PWD/build/lib" -lm -o build/demo_c
MODEL=models/liranet-compact.safetensors
# Seed 77 is neither a training (1000–1007) nor an evaluation (5000–5003) seed.
./target/release/liranet simulate --seed "${SEED:-77}" --seconds 10 --out build/demo_scene --stats
./build/demo_c --scene build/demo_scene "" "$MODEL"
./target/release/liranet render --scene build/demo_scene --frame 150 --model "$MODEL" --out build/demo_frame.png
echo "rendered build/demo_frame.png (lidar light blue, radar orange with velocity, labels white, predictions gold)"
