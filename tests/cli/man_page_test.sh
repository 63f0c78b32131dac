#!/bin/sh
# man_page_test.sh CAGEX.1 CAGEX
# The generated man page: what `cagex man` prints now, rendered by groff's
# man macros without a warning (-ww), with its sections, the subcommands,
# options of cagex run and parameter keys with their values and defaults;
# and man -l shows it.
set -u
page=$1 cli=$2
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
if ! command -v groff >/dev/null 2>&1; then
  echo "cli_man_page: SKIPPED: no groff (Debian: groff-base)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cli" man > "$tmp/now.1" || fail "cagex man failed"
cmp -s "$tmp/now.1" "$page" || fail "$page differs from 'cagex man' (stale build output)"
# -ww: every warning; -rLL=200n: long lines, so that no word is hyphenated.
groff -man -Tutf8 -ww -rLL=200n "$page" > "$tmp/page.txt" 2> "$tmp/warnings.txt" || fail "groff failed"
if [ -s "$tmp/warnings.txt" ]; then fail "groff warnings: $(head -5 "$tmp/warnings.txt")"; fi
# The text as a reader sees it (no overstrike, no SGR sequences).
sed -e 's/\x1b\[[0-9;]*m//g' -e 's/.\x08//g' "$tmp/page.txt" > "$tmp/plain.txt"
for want in "CAGEX(1)" "NAME" "SYNOPSIS" "EXIT STATUS" "cagex run" "cagex info" "cagex completion" "cagex man" \
            "--coords" "--s0" "--no-optimize" "fit.weight (--regularize)" "coordinates.kind (--coords)" \
            "One of mvc, gc, hc" "default 0.1"; do
  grep -qF -- "$want" "$tmp/plain.txt" || fail "the page does not show '$want'"
done
if command -v man >/dev/null 2>&1; then
  MANWIDTH=200 man -l "$page" > "$tmp/man.txt" 2>&1 || fail "man -l failed: $(head -3 "$tmp/man.txt")"
  grep -qF "cagex completion" "$tmp/man.txt" || fail "man -l does not show the page"
fi
# An output that cannot be written: exit 4, one line naming the file.
"$cli" man --output "$tmp/missing/cagex.1" 2> "$tmp/err.txt"
code=$?
[ "$code" -eq 4 ] || fail "man --output into a missing folder exits $code, not 4"
grep -qxF "cagex: error: $tmp/missing/cagex.1: cannot be opened for writing" "$tmp/err.txt" ||
  fail "its message: $(cat "$tmp/err.txt")"
if [ "$failures" -ne 0 ]; then
  echo "cli_man_page: $failures failure(s)"
  exit 1
fi
echo "cli_man_page: all passed ($(wc -l < "$tmp/plain.txt") lines)"
