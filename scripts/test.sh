#!/usr/bin/env bash
# Runs every test: the cargo tests (unit, integration, header-is-current), then installs the
# library to a prefix with CMake and builds and runs the C/C++ consumers against it — the C ABI
# tests (one ctest per bad-input case, under AddressSanitizer and UBSan, then under valgrind
# memcheck), a two-minute soak, a 60 s fuzzing smoke run, the header alone as C99 and C++17, the
# demos (shared and static), and a pkg-config build.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
# Each phase's heading carries the clock and the seconds since the start (CI has 90 minutes).
phase() { echo "== [$(date +%H:%M:%S) +${SECONDS}s] $*"; }
bash scripts/deps.sh

phase "cargo test --release --workspace"
cargo test --release --workspace

BUILD=$ROOT/build
PREFIX=$BUILD/prefix
rm -rf "$BUILD/liranet" "$BUILD/ctest" "$BUILD/examples" "$PREFIX"

phase "install liranet with CMake to $PREFIX"
cmake -S cmake -B "$BUILD/liranet" -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD/liranet"
cmake --install "$BUILD/liranet" >/dev/null

phase "C ABI tests (ASan + UBSan) against the installed package"
# The overtaking scenes of issue 9 (the ego at 10 m/s passing a car at 8 m/s, the car left or
# right of it, or the ego alone), replayed through the C ABI with the shipped default model.
for w in overtake-left overtake-right empty; do
  ./target/release/liranet simulate --scripted "$w" --seed 11 --seconds 5 --out "$BUILD/scenes/$w" >/dev/null
done
cmake -S tests/c -B "$BUILD/ctest" -DCMAKE_PREFIX_PATH="$PREFIX" -DLIRANET_SANITIZE=ON \
  -DLIRANET_SCENES="$BUILD/scenes" -DLIRANET_MODEL="$ROOT/models/liranet-compact.safetensors" \
  -DLIRANET_CLI="$ROOT/target/release/liranet" >/dev/null
cmake --build "$BUILD/ctest" -j2
ctest --test-dir "$BUILD/ctest" --output-on-failure

phase "valgrind memcheck over the C ABI tests and the C demo, built without sanitizers (docs/VALGRIND.md)"
LIRANET_BIN="$ROOT/target/release/liranet" bash scripts/valgrind.sh "$BUILD/valgrind" "$PREFIX"

phase "soak: two minutes of lidar, five radars and poses through the C ABI from their own threads, a planner at 10 Hz, recording on (docs/SOAK.md)"
LIRANET_PREFIX="$PREFIX" LIRANET_SOAK_BUILD="$BUILD/soak" bash scripts/soak.sh 2

phase "fuzzing smoke run: 60 s over every target, instrumented build on stable Rust (docs/FUZZING.md)"
bash scripts/fuzz.sh

phase "C and C++ (Eigen) examples against the installed package"
cmake -S examples_c -B "$BUILD/examples" -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build "$BUILD/examples" -j2
"$BUILD/examples/demo_c" > "$BUILD/examples/demo_c.out"
tail -n 7 "$BUILD/examples/demo_c.out"
"$BUILD/examples/demo_c_static" > /dev/null
"$BUILD/examples/demo_eigen"

phase "a simulated scene replayed from disk through the C ABI"
./target/release/liranet simulate --seed 3 --seconds 4 --out "$BUILD/scene" --stats
"$BUILD/examples/demo_c" --scene "$BUILD/scene" "" models/liranet-compact.safetensors | tail -n 3
./target/release/liranet render --scene "$BUILD/scene" --frame 60 --out "$BUILD/scene/frame60.png"

phase "the nuScenes reader against the official devkit (a venv with nuscenes-devkit from PyPI; LIRANET_SKIP_DEVKIT=1 skips)"
if [ "${LIRANET_SKIP_DEVKIT:-0}" != 1 ]; then
  bash scripts/nuscenes_devkit_check.sh "$BUILD/nuscenes-devkit-check" | tail -n 1
fi

phase "train and evaluate on a nuScenes-format dataset, end to end (2 exported scenes x 4 s; figures are not the point)"
NUSC=$BUILD/nuscenes-e2e
rm -rf "$NUSC"
./target/release/liranet simulate --format nuscenes --seed 5 --seconds 4 --scenes 2 --version v1.0-mini --out "$NUSC/data" >/dev/null
./target/release/liranet train --nuscenes "$NUSC/data" --version v1.0-mini --split mini_train --steps 3 --batch 1 --out "$NUSC/model" >/dev/null 2>&1
./target/release/liranet eval --nuscenes "$NUSC/data" --version v1.0-mini --split mini_train --model "$NUSC/model/model.safetensors=nusc" --radar-devkit-filters --out "$NUSC/report.md" >/dev/null
grep -q "nuScenes-format dataset" "$NUSC/report.md" && grep -q "AP@0.5" "$NUSC/report.md"
SAMPLE=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[2]["token"])' "$NUSC/data/v1.0-mini/sample.json")
./target/release/liranet render --nuscenes "$NUSC/data" --version v1.0-mini --sample "$SAMPLE" --out "$NUSC/keyframe.png" >/dev/null
test -s "$NUSC/keyframe.png" && echo "nuScenes-format train, eval and render: ok"

phase "the evaluation protocol and the ablation plan, end to end on a short held-out scene"
./target/release/liranet eval --model models/liranet-compact.safetensors=radar --model models/liranet-compact-radar-off.safetensors=no-radar \
  --seeds 9000 --seconds 4 --plots "$BUILD/eval" --out "$BUILD/eval/report.md" --diagnostics > /dev/null
test -s "$BUILD/eval/breakdown_acceleration.png" && test -s "$BUILD/eval/breakdown_acceleration_history.png" && grep -q "AP@0.5" "$BUILD/eval/report.md"
grep -q "95 % CI" "$BUILD/eval/report.md" && grep -q "oracle CV" "$BUILD/eval/report.md" && grep -q "False positives on the empty road" "$BUILD/eval/report.md"
grep -q "The radar input's read-out" "$BUILD/eval/report.md"
./target/release/liranet ablate --dry-run --only default,hist_0 | tail -n 1

phase "pkg-config consumer"
PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" cc -std=c99 examples_c/demo.c -o "$BUILD/examples/demo_pkgconfig" \
  $(PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" pkg-config --cflags --libs liranet) -lm -Wl,-rpath,"$PREFIX/lib"
"$BUILD/examples/demo_pkgconfig" > /dev/null

phase "the README's main job, as a newcomer types it: scripts/demo.sh"
bash scripts/demo.sh > "$BUILD/demo.out"
grep -q "vehicles per run" "$BUILD/demo.out" && test -s build/demo_frame.png && tail -n 3 "$BUILD/demo.out"

echo "all tests passed in ${SECONDS} s"
