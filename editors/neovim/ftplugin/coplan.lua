if vim.b.did_ftplugin then
  return
end
vim.b.did_ftplugin = 1

local buf = vim.api.nvim_get_current_buf()

vim.bo.commentstring = '# %s'
vim.bo.comments = ':#'
vim.bo.shiftwidth = 2
vim.bo.tabstop = 2
vim.bo.softtabstop = 2
vim.bo.expandtab = true

vim.b.undo_ftplugin = 'setlocal commentstring< comments< shiftwidth< tabstop< softtabstop< expandtab<'
  .. ' foldmethod< foldexpr< foldlevel<'
  .. ' | lua vim.treesitter.stop()'

-- Highlighting and folding from tree-sitter once the parser is available
-- (compiled on first use when a C compiler is there).
require('coplan.treesitter').attach(buf)
