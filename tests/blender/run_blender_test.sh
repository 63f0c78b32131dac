#!/bin/sh
# run_blender_test.sh TEST.py ADDON.zip CAGEX EXAMPLES WORKDIR
# Runs TEST.py in a headless Blender with a fresh user scripts folder (the
# add-on is installed there, not into the user's Blender); exit 77 (ctest:
# skipped) when there is no blender.
set -eu
if ! command -v blender >/dev/null 2>&1; then
  echo "blender_addon: SKIPPED: no 'blender' on PATH (Debian: apt-get install blender; scripts/test.sh installs it)"
  exit 77
fi
test_py=$1 zip=$2 cli=$3 examples=$4 work=$5
rm -rf "$work"
mkdir -p "$work/scripts"
BLENDER_USER_SCRIPTS="$work/scripts" BLENDER_USER_CONFIG="$work/config" \
  exec blender -b --factory-startup --python-exit-code 1 --python "$test_py" -- "$zip" "$cli" "$examples" "$work"
