#!/usr/bin/env bash
# Installs the Debian packages (if missing), configures and builds Cage Explorer
# in build/ (Release, Ninja). Extra arguments go to the build tool.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/scripts/install-deps.sh"
build="${CAGEX_BUILD_DIR:-$top/build}"
if [ ! -f "$build/build.ninja" ]; then
  # CI (CI set) treats warnings in the project's code as errors.
  werror=OFF
  if [ -n "${CI:-}" ]; then werror=ON; fi
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCAGEX_WARNINGS_AS_ERRORS=$werror >/dev/null
fi
cmake --build "$build" "$@"
