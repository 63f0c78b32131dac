#!/usr/bin/env bash
# Configures the one sanitized build that scripts/sanitize.sh and
# scripts/fuzz.sh share (RELIABILITY.md): clang, AddressSanitizer +
# UndefinedBehaviorSanitizer on the project's code (the CGAL translation units
# uninstrumented unless CAGEX_SANITIZE_CGAL=ON is passed), the libFuzzer
# harnesses of the readers, the unit and command-line tests; no GUI, no
# benchmarks. One build for both saves a whole compile of the core in CI.
# Usage: scripts/configure-sanitized.sh BUILD_DIR [extra cmake arguments]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="$1"
shift
[ -f "$dir/build.ninja" ] && exit 0
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
werror=OFF
if [ -n "${CI:-}" ]; then werror=ON; fi
cmake -S "$top" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
  -DCAGEX_SANITIZE=address,undefined -DCAGEX_FUZZ=ON -DCAGEX_WARNINGS_AS_ERRORS=$werror \
  -DCAGEX_BUILD_GUI=OFF -DCAGEX_BUILD_BENCHMARKS=OFF "$@" >/dev/null
