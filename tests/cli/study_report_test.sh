#!/bin/sh
# The study report with pictures and as PDF (issue 13), on the project's own
# example: a 3 x 2 x 1 x 2 grid whose hc configurations fail (--harmonic-
# resolution 0.005 is over the tetrahedra limit), so the report also lists
# failures. Checks: the pictures (T1 of the ranked configurations, the
# ranking chart) exist, are referenced and are not blank; the PDF's pages
# rendered by pdftoppm are neither blank nor cut off and hold the pictures
# (report_check.py pdf); every number of the ranking table, in the HTML and in
# the PDF's text (pdftotext), equals study.json; `cagex report STUDY --pdf`
# writes the same. Needs an X display and poppler-utils (skips without).
# usage: study_report_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
for tool in pdftoppm pdfimages pdfinfo pdftotext; do
  command -v $tool >/dev/null || { echo "skip: $tool is not installed (scripts/install-deps.sh --test-tools installs it)"; exit 0; }
done
if [ -z "${DISPLAY:-}" ]; then echo "skip: no X display (run under scripts/with-display.sh)"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

"$CAGEX" study --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
  --reference "$EX/longneck-gallop-reference.obj" --coords mvc,gc,hc --cage box,joint:20 --regularizer smoothness \
  --regularize 0.1,0.3 --harmonic-resolution 0.005 --no-refine --no-optimize --frames 0 \
  --out "$TMP/s" --pdf "$TMP/s/study.pdf" > "$TMP/out" 2> "$TMP/err"; rc=$?
check "[ $rc -eq 3 ]" "the study runs the 8 configurations that can run, 4 fail: exit $rc"
check "[ -s '$TMP/s/study.pdf' ] && [ -s '$TMP/s/study_files/t1_ranked.png' ] && [ -s '$TMP/s/study_files/ranking_chart.png' ]" \
  "study.pdf and the pictures (T1 of the ranked configurations, the ranking chart)"
python3 "$SRC/tests/cli/report_check.py" png "$TMP/s/study_files/t1_ranked.png" || fail=1
# The chart is drawn without antialiasing (few colours): ink and at least its 4 colours.
python3 - "$SRC/tests/cli" "$TMP/s/study_files/ranking_chart.png" <<'PY' || fail=1
import sys
sys.path.insert(0, sys.argv[1])
import report_check as r
w, h, bpp, rows = r.png_pixels(open(sys.argv[2], "rb").read())
share, colours = r.ink(w, h, bpp, rows, step=1)
assert share > 0.05 and colours >= 4, (share, colours)
print("ok: the ranking chart %dx%d: %.3f ink, %d colours" % (w, h, share, colours))
PY
python3 "$SRC/tests/cli/report_check.py" pdf "$TMP/s/study.pdf" a4 2 || fail=1
pdftotext -layout "$TMP/s/study.pdf" "$TMP/s/study.txt"
python3 - "$TMP/s" <<'PY' || fail=1
import json, os, re, sys
from html.parser import HTMLParser
d = sys.argv[1]
s = json.load(open(os.path.join(d, "study.json")))
cs = s["configurations"]
assert s["failed"] == 4 and len(cs) == 12, (s["failed"], len(cs))

def fmt(v):  # the report's format_number: whole numbers as they are, else 4 significant digits
    return "%.0f" % v if abs(v) < 1e15 and v == int(v) else "%.4g" % v

COLUMNS = ["cage_vertices", "cv_residual_relative", "fit_residual_relative", "error_rms_offset_removed", "error_rms",
           "conformal_distortion_mean", "inverted_faces", "deformed_cage_self_intersections", "outside_points"]

# HTML: the ranking table's rows, cell by cell.
class P(HTMLParser):
    def __init__(self):
        super().__init__(); self.tables = []; self.row = None; self.cell = None; self.imgs = []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table": self.tables.append([])
        if tag == "tr": self.row = []
        if tag in ("td", "th"): self.cell = ""
        if tag == "img": self.imgs.append(a["src"])
    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.row is not None: self.row.append(self.cell.replace("\u2713", "").strip()); self.cell = None
        if tag == "tr": self.tables[-1].append(self.row); self.row = None
    def handle_data(self, data):
        if self.cell is not None: self.cell += data
p = P()
p.feed(open(os.path.join(d, "study.html")).read())
for src in p.imgs:
    assert os.path.getsize(os.path.join(d, src)) > 1000, src
assert sorted(os.path.basename(i) for i in p.imgs) == ["ranking_chart.png", "t1_ranked.png"], p.imgs
table = [t for t in p.tables if t and t[0][:2] == ["Rank", "Configuration"]][0]
head = table[0]
col = {"cage_vertices": "Cage vertices", "cv_residual_relative": "CV fit residual", "fit_residual_relative": "Fit residual",
       "error_rms_offset_removed": "Error, offset removed", "error_rms": "Error (raw RMS)",
       "conformal_distortion_mean": "Conformal distortion", "inverted_faces": "Folded faces",
       "deformed_cage_self_intersections": "Cage self-intersections", "outside_points": "Points outside"}
for c, row in zip(cs, table[1:]):
    assert row[0] == str(c["rank"]) and row[1] == c["name"], (row[:2], c["name"])
    if c["status"] == "failed":
        assert row[head.index("Cage vertices")] == "failed: " + c["error"], row
        continue
    for k in COLUMNS:
        assert row[head.index(col[k])] == fmt(c[k]), (c["name"], k, row[head.index(col[k])], c[k])
print("ok: html: every number of the %d rows equals study.json; 2 pictures" % (len(table) - 1))

# PDF text: each ranked row's line (it starts with the rank) holds the numbers in the table's order.
lines = open(os.path.join(d, "study.txt")).read()
for lig, plain in (("\ufb01", "fi"), ("\ufb00", "ff"), ("\ufb02", "fl"), ("\ufb03", "ffi"), ("\ufb04", "ffl")):
    lines = lines.replace(lig, plain)
lines = lines.split("\n")
start = next(i for i, l in enumerate(lines) if l.strip().startswith("Rank") and "Configura" in l)
rows = {}
for l in lines[start + 1:]:
    m = re.match(r"\s*(\d+)\s+(.*)", l)
    if m and int(m.group(1)) not in rows and 1 <= int(m.group(1)) <= len(cs):
        rows[int(m.group(1))] = m.group(2).replace("\u2713", " ")
    if l.strip().startswith("Failed configurations"):
        break
checked = 0
for c in cs:
    if c["status"] == "failed":
        assert "failed" in rows[c["rank"]], rows[c["rank"]]
        continue
    tokens = rows[c["rank"]].split()
    numbers = [t for t in tokens if re.fullmatch(r"-?[0-9.]+(e[-+]?\d+)?", t)]
    want = [fmt(c[k]) for k in COLUMNS]
    assert numbers[-len(want):] == want, (c["name"], numbers, want)
    checked += 1
text = "\n".join(lines)
assert s["recommendation"][:60] in " ".join(text.split()), s["recommendation"][:60]
assert "Failed configurations" in text and "harmonic_resolution" in text
print("ok: pdf: the %d ranked rows' numbers equal study.json, the %d failed ones say so" % (checked, s["failed"]))
PY

# cagex report on the study folder writes the same report (Letter this time).
"$CAGEX" report "$TMP/s" --out "$TMP/again/study.html" --pdf "$TMP/again/study.pdf" --paper letter --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/again/study_files/t1_ranked.png' ]" "cagex report STUDY_DIR --pdf: HTML with pictures and PDF"
python3 "$SRC/tests/cli/report_check.py" pdf "$TMP/again/study.pdf" letter 2 || fail=1
exit $fail
