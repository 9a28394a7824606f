#!/usr/bin/env bash
# run.sh BUILD_DIR SOURCE_DIR CC CXX CHECK: a user's view of the installed library. Installs
# BUILD_DIR into a temporary prefix, MOVES the prefix, then, against the moved prefix, runs CHECK:
#   relocatable  no installed file names the build tree, the source tree or the first prefix
#   headers      every public header compiles alone as C11 and as C++11 (-Wall -Wextra -pedantic
#                -Werror), and the environment library's link line holds no LAPACKE
#   cmake        examples/c/ configured out of tree with find_package(rocketgym) (C and C++), and
#                the static targets
#   pkgconfig    examples/c/minimal.c and random_agent.c built with a plain `cc ... $(pkg-config ...)`
#   versions     rocketgym.pc, the CMake package version and rg_version() agree
# Each built program runs and must have stepped an episode. Prints "FAIL: ..." and exits 1 on
# any failure.
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) cc=$3 cxx=$4 check=$5
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rocketgym-consumer-$check.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$tmp/first" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "install"; }
mv "$tmp/first" "$tmp/prefix"
P=$tmp/prefix
libdir=$(dirname "$(find "$P" -name rocketgym.pc | head -1)")
libdir=${libdir%/pkgconfig}
[ -f "$libdir/pkgconfig/rocketgym.pc" ] || fail "no rocketgym.pc under $P"
export PKG_CONFIG_PATH=$libdir/pkgconfig

case $check in
relocatable)
  for f in include/rocketgym/rocketgym.h bin/train bin/simulate share/rocketgym/configs/takeoff.json \
           share/doc/rocketgym/LICENSE; do
    [ -e "$P/$f" ] || fail "not installed: $f"
  done
  major=$(sed -n 's/^#define RG_VERSION_MAJOR //p' "$src/include/rocketgym/version.h")
  for l in rocketgym rocketgym_agents rocketgym_analysis; do
    for f in "lib$l.so" "lib$l.so.$major" "lib$l.a" "pkgconfig/${l//_/-}.pc"; do
      [ -e "$libdir/$f" ] || fail "not installed: $libdir/$f"
    done
    soname=$(readelf -d "$libdir/lib$l.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
    [ "$soname" = "lib$l.so.$major" ] || fail "lib$l.so has SONAME '$soname', want lib$l.so.$major"
  done
  [ -z "$(find "$P/include" -name io.h -o -name '*internal*')" ] || fail "an internal header was installed"
  for f in $(find "$P" -type f \( -perm -u+x -o -name '*.so*' \)); do
    rp=$(readelf -d "$f" 2>/dev/null | sed -n 's/.*R[UN]*PATH).*\[\(.*\)\]/\1/p')
    [ -z "$rp" ] || [ "$rp" = '$ORIGIN' ] || fail "$f has run path '$rp'"
  done
  hits=$(grep -rlI -e "$build" -e "$src" -e "$tmp/first" "$P" || true)
  [ -z "$hits" ] || fail "installed files name absolute build paths: $hits"
  echo "ok: installed files are relative to the prefix"
  ;;
headers)
  for h in "$P"/include/rocketgym/*.h; do
    name=rocketgym/$(basename "$h")
    printf '#include "%s"\n#include "%s"\nint main(void) { return 0; }\n' "$name" "$name" >"$tmp/h.c"
    "$cc" -std=c11 -Wall -Wextra -pedantic -Werror -I"$P/include" -c "$tmp/h.c" -o "$tmp/h.o" \
      || fail "$name does not compile alone as C11"
    cp "$tmp/h.c" "$tmp/h.cpp"
    "$cxx" -std=c++11 -Wall -Wextra -pedantic -Werror -I"$P/include" -c "$tmp/h.cpp" -o "$tmp/h.o" \
      || fail "$name does not compile alone as C++11"
  done
  if pkg-config --libs --static rocketgym | grep -qi lapack; then fail "rocketgym.pc links LAPACKE"; fi
  if readelf -d "$libdir/librocketgym.so" | grep NEEDED | grep -qi lapack; then
    fail "librocketgym.so needs LAPACKE"
  fi
  echo "ok: every public header compiles alone as C11 and C++11; the environment needs no LAPACKE"
  ;;
cmake)
  cmake -S "$src/examples/c" -B "$tmp/b" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_C_COMPILER="$cc" \
        -DCMAKE_CXX_COMPILER="$cxx" >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; fail "configure"; }
  cmake --build "$tmp/b" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "build"; }
  "$tmp/b/random_agent" 2 7 | tee "$tmp/c.out"
  grep -Eq '^episode  1: .* after +[1-9][0-9]* steps' "$tmp/c.out" || fail "the C program stepped no episode"
  "$tmp/b/pd_agent" 3 | tee "$tmp/cxx.out"
  grep -Eq 'pd episode of [1-9][0-9]* steps' "$tmp/cxx.out" || fail "the C++ program stepped no episode"
  # The static targets, from a project of two lines more.
  mkdir "$tmp/s"
  printf 'cmake_minimum_required(VERSION 3.18)\nproject(s LANGUAGES CXX)\nfind_package(rocketgym CONFIG REQUIRED)\nadd_executable(pd_agent %s/examples/c/pd_agent.cpp)\ntarget_link_libraries(pd_agent PRIVATE rocketgym::agents_static rocketgym::analysis_static)\n' \
    "$src" >"$tmp/s/CMakeLists.txt"
  cmake -S "$tmp/s" -B "$tmp/sb" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_COMPILER="$cxx" >"$tmp/s.log" 2>&1 \
    && cmake --build "$tmp/sb" >>"$tmp/s.log" 2>&1 || { cat "$tmp/s.log"; fail "static targets"; }
  if readelf -d "$tmp/sb/pd_agent" | grep NEEDED | grep -q librocketgym; then fail "static targets link a shared library"; fi
  "$tmp/sb/pd_agent" 3 | cmp - "$tmp/cxx.out" || fail "static and shared C++ builds differ"
  echo "ok: find_package(rocketgym) from C and C++ against a moved prefix, shared and static targets"
  ;;
pkgconfig)
  # The ten-line program of docs/c-library.md, then the random agent.
  # shellcheck disable=SC2046
  cc -o "$tmp/minimal" "$src/examples/c/minimal.c" $(pkg-config --cflags --libs rocketgym)
  LD_LIBRARY_PATH=$libdir "$tmp/minimal" | tee "$tmp/minimal.out"
  grep -Eq '^[1-9][0-9]* steps, [a-z]+, return' "$tmp/minimal.out" || fail "the ten-line program stepped no episode"
  # shellcheck disable=SC2046
  "$cc" -std=c11 -o "$tmp/random_agent" "$src/examples/c/random_agent.c" $(pkg-config --cflags --libs rocketgym)
  LD_LIBRARY_PATH=$libdir "$tmp/random_agent" 2 7 | tee "$tmp/c.out"
  grep -Eq '^episode  1: .* after +[1-9][0-9]* steps' "$tmp/c.out" || fail "the program stepped no episode"
  # Statically, with the dependencies pkg-config names.
  # shellcheck disable=SC2046
  "$cc" -std=c11 -o "$tmp/random_agent_static" "$src/examples/c/random_agent.c" \
    $(pkg-config --cflags rocketgym) "$libdir/librocketgym.a" $(pkg-config --libs --static rocketgym | sed 's/-lrocketgym//')
  if readelf -d "$tmp/random_agent_static" | grep NEEDED | grep -q librocketgym; then
    fail "the static build links the shared library"
  fi
  "$tmp/random_agent_static" 2 7 | cmp - "$tmp/c.out" || fail "static and shared builds differ"
  echo "ok: cc with pkg-config against a moved prefix, shared and static"
  ;;
versions)
  pc=$(pkg-config --modversion rocketgym)
  for m in rocketgym-agents rocketgym-analysis; do
    [ "$(pkg-config --modversion $m)" = "$pc" ] || fail "$m.pc has version $(pkg-config --modversion $m), not $pc"
  done
  printf 'cmake_minimum_required(VERSION 3.18)\nproject(v LANGUAGES C)\nfind_package(rocketgym %s EXACT CONFIG REQUIRED)\nmessage(STATUS "rocketgym=${rocketgym_VERSION}")\n' \
    "$pc" >"$tmp/CMakeLists.txt"
  cm=$(cmake -S "$tmp" -B "$tmp/vb" -DCMAKE_PREFIX_PATH="$P" 2>&1 | sed -n 's/^-- rocketgym=//p')
  printf '#include <stdio.h>\n#include "rocketgym/version.h"\nint main(void) { printf("%%s %%d\\n", rg_version(), rg_version_number()); return 0; }\n' >"$tmp/v.c"
  # shellcheck disable=SC2046
  "$cc" -o "$tmp/v" "$tmp/v.c" $(pkg-config --cflags --libs rocketgym)
  read -r lib num < <(LD_LIBRARY_PATH=$libdir "$tmp/v")
  IFS=. read -r ma mi pa <<<"$pc"
  echo "rocketgym.pc $pc, CMake package $cm, rg_version() $lib ($num)"
  [ "$cm" = "$pc" ] && [ "$lib" = "$pc" ] && [ "$num" = $((ma * 10000 + mi * 100 + pa)) ] || fail "versions differ"
  soname=$(readelf -d "$libdir/librocketgym.so" | sed -n 's/.*(SONAME).*\[librocketgym\.so\.\(.*\)\]/\1/p')
  [ "$soname" = "$ma" ] || fail "SONAME major $soname is not the version's major $ma"
  echo "ok: the versions agree"
  ;;
*) fail "unknown check $check" ;;
esac
