-- Headless acceptance test of the plugin (run by test/run.sh through
-- test/init.lua). Every check waits for an event with a timeout and fails
-- with a message; the last line is "N passed, N failed".
local uv = vim.uv or vim.loop

local root = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h:h:h:h')
local lsp_bin = vim.env.COPLAN_LSP or (root .. '/target/debug/coplan-lsp')
local coplanc = vim.env.COPLANC or (root .. '/target/debug/coplanc')
local dir = vim.env.COPLAN_TEST_DIR or vim.fn.tempname()
vim.fn.mkdir(dir, 'p')

local passed, failed = 0, 0

local function out(s)
  io.stdout:write(s .. '\n')
  io.stdout:flush()
end

--- Runs one check: `fn` raises (error/assert) on failure.
local function check(name, fn)
  local t0 = uv.hrtime()
  local ok, err = xpcall(fn, debug.traceback)
  local ms = (uv.hrtime() - t0) / 1e6
  if ok then
    passed = passed + 1
    out(('ok     %-62s %6.0f ms'):format(name, ms))
  else
    failed = failed + 1
    out(('FAILED %s (%.0f ms)\n  %s'):format(name, ms, tostring(err):gsub('\n', '\n  ')))
  end
end

--- Waits until `cond()` is truthy; fails with `what` after `timeout_ms`.
local function wait_for(timeout_ms, what, cond)
  local value
  local ok = vim.wait(timeout_ms, function()
    value = cond()
    return value
  end, 20)
  if not ok then
    error(('timed out after %d ms waiting for %s'):format(timeout_ms, what), 2)
  end
  return value
end

local function copy(src, dst)
  assert(uv.fs_copyfile(src, dst), 'cannot copy ' .. src)
  return dst
end

local function lines_of(buf)
  return vim.api.nvim_buf_get_lines(buf, 0, -1, false)
end

--- 0-based row and byte column of the first match of `pat` (a Lua pattern
--- whose first capture is the word) in `buf`.
local function find(buf, pat)
  for i, line in ipairs(lines_of(buf)) do
    local s = line:find(pat)
    if s then
      local word = line:match(pat)
      local col = line:find(word, s, true)
      return i - 1, col - 1
    end
  end
  error('pattern not found: ' .. pat)
end

local function sync_request(buf, method, params, timeout_ms)
  local res, err = vim.lsp.buf_request_sync(buf, method, params, timeout_ms or 10000)
  assert(res, method .. ': no answer (' .. tostring(err) .. ')')
  for _, r in pairs(res) do
    assert(not r.err, method .. ' error: ' .. vim.inspect(r.err))
    return r.result
  end
  error(method .. ': no client answered')
end

local function cli_diagnostics(file)
  local res = vim.system({ coplanc, '--color', 'never', 'check', '--format', 'json', file }, { text = true }):wait(60000)
  local data = vim.json.decode(res.stdout)
  local list = {}
  for _, d in ipairs(data.files[1].diagnostics) do
    table.insert(list, ('%s@%d'):format(d.code, d.range.start.line))
  end
  table.sort(list)
  return list
end

local function lsp_diagnostics(buf)
  local list = {}
  for _, d in ipairs(vim.diagnostic.get(buf)) do
    table.insert(list, ('%s@%d'):format(tostring(d.code), d.lnum + 1))
  end
  table.sort(list)
  return list
end

local coplan = require('coplan')

-- Notifications are recorded (and printed on their own lines).
local notes = {}
vim.notify = function(msg, level)
  table.insert(notes, { msg = msg, level = level })
  out('       notify: ' .. tostring(msg):gsub('\n', '\n               '))
end
vim.o.showmode = false

-- vim.ui.open is replaced so that no viewer starts; the paths are recorded.
local opened = {}
vim.ui.open = function(path)
  table.insert(opened, path)
  return { wait = function() end }
end

out(('coplan Neovim plugin test: %s, server %s'):format(tostring(vim.version()), lsp_bin))

-- ------------------------------------------------------- server discovery

check('server discovery: cmd, PATH (coplan-lsp, coplanc lsp), ~/.cargo/bin, none', function()
  local saved_path, saved_home = vim.env.PATH, vim.env.HOME
  local function bin(d, name)
    vim.fn.mkdir(d, 'p')
    local p = d .. '/' .. name
    vim.fn.writefile({ '#!/bin/sh' }, p)
    uv.fs_chmod(p, 493) -- 0755
    return p
  end
  local ok, err = pcall(function()
    local a, b, home = dir .. '/path-a', dir .. '/path-b', dir .. '/home'
    local lsp_a = bin(a, 'coplan-lsp')
    bin(a, 'coplanc')
    local c_b = bin(b, 'coplanc')
    vim.fn.mkdir(home, 'p')
    vim.env.HOME = home
    vim.env.PATH = a .. ':' .. b
    assert(vim.deep_equal(coplan.find_server({}), { lsp_a }), 'coplan-lsp on PATH not preferred')
    assert(vim.deep_equal(coplan.find_server({ cmd = c_b }), { c_b }), 'opts.cmd ignored')
    vim.env.PATH = b
    assert(vim.deep_equal(coplan.find_server({}), { c_b, 'lsp' }), '`coplanc lsp` not found')
    vim.env.PATH = dir .. '/nothing'
    local none, msg = coplan.find_server({})
    assert(none == nil and msg:match('no language server'), 'expected a clear error, got ' .. vim.inspect(none))
    local cargo = bin(home .. '/.cargo/bin', 'coplan-lsp')
    assert(vim.deep_equal(coplan.find_server({}), { cargo }), '~/.cargo/bin/coplan-lsp not found')
    -- setup() reports a missing server with vim.notify (ERROR)
    local mark = #notes
    vim.fn.delete(cargo)
    local started = coplan.setup({})
    assert(started == false, 'setup() without a server should return false')
    local n = notes[mark + 1]
    assert(#notes == mark + 1 and n.level == vim.log.levels.ERROR and n.msg:match('no language server'),
      'no clear error notification: ' .. vim.inspect(n))
  end)
  vim.env.PATH, vim.env.HOME = saved_path, saved_home
  assert(ok, err)
end)

assert(coplan.setup({
  cmd = { lsp_bin },
  coplanc = coplanc,
  settings = { planOnSave = true, planTimeBudgetMs = 60000, planSeed = 0 },
}), 'setup() failed')

-- ------------------------------------------------------------ broken task

local broken = copy(root .. '/tasks/invalid/relation_not_an_edge.coplan', dir .. '/relation_not_an_edge.coplan')
-- the file's own annotation: `# expect: CP1003 @ 18`
local expect_code, expect_line = vim.fn.readfile(broken, '', 3)[2]:match('^# expect: (CP%d+) @ (%d+)$')
assert(expect_code, 'no `# expect:` line in ' .. broken)
local expected_diag = ('%s@%s'):format(expect_code, expect_line)
vim.cmd.edit(vim.fn.fnameescape(broken))
local bbuf = vim.api.nvim_get_current_buf()

check('1. filetype and ftplugin options', function()
  assert(vim.bo[bbuf].filetype == 'coplan', 'filetype is ' .. vim.inspect(vim.bo[bbuf].filetype))
  assert(vim.bo[bbuf].commentstring == '# %s', 'commentstring ' .. vim.bo[bbuf].commentstring)
  assert(vim.bo[bbuf].comments == ':#', 'comments ' .. vim.bo[bbuf].comments)
  for _, o in ipairs({ 'shiftwidth', 'tabstop', 'softtabstop' }) do
    assert(vim.bo[bbuf][o] == 2, o .. ' = ' .. vim.bo[bbuf][o])
  end
  assert(vim.bo[bbuf].expandtab, 'expandtab off')
  assert(vim.bo[bbuf].indentexpr:match('coplan'), 'indentexpr ' .. vim.bo[bbuf].indentexpr)
end)

check('   the server attaches (vim.lsp.config/enable)', function()
  local client = wait_for(20000, 'the coplan client to attach', function()
    return coplan.client(bbuf)
  end)
  wait_for(20000, 'the server to initialize', function()
    return client.initialized
  end)
  assert(client.config.init_options.planTimeBudgetMs == 60000, 'settings not sent as init_options')
end)

check('2. diagnostics with their codes (= coplanc check --format json)', function()
  local expected = cli_diagnostics(broken)
  assert(vim.list_contains(expected, expected_diag), 'coplanc check: ' .. vim.inspect(expected))
  local got
  local ok = pcall(wait_for, 20000, 'diagnostics', function()
    got = lsp_diagnostics(bbuf)
    return vim.deep_equal(got, expected)
  end)
  assert(ok, ('diagnostics differ from coplanc check:\n  lsp: %s\n  cli: %s'):format(vim.inspect(got),
    vim.inspect(expected)))
  local d = vim.tbl_filter(function(x)
    return x.code == expect_code
  end, vim.diagnostic.get(bbuf))[1]
  assert(d.severity == vim.diagnostic.severity.ERROR, expect_code .. ' severity ' .. tostring(d.severity))
end)

check('3. hover answers with markdown', function()
  local row, col = find(bbuf, 'OBJECT%s+(Glasplatte)')
  local r = sync_request(bbuf, 'textDocument/hover', {
    textDocument = { uri = vim.uri_from_bufnr(bbuf) },
    position = { line = row, character = col + 2 },
  })
  assert(type(r) == 'table' and r.contents, 'no hover: ' .. vim.inspect(r))
  local text = type(r.contents) == 'string' and r.contents or r.contents.value or ''
  if r.contents.kind then
    assert(r.contents.kind == 'markdown', 'hover kind ' .. r.contents.kind)
  end
  assert(text:match('Glasplatte'), 'hover does not name the frame: ' .. text)
end)

check('3. definition goes to the GRAPH edge', function()
  local row, col = find(bbuf, '^%s*(Transport)%s*:%s*$')
  local expected_row = find(bbuf, '^%s*(Transport)%s*:%s*Glasplatte')
  local r = sync_request(bbuf, 'textDocument/definition', {
    textDocument = { uri = vim.uri_from_bufnr(bbuf) },
    position = { line = row, character = col + 1 },
  })
  assert(r and r ~= vim.NIL, 'no definition')
  local loc = r.uri and r or r[1]
  assert(loc, 'empty definition: ' .. vim.inspect(r))
  local range = loc.range or loc.targetSelectionRange
  local uri = loc.uri or loc.targetUri
  assert(uri == vim.uri_from_bufnr(bbuf), 'definition in another file: ' .. tostring(uri))
  assert(range.start.line == expected_row,
    ('definition on line %d, expected %d'):format(range.start.line + 1, expected_row + 1))
end)

check('4. tree-sitter: parser built by the plugin, highlighter attached, queries load', function()
  wait_for(120000, 'the tree-sitter highlighter (parser build)', function()
    return vim.treesitter.highlighter.active[bbuf]
  end)
  local ts = require('coplan.treesitter')
  out('       parser: ' .. tostring(ts.find()))
  for _, q in ipairs({ 'highlights', 'folds', 'indents', 'locals' }) do
    assert(vim.treesitter.query.get('coplan', q), 'query ' .. q .. ' does not load')
  end
  local row, col = find(bbuf, '^(TASK)')
  local caps = vim.tbl_map(function(c)
    return c.capture
  end, vim.treesitter.get_captures_at_pos(bbuf, row, col))
  assert(vim.list_contains(caps, 'keyword.directive'), 'TASK captured as ' .. vim.inspect(caps))
  assert(vim.wo.foldmethod == 'expr' and vim.wo.foldexpr:match('treesitter'), 'folding not from tree-sitter')
  local srow = find(bbuf, '^(RELATIONS):')
  assert(vim.fn.foldlevel(srow + 2) >= 1, 'no fold inside RELATIONS')
end)

check(':CoplanInstallParser rebuilds the parser', function()
  local path = require('coplan.treesitter').find()
  local before = uv.fs_stat(path)
  local mark = #notes
  vim.cmd('CoplanInstallParser')
  local n = wait_for(120000, 'the notification of :CoplanInstallParser', function()
    return notes[mark + 1]
  end)
  assert(n.msg:match('parser rebuilt at ' .. vim.pesc(path)), 'said ' .. n.msg)
  local after = uv.fs_stat(path)
  assert(after.ino ~= before.ino or after.mtime.nsec ~= before.mtime.nsec, 'the parser file was not replaced')
end)

check('5. gcc comments a line with #, and again uncomments it', function()
  local row = find(bbuf, '^%s*(Ablage)')
  local before = lines_of(bbuf)[row + 1]
  vim.api.nvim_win_set_cursor(0, { row + 1, 0 })
  vim.cmd.normal('gcc')
  local after = lines_of(bbuf)[row + 1]
  assert(after == '  # ' .. vim.trim(before), 'gcc gave ' .. vim.inspect(after))
  vim.cmd.normal('gcc')
  assert(lines_of(bbuf)[row + 1] == before, 'second gcc gave ' .. vim.inspect(lines_of(bbuf)[row + 1]))
end)

check(':CoplanCheck fills the quickfix list from coplanc check --format json', function()
  vim.fn.setqflist({}, 'r', { title = '', items = {} })
  vim.cmd('CoplanCheck')
  local items = wait_for(60000, 'the quickfix list', function()
    local qf = vim.fn.getqflist({ title = 1, items = 1 })
    return qf.title:match('^coplanc check') and qf.items
  end)
  local hit = vim.tbl_filter(function(it)
    return it.text:match(expect_code) and it.lnum == tonumber(expect_line) and it.type == 'E'
  end, items)
  assert(#hit == 1, ('no %s at line %s: %s'):format(expect_code, expect_line, vim.inspect(items)))
  vim.cmd('cclose')
end)

-- ---------------------------------------------------------- plannable task

local stange = copy(root .. '/tasks/stange.coplan', dir .. '/stange.coplan')
vim.cmd.edit(vim.fn.fnameescape(stange))
local sbuf = vim.api.nvim_get_current_buf()
local sclient

check('   stange: attached, checked clean', function()
  sclient = wait_for(20000, 'the client on stange.coplan', function()
    return coplan.client(sbuf)
  end)
  local expected = cli_diagnostics(stange)
  assert(#expected > 0, 'coplanc check reports nothing for stange (closed chains expected)')
  wait_for(20000, 'the diagnostics of coplanc check ' .. vim.inspect(expected), function()
    return vim.deep_equal(lsp_diagnostics(sbuf), expected)
  end)
  assert(#vim.diagnostic.get(sbuf, { severity = { min = vim.diagnostic.severity.WARN } }) == 0,
    'stange has errors or warnings')
end)

local cmds = sclient and sclient.server_capabilities.executeCommandProvider
cmds = type(cmds) == 'table' and cmds.commands or {}
out('       server commands: ' .. vim.inspect(cmds))

check('   the server offers coplan.showGraph, coplan.showPlan, coplan.planNow', function()
  for _, c in ipairs({ 'coplan.showGraph', 'coplan.showPlan', 'coplan.planNow' }) do
    assert(vim.list_contains(cmds, c), 'executeCommandProvider lacks ' .. c)
  end
end)

check('6. :write plans: $/progress begin/end, CP5100, lens, status', function()
  local events = {}
  local au = vim.api.nvim_create_autocmd('LspProgress', {
    callback = function(ev)
      local v = ev.data and ev.data.params and ev.data.params.value
      if ev.data.client_id == sclient.id and type(v) == 'table' then
        table.insert(events, { kind = v.kind, title = v.title, message = v.message })
      end
    end,
  })
  local statuses = {}
  local au2 = vim.api.nvim_create_autocmd('User', {
    pattern = 'CoplanPlanStatus',
    callback = function(ev)
      table.insert(statuses, ev.data)
    end,
  })
  vim.cmd('silent write')
  local ok, err = pcall(function()
    wait_for(60000, '$/progress end', function()
      return #vim.tbl_filter(function(e)
        return e.kind == 'end'
      end, events) > 0
    end)
    assert(events[1].kind == 'begin' and events[1].title == 'Planning stange.coplan',
      'first progress event: ' .. vim.inspect(events[1]))
    local last = events[#events]
    assert(last.kind == 'end' and (last.message or ''):match('^planned in'), 'outcome: ' .. vim.inspect(last))
    out('       progress: ' .. last.message)
    local info = wait_for(20000, 'the CP5100 information diagnostic', function()
      return vim.tbl_filter(function(d)
        return d.code == 'CP5100'
      end, vim.diagnostic.get(sbuf))[1]
    end)
    assert(info.severity == vim.diagnostic.severity.INFO, 'CP5100 severity ' .. info.severity)
    -- the plan outcome reached the buffer and the statusline
    local p = wait_for(20000, 'vim.b.coplan_plan = done', function()
      local s = vim.b[sbuf].coplan_plan
      return type(s) == 'table' and s.state == 'done' and s
    end)
    assert(p.ok == true and p.summary:match('planned'), 'vim.b.coplan_plan ' .. vim.inspect(p))
    assert(coplan.status(sbuf):match('^coplan: .*planned'), 'status() ' .. coplan.status(sbuf))
    assert(#statuses >= 1, 'no User CoplanPlanStatus event')
    -- the plan lens after the refresh
    wait_for(20000, 'the coplan.showPlan code lens', function()
      for _, l in ipairs(vim.lsp.codelens.get(sbuf)) do
        if l.command and l.command.command == 'coplan.showPlan' then
          return true
        end
      end
    end)
  end)
  vim.api.nvim_del_autocmd(au)
  vim.api.nvim_del_autocmd(au2)
  assert(ok, err)
end)

check('6. coplan/planStatus (planning, done) and :CoplanPlan (coplan.planNow)', function()
  local seen = {}
  local au = vim.api.nvim_create_autocmd('User', {
    pattern = 'CoplanPlanStatus',
    callback = function(ev)
      table.insert(seen, ev.data.state)
    end,
  })
  vim.b[sbuf].coplan_plan = nil
  vim.cmd('CoplanPlan')
  local ok, err = pcall(wait_for, 60000, 'coplan/planStatus done after :CoplanPlan', function()
    return vim.list_contains(seen, 'done')
  end)
  vim.api.nvim_del_autocmd(au)
  assert(ok, err)
  assert(seen[1] == 'planning', 'states ' .. vim.inspect(seen))
  local p = vim.b[sbuf].coplan_plan
  assert(p.ok == true and p.uri == vim.uri_from_bufnr(sbuf), 'planStatus ' .. vim.inspect(p))
end)

check('7. :CoplanGraph opens the SVG, :CoplanGraph dot the DOT text', function()
  opened = {}
  vim.cmd('CoplanGraph')
  local path = wait_for(20000, 'vim.ui.open', function()
    return opened[1]
  end)
  local f = assert(io.open(path, 'r'), 'no file ' .. path)
  local svg = f:read('*a')
  f:close()
  assert(svg:match('^%s*<svg') or svg:match('^%s*<%?xml'), 'not an SVG: ' .. svg:sub(1, 80))
  assert(svg:match('Stange'), 'the SVG does not show the task')
  vim.cmd('CoplanGraph dot')
  local dbuf = wait_for(20000, 'the DOT buffer', function()
    local b = vim.api.nvim_get_current_buf()
    return b ~= sbuf and vim.bo[b].filetype == 'dot' and b
  end)
  assert(lines_of(dbuf)[1]:match('^digraph'), 'DOT starts with ' .. lines_of(dbuf)[1])
  vim.cmd('close')
  assert(vim.api.nvim_get_current_buf() == sbuf, 'not back in the task')
end)

check('7. :CoplanView writes the 3D page and opens it', function()
  opened = {}
  vim.cmd('CoplanView')
  local path = wait_for(30000, 'vim.ui.open of the page', function()
    return opened[1]
  end)
  assert(path:match('%.html$'), 'not an .html file: ' .. path)
  local f = assert(io.open(path, 'r'), 'no file ' .. path)
  local page = f:read('*a')
  f:close()
  assert(page:match('^<!DOCTYPE html>'), 'not a page: ' .. page:sub(1, 80))
  assert(page:find('id="coplan-view-data"', 1, true), 'the page has no view data')
  assert(page:find('"kind":"task"', 1, true), 'not the task page')
end)

check('7. the code lens above GRAPH: runs coplan.showGraph client-side', function()
  local row = find(sbuf, '^(GRAPH):')
  wait_for(20000, 'the closed-chain lens', function()
    for _, l in ipairs(vim.lsp.codelens.get(sbuf)) do
      if l.range.start.line == row and l.command and l.command.command == 'coplan.showGraph' then
        return true
      end
    end
  end)
  opened = {}
  vim.api.nvim_win_set_cursor(0, { row + 1, 0 })
  vim.lsp.codelens.run()
  local path = wait_for(20000, 'vim.ui.open from the lens', function()
    return opened[1]
  end)
  assert(vim.fn.readfile(path, '', 1)[1]:match('<'), 'lens graph file is empty')
end)

check('   the plan lens runs coplan.showPlan client-side (the outcome, and whether it is stale)', function()
  local row
  for _, l in ipairs(vim.lsp.codelens.get(sbuf)) do
    if l.command and l.command.command == 'coplan.showPlan' then
      row = l.range.start.line
    end
  end
  assert(row, 'no plan lens')
  local mark = #notes
  vim.api.nvim_win_set_cursor(0, { row + 1, 0 })
  vim.lsp.codelens.run()
  local n = wait_for(20000, 'the showPlan notification', function()
    return notes[mark + 1]
  end)
  assert(n.msg:match('planned') and not n.msg:match('before the last change'), 'showPlan said ' .. n.msg)
  -- after an edit the outcome belongs to an older version
  vim.api.nvim_buf_set_lines(sbuf, -1, -1, false, { '# edited' })
  mark = #notes
  vim.lsp.commands['coplan.showPlan']({ arguments = { vim.uri_from_bufnr(sbuf) } }, { bufnr = sbuf })
  n = notes[mark + 1]
  vim.api.nvim_buf_set_lines(sbuf, -2, -1, false, {})
  assert(n and n.msg:match('before the last change'), 'after an edit showPlan said ' .. vim.inspect(n))
end)

check(':CoplanBuild writes the controller programs', function()
  local outdir = dir .. '/build'
  local mark = #notes
  vim.cmd('CoplanBuild ' .. vim.fn.fnameescape(outdir))
  local n = wait_for(180000, 'the outcome of :CoplanBuild', function()
    for i = mark + 1, #notes do
      if notes[i].level == vim.log.levels.ERROR or notes[i].msg:match('wrote') then
        return notes[i]
      end
    end
  end)
  assert(n.level ~= vim.log.levels.ERROR, 'build failed: ' .. n.msg)
  assert(n.msg:match('wrote'), 'build said ' .. n.msg)
  for _, ext in ipairs({ 'rail', 'csv', 'json' }) do
    assert(uv.fs_stat(outdir .. '/stange.' .. ext), 'no stange.' .. ext)
  end
end)

-- ------------------------------------------------------------ indentation

check('8. indentexpr reproduces the layout of every shipped task', function()
  local checked, dedents = 0, 0
  for _, file in ipairs(vim.fn.glob(root .. '/tasks/*.coplan', false, true)) do
    local b = vim.api.nvim_create_buf(false, true)
    vim.api.nvim_buf_set_lines(b, 0, -1, false, vim.fn.readfile(file))
    vim.bo[b].filetype = 'coplan'
    local expr = vim.bo[b].indentexpr
    assert(expr ~= '', 'no indentexpr')
    vim.api.nvim_buf_call(b, function()
      for l, text in ipairs(lines_of(b)) do
        if l > 1 and text:match('%S') and not text:match('^%s*#') then
          local want = vim.fn.indent(l)
          local got = vim.fn.eval((expr:gsub('v:lnum', tostring(l))))
          checked = checked + 1
          if got ~= want then
            -- the one thing left to the user: the dedent to the next relation
            -- after a multi-line one (`Name :` at a smaller indent)
            local name_line = text:match('^%s*[^%s:#]+%s*:') and not text:match('^%s*[%u_]+%s*:')
            assert(name_line and want < got,
              ('%s:%d: indent %d, expected %d: %s'):format(vim.fn.fnamemodify(file, ':t'), l, got, want, text))
            dedents = dedents + 1
          end
        end
      end
    end)
    vim.api.nvim_buf_delete(b, { force = true })
  end
  assert(checked > 300, 'only ' .. checked .. ' lines checked')
  out(('       %d lines, %d dedents to the next relation left to the user'):format(checked, dedents))
end)

check('8. typing a task: indent after RELATIONS:, constraints, TERMINATION:, END_ (coplanc fmt --check)', function()
  vim.cmd.enew()
  local b = vim.api.nvim_get_current_buf()
  vim.bo[b].buftype = 'nofile' -- no language server for this one
  vim.bo[b].filetype = 'coplan'
  local typed = table.concat({
    'TASK: Typed',
    'ENVIRONMENT: Zwei_Pumas',
    'GRAPH:',
    'EFFECTOR Puma_1, Puma_2',
    'OBJECT   Stange',
    'FRAME    Welt',
    'Greifpunkt    : Puma_1 -> Stange',
    'Bearbeitung   : Puma_2 -> Stange',
    'Startposition : Stange -> Welt',
    'RELATIONS:',
    'Greifpunkt : FIXED : (-26, 0, 0, 90, 0, 90)',
    'TERMINATION:',
    'Blockiert : FORCE(TZ) < -10 N',
    '<C-d><C-d>Bearbeitung :',
    'LINEAR_INTERPOLATED :',
    '(26, 0, -1000, -90, 0, 90),',
    '(26, 0, 1000, -90, 0, 90)',
    'END_INTERPOLATED',
    '<C-d>Startposition :',
    'START : (67, -356, 1062, 86, -157, 1) AND',
    'RZ(t) = 1',
    'TERMINATION_CONDITIONS:',
    'FERTIG : (T = 1)',
    'FEHLER : Blockiert',
  }, '<CR>')
  local keys = vim.api.nvim_replace_termcodes('i' .. typed .. '<Esc>', true, false, true)
  vim.api.nvim_feedkeys(keys, 'ntx', false)
  local expected = {
    'TASK: Typed',
    'ENVIRONMENT: Zwei_Pumas',
    'GRAPH:',
    '  EFFECTOR Puma_1, Puma_2',
    '  OBJECT   Stange',
    '  FRAME    Welt',
    '  Greifpunkt    : Puma_1 -> Stange',
    '  Bearbeitung   : Puma_2 -> Stange',
    '  Startposition : Stange -> Welt',
    'RELATIONS:',
    '  Greifpunkt : FIXED : (-26, 0, 0, 90, 0, 90)',
    '    TERMINATION:',
    '      Blockiert : FORCE(TZ) < -10 N',
    '  Bearbeitung :',
    '    LINEAR_INTERPOLATED :',
    '      (26, 0, -1000, -90, 0, 90),',
    '      (26, 0, 1000, -90, 0, 90)',
    '    END_INTERPOLATED',
    '  Startposition :',
    '    START : (67, -356, 1062, 86, -157, 1) AND',
    '    RZ(t) = 1',
    'TERMINATION_CONDITIONS:',
    '  FERTIG : (T = 1)',
    '  FEHLER : Blockiert',
  }
  local got = lines_of(b)
  for i = 1, math.max(#got, #expected) do
    assert(got[i] == expected[i], ('line %d: %s, expected %s'):format(i, vim.inspect(got[i]), vim.inspect(expected[i])))
  end
  local file = dir .. '/typed.coplan'
  vim.fn.writefile(got, file)
  local res = vim.system({ coplanc, '--color', 'never', 'fmt', '--check', file }, { text = true }):wait(60000)
  assert(res.code == 0, 'coplanc fmt --check: ' .. (res.stdout or '') .. (res.stderr or ''))
  -- a one-line relation that goes on after AND: one level in, where fmt puts `GOAL`
  vim.api.nvim_buf_set_lines(b, 0, -1, false, { 'RELATIONS:' })
  keys = vim.api.nvim_replace_termcodes('Go' .. 'Transport : START : (0, 0, 0, 0, 0, 0) AND<CR>'
    .. 'GOAL : (1, 0, 0, 0, 0, 0)<Esc>', true, false, true)
  vim.api.nvim_feedkeys(keys, 'ntx', false)
  got = lines_of(b)
  assert(got[3] == '    GOAL : (1, 0, 0, 0, 0, 0)', 'after `Name : … AND`: ' .. vim.inspect(got))
  vim.cmd('bwipeout!')
end)

-- ----------------------------------------------------------- help and 0.10

check('doc/coplan.txt: :helptags succeeds and :help coplan finds it', function()
  local doc = dir .. '/help/doc'
  vim.fn.mkdir(doc, 'p')
  copy(root .. '/editors/neovim/doc/coplan.txt', doc .. '/coplan.txt')
  vim.cmd.helptags(vim.fn.fnameescape(doc))
  local tags = vim.fn.readfile(doc .. '/tags')
  assert(#tags >= 10, 'only ' .. #tags .. ' tags')
  for _, tag in ipairs({ 'coplan.txt', ':CoplanGraph', ':CoplanBuild', ':CoplanPlan', ':CoplanCheck',
    ':CoplanInstallParser', 'coplan.setup()', 'coplan.status()' }) do
    local hit = vim.tbl_filter(function(t)
      return vim.startswith(t, tag .. '\t')
    end, tags)
    assert(#hit == 1, 'tag missing: ' .. tag)
  end
  vim.opt.runtimepath:append(dir .. '/help')
  vim.cmd('help :CoplanGraph')
  assert(vim.bo.filetype == 'help' and vim.fn.expand('%:t') == 'coplan.txt', 'help did not open coplan.txt')
  vim.cmd('helpclose')
end)

check('Nvim 0.10 path: vim.lsp.start from FileType; plan outcome from $/progress alone', function()
  vim.lsp.enable('coplan', false)
  for _, c in ipairs(vim.lsp.get_clients({ name = 'coplan' })) do
    c:stop(true)
  end
  local ok_stop = vim.wait(10000, function()
    return #vim.lsp.get_clients({ name = 'coplan' }) == 0
  end, 20)
  assert(ok_stop, 'clients still running: ' .. vim.inspect(vim.tbl_map(function(c)
    return { id = c.id, stopped = c:is_stopped(), bufs = c.attached_buffers, root = c.root_dir }
  end, vim.lsp.get_clients())))
  local cfg, en = vim.lsp.config, vim.lsp.enable
  rawset(vim.lsp, 'config', false)
  rawset(vim.lsp, 'enable', false)
  local ok, err = pcall(function()
    assert(coplan.setup({ cmd = { lsp_bin }, coplanc = coplanc }), 'setup failed')
    local f = copy(root .. '/tasks/invalid/relation_not_an_edge.coplan', dir .. '/legacy.coplan')
    vim.cmd.edit(vim.fn.fnameescape(f))
    local b = vim.api.nvim_get_current_buf()
    wait_for(20000, 'the client started by vim.lsp.start', function()
      return coplan.client(b)
    end)
    wait_for(20000, expected_diag .. ' through the 0.10 path', function()
      return vim.list_contains(lsp_diagnostics(b), expected_diag)
    end)
    -- a server without coplan/planStatus: the outcome comes from $/progress
    local client = coplan.client(b)
    client.handlers['coplan/planStatus'] = function() end
    vim.cmd.edit(vim.fn.fnameescape(copy(stange, dir .. '/legacy_stange.coplan')))
    local sb = vim.api.nvim_get_current_buf()
    wait_for(20000, 'the client on legacy_stange.coplan', function()
      return coplan.client(sb) == client
    end)
    vim.cmd('silent write')
    local p = wait_for(60000, 'the plan outcome from $/progress', function()
      local st = vim.b[sb].coplan_plan
      return type(st) == 'table' and st.state == 'done' and st
    end)
    assert(p.uri == nil and p.ok == true and p.summary:match('^planned in'), 'from $/progress: ' .. vim.inspect(p))
    assert(coplan.status(sb):match('^coplan: planned'), 'status() ' .. coplan.status(sb))
  end)
  rawset(vim.lsp, 'config', cfg)
  rawset(vim.lsp, 'enable', en)
  assert(ok, err)
end)

-- ------------------------------------------------------------------ end

out(('\n%d passed, %d failed'):format(passed, failed))
for _, c in ipairs(vim.lsp.get_clients()) do
  c:stop(true)
end
vim.wait(3000, function()
  return #vim.lsp.get_clients() == 0
end, 20)
vim.cmd(failed == 0 and 'qall!' or 'cquit 1')
