#!/usr/bin/env python3
"""Fail if a named node type of the grammar appears in no corpus case.

Reads src/node-types.json and every expected tree in test/corpus/*.txt.
Supertypes (hidden `_name` types with subtypes) never appear in a tree and are
skipped. Exit status 1 lists the uncovered types. Works from any directory.
"""
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SEPARATOR = re.compile(r"^-{3,}\s*$", re.MULTILINE)
HEADER = re.compile(r"^={3,}\s*\n.*?\n={3,}\s*$", re.MULTILINE | re.DOTALL)
NODE = re.compile(r"\(\s*([A-Za-z_][A-Za-z0-9_]*)")


def named_types():
    types = json.loads((ROOT / "src" / "node-types.json").read_text(encoding="utf-8"))
    return {t["type"] for t in types if t.get("named") and "subtypes" not in t}


def expected_trees(text):
    """Yield the expected output of every case in a corpus file."""
    cases = HEADER.split(text)[1:]
    for case in cases:
        parts = SEPARATOR.split(case, maxsplit=1)
        if len(parts) == 2:
            yield parts[1]


def main():
    corpus = sorted((ROOT / "test" / "corpus").glob("*.txt"))
    if not corpus:
        print("check-node-coverage: no corpus files in test/corpus", file=sys.stderr)
        return 1
    seen = set()
    cases = 0
    for path in corpus:
        for tree in expected_trees(path.read_text(encoding="utf-8")):
            cases += 1
            seen.update(NODE.findall(tree))
    missing = sorted(named_types() - seen)
    if missing:
        print("check-node-coverage: named node types in no corpus case:", file=sys.stderr)
        for name in missing:
            print(f"  {name}", file=sys.stderr)
        return 1
    print(f"check-node-coverage: all {len(named_types())} named node types covered by {cases} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main())
