#!/usr/bin/env bash
# Makes the docs' pictures from the tools, into docs/figures/ (or OUT_DIR):
#   linear.gif    the linear policy learned by a short train run, on evaluation episode 0 (seed 0)
#   idle.gif      the idle baseline (never fires the thrusters) on the same episode
#   pd-hard.gif   the PD law on the hard task (random roll, cold-gas budgets shown)
#   and, given PYTHON (an interpreter with rocketgym and matplotlib pip-installed), the plots of
#   docs/figures/plots.sh: learning curves, the paper's situations, the sensitivity study
# Usage: docs/figures/make.sh [BUILD_DIR [OUT_DIR [PYTHON]]]   (default build, docs/figures; builds if needed)
# Every picture is a function of the tools' flags: running it twice gives the same bytes.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-docs/figures}
[ -x "$build/bin/evaluate" ] || { cmake -S . -B "$build" >/dev/null && cmake --build "$build" -j"$(nproc)" >/dev/null; }
bin=$build/bin
size=256
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin/train" --agent linear --episodes 20000 --seed 1 --out "$tmp/linear" --quiet >/dev/null
"$bin/evaluate" --policy "$tmp/linear/policy.json" --episodes 100 --video "$out/linear.gif" --video-size $size >/dev/null
"$bin/evaluate" --baseline idle --config builtin:takeoff --episodes 100 --video "$out/idle.gif" --video-size $size >/dev/null
"$bin/evaluate" --baseline pd --config builtin:takeoff-hard --episodes 100 --video "$out/pd-hard.gif" --video-size $size >/dev/null
ls -l "$out"/*.gif >&2
if [ -n "${3:-}" ]; then
  docs/figures/plots.sh "$3" "$build" "$out"
fi
