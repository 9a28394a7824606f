#!/usr/bin/env bash
# The default task's share of the machine's arithmetic peak on one thread: the floating-point
# operations of one environment step, counted from the instructions the kernel executed (callgrind,
# which runs the AVX2 variant, then bench/flops.py), two runs of `bench --vec-only` that differ only
# in the number of steps so that start-up cancels, as bench/instructions.sh does; the vector's steps
# per second on one thread (bench, this build, natively: the variant this processor runs); and the
# peak of one core measured by bench/peak.c. Prints one JSON object.
# Usage: bench/flops.sh [BUILD_DIR] [CONFIG] [ENVS]   (defaults: build builtin:takeoff 1024)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cfg=${2:-builtin:takeoff}
envs=${3:-1024}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
count() {
  valgrind --tool=callgrind --dump-instr=yes --compress-pos=no --compress-strings=no \
    --callgrind-out-file="$tmp/cg.$1" "$build/bin/bench" --vec-only --config "$cfg" --envs "$envs" --steps "$1" >/dev/null 2>&1
  python3 bench/flops.py "$tmp/cg.$1"
}
a=$((100 * envs)); b=$((200 * envs))
fa=$(count $a); fb=$(count $b)
cc -O2 -march=native -o "$tmp/peak" bench/peak.c
peak=$("$tmp/peak")
sps=$("$build/bin/bench" --vec-only --config "$cfg" --envs "$envs" --json)
python3 - "$fa" "$fb" "$a" "$b" "$peak" "$sps" "$cfg" "$envs" <<'PY'
import json, sys
fa, fb = json.loads(sys.argv[1]), json.loads(sys.argv[2])
a, b = int(sys.argv[3]), int(sys.argv[4])
peak, sps = json.loads(sys.argv[5]), json.loads(sys.argv[6])["steps_per_second"]
flops = (fb["flops"] - fa["flops"]) / (b - a)
ins = (fb["instructions"] - fa["instructions"]) / (b - a)
kinds = {k: round((fb["by_kind"].get(k, 0) - fa["by_kind"].get(k, 0)) / (b - a), 1) for k in fb["by_kind"]}
achieved = flops * sps / 1e9
print(json.dumps({"config": sys.argv[7], "envs": int(sys.argv[8]), "flops_per_step": round(flops, 1),
                  "instructions_per_step": round(ins, 1), "flops_by_kind": kinds, "steps_per_second": sps,
                  "gflops": round(achieved, 2), "peak_gflops": peak["peak_gflops"], "peak_isa": peak["isa"],
                  "fraction_of_peak": round(achieved / peak["peak_gflops"], 4)}))
PY
