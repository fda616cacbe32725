#!/usr/bin/env bash
# valgrind memcheck over the C ABI tests (tests/c) and the C demo (examples_c/demo.c), built
# without sanitizers against an installed liranet (issue 11, point 6):
#
#   scripts/valgrind.sh BUILD_DIR PREFIX
#
# BUILD_DIR gets the build trees (ctest/, examples/), the short scenes (scenes/) and one
# valgrind log per test (logs/); PREFIX is where liranet is installed (cmake --install).
# Every ctest runs under
#   valgrind --tool=memcheck --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite
#            --show-leak-kinds=definite --suppressions=cmake/liranet.supp
# and so do the demo's two modes (its synthetic drive, and a scene replayed with the model). The
# script fails when any of them fails, or when a log reports an error or a definitely lost byte.
#
# The model forward is ~50x slower under memcheck, so the tests that run the model get shorter
# inputs than scripts/test.sh gives them (the same calls, fewer runs): the overtaking scenes are
# 2 s long instead of 5 s, and test_overtake runs the model at every 5th 10 Hz tick only
# (LIRANET_TEST_RUN_EVERY=5: 3 runs per scene, at 1.0, 1.5 and 2.0 s — the last ones after the
# pose, lidar and radar histories have started evicting); the demo replays a 0.8 s scene (3 runs).
# Tests that do not run a liranet binary (package.layout, a cmake script) run natively.
#
# Environment: LIRANET_VALGRIND_JOBS (parallel tests, default 2), LIRANET_VALGRIND_SKIP (a Python
# regex of ctest names to leave out, default none), LIRANET_BIN (the liranet CLI that writes the
# scenes and replays recordings, default target/release/liranet; without it the scene tests and
# the demo replay are left out, with a warning), LIRANET_C_TESTS (the tests' source folder,
# default tests/c: point it at a copy with a deliberately broken test to see the script fail).
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR PREFIX" >&2
  exit 2
fi
cd "$(dirname "$0")/.."
ROOT=$PWD
mkdir -p "$1"
BUILD=$(cd "$1" && pwd)
PREFIX=$(cd "$2" && pwd)
TESTS_SRC=${LIRANET_C_TESTS:-$ROOT/tests/c}
JOBS=${LIRANET_VALGRIND_JOBS:-2}
SKIP=${LIRANET_VALGRIND_SKIP:-}
BIN=${LIRANET_BIN:-$ROOT/target/release/liranet}
MODEL=$ROOT/models/liranet-compact.safetensors
SUPP=$ROOT/cmake/liranet.supp
command -v valgrind >/dev/null || { echo "valgrind not found (apt-get install valgrind)" >&2; exit 1; }
START=$(date +%s)

rm -rf "$BUILD/ctest" "$BUILD/examples" "$BUILD/logs" "$BUILD/scenes"
mkdir -p "$BUILD/logs"
SCENE_ARGS=()
if [ -x "$BIN" ]; then
  for w in overtake-left overtake-right empty; do
    "$BIN" simulate --scripted "$w" --seed 11 --seconds 2 --out "$BUILD/scenes/$w" >/dev/null
  done
  "$BIN" simulate --seed 3 --seconds 0.8 --out "$BUILD/scenes/demo" >/dev/null
  SCENE_ARGS=(-DLIRANET_SCENES="$BUILD/scenes" -DLIRANET_CLI="$BIN")
else
  echo "warning: $BIN not found: the overtaking tests and the demo replay are not run" >&2
fi

echo "== build the C ABI tests and the C demo without sanitizers (Debug: -O0 -g)"
cmake -S "$TESTS_SRC" -B "$BUILD/ctest" -DCMAKE_PREFIX_PATH="$PREFIX" -DLIRANET_SANITIZE=OFF -DCMAKE_BUILD_TYPE=Debug \
  "${SCENE_ARGS[@]}" -DLIRANET_MODEL="$MODEL" >/dev/null
cmake --build "$BUILD/ctest" -j"$JOBS" >/dev/null
cmake -S examples_c -B "$BUILD/examples" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Debug >/dev/null
cmake --build "$BUILD/examples" --target demo_c -j"$JOBS" >/dev/null

ctest --test-dir "$BUILD/ctest" --show-only=json-v1 > "$BUILD/logs/tests.json"
echo "== valgrind memcheck, $JOBS at a time"
rc=0
if python3 - "$BUILD" "$SUPP" "$JOBS" "$SKIP" "$MODEL" "$([ -x "$BIN" ] && echo 1 || echo 0)" <<'EOF'; then
import concurrent.futures, json, os, re, subprocess, sys, time

build, supp, jobs, skip, model, have_scenes = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5], sys.argv[6] == "1"
VALGRIND = ["valgrind", "--tool=memcheck", "--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite",
            "--show-leak-kinds=definite", f"--suppressions={supp}", "--gen-suppressions=all", "--num-callers=40", "-s"]
ctest_dir = os.path.join(build, "ctest")
jobs_list = []  # (name, command, cwd, env, under_valgrind)
skipped = []
for t in json.load(open(os.path.join(build, "logs", "tests.json")))["tests"]:
    name, cmd = t["name"], t["command"]
    if skip and re.search(skip, name):
        skipped.append(name)
        continue
    props = {p["name"]: p["value"] for p in t.get("properties", [])}
    env = dict(os.environ, LIRANET_TEST_RUN_EVERY="5")
    for kv in props.get("ENVIRONMENT", []):
        k, _, v = kv.partition("=")
        env[k] = v
    ours = os.path.realpath(cmd[0]).startswith(os.path.realpath(ctest_dir) + os.sep)
    jobs_list.append((name, cmd, props.get("WORKING_DIRECTORY", ctest_dir), env, ours))
if skipped:
    print(f"left out by LIRANET_VALGRIND_SKIP: {len(skipped)} tests")
demo = os.path.join(build, "examples", "demo_c")
jobs_list.append(("demo_c", [demo], build, dict(os.environ), True))
if have_scenes:
    jobs_list.append(("demo_c.scene", [demo, "--scene", os.path.join(build, "scenes", "demo"), "", model], build, dict(os.environ), True))

def run(job):
    name, cmd, cwd, env, ours = job
    log = os.path.join(build, "logs", name + ".log")
    out = os.path.join(build, "logs", name + ".out")
    full = VALGRIND + [f"--log-file={log}"] + cmd if ours else cmd
    t0 = time.time()
    with open(out, "w") as f:
        rc = subprocess.call(full, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    dt = time.time() - t0
    problems = []
    if rc != 0:
        problems.append(f"exit status {rc}")
    if ours:
        text = open(log).read() if os.path.exists(log) else ""
        m = re.findall(r"ERROR SUMMARY: ([0-9,]+) errors", text)
        if not m:
            problems.append("no ERROR SUMMARY in the log")
        elif any(int(x.replace(",", "")) for x in m):
            problems.append(f"{m[-1]} valgrind errors")
        for x in re.findall(r"definitely lost: ([0-9,]+) bytes", text):
            if int(x.replace(",", "")):
                problems.append(f"{x} bytes definitely lost")
                break
    return name, dt, ours, problems

t0 = time.time()
results = []
# Longest first (the model tests), so that the short ones fill the other slot.
order = sorted(jobs_list, key=lambda j: 0 if j[0].startswith(("recording", "overtake", "demo_c.scene")) else 1)
with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as ex:
    for fut in concurrent.futures.as_completed([ex.submit(run, j) for j in order]):
        name, dt, ours, problems = fut.result()
        results.append((name, dt, problems))
        tag = "FAIL" if problems else ("ok  " if ours else "ok (native)")
        print(f"{tag} {name:45s} {dt:7.1f} s" + (": " + "; ".join(problems) + f" (see {build}/logs/{name}.log)" if problems else ""), flush=True)
failed = [r for r in results if r[2]]
slow = sorted(results, key=lambda r: -r[1])[:5]
print(f"{len(results)} runs under valgrind memcheck in {time.time() - t0:.0f} s wall ({jobs} at a time); slowest: "
      + ", ".join(f"{n} {d:.0f} s" for n, d, _ in slow))
if failed:
    print(f"{len(failed)} failed: " + ", ".join(r[0] for r in failed))
    sys.exit(1)
print("valgrind: 0 errors, no definite leaks")
EOF
  :
else
  rc=$?
fi
echo "valgrind.sh: $(( $(date +%s) - START )) s in all"
exit $rc
