#!/usr/bin/env bash
# Builds the extension and packages it as editors/vscode/coplan.vsix:
# npm ci (when node_modules is missing or older than package-lock.json),
# type check, esbuild bundle (vsce runs `vscode:prepublish`), vsce package.
#
#   bash editors/vscode/scripts/package.sh
#   code --install-extension editors/vscode/coplan.vsix
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if ! command -v npm >/dev/null; then
  echo "package.sh: npm is missing (node >= 20 with npm)" >&2
  exit 1
fi
major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$major" -lt 20 ]; then
  echo "package.sh: node $(node --version) is too old (@vscode/vsce needs node >= 20)" >&2
  exit 1
fi

if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "package.sh: npm ci"
  npm ci --no-audit --no-fund --loglevel=error
fi

echo "package.sh: type check"
npx --no-install tsc -p .

echo "package.sh: vsce package"
rm -f coplan.vsix
npx --no-install vsce package --no-dependencies --skip-license --allow-missing-repository \
  --no-rewrite-relative-links -o coplan.vsix

# The package must hold the bundle, the grammar and the language configuration.
listing="$(npx --no-install vsce ls --no-dependencies 2>/dev/null || true)"
for f in dist/extension.js syntaxes/coplan.tmLanguage.json language-configuration.json package.json; do
  if ! grep -qx "$f" <<<"$listing"; then
    echo "package.sh: $f is missing from the package (vsce ls):" >&2
    echo "$listing" >&2
    exit 1
  fi
done
echo "package.sh: $(pwd)/coplan.vsix ($(du -h coplan.vsix | cut -f1))"
