#!/usr/bin/env bash
# The leaderboard (docs/leaderboard.md and its figure): trains and evaluates the C agents and the
# baselines on every rung of the task ladder, then summarizes the runs with rliable.
# Usage: bench/leaderboard.sh [--python PY] [leaderboard.py's options: --help lists them]
# Without --python, a virtual environment (default out/leaderboard-venv, or $RG_LEADERBOARD_VENV)
# is made once with bench/requirements-leaderboard.txt (rliable, which brings matplotlib);
# --python PY uses an interpreter that already has them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
py=
for arg in "$@"; do # --help needs no rliable (leaderboard.py imports it when it summarizes)
  case $arg in -h | --help) exec python3 "$here/leaderboard.py" --help ;; esac
done
if [ "${1:-}" = --python ]; then
  py=${2:?--python needs an interpreter}
  shift 2
else
  venv=${RG_LEADERBOARD_VENV:-$here/../out/leaderboard-venv}
  if [ ! -x "$venv/bin/python" ] || ! cmp -s "$here/requirements-leaderboard.txt" "$venv/requirements.txt"; then
    base=/usr/bin/python3
    [ -x "$base" ] || base=$(command -v python3)
    rm -rf "$venv"
    "$base" -m venv "$venv"
    "$venv/bin/python" -m pip install -q -r "$here/requirements-leaderboard.txt"
    cp "$here/requirements-leaderboard.txt" "$venv/requirements.txt" # marks the venv complete
  fi
  py=$venv/bin/python
fi
MPLBACKEND=Agg exec "$py" "$here/leaderboard.py" "$@"
