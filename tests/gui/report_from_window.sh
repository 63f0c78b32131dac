#!/bin/sh
# File > Report... of the window (issue 13): the window, after its run in
# comparison mode, writes the report of its current results in the
# background (`cage-explorer --report FILE --quit-after-run` takes the same
# path as the menu): the HTML and the PDF exist, the HTML's numbers equal the
# exported metrics.json of both branches, its pictures resolve, the PDF's
# pages are neither blank nor cut off.
# usage: report_from_window.sh CAGE_EXPLORER SOURCE_DIR
set -u
GUI=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
for tool in pdftoppm pdfimages pdfinfo; do
  command -v $tool >/dev/null || { echo "skip: $tool is not installed (scripts/install-deps.sh --test-tools installs it)"; exit 0; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
"$GUI" --example --compare --report "$TMP/r/report.html" --quit-after-run > "$TMP/gui.log" 2>&1
rc=$?
if [ $rc -ne 0 ] || [ ! -s "$TMP/r/report.html" ] || [ ! -s "$TMP/r/report.pdf" ]; then
  echo "FAIL: cage-explorer --report (exit $rc)"; cat "$TMP/gui.log"; exit 1
fi
echo "ok: the window wrote report.html and report.pdf"
grep -q "report: wrote" "$TMP/gui.log" || { echo "FAIL: no 'report: wrote' in the log"; fail=1; }
python3 "$SRC/tests/cli/report_check.py" html "$TMP/r/report.html" "$TMP/r/report_run" "$TMP/r/report_run/B" || fail=1
n=$(grep -o '<img ' "$TMP/r/report.html" | wc -l)
python3 "$SRC/tests/cli/report_check.py" pdf "$TMP/r/report.pdf" a4 "$n" || fail=1
exit $fail
