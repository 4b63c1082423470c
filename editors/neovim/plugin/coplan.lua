if vim.g.loaded_coplan then
  return
end
vim.g.loaded_coplan = true

local function cmd(name, fn, opts)
  vim.api.nvim_create_user_command(name, fn, vim.tbl_extend('keep', opts or {}, { nargs = 0 }))
end

cmd('CoplanGraph', function(a)
  local format = a.args ~= '' and a.args or 'svg'
  if format ~= 'svg' and format ~= 'dot' then
    vim.notify('coplan: :CoplanGraph [svg|dot]', vim.log.levels.ERROR)
    return
  end
  require('coplan').graph({ format = format })
end, {
  nargs = '?',
  complete = function()
    return { 'svg', 'dot' }
  end,
  desc = 'coplan: show the relation graph (SVG in the viewer, or DOT in a buffer)',
})

cmd('CoplanView', function()
  require('coplan').view()
end, { desc = 'coplan: show the task in 3D (the page of coplanc view, in the browser)' })

cmd('CoplanBuild', function(a)
  require('coplan').build({ dir = a.args })
end, { nargs = '?', complete = 'dir', desc = 'coplan: coplanc build the task into [dir]' })

cmd('CoplanPlan', function()
  require('coplan').plan()
end, { desc = 'coplan: plan the task now' })

cmd('CoplanCheck', function()
  require('coplan').check()
end, { desc = 'coplan: coplanc check the file into the quickfix list' })

cmd('CoplanInstallParser', function()
  require('coplan.treesitter').install()
end, { desc = 'coplan: compile the tree-sitter parser' })
