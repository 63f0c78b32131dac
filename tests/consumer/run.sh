#!/usr/bin/env bash
# ctest consumer_find_package: installs the build into a temporary prefix,
# configures and builds tests/consumer against it with find_package, and runs
# it on the bundled example; T1's first vertex must equal `cagex run`'s.
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/CageExplorer/CageExplorerConfig.cmake"
test -f "$work/prefix/include/cagex/pipeline/pipeline.h"
test -x "$work/prefix/bin/cagex"
# The command line's generated completion and man page.
test -f "$work/prefix/share/bash-completion/completions/cagex"
test -f "$work/prefix/share/man/man1/cagex.1"
# The Python package in the prefix's site-packages (lib/python3.X/dist-packages
# on Debian), importable from there with PYTHONPATH, and the Blender add-on zip.
test -f "$work/prefix/share/cage-explorer/blender/cagex_blender.zip"
init="$(find "$work/prefix/lib" -path '*/dist-packages/cagex/__init__.py' -o -path '*/site-packages/cagex/__init__.py')"
test -n "$init" || { echo "consumer: no cagex Python package under $work/prefix/lib" >&2; exit 1; }
site="$(dirname "$(dirname "$init")")"
PYTHONPATH="$site" /usr/bin/python3 -c "
import sys, cagex
assert cagex.__file__.startswith(sys.argv[1]), cagex.__file__
print('installed cagex', cagex.__version__, 'from', cagex.__file__)" "$site"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" "${launcher[@]}" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
ex="$src/resources/examples"
out="$("$work/build/consumer" "$ex/quadruped-rest.obj" "$ex/quadruped-gallop.obj" "$ex/longneck-rest.obj")"
echo "$out"
# The installed cagex gives the same T1 (first vertex of T1.obj, 17 digits).
"$work/prefix/bin/cagex" run --s0 "$ex/quadruped-rest.obj" --s1 "$ex/quadruped-gallop.obj" \
  --t0 "$ex/longneck-rest.obj" --frames 0 --out "$work/run" > "$work/run.log"
first="$(grep -m1 '^v ' "$work/run/T1.obj" | cut -d' ' -f2-)"
expected="T1 $(grep -c '^v ' "$work/run/T1.obj") vertices, first $first"
if [ "$out" != "$expected" ]; then
  echo "consumer: '$out', cagex run: '$expected'" >&2
  exit 1
fi
echo "consumer_find_package: the installed package builds a consumer whose T1 equals cagex run's"
