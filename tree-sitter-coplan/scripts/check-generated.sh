#!/usr/bin/env bash
# Regenerate the parser from grammar.js and fail if src/ changes: the committed
# parser must be exactly what `tree-sitter generate --abi 14` produces (ABI 14
# so that Neovim 0.10 can load it). Works from any directory.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TREE_SITTER="${TREE_SITTER:-$(command -v tree-sitter || echo "$HOME/.cargo/bin/tree-sitter")}"
"$TREE_SITTER" generate --abi 14 --js-runtime native
if ! git diff --exit-code --stat -- src/; then
  echo "check-generated: src/ is out of date with grammar.js; run" >&2
  echo "  cd tree-sitter-coplan && tree-sitter generate --abi 14 --js-runtime native" >&2
  echo "and commit src/." >&2
  exit 1
fi
untracked="$(git ls-files --others --exclude-standard -- src/)"
if [ -n "$untracked" ]; then
  echo "check-generated: untracked generated files in src/:" >&2
  echo "$untracked" >&2
  exit 1
fi
echo "check-generated: src/ matches grammar.js"
