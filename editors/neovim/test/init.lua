-- nvim --headless --clean -u editors/neovim/test/init.lua
-- Loads only editors/neovim, then runs test/coplan_test.lua once Nvim is up.
local test_dir = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h')
local plugin_dir = vim.fn.fnamemodify(test_dir, ':h')

vim.opt.runtimepath:prepend(plugin_dir)
vim.opt.swapfile = false
vim.opt.shada = ''
vim.opt.more = false

vim.api.nvim_create_autocmd('VimEnter', {
  once = true,
  callback = function()
    -- scheduled: outside the autocommand, so that :edit fires its events
    vim.schedule(function()
      local ok, err = xpcall(dofile, debug.traceback, test_dir .. '/coplan_test.lua')
      if not ok then
        io.stderr:write('test script error: ' .. tostring(err) .. '\n')
        vim.cmd('cquit 2')
      end
    end)
  end,
})
