#!/bin/sh
# End-to-end test of `cagex report` on the project's own example: one run
# (HTML with its pictures folder, A4 PDF) and a comparison MVC vs GC
# (self-contained HTML, Letter PDF), checked by report_check.py: well-formed
# HTML whose pictures and links resolve and whose numbers equal metrics.json,
# rendered by headless Chromium to a non-blank page; PDF pages rendered by
# pdftoppm neither blank nor cut off, with the pictures in them.
# Needs an X display (the pictures are rendered by VTK), poppler-utils and
# chromium (scripts/install-deps.sh --test-tools installs them; the test skips
# with a message without them).
# usage: report_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
CHECK="python3 $SRC/tests/cli/report_check.py"
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
for tool in pdftoppm pdfimages pdfinfo chromium; do
  command -v $tool >/dev/null || { echo "skip: $tool is not installed (scripts/install-deps.sh --test-tools installs it)"; exit 0; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

run() {  # run NAME [options]
  name=$1
  shift
  "$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" --t0 "$EX/longneck-rest.obj" \
    --reference "$EX/longneck-gallop-reference.obj" --frames 3 --interp arap --out "$TMP/$name" --quiet "$@"
}
run mvc
check "[ \$? -eq 0 ]" "cagex run (MVC)"
run gc --coords gc
check "[ \$? -eq 0 ]" "cagex run (GC)"
python3 - "$TMP/mvc/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
assert m["run"]["version"] and m["run"]["machine"]["cores"] > 0, m["run"]
i = m["inputs"]
assert i["s0"]["vertices"] == m["sizes"]["N_source"] and i["targets"][0]["faces"] == m["targets"][0]["faces"], i
assert i["targets"][0]["triangles"] == m["targets"][0]["faces"] and i["s0"]["components"] >= 1, i
print("ok: metrics.json has the run (version, date, machine) and the inputs' validation reports")
PY

# 1. One run: HTML with a pictures folder, A4 PDF.
"$CAGEX" report "$TMP/mvc" --out "$TMP/r/report.html" --pdf "$TMP/r/report.pdf" --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/r/report.html' ] && [ -d '$TMP/r/report_files' ] && [ -s '$TMP/r/report.pdf' ]" \
  "cagex report writes report.html, report_files/, report.pdf"
$CHECK html "$TMP/r/report.html" "$TMP/mvc" || fail=1
n=$(grep -o '<img ' "$TMP/r/report.html" | wc -l)
check "[ $n -ge 17 ]" "the report has the stage pictures, colour maps and histograms ($n pictures)"
$CHECK pdf "$TMP/r/report.pdf" a4 "$n" || fail=1
for s in summary inputs metrics cage times parameters stages maps; do
  check "grep -q 'id=\"$s\"' '$TMP/r/report.html'" "section $s"
done
check "grep -q 'Mean curvature' '$TMP/r/report.html' && grep -q 'Error to the reference\|reference_error' '$TMP/r/report.html'" \
  "colour maps named"
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --screenshot="$TMP/chromium.png" \
  --window-size=1100,2400 "file://$TMP/r/report.html" >/dev/null 2>&1
check "[ -s '$TMP/chromium.png' ]" "headless chromium renders the report"
[ -s "$TMP/chromium.png" ] && { $CHECK png "$TMP/chromium.png" || fail=1; }

# 2. Comparison MVC vs GC: self-contained HTML, Letter PDF.
"$CAGEX" report "$TMP/mvc" "$TMP/gc" --out "$TMP/c/compare.html" --self-contained --pdf "$TMP/c/compare.pdf" \
  --paper letter --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/c/compare.html' ] && [ ! -e '$TMP/c/compare_files' ]" \
  "self-contained comparison: no pictures folder"
$CHECK html "$TMP/c/compare.html" "$TMP/mvc" "$TMP/gc" --self-contained || fail=1
n=$(grep -o '<img ' "$TMP/c/compare.html" | wc -l)
$CHECK pdf "$TMP/c/compare.pdf" letter "$n" || fail=1
check "grep -q '<th>mvc</th><th>gc</th>' '$TMP/c/compare.html'" "the runs side by side"
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --screenshot="$TMP/chromium2.png" \
  --window-size=1100,2400 "file://$TMP/c/compare.html" >/dev/null 2>&1
[ -s "$TMP/chromium2.png" ] && { $CHECK png "$TMP/chromium2.png" || fail=1; } || { echo "FAIL: chromium (comparison)"; fail=1; }

# 3. T0 moved away: the report is still written, says what it leaves out and why.
cp -r "$TMP/mvc" "$TMP/moved"
python3 - "$TMP/moved/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
m["params"]["t0"] = ["/nonexistent/longneck-rest.obj"]
json.dump(m, open(sys.argv[1], "w"))
PY
"$CAGEX" report "$TMP/moved" --out "$TMP/m/report.html" 2> "$TMP/err.txt" > /dev/null
check "[ \$? -eq 0 ] && grep -q 'Not shown: moved: T0' '$TMP/m/report.html' && grep -q 'T0.*not found' '$TMP/err.txt' && ! grep -q 'map_area_log2_ratio' '$TMP/m/report.html'" \
  "T0 not found: report written without the maps against T0, saying why ($(head -1 "$TMP/err.txt"))"

# 4. Bad input: one line naming the folder, exit 2, nothing written.
mkdir "$TMP/notarun"
"$CAGEX" report "$TMP/notarun" --out "$TMP/bad/r.html" 2> "$TMP/err.txt"
rc=$?
check "[ $rc -eq 2 ] && [ \$(wc -l < '$TMP/err.txt') -eq 1 ] && grep -q 'notarun.*metrics.json' '$TMP/err.txt' && [ ! -e '$TMP/bad/r.html' ]" \
  "a folder without metrics.json is refused (exit $rc: $(cat "$TMP/err.txt"))"
"$CAGEX" report "$TMP/mvc" "$TMP/gc" 2> "$TMP/err.txt"
check "[ \$? -eq 2 ] && grep -q -- '--out' '$TMP/err.txt'" "several runs need --out"
"$CAGEX" report "$TMP/mvc" --out "$TMP/r2.html" --paper a5 2> "$TMP/err.txt"
check "[ \$? -eq 2 ] && grep -q 'a5' '$TMP/err.txt'" "an unknown paper size is refused"
exit $fail
