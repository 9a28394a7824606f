#!/usr/bin/env bash
# The batch kernel's time per environment step on one thread, the integration (rg_batch_substep)
# apart from the whole step (rg_batch_step), in double and in single precision, on takeoff
# (bench/precision_split.c, built against BUILD_DIR's static library and internal headers).
# Usage: bench/precision_split.sh [BUILD_DIR] [ENVS...]   (defaults: build 1024 64)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift $(( $# > 0 ? 1 : 0 ))
[ $# -gt 0 ] || set -- 1024 64
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bench/precision_config.sh single >"$tmp/single.json"
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -Iinclude -Ienv -Iutil -isystem /usr/include/cjson bench/precision_split.c \
  "$build/lib/librocketgym.a" -lcjson -lm -lpthread -o "$tmp/split"
for n in "$@"; do
  "$tmp/split" "$n" $(( 1024000 / n )) "$tmp/single.json"
done
