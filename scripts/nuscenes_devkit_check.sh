#!/usr/bin/env bash
# Checks liranet's nuScenes reader against the official devkit: installs nuscenes-devkit from
# PyPI into a cached venv, exports a small simulated dataset with the built `liranet` binary
# (`cargo build --release --workspace` first), prints liranet's stats and dump of it, and runs
# scripts/nuscenes_devkit_check.py on them.
#   LIRANET_CACHE  cache folder for the venv (default ~/.cache/liranet)
#   LIRANET_BIN    the liranet binary (default target/release/liranet)
#   $1             work folder (default build/nuscenes-devkit-check)
set -euo pipefail
cd "$(dirname "$0")/.."
CACHE=${LIRANET_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/liranet}
VENV=$CACHE/nuscenes-devkit-venv
BIN=${LIRANET_BIN:-target/release/liranet}
WORK=${1:-build/nuscenes-devkit-check}
DEVKIT=nuscenes-devkit==1.2.0

if [ ! -x "$BIN" ]; then
  echo "error: $BIN not found; build it with: cargo build --release --workspace" >&2
  exit 2
fi
if ! "$VENV/bin/python" -c "import nuscenes, pyquaternion" 2>/dev/null; then
  echo "== creating $VENV and installing $DEVKIT from PyPI"
  mkdir -p "$CACHE"
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --upgrade pip
  "$VENV/bin/pip" install --quiet "$DEVKIT"
fi

rm -rf "$WORK"
mkdir -p "$WORK"
echo "== exporting two simulated scenes (seeds 3, 4; 4 s) as a nuScenes-format dataset"
"$BIN" simulate --format nuscenes --seed 3 --seconds 4 --scenes 2 --version v1.0-mini --out "$WORK/data"
"$BIN" dataset stats --nuscenes "$WORK/data" --version v1.0-mini > "$WORK/stats.json"
"$BIN" dataset dump --nuscenes "$WORK/data" --version v1.0-mini > "$WORK/dump.json"
echo "== comparing with the devkit"
"$VENV/bin/python" scripts/nuscenes_devkit_check.py --dataroot "$WORK/data" --version v1.0-mini --stats "$WORK/stats.json" --dump "$WORK/dump.json"

# Off the 0.5 s grid: the same tables with every sample timestamp moved by up to ±40 ms (as real
# keyframes are), so liranet's futures are interpolated and checked against the devkit's rows;
# and every 5th instance relabelled as a bicycle, motorcycle or ambulance — `vehicle.` categories
# that are not the paper's vehicles — so the class filter is compared too.
echo "== the same dataset with keyframe times off the grid and non-vehicle 'vehicle.' classes (version v1.0-jitter)"
cp -r "$WORK/data/v1.0-mini" "$WORK/data/v1.0-jitter"
"$VENV/bin/python" - "$WORK/data/v1.0-jitter" <<'PY'
import json, os, sys
d = sys.argv[1]
load = lambda t: json.load(open(os.path.join(d, t + ".json")))
save = lambda t, v: json.dump(v, open(os.path.join(d, t + ".json"), "w"), indent=0)
s = load("sample")
for i, r in enumerate(s):
    r["timestamp"] += ((i * 7919) % 81 - 40) * 1000
save("sample", s)
cat = {c["name"]: c["token"] for c in load("category")}
others = ["vehicle.bicycle", "vehicle.motorcycle", "vehicle.emergency.ambulance"]
inst = load("instance")
for i, r in enumerate(inst[::5]):
    r["category_token"] = cat[others[i % 3]]
save("instance", inst)
PY
"$BIN" dataset stats --nuscenes "$WORK/data" --version v1.0-jitter > "$WORK/stats_jitter.json"
"$BIN" dataset dump --nuscenes "$WORK/data" --version v1.0-jitter > "$WORK/dump_jitter.json"
"$VENV/bin/python" scripts/nuscenes_devkit_check.py --dataroot "$WORK/data" --version v1.0-jitter --stats "$WORK/stats_jitter.json" --dump "$WORK/dump_jitter.json"
