"""Equality check: the PyTorch replica (replica.py) against liranet's own forward, on the inputs
and outputs dumped by tools/examples/forward_dump.rs.

    python benches/torch/check.py DUMP_DIR [--weights FILE] [--tol 1e-4] [--json OUT.json]

Runs the replica in eager NCHW and channels-last (the layouts bench.py times) and asserts, for
each, max |torch - liranet| <= tol on every output: the detection map, the backbone features,
and the trajectory header's waypoints and mode logits on the dumped ROIs. Exits 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import replica  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump", help="folder written by forward_dump")
    ap.add_argument("--weights", help="weights file (default: the dump's manifest's model, from the repository root)")
    ap.add_argument("--tol", type=float, default=1e-4)
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    torch.set_num_threads(2)

    tensors, manifest = replica.load_dump(args.dump)
    weights = Path(args.weights or manifest["model"])
    if not weights.is_absolute() and not weights.exists():
        weights = Path(__file__).resolve().parents[2] / weights
    net, cfg, used = replica.build(weights)
    file_tensors, _ = replica.read_safetensors(weights)
    print(f"replica of {weights}: {len(used)}/{len(file_tensors)} tensors used, shapes checked; network config from the file: {json.dumps(manifest['network'])}")
    assert len(used) == len(file_tensors)
    assert all(cfg[k] == v for k, v in manifest["network"].items() if k in cfg and v is not None), "dump and weights configs differ"

    lidar, radar, map_ = replica.dump_inputs(tensors, manifest)
    rois = tensors["traj.rois"]
    r = manifest.get("radar")
    if r:
        print(f"inputs: lidar {list(lidar.shape)}, map {list(map_.shape)}, radar {r['active']} active cells, slots per sweep {r['slots_per_sweep']}; {len(rois)} ROIs ({manifest['rois']['decoded']} decoded)")
    else:
        print(f"inputs: lidar {list(lidar.shape)}, map {list(map_.shape)}, radar off; {len(rois)} ROIs ({manifest['rois']['decoded']} decoded)")

    results = {}
    ok = True
    for layout in ("eager NCHW", "eager channels-last"):
        m, li, ma = net, lidar, map_
        if layout == "eager channels-last":
            m = replica.build(weights)[0].to(memory_format=torch.channels_last)
            li, ma = lidar.contiguous(memory_format=torch.channels_last), map_.contiguous(memory_format=torch.channels_last)
        with torch.inference_mode():
            det, feats = m(li, radar, ma)
            wp, logits = m.trajectories(feats, manifest["extent"], rois)
        got = {"det": det, "features": feats, "traj.waypoints": wp, "traj.mode_logits": logits}
        row = {}
        for name, t in got.items():
            ref = tensors[name]
            t = t.contiguous().numpy()
            assert t.shape == ref.shape, f"{name}: torch {t.shape}, liranet {ref.shape}"
            diff = float(np.max(np.abs(t.astype(np.float64) - ref.astype(np.float64)))) if ref.size else 0.0
            scale = float(np.max(np.abs(ref))) if ref.size else 0.0
            row[name] = {"max_abs_diff": diff, "max_abs_value": scale, "shape": list(ref.shape)}
            good = diff <= args.tol
            ok &= good
            print(f"  {layout:20s} {name:17s} {str(list(ref.shape)):20s} max|ref| {scale:10.4g}   max abs diff {diff:.3e}   {'ok' if good else 'FAIL'} (tol {args.tol:g})")
        results[layout] = row
    if args.json:
        Path(args.json).write_text(json.dumps({"weights": str(weights), "tensors_used": len(used), "tol": args.tol, "results": results}, indent=2) + "\n")
    print("check: " + ("all outputs equal within tolerance" if ok else "MISMATCH"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
