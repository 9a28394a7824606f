#!/bin/sh
# check_symbols.sh LIB LIST: the dynamic symbols LIB defines (nm -D --defined-only) must be exactly
# the names in LIST, one a line, sorted. Prints the difference (+ exported but not listed, - listed
# but not exported) and fails on any. Regenerate a list after a deliberate API change with
#   nm -D --defined-only LIB | awk '{print $3}' | LC_ALL=C sort > LIST
set -eu
lib=$1 list=$2
got=$(nm -D --defined-only "$lib" | awk '{print $3}' | LC_ALL=C sort)
if [ -z "$got" ]; then
  echo "FAIL: nm found no symbols in $lib"
  exit 1
fi
diff=$(printf '%s\n' "$got" | diff -u "$list" - | sed -n 's/^\([-+]\)\([^-+]\)/\1\2/p' || true)
if [ -n "$diff" ]; then
  echo "FAIL: $lib exports differ from $list (+ exported, not listed; - listed, not exported):"
  printf '%s\n' "$diff"
  exit 1
fi
echo "ok: $lib exports the $(printf '%s\n' "$got" | wc -l) symbols of $list"
