#!/usr/bin/env bash
# Runs a tool under mpirun -n 2 and -n 3 and compares its output with a one-process run, byte for
# byte. Usage: compare.sh BIN_DIR train-linear|train-tabular|train-resume|evaluate|sensitivity
# The training runs evaluate periodically (and finally), with evaluations of a size that does not
# divide evenly among 2 or 3 ranks, and (tabular) fewer episodes than ranks. train-resume: a run
# killed after its first checkpoint and resumed with --mpi equals an uninterrupted one-process run.
set -euo pipefail
bin=$1
what=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { # run P DIR
  local p=$1 dir=$2
  local pre=()
  [ "$p" -gt 1 ] && pre=(mpirun --oversubscribe -n "$p")
  local mpi=()
  [ "$p" -gt 1 ] && mpi=(--mpi)
  case $what in
    train-linear) "${pre[@]}" "$bin/train" "${mpi[@]}" --episodes 3000 --eval-every 1000 --eval-episodes 20 --quiet \
                    --set directions=7 --set top=3 --out "$dir" >/dev/null ;;
    train-tabular) "${pre[@]}" "$bin/train" "${mpi[@]}" --agent tabular --episodes 3000 --eval-every 700 \
                     --eval-episodes 2 --quiet --out "$dir" >/dev/null ;;
    train-resume)
      local args=(--episodes 20000 --eval-every 400 --eval-episodes 20 --quiet --out "$dir")
      if [ "$p" -eq 1 ]; then "$bin/train" "${args[@]}" >/dev/null; return; fi
      "$bin/train" "${args[@]}" >/dev/null & local pid=$!
      while [ ! -e "$dir/policy.json" ] && kill -0 "$pid" 2>/dev/null; do sleep 0.005; done
      kill -9 "$pid" 2>/dev/null || true
      wait "$pid" 2>/dev/null || true
      grep -Eq '"done":[[:space:]]*false' "$dir/policy.json" || echo "note: the run ended before it was killed" >&2
      "${pre[@]}" "$bin/train" "${mpi[@]}" --resume "$dir" --quiet >/dev/null ;;
    evaluate) mkdir -p "$dir"; "${pre[@]}" "$bin/evaluate" "${mpi[@]}" --baseline pd --episodes 257 --json > "$dir/out.json"
              "${pre[@]}" "$bin/evaluate" "${mpi[@]}" --baseline random --episodes 101 > "$dir/table.txt" ;;
    sensitivity) "${pre[@]}" "$bin/sensitivity" "${mpi[@]}" --samples 3001 --seed 5 --out "$dir" >/dev/null ;;
  esac
}
run 1 "$tmp/p1"
for p in 2 3; do
  run "$p" "$tmp/p$p"
  for f in "$tmp/p1"/*; do
    cmp "$f" "$tmp/p$p/$(basename "$f")" || { echo "FAIL: $what -n $p: $(basename "$f") differs"; exit 1; }
  done
  [ "$(ls "$tmp/p1" | wc -l)" -eq "$(ls "$tmp/p$p" | wc -l)" ] || { echo "FAIL: $what -n $p: file sets differ"; exit 1; }
done
echo "PASS: $what under mpirun -n 2 and -n 3 is byte-identical to one process ($(ls "$tmp/p1" | tr '\n' ' '))"
