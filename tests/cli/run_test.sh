#!/bin/sh
# End-to-end tests of `cagex run` and `cagex deform` on the project's own
# examples: outputs, metrics.json, kept faces, bad input, nothing half-written.
# usage: run_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

# 1. A run with a quad target and a reference answer.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" \
  --t0 "$EX/longneck-quad-rest.obj" --reference "$EX/longneck-quad-gallop-reference.obj" \
  --out "$TMP/out" --quiet
check "[ \$? -eq 0 ]" "run exits 0"
for f in T1.obj cage.obj cage_deformed.obj S0_aligned.obj S1_aligned.obj metrics.json; do
  check "[ -s '$TMP/out/$f' ]" "writes $f"
done
# Quads stay quads: as many faces with 4 corners in T1 as in T0.
q0=$(grep -c '^f [^ ]* [^ ]* [^ ]* [^ ]*$' "$EX/longneck-quad-rest.obj")
q1=$(grep -c '^f [^ ]* [^ ]* [^ ]* [^ ]*$' "$TMP/out/T1.obj")
check "[ '$q0' -gt 0 ] && [ '$q0' -eq '$q1' ]" "quad faces kept ($q0 -> $q1)"
python3 - "$TMP/out/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
t = m["targets"][0]
for key in ("stage_seconds", "sizes", "fit", "cage", "warnings", "params"):
    assert key in m, key
assert m["sizes"]["Nc"] > 0 and m["sizes"]["Fc"] > 0
assert t["reference"]["rms"] < t["do_nothing"]["rms"], t
assert t["outside_points"] == 0
print("ok: metrics.json: error %.4f vs do nothing %.4f" % (t["reference"]["rms"], t["do_nothing"]["rms"]))
PY

# 2. Project file round trip: --save-project, then `cagex run PROJECT`.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --coords gc --cage box --out "$TMP/out2" --save-project "$TMP/p.json" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/p.json' ]" "save project"
"$CAGEX" run "$TMP/p.json" --out "$TMP/out3" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/out3/T1.obj' ]" "run from project file"
python3 - "$TMP/out3/metrics.json" <<'PY' || fail=1
import json, sys
p = json.load(open(sys.argv[1]))["params"]
assert p["coordinates"]["kind"] == "gc" and p["cage"]["kind"] == "box", p
print("ok: project parameters used")
PY

# 2b. Project values are checked like options: one line naming the file and key.
for bad in '"interpolation": {"frames": 2.7}' '"interpolation": {"frames": -5}' '"frames": 1e10' \
           '"detail": {"omega": -1}' '"cage": {"vertices": 4294967296}' '"fit": {"mode": "fast"}' \
           '"coordinates": {"kind": 3}' '"colour": 1'; do
  printf '{"s0": "%s", "s1": "%s", "t0": ["%s"], %s}\n' "$EX/quadruped-rest.obj" "$EX/quadruped-gallop.obj" \
    "$EX/longneck-rest.obj" "$bad" > "$TMP/bad.json"
  "$CAGEX" run "$TMP/bad.json" --out "$TMP/bad" 2> "$TMP/err.txt"
  rc=$?
  check "[ $rc -eq 2 ] && [ \$(wc -l < '$TMP/err.txt') -eq 1 ] && grep -q 'bad.json' '$TMP/err.txt' && [ ! -e '$TMP/bad' ]" \
    "project $bad refused: $(cat "$TMP/err.txt")"
done
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --omega nan --out "$TMP/bad" 2> "$TMP/err.txt"
check "[ \$? -eq 2 ] && grep -q 'omega' '$TMP/err.txt'" "--omega nan refused: $(cat "$TMP/err.txt")"
# A version 1 project (before the parameter table) still reads.
printf '{"s0": "%s", "s1": "%s", "t0": ["%s"], "coords": "gc", "omega": -1, "frames": 2, "interp": "arap", "optimize": true, "align": {"flips": [false, false, false]}}\n' \
  "$EX/quadruped-rest.obj" "$EX/quadruped-gallop.obj" "$EX/longneck-rest.obj" > "$TMP/v1.json"
"$CAGEX" run "$TMP/v1.json" --out "$TMP/out-v1" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/out-v1/frame_003.obj' ] && [ ! -e '$TMP/out-v1/frame_004.obj' ]" "version 1 project runs"

# 2c. Several targets: every target gets T1, T_op and its frames (paper Fig. 17).
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --t0 "$EX/longneck-quad-rest.obj" --frames 2 --out "$TMP/multi" --quiet
for f in T1_0.obj T1_1.obj T_op_0.obj T_op_1.obj frame_0_000.obj frame_0_003.obj frame_1_000.obj frame_1_003.obj; do
  check "[ -s '$TMP/multi/$f' ]" "several targets: writes $f"
done

# 3. Bad input: one line on stderr naming the file, non-zero exit, no output folder.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/longneck-rest.obj" --t0 "$EX/longneck-rest.obj" \
  --out "$TMP/bad" 2> "$TMP/err.txt"
rc=$?
check "[ $rc -ne 0 ]" "mismatched S1 fails (exit $rc)"
check "[ \$(wc -l < '$TMP/err.txt') -eq 1 ] && grep -q 'longneck-rest.obj' '$TMP/err.txt'" "one line naming the file: $(cat "$TMP/err.txt")"
check "[ ! -e '$TMP/bad' ]" "nothing written on failure"
"$CAGEX" run --s0 "$TMP/missing.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --out "$TMP/bad" 2> "$TMP/err.txt"
check "[ \$? -ne 0 ] && grep -q 'missing.obj' '$TMP/err.txt' && [ ! -e '$TMP/bad' ]" "missing file: $(cat "$TMP/err.txt")"
check "[ -z \"\$(ls -A '$TMP' | grep tmp-)\" ]" "no temporary folder left"

# 3b. Exit codes and the output folder (README "Exit codes").
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --bogus 2> "$TMP/err.txt"
check "[ \$? -eq 2 ] && [ \$(wc -l < '$TMP/err.txt') -eq 1 ]" "unknown option: exit 2, one line: $(cat "$TMP/err.txt")"
mkdir -p "$TMP/notarun" && echo keep > "$TMP/notarun/mine.txt"
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --out "$TMP/notarun" 2> "$TMP/err.txt"
check "[ \$? -eq 2 ] && [ -f '$TMP/notarun/mine.txt' ] && [ \$(ls '$TMP/notarun' | wc -l) -eq 1 ]" \
  "a folder of other files is refused before computing: $(cat "$TMP/err.txt")"
: > "$TMP/afile"
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --out "$TMP/afile" 2> "$TMP/err.txt"
check "[ \$? -eq 2 ]" "--out that is a file: exit 2: $(cat "$TMP/err.txt")"
# A re-run with fewer frames replaces the folder as a whole: no stale frames.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --frames 5 --interp linear --out "$TMP/rerun" --quiet
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --frames 1 --interp linear --out "$TMP/rerun" --quiet
check "[ -s '$TMP/rerun/frame_002.obj' ] && [ ! -e '$TMP/rerun/frame_003.obj' ]" "re-run leaves only its own frames"
# A killed run's temporary folder is removed by the next run.
mkdir -p "$TMP/.rerun.tmp-999999999" && echo x > "$TMP/.rerun.tmp-999999999/T1.obj"
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --frames 0 --out "$TMP/rerun" --quiet
check "[ ! -e '$TMP/.rerun.tmp-999999999' ]" "stale temporary of a dead run removed"
# More threads than cores: a note, not a library warning; --quiet says nothing.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --frames 0 --threads 999 --out "$TMP/threads" --quiet 2> "$TMP/err.txt"
check "[ \$? -eq 0 ] && [ ! -s '$TMP/err.txt' ]" "--threads 999 --quiet is quiet: $(cat "$TMP/err.txt")"
# Without an X display, --screenshots fails with one line and keeps the outputs.
env -u DISPLAY "$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" \
  --t0 "$EX/longneck-rest.obj" --frames 0 --out "$TMP/nodisplay" --screenshots --quiet 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 3 ] && [ \$(wc -l < '$TMP/err.txt') -eq 1 ] && [ -s '$TMP/nodisplay/T1.obj' ]" \
  "no display: exit $rc, one line, outputs kept: $(cat "$TMP/err.txt")"
env -u DISPLAY "$CAGEX" render "$TMP/nodisplay" 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 3 ] && [ \$(wc -l < '$TMP/err.txt') -eq 1 ]" "render without a display: exit $rc: $(cat "$TMP/err.txt")"
# A number JSON cannot hold (found by fuzz_project): one ParseError naming the file, exit 2.
printf '{"version": 2, "detail": {"omega": 1e509}}' > "$TMP/overflow.json"
"$CAGEX" run "$TMP/overflow.json" --out "$TMP/overflow" 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 2 ] && grep -q 'overflow.json' '$TMP/err.txt'" "project number overflow: exit $rc: $(cat "$TMP/err.txt")"
# SIGTERM ends a run within about a second, exit 130, nothing half-written.
# The signal is sent once the run reports its first stage (its handlers are
# installed by then), not after a fixed sleep that a loaded machine outlasts
# in start-up.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --coords hc --frames 50 --out "$TMP/killed" --json-progress 2> "$TMP/err.txt" &
pid=$!
for _ in $(seq 1 300); do
  grep -q '"stage"' "$TMP/err.txt" 2>/dev/null && break
  sleep 0.05
done
sleep 0.2
kill -TERM $pid
t0=$(date +%s%N)
wait $pid
rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
check "[ $rc -eq 130 ] && [ $ms -lt 1500 ] && [ ! -e '$TMP/killed' ]" "SIGTERM: exit $rc after $ms ms, nothing written"

# 4. cagex deform: moving the cage rigidly moves the model rigidly.
awk '/^v /{printf "v %.9f %.9f %.9f\n", $2 + 1.0, $3 - 0.5, $4 + 2.0; next} {print}' "$TMP/out/cage.obj" > "$TMP/moved_cage.obj"
"$CAGEX" deform --model "$EX/longneck-rest.obj" --cage "$TMP/out/cage.obj" --deformed-cage "$TMP/moved_cage.obj" \
  --coords mvc --out "$TMP/deformed.obj" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/deformed.obj' ]" "deform runs"
python3 - "$EX/longneck-rest.obj" "$TMP/deformed.obj" <<'PY' || fail=1
import sys
def verts(p):
    return [tuple(map(float, l.split()[1:4])) for l in open(p) if l.startswith("v ")]
a, b = verts(sys.argv[1]), verts(sys.argv[2])
assert len(a) == len(b)
err = max(abs(q[0] - p[0] - 1.0) + abs(q[1] - p[1] + 0.5) + abs(q[2] - p[2] - 2.0) for p, q in zip(a, b))
assert err < 1e-6, err
print("ok: deform reproduces a translation (max error %.2e)" % err)
PY
# A deformed cage whose faces are listed in another order is the same cage.
{ grep '^v ' "$TMP/moved_cage.obj"; grep '^f ' "$TMP/moved_cage.obj" | tac; } > "$TMP/moved_cage_reordered.obj"
"$CAGEX" deform --model "$EX/longneck-rest.obj" --cage "$TMP/out/cage.obj" \
  --deformed-cage "$TMP/moved_cage_reordered.obj" --coords mvc --out "$TMP/deformed2.obj" --quiet
check "[ \$? -eq 0 ] && cmp -s '$TMP/deformed.obj' '$TMP/deformed2.obj'" "deform accepts the cage's faces in another order"
# 5. Huge polygons (issue 19): a CAD-style cylinder capped by two 20000-gons
# runs through every stage (was: 54 s in the fold checks and the polygon
# Laplacian, quadratic and cubic in the cap's size). Bounded by timeout.
python3 - "$TMP/cylinder.obj" <<'PY'
import math, sys
n = 20000
with open(sys.argv[1], "w") as f:
    for z in (0, 1):
        for i in range(n):
            a = 2 * math.pi * i / n
            f.write("v %r %r %d\n" % (math.cos(a), math.sin(a), z))
    for i in range(n):
        j = (i + 1) % n
        f.write("f %d %d %d %d\n" % (i + 1, j + 1, n + j + 1, n + i + 1))
    f.write("f " + " ".join(str(n - i) for i in range(n)) + "\n")
    f.write("f " + " ".join(str(n + i + 1) for i in range(n)) + "\n")
PY
timeout 120 "$CAGEX" run --s0 "$TMP/cylinder.obj" --s1 "$TMP/cylinder.obj" --t0 "$TMP/cylinder.obj" \
  --frames 2 --out "$TMP/cylinder" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/cylinder/T_op.obj' ]" "a cylinder with 20000-gon caps runs through every stage within the timeout"

# 6. A source sequence with the target's answer per frame (--sequence-reference):
# every frame's error in metrics.json, frame 0's equal to the single pose's.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" "$EX/quadruped-rest.obj" \
  --t0 "$EX/longneck-rest.obj" --reference "$EX/longneck-gallop-reference.obj" \
  --sequence-reference "$EX/longneck-gallop-reference.obj" "$EX/longneck-rest.obj" \
  --frames 0 --out "$TMP/seqref" --quiet
check "[ \$? -eq 0 ]" "a sequence with per-frame answers runs"
python3 - "$TMP/seqref/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
r = m["sequence"]["targets"][0]["reference"]
t = m["targets"][0]
assert len(r["rms"]) == 2 and len(r["rms_offset_removed"]) == 2 and len(r["max"]) == 2, r
assert r["rms"][0] == t["reference_optimized"]["rms"], (r["rms"][0], t["reference_optimized"])
assert r["rms"][1] < r["rms"][0], r  # back to the rest pose: close to T0
assert abs(r["rms_mean"] - sum(r["rms"]) / 2) < 1e-15
print("ok: per-frame errors", r["rms"])
PY
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" "$EX/quadruped-rest.obj" \
  --t0 "$EX/longneck-rest.obj" --sequence-reference "$EX/longneck-rest.obj" \
  --frames 0 --out "$TMP/seqref_bad" --quiet 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 2 ] && grep -q '1 --sequence-reference files for 2 frames' '$TMP/err.txt'" "a wrong count of per-frame answers: exit $rc: $(cat "$TMP/err.txt")"

# Local cages (issue 15): on by default (6 parts, blend 0.03, margin 1, the
# linear blend), the metrics,
# --no-local-cages gives the global cage alone, a source sequence takes the
# global cage and says so in metrics.json, bad values refused with exit 2.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --reference "$EX/longneck-gallop-reference.obj" --frames 0 --out "$TMP/local" --quiet
check "[ \$? -eq 0 ]" "the default run (local cages) runs"
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --reference "$EX/longneck-gallop-reference.obj" --no-local-cages --frames 0 --out "$TMP/global" --quiet
check "[ \$? -eq 0 ]" "--no-local-cages runs"
python3 - "$TMP/local/metrics.json" "$TMP/global/metrics.json" "$TMP/seqref/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
t = m["targets"][0]
lc = t["local_cages"]
assert lc["applied"] and lc["requested_parts"] == 6 and lc["blend"] == 0.03, lc
assert lc["margin"] == 1.0 and lc["anchor"] == 0.0 and lc["blend_kind"] == "linear", lc
assert lc["parts"] == len(lc["per_part"]) and 0 < lc["caged_parts"] <= lc["parts"], lc
for p in lc["per_part"]:
    if p["caged"]:
        assert p["cage_vertices"] == 8 and p["local_residual_relative"] < p["global_residual_relative"], p
        assert p["fit_vertices"] >= p["source_vertices"], p
assert t["optimize"]["inverted_faces"] == 0, t["optimize"]
g = json.load(open(sys.argv[2]))["targets"][0]
assert "local_cages" not in g, g.get("local_cages")
# Measured: the local cages lower the example's error (0.0300 -> 0.0256).
assert t["reference_optimized"]["rms"] < 0.9 * g["reference_optimized"]["rms"], (t["reference_optimized"], g["reference_optimized"])
assert lc["decided_on_frame"] == 0, lc
# A source sequence (the gallop, then the rest pose): the parts are decided on
# the frame furthest from S0, the gallop, frame 0, so they are the single pose's.
s = json.load(open(sys.argv[3]))["targets"][0]["local_cages"]
assert s["applied"] and s["decided_on_frame"] == 0 and s["caged_parts"] == lc["caged_parts"], s
print("ok: local cages", lc["parts"], "parts,", lc["caged_parts"], "caged, T_op error", t["reference_optimized"]["rms"],
      "against", g["reference_optimized"]["rms"], "with the global cage")
PY
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --local-cages --local-parts 0 --out "$TMP/local_bad" 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 2 ] && grep -q 'fit.local_parts' '$TMP/err.txt' && [ ! -e '$TMP/local_bad' ]" "--local-parts 0: exit $rc: $(cat "$TMP/err.txt")"

exit $fail
