#!/usr/bin/env bash
# The in-run ratio of the vector API (one thread) to bench's reference (the same environments one
# at a time through rg_env_step), over RUNS runs of `bench --vec-only --reference`: each run
# alternates the two loops in 16 rounds, so a change of the machine's load biases neither; prints
# every run's ratio and the median. With a second BUILD_DIR the runs of the two builds are
# interleaved (before/after comparisons).
# Usage: bench/ratio.sh [BUILD_DIR] [RUNS] [OTHER_BUILD_DIR]   (defaults: build 5)
#        CONFIG=FILE bench/ratio.sh ...   (default builtin:takeoff; single precision:
#        bench/precision_config.sh single > FILE)
set -euo pipefail
cd "$(dirname "$0")/.."
builds=("${1:-build}")
runs=${2:-5}
[ -n "${3:-}" ] && builds+=("$3")
declare -A all
for ((r = 0; r < runs; r++)); do
  for b in "${builds[@]}"; do
    ratio=$("$b/bin/bench" --vec-only --reference --steps 8000000 --config "${CONFIG:-builtin:takeoff}" --json | sed 's/.*"ratio": \([0-9.]*\).*/\1/')
    echo "$b run $((r + 1)): $ratio"
    all[$b]="${all[$b]:-} $ratio"
  done
done
for b in "${builds[@]}"; do
  echo "$b: median ratio $(echo ${all[$b]} | tr ' ' '\n' | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}') over $runs runs"
done
