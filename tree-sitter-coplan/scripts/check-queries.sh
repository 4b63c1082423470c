#!/usr/bin/env bash
# Check that every query in queries/ compiles against the grammar and runs on
# sample task files (test/samples/*.coplan and, if present, ../tasks/*.coplan),
# and that `tree-sitter highlight` works on them. Uses a throw-away
# TREE_SITTER_DIR and HOME, so it needs no configuration on a fresh machine.
# Works from any directory.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TREE_SITTER="${TREE_SITTER:-$(command -v tree-sitter || echo "$HOME/.cargo/bin/tree-sitter")}"
grammar_dir="$PWD"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export TREE_SITTER_DIR="$tmp/config"
export HOME="$tmp/home"
mkdir -p "$TREE_SITTER_DIR" "$HOME"
# Keep the compiled parser cache and the C compiler lookup working with the
# temporary HOME.
export XDG_CACHE_HOME="$tmp/cache"
"$TREE_SITTER" init-config >/dev/null 2>&1
python3 - "$TREE_SITTER_DIR/config.json" "$(dirname "$grammar_dir")" <<'PY'
import json, sys
path, parent = sys.argv[1], sys.argv[2]
config = json.load(open(path))
config["parser-directories"] = [parent]
json.dump(config, open(path, "w"), indent=2)
PY

shopt -s nullglob
samples=(test/samples/*.coplan ../tasks/*.coplan)
if [ ${#samples[@]} -eq 0 ]; then
  echo "check-queries: no sample files" >&2
  exit 1
fi

status=0
for query in queries/*.scm; do
  if ! out="$("$TREE_SITTER" query -p "$grammar_dir" "$query" "${samples[@]}" 2>&1)"; then
    echo "check-queries: $query failed:" >&2
    echo "$out" >&2
    status=1
  else
    echo "check-queries: $query ok ($(grep -c 'capture:' <<<"$out" || true) captures)"
  fi
done

if ! out="$("$TREE_SITTER" highlight -p "$grammar_dir" --scope source.coplan "${samples[@]}" 2>&1 >/dev/null)"; then
  echo "check-queries: tree-sitter highlight failed:" >&2
  echo "$out" >&2
  status=1
elif grep -qi 'error\|panic' <<<"$out"; then
  echo "check-queries: tree-sitter highlight reported:" >&2
  echo "$out" >&2
  status=1
else
  echo "check-queries: tree-sitter highlight ok on ${#samples[@]} file(s)"
fi
exit $status
