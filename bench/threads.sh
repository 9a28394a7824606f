#!/usr/bin/env bash
# Two threads against one for rg_vec_step: `bench --vec-only` at 64, 256, 1024 and 4096
# environments with --threads 1 and 2, runs interleaved (1, 2, 1, 2, ...) and repeated, first on
# the machine as it is ("idle"), then with a CPU-bound competitor this script starts itself (one
# busy loop, pinned nowhere: "other core busy"). Prints medians (steps/s) and the median of the
# ratios of each run of 2 threads to the run of 1 thread just before it (so that a change of the
# machine's load between runs cancels), with the machine's load before each part.
# Usage: bench/threads.sh [BUILD_DIR [BEFORE_BUILD_DIR]]   (default build; builds bench if needed)
# With BEFORE_BUILD_DIR (another build's bench, e.g. of the previous release) its runs are
# interleaved with BUILD_DIR's and printed beside them.
# Environment: RG_REPEATS (default 5 runs of each), RG_STEPS (default 20000000 steps a run),
#              RG_SIZES (default "64 256 1024 4096"), RG_LOADS (default "idle busy").
# The goals (issue 15): the ratio is at least 0.9 everywhere, idle or busy, and at least 1.8 at
# 4096 environments idle.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/bin/bench" ] || { cmake -S . -B "$build" >/dev/null && cmake --build "$build" -j"$(nproc)" --target bench >/dev/null; }
before=${2:-}
repeats=${RG_REPEATS:-5}
steps=${RG_STEPS:-20000000}
sizes=${RG_SIZES:-64 256 1024 4096}
loads=${RG_LOADS:-idle busy}
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
rate() { "$1/bin/bench" --vec-only --envs "$2" --threads "$3" --steps "$steps" --json | sed -n 's/.*"steps_per_second": \([0-9.]*\).*/\1/p'; }
tmp=$(mktemp -d)
burner=
trap 'rm -rf "$tmp"; [ -z "$burner" ] || kill "$burner" 2>/dev/null' EXIT

echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "bench --vec-only --steps $steps, medians of $repeats runs of each, 1 and 2 threads interleaved"
for load in $loads; do
  if [ "$load" = busy ]; then
    sh -c 'while :; do :; done' &
    burner=$!
    sleep 1
  fi
  echo
  echo "$load: loadavg $(cut -d' ' -f1-3 /proc/loadavg), cpu pressure $(sed -n 's/^some \(avg10=[0-9.]*\).*/\1/p' /proc/pressure/cpu 2>/dev/null || echo n/a)"
  echo
  if [ -n "$before" ]; then
    echo "| envs | before, 1 thread | 2 threads | ratio | after, 1 thread | 2 threads | ratio |"
    echo "| --- | --- | --- | --- | --- | --- | --- |"
  else
    echo "| envs | 1 thread | 2 threads | ratio |"
    echo "| --- | --- | --- | --- |"
  fi
  for n in $sizes; do
    for k in $(seq "$repeats"); do # each build's runs, one thread then two, interleaved
      for tag in ${before:+before} after; do
        dir=$build; [ $tag = after ] || dir=$before
        for t in 1 2; do rate "$dir" "$n" $t >> "$tmp/$tag.$t"; done
      done
    done
    row="| $n |"
    for tag in ${before:+before} after; do
      # the ratio is the median of each run of 2 threads over the run of 1 just before it
      r=$(paste "$tmp/$tag.1" "$tmp/$tag.2" | awk '{print $2 / $1}' | median)
      row+=$(awk -v a="$(median < "$tmp/$tag.1")" -v b="$(median < "$tmp/$tag.2")" -v r="$r" \
        'BEGIN {printf " %.3g M | %.3g M | %.2f |", a / 1e6, b / 1e6, r}')
    done
    echo "$row"
    rm -f "$tmp"/*
  done
  if [ -n "$burner" ]; then
    kill "$burner"
    wait "$burner" 2>/dev/null || true
    burner=
  fi
done
