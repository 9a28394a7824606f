#!/usr/bin/env bash
# Writes to stdout the builtin config NAME (configs/NAME.json) with "precision": PRECISION in its
# sim section, for the benchmarks and checks that compare the two precisions.
# Usage: bench/precision_config.sh PRECISION [NAME] > FILE   (NAME default takeoff)
set -euo pipefail
cd "$(dirname "$0")/.."
prec=${1:?usage: bench/precision_config.sh PRECISION [NAME]}
name=${2:-takeoff}
[ -f "configs/$name.json" ] || { echo "precision_config.sh: no configs/$name.json" >&2; exit 2; }
grep -q '"sim": {' "configs/$name.json" || { echo "precision_config.sh: configs/$name.json has no \"sim\": {" >&2; exit 2; }
sed "s/\"sim\": {/\"sim\": {\"precision\": \"$prec\", /" "configs/$name.json"
