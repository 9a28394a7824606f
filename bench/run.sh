#!/usr/bin/env bash
# Measures every figure of BENCHMARKS.md on this machine and prints them as Markdown.
# Usage: bench/run.sh [BUILD_DIR]   (default build; builds it if needed)
# Medians of 5 runs; ratios are measured within one run (interleaved).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/bin/bench" ] || { cmake -S . -B "$build" >/dev/null && cmake --build "$build" -j"$(nproc)" >/dev/null; }
bin=$build/bin
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
json() { $py -c "import json,sys; print(json.load(sys.stdin)['$1'])"; }

echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d)"
echo
echo "### bench (steps per second, median of 5)"
echo
echo "| config | envs | threads | vector API | single env |"
echo "| --- | --- | --- | --- | --- |"
for cfg in builtin:takeoff builtin:takeoff-hard; do
  for n in 1 64 1024; do
    for t in 1 2; do
      [ "$n" -eq 1 ] && [ "$t" -eq 2 ] && continue
      steps=$(( n == 1 ? 4000000 : 20000000 ))
      v=(); s=()
      for k in 1 2 3 4 5; do
        out=$($bin/bench --config $cfg --envs $n --threads $t --steps $steps --json)
        v+=("$(echo "$out" | json steps_per_second)"); s+=("$(echo "$out" | json single_steps_per_second)")
      done
      printf '| %s | %d | %d | %.3g | %.3g |\n' "$cfg" "$n" "$t" "$(printf '%s\n' "${v[@]}" | median)" "$(printf '%s\n' "${s[@]}" | median)"
    done
  done
done
echo
echo "### kernel: instructions per step (callgrind) and the in-run ratio against one environment at a time"
echo
if command -v valgrind >/dev/null; then
  for cfg in builtin:takeoff builtin:takeoff-hard builtin:paper; do bench/instructions.sh "$build" $cfg 1024; done
fi
echo
echo "| vector steps/s | reference steps/s | ratio (median of 5) |"
echo "| --- | --- | --- |"
v=(); r=(); q=()
for k in 1 2 3 4 5; do
  out=$($bin/bench --vec-only --reference --steps 8000000 --json)
  v+=("$(echo "$out" | json steps_per_second)"); r+=("$(echo "$out" | json reference_steps_per_second)"); q+=("$(echo "$out" | json ratio)")
done
printf '| %.3g | %.3g | %s |\n' "$(printf '%s\n' "${v[@]}" | median)" "$(printf '%s\n' "${r[@]}" | median)" "$(printf '%s\n' "${q[@]}" | median)"
echo
echo "### train against bench, same number of steps, interleaved (median of 3)"
echo
echo "| agent | threads | train s | bench s (1 thread, 1024 envs) | ratio |"
echo "| --- | --- | --- | --- | --- |"
tmp=$(mktemp -d)
for agent in linear tabular; do
  for t in 1 2; do
    r=(); tt=(); bb=()
    for k in 1 2 3; do
      t0=$(date +%s.%N); $bin/train --agent $agent --episodes 50000 --threads $t --quiet --overwrite --out "$tmp/$agent" >/dev/null; t1=$(date +%s.%N)
      # The issue's reference: 50000 episodes of 9.5 s on average at dt 0.1 s, 4.75M steps;
      # summary.json's environment_steps gives the run's own count.
      $bin/bench --envs 1024 --threads 1 --steps 4750000 --json > "$tmp/b.json"; t2=$(date +%s.%N)
      tt+=("$($py -c "print($t1 - $t0)")"); bb+=("$($py -c "print($t2 - $t1)")")
      r+=("$($py -c "print(($t1 - $t0) / ($t2 - $t1))")")
    done
    printf '| %s | %d | %.3f | %.3f | %.2f |\n' $agent $t "$(printf '%s\n' "${tt[@]}" | median)" "$(printf '%s\n' "${bb[@]}" | median)" "$(printf '%s\n' "${r[@]}" | median)"
  done
done
echo
echo "### quality: train --episodes 50000, evaluate --episodes 1000 (bound_fraction)"
echo
echo "| config | agent | seed 0 | seed 1 | seed 2 | mean | spread (max-min) |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
eff="" # the sample-efficiency rows of the same runs, printed after this table
for cfg in builtin:takeoff builtin:takeoff-hard; do
  for agent in linear tabular; do
    f=()
    for seed in 0 1 2; do
      $bin/train --config $cfg --agent $agent --episodes 50000 --seed $seed --quiet --overwrite --out "$tmp/q-$seed" >/dev/null
      f+=("$($bin/evaluate --policy "$tmp/q-$seed/policy.json" --episodes 1000 --json | json bound_fraction)")
    done
    $py - "$cfg" "$agent" "${f[@]}" <<'PY'
import sys
cfg, agent, *v = sys.argv[1:]
v = [float(x) for x in v]
print(f"| {cfg} | {agent} | " + " | ".join(f"{x:.4f}" for x in v) + f" | {sum(v)/len(v):.4f} | {max(v)-min(v):.4f} |")
PY
    # Episodes to the first periodic evaluation at or over 0.95 and 0.99, and the final figure.
    eff+=$($py - "$cfg" "$agent" "$tmp"/q-{0,1,2}/summary.json <<'PY'
import json, sys
cfg, agent, *files = sys.argv[1:]
runs = [json.load(open(f)) for f in files]
def first(s, level):
    hit = [e["episode"] for e in s["evaluations"] if e["bound_fraction"] >= level]
    return f"{hit[0]:.0f}" if hit else "never"
cells = [", ".join(first(s, lv) for s in runs) for lv in (0.95, 0.99)]
cells.append(", ".join(f"{s['policy']['bound_fraction']:.4f}" for s in runs))
print(f"| {cfg} | {agent} | " + " | ".join(cells) + " |")
PY
)$'\n'
  done
  for b in idle random pd; do
    printf '| %s | baseline %s | %s | | | | |\n' $cfg $b "$($bin/evaluate --config $cfg --baseline $b --episodes 1000 --json | json bound_fraction | xargs printf '%.4f')"
  done
done
echo
echo "### sample efficiency: the same runs' summary.json (periodic evaluations every 5000 episodes, 100 held-out seeds)"
echo
echo "| config | agent | first >= 0.95 (seeds 0, 1, 2) | first >= 0.99 (seeds 0, 1, 2) | final (seeds 0, 1, 2) |"
echo "| --- | --- | --- | --- | --- |"
printf '%s' "$eff"
echo
echo "### tabular --threads 1 against 2, interleaved (median of 5 each; load: $(cut -d' ' -f1-3 /proc/loadavg))"
echo
echo "| threads | wall s | user s |"
echo "| --- | --- | --- |"
for t in 1 2; do : > "$tmp/threads-$t"; done
for k in 1 2 3 4 5; do
  for t in 1 2; do
    /usr/bin/time -f '%e %U' -a -o "$tmp/threads-$t" $bin/train --agent tabular --episodes 50000 --threads $t --quiet --overwrite --out "$tmp/th" >/dev/null
  done
done
for t in 1 2; do
  printf '| %d | %s | %s |\n' $t "$(cut -d' ' -f1 "$tmp/threads-$t" | median)" "$(cut -d' ' -f2 "$tmp/threads-$t" | median)"
done
rm -rf "$tmp"

echo
echo "### sensitivity (samples per second, --samples 20000, median of 5)"
echo
echo "| threads | samples/s | flights/s |"
echo "| --- | --- | --- |"
tmp=$(mktemp -d)
for t in 1 2; do
  v=()
  for k in 1 2 3 4 5; do
    v+=("$($bin/sensitivity --samples 20000 --seed 1 --threads $t --out "$tmp/s" | sed -n 's/.* \([0-9]*\) samples\/s.*/\1/p')")
  done
  s=$(printf '%s\n' "${v[@]}" | median)
  printf '| %d | %s | %s |\n' $t "$s" "$($py -c "print(round($s * 6))")"
done

echo
echo "### Python against Gymnasium's CartPole, one run (bench/python_bench.py)"
echo
# The package as a user gets it: pip-installed into a virtual environment (RG_VENV to reuse one).
venv=$(realpath -m "${RG_VENV:-$build/venv}")
root=$PWD
[ -x "$venv/bin/python" ] || { $py -m venv "$venv" && "$venv/bin/pip" install -q . "gymnasium==1.3.0"; }
(cd /tmp && "$venv/bin/python" "$root/bench/python_bench.py") 2>&1 | sed 's/^/    /'

if [ -x "${RG_MPI_BIN:-}/train" ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  echo
  echo "### MPI: 1 against 2 ranks (wall seconds, median of 3)"
  echo
  echo "| job | 1 rank | 2 ranks | speed-up |"
  echo "| --- | --- | --- | --- |"
  mb=$RG_MPI_BIN
  for job in "train --mpi --episodes 50000 --quiet --overwrite --out $tmp/m" \
             "sensitivity --mpi --samples 40000 --threads 1 --out $tmp/sm" \
             "evaluate --mpi --baseline pd --episodes 20000"; do
    a=(); b=()
    for k in 1 2 3; do
      t0=$(date +%s.%N); mpirun -n 1 $mb/$job >/dev/null; t1=$(date +%s.%N); mpirun -n 2 $mb/$job >/dev/null; t2=$(date +%s.%N)
      a+=("$($py -c "print($t1 - $t0)")"); b+=("$($py -c "print($t2 - $t1)")")
    done
    ma=$(printf '%s\n' "${a[@]}" | median); mbb=$(printf '%s\n' "${b[@]}" | median)
    printf '| `%s` | %.2f | %.2f | %.2f |\n' "${job%% *} ${job#* }" "$ma" "$mbb" "$($py -c "print($ma / $mbb)")"
  done
fi

if [ -x "$bin/bench" ] && $bin/bench --render 128 --frames 1 >/dev/null 2>&1; then
  echo
  echo "### Renderer (bench --render N --frames 3000; frames per second, median of 5; instructions per frame)"
  echo
  echo "| size | frames/s | instructions/frame |"
  echo "| --- | --- | --- |"
  for n in 128 400; do
    v=()
    for k in 1 2 3 4 5; do v+=("$($bin/bench --render $n --frames 3000 --json | json frames_per_second)"); done
    ir=""
    if command -v valgrind >/dev/null; then # the difference of two runs cancels the set-up
      for f in 100 600; do
        valgrind --tool=callgrind --callgrind-out-file=$tmp/cg.$f $bin/bench --render $n --frames $f >/dev/null 2>&1
      done
      c() { grep -m1 '^summary:' "$1" | awk '{print $2}'; }
      ir=$($py -c "print('%.3g' % (($(c $tmp/cg.600) - $(c $tmp/cg.100)) / 500))")
    fi
    printf '| %dx%d | %.0f | %s |\n' $n $n "$(printf '%s\n' "${v[@]}" | median)" "$ir"
  done
fi
rm -rf "$tmp"
