#!/usr/bin/env bash
# The work of each rank of `train --mpi`, counted by callgrind (noise-free, whatever the machine's
# load): instructions inside rg_train_run less those inside the gathers (cli_mpi_allgather,
# where a rank that waits spins), and of those, the evaluations' (rg_evaluate_range or _ex). The
# slowest rank's work bounds the job's speed; 1 rank's work over it is the speed-up without
# start-up and communication.
# Usage: bench/mpi_train.sh BIN_DIR P [EPISODES [KEEP_DIR]]   (an -DRG_MPI=ON build; default
# 50000 episodes; KEEP_DIR keeps the callgrind files, cg.RANK, there, and with RG_ANNOTATE_ONLY=1
# reads them again without running)
set -euo pipefail
bin=$1
P=$2
episodes=${3:-50000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
if [ -n "${4:-}" ]; then
  tmp=$4
  mkdir -p "$tmp"
  rm -rf "$tmp/run"
else
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
fi
[ -n "${RG_ANNOTATE_ONLY:-}" ] || mpirun --oversubscribe -n "$P" valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.%q{OMPI_COMM_WORLD_RANK}" \
  "$bin/train" --mpi --episodes "$episodes" --quiet --out "$tmp/run" >/dev/null 2>"$tmp/log" ||
  { cat "$tmp/log"; exit 1; }
inclusive() { # inclusive FILE FUNCTION: its inclusive instruction count (0 if never called)
  callgrind_annotate --inclusive=yes --threshold=100 "$1" 2>/dev/null |
    awk -v f="$2" '{ for (i = 2; i <= NF && !found; i++) if ($i ~ ("^[^:]*:" f "$")) { gsub(",", "", $1); n = $1; found = 1 } }
                   END { print found ? n : 0 }'
}
most=0
for ((r = 0; r < P; r++)); do
  f=$tmp/cg.$r
  run=$(inclusive "$f" rg_train_run)
  gather=$(inclusive "$f" cli_mpi_allgather)
  # the trainer's evaluations, on its kept evaluator, sharded over the ranks
  eval=$(inclusive "$f" rg_evaluator_eval)
  work=$((run - gather))
  most=$((work > most ? work : most))
  awk -v r="$r" -v w="$work" -v e="$eval" \
    'BEGIN { printf "rank %d: work %.3e instructions, evaluations %.3e (%.1f%%)\n", r, w, e, 100 * e / w }'
done
echo "P=$P, $episodes episodes: slowest rank $most instructions of work"
