#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (clang) build of the library,
# the command line and the unit and CLI tests ($CAGEX_SANITIZE_BUILD_DIR,
# default build-asan, shared with scripts/fuzz.sh), then those tests, then
# valgrind on the VTP reader tests of the regular build (RELIABILITY.md).
# Any report fails the run. .ci/run runs it.
# Usage: scripts/sanitize.sh [ctest arguments]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CAGEX_BUILD_DIR:-$top/build}"
asan_build="${CAGEX_SANITIZE_BUILD_DIR:-$top/build-asan}"
"$top/scripts/install-deps.sh" --fuzz-tools
"$top/scripts/configure-sanitized.sh" "$asan_build"
# The unit tests, the command line and its tests (no GUI, no render tests:
# VTK's OpenGL under Xvfb is not ours to sanitize).
tests=$(cd "$asan_build" && ninja -t targets all | sed -n 's#^tests/unit/\([a-z_]*\): CXX_EXECUTABLE.*#\1#p' | sort -u)
cmake --build "$asan_build" --target cagex fuzz_make_seeds info_cli_test $tests
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
regex="^($(echo $tests info_cli_test cli_run fuzz_seeds | tr ' ' '|'))\$"
(cd "$asan_build" && "$top/scripts/with-display.sh" ctest --output-on-failure -j2 -R "$regex" "$@")
# valgrind: the VTP reader tests (VTK's reader is not instrumented above).
"$top/scripts/build.sh" --target mesh_io_test bad_input_test
for t in mesh_io_test bad_input_test; do
  valgrind --error-exitcode=9 --quiet --suppressions="$top/tests/fuzz/valgrind.supp" \
    "$build/tests/unit/$t" --gtest_filter='*Vtp*:*VTP*:*vtp*' --gtest_brief=1
done
echo "sanitize: ASan+UBSan unit and CLI tests clean; valgrind clean on the VTP reader tests"
