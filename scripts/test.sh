#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole suite
# (labels unit, cli, render, gui, data, install) under one X display. The
# test tools (Blender, Chromium, poppler, ffmpeg, pytest, groff and man) are installed first.
# Extra arguments go to ctest, e.g. scripts/test.sh -L unit
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CAGEX_BUILD_DIR:-$top/build}"
"$top/scripts/install-deps.sh" --test-tools
"$top/scripts/build.sh"
cd "$build"
"$top/scripts/with-display.sh" ctest --output-on-failure -j2 "$@"
