#!/usr/bin/env bash
# ctest fuzz_seeds: make_seeds writes a non-empty corpus per format, and
# `cagex info` reads every mesh seed (the seeds start the fuzzers on valid input).
set -euo pipefail
make_seeds="$1" cagex="$2" examples="$3"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$make_seeds" "$examples" "$out" >/dev/null
for f in obj off ply stl om vtp project cage; do
  n=$(find "$out/$f" -type f | wc -l)
  [ "$n" -gt 0 ] || { echo "no seeds for $f" >&2; exit 1; }
done
for m in "$out"/{obj,off,ply,stl,om,vtp,cage}/*; do
  "$cagex" info "$m" >/dev/null || { echo "a seed is refused: $m" >&2; exit 1; }
done
echo "fuzz_seeds: $(find "$out" -type f | wc -l) seeds, every mesh seed reads"
