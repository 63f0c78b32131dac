#!/bin/sh
# Issue 11: the window and the command line give the same result for the
# same project. `cagex run` writes a project and its outputs; the window
# opens that project, runs it through its VTK pipeline and exports
# (`cage-explorer --project P --export DIR --quit-after-run`); every mesh
# file must be byte-identical and metrics.json equal apart from the times.
# The comparison mode's branch B (GC) goes to DIR/B and must equal
# `cagex run P --coords gc`.
# usage: export_equals_cli.sh CAGEX CAGE_EXPLORER SOURCE_DIR
set -u
CAGEX=$1
GUI=$2
SRC=$3
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-quad-rest.obj" \
  --reference "$EX/longneck-quad-gallop-reference.obj" --out "$TMP/cli" --save-project "$TMP/p.json" --quiet \
  || { echo "FAIL: cagex run"; exit 1; }
"$CAGEX" run "$TMP/p.json" --coords gc --out "$TMP/cli-gc" --quiet || { echo "FAIL: cagex run --coords gc"; exit 1; }
"$GUI" --project "$TMP/p.json" --compare --compare-coords gc --export "$TMP/gui" --quit-after-run \
  > "$TMP/gui.log" 2>&1 || { echo "FAIL: cage-explorer --export"; cat "$TMP/gui.log"; exit 1; }
compare() {  # CLI_DIR GUI_DIR
  python3 - "$1" "$2" <<'PY' || fail=1
import json, os, sys, filecmp
cli, gui = sys.argv[1], sys.argv[2]
names = sorted(n for n in os.listdir(cli))
gnames = sorted(n for n in os.listdir(gui) if n != "B")
assert names == gnames, "files differ: %s vs %s" % (names, gnames)
for n in names:
    if n == "metrics.json":
        continue
    assert filecmp.cmp(os.path.join(cli, n), os.path.join(gui, n), shallow=False), n + " differs"
def strip(m):
    if isinstance(m, dict):
        return {k: strip(v) for k, v in m.items()
                if not (k.startswith("seconds") or k in ("stage_seconds", "total_seconds", "read_seconds", "out", "date"))}
    if isinstance(m, list):
        return [strip(v) for v in m]
    return m
a = strip(json.load(open(os.path.join(cli, "metrics.json"))))
b = strip(json.load(open(os.path.join(gui, "metrics.json"))))
assert a == b, "metrics differ:\n%s\n%s" % (json.dumps(a, sort_keys=True)[:3000], json.dumps(b, sort_keys=True)[:3000])
print("ok: %s equals %s (%d files)" % (gui, cli, len(names)))
PY
}
# A colour map (or layout) the window does not know: exit 2, the names listed.
"$GUI" --example --colour-map bogus --quit-after-run > "$TMP/bogus.log" 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q "mean-curvature" "$TMP/bogus.log"; then echo "ok: unknown colour map refused";
else echo "FAIL: unknown colour map: exit $rc"; cat "$TMP/bogus.log"; fail=1; fi
compare "$TMP/cli" "$TMP/gui"
compare "$TMP/cli-gc" "$TMP/gui/B"
[ $fail -eq 0 ] && echo "1 passed, 0 failed" || echo "0 passed, 1 failed"
exit $fail
