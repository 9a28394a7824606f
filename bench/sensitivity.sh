#!/usr/bin/env bash
# Flights per second per thread of `sensitivity` (builtin:sensitivity: 6 flights of 40 rk4 steps
# per sample), for one build or two side by side (an older build as the reference):
#  - callgrind instructions per flight (noise-free; callgrind runs the AVX2 clone): the difference
#    between --samples 500 and 1500 (start-up cancels), of the whole process, of the design's
#    flights (the calls of rg_saltelli_evaluate or rg_saltelli_evaluate_batch) and of the study
#    (rg_sens_run, or rg_sens_run_progress in builds before it took options: the flights and the
#    statistics);
#  - CPU seconds per flight on one thread, median of R interleaved rounds (the inverse is flights/s
#    per thread): of the design's flights alone and of the whole study (bench/sens_flights.c,
#    CLOCK_PROCESS_CPUTIME_ID around the calls, N2 samples), and of the whole tool (user + sys time,
#    the difference between --samples N1 and N2: start-up cancels; writing samples.csv counts).
# Usage: bench/sensitivity.sh BUILD_DIR [OLD_BUILD_DIR]   (env R, N1, N2: 5, 10000, 40000;
#        CALLGRIND=0 skips the instruction counts)
set -euo pipefail
builds=("$@")
[ ${#builds[@]} -ge 1 ] || { echo "usage: $0 BUILD_DIR [OLD_BUILD_DIR]" >&2; exit 2; }
R=${R:-5} N1=${N1:-10000} N2=${N2:-40000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
cpu() { # cpu BIN N: user + sys seconds of one run
  /usr/bin/time -f '%U %S' "$1/bin/sensitivity" --samples "$2" --threads 1 --out "$tmp/out" 2>&1 >/dev/null |
    tail -1 | awk '{print $1 + $2}'
}
instr() { # instr BIN N [FUNCTION]
  local toggle=()
  [ -n "${3:-}" ] && toggle=(--toggle-collect="$3")
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "${toggle[@]}" "$1/bin/sensitivity" --samples "$2" \
    --threads 1 --out "$tmp/out" 2>&1 | sed -n 's/.*Collected : //p'
}
for b in "${builds[@]}"; do
  [ "${CALLGRIND:-1}" = 0 ] && break # CALLGRIND=0: CPU times only
  for f in "" "rg_saltelli_evaluate*" "rg_sens_run*"; do
    i1=$(instr "$b" 500 "$f"); i2=$(instr "$b" 1500 "$f")
    echo "$b: $(( (i2 - i1) / 6000 )) instructions per flight (${f:-whole process})"
  done
done
declare -A per fl st
k=0
for b in "${builds[@]}"; do # the harness, against each build's static libraries and headers
  src=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$b/CMakeCache.txt")
  cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -I"$src/include" -I"$src/env" -I"$src/util" -I"$src/analysis" -isystem /usr/include/cjson \
    "$(dirname "$0")/sens_flights.c" "$b/lib/librocketgym_analysis.a" "$b/lib/librocketgym.a" -llapacke -lcjson -lm \
    -lpthread -o "$tmp/harness$k"
  k=$((k + 1))
done
for r in $(seq "$R"); do
  k=0
  for b in "${builds[@]}"; do
    read -r f s < <("$tmp/harness$k" "$N2" 1)
    fl[$b]+="$(awk -v t="$f" -v n=$(( 6 * N2 )) 'BEGIN {printf "%.4g", t / n * 1e6}') "
    st[$b]+="$(awk -v t="$s" -v n=$(( 6 * N2 )) 'BEGIN {printf "%.4g", t / n * 1e6}') "
    c1=$(cpu "$b" "$N1"); c2=$(cpu "$b" "$N2")
    per[$b]+="$(awk -v a="$c1" -v b="$c2" -v n=$(( 6 * (N2 - N1) )) 'BEGIN {printf "%.4g", (b - a) / n * 1e6}') "
    k=$((k + 1))
  done
done
for b in "${builds[@]}"; do
  for what in flights study tool; do
    case $what in flights) v=${fl[$b]} ;; study) v=${st[$b]} ;; tool) v=${per[$b]} ;; esac
    m=$(printf '%s\n' $v | median)
    echo "$b: $what: $m us CPU per flight, $(awk -v m="$m" 'BEGIN {printf "%.0f", 1e6 / m}') flights/s per thread (rounds: $v)"
  done
done
