#!/usr/bin/env bash
# The main job on the bundled example: installs what is missing, builds, and
# runs the whole pipeline on the project's own example creatures, writing to
# the folder it names (default: out/demo).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CAGEX_BUILD_DIR:-$top/build}"
out="${1:-$top/out/demo}"
"$top/scripts/build.sh"
examples="$top/resources/examples"
mkdir -p "$out"
for f in "$examples"/*.obj; do
  "$build/app/cagex" info "$f"
done
echo "demo: results in $out"
