#!/usr/bin/env bash
# Installs every Debian 12 package Cage Explorer needs to build, test and run.
# With --test-tools, also the real clients the tests check the outputs with
# (the test command, scripts/test.sh, asks for them; the main command does not);
# with --fuzz-tools, clang and valgrind for scripts/fuzz.sh and scripts/sanitize.sh.
# Idempotent: quiet and fast when everything is already present.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenmesh-dev libtbb-dev libsuitesparse-dev
  libvtk9-dev libvtk9-qt-dev qtbase5-dev libqt5opengl5-dev
  libcli11-dev nlohmann-json3-dev libtinygltf-dev libopenblas0-serial
  python3 python3-dev pybind11-dev python3-numpy
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  xvfb xauth x11-utils mesa-utils libgl1-mesa-dri
)
# The clients of the product's outputs, for the tests only: add a tool here
# when a test starts using it (tests skip with a message where one is absent).
TEST_TOOLS=(
  blender ffmpeg poppler-utils chromium python3-pytest groff-base man-db slurm-wlm
)
# scripts/fuzz.sh and scripts/sanitize.sh: clang with libFuzzer, valgrind.
FUZZ_TOOLS=(clang libclang-rt-14-dev valgrind)
for arg in "$@"; do
  case "$arg" in
    --test-tools) PACKAGES+=("${TEST_TOOLS[@]}") ;;
    --fuzz-tools) PACKAGES+=("${FUZZ_TOOLS[@]}") ;;
    *) echo "install-deps: unknown option $arg (--test-tools, --fuzz-tools)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done" >&2
