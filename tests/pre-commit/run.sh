#!/usr/bin/env bash
# The hooks of .pre-commit-hooks.yaml, end to end: a scratch git repository
# in a temporary directory uses this repository's hooks through the real
# pre-commit and commits a good task, a broken one and an unformatted one.
#
#   bash tests/pre-commit/run.sh
#
# pre-commit clones the hook repository at `rev`: when .pre-commit-hooks.yaml
# is committed and unchanged (a clean clone, as in CI), the scratch repository
# uses this repository at its HEAD commit; otherwise a throwaway repository
# holding the working-tree file, so that an edit is tested before it is
# committed.
#
# Environment:
#   COPLANC       a coplanc binary (default: `cargo build -q -p coplanc`)
#   PRE_COMMIT    a pre-commit executable (default: pre-commit
#                 $PRE_COMMIT_VERSION in a venv under
#                 ${COPLAN_CACHE:-$HOME/.cache/coplan}/pre-commit-venv,
#                 installed with pip when missing)
#   KEEP_TMP=1    keep the temporary directory
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
CACHE="${COPLAN_CACHE:-$HOME/.cache/coplan}"
PRE_COMMIT_VERSION=4.7.0
STEP_TIMEOUT=300 # seconds for one git commit or pre-commit run

fail() {
  echo "FAIL: $*" >&2
  if [[ -n "${out:-}" ]]; then
    printf -- '--- output ---\n%s\n--------------\n' "$out" >&2
  fi
  exit 1
}
note() { printf '=== %s\n' "$*"; }

TMP="$(mktemp -d "${TMPDIR:-/tmp}/coplan-pre-commit.XXXXXX")"
if [[ "${KEEP_TMP:-}" == 1 ]]; then
  echo "keeping $TMP"
else
  trap 'rm -rf "$TMP"' EXIT
fi

# --- pre-commit -------------------------------------------------------------
if [[ -n "${PRE_COMMIT:-}" ]]; then
  [[ -x "$PRE_COMMIT" ]] || fail "PRE_COMMIT=$PRE_COMMIT is not an executable"
else
  venv="$CACHE/pre-commit-venv"
  PRE_COMMIT="$venv/bin/pre-commit"
  if ! "$PRE_COMMIT" --version 2>/dev/null | grep -qx "pre-commit $PRE_COMMIT_VERSION"; then
    note "installing pre-commit $PRE_COMMIT_VERSION into $venv"
    mkdir -p "$CACHE"
    timeout 300 python3 -m venv --clear "$venv" ||
      fail "python3 -m venv failed (Debian/Ubuntu: apt-get install python3-venv)"
    timeout 600 "$venv/bin/python" -m pip install -q --disable-pip-version-check \
      "pre-commit==$PRE_COMMIT_VERSION" || fail "pip install pre-commit==$PRE_COMMIT_VERSION failed"
  fi
fi
"$PRE_COMMIT" --version

# --- coplanc ----------------------------------------------------------------
if [[ -z "${COPLANC:-}" ]]; then
  note "building coplanc"
  (cd "$ROOT" && timeout 3600 cargo build -q --locked -p coplanc) || fail "cargo build -p coplanc failed"
  target_dir="$(cd "$ROOT" && cargo metadata -q --no-deps --format-version 1 |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
  COPLANC="$target_dir/debug/coplanc"
fi
[[ -x "$COPLANC" ]] || fail "coplanc binary $COPLANC is not an executable"
COPLANC="$(cd "$(dirname "$COPLANC")" && pwd)/$(basename "$COPLANC")"
# The hooks run the `coplanc` on PATH: this one, under that name.
mkdir -p "$TMP/bin"
ln -s "$COPLANC" "$TMP/bin/coplanc"
export PATH="$TMP/bin:$PATH"

# --- the hook repository ----------------------------------------------------
hooks="$ROOT/.pre-commit-hooks.yaml"
[[ -f "$hooks" ]] || fail "$hooks is missing"
if git -C "$ROOT" ls-files --error-unmatch .pre-commit-hooks.yaml >/dev/null 2>&1 &&
  git -C "$ROOT" diff --quiet HEAD -- .pre-commit-hooks.yaml; then
  hook_repo="$ROOT"
  hook_rev="$(git -C "$ROOT" rev-parse HEAD)"
  note "hooks: $hook_repo at $hook_rev"
else
  hook_repo="$TMP/hook-repo"
  echo "note: .pre-commit-hooks.yaml is not committed as it is; testing the working-tree file from a throwaway repository"
fi

# From here on git reads no global or system configuration (hooksPath,
# signing, templates of the machine must not change the result); nothing
# is written to them.
unset GIT_DIR GIT_WORK_TREE GIT_INDEX_FILE GIT_OBJECT_DIRECTORY GIT_ALTERNATE_OBJECT_DIRECTORIES
export GIT_CONFIG_GLOBAL=/dev/null GIT_CONFIG_NOSYSTEM=1
export PRE_COMMIT_HOME="$TMP/pre-commit-home" PRE_COMMIT_COLOR=never NO_COLOR=1
sgit() { timeout "$STEP_TIMEOUT" git -c user.name=coplan-test -c user.email=coplan-test@example.invalid "$@"; }

if [[ "$hook_repo" == "$TMP/hook-repo" ]]; then
  mkdir "$hook_repo"
  cp "$hooks" "$hook_repo/.pre-commit-hooks.yaml"
  (cd "$hook_repo" && sgit init -q && sgit add .pre-commit-hooks.yaml && sgit commit -q -m hooks)
  hook_rev="$(git -C "$hook_repo" rev-parse HEAD)"
fi

# --- the scratch repository -------------------------------------------------
work="$TMP/work"
mkdir "$work"
cd "$work"
sgit init -q
cat >.pre-commit-config.yaml <<EOF
repos:
  - repo: $hook_repo
    rev: $hook_rev
    hooks:
      - id: coplanc-fmt
      - id: coplanc-check
EOF
sgit add .pre-commit-config.yaml
sgit commit -q --no-verify -m "pre-commit configuration"
timeout "$STEP_TIMEOUT" "$PRE_COMMIT" install >/dev/null || fail "pre-commit install failed"

# commit MESSAGE: runs `git commit` with the installed hook; sets rc and out.
commit() {
  set +e
  out="$(sgit commit -q -m "$1" 2>&1)"
  rc=$?
  set -e
  if ((rc == 124)); then fail "git commit timed out after ${STEP_TIMEOUT}s"; fi
}
# has REGEX WHAT: the last output matches the extended regex.
has() { grep -Eq -- "$1" <<<"$out" || fail "$2: the output lacks /$1/"; }
# hook_section ID: the block pre-commit prints under a failed hook.
hook_section() { awk -v id="- hook id: $1" '$0 == id {on = 1; next} /\.\.\.\..*(Passed|Failed|Skipped)$/ {on = 0} on' <<<"$out"; }
head_rev() { git rev-parse HEAD; }

# (a0) a commit without tasks: the hooks are skipped, never run without files.
note "(a0) a commit without tasks skips the hooks"
echo "tasks of the cell" >README.md
sgit add README.md
commit "readme"
((rc == 0)) || fail "(a0) a commit without .coplan files was refused (exit $rc)"
has '^coplanc fmt\.+\(no files to check\)Skipped$' "(a0) coplanc-fmt"
has '^coplanc check\.+\(no files to check\)Skipped$' "(a0) coplanc-check"

# (a) good tasks are committed; one in a subdirectory, one whose name starts
# with a dash (the hooks end the options with `--`).
note "(a) good tasks are committed"
mkdir tasks
cp "$ROOT/tasks/transport.coplan" tasks/transport.coplan
cp "$ROOT/tasks/stange.coplan" ./-stange.coplan
sgit add tasks/transport.coplan -- -stange.coplan
before="$(head_rev)"
commit "good tasks"
((rc == 0)) || fail "(a) good tasks were refused (exit $rc)"
has '^coplanc fmt\.+Passed$' "(a) coplanc-fmt"
has '^coplanc check\.+Passed$' "(a) coplanc-check"
[[ "$(head_rev)" != "$before" ]] || fail "(a) no commit was made"
{ git cat-file -e HEAD:tasks/transport.coplan && git cat-file -e HEAD:-stange.coplan; } ||
  fail "(a) the commit lacks the tasks"
# The hook really checked the files (closed chains reported), and found the
# shipped cell of the task although the repository has no cells.
set +e
out="$(timeout "$STEP_TIMEOUT" "$PRE_COMMIT" run coplanc-check --verbose --all-files 2>&1)"
rc=$?
set -e
((rc == 0)) || fail "(a) pre-commit run coplanc-check failed (exit $rc)"
has '^tasks/transport\.coplan:[0-9]+:[0-9]+: info\[CP1104\]: closed chain' "(a) check of tasks/transport.coplan"
has '^-stange\.coplan:[0-9]+:[0-9]+: info\[CP1104\]: closed chain' "(a) check of -stange.coplan"
has 'checked 2 file\(s\): no errors' "(a) check summary"
if grep -q 'CP1010' <<<"$out"; then fail "(a) the shipped cell was not found from a repository elsewhere (CP1010)"; fi

# (b) broken tasks are refused with their diagnostics. unknown_object needs
# the shipped cell Zwei_Pumas to be reported as an unknown object (without
# the cell it would be the CP1010 error instead), so it also proves the cell
# lookup.
note "(b) broken tasks are refused"
broken=(unknown_object:tasks/glasscheibe.coplan undefined_frame_edge:tasks/ablage.coplan)
for pair in "${broken[@]}"; do
  src="$ROOT/tasks/invalid/${pair%%:*}.coplan"
  cp "$src" "${pair#*:}"
  sgit add "${pair#*:}"
done
before="$(head_rev)"
commit "broken tasks"
((rc != 0)) || fail "(b) broken tasks were committed"
[[ "$(head_rev)" == "$before" ]] || fail "(b) HEAD moved although the commit was refused"
has '^coplanc check\.+Failed$' "(b) coplanc-check"
section="$(hook_section coplanc-check)"
grep -qx -- '- exit code: 1' <<<"$section" || fail "(b) coplanc-check did not exit with 1 (errors)"
for pair in "${broken[@]}"; do
  src="$ROOT/tasks/invalid/${pair%%:*}.coplan"
  file="${pair#*:}"
  # "# expect: CP1012 @ 7": the code and line the file must produce
  expect="$(sed -nE 's/^# expect: (CP[0-9]{4}) @ ([0-9]+).*/\1 \2/p' "$src" | head -n1)"
  [[ -n "$expect" ]] || fail "(b) $src has no '# expect: CPxxxx @ LINE' line"
  code="${expect% *}" line="${expect#* }"
  grep -Eq -- "^${file//./\\.}:$line:[0-9]+: error\[$code\]" <<<"$section" ||
    fail "(b) the coplanc-check output lacks '$file:$line:…: error[$code]'"
done
grep -q 'checked 2 file(s): 2 error(s)' <<<"$section" || fail "(b) coplanc-check summary is not '2 error(s)'"
sgit reset -q -- tasks/glasscheibe.coplan tasks/ablage.coplan
rm tasks/glasscheibe.coplan tasks/ablage.coplan

# (c) a new valid task, unformatted: fmt rewrites it to exactly `coplanc fmt`'s
# output and fails the commit; staged again, it is committed.
note "(c) an unformatted task is rewritten, then committed"
sed -E '/^#/!{s/^ +/     /;s/, /,   /g;s/ : /  :   /g}' "$ROOT/tasks/transport.coplan" >tasks/transport_neu.coplan
mkdir "$TMP/expect"
cp tasks/transport_neu.coplan "$TMP/expect/transport_neu.coplan"
timeout 60 "$COPLANC" fmt -- "$TMP/expect/transport_neu.coplan" >/dev/null || fail "(c) coplanc fmt of the unformatted task failed"
! cmp -s tasks/transport_neu.coplan "$TMP/expect/transport_neu.coplan" || fail "(c) the unformatted task is already formatted"
sgit add tasks/transport_neu.coplan
before="$(head_rev)"
commit "unformatted task"
((rc != 0)) || fail "(c) an unformatted task was committed"
[[ "$(head_rev)" == "$before" ]] || fail "(c) HEAD moved although the commit was refused"
has '^coplanc fmt\.+Failed$' "(c) coplanc-fmt"
hook_section coplanc-fmt | grep -qx -- '- files were modified by this hook' ||
  fail "(c) coplanc-fmt did not report 'files were modified by this hook'"
has '^coplanc check\.+Passed$' "(c) coplanc-check (the task is valid)"
cmp -s tasks/transport_neu.coplan "$TMP/expect/transport_neu.coplan" ||
  fail "(c) the hook did not rewrite the task to coplanc fmt's output: $(diff "$TMP/expect/transport_neu.coplan" tasks/transport_neu.coplan | head -n 20)"
sgit add tasks/transport_neu.coplan
commit "formatted task"
((rc == 0)) || fail "(c) the formatted task was refused after git add (exit $rc)"
has '^coplanc fmt\.+Passed$' "(c) coplanc-fmt after git add"
git show HEAD:tasks/transport_neu.coplan | cmp -s - "$TMP/expect/transport_neu.coplan" ||
  fail "(c) the committed task is not coplanc fmt's output"

# (d) without coplanc on PATH the hooks fail and say why.
note "(d) without coplanc on PATH the commit is refused with a clear message"
no_coplanc=""
IFS=: read -ra dirs <<<"$PATH"
for d in "${dirs[@]}"; do
  if [[ -n "$d" && ! -x "$d/coplanc" ]]; then no_coplanc="${no_coplanc:+$no_coplanc:}$d"; fi
done
if ! PATH="$no_coplanc" command -v git >/dev/null; then
  echo "skipped: git and coplanc share a directory on PATH"
else
  cp "$ROOT/tasks/stange.coplan" tasks/stange.coplan
  sgit add tasks/stange.coplan
  PATH="$no_coplanc" commit "no coplanc"
  ((rc != 0)) || fail "(d) a task was committed without coplanc on PATH"
  # shellcheck disable=SC2016 # the backquotes are pre-commit's
  has 'Executable `coplanc` not found' "(d) coplanc-check"
  sgit reset -q -- tasks/stange.coplan
fi

note "pre-commit hooks: all scenarios passed"
