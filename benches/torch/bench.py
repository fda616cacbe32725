"""Times the PyTorch replica's dense forward (lidar, radar, map → detection map and backbone
features: what liranet's `LiRaNet::forward` computes) on a forward dump's inputs.

    python benches/torch/bench.py DUMP_DIR [--iters 100] [--rounds 5] [--warmup 10] [--threads 2] [--no-compile] [--json OUT.json]

Variants: eager NCHW, eager channels-last (model and inputs in torch.channels_last), and
torch.compile (inductor, default mode, NCHW inputs) when it works here. Each: `--warmup`
untimed forwards, then `--iters` timed ones under torch.inference_mode(), taken in `--rounds`
interleaved rounds (every variant runs iters/rounds forwards per round, so that a change in the
machine's load falls on all of them alike); median and p99 (nearest rank, as the Rust side).
Each variant's detection map is checked against the dump's (max abs diff printed) so a timing
never stands for a wrong result.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
import traceback
from pathlib import Path

import numpy as np
import torch

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import replica  # noqa: E402


def percentile(sorted_ms, q):
    return sorted_ms[int(round((len(sorted_ms) - 1) * q))]


def timed(fn, iters):
    ms = []
    with torch.inference_mode():
        for _ in range(iters):
            t0 = time.perf_counter()
            fn()
            ms.append((time.perf_counter() - t0) * 1e3)
    return ms


def summary(ms, warmup):
    ms = sorted(ms)
    return {"median_ms": percentile(ms, 0.5), "p99_ms": percentile(ms, 0.99), "mean_ms": statistics.fmean(ms), "min_ms": ms[0], "max_ms": ms[-1], "iters": len(ms), "warmup": warmup}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("--weights")
    ap.add_argument("--iters", type=int, default=100)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-compile", action="store_true")
    ap.add_argument("--json")
    args = ap.parse_args()
    assert args.iters >= 50, "at least 50 timed iterations"
    torch.set_num_threads(args.threads)

    tensors, manifest = replica.load_dump(args.dump)
    weights = Path(args.weights or manifest["model"])
    if not weights.is_absolute() and not weights.exists():
        weights = Path(__file__).resolve().parents[2] / weights
    lidar, radar, map_ = replica.dump_inputs(tensors, manifest)
    ref_det = tensors["det"]

    def det_diff(out):
        return float(np.max(np.abs(out[0].contiguous().numpy().astype(np.float64) - ref_det)))

    variants = []
    net = replica.build(weights)[0]
    variants.append(("torch eager NCHW", net, lidar, map_))
    cl = replica.build(weights)[0].to(memory_format=torch.channels_last)
    variants.append(("torch eager channels-last", cl, lidar.contiguous(memory_format=torch.channels_last), map_.contiguous(memory_format=torch.channels_last)))
    if not args.no_compile:
        variants.append(("torch.compile (inductor)", "compile", lidar, map_))

    # Set-up, first call (compilation) and warm-up per variant.
    ready = []  # (name, timed callable)
    rows = {}
    for name, model, li, ma in variants:
        try:
            note = ""
            if model == "compile":
                t0 = time.perf_counter()
                model = torch.compile(replica.build(weights)[0])
                with torch.inference_mode():
                    out = model(li, radar, ma)
                note = f"compiled in {time.perf_counter() - t0:.0f} s"
            else:
                with torch.inference_mode():
                    out = model(li, radar, ma)
            diff = det_diff(out)
            fn = (lambda model, li, ma: lambda: model(li, radar, ma))(model, li, ma)
            timed(fn, args.warmup)
            ready.append((name, fn))
            rows[name] = {"impl": name, "det_max_abs_diff": diff, "note": note, "ms": []}
            print(f"{name}: ready (det max abs diff {diff:.2e}) {note}", flush=True)
        except Exception as e:  # torch.compile may lack a compiler or fail on this machine
            traceback.print_exc()
            rows[name] = {"impl": name, "error": f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"[:300]}
            print(f"{name}: FAILED: {rows[name]['error']}", flush=True)
    # Interleaved timed rounds.
    per_round = [args.iters // args.rounds + (1 if k < args.iters % args.rounds else 0) for k in range(args.rounds)]
    for n in per_round:
        for name, fn in ready:
            rows[name]["ms"].extend(timed(fn, n))
    out_rows = []
    for name, _, _, _ in variants:
        r = rows[name]
        if "ms" in r:
            ms = r.pop("ms")
            r.update(summary(ms, args.warmup))
            r["rounds"] = args.rounds
            print(f"{name}: median {r['median_ms']:.2f} ms, p99 {r['p99_ms']:.2f} ms", flush=True)
        out_rows.append(r)
    rows = out_rows

    print()
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, {args.iters} iterations in {args.rounds} interleaved rounds after {args.warmup} warm-up")
    print(f"| {'implementation':28s} | median ms | p99 ms |")
    print(f"| {'-' * 28} | --------- | ------ |")
    for r in rows:
        if "error" in r:
            print(f"| {r['impl']:28s} | failed: {r['error'][:60]} |")
        else:
            print(f"| {r['impl']:28s} | {r['median_ms']:9.2f} | {r['p99_ms']:6.2f} |")
    if args.json:
        Path(args.json).write_text(json.dumps({"torch": torch.__version__, "threads": torch.get_num_threads(), "rows": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
