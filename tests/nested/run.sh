#!/usr/bin/env bash
# run.sh SOURCE_DIR CC: configures tests/nested/ (a parent project holding rocketgym through
# add_subdirectory) in a temporary directory, builds its program and runs it. Fails unless every
# rocketgym compile line keeps -ffp-contract=off -fno-math-errno, takes the parent's -O0 (not
# -O3), and carries no warning flags or -Werror; and the program steps an episode.
set -euo pipefail
src=$(cd "$1" && pwd) cc=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rocketgym-nested.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake -S "$src/tests/nested" -B "$tmp/b" -DRG_SOURCE="$src" -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; fail "configure"; }
grep -q '"file": "'"$src"'/env/env.c"' "$tmp/b/compile_commands.json" || fail "no compile line for env/env.c"
lines=$(grep '"command":' "$tmp/b/compile_commands.json" | grep -F "$src/" | grep -v 'examples/c/minimal.c' || true)
n=$(printf '%s\n' "$lines" | grep -c . || true)
[ "$n" -gt 20 ] || fail "only $n rocketgym compile lines"
for flag in -ffp-contract=off -fno-math-errno -O0; do
  bad=$(printf '%s\n' "$lines" | grep -c -v -e " $flag " || true)
  [ "$bad" = 0 ] || fail "$bad rocketgym compile lines lack $flag"
done
for flag in -O3 -Wall -Wextra -Werror; do
  bad=$(printf '%s\n' "$lines" | grep -c -e " $flag " || true)
  [ "$bad" = 0 ] || fail "$bad rocketgym compile lines carry $flag"
done
cmake --build "$tmp/b" --target app -j2 >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "build"; }
[ -x "$tmp/b/app" ] || fail "the parent's program is not where the parent put it"
[ ! -e "$tmp/b/bin" ] && [ ! -e "$tmp/b/lib" ] || fail "rocketgym made bin/ or lib/ in the parent's build"
"$tmp/b/app" | tee "$tmp/app.out"
grep -Eq '^[1-9][0-9]* steps, [a-z]+, return' "$tmp/app.out" || fail "the nested library stepped no episode"
echo "ok: rocketgym nests ($n compile lines with the parent's flags and its own exact-math options)"
