#!/usr/bin/env bash
# Makes the docs' plots from the tools and rocketgym.plot, into docs/figures/ (or OUT_DIR):
#   learning-linear.png, learning-tabular.png   learning curves of a 20000-episode train run of each agent
#   situations-x.png, situations-y.png         the paper's four situations (builtin:paper): X and Y against time
#   sensitivity-height.png, sensitivity-sobol.png   the histogram of the max height and the Sobol indices
# Usage: docs/figures/plots.sh PYTHON [BUILD_DIR [OUT_DIR]]: PYTHON is an interpreter where rocketgym is
# pip-installed with matplotlib (python/requirements-test.txt pins the version); BUILD_DIR holds
# bin/ with the tools (default build). Every plot is a function of the flags: the same bytes each run.
set -euo pipefail
cd "$(dirname "$0")/../.."
py=${1:?usage: docs/figures/plots.sh PYTHON [BUILD_DIR [OUT_DIR]]}
build=${2:-build}
out=${3:-docs/figures}
bin=$build/bin
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for agent in linear tabular; do
  "$bin/train" --agent $agent --episodes 20000 --seed 1 --out "$tmp/$agent" --quiet >/dev/null
done
for s in 1 2 3 4; do
  "$bin/simulate" --situation $s --out "$tmp/situation$s.csv" >/dev/null
done
"$bin/sensitivity" --samples 2000 --threads 1 --out "$tmp/sensitivity" >/dev/null
plot() { (cd "$tmp" && MPLBACKEND=Agg "$py" -m rocketgym.plot "$@" --out "$tmp/png" >/dev/null); }
plot linear tabular
plot --overlay situation1.csv situation2.csv situation3.csv situation4.csv
plot sensitivity
cp "$tmp/png/linear_learning_curve.png" "$out/learning-linear.png"
cp "$tmp/png/tabular_learning_curve.png" "$out/learning-tabular.png"
cp "$tmp/png/simulate_x_t.png" "$out/situations-x.png"
cp "$tmp/png/simulate_y_t.png" "$out/situations-y.png"
cp "$tmp/png/sensitivity_hist_max_height.png" "$out/sensitivity-height.png"
cp "$tmp/png/sensitivity_sobol.png" "$out/sensitivity-sobol.png"
ls -l "$out"/*.png >&2
