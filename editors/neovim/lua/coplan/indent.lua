-- Indentation in the canonical layout of `coplanc fmt`: section keywords at
-- column 0, one 'shiftwidth' more after a line ending with `:` (a section, a
-- relation name, `LINEAR_INTERPOLATED :`, `TERMINATION:`), an opening bracket
-- or a `Name : … AND`/`OR`, otherwise the previous line's indent. `END_…`
-- goes back to its `…_INTERPOLATED` line, `TERMINATION:` to one level inside
-- its relation.
local M = {}

local sections = {
  TASK = true,
  ENVIRONMENT = true,
  GRAPH = true,
  RELATIONS = true,
  GLOBAL_CONSTRAINT = true,
  TERMINATION_CONDITIONS = true,
}

-- Words that begin an elementary constraint with `:` (not a relation name).
local constraint_keywords = { START = true, GOAL = true, ZIEL = true, FIXED = true, TERMINATION = true }

local function code(line)
  -- `#` starts a comment anywhere (the language has no strings)
  return (line:gsub('#.*$', ''):gsub('%s+$', ''))
end

local function is_comment(line)
  return line:match('^%s*#') ~= nil
end

local function section_of(line)
  local word = line:match('^%s*([%u_]+)%s*:')
  return word and sections[word] and word or nil
end

--- Previous line with code (not blank, not only a comment) before `lnum`.
local function prev_code(lnum)
  local l = lnum - 1
  while l > 0 do
    local text = vim.fn.getline(l)
    if text:match('%S') and not is_comment(text) then
      return l, text
    end
    l = l - 1
  end
  return 0, ''
end

--- The indent `lnum` should have (-1: keep).
function M.get(lnum)
  lnum = lnum or vim.v.lnum
  local sw = vim.fn.shiftwidth()
  local line = vim.fn.getline(lnum)

  if section_of(line) then
    return 0
  end

  if line:match('^%s*END_') then
    for l = lnum - 1, math.max(1, lnum - 500), -1 do
      local text = code(vim.fn.getline(l))
      if text:match('_INTERPOLATED%s*:?%s*$') or text:match('_INTERPOLATED%s*:?%s*%(') then
        if not text:match('^%s*END_') then
          return vim.fn.indent(l)
        end
      end
      if section_of(text) then
        break
      end
    end
  end

  if line:match('^%s*TERMINATION%s*:') then
    -- one level inside the relation: the first entry after RELATIONS: gives
    -- the relations' column
    for l = lnum - 1, 1, -1 do
      local text = vim.fn.getline(l)
      if section_of(text) == 'RELATIONS' then
        for e = l + 1, lnum - 1 do
          local entry = vim.fn.getline(e)
          if entry:match('%S') and not is_comment(entry) then
            return vim.fn.indent(e) + sw
          end
        end
        break
      elseif section_of(text) then
        break
      end
    end
  end

  local plnum, prev = prev_code(lnum)
  if plnum == 0 then
    return 0
  end
  local ind = vim.fn.indent(plnum)
  local text = code(prev)
  if text:match(':$') or text:match('[%(%[]$') then
    return ind + sw
  end
  -- `Name : A AND` continues one level in, where `coplanc fmt` puts the
  -- constraints of a multi-line relation (not after `START : … AND`)
  local name = text:match('^%s*([^%s:#]+)%s*:')
  if name and not constraint_keywords[name] and not name:match('_INTERPOLATED$')
    and (text:match('%f[%w_]AND$') or text:match('%f[%w_]OR$')) then
    return ind + sw
  end
  return ind
end

return M
