#!/bin/sh
# cage-explorer's command line refuses what it does not know (issue 18): an
# unknown name lists the names, a bad number says what it takes, exit 2 (an
# unknown option: Qt's parser, exit 1), and no window work is done.
GUI="$1"
fail=0
check() {  # check EXPECTED_RC TEXT -- options...
  want=$1 text=$2
  shift 3
  out=$("$GUI" "$@" 2>&1)
  rc=$?
  if [ "$rc" -eq "$want" ] && printf '%s' "$out" | grep -q -- "$text"; then
    echo "ok: $* -> exit $rc"
  else
    echo "FAIL: $* -> exit $rc (want $want and '$text'):"
    printf '%s\n' "$out"
    fail=1
  fi
}
check 2 "folded-faces" -- --colour-map bogus --quit-after-run
check 2 "error-to-reference" -- --colour-map Mean --quit-after-run
check 2 "side-by-side" -- --layout diagonal --quit-after-run
check 2 "mvc, gc" -- --compare-coords xyz --quit-after-run
check 2 "WIDTHxHEIGHT" -- --size 800 --quit-after-run
check 2 "at least 320x240" -- --size 10x10 --quit-after-run
check 2 "1 to 8" -- --screenshot-scale 0 --screenshot x.png --quit-after-run
check 2 "1 to 8" -- --screenshot-scale two --screenshot x.png --quit-after-run
check 2 "needs --screenshot" -- --transparent --quit-after-run
check 2 "unexpected argument" -- stray.obj --quit-after-run
check 1 "frobnicate" -- --frobnicate
[ $fail -eq 0 ] && echo "all passed" || echo "some failed"
exit $fail
