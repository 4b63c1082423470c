#!/usr/bin/env bash
# End-to-end test of the extension in a real VS Code (code-server 4.139.1,
# VS Code 1.139.1) driven by headless Chromium through playwright-core:
#  - installs code-server into the cache if it is missing (install-code-server.sh),
#  - builds coplan-lsp/coplanc (or takes COPLAN_LSP / COPLANC) and the .vsix
#    (scripts/package.sh, or takes COPLAN_VSIX),
#  - installs the .vsix into a fresh extensions directory, writes user settings,
#  - opens a temporary workspace with a broken task and a plannable one,
#  - asserts the Problems panel, the graph webview and the status bar after a save.
# Screenshots on failure go to a temporary directory (printed). Exits non-zero
# on failure; code-server is stopped on exit.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ext_dir="$(cd "$here/.." && pwd)"
repo="$(cd "$ext_dir/../.." && pwd)"
CACHE="${COPLAN_CACHE:-$HOME/.cache/coplan}"
CS_VERSION=4.139.1
CS_HOME="$CACHE/code-server-$CS_VERSION"
E2E_TIMEOUT="${E2E_TIMEOUT:-600}"

log() { printf '[e2e] %s\n' "$*" >&2; }
start=$(date +%s)

# 1. code-server and Chromium (cached; the script does nothing when complete).
bash "$here/install-code-server.sh"
CODE_SERVER="$CS_HOME/package/bin/code-server"
[ -x "$CODE_SERVER" ] || { log "no code-server at $CODE_SERVER"; exit 1; }

# 2. The language server and the CLI.
if [ -z "${COPLAN_LSP:-}" ] || [ -z "${COPLANC:-}" ]; then
  log "cargo build -q -p coplanc -p coplan-lsp"
  (cd "$repo" && cargo build -q -p coplanc -p coplan-lsp)
fi
COPLAN_LSP="${COPLAN_LSP:-${CARGO_TARGET_DIR:-$repo/target}/debug/coplan-lsp}"
COPLANC="${COPLANC:-${CARGO_TARGET_DIR:-$repo/target}/debug/coplanc}"
for b in "$COPLAN_LSP" "$COPLANC"; do [ -x "$b" ] || { log "not executable: $b"; exit 1; }; done

# 3. The extension package.
if [ -z "${COPLAN_VSIX:-}" ]; then
  bash "$ext_dir/scripts/package.sh" >&2
  COPLAN_VSIX="$ext_dir/coplan.vsix"
fi
[ -f "$COPLAN_VSIX" ] || { log "no .vsix at $COPLAN_VSIX"; exit 1; }

# 4. playwright-core (no browser download: Debian's Chromium is used).
if [ ! -f "$here/e2e/node_modules/playwright-core/package.json" ] ||
   [ "$here/e2e/package-lock.json" -nt "$here/e2e/node_modules/.package-lock.json" ]; then
  log "npm ci (playwright-core)"
  (cd "$here/e2e" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
fi

# 5. A fresh VS Code profile, extensions directory and workspace.
tmp="$(mktemp -d "${TMPDIR:-/tmp}/coplan-e2e.XXXXXX")"
user_data="$tmp/user-data"
extensions="$tmp/extensions"
workspace="$tmp/workspace"
shots="$tmp/screenshots"
mkdir -p "$user_data/User" "$extensions" "$workspace" "$shots" "$tmp/xdg"
export XDG_CONFIG_HOME="$tmp/xdg/config" XDG_DATA_HOME="$tmp/xdg/data" XDG_CACHE_HOME="$tmp/xdg/cache"
: >"$tmp/code-server.yaml"

cp "$repo/tasks/invalid/unknown_function.coplan" "$workspace/unknown_function.coplan"
cp "$repo/tasks/stange.coplan" "$workspace/stange.coplan"
: >"$workspace/scratch.coplan"

cs_pid=""
cleanup() {
  status=$?
  if [ -n "$cs_pid" ] && kill -0 "$cs_pid" 2>/dev/null; then
    # code-server runs in its own process group (setsid): stop it with its
    # extension host and language server.
    kill -TERM -- "-$cs_pid" 2>/dev/null || kill "$cs_pid" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$cs_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$cs_pid" 2>/dev/null || true
  fi
  if [ "$status" -ne 0 ]; then
    log "FAILED (exit $status) after $(( $(date +%s) - start )) s"
    log "screenshots: $shots"
    log "code-server log: $tmp/code-server.log (last lines below)"
    tail -n 30 "$tmp/code-server.log" >&2 2>/dev/null || true
    lsp_log="$(find "$user_data/logs" -name '*Coplan*' 2>/dev/null | head -n 1 || true)"
    [ -n "$lsp_log" ] && log "language client log: $lsp_log"
    log "kept $tmp"
  elif [ -n "${E2E_KEEP:-}" ]; then
    log "kept $tmp (E2E_KEEP)"
  else
    rm -rf "$tmp"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

log "installing $COPLAN_VSIX"
timeout 180 "$CODE_SERVER" --config "$tmp/code-server.yaml" --user-data-dir "$user_data" \
  --extensions-dir "$extensions" --install-extension "$COPLAN_VSIX" --force >"$tmp/install-extension.log" 2>&1 ||
  { cat "$tmp/install-extension.log" >&2; exit 1; }
timeout 60 "$CODE_SERVER" --config "$tmp/code-server.yaml" --user-data-dir "$user_data" \
  --extensions-dir "$extensions" --list-extensions 2>/dev/null | grep -qx 'coplan.coplan' ||
  { log "coplan.coplan is not installed"; cat "$tmp/install-extension.log" >&2; exit 1; }

# The two paths are machine-overridable settings: in a remote window (code-server's
# extension host is remote to the browser) VS Code takes them from the remote
# machine's settings (Machine/settings.json), not from the user's.
mkdir -p "$user_data/Machine"
node -e '
const fs = require("fs");
const [user, machine, lsp, cli] = process.argv.slice(1);
fs.writeFileSync(machine, JSON.stringify({
  "coplan.server.path": lsp,
  "coplan.cli.path": cli
}, null, 2));
fs.writeFileSync(user, JSON.stringify({
  "coplan.planTimeBudgetMs": 60000,
  "security.workspace.trust.enabled": false,
  "workbench.startupEditor": "none",
  "workbench.tips.enabled": false,
  "workbench.welcomePage.walkthroughs.openOnInstall": false,
  "workbench.secondarySideBar.defaultVisibility": "hidden",
  "chat.disableAIFeatures": true,
  "telemetry.telemetryLevel": "off",
  "extensions.autoCheckUpdates": false,
  "extensions.autoUpdate": false,
  "update.mode": "none",
  "editor.minimap.enabled": false,
  "editor.quickSuggestions": { "other": false, "comments": false, "strings": false },
  "editor.suggestOnTriggerCharacters": false,
  "editor.acceptSuggestionOnEnter": "off",
  "editor.parameterHints.enabled": false,
  "editor.hover.enabled": false,
  "files.autoSave": "off",
  "git.enabled": false
}, null, 2));
' "$user_data/User/settings.json" "$user_data/Machine/settings.json" "$COPLAN_LSP" "$COPLANC"

port="$(node -e 'const s=require("net").createServer();s.listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})')"
log "code-server on 127.0.0.1:$port"
setsid "$CODE_SERVER" --config "$tmp/code-server.yaml" --bind-addr "127.0.0.1:$port" --auth none \
  --user-data-dir "$user_data" --extensions-dir "$extensions" \
  --disable-telemetry --disable-update-check --disable-workspace-trust \
  --disable-getting-started-override --ignore-last-opened \
  "$workspace" >"$tmp/code-server.log" 2>&1 &
cs_pid=$!

log "driving Chromium"
browser_status=0
timeout "$E2E_TIMEOUT" node "$here/e2e/e2e.mjs" \
  --url "http://127.0.0.1:$port/?folder=$workspace" \
  --workspace "$workspace" --screenshots "$shots" --profile "$tmp/chromium-profile" \
  --machine-settings "$user_data/Machine/settings.json" || browser_status=$?

# The client registers the server's commands; the extension must not register
# them again ("command 'coplan.showGraph' already exists", which fails the
# client's initialisation), and must activate and start its client cleanly.
if grep -rhE "command 'coplan\.[A-Za-z]+' already exists|Activating extension 'coplan\.coplan' failed|Server initialization failed|connection to server is erroring" \
     "$user_data/logs" >"$tmp/log-errors.txt" 2>/dev/null; then
  log "errors in the VS Code logs:"
  sort -u "$tmp/log-errors.txt" >&2
  exit 1
fi
[ "$browser_status" -eq 0 ] || exit "$browser_status"
log "passed in $(( $(date +%s) - start )) s"
