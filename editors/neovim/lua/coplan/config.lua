-- Options of the plugin; require('coplan').setup(opts) merges into them.
local M = {}

M.defaults = {
  --- Server command (string or list); nil: coplan-lsp on PATH, then
  --- `coplanc lsp`, then ~/.cargo/bin/coplan-lsp.
  cmd = nil,
  --- coplanc for :CoplanBuild and :CoplanCheck; nil: next to the server,
  --- then on PATH, then ~/.cargo/bin/coplanc.
  coplanc = nil,
  --- Server settings, sent as initializationOptions (nil keys: the
  --- server's defaults): planOnSave, planTimeBudgetMs, planSeed, debounceMs.
  settings = {},
  root_markers = { 'coplan.toml', '.git' },
  --- Compile the tree-sitter parser on first use when none is installed.
  auto_install_parser = true,
  --- Grammar directory with src/parser.c (default: the repository's).
  parser_source = nil,
  --- C compiler (default: $CC, cc, gcc, clang).
  cc = nil,
  --- Folding from tree-sitter (foldmethod=expr, all folds open).
  folding = true,
  --- Refresh code lenses on attach, save, leaving insert mode and after a plan.
  codelens = true,
  --- vim.notify the outcome of each plan.
  notify_plan = true,
  --- Called with (client, bufnr) when the server attaches.
  on_attach = nil,
  --- Extra client capabilities (merged).
  capabilities = nil,
}

M.options = vim.deepcopy(M.defaults)

function M.set(opts)
  M.options = vim.tbl_deep_extend('force', vim.deepcopy(M.defaults), opts or {})
  return M.options
end

return M
