#!/bin/sh
# End-to-end test of `cagex study` on the project's own example: one run
# folder per configuration, study.json ranked consistently with each run's
# metrics.json, a configuration's T1 equal byte for byte to a separate
# `cagex run` with the same options, the study file, the HTML report, bad
# axis values. usage: study_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }
IN="--s0 $EX/quadruped-rest.obj --s1 $EX/quadruped-gallop.obj --t0 $EX/longneck-rest.obj --reference $EX/longneck-gallop-reference.obj"

# 1. A small grid: 2 x 2 x 1 x 2 = 8 configurations.
"$CAGEX" study $IN --coords mvc,gc --cage box,joint:20 --regularizer smoothness --regularize 0.1,0.3 \
  --no-refine --no-optimize --frames 0 --out "$TMP/study" > "$TMP/stdout" 2> "$TMP/stderr"
check "[ \$? -eq 0 ]" "study exits 0"
n=$(ls -d "$TMP"/study/runs/*/ | wc -l)
check "[ '$n' -eq 8 ]" "one run folder per configuration ($n)"
check "[ -s '$TMP/study/study.json' ] && [ -s '$TMP/study/study.html' ]" "writes study.json and study.html"
check "grep -q '^Use ' '$TMP/stdout'" "prints the recommendation: $(head -1 "$TMP/stdout")"
python3 - "$TMP/study" <<'PY' || fail=1
import json, os, sys
from html.parser import HTMLParser
d = sys.argv[1]
s = json.load(open(os.path.join(d, "study.json")))
cs = s["configurations"]
assert len(cs) == 8, len(cs)
assert s["ranked_by"] == "error_rms"
assert [c["rank"] for c in cs] == list(range(1, 9))
# Every number of the ranking is the run's own (metrics.json), and the order follows the rule.
for c in cs:
    m = json.load(open(os.path.join(d, "runs", c["name"], "metrics.json")))
    t = m["targets"][0]
    assert c["inverted_faces"] == t["inverted_faces"], c["name"]
    assert c["deformed_cage_self_intersections"] == t["deformed_cage_self_intersections"], c["name"]
    assert c["error_rms"] == t["reference"]["rms"], c["name"]
    assert c["fit_residual_relative"] == m["fit"]["residual_relative"], c["name"]
    assert c["cage_vertices"] == m["sizes"]["Nc"], c["name"]
    assert c["outside_points"] == m["cage"]["outside_source"] + sum(m["cage"]["outside_targets"]), c["name"]
    assert c["cv_residual_relative"] == m["study"]["cv_residual_relative"], c["name"]
    assert m["params"]["coordinates"]["kind"] == c["coords"]
    assert m["params"]["fit"]["regularizer"] == c["regularizer"]
    assert m["params"]["fit"]["weight"] == c["regularize"]
    problems = (t["inverted_faces"] > 0) + (t["deformed_cage_self_intersections"] != 0) + (c["outside_points"] > 0)
    assert c["problems"] == problems
keys = [(c["problems"], c["error_rms"]) for c in cs]
assert keys == sorted(keys), keys
best = cs[0]
assert s["recommendation"].startswith("Use %s with %s and %s " % (best["coords"], best["cage"], best["regularizer"])), s["recommendation"]
shared = {x["stage"]: x for x in s["shared"]}
assert shared["align"]["computed"] == 1 and shared["cage"]["computed"] == 2 and shared["coordinates"]["computed"] == 8, shared
assert shared["coordinates"]["reused"] == 8 * 2 - 8 and shared["align"]["reused"] == 7, shared
# The report: well-formed, one sortable ranking row per configuration, every link resolves.
class P(HTMLParser):
    def __init__(self):
        super().__init__(); self.stack = []; self.links = []; self.sortable = 0; self.body_rows = 0; self.in_body = False
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag not in ("meta", "br", "img"): self.stack.append(tag)
        if tag == "table" and "sortable" in (a.get("class") or ""): self.sortable += 1
        if tag == "tbody": self.in_body = self.sortable == 1 and self.body_rows == 0
        if tag == "tr" and self.in_body: self.body_rows += 1
        if tag == "a" and "href" in a and not a["href"].startswith("#"): self.links.append(a["href"])
    def handle_endtag(self, tag):
        assert self.stack and self.stack[-1] == tag, (tag, self.stack[-3:])
        self.stack.pop()
        if tag == "tbody": self.in_body = False
p = P()
html = open(os.path.join(d, "study.html")).read()
p.feed(html)
assert not p.stack, p.stack
assert p.sortable == 1
assert p.body_rows == 8, p.body_rows
assert "<script>" in html and "sortable" in html
for l in p.links:
    assert os.path.exists(os.path.join(d, l)), l
assert len(p.links) == 8, p.links
assert s["recommendation"].replace("'", "&#39;") in html or s["recommendation"] in html
print("ok: study.json ranks the 8 configurations consistently with their metrics.json; report well-formed")
PY

# cagex report on a study folder rewrites its ranking report.
"$CAGEX" report "$TMP/study" --out "$TMP/again.html" --quiet
check "[ \$? -eq 0 ] && grep -q 'class=\"wide sortable\"' '$TMP/again.html' && grep -q \"\$(head -c 40 '$TMP/stdout')\" '$TMP/again.html'" "cagex report STUDY_DIR writes the study's report"

# 2. A configuration's T1 equals a separate cagex run with the same options, byte for byte.
"$CAGEX" run $IN --coords gc --cage joint --cage-vertices 20 --regularizer smoothness --regularize 0.3 \
  --no-refine --no-optimize --frames 0 --out "$TMP/run" --quiet
check "cmp -s '$TMP/run/T1.obj' '$TMP/study/runs/gc_joint20_smoothness_0.3/T1.obj'" "gc_joint20_smoothness_0.3 T1 equals cagex run's byte for byte"
check "cmp -s '$TMP/run/cage_deformed.obj' '$TMP/study/runs/gc_joint20_smoothness_0.3/cage_deformed.obj'" "its deformed cage too"

# Its project file runs it again (cagex run projects/NAME.json): the same T1.
n=$(ls "$TMP"/study/projects/*.json | wc -l)
check "[ '$n' -eq 8 ]" "one project file per configuration ($n)"
"$CAGEX" run "$TMP/study/projects/gc_joint20_smoothness_0.3.json" --out "$TMP/rerun" --quiet
check "cmp -s '$TMP/rerun/T1.obj' '$TMP/study/runs/gc_joint20_smoothness_0.3/T1.obj'" "cagex run projects/gc_joint20_smoothness_0.3.json: the same T1"

# 3. The same as a study file (paths relative to it).
cat > "$TMP/study.json" <<JSON
{"s0": "$EX/quadruped-rest.obj", "s1": "$EX/quadruped-gallop.obj", "t0": "$EX/longneck-rest.obj",
 "refine": {"enabled": false}, "detail": {"enabled": false}, "interpolation": {"frames": 0},
 "study": {"coords": ["mvc"], "cage": ["box", "joint:20"], "regularizer": ["linear"], "regularize": [0.1], "folds": 4}}
JSON
"$CAGEX" study "$TMP/study.json" --out "$TMP/fromfile" --quiet
check "[ \$? -eq 0 ] && [ \$(ls -d '$TMP'/fromfile/runs/*/ | wc -l) -eq 2 ]" "study file: 2 run folders"
check "python3 -c \"import json; s=json.load(open('$TMP/fromfile/study.json')); assert s['ranked_by']=='cv_residual_relative' and s['folds']==4 and 'cross-validated' in s['recommendation']\"" "no reference: ranked by the cross-validated residual"

# 4. Bad axis values: non-zero exit, one line naming the value, nothing computed.
for bad in "--coords mvc,xyz|xyz" "--cage box,ball|ball" "--cage box:20|box:20" "--cage joint:x|x" "--regularizer lasso|lasso" "--regularize 0.1,abc|abc"; do
  opt=${bad%%|*}; val=${bad#*|}
  "$CAGEX" study $IN $opt --out "$TMP/bad" 2> "$TMP/err"; rc=$?
  lines=$(wc -l < "$TMP/err")
  check "[ $rc -ne 0 ] && [ '$lines' -eq 1 ] && grep -q \"'$val'\" '$TMP/err' && [ ! -d '$TMP/bad' ]" "bad value $opt: $(cat "$TMP/err")"
done
exit $fail
