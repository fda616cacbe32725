#!/usr/bin/env python3
"""Groups a `perf record -g` profile of liranet's dense forward by op kind (issue 12, scope 2;
the results and the commands are in docs/PROFILE.md).

Input: the text of `perf script -F tid,time,ip,sym,symoff,dso` of a recording of
`target/release/examples/forward_dump --time-only` (cpu-clock, `--call-graph dwarf`), and that
run's `timings.json` (for the number of forwards in the sampled window and the median).

Each sample is classified by its leaf frame and callers. Two burn-flex functions hold several
op kinds inlined into one symbol, and are split by the sampled instruction's offset in the
function (found with `perf annotate`; valid for burn-flex 0.22.1 as built by this workspace's
release profile; re-check with `perf annotate` after a toolchain or burn update — the script
prints how many samples fell outside the known ranges):
- `burn_flex::ops::conv::conv3d_f32` (main thread, serial): the NCHW -> NHWC input copy loop,
  the per-call weight re-layout loop, the rest;
- the tile closure of `conv3d_impl` (the `FnMut::call_mut` that calls `conv::gemm_f32`): the
  im2col patch gather and the scatter of the gemm tile back into the NCHW output.

Output: a markdown table per op kind with the share of on-CPU samples, the part on the main
thread (which runs while the rayon workers wait: serial time), the on-CPU ms per forward, and
an implied share of the median forward under a 2-core model (main-thread time counts fully,
worker time half: two workers run side by side).

Usage:
  perf script -i perf.data -F tid,time,ip,sym,symoff,dso > perf.txt
  python3 benches/profile/perf_op_kinds.py perf.txt timings.json [--median MS] [--fine]
"""

import argparse
import collections
import json
import re

# Offsets (bytes from the function start perf reports) of the inlined loops; see the docstring.
CONV3D_NHWC_COPY = (0x2EC0, 0x2FC0)
CONV3D_WEIGHT_RELAYOUT = (0x2B80, 0x2C40)
TILE_SCATTER = (0x4E0, 0x570)
TILE_IM2COL = (0x860, 0xB70)

FRAME = re.compile(r"\s*([0-9a-f]+)\s+(.*?)(\+0x([0-9a-f]+))?\s+\((.*)\)\s*$")


def samples(path):
    cur = None
    with open(path, errors="replace") as f:
        for line in f:
            if not line.strip():
                if cur:
                    yield cur
                cur = None
                continue
            if not line.startswith("\t") and not line.startswith("        "):
                parts = line.split()
                cur = {"tid": int(parts[0]), "t": float(parts[1].rstrip(":")), "stack": []}
                continue
            m = FRAME.match(line)
            if m and cur is not None:
                ip = int(m.group(1), 16)
                off = int(m.group(4), 16) if m.group(4) else 0
                # (ip, symbol, dso, function start)
                cur["stack"].append((ip, m.group(2), m.group(5), ip - off))
    if cur:
        yield cur


GROUPS = [
    ("gemm kernels (FMA microkernels)", ["gemm: microkernel"]),
    ("gemm packing + driver (pack_lhs of the im2col tile, dispatch)", ["gemm: packing", "gemm: driver"]),
    ("im2col (patch gather into the 512-output tile)", ["im2col"]),
    ("layout: NCHW -> NHWC input copy (serial, every 3x3 conv)", ["layout: nchw->nhwc"]),
    ("layout: gemm tile -> NCHW output scatter", ["layout: tile->nchw"]),
    ("layout: other (weight re-layout per call, to_contiguous, Bytes re-align, memcpy)", ["layout: weights", "copies"]),
    ("allocation: zero-filled Vecs + malloc/free (+ page faults)", ["allocation"]),
    ("small-channel direct conv loop (map_stem1, radar_down1/2)", ["conv: small-channel"]),
    ("conv bias add (serial)", ["conv: bias"]),
    ("upsampling (nearest interpolate)", ["upsampling"]),
    ("concatenation (cat)", ["concatenation"]),
    ("elementwise relu / add", ["elementwise"]),
    ("radar MLP + scatter (serial)", ["radar"]),
    ("rayon scheduling / idle / wake-ups (user + kernel)", ["rayon"]),
    ("kernel interrupts / ticks", ["kernel"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("perf_txt")
    ap.add_argument("timings_json")
    ap.add_argument("--median", type=float, help="median forward to scale to, ms (default: the timings file's)")
    ap.add_argument("--fine", action="store_true", help="also print the fine categories")
    a = ap.parse_args()

    S = list(samples(a.perf_txt))
    if not S:
        raise SystemExit("no samples")
    main_tid = min(s["tid"] for s in S)  # the process's first thread: the one that runs forward
    tile = conv = None
    for s in S:
        st = s["stack"]
        for i, f in enumerate(st):
            if "call_mut" in f[1] and i > 0 and "conv::gemm_f32" in st[i - 1][1]:
                tile = f[3]
            if f[1] == "burn_flex::ops::conv::conv3d_f32":
                conv = f[3]
        if tile and conv:
            break
    unknown_offsets = collections.Counter()

    def has(st, *keys):
        return any(any(k in f[1] for k in keys) for f in st)

    def classify(s):
        st = s["stack"]
        if not st:
            return "other: no stack"
        leaf = st[0]
        L = leaf[1]
        names = [f[1] for f in st]
        joined = " | ".join(names)
        if not any(k in joined for k in ("burn", "gemm", "rayon", "LiRaNet", "liranet::model")) and any(k in joined for k in ("liranet_tools::sim", "Pipeline", "forward_dump::main")):
            return "outside forward"
        if any(k in joined for k in ("liranet::model::radar", "modules::linear", "ops::matmul", "select_add", "gather_scatter")):
            return "radar"
        if leaf[0] >= 0xFFFFFFFF00000000:
            if has(st, "page_fault", "handle_mm_fault", "clear_page", "do_anonymous_page", "munmap", "mmap", "madvise", "brk"):
                return "allocation: page faults / mmap (kernel)"
            if has(st, "futex", "sched_yield", "schedule") and not has(st, "irqentry_exit", "sysvec", "asm_common_interrupt"):
                return "rayon: idle / futex / yield (kernel)"
            return "kernel: interrupts, ticks"
        if "gemm_f32::microkernel" in L:
            return "gemm: microkernel (FMA)"
        if "pack_operands" in L or ("vectorize" in L and "gemm_common" in L) or (len(st) > 1 and "pack_operands" in st[1][1]):
            return "gemm: packing (pack_lhs/rhs)"
        if L.startswith("gemm") or ("LocalKey" in L and len(st) > 1 and "gemm" in st[1][1]) or "par_for_each" in L:
            return "gemm: driver / dispatch"
        callers = " ".join(names[1:4])
        if any(k in L for k in ("memset", "calloc", "malloc", "free", "alloc_zeroed", "__rdl_alloc", "_int_", "rust_no_alloc", "tcache", "unlink_chunk", "memalign")):
            if "conv::gemm_f32" in callers:
                return "allocation: gemm result Vec zero-fill (per tile)"
            if any(f[3] == tile for f in st[1:3]):
                return "allocation: im2col tile Vec zero-fill (per tile)"
            if "conv3d_f32" in callers:
                return "allocation: conv output / NHWC copy zero-fill (serial)"
            if "FlexTensor::empty" in callers:
                return "allocation: FlexTensor::empty zero-fill"
            return "allocation: other malloc/free"
        if "memcpy" in L or "memmove" in L:
            if "cat::cat" in callers:
                return "concatenation (cat)"
            if "interpolate" in callers:
                return "upsampling (nearest)"
            if "Bytes" in callers:
                return "copies: Bytes re-alignment"
            return "copies: other memcpy"
        if leaf[3] == tile:
            off = leaf[0] - leaf[3]
            if TILE_SCATTER[0] <= off < TILE_SCATTER[1]:
                return "layout: tile->nchw scatter"
            if not TILE_IM2COL[0] <= off < TILE_IM2COL[1]:
                unknown_offsets["tile closure"] += 1
            return "im2col (patch gather)"
        if leaf[3] == conv:
            off = leaf[0] - leaf[3]
            if CONV3D_NHWC_COPY[0] <= off < CONV3D_NHWC_COPY[1]:
                return "layout: nchw->nhwc input copy (serial)"
            if CONV3D_WEIGHT_RELAYOUT[0] <= off < CONV3D_WEIGHT_RELAYOUT[1]:
                return "layout: weights re-layout (per call)"
            unknown_offsets["conv3d_f32"] += 1
            return "other: conv3d_f32 serial code"
        if "macerator" in L:
            c1 = names[1] if len(names) > 1 else ""
            if "conv3d_f32" in c1:
                return "conv: bias add (serial)"
            if "unary_op" in joined or "relu" in joined:
                return "elementwise: relu"
            if "binary_op" in joined or "add_inplace" in joined:
                return "elementwise: add"
            if "call_mut" in c1:
                return "conv: small-channel direct loop"
            return "elementwise: other simd"
        if "unary_op" in L or "relu" in L:
            return "elementwise: relu"
        if "binary_op" in L or "zip_apply" in L:
            return "elementwise: add"
        if "interpolate" in L:
            return "upsampling (nearest)"
        if "cat::cat" in L:
            return "concatenation (cat)"
        if "copy_2d_tiled" in L or "contiguous" in L:
            return "copies: to_contiguous"
        if any(k in L for k in ("rayon", "crossbeam", "ForEachConsumer", "LocalKey", "yield", "syscall", "Condvar")):
            return "rayon: scheduling / spin"
        return "other: " + L[:60]

    cls = collections.defaultdict(lambda: [0, 0, 0])  # total, main, workers
    for s in S:
        k = classify(s)
        e = cls[k]
        e[0] += 1
        e[1 if s["tid"] == main_tid else 2] += 1
    cls.pop("outside forward", None)

    t = json.load(open(a.timings_json))
    median = a.median if a.median else t["median_ms"]
    ts = [s["t"] for s in S]
    window_s = max(ts) - min(ts)
    nfwd = window_s * 1e3 / t["mean_ms"]
    tot = sum(v[0] for v in cls.values())
    M = sum(v[1] for v in cls.values())
    W = sum(v[2] for v in cls.values())
    threads = len({s["tid"] for s in S})
    model = M + W / 2
    print(f"{tot} samples in the forward ({M} main thread, {W} rayon workers, {threads} threads) over {window_s:.2f} s, ~{nfwd:.0f} forwards (mean {t['mean_ms']:.2f} ms); median {median:.2f} ms")
    for k, v in unknown_offsets.items():
        print(f"note: {v} samples in {k} outside the known loop offsets (re-check with perf annotate)")
    print()
    print("| op kind | share of on-CPU samples | of which main thread (serial) | share of the 2-core model | implied ms of the median forward |")
    print("| --- | ---: | ---: | ---: | ---: |")
    rows = []
    used = set()
    for name, prefixes in GROUPS:
        ks = [k for k in cls if any(k.startswith(p) for p in prefixes) and k not in used]
        used.update(ks)
        rows.append((name, [cls[k] for k in ks]))
    rows.append(("other (tensor bookkeeping, read-back, malloc internals)", [v for k, v in cls.items() if k not in used]))
    rows = [(n, sum(v[0] for v in vs), sum(v[1] for v in vs), sum(v[2] for v in vs)) for n, vs in rows]
    rows.sort(key=lambda r: -(r[2] + r[3] / 2))
    for n, c, m, w in rows:
        share = (m + w / 2) / model
        print(f"| {n} | {100 * c / tot:.1f} % | {100 * m / max(c, 1):.0f} % | {100 * share:.1f} % | {share * median:.2f} |")
    print(f"| **total** | 100 % | {100 * M / tot:.0f} % | 100 % | {median:.2f} |")
    if a.fine:
        print()
        print("| fine category | share of on-CPU samples | main | workers | share of the 2-core model |")
        print("| --- | ---: | ---: | ---: | ---: |")
        for k, v in sorted(cls.items(), key=lambda kv: -(kv[1][1] + kv[1][2] / 2)):
            if v[0] >= 0.001 * tot:
                print(f"| {k} | {100 * v[0] / tot:.2f} % | {v[1]} | {v[2]} | {100 * (v[1] + v[2] / 2) / model:.1f} % |")


if __name__ == "__main__":
    main()
