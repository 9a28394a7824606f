#!/usr/bin/env bash
# Ranks started with different arguments or input files stop before any work: every rank exits 2
# naming the first option that differs, and nothing is written (no run directory, no .lock, no
# progress.csv). Options given in another order, or another --threads, agree.
# Usage: disagree.sh BIN_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
# expect STATUS RANKS TEXT -- mpirun's arguments (an MPMD line: ARGS : ARGS): runs it, checks
# the status, that TEXT is a whole line of stderr once per rank, and that $tmp/out was not made.
expect() {
  local want=$1 ranks=$2 text=$3 status=0
  shift 4
  rm -rf "$tmp/out"
  mpirun --oversubscribe "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
  local lines
  lines=$(grep -c "^$(printf '%s' "$text" | sed 's/[][\\.*^$]/\\&/g')" "$tmp/stderr" || true)
  if [ "$status" -ne "$want" ] || { [ -n "$text" ] && [ "$lines" -ne "$ranks" ]; }; then
    echo "FAIL: mpirun $*: exit $status (expected $want), '$text' begins $lines lines of stderr (expected $ranks):"
    cat "$tmp/stderr"
    fails=1
  fi
  if [ "$want" -ne 0 ] && [ -e "$tmp/out" ]; then
    echo "FAIL: mpirun $*: left $(ls -A "$tmp/out" | tr '\n' ' ') in its output directory"
    fails=1
  fi
}
train=(--mpi --eval-episodes 10 --quiet --out "$tmp/out" --episodes 1200)
expect 2 2 "train: --mpi: ranks 0 and 1 were given different --seed ('1' and '2')" -- \
  -n 1 "$bin/train" "${train[@]}" --seed 1 : -n 1 "$bin/train" "${train[@]}" --seed 2
expect 2 2 "train: --mpi: ranks 0 and 1 were given different --episodes ('1200' and '1300')" -- \
  -n 1 "$bin/train" "${train[@]}" : -n 1 "$bin/train" --episodes=1300 "${train[@]:0:6}"
expect 2 2 "train: --mpi: rank 1 was given --seed, rank 0 was not" -- \
  -n 1 "$bin/train" "${train[@]}" : -n 1 "$bin/train" "${train[@]}" --seed 0
expect 2 3 "train: --mpi: rank 0 was given --set, rank 2 was not" -- \
  -n 2 "$bin/train" "${train[@]}" --set directions=7 : -n 1 "$bin/train" "${train[@]}"
# The same relative --config path, another file in each rank's working directory.
mkdir -p "$tmp/a" "$tmp/b"
printf '%s' '{"rocket": {"mass": 1000, "inertia_transverse": 1000, "inertia_axial": 1000}, "sim": {"dt": 0.1, "duration": 5}, "engines": [{"name": "M1D", "force": [20000, 0, 0], "position": [-5, 0, 0], "always_on": true}, {"name": "T1", "force": [0, 1000, 0], "position": [5, 0, 0]}]}' >"$tmp/a/c.json"
sed 's/20000/21000/' "$tmp/a/c.json" >"$tmp/b/c.json"
expect 2 2 "train: --mpi: ranks 0 and 1 read different files for --config c.json (the same name, other bytes)" -- \
  -n 1 -wdir "$tmp/a" "$bin/train" "${train[@]}" --config c.json : -n 1 -wdir "$tmp/b" "$bin/train" "${train[@]}" --config c.json
expect 2 2 "evaluate: --mpi: ranks 0 and 1 were given different --episodes ('10' and '11')" -- \
  -n 1 "$bin/evaluate" --mpi --baseline pd --episodes 10 : -n 1 "$bin/evaluate" --mpi --baseline pd --episodes 11
expect 2 2 "sensitivity: --mpi: ranks 0 and 1 were given different --samples ('16' and '17')" -- \
  -n 1 "$bin/sensitivity" --mpi --samples 16 --out "$tmp/out" : -n 1 "$bin/sensitivity" --mpi --samples 17 --out "$tmp/out"
# Agreement: another order of the options, another --threads.
expect 0 2 "" -- -n 1 "$bin/evaluate" --mpi --baseline pd --episodes 10 --seed 3 \
  : -n 1 "$bin/evaluate" --seed=3 --threads 2 --mpi --episodes 10 --baseline pd
[ "$fails" -eq 0 ] || exit 1
echo "PASS: ranks that differ stop with exit 2 naming the option and write nothing; another order or --threads agree"
