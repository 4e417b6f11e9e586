# Sourced by the script tests of the setik program (tests/script_*.sh, run by ctest as
# `bash SCRIPT source_dir binary_dir setik_cli`), after `set -euo pipefail`. Sets src and cli
# (the test is skipped, exit 0, when the program is not built), a work directory removed on
# exit, fail and expect_error.
src=$1 cli=${3:-}
if [[ -z "$cli" ]]; then echo "setik program not built: skipping"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect_error NAME PATTERN -- ARGS...: `setik ARGS...` is bad input: exit 2 with exactly one
# line on stderr, "setik: error: ..." matching PATTERN.
expect_error() {
  local name=$1 pattern=$2; shift 3
  local rc=0
  "$cli" "$@" > "$work/out" 2> "$work/err" || rc=$?
  [[ $rc -eq 2 ]] || { cat "$work/out" "$work/err"; fail "$name: exit code $rc, expected 2"; }
  [[ $(wc -l < "$work/err") -eq 1 ]] || { cat "$work/err"; fail "$name: expected one line on stderr"; }
  grep -q "^setik: error: " "$work/err" || fail "$name: no 'setik: error:' prefix"
  grep -q -- "$pattern" "$work/err" || { cat "$work/err"; fail "$name: message lacks '$pattern'"; }
}
