#!/usr/bin/env bash
# Byte-compares the outputs of two builds' `sensitivity` (say this tree's against the commit before
# a change) over configs that reach every way a flight ends, seeds, thread counts and --rows.
# Usage: bench/sens_identity.sh BUILD_DIR OLD_BUILD_DIR   (prints "same" or "DIFF" per case)
set -euo pipefail
cd "$(dirname "$0")/.."
new=$1 old=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$tmp" <<'PY'
import copy, json, sys
base = json.load(open('configs/sensitivity.json'))
def variant(name, edit):
    c = copy.deepcopy(base); edit(c); json.dump(c, open(f'{sys.argv[1]}/{name}.json', 'w'))
def euler3(c): c['sim'].update(substeps=3, integrator='euler')
def rk4sub4(c): c['sim'].update(substeps=4, duration=30)
def noground(c): c['ground'] = False
def k2(c):
    p = c['sensitivity']['parameters']; del p['h']; del p['F_lat']; p['m'] = {'uniform': [1500, 2600]}
def wild(c): # long flights that tip over: crashes and gimbal lock
    c['sim']['duration'] = 30
    p = c['sensitivity']['parameters']
    p.update(F_lat={'uniform': [0, 2e5]}, h={'uniform': [0.5, 20]}, m={'triangular': [900, 1600, 2300]})
def extreme(c): # flights whose numbers overflow
    p = c['sensitivity']['parameters']
    p.update(m={'choice': [1e-300, 1e-30, 1000, 2.0]}, F_mld={'choice': [1e300, 20000, 0, 1e308]},
             F_lat={'choice': [0, 1e300, 1500]})
def short(c): c['sim']['duration'] = 0.04
def tilted(c):
    c['initial_state'] = {"x": 2, "y": 0, "z": 0, "vx": -3, "vy": 0.5, "vz": 0, "psi": 0.3, "theta": 1.2,
                          "phi": -0.5, "dpsi": 0.1, "dtheta": 0.2, "dphi": 0}
    c['sim'].update(duration=12, substeps=2)
for f in (euler3, rk4sub4, noground, k2, wild, extreme, short, tilted):
    variant(f.__name__, f)
PY
run() { # run BUILD OUT NAME ARGS...
  local b=$1 o=$2 name=$3; shift 3
  "$b/bin/sensitivity" "$@" --quiet --out "$o/$name" > /dev/null
}
cases() { # cases BUILD OUT
  run "$1" "$2" def_s1_t1 --samples 1000 --seed 1 --threads 1
  run "$1" "$2" def_s1_t2 --samples 1000 --seed 1 --threads 2
  run "$1" "$2" def_s42_t2 --samples 3001 --seed 42 --threads 2
  run "$1" "$2" def_n1 --samples 1 --seed 5 --threads 1
  run "$1" "$2" def_n7_t3 --samples 7 --seed 9 --threads 3
  for c in euler3 extreme k2 noground rk4sub4 short tilted wild; do
    run "$1" "$2" "${c}_t1" --config "$tmp/$c.json" --samples 400 --seed 3 --threads 1
    run "$1" "$2" "${c}_t2" --config "$tmp/$c.json" --samples 401 --seed 11 --threads 2
  done
  run "$1" "$2" rows_paper --rows tests/data/analysis/paper_table.csv --threads 2
}
# The old build may predate --quiet: it prints nothing there anyway for studies this short.
quiet_ok() { "$1/bin/sensitivity" --help | grep -q -- --quiet; }
quiet_ok "$old" || run() { local b=$1 o=$2 name=$3; shift 3; "$b/bin/sensitivity" "$@" --out "$o/$name" > /dev/null; }
cases "$old" "$tmp/old"
quiet_ok "$new" && run() { local b=$1 o=$2 name=$3; shift 3; "$b/bin/sensitivity" "$@" --quiet --out "$o/$name" > /dev/null; }
cases "$new" "$tmp/new"
status=0
for d in "$tmp/old"/*/; do
  n=$(basename "$d")
  if diff -r "$d" "$tmp/new/$n" > /dev/null; then echo "same $n"; else echo "DIFF $n"; status=1; fi
done
exit $status
