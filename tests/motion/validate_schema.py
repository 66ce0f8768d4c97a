#!/usr/bin/python3
"""Validate motion files against motions/motion.schema.json (JSON Schema 2020-12).

usage: validate_schema.py SCHEMA FILE...   exit 0 when the schema is a valid schema and every
FILE validates; otherwise one line per problem and exit 1."""
import json
import sys

import jsonschema


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    bad = 0
    for path in argv[2:]:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
        for e in errors:
            where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e.absolute_path)
            print(f"{path}: {where.lstrip('.') or '(root)'}: {e.message}")
            bad = 1
        if not errors:
            print(f"schema: {path}: ok")
    return bad


if __name__ == "__main__":
    sys.exit(main(sys.argv))
