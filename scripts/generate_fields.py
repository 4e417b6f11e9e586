#!/usr/bin/env python3
"""Writes the field lists of setik's configuration and summary structs from schema/.

Each schema file (schema/<area>/<header>.yaml) names structs of include/setik/<area>/<header>.hpp
and, for each, its fields in declaration order:

    ServoSlowdownConfig:
      collision_check:              # the C++ member
        type: bool                  # its C++ type
        default: true               # its initializer (C++ text; none: value-initialized)
        doc: "the obstacle slow-down and halt"

Optional per field: `key` (the name in YAML, JSON and Python, when it is not the member's),
`yaml` (another YAML key; "-": not in YAML), `own_yaml: true` (the struct's own reading reads it),
`per_run: true` (summaries: meaningful for one run only), `doc_expr` (a C++ expression in place
of `doc`), `init` (a brace initializer in place of `default`), `field` (nameField, linkField or
gainField: the shared entry of the task configurations).

For each struct it writes OUT/setik/<area>/fields/<Struct>.inc: the members with their defaults and
`static constexpr auto fields()`, the list that the YAML and JSON readers, the Python attributes
and the reference tables derive from (setik/fields.hpp). The struct's body includes that file.
A file is rewritten only when its text changes, so that an unchanged schema rebuilds nothing.

usage: generate_fields.py SCHEMA_DIR OUT_DIR
"""
import pathlib
import sys

try:
    import yaml
except ImportError:
    sys.exit("generate_fields.py: PyYAML is missing: install python3-yaml (scripts/install-deps.sh does)")

KEYS = {"type", "default", "init", "doc", "doc_expr", "key", "yaml", "own_yaml", "per_run", "field"}
HELPERS = {"nameField", "linkField", "gainField"}


class SchemaError(Exception):
    pass


def literal(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def flag(spec, name, where):
    value = spec.get(name, "false")
    if value not in ("true", "false"):
        raise SchemaError(f"{where}.{name}: must be true or false, not {value!r}")
    return value == "true"


def field_entry(member, spec, where):
    if "field" in spec:
        if spec["field"] not in HELPERS:
            raise SchemaError(f"{where}.field: must be one of {sorted(HELPERS)}, not {spec['field']!r}")
        own = sorted(set(spec) & {"doc", "doc_expr", "key", "yaml", "own_yaml", "per_run"})
        if own:
            raise SchemaError(f"{where}: {own[0]} does not go with field (the shared entry has its own)")
        return f"{spec['field']}(&C::{member})"
    if ("doc" in spec) == ("doc_expr" in spec):
        raise SchemaError(f"{where}: needs exactly one of doc and doc_expr")
    doc = literal(spec["doc"]) if "doc" in spec else spec["doc_expr"]
    per_run = ", true" if flag(spec, "per_run", where) else ""
    entry = f"Field{{{literal(spec.get('key', member))}, &C::{member}, {doc}{per_run}}}"
    if "yaml" in spec:
        entry += ".inYaml(kNotInYaml)" if spec["yaml"] == "-" else f".inYaml({literal(spec['yaml'])})"
    return f"ownYaml({entry})" if flag(spec, "own_yaml", where) else entry


def struct_text(name, fields, source):
    if not isinstance(fields, dict) or not fields:
        raise SchemaError(f"{source}: {name}: must map member names to their fields")
    members, entries = [], []
    for member, spec in fields.items():
        where = f"{source}: {name}.{member}"
        if not isinstance(spec, dict):
            raise SchemaError(f"{where}: must be a mapping (type, default, doc, ...)")
        unknown = sorted(set(spec) - KEYS)
        if unknown:
            raise SchemaError(f"{where}: unknown key {unknown[0]!r} (known: {', '.join(sorted(KEYS))})")
        if "type" not in spec:
            raise SchemaError(f"{where}: needs a type")
        if "default" in spec and "init" in spec:
            raise SchemaError(f"{where}: default and init exclude each other")
        if "default" in spec:
            members.append(f"{spec['type']} {member} = {spec['default']};")
        else:
            members.append(f"{spec['type']} {member}{spec.get('init', '')};")
        entries.append(field_entry(member, spec, where))
    body = "\n".join(members)
    body += f"\n\nstatic constexpr auto fields() {{\n  using C = {name};\n  return std::tuple{{\n"
    body += "".join(f"      {e},\n" for e in entries)
    body += "  };\n}\n"
    return f"// Generated from {source} by scripts/generate_fields.py: edit the schema, not this file.\n{body}"


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    schema_dir, out_root = pathlib.Path(argv[1]), pathlib.Path(argv[2]) / "setik"
    texts = {}  # struct name -> (its file, its text)
    try:
        for path in sorted(schema_dir.rglob("*.yaml")):
            source = f"schema/{path.relative_to(schema_dir).as_posix()}"
            try:
                # BaseLoader: every scalar stays the text written (defaults are C++ text).
                doc = yaml.load(path.read_text(encoding="utf-8"), Loader=yaml.BaseLoader)
            except yaml.YAMLError as e:
                raise SchemaError(f"{source}: not valid YAML: {e}") from e
            if not isinstance(doc, dict):
                raise SchemaError(f"{source}: must map struct names to their fields")
            for name, fields in doc.items():
                if name in texts:
                    raise SchemaError(f"{source}: {name}: defined twice")
                out = out_root / path.relative_to(schema_dir).parent / "fields" / f"{name}.inc"
                texts[name] = (out, struct_text(name, fields, source))
    except SchemaError as e:
        sys.exit(f"generate_fields.py: {e}")
    for path, text in texts.values():
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
    written = {path for path, _ in texts.values()}
    for stale in out_root.rglob("fields/*.inc"):
        if stale not in written:
            stale.unlink()


if __name__ == "__main__":
    main(sys.argv)
