#!/usr/bin/env bash
# Issue 16's goals measured in one go (BENCHMARKS.md "Speed goals"): the cold
# horse run through `cagex run` (process start to exit, outputs written), the
# process start alone, the elephant's Eq. 5, 8 geodesic frames and its whole
# run, a perf profile of the horse run. Run it on an idle machine:
#   CAGEX_SHARED_DATA=/path/to/shared/data scripts/speed-goals.sh [BUILD_DIR]
# Prints medians of N runs (default 5, CAGEX_SPEED_RUNS).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${CAGEX_BUILD_DIR:-$top/build}}"
data="${CAGEX_SHARED_DATA:-$top/../shared/data}"
runs="${CAGEX_SPEED_RUNS:-5}"
cagex="$build/app/cagex"
[[ -x "$cagex" ]] || { echo "speed-goals: no $cagex (build first)" >&2; exit 1; }
[[ -d "$data/sumner" ]] || { echo "speed-goals: shared data not found at $data (set CAGEX_SHARED_DATA)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
H="$data/sumner/horse"
E="$data/elephant"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "commit: $(git -C "$top" rev-parse --short HEAD)"
# median of the wall seconds of a command run $runs times; the last run's
# metrics.json stays in $out/run.
median_wall() {
  local times=()
  for ((i = 0; i < runs; ++i)); do
    rm -rf "$out/run"
    local t0 t1
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {printf "%.3f (min %.3f, max %.3f)", a[int((NR+1)/2)], a[1], a[NR]}'
}
stages() {
  python3 - "$out/run/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
st = m.get("stage_seconds", {})
print("  total_seconds %.3f; stages: %s" % (m.get("total_seconds", 0), ", ".join("%s %.3f" % kv for kv in st.items())))
PY
}
echo "process start (cagex --version): $(median_wall "$cagex" --version) s"
echo "horse self, custom 40, GC, Eq. 5, 3 geodesic frames (issue 16's case): $(median_wall "$cagex" run --s0 "$H/horse-reference.obj" --s1 "$H/horse-01.obj" --t0 "$H/horse-reference.obj" --out "$out/run" --cage custom --cage-vertices 40 --coords gc --frames 3 --interp geodesic --quiet) s"
stages
echo "the same with the defaults (MVC joint cage): $(median_wall "$cagex" run --s0 "$H/horse-reference.obj" --s1 "$H/horse-01.obj" --t0 "$H/horse-reference.obj" --out "$out/run" --frames 3 --quiet) s"
stages
echo "elephant gallop 01 -> 05 onto itself, --optimize --frames 8: $(median_wall "$cagex" run --s0 "$E/elephant-gallop-01.obj" --s1 "$E/elephant-gallop-05.obj" --t0 "$E/elephant-gallop-01.obj" --out "$out/run" --optimize --frames 8 --quiet) s"
stages
if command -v perf > /dev/null; then
  echo "perf profile of the horse case (top shared objects, then symbols):"
  perf record -q -o "$out/perf.data" -F 2000 -g "$cagex" run --s0 "$H/horse-reference.obj" --s1 "$H/horse-01.obj" --t0 "$H/horse-reference.obj" --out "$out/run" --cage custom --cage-vertices 40 --coords gc --frames 3 --interp geodesic --quiet > /dev/null 2>&1 || true
  perf report -i "$out/perf.data" --no-children --sort dso --stdio 2> /dev/null | grep -E '^ +[0-9]' | head -8 || true
  perf report -i "$out/perf.data" --no-children --sort symbol --stdio 2> /dev/null | grep -E '^ +[0-9]' | head -12 | cut -c1-150 || true
fi
