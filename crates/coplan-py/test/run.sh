#!/usr/bin/env bash
# Builds the Python module `coplan` (maturin) and runs its pytest smoke test,
# from anywhere:
#   bash crates/coplan-py/test/run.sh
# The tools (maturin, numpy, pytest, pinned) live in a venv under the cache,
# the crate's cargo target directory too; the built wheel is kept under the
# cache, named by a hash of the sources it is built from (the workspace's
# crates, the grammar, the shipped cells), so that a run on unchanged
# sources installs it without compiling. A debug build (the planning crates
# optimised as in the workspace's tests) is enough for the smoke test;
# `pip install crates/coplan-py` builds the release module for users.
# $COPLAN_CACHE moves the cache (default ~/.cache/coplan).
set -euo pipefail
cd "$(dirname "$0")/../../.."
root=$PWD
cache="${COPLAN_CACHE:-$HOME/.cache/coplan}"
MATURIN_VERSION=1.16.0 NUMPY_VERSION=2.4.6 PYTEST_VERSION=9.2.0

say() { printf '[coplan-py test] %s\n' "$*" >&2; }

venv="$cache/py-venv"
tools="maturin==$MATURIN_VERSION numpy==$NUMPY_VERSION pytest==$PYTEST_VERSION"
if [ "$(cat "$venv/.tools" 2>/dev/null)" != "$tools" ]; then
  say "installing $tools into $venv"
  mkdir -p "$cache"
  timeout 300 python3 -m venv --clear "$venv"
  # shellcheck disable=SC2086 # one argument per tool
  timeout 600 "$venv/bin/python" -m pip install -q --disable-pip-version-check $tools
  echo "$tools" >"$venv/.tools"
fi

# Every file the module is compiled from (tracked or new, not ignored).
key=$(git ls-files -z -co --exclude-standard -- crates tree-sitter-coplan robots Cargo.lock |
  xargs -0 sha256sum | sha256sum | cut -c1-16)
wheels="$cache/py-wheels"
wheel=
if [ -d "$wheels/$key" ]; then
  wheel=$(find "$wheels/$key" -name 'coplan-*.whl' | head -n 1)
fi
if [ -z "$wheel" ]; then
  say "building the module (sources $key)"
  rm -rf "$wheels/$key.tmp"
  CARGO_TARGET_DIR="$cache/py-target" "$venv/bin/maturin" build --quiet \
    --manifest-path crates/coplan-py/Cargo.toml --out "$wheels/$key.tmp"
  # Wheels of older sources are dropped.
  find "$wheels" -mindepth 1 -maxdepth 1 -not -name "$key.tmp" -exec rm -rf {} +
  mv "$wheels/$key.tmp" "$wheels/$key"
  wheel=$(find "$wheels/$key" -name 'coplan-*.whl' | head -n 1)
fi
if [ "$(cat "$venv/.coplan" 2>/dev/null)" != "$key" ]; then
  "$venv/bin/python" -m pip install -q --disable-pip-version-check --no-deps --force-reinstall "$wheel"
  echo "$key" >"$venv/.coplan"
fi
say "module from $wheel"
cd "$root"
"$venv/bin/python" -m pytest -q -p no:cacheprovider crates/coplan-py/tests
