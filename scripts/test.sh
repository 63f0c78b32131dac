#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole suite
# (labels unit, cli, render, gui, data, install) under one X display. The
# test tools (Blender, Chromium, poppler, ffmpeg, pytest) are installed first.
# Extra arguments go to ctest, e.g. scripts/test.sh -L unit
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CAGEX_BUILD_DIR:-$top/build}"
"$top/scripts/install-deps.sh" --test-tools
"$top/scripts/build.sh"
# Tools of the test set-up only (not needed to build or run Cage Explorer):
# Blender imports the exported glTF and ffmpeg/ffprobe decode the exported
# videos (tests/cli/animation_export_test.sh); skipped with a message where absent.
test_tools=()
for p in blender ffmpeg; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || test_tools+=("$p")
done
if [ ${#test_tools[@]} -gt 0 ]; then
  echo "test: installing the test tools: ${test_tools[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${test_tools[@]}" >/dev/null || \
    echo "test: could not install ${test_tools[*]}: those checks are skipped" >&2
fi
cd "$build"
"$top/scripts/with-display.sh" ctest --output-on-failure -j2 "$@"
