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
assert s["ranked_by"] == "error_rms_offset_removed"
assert s["failed"] == 0
assert [c["rank"] for c in cs] == list(range(1, 9))
# Every number of the ranking is the run's own (metrics.json), and the order follows the rule.
for c in cs:
    m = json.load(open(os.path.join(d, "runs", c["name"], "metrics.json")))
    t = m["targets"][0]
    assert c["inverted_faces"] == t["inverted_faces"], c["name"]
    assert c["deformed_cage_self_intersections"] == t["deformed_cage_self_intersections"], c["name"]
    assert c["error_rms"] == t["reference"]["rms"], c["name"]
    assert c["error_rms_offset_removed"] == t["reference"]["rms_offset_removed"], c["name"]
    assert c["status"] == "ok"
    j = json.load(open(os.path.join(d, "runs", c["name"], "job.json")))
    assert j["cv_residual_relative"] == c["cv_residual_relative"] and j["status"] == "ok", c["name"]
    assert c["fit_residual_relative"] == m["fit"]["residual_relative"], c["name"]
    assert c["cage_vertices"] == m["sizes"]["Nc"], c["name"]
    assert c["outside_points"] == m["cage"]["outside_source"] + sum(m["cage"]["outside_targets"]), c["name"]
    assert c["cv_residual_relative"] == m["study"]["cv_residual_relative"], c["name"]
    assert m["params"]["coordinates"]["kind"] == c["coords"]
    assert m["params"]["fit"]["regularizer"] == c["regularizer"]
    assert m["params"]["fit"]["weight"] == c["regularize"]
    problems = (t["inverted_faces"] > 0) + (t["deformed_cage_self_intersections"] != 0) + (c["outside_points"] > 0)
    assert c["problems"] == problems
keys = [(c["problems"], c["error_rms_offset_removed"], c["error_rms"]) for c in cs]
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

# 4. A failing configuration does not stop the study: hc at --harmonic-resolution 0.005 in the box cage
# (about 1.1e7 tetrahedra, over the 2e6 limit) fails every time; mvc runs. Exit 3; study.json lists it.
"$CAGEX" study $IN --coords hc,mvc --cage box --regularizer linear --regularize 0.1 --harmonic-resolution 0.005 \
  --no-refine --no-optimize --frames 0 --out "$TMP/failing" > "$TMP/fstdout" 2> "$TMP/fstderr"; rc=$?
check "[ $rc -eq 3 ]" "a configuration failed: exit 3 ($rc)"
check "grep -q 'cagex: error: study: 1 of 2 configurations failed' '$TMP/fstderr'" "one error line: $(tail -1 "$TMP/fstderr")"
python3 - "$TMP/failing" <<'PY' || fail=1
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "study.json")))
cs = s["configurations"]
assert s["failed"] == 1, s["failed"]
assert [c["name"] for c in cs] == ["mvc_box_linear_0.1", "hc_box_linear_0.1"], [c["name"] for c in cs]
assert cs[0]["status"] == "ok" and cs[0]["rank"] == 1 and cs[1]["status"] == "failed" and cs[1]["rank"] == 2
assert "harmonic_resolution" in cs[1]["error"] and "tetrahedra" in cs[1]["error"] and "\n" not in cs[1]["error"], cs[1]
assert os.path.exists(os.path.join(d, "runs", "mvc_box_linear_0.1", "metrics.json"))
j = json.load(open(os.path.join(d, "runs", "hc_box_linear_0.1", "job.json")))
assert j["status"] == "failed" and j["error"] == cs[1]["error"], j
assert s["recommendation"].startswith("Use mvc with box and linear 0.1") and "1 of 2 configurations failed" in s["recommendation"]
html = open(os.path.join(d, "study.html")).read()
assert "Failed configurations" in html and "failed: coordinates.harmonic_resolution" in html
print("ok: the failed configuration is listed last with its error, the other ran and is recommended")
PY

# 5. The same grid as a manifest of independent jobs, run on the local cores: the numbers of the in-process study.
"$CAGEX" study $IN --coords mvc,gc --cage box,joint:20 --regularizer smoothness --regularize 0.1,0.3 \
  --no-refine --no-optimize --frames 0 --out "$TMP/manifest" --manifest-only > "$TMP/mstdout" 2>&1
check "[ \$? -eq 0 ] && [ -s '$TMP/manifest/manifest.json' ] && [ -s '$TMP/manifest/jobs.txt' ] && [ ! -e '$TMP/manifest/study.json' ]" "--manifest-only writes manifest.json and jobs.txt, runs nothing"
check "[ \$(ls '$TMP'/manifest/projects/*.json | wc -l) -eq 8 ] && [ \$(wc -l < '$TMP/manifest/jobs.txt') -eq 8 ] && [ -z \"\$(ls '$TMP/manifest/runs')\" ]" "one project file per job"
check "grep -q '^#SBATCH --array=0-7\$' '$TMP/manifest/slurm.sbatch' && grep -q 'study --run-manifest .* --job \"\$SLURM_ARRAY_TASK_ID\"' '$TMP/manifest/slurm.sbatch' && [ -x '$TMP/manifest/slurm.sbatch' ]" "slurm.sbatch: an array of the 8 jobs"
check "sh -n '$TMP/manifest/slurm.sbatch'" "slurm.sbatch is valid sh"
"$CAGEX" study --run-manifest "$TMP/manifest/manifest.json" --job 3 --quiet
check "[ \$? -eq 0 ] && [ \$(ls '$TMP/manifest/runs' | wc -l) -eq 1 ] && [ -s \"\$(ls -d '$TMP'/manifest/runs/*)/job.json\" ]" "--job 3 runs that job alone"
"$CAGEX" study --run-manifest "$TMP/manifest/manifest.json" --job 8 2> "$TMP/err"; rc=$?
check "[ $rc -eq 2 ] && [ \$(wc -l < '$TMP/err') -eq 1 ] && grep -q 'the manifest has 8 jobs' '$TMP/err'" "--job 8 of 8: $(cat "$TMP/err")"
"$CAGEX" study --run-manifest "$TMP/manifest" --coords mvc 2> "$TMP/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'given by the manifest' '$TMP/err'" "grid options with --run-manifest are refused: $(cat "$TMP/err")"
"$CAGEX" study --run-manifest "$TMP/manifest" --parallel 2 > "$TMP/mrun" 2>&1
check "[ \$? -eq 0 ] && [ -s '$TMP/manifest/study.json' ] && [ -s '$TMP/manifest/study.html' ]" "--run-manifest runs every job on the local cores and collects them"
python3 "$SRC/tests/cli/study_compare.py" "$TMP/study" "$TMP/manifest" || fail=1
for d in "$TMP"/study/runs/*/; do
  n=$(basename "$d")
  cmp -s "$d/T1.obj" "$TMP/manifest/runs/$n/T1.obj" || { echo "FAIL: $n: T1 of the job differs from the in-process study's"; fail=1; }
done
echo "ok: every job's T1 equals the in-process study's byte for byte"
# A job that did not finish: collect ranks the others and says so.
rm "$TMP/manifest/runs/mvc_box_smoothness_0.1/job.json"
"$CAGEX" study --collect "$TMP/manifest" --quiet 2> "$TMP/err"; rc=$?
check "[ $rc -eq 3 ] && python3 -c \"import json; s=json.load(open('$TMP/manifest/study.json')); c=[x for x in s['configurations'] if x['status']=='failed']; assert s['failed']==1 and s['jobs']['finished']==7 and c[0]['name']=='mvc_box_smoothness_0.1' and 'did not finish' in c[0]['error'] and c[0]['rank']==8\"" "--collect with an unfinished job: ranked last as not finished, exit 3"

# 6. Bad axis values: non-zero exit, one line naming the value, nothing computed.
for bad in "--coords mvc,xyz|xyz" "--cage box,ball|ball" "--cage box:20|box:20" "--cage joint:x|x" "--regularizer lasso|lasso" "--regularize 0.1,abc|abc"; do
  opt=${bad%%|*}; val=${bad#*|}
  "$CAGEX" study $IN $opt --out "$TMP/bad" 2> "$TMP/err"; rc=$?
  lines=$(wc -l < "$TMP/err")
  check "[ $rc -ne 0 ] && [ '$lines' -eq 1 ] && grep -q \"'$val'\" '$TMP/err' && [ ! -d '$TMP/bad' ]" "bad value $opt: $(cat "$TMP/err")"
done

# A base project with a cage correction (the window's cage edits, made on its joint:40 cage): the joint:40
# configuration keeps it, box (8 vertices, no vertex 30) runs without it instead of failing; a note says so.
cat > "$TMP/corrected.json" <<JSON
{"s0": "$EX/quadruped-rest.obj", "s1": "$EX/quadruped-gallop.obj", "t0": "$EX/longneck-rest.obj",
 "cage": {"kind": "joint", "vertices": 40}, "refine": {"enabled": false}, "detail": {"enabled": false},
 "interpolation": {"frames": 0}, "cage_correction": [{"vertex": 30, "offset": [0.02, 0.0, -0.01]}],
 "study": {"coords": ["mvc"], "cage": ["box", "joint:40"], "regularizer": ["linear"], "regularize": [0.1]}}
JSON
"$CAGEX" study "$TMP/corrected.json" --out "$TMP/corrected" 2> "$TMP/cerr" > /dev/null; rc=$?
check "[ $rc -eq 0 ] && grep -q 'cage correction (1 vertices) was made on its own cage: it applies to 1 of 2 configurations' '$TMP/cerr'" "cage correction: exit $rc, $(grep -m1 correction "$TMP/cerr")"
check "python3 -c \"import json; s={c['cage']: c for c in json.load(open('$TMP/corrected/study.json'))['configurations']}; assert s['box']['status']=='ok' and not s['box']['cage_correction'] and s['joint:40']['cage_correction'], s; p=json.load(open('$TMP/corrected/projects/mvc_joint40_linear_0.1.json')); assert p['cage_correction'][0]['vertex']==30; assert not json.load(open('$TMP/corrected/projects/mvc_box_linear_0.1.json')).get('cage_correction')\"" "the correction only in the joint:40 configuration"
exit $fail
