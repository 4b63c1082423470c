-- The tree-sitter parser of the task language: found on the runtimepath or in
-- stdpath('data')/site/parser, else compiled from the repository's
-- tree-sitter-coplan/src with the system C compiler.
local config = require('coplan.config')

local M = {}

local uv = vim.uv or vim.loop
local sep = package.config:sub(1, 1)

--- editors/neovim (the directory on the runtimepath).
local plugin_root = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h:h:h')

--- The directory the plugin builds the parser into.
function M.install_dir()
  return vim.fs.joinpath(vim.fn.stdpath('data'), 'site', 'parser')
end

--- The grammar's directory: `opts.parser_source` or the repository's
--- tree-sitter-coplan next to editors/.
function M.source_dir()
  local dir = config.options.parser_source
    or vim.fs.normalize(plugin_root .. '/../../tree-sitter-coplan')
  if vim.fn.filereadable(dir .. '/src/parser.c') == 1 then
    return dir
  end
  return nil
end

local function mtime(path)
  local stat = uv.fs_stat(path)
  return stat and stat.mtime.sec or nil
end

--- The installed parser, if any: a parser/coplan.* on the runtimepath, else the
--- one this plugin built.
function M.find()
  local found = vim.api.nvim_get_runtime_file('parser/coplan.*', false)
  if #found > 0 then
    return found[1]
  end
  local own = vim.fs.joinpath(M.install_dir(), 'coplan.so')
  if uv.fs_stat(own) then
    return own
  end
  return nil
end

--- True when `path` is the plugin's own build and older than the grammar
--- sources (the grammar changed since it was compiled).
local function stale(path)
  if vim.fs.normalize(vim.fn.fnamemodify(path, ':p:h')) ~= vim.fs.normalize(M.install_dir()) then
    return false
  end
  local src = M.source_dir()
  if not src then
    return false
  end
  local built = mtime(path) or 0
  for _, f in ipairs({ 'src/parser.c', 'src/scanner.c' }) do
    local m = mtime(src .. '/' .. f)
    if m and m > built then
      return true
    end
  end
  return false
end

--- The C compiler: `opts.cc`, $CC, then cc, gcc, clang on PATH.
function M.compiler()
  for _, c in ipairs({ config.options.cc or '', vim.env.CC or '', 'cc', 'gcc', 'clang' }) do
    if c ~= '' and vim.fn.executable(c) == 1 then
      return c
    end
  end
  return nil
end

function M.loaded()
  return (pcall(vim.treesitter.language.inspect, 'coplan'))
end

local function register(path)
  local ok, res = pcall(vim.treesitter.language.add, 'coplan', { path = path })
  if not ok or res == false then
    return false, tostring(res)
  end
  if not M.loaded() then
    return false, 'cannot load ' .. path
  end
  return true
end

local building = nil --- callbacks waiting for a running build

--- Compiles the parser into install_dir()/coplan.so; calls `done(ok, msg)`.
function M.build(done)
  done = done or function() end
  if building then
    table.insert(building, done)
    return
  end
  local src = M.source_dir()
  if not src then
    done(false, 'tree-sitter-coplan/src/parser.c not found (set parser_source)')
    return
  end
  local cc = M.compiler()
  if not cc then
    done(false, 'no C compiler found (cc, gcc, clang or $CC)')
    return
  end
  local dir = M.install_dir()
  vim.fn.mkdir(dir, 'p')
  local target = vim.fs.joinpath(dir, 'coplan.so')
  local tmp = target .. '.tmp' .. uv.os_getpid()
  local cmd = {
    cc, '-o', tmp, '-shared', '-fPIC', '-Os', '-std=c11',
    '-I', src .. sep .. 'src',
    src .. sep .. 'src' .. sep .. 'parser.c',
    src .. sep .. 'src' .. sep .. 'scanner.c',
  }
  building = { done }
  vim.system(cmd, { text = true }, vim.schedule_wrap(function(res)
    local waiting = building or {}
    building = nil
    local ok, msg
    if res.code == 0 then
      -- rename: a running Nvim that mapped the old file keeps it intact
      local renamed, err = uv.fs_rename(tmp, target)
      ok, msg = renamed ~= nil, renamed and target or err
    else
      pcall(uv.fs_unlink, tmp)
      ok, msg = false, ('%s failed (%d):\n%s'):format(cc, res.code, res.stderr or '')
    end
    for _, cb in ipairs(waiting) do
      cb(ok, msg)
    end
  end))
end

--- If the symlinked queries were checked out as plain files holding the link
--- target (git without symlink support), load the repository's queries.
local queries_checked = false
local function check_queries()
  if queries_checked then
    return
  end
  queries_checked = true
  local src = M.source_dir()
  for _, name in ipairs({ 'highlights', 'folds', 'indents', 'locals' }) do
    local files = vim.api.nvim_get_runtime_file('queries/coplan/' .. name .. '.scm', false)
    local f = files[1] and io.open(files[1], 'r')
    local head = f and f:read(64) or ''
    if f then
      f:close()
    end
    if head:match('^%.%./') and src then
      local q = io.open(src .. '/queries/' .. name .. '.scm', 'r')
      if q then
        vim.treesitter.query.set('coplan', name, q:read('*a'))
        q:close()
      end
    end
  end
end

--- Makes the language available; `cb(ok, msg)` runs once it is (possibly
--- after a build). With `install = false` it never compiles.
function M.ensure(cb, install)
  cb = cb or function() end
  if M.loaded() then
    cb(true)
    return
  end
  local path = M.find()
  local may_build = install ~= false and config.options.auto_install_parser and M.compiler()
    and M.source_dir()
  if path and not (may_build and stale(path)) then
    local ok, err = register(path)
    if ok then
      check_queries()
    end
    cb(ok, err)
    return
  end
  if not may_build then
    cb(false, 'no coplan parser; run :CoplanInstallParser')
    return
  end
  M.build(function(ok, msg)
    if not ok then
      cb(false, msg)
      return
    end
    local rok, err = register(msg)
    if rok then
      check_queries()
    end
    cb(rok, err)
  end)
end

--- Starts highlighting (and folding) in every window of `buf`.
function M.start(buf)
  if not vim.api.nvim_buf_is_valid(buf) or vim.bo[buf].filetype ~= 'coplan' then
    return false
  end
  if vim.treesitter.highlighter.active[buf] then
    return true
  end
  local ok = pcall(vim.treesitter.start, buf, 'coplan')
  if ok and config.options.folding then
    for _, win in ipairs(vim.fn.win_findbuf(buf)) do
      vim.api.nvim_win_call(win, function()
        vim.opt_local.foldmethod = 'expr'
        vim.opt_local.foldexpr = 'v:lua.vim.treesitter.foldexpr()'
        vim.opt_local.foldlevel = 99
      end)
    end
  end
  return ok
end

local auto_failed = false -- an automatic build failed: not again this session

--- Called from the ftplugin: start tree-sitter as soon as the parser is there.
function M.attach(buf)
  M.ensure(function(ok, msg)
    if ok then
      M.start(buf)
    elseif not auto_failed and config.options.auto_install_parser and M.compiler() and M.source_dir() then
      auto_failed = true
      vim.notify('coplan: no tree-sitter parser: ' .. tostring(msg), vim.log.levels.WARN)
    end
  end, not auto_failed)
end

--- :CoplanInstallParser — always compiles.
function M.install()
  M.build(function(ok, msg)
    if not ok then
      vim.notify('coplan: building the parser failed: ' .. tostring(msg), vim.log.levels.ERROR)
      return
    end
    if M.loaded() then
      vim.notify('coplan: parser rebuilt at ' .. msg .. '; restart Nvim to load it')
      return
    end
    local rok, err = register(msg)
    if not rok then
      vim.notify('coplan: ' .. tostring(err), vim.log.levels.ERROR)
      return
    end
    check_queries()
    vim.notify('coplan: parser installed at ' .. msg)
    for _, buf in ipairs(vim.api.nvim_list_bufs()) do
      if vim.api.nvim_buf_is_loaded(buf) and vim.bo[buf].filetype == 'coplan' then
        M.start(buf)
      end
    end
  end)
end

return M
