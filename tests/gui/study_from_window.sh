#!/bin/sh
# The window's Study panel (issue 13): `cage-explorer --study DIR` takes the
# panel's path (its Run button, then a click on the top row): after the
# example's run the study runs in the background (cagex study on the saved
# project), its ranking fills the table, the top-ranked configuration is
# loaded into the window and run; the export after that run has the
# configuration's parameters and the same T1 as the study's run folder.
# usage: study_from_window.sh CAGE_EXPLORER SOURCE_DIR
set -u
GUI=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
"$GUI" --example --study "$TMP/s" --export "$TMP/export" --quit-after-run > "$TMP/gui.log" 2>&1
rc=$?
if [ $rc -ne 0 ] || [ ! -s "$TMP/s/study/study.json" ]; then
  echo "FAIL: cage-explorer --study (exit $rc)"; cat "$TMP/gui.log"; exit 1
fi
echo "ok: the window ran the study"
python3 - "$TMP" <<'PY' || fail=1
import json, os, sys
t = sys.argv[1]
s = json.load(open(os.path.join(t, "s/study/study.json")))
cs = s["configurations"]
assert len(cs) == 2 * 3 * 2, len(cs)  # the panel's default axes
top = cs[0]
log = open(os.path.join(t, "gui.log")).read()
assert "study: loading %s " % top["name"] in log, log[-2000:]
assert "study: " + s["recommendation"] in log
m = json.load(open(os.path.join(t, "export/metrics.json")))
p = m["params"]
assert p["coordinates"]["kind"] == top["coords"], p["coordinates"]
assert p["fit"]["regularizer"] == top["regularizer"] and p["fit"]["weight"] == top["regularize"], p["fit"]
kind, _, budget = top["cage"].partition(":")
assert p["cage"]["kind"] == kind and (not budget or p["cage"]["vertices"] == int(budget)), p["cage"]
run = os.path.join(t, "s/study/runs", top["name"])
assert open(os.path.join(run, "T1.obj")).read() == open(os.path.join(t, "export/T1.obj")).read(), "T1 differs"
print("ok: the top-ranked configuration %s was loaded and run; its T1 equals the study's" % top["name"])
PY
exit $fail
