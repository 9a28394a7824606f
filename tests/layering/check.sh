#!/usr/bin/env bash
# The layering rule (cmake/layers.cmake), checked over the tree and the built objects.
#
#   check.sh includes ROOT LAYER=SEEN,SEEN... ...
#       Every #include "X" of every C/C++ file under ROOT/LAYER must name a public header
#       (ROOT/include/X), a file of its own directory, or a file of a directory LAYER sees; no
#       "..". The includes between the files must form no cycle, and no file name may repeat.
#   check.sh calls OBJECT...
#       No two of the objects call each other in a circle (a symbol one defines and another uses
#       is an edge from the user to the definer; the graph must be acyclic).
#   check.sh selftest
#       Both checks fail on a small tree with a forbidden include, an include cycle, a repeated
#       file name and a call cycle, and pass on the same tree without them.
# Prints "FAIL: ..." for each violation and exits 1 on any, else prints "ok: ..." and exits 0.
set -u

# loop_of EDGES: prints the loop tsort finds in the "from to" lines of EDGES, if any.
loop_of() {
  tsort "$1" 2>&1 >/dev/null | sed -n 's/^tsort: \([^:]*\)$/\1/p' | awk '!seen[$0]++' | tr '\n' ' '
}

# fail_if WHAT LIST: prints "FAIL: WHAT LIST" and returns 1 when LIST is not empty.
fail_if() {
  [ -z "$2" ] || { echo "FAIL: $1 $2"; return 1; }
}

includes() {
  local root=$1
  shift
  local edges bad=0 rule layer seen file x dir found s n=0
  edges=$(mktemp)
  for rule in "$@"; do
    layer=${rule%%=*}
    seen=${rule#*=}
    [ -d "$root/$layer" ] || continue
    while IFS= read -r file; do
      n=$((n + 1))
      dir=$(dirname "$file")
      echo "$file $file" >>"$edges"
      while IFS= read -r x; do
        found=""
        case $x in
          *..*) ;;
          *)
            for s in "$dir" "$root/include" ${seen//,/ }; do
              case $s in /*) ;; *) s=$root/$s ;; esac
              if [ -f "$s/$x" ]; then
                found=$s/$x
                break
              fi
            done ;;
        esac
        if [ -z "$found" ]; then
          echo "FAIL: ${file#"$root"/} includes \"$x\": not a public header, nor of $layer/ or what it sees (${seen:-nothing else})"
          bad=1
        else
          echo "$file $(cd "$(dirname "$found")" && pwd)/$(basename "$found")" >>"$edges"
        fi
      done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file")
    done < <(find "$root/$layer" -type f \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) | LC_ALL=C sort)
  done
  local loop dup
  loop=$(loop_of "$edges")
  # File names say what they hold: no name twice, whatever the directories.
  dup=$(awk '{ print $1 }' "$edges" | sort -u | sed 's#.*/##' | LC_ALL=C sort | uniq -d | tr '\n' ' ')
  rm -f "$edges"
  fail_if "the includes form a cycle through:" "${loop//"$root"\//}" || bad=1
  fail_if "file names repeat across directories:" "$dup" || bad=1
  [ $bad = 0 ] && echo "ok: the $n files' includes follow the layering rule and form no cycle; no file name repeats"
  return $bad
}

calls() {
  local edges o name bad=0
  edges=$(mktemp)
  local defs uses
  defs=$(mktemp)
  uses=$(mktemp)
  for o in "$@"; do
    name=${o##*.dir/}
    name=${name%.o}
    echo "$name $name" >>"$edges"
    nm -P -g "$o" | awk -v f="$name" '$2 == "U" { print $1, f >> "'"$uses"'"; next }
                                      { print $1, f >> "'"$defs"'" }'
  done
  # An edge user -> definer for every symbol one object uses and another defines.
  LC_ALL=C sort -u "$defs" -o "$defs"
  LC_ALL=C sort -u "$uses" -o "$uses"
  LC_ALL=C join "$uses" "$defs" | awk '$2 != $3 { print $2, $3 }' >>"$edges"
  local loop
  loop=$(loop_of "$edges")
  rm -f "$edges" "$defs" "$uses"
  fail_if "these files call each other in a circle:" "$loop" || bad=1
  [ $bad = 0 ] && echo "ok: the $# objects call each other in no circle"
  return $bad
}

selftest() {
  local t bad=0 cc=${CC:-cc}
  t=$(mktemp -d)
  mkdir -p "$t/include/rocketgym" "$t/util" "$t/env" "$t/agents"
  echo '#include "rocketgym/a.h"' >"$t/include/rocketgym/b.h"
  : >"$t/include/rocketgym/a.h"
  echo '#include "rocketgym/b.h"' >"$t/util/u.h"
  printf '#include "u.h"\n#include "e.h"\n' >"$t/env/e.c"
  : >"$t/env/e.h"
  printf 'int g(void);\nint f(void) { return g(); }\n' >"$t/agents/a.c"
  printf 'int f(void);\nint g(void) { return 1; }\n' >"$t/agents/b.c"
  rules=(util=util env=util,env agents=util,agents)
  includes "$t" "${rules[@]}" >/dev/null || { echo "FAIL: selftest: a clean tree was refused"; bad=1; }
  echo '#include "e.h"' >"$t/agents/leak.c"
  includes "$t" "${rules[@]}" | grep -q 'agents/leak.c includes "e.h"' ||
    { echo "FAIL: selftest: agents/ including env/e.h was not reported"; bad=1; }
  rm "$t/agents/leak.c"
  : >"$t/agents/e.h"
  includes "$t" "${rules[@]}" | grep -q 'names repeat across directories: e.h' ||
    { echo "FAIL: selftest: env/e.h and agents/e.h were not reported"; bad=1; }
  rm "$t/agents/e.h"
  echo '#include "e.c"' >"$t/env/e.h"
  includes "$t" "${rules[@]}" | grep -q 'cycle' || { echo "FAIL: selftest: the cycle e.c -> e.h -> e.c was not reported"; bad=1; }
  mkdir -p "$t/o/x.dir"
  "$cc" -c "$t/agents/a.c" -o "$t/o/x.dir/a.c.o" && "$cc" -c "$t/agents/b.c" -o "$t/o/x.dir/b.c.o" || bad=1
  calls "$t/o/x.dir/a.c.o" "$t/o/x.dir/b.c.o" >/dev/null || { echo "FAIL: selftest: a one-way call was refused"; bad=1; }
  printf 'int f(void);\nint g(void) { return f(); }\n' >"$t/agents/b.c"
  "$cc" -c "$t/agents/b.c" -o "$t/o/x.dir/b.c.o" || bad=1
  calls "$t/o/x.dir/a.c.o" "$t/o/x.dir/b.c.o" | grep -q 'circle' || { echo "FAIL: selftest: the circle a.c <-> b.c was not reported"; bad=1; }
  rm -rf "$t"
  [ $bad = 0 ] && echo "ok: the checks report a forbidden include, an include cycle, a repeated name and a call circle"
  return $bad
}

mode=${1:-}
shift || true
case $mode in
  includes) includes "$@" ;;
  calls) calls "$@" ;;
  selftest) selftest ;;
  *) echo "usage: check.sh includes ROOT LAYER=SEEN,... | calls OBJECT... | selftest" >&2; exit 2 ;;
esac
