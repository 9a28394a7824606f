#!/usr/bin/env bash
# Wall, user and system CPU time of `train --agent tabular --episodes 50000` on 1 and 2 threads:
# RUNS interleaved runs of each (1, 2, 1, 2, ...), medians, and the wall ratio 1 thread / 2
# threads. The machine's idle share over the runs is printed too: on 2 cores, a fair measure
# needs it near 50% or above (only this benchmark running).
# The run directories go to a tmpfs when there is one (/dev/shm), so the checkpoints' fsync does
# not time the disk. Also checks that both thread counts wrote byte-identical files.
# Usage: bench/tabular_threads.sh [BUILD_DIR] [RUNS] [extra train flags...]   (defaults: build 5)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-5}
shift $(( $# > 2 ? 2 : $# ))
base=$(mktemp -d "$( [ -d /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}" )/tabular-threads.XXXXXX")
trap 'rm -rf "$base"' EXIT
idle_ticks() { awk '/^cpu /{print $5 + $6, $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9}' /proc/stat; }
read -r idle0 total0 < <(idle_ticks)
echo "load before: $(cat /proc/loadavg)"
for ((i = 0; i < runs; i++)); do
  for t in 1 2; do
    TIMEFORMAT="$t %3R %3U %3S" # bash's time: milliseconds (/usr/bin/time has hundredths)
    { time "$build/bin/train" --agent tabular --episodes 50000 --threads "$t" --out "$base/run$t" --quiet \
      --overwrite "$@" >/dev/null 2>&3; } 3>&2 2>>"$base/times"
  done
done
read -r idle1 total1 < <(idle_ticks)
echo "load after: $(cat /proc/loadavg); the machine was idle $(( 100 * (idle1 - idle0) / (total1 - total0) ))% of the time"
for f in policy.json progress.csv schedules.json summary.json; do
  cmp -s "$base/run1/$f" "$base/run2/$f" || { echo "$f differs between 1 and 2 threads" >&2; exit 1; }
done
python3 - "$base/times" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
med = {t: [statistics.median(float(r[k]) for r in rows if r[0] == t) for k in (1, 2, 3)] for t in ("1", "2")}
for t, (wall, user, system) in med.items():
    print(f"{t} thread(s): wall {wall:.3f} s, user {user:.3f} s, system {system:.3f} s (medians of {sum(r[0] == t for r in rows)})")
print(f"wall ratio 1/2 threads: {med['1'][0] / med['2'][0]:.2f}x")
PY
