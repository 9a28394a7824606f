#!/usr/bin/env bash
# Instructions per environment step of rg_vec_step, counted by callgrind (which runs the AVX2
# variant of the kernel): two runs of `bench --vec-only` on ENVS environments that differ only in
# the number of steps, so start-up cancels in the difference. Noise-free: the same binary gives
# the same count on any machine load.
# Usage: bench/instructions.sh [BUILD_DIR] [CONFIG] [ENVS]   (defaults: build builtin:takeoff 1024)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cfg=${2:-builtin:takeoff}
envs=${3:-1024}
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bin/bench" --vec-only --config "$cfg" \
    --envs "$envs" --steps "$1" 2>&1 | sed -n 's/.*Collected : //p'
}
a=$((100 * envs)); b=$((200 * envs))
ia=$(count $a); ib=$(count $b)
echo "$cfg, $envs envs: $(( (ib - ia) / (b - a) )) instructions per environment step ($ia for $a steps, $ib for $b)"
