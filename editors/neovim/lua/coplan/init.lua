-- coplan for Neovim: the language server (coplan-lsp), tree-sitter, commands.
local config = require('coplan.config')

local M = {}

local uv = vim.uv or vim.loop
local has_011 = vim.fn.has('nvim-0.11') == 1

local function notify(msg, level)
  vim.notify('coplan: ' .. msg, level or vim.log.levels.INFO)
end

-- Client methods: `client:request()` on 0.11, `client.request()` on 0.10.
local function request(client, method, params, handler, bufnr)
  if has_011 then
    return client:request(method, params, handler, bufnr)
  end
  return client.request(method, params, handler, bufnr)
end

local function executable(path)
  return type(path) == 'string' and path ~= '' and vim.fn.executable(path) == 1
end

local function cargo_bin(name)
  return vim.fs.joinpath(vim.fn.expand('~'), '.cargo', 'bin', name)
end

--- The server command: opts.cmd, else coplan-lsp on PATH, else `coplanc lsp`,
--- else ~/.cargo/bin/coplan-lsp. Returns nil and a message when none exists.
function M.find_server(opts)
  opts = opts or config.options
  if opts.cmd then
    local cmd = type(opts.cmd) == 'string' and { opts.cmd } or opts.cmd
    if not executable(cmd[1]) then
      return nil, ('cmd %q is not executable'):format(cmd[1])
    end
    return cmd
  end
  if executable('coplan-lsp') then
    return { vim.fn.exepath('coplan-lsp') }
  end
  if executable('coplanc') then
    return { vim.fn.exepath('coplanc'), 'lsp' }
  end
  local home = cargo_bin('coplan-lsp')
  if executable(home) then
    return { home }
  end
  return nil,
    'no language server found: install coplan-lsp (cargo install --path crates/coplan-lsp), '
      .. 'put coplan-lsp or coplanc on PATH, or pass cmd to require("coplan").setup()'
end

--- coplanc for the CLI commands: opts.coplanc, next to the server binary, on
--- PATH, in ~/.cargo/bin.
function M.find_coplanc()
  local o = config.options
  if o.coplanc then
    return executable(o.coplanc) and o.coplanc or nil
  end
  local server = M.find_server()
  if server then
    local bin = vim.fn.fnamemodify(server[1], ':t')
    if bin:match('^coplanc') then
      return server[1]
    end
    local sibling = vim.fs.joinpath(vim.fn.fnamemodify(server[1], ':p:h'), 'coplanc')
    if executable(sibling) then
      return sibling
    end
  end
  if executable('coplanc') then
    return vim.fn.exepath('coplanc')
  end
  if executable(cargo_bin('coplanc')) then
    return cargo_bin('coplanc')
  end
  return nil
end

--- The coplan client attached to `buf` (default: current buffer).
function M.client(buf)
  buf = (buf == nil or buf == 0) and vim.api.nvim_get_current_buf() or buf
  return vim.lsp.get_clients({ bufnr = buf, name = 'coplan' })[1]
end

local function buf_of_uri(uri)
  if type(uri) ~= 'string' then
    return nil
  end
  local ok, fname = pcall(vim.uri_to_fname, uri)
  if not ok then
    return nil
  end
  local b = vim.fn.bufnr(fname)
  return b > 0 and b or nil
end

-- ------------------------------------------------------------- code lenses

function M.refresh_lenses(buf)
  if not config.options.codelens then
    return
  end
  if buf and not vim.api.nvim_buf_is_valid(buf) then
    return
  end
  local cl = vim.lsp.codelens
  if cl.refresh then
    cl.refresh(buf and { bufnr = buf } or nil)
  elseif cl.enable then
    cl.enable(true, buf and { bufnr = buf } or nil)
  end
end

-- ------------------------------------------------------------ plan status

-- Clients that sent coplan/planStatus (else $/progress is the only source).
local plan_status_clients = {}

local function set_plan(buf, status)
  if not (buf and vim.api.nvim_buf_is_valid(buf)) then
    return
  end
  vim.b[buf].coplan_plan = status
  vim.api.nvim_exec_autocmds('User', { pattern = 'CoplanPlanStatus', modeline = false, data = status })
  vim.cmd.redrawstatus({ bang = true })
end

local function announce(status, buf)
  if not config.options.notify_plan or status.state ~= 'done' then
    return
  end
  local file = type(status.uri) == 'string' and vim.uri_to_fname(status.uri)
    or (buf and vim.api.nvim_buf_get_name(buf)) or ''
  notify(vim.fn.fnamemodify(file, ':t') .. ': ' .. (status.summary or ''),
    status.ok == false and vim.log.levels.WARN or nil)
end

--- Handler of the server notification `coplan/planStatus`
--- `{uri, version, state, ok, summary}`.
function M.on_plan_status(_, params, ctx)
  if type(params) ~= 'table' then
    return
  end
  if ctx and ctx.client_id then
    plan_status_clients[ctx.client_id] = true
  end
  local buf = buf_of_uri(params.uri)
  set_plan(buf, params)
  announce(params, buf)
  if params.state ~= 'planning' and buf then
    M.refresh_lenses(buf)
  end
end

-- Planning progress from $/progress, for servers without coplan/planStatus.
local function on_progress(ev)
  local data = ev.data or {}
  local client = data.client_id and vim.lsp.get_client_by_id(data.client_id)
  if not client or client.name ~= 'coplan' or plan_status_clients[client.id] then
    return
  end
  local value = data.params and data.params.value
  if type(value) ~= 'table' then
    return
  end
  if value.kind == 'begin' and type(value.title) == 'string' and value.title:match('^Planning ') then
    -- the title names the file: `Planning stange.coplan`
    local file = value.title:sub(#'Planning ' + 1)
    local buf
    for b in pairs(client.attached_buffers or {}) do
      if vim.fn.fnamemodify(vim.api.nvim_buf_get_name(b), ':t') == file then
        buf = b
      end
    end
    buf = buf or vim.api.nvim_get_current_buf()
    vim.b[buf].coplan_plan_token = data.params.token
    set_plan(buf, { state = 'planning', summary = value.title })
  elseif value.kind == 'end' then
    for _, b in ipairs(vim.api.nvim_list_bufs()) do
      if vim.api.nvim_buf_is_loaded(b) and vim.b[b].coplan_plan_token == data.params.token then
        vim.b[b].coplan_plan_token = nil
        local msg = value.message or ''
        local status = { state = 'done', ok = msg:match('^planned') ~= nil, summary = msg }
        set_plan(b, status)
        announce(status, b)
        M.refresh_lenses(b)
      end
    end
  end
end

--- A short text for a statusline: the last plan of `buf`, '' without a
--- coplan client.
function M.status(buf)
  buf = (buf == nil or buf == 0) and vim.api.nvim_get_current_buf() or buf
  if not M.client(buf) then
    return ''
  end
  local p = vim.b[buf].coplan_plan
  if type(p) ~= 'table' then
    return 'coplan'
  end
  if p.state == 'planning' then
    return 'coplan: planning…'
  elseif p.state == 'cancelled' then
    return 'coplan: plan cancelled'
  end
  return 'coplan: ' .. (p.summary or '')
end

-- ------------------------------------------------------------------ graph

local function current_uri(buf)
  return vim.uri_from_bufnr(buf)
end

--- Writes `contents` to a temporary file named after `name` with `ext` and
--- opens it with the system's viewer (vim.ui.open); `what` names it in the
--- warning when no viewer opens.
local function open_temp(contents, name, ext, what)
  local path = vim.fn.tempname() .. '-' .. name:gsub('[^%w_-]', '_') .. '.' .. ext
  local f = assert(io.open(path, 'w'))
  f:write(contents)
  f:close()
  local ok, obj, err = pcall(vim.ui.open, path)
  if not ok or (obj == nil and err) then
    notify(what .. ' written to ' .. path .. ' (could not open it: ' .. tostring(ok and err or obj) .. ')',
      vim.log.levels.WARN)
  end
  return path
end

local function open_svg(svg, task)
  return open_temp(svg, task or 'graph', 'svg', 'graph')
end

local function show_dot(dot, task)
  vim.cmd('botright new')
  local b = vim.api.nvim_get_current_buf()
  vim.bo[b].buftype = 'nofile'
  vim.bo[b].bufhidden = 'wipe'
  vim.bo[b].swapfile = false
  pcall(vim.api.nvim_buf_set_name, b, 'coplan://graph/' .. (task or 'graph') .. '.dot')
  vim.api.nvim_buf_set_lines(b, 0, -1, false, vim.split(dot, '\n', { plain = true }))
  vim.bo[b].filetype = 'dot'
  vim.bo[b].modified = false
  return b
end

--- The buffer, client and URI of a page request (`coplan/graph`,
--- `coplan/view`): `opts.bufnr`, the buffer of `opts.uri`, or the current
--- one; nothing, after a message, when no server is attached to it.
local function page_target(opts)
  local buf = opts.bufnr or buf_of_uri(opts.uri) or vim.api.nvim_get_current_buf()
  local client = M.client(buf)
  if not client then
    notify('no coplan language server attached to this buffer', vim.log.levels.ERROR)
    return nil
  end
  return buf, client, opts.uri or current_uri(buf)
end

--- Requests `coplan/graph` for `opts.bufnr` (or `opts.uri`) and shows it:
--- `format = 'svg'` (default) writes the SVG to a temporary file and opens it
--- with vim.ui.open, `'dot'` opens the DOT text in a scratch buffer.
--- `opts.callback(result, path_or_buf)` runs afterwards.
function M.graph(opts)
  opts = opts or {}
  local buf, client, uri = page_target(opts)
  if not buf then
    return
  end
  request(client, 'coplan/graph', { textDocument = { uri = uri } }, function(err, result)
    if err or type(result) ~= 'table' then
      notify('no graph: ' .. (err and err.message or 'the document is not open'), vim.log.levels.ERROR)
      return
    end
    local out
    if opts.format == 'dot' then
      out = show_dot(result.dot or '', result.task)
    else
      out = open_svg(result.svg or '', result.task)
    end
    if opts.callback then
      opts.callback(result, out)
    end
  end, buf)
end

-- ----------------------------------------------------------------- 3D view

--- :CoplanView — requests `coplan/view` for `opts.bufnr` (or `opts.uri`):
--- the 3D page of the task (the cell at START with START and GOAL), written
--- to a temporary .html file and opened in the browser with vim.ui.open.
--- `opts.callback(result, path)` runs afterwards.
function M.view(opts)
  opts = opts or {}
  local buf, client, uri = page_target(opts)
  if not buf then
    return
  end
  request(client, 'coplan/view', { textDocument = { uri = uri } }, function(err, result)
    if err or type(result) ~= 'table' or type(result.html) ~= 'string' then
      notify('no 3D view: ' .. (err and err.message or 'the document is not open'), vim.log.levels.ERROR)
      return
    end
    local name = vim.fn.fnamemodify(vim.uri_to_fname(uri), ':t:r')
    local path = open_temp(result.html, name ~= '' and name or 'task', 'html', '3D view')
    if opts.callback then
      opts.callback(result, path)
    end
  end, buf)
end

-- ------------------------------------------------------------------- plans

local function format_plan(p)
  if type(p) ~= 'table' then
    return 'no plan yet (save the task or run :CoplanPlan)'
  end
  return (p.summary and p.summary ~= '' and p.summary) or (p.state or '?')
end

--- :CoplanPlan — executeCommand `coplan.planNow`: plans the newest version
--- now; `callback(result)` gets `{uri, version, state, ok, summary}`.
function M.plan(opts)
  opts = opts or {}
  local buf = opts.bufnr or vim.api.nvim_get_current_buf()
  local client = M.client(buf)
  if not client then
    notify('no coplan language server attached to this buffer', vim.log.levels.ERROR)
    return
  end
  local uri = current_uri(buf)
  request(client, 'workspace/executeCommand', { command = 'coplan.planNow', arguments = { uri } },
    function(err, result)
      if err then
        notify('planning failed: ' .. tostring(err.message), vim.log.levels.ERROR)
        return
      end
      if type(result) == 'table' then
        if not plan_status_clients[client.id] then
          set_plan(buf, result)
          announce(result, buf)
        end
        M.refresh_lenses(buf)
      end
      if opts.callback then
        opts.callback(result)
      end
    end, buf)
end

--- The version of `buf` the client last sent to the server.
local function buf_version(buf)
  return vim.lsp.util.buf_versions[buf]
end

--- The lens command `coplan.showPlan`, answered here (as VS Code does in its
--- middleware, the server command is not called, so its own message does not
--- appear twice): the last outcome from coplan/planStatus in a notification.
function M.show_plan(uri, buf)
  buf = buf or buf_of_uri(uri) or vim.api.nvim_get_current_buf()
  local p = vim.b[buf].coplan_plan
  if type(p) ~= 'table' then
    notify('not planned yet: save the task or run :CoplanPlan')
    return
  end
  local text = format_plan(p)
  if p.version and p.version ~= vim.NIL and p.version ~= buf_version(buf) then
    text = text .. ' (before the last change)'
  end
  notify(text, p.ok == false and vim.log.levels.WARN or nil)
end

-- ------------------------------------------------------------ CLI commands

local severity_types = { error = 'E', warning = 'W', info = 'I', information = 'I', hint = 'N', note = 'N' }

local function file_of(buf)
  local name = vim.api.nvim_buf_get_name(buf)
  if name == '' then
    notify('the buffer has no file', vim.log.levels.ERROR)
    return nil
  end
  if vim.bo[buf].modified then
    notify('the buffer has unsaved changes; coplanc reads the file on disk', vim.log.levels.WARN)
  end
  return vim.fn.fnamemodify(name, ':p')
end

--- Quickfix items from `coplanc check --format json` output.
function M.check_items(json)
  local ok, data = pcall(vim.json.decode, json)
  if not ok or type(data) ~= 'table' then
    return nil
  end
  local items = {}
  for _, file in ipairs(data.files or {}) do
    for _, d in ipairs(file.diagnostics or {}) do
      local r = d.range or {}
      local text = ('[%s] %s'):format(d.code or '?', d.message or '')
      for _, h in ipairs(d.help or {}) do
        text = text .. ' (help: ' .. h .. ')'
      end
      table.insert(items, {
        filename = file.path,
        lnum = r.start and r.start.line or 1,
        col = r.start and r.start.column or 1,
        end_lnum = r['end'] and r['end'].line or nil,
        end_col = r['end'] and r['end'].column or nil,
        type = severity_types[d.severity] or 'E',
        nr = tonumber((d.code or ''):match('%d+')),
        text = text,
        user_data = { code = d.code },
      })
    end
  end
  return items, data.summary
end

--- Quickfix items from coplanc's human output (`file:line:col: severity[CODE]: message`).
function M.human_items(text)
  local items = {}
  for line in vim.gsplit(text or '', '\n', { plain = true }) do
    local f, l, c, sev, code, msg = line:match('^(.-):(%d+):(%d+): (%a+)%[(CP%d+)%]: (.*)$')
    if f then
      table.insert(items, {
        filename = f, lnum = tonumber(l), col = tonumber(c),
        type = severity_types[sev] or 'E', text = ('[%s] %s'):format(code, msg),
      })
    end
  end
  return items
end

--- The task file of the buffer in `opts` and the `coplanc` to run on it
--- (nil, with a notification when `coplanc` is missing).
local function task_and_coplanc(opts)
  local file = file_of(opts.bufnr or vim.api.nvim_get_current_buf())
  local coplanc = M.find_coplanc()
  if not coplanc then
    notify('coplanc not found (set coplanc in setup())', vim.log.levels.ERROR)
  end
  if file and coplanc then
    return file, coplanc
  end
end

--- :CoplanCheck — `coplanc check --format json <file>` into the quickfix list.
function M.check(opts)
  opts = opts or {}
  local file, coplanc = task_and_coplanc(opts)
  if not file then
    return
  end
  vim.system({ coplanc, '--color', 'never', 'check', '--format', 'json', file }, { text = true },
    vim.schedule_wrap(function(res)
      local items, summary = M.check_items(res.stdout or '')
      if not items then
        notify('coplanc check failed: ' .. (res.stderr or ''), vim.log.levels.ERROR)
        return
      end
      vim.fn.setqflist({}, ' ', { title = 'coplanc check ' .. vim.fn.fnamemodify(file, ':t'), items = items })
      if summary then
        notify(('check: %d error(s), %d warning(s), %d info'):format(summary.errors or 0,
          summary.warnings or 0, summary.infos or 0),
          (summary.errors or 0) > 0 and vim.log.levels.WARN or nil)
      end
      if #items > 0 and opts.open ~= false then
        vim.cmd('botright copen')
      end
      if opts.callback then
        opts.callback(items, res)
      end
    end))
end

--- :CoplanBuild [dir] — `coplanc build <file> -o <dir>` (default: the task's
--- directory); diagnostics into the quickfix list, the result as a notification.
function M.build(opts)
  opts = opts or {}
  local file, coplanc = task_and_coplanc(opts)
  if not file then
    return
  end
  local dir = (opts.dir and opts.dir ~= '') and vim.fn.fnamemodify(vim.fn.expand(opts.dir), ':p')
    or vim.fn.fnamemodify(file, ':h')
  local cmd = { coplanc, '--color', 'never', 'build', file, '-o', dir }
  local seed = config.options.settings and config.options.settings.planSeed
  if seed then
    vim.list_extend(cmd, { '--seed', tostring(seed) })
  end
  notify('building ' .. vim.fn.fnamemodify(file, ':t') .. ' …')
  vim.system(cmd, { text = true }, vim.schedule_wrap(function(res)
    local out = (res.stdout or '') .. (res.stderr or '')
    local items = M.human_items(out)
    vim.fn.setqflist({}, ' ', { title = 'coplanc build ' .. vim.fn.fnamemodify(file, ':t'), items = items })
    if res.code == 0 then
      notify(vim.trim(res.stdout or 'built'))
    else
      notify('build failed:\n' .. vim.trim(out), vim.log.levels.ERROR)
      if #items > 0 and opts.open ~= false then
        vim.cmd('botright copen')
      end
    end
    if opts.callback then
      opts.callback(res, items)
    end
  end))
end

-- ------------------------------------------------------------- LSP setup

-- Client-side implementations of the code lens commands (vim.lsp.codelens.run()).
vim.lsp.commands['coplan.showGraph'] = function(command, ctx)
  M.graph({ uri = command.arguments and command.arguments[1], bufnr = ctx and ctx.bufnr })
end
vim.lsp.commands['coplan.showPlan'] = function(command, ctx)
  M.show_plan(command.arguments and command.arguments[1], ctx and ctx.bufnr)
end

local function on_attach(client, buf)
  M.refresh_lenses(buf)
  if config.options.on_attach then
    config.options.on_attach(client, buf)
  end
end

local function lsp_config(cmd)
  local o = config.options
  local capabilities = vim.lsp.protocol.make_client_capabilities()
  capabilities.window = capabilities.window or {}
  capabilities.window.workDoneProgress = true
  capabilities.workspace = capabilities.workspace or {}
  capabilities.workspace.codeLens = { refreshSupport = true }
  if o.capabilities then
    capabilities = vim.tbl_deep_extend('force', capabilities, o.capabilities)
  end
  local settings = {}
  for k, v in pairs(o.settings or {}) do
    settings[k] = v
  end
  return {
    name = 'coplan',
    cmd = cmd,
    filetypes = { 'coplan' },
    root_markers = o.root_markers,
    init_options = next(settings) and settings or vim.empty_dict(),
    capabilities = capabilities,
    handlers = {
      ['coplan/planStatus'] = M.on_plan_status,
      ['workspace/codeLens/refresh'] = function(_, _, ctx)
        local client = vim.lsp.get_client_by_id(ctx.client_id)
        for buf in pairs(client and client.attached_buffers or {}) do
          M.refresh_lenses(buf)
        end
        return vim.NIL
      end,
    },
    on_attach = on_attach,
  }
end

local augroup = vim.api.nvim_create_augroup('coplan', { clear = true })

--- Configures and enables the language server for `coplan` buffers.
function M.setup(opts)
  config.set(opts)
  vim.api.nvim_clear_autocmds({ group = augroup })

  vim.api.nvim_create_autocmd('LspProgress', { group = augroup, callback = on_progress })
  vim.api.nvim_create_autocmd({ 'BufWritePost', 'InsertLeave', 'BufEnter' }, {
    group = augroup,
    pattern = '*.coplan',
    callback = function(ev)
      if M.client(ev.buf) then
        M.refresh_lenses(ev.buf)
      end
    end,
  })

  local cmd, err = M.find_server()
  if not cmd then
    notify(err, vim.log.levels.ERROR)
    return false
  end
  local cfg = lsp_config(cmd)

  if vim.lsp.config and vim.lsp.enable then
    vim.lsp.config('coplan', cfg)
    vim.lsp.enable('coplan')
  else
    -- Nvim 0.10: start (or reuse) the client from the FileType event.
    local function start(buf)
      if vim.bo[buf].buftype ~= '' then
        return -- only buffers of files, as vim.lsp.enable() does
      end
      local name = vim.api.nvim_buf_get_name(buf)
      local root = vim.fs.root(buf, cfg.root_markers)
        or (name ~= '' and vim.fn.fnamemodify(name, ':p:h')) or uv.cwd()
      local c = vim.deepcopy(cfg)
      c.root_markers, c.filetypes = nil, nil
      c.root_dir = root
      c.on_attach = cfg.on_attach
      c.handlers = cfg.handlers
      vim.lsp.start(c, { bufnr = buf })
    end
    vim.api.nvim_create_autocmd('FileType', {
      group = augroup,
      pattern = 'coplan',
      callback = function(ev)
        start(ev.buf)
      end,
    })
    for _, buf in ipairs(vim.api.nvim_list_bufs()) do
      if vim.api.nvim_buf_is_loaded(buf) and vim.bo[buf].filetype == 'coplan' then
        start(buf)
      end
    end
  end
  return true
end

return M
