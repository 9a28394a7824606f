#!/usr/bin/env bash
# Held-out quality of the tabular agent under candidate settings, as BENCHMARKS.md's quality table
# measures it: `train --agent tabular --episodes 50000 --config CFG --seed S [SETTINGS]`, then
# `evaluate --policy RUN/policy.json --episodes 1000` (held-out seeds), on builtin:takeoff and
# builtin:takeoff-hard, for each seed. One line per candidate: its settings, the bound fraction
# of each seed on each task, the means and the lowest of each task.
# A candidate is one argument: the `--set` settings separated by spaces ("" for the defaults).
# Usage: bench/tabular_sweep.sh [BUILD_DIR] "envs=64" "envs=96 alpha=0.3" ...
# Environment: SEEDS (default "0 1 2", the seeds of BENCHMARKS.md's tables), THREADS (default 1; changes the speed only).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift $(( $# > 0 ? 1 : 0 ))
seeds=${SEEDS:-0 1 2}
threads=${THREADS:-1}
base=$(mktemp -d "$( [ -d /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}" )/tabular-sweep.XXXXXX")
trap 'rm -rf "$base"' EXIT
fraction() { sed -n 's/.*"bound_fraction": \([0-9.eE+-]*\).*/\1/p'; }
for cand in "$@"; do
  sets=()
  for kv in $cand; do sets+=(--set "$kv"); done
  line="[${cand:-defaults}]"
  for cfg in takeoff takeoff-hard; do
    fr=()
    for s in $seeds; do
      "$build/bin/train" --agent tabular --episodes 50000 --config "builtin:$cfg" --seed "$s" \
        --threads "$threads" --out "$base/run" --quiet --overwrite "${sets[@]}" >/dev/null
      fr+=("$("$build/bin/evaluate" --policy "$base/run/policy.json" --episodes 1000 --json | fraction)")
    done
    line+=" $cfg: $(printf '%.4f ' "${fr[@]}")$(printf '%s\n' "${fr[@]}" |
      awk '{s += $1; if (NR == 1 || $1 < m) m = $1} END {printf "mean %.4f min %.4f", s / NR, m}')"
  done
  echo "$line"
done
