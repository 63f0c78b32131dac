#!/usr/bin/env bash
# Fuzzes every reader (tests/fuzz, RELIABILITY.md) for SECONDS each (default
# 30) in the sanitized clang build ($CAGEX_FUZZ_BUILD_DIR, default build-asan,
# the one scripts/sanitize.sh uses; scripts/configure-sanitized.sh),
# starting from the seeds that the regular build's fuzz_make_seeds writes.
# Fails on the first crash, sanitizer report, leak or timeout; the input that
# caused it is kept in build-asan/findings/ (make it a regression test).
# Usage: scripts/fuzz.sh [SECONDS] [FORMAT...]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-30}"
shift || true
formats=("$@")
[ ${#formats[@]} -gt 0 ] || formats=(obj off ply stl om vtp project cage)
build="${CAGEX_BUILD_DIR:-$top/build}"
fuzz_build="${CAGEX_FUZZ_BUILD_DIR:-${CAGEX_SANITIZE_BUILD_DIR:-$top/build-asan}}"
"$top/scripts/install-deps.sh" --fuzz-tools
"$top/scripts/build.sh" --target fuzz_make_seeds
"$top/scripts/configure-sanitized.sh" "$fuzz_build"
cmake --build "$fuzz_build" --target $(printf 'fuzz_%s ' "${formats[@]}")
seeds="$fuzz_build/seeds"
rm -rf "$seeds"
"$build/tests/fuzz_make_seeds" "$top/resources/examples" "$seeds" >/dev/null
mkdir -p "$fuzz_build/findings"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for f in "${formats[@]}"; do
  corpus="$fuzz_build/corpus/$f"
  mkdir -p "$corpus"
  log="$fuzz_build/fuzz_$f.log"
  # -rss_limit_mb: a reader must refuse a huge claim, not allocate it.
  if ! (cd "$fuzz_build/findings" && "$fuzz_build/tests/fuzz/fuzz_$f" "$corpus" "$seeds/$f" \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 >"$log" 2>&1); then
    echo "fuzz: $f: FAILED, see $log and $fuzz_build/findings/" >&2
    tail -40 "$log" >&2
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  echo "fuzz: $f: $runs executions in ${seconds}s, no finding"
done
