if vim.b.did_indent then
  return
end
vim.b.did_indent = 1

vim.bo.autoindent = true
vim.bo.indentexpr = "v:lua.require'coplan.indent'.get(v:lnum)"
-- re-indent when a section keyword, TERMINATION: or END_… is typed
vim.bo.indentkeys = '!^F,o,O,0=END_,0=TERMINATION:,0=TERMINATION_CONDITIONS:,0=RELATIONS:,'
  .. '0=GRAPH:,0=GLOBAL_CONSTRAINT:,0=TASK:,0=ENVIRONMENT:'

vim.b.undo_indent = 'setlocal autoindent< indentexpr< indentkeys<'
