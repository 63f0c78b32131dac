#!/usr/bin/env bash
# bash_completion_test.sh COMPLETION CAGEX
# Sources the generated completion in a plain bash (no bash-completion
# package) and completes command lines as bash would: COMP_WORDS/COMP_CWORD
# set, the registered function called, COMPREPLY checked.
set -u
completion=$1 cli=$2
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# The file the build installs is what `cagex completion` prints now.
if ! diff -q <("$cli" completion) "$completion" >/dev/null; then
  fail "$completion differs from 'cagex completion' (stale build output)"
fi
# shellcheck source=/dev/null
source "$completion" || fail "sourcing $completion"
spec=$(complete -p cagex 2>&1) || fail "complete -p cagex: $spec"
case $spec in *"-F _cagex"*" cagex") ;; *) fail "complete -p cagex gives '$spec'" ;; esac

# complete WORD... : COMPREPLY for the command line ending in the last word.
complete_line() {
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _cagex cagex "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
  printf '%s\n' "${COMPREPLY[@]}"
}
# expect "WORDS" WANTED [UNWANTED]: every word of WANTED is offered, none of UNWANTED.
expect() {
  local line=$1 want=$2 unwanted=${3:-} got w words
  read -r -a words <<<"$line"
  # A line ending in a space completes a new, empty word.
  [[ $line == *" " ]] && words+=("")
  got=$(complete_line "${words[@]}")
  for w in $want; do
    grep -qxF -- "$w" <<<"$got" || fail "'$line' does not offer $w (got: $(echo $got))"
  done
  for w in $unwanted; do
    if grep -qxF -- "$w" <<<"$got"; then fail "'$line' offers $w"; fi
  done
  echo "ok   '$line' -> $(echo "$got" | head -c 200 | tr '\n' ' ')"
}

expect "cagex r" "run render report" "info"
expect "cagex --v" "--version"
expect "cagex run --co" "--coords" "--s0"
expect "cagex run --s" "--s0 --s1 --save-project --screenshots"
expect "cagex run --no-o" "--no-optimize"
expect "cagex run --coords " "mvc gc hc" "--s0"
expect "cagex run --coords g" "gc" "mvc"
expect "cagex run --s0 a.obj --regularizer " "linear affine"
expect "cagex info --j" "--json"
expect "cagex completion --o" "--output"
# Numbers: nothing to complete (no file names offered).
tmp=$(mktemp -d)
touch "$tmp/quadruped-rest.obj"
cd "$tmp" || exit 1
expect "cagex run --frames " "" "quadruped-rest.obj"
# Files after a path option and as positionals.
expect "cagex run --s0 quad" "quadruped-rest.obj"
expect "cagex info quad" "quadruped-rest.obj"
cd / && rm -rf "$tmp"

if [ "$failures" -ne 0 ]; then
  echo "cli_bash_completion: $failures failure(s)"
  exit 1
fi
echo "cli_bash_completion: all passed"
