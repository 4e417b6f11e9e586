#!/usr/bin/env bash
# docs/reference.md is what `setik reference` prints from the code's field lists: a key added,
# renamed or documented anew in the code without regenerating the page fails here.
# Arguments (from ctest): source_dir binary_dir setik_cli
set -euo pipefail
src=$1 cli=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cli" reference >"$tmp/reference.md"
if ! diff -u "$src/docs/reference.md" "$tmp/reference.md"; then
  echo "FAIL: docs/reference.md is out of date; regenerate it: setik reference > docs/reference.md"
  exit 1
fi
echo "docs/reference.md matches the code"
