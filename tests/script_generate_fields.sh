#!/usr/bin/env bash
# scripts/generate_fields.py: every schema struct is included by its header, and a bad schema
# is refused with its file, struct and field named.
# Arguments (from ctest): source_dir binary_dir setik_cli
set -euo pipefail
src=$1
gen="$src/scripts/generate_fields.py"
python3() { /usr/bin/python3 "$@"; }  # Debian's interpreter and its python3-yaml, as the build
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Each struct of schema/<area>/<header>.yaml includes its generated file in its own body, in
# include/setik/<area>/<header>.hpp.
python3 "$gen" "$src/schema" "$tmp/out"
count=$(python3 - "$src" "$tmp/out" <<'PY'
import pathlib, re, sys
src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
count = 0
for inc in sorted(out.rglob("fields/*.inc")):
    schema = re.match(r"// Generated from schema/(\S+)\.yaml ", inc.read_text()).group(1)
    header = src / "include" / "setik" / f"{schema}.hpp"
    if not header.is_file():
        sys.exit(f"FAIL: schema/{schema}.yaml has no header {header}")
    text, name = header.read_text(), inc.stem
    m = re.search(r"\n(?:struct|class) " + name + r"\b[^;{]*\{", text)
    if not m:
        sys.exit(f"FAIL: {header} defines no struct {name}")
    depth, i = 1, m.end()
    while depth:
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        i += 1
    included = f'#include "{inc.relative_to(out).as_posix()}"'
    if included not in text[m.end():i]:
        sys.exit(f"FAIL: struct {name} of {header} does not have {included} in its body")
    count += 1
print(count)
PY
) || { echo "$count"; exit 1; }
(( count > 30 )) || { echo "FAIL: only $count structs checked"; exit 1; }

# Bad schemas: the configure step stops with the file, the struct and the field.
refused() {  # refused NAME EXPECTED  (schema text on stdin)
  rm -rf "$tmp/bad" && mkdir -p "$tmp/bad/control"
  cat >"$tmp/bad/control/x.yaml"
  if out=$(python3 "$gen" "$tmp/bad" "$tmp/bad_out" 2>&1); then
    echo "FAIL: $1: accepted"; exit 1
  fi
  [[ $out == *"$2"* ]] || { echo "FAIL: $1: said '$out', expected '$2'"; exit 1; }
}
refused "unknown key" "schema/control/x.yaml: S.a: unknown key 'defualt'" <<'Y'
S:
  a: {type: double, defualt: 1.0, doc: "x"}
Y
refused "no type" "schema/control/x.yaml: S.a: needs a type" <<'Y'
S:
  a: {default: 1.0, doc: "x"}
Y
refused "no doc" "schema/control/x.yaml: S.a: needs exactly one of doc and doc_expr" <<'Y'
S:
  a: {type: double}
Y
refused "two docs" "S.a: needs exactly one of doc and doc_expr" <<'Y'
S:
  a: {type: double, doc: "x", doc_expr: kDoc}
Y
refused "bad flag" "S.a.per_run: must be true or false, not 'yes please'" <<'Y'
S:
  a: {type: double, doc: "x", per_run: yes please}
Y
refused "bad helper" "S.a.field: must be one of" <<'Y'
S:
  a: {type: double, field: gainFeild}
Y
refused "helper with a doc" "S.a: doc does not go with field" <<'Y'
S:
  a: {type: double, field: gainField, doc: "x"}
Y
refused "default and init" "S.a: default and init exclude each other" <<'Y'
S:
  a: {type: double, default: 1.0, init: "{1.0}", doc: "x"}
Y
refused "not a mapping" "schema/control/x.yaml: S.a: must be a mapping" <<'Y'
S:
  a: double
Y
refused "no fields" "schema/control/x.yaml: S: must map member names to their fields" <<'Y'
S: []
Y
refused "bad YAML" "schema/control/x.yaml: not valid YAML" <<'Y'
S:
  a: {type: double, doc: "x"
Y
echo "the $count schema structs are included by their headers; 11 bad schemas refused"
