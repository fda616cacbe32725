#!/usr/bin/env python3
"""Summarises tests/c/alloc_trace.c's table: the steady-state rate of large allocations, in all
and per call site (symbolised with addr2line against an unstripped copy of the library when its
build id matches the traced one), and optionally gates the total.

    alloc_report.py TRACE_FILE [--symbols UNSTRIPPED.so --traced INSTALLED.so] [--top N] [--gate-mb-s X]
"""
import argparse
import re
import subprocess
import sys


def build_id(path):
    try:
        out = subprocess.run(["readelf", "-n", path], capture_output=True, text=True).stdout
    except OSError:
        return None
    m = re.search(r"Build ID: ([0-9a-f]+)", out)
    return m.group(1) if m else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trace")
    ap.add_argument("--symbols", help="an unstripped libliranet.so of the same build")
    ap.add_argument("--traced", help="the library the traced process loaded (for the build-id check)")
    ap.add_argument("--top", type=int, default=12)
    ap.add_argument("--gate-mb-s", type=float, help="fail when the steady rate exceeds this many MB/s")
    a = ap.parse_args()

    lines = open(a.trace).read().splitlines()
    head = dict(re.findall(r"(\w+) ([0-9.]+)", lines[0]))
    steady_s = float(head["steady_s"])
    sites = []
    for ln in lines[1:]:
        m = re.match(r"site (\d+) (\d+) (\d+) (\d+) (\d+) (\d+) :(.*)", ln)
        if m:
            c, b, sc, sb, mn, mx = map(int, m.groups()[:6])
            sites.append((sc, sb, c, b, mn, mx, m.group(7).split()))

    # Names are a convenience: without addr2line, or with a library of another build, the sites
    # are printed as module+offset and the gate is the same.
    names = {}
    sym_id = build_id(a.symbols) if a.symbols else None
    if sym_id and (a.traced is None or build_id(a.traced) == sym_id):
        offs = sorted({f.split("+", 1)[1] for s in sites for f in s[6] if f.startswith("libliranet")})
        try:
            out = subprocess.run(["addr2line", "-f", "-C", "-e", a.symbols] + offs, capture_output=True, text=True).stdout.split("\n") if offs else []
        except OSError:
            out = []
        if len(out) >= 2 * len(offs):
            for i, o in enumerate(offs):
                names[o] = re.sub(r"::h[0-9a-f]{16}$", "", out[2 * i])

    def owner(frames):
        shown = []
        for f in frames:
            mod, _, off = f.partition("+")
            if mod.startswith("libliranet"):
                n = names.get(off, f)
                if re.match(r"(alloc|core|std|__rust|<alloc|<core|<std|rayon)", n):
                    continue
                shown.append(n[:90])
            elif not mod.startswith(("libc", "liblr_alloc_trace", "ld-linux")):
                shown.append(f)
            if len(shown) == 2:
                break
        return " < ".join(shown) or "?"

    groups = {}
    for sc, sb, c, b, mn, mx, fr in sites:
        key = "matrixmultiply (packing buffers)" if any("matrixmultiply" in names.get(f.partition("+")[2], "") for f in fr) else owner(fr)
        g = groups.setdefault(key, [0, 0, mn, mx])
        g[0] += sc
        g[1] += sb
        g[2] = min(g[2], mn)
        g[3] = max(g[3], mx)
    tot_c = sum(g[0] for g in groups.values())
    tot_b = sum(g[1] for g in groups.values())
    rate = tot_b / 1e6 / steady_s if steady_s > 0 else 0.0
    print(f"alloc_trace: steady {steady_s:.0f} s, allocations of >= {int(float(head['min_bytes']))} bytes: "
          f"{tot_c / max(steady_s, 1e-9):.1f}/s, {rate:.2f} MB/s (dropped {head['dropped']})")
    for k, (c, b, mn, mx) in sorted(groups.items(), key=lambda kv: -kv[1][1])[: a.top]:
        if c:
            print(f"  {c / steady_s:8.1f}/s {b / 1e6 / steady_s:8.2f} MB/s  {mn}-{mx} B  {k}")
    if int(float(head["dropped"])) > 0:
        print(f"alloc_trace: FAIL: {head['dropped']} allocations found the tracer's table full (not counted)")
        return 1
    if a.gate_mb_s is not None and rate > a.gate_mb_s:
        print(f"alloc_trace: FAIL: {rate:.2f} MB/s of large allocations in steady state, gate {a.gate_mb_s} MB/s")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
