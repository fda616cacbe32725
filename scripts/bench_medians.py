#!/usr/bin/env python3
"""Prints the median of every criterion benchmark under target/criterion as a markdown table."""
import json
import pathlib

root = pathlib.Path(__file__).resolve().parent.parent / "target" / "criterion"
rows = []
for est in sorted(root.glob("**/new/estimates.json")):
    bench = json.loads((est.parent / "benchmark.json").read_text())
    med = json.loads(est.read_text())["median"]
    ns = med["point_estimate"]
    lo, hi = med["confidence_interval"]["lower_bound"], med["confidence_interval"]["upper_bound"]
    unit, div = ("ms", 1e6) if ns >= 1e6 else ("µs", 1e3)
    rows.append((bench["full_id"], f"{ns / div:.3f} {unit}", f"[{lo / div:.3f}, {hi / div:.3f}]"))
print("| benchmark | median | 95% CI of the median |")
print("|---|---|---|")
for r in rows:
    print(f"| `{r[0]}` | {r[1]} | {r[2]} |")
pct = sorted(root.glob("**/percentiles.json"))
if pct:
    print()
    print("| benchmark | runs | p50 | p99 |")
    print("|---|---|---|---|")
    for p in pct:
        d = json.loads(p.read_text())
        name = p.parent.relative_to(root).as_posix()
        print(f"| `{name}` | {d['runs']} | {d['p50_ms']:.2f} ms | {d['p99_ms']:.2f} ms |")
