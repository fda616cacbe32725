#!/usr/bin/env bash
# The PyTorch side-by-side, end to end, in one window (benches/torch/README.md):
#   venv → forward dump (liranet) → equality check → PyTorch timings → liranet timing → one table.
#
#   bash benches/torch/run.sh [WEIGHTS]            (default models/liranet-compact.safetensors)
#
# Environment:
#   LIRANET_TORCH_OUT     output folder (default target/torch-bench)
#   LIRANET_TORCH_ITERS   timed iterations per implementation (default 100, at least 50)
#   LIRANET_TORCH_NICE    command prefix for every step, e.g. "nice -n 10" on a shared machine
#   LIRANET_TORCH_NO_BUILD=1  use the built target/release/examples/forward_dump as it is
#   LIRANET_TORCH_NO_COMPILE=1  skip torch.compile
#   LIRANET_TORCH_VENV    the venv (default ~/.cache/liranet/torch-venv; made by make_venv.sh)
# Both sides run on 2 threads (torch.set_num_threads(2); RAYON_NUM_THREADS=2 for burn-flex).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
cd "$ROOT"
WEIGHTS="${1:-models/liranet-compact.safetensors}"
OUT="${LIRANET_TORCH_OUT:-target/torch-bench}"
ITERS="${LIRANET_TORCH_ITERS:-100}"
NICE="${LIRANET_TORCH_NICE:-}"
VENV="${LIRANET_TORCH_VENV:-$HOME/.cache/liranet/torch-venv}"
PY="$VENV/bin/python"
export RAYON_NUM_THREADS=2 PYTHONDONTWRITEBYTECODE=1

echo "== venv"
LIRANET_TORCH_VENV="$VENV" bash "$HERE/make_venv.sh"

if [ "${LIRANET_TORCH_NO_BUILD:-0}" != 1 ]; then
    echo "== build (the project's one build configuration)"
    $NICE cargo build --release --workspace --all-targets
fi
DUMP_BIN=target/release/examples/forward_dump
[ -x "$DUMP_BIN" ] || { echo "run.sh: $DUMP_BIN missing: cargo build --release --workspace --all-targets" >&2; exit 1; }

rm -rf "$OUT"
mkdir -p "$OUT"
{ echo "start: $(date -u +%FT%TZ)"; echo "uptime: $(uptime)"; echo "nproc: $(nproc)"; grep -m1 'model name' /proc/cpuinfo || true; } > "$OUT/machine.txt"
cat "$OUT/machine.txt"

echo "== dump: liranet forward on a simulated scene ($WEIGHTS)"
$NICE "$DUMP_BIN" --model "$WEIGHTS" --out "$OUT/dump" --iters "$ITERS"

echo "== check: PyTorch replica vs liranet"
$NICE "$PY" "$HERE/check.py" "$OUT/dump" --json "$OUT/check.json"

echo "== bench: PyTorch (2 threads)"
COMPILE_FLAG=()
[ "${LIRANET_TORCH_NO_COMPILE:-0}" = 1 ] && COMPILE_FLAG=(--no-compile)
$NICE "$PY" "$HERE/bench.py" "$OUT/dump" --iters "$ITERS" --threads 2 --json "$OUT/torch.json" "${COMPILE_FLAG[@]}"

echo "== bench: liranet (native engine, then burn-flex; same inputs, right after)"
$NICE "$DUMP_BIN" --model "$WEIGHTS" --out "$OUT/rust" --iters "$ITERS" --time-only --engine native
$NICE "$DUMP_BIN" --model "$WEIGHTS" --out "$OUT/rust-burn" --iters "$ITERS" --time-only --engine burn
echo "end uptime: $(uptime)" >> "$OUT/machine.txt"

echo "== summary"
"$PY" - "$OUT" <<'PYEOF'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
dump = json.loads((out / "dump" / "manifest.json").read_text())
first = dump["timings"]
second = json.loads((out / "rust" / "timings.json").read_text())
burn = json.loads((out / "rust-burn" / "timings.json").read_text())
torch_rows = json.loads((out / "torch.json").read_text())
check = json.loads((out / "check.json").read_text())
machine = (out / "machine.txt").read_text().strip().splitlines()
cl = next((r for r in torch_rows["rows"] if r["impl"] == "torch eager channels-last" and "error" not in r), None)
def stats(ms):
    ms = sorted(ms)
    q = lambda p: ms[int(round((len(ms) - 1) * p))]
    return {"median_ms": q(0.5), "p99_ms": q(0.99)}
pooled = stats(first["samples_ms"] + second["samples_ms"])
threads = second["rayon_threads"]
rows = [(f"liranet native ({threads} threads), before + after torch", pooled), ("liranet native, before torch", first), ("liranet native, after torch", second), ("liranet burn-flex (cpu_engine burn), after torch", burn)]
rows += [(r["impl"] + f" ({torch_rows['threads']} threads)", r) for r in torch_rows["rows"]]
lines = []
lines.append(f"weights {dump['model']}; dense forward, {dump['timings']['gflop']:.2f} GFLOP (upper bound: radar MLPs counted on every slot); torch {torch_rows['torch']}")
lines.extend(machine)
worst = {k: max(v["max_abs_diff"] for v in row.values()) for k, row in check["results"].items()}
lines.append("equality (max abs diff over det, features, traj.waypoints, traj.mode_logits): " + ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
lines.append("")
lines.append("| implementation | median ms | p99 ms | median / torch channels-last |")
lines.append("| --- | ---: | ---: | ---: |")
for name, r in rows:
    if "error" in r:
        lines.append(f"| {name} | failed | {r['error'][:80]} | |")
        continue
    ratio = f"{r['median_ms'] / cl['median_ms']:.2f}" if cl else "n/a"
    lines.append(f"| {name} | {r['median_ms']:.2f} | {r['p99_ms']:.2f} | {ratio} |")
text = "\n".join(lines) + "\n"
(out / "summary.md").write_text(text)
(out / "summary.json").write_text(json.dumps({"liranet_pooled": pooled, "liranet_before": {k: first[k] for k in ("median_ms", "p99_ms")}, "liranet_after": {k: second[k] for k in ("median_ms", "p99_ms")}, "liranet_burn": {k: burn[k] for k in ("median_ms", "p99_ms")}, "torch": [{k: r.get(k) for k in ("impl", "median_ms", "p99_ms", "error")} for r in torch_rows["rows"]], "equality": worst}, indent=2) + "\n")
print(text)
PYEOF
echo "run.sh: results in $OUT (summary.md, check.json, torch.json, dump/, rust/)"
