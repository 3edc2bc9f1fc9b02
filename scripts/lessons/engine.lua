-- The role-play lesson engine (paper 5.2, Figures 7-9): one teacher casts
-- roles A, B, C... among the students who raise a hand, the story is shown on
-- the classroom screen, and the students play their lines in order, each a
-- cue to say and, where the line says so, a gesture.
--
-- This file is not a scenario on its own. The host builds one chunk from
-- scripts/lessons/<name>.lua, a newline, then this file, and names the chunk
-- after the lesson file (see scripts/README.md, "Lessons"). The lesson file
-- comes first so that its syntax errors carry its own line numbers; it
-- defines `local LESSON = {...}` and this engine, below it in the same chunk,
-- validates that table and returns the scenario.
--
-- The engine's own lines therefore appear in messages shifted by the length
-- of the lesson file; messages about the lesson's data name the lesson file
-- and the entry (lines[3].role).

local CAST_TICKS = 150 -- 5 s for hands to go up, then for the teacher to point
local LINE_TICKS = 180 -- 6 s to play a line
local MAX_TRIES = 3 -- failed tries on a line before the teacher gives the answer
local GESTURES = {"point", "head_turn", "hands_up", "raise_hand"}
local LINE_LABELS = {say = true, pointing = true, hands_up = true, raise_hand = true, head_turn = true}
local LABEL_OF = {point = "pointing", head_turn = "head_turn", hands_up = "hands_up", raise_hand = "raise_hand"}

-- The chunk's name (the lesson file), from the position error() adds.
local function chunk_name()
  local _, where = pcall(error, "", 2)
  return tostring(where):match("^(.-):%d+:") or "lesson"
end

local function lesson_error(fmt, ...)
  error(chunk_name() .. ": " .. string.format(fmt, ...), 0)
end

-- Checks the lesson table once at load; returns the words (each distinct cue once, in order).
local function validate(L)
  if type(L) ~= "table" then lesson_error("the lesson file must define `local LESSON = {...}`") end
  if type(L.name) ~= "string" or not L.name:match("^[%w_]+$") then
    lesson_error("LESSON.name must be a word of letters, digits and _")
  end
  for k in pairs(L) do
    if not (k == "name" or k == "title" or k == "roles" or k == "lines" or k == "transfer_rules") then
      lesson_error("LESSON: unknown field %s", tostring(k))
    end
  end
  if L.title ~= nil and type(L.title) ~= "string" then lesson_error("LESSON.title must be a string") end
  if L.transfer_rules ~= nil and type(L.transfer_rules) ~= "string" then
    lesson_error("LESSON.transfer_rules must be a situation name")
  end
  if type(L.roles) ~= "table" or #L.roles == 0 or #L.roles > 26 then
    lesson_error("LESSON.roles must list 1 to 26 roles, e.g. {\"A\", \"B\", \"C\"}")
  end
  local is_role = {}
  for i, r in ipairs(L.roles) do
    if type(r) ~= "string" or not r:match("^%u$") then
      lesson_error("roles[%d] must be one capital letter", i)
    end
    if is_role[r] then lesson_error("roles[%d]: role %s appears twice", i, r) end
    is_role[r] = true
  end
  local role_list = table.concat(L.roles, ", ")
  local function check_role(i, field, r)
    if not is_role[r] then
      lesson_error("lines[%d].%s: unknown role %s (the roles are %s)", i, field, tostring(r), role_list)
    end
  end
  if type(L.lines) ~= "table" or #L.lines == 0 or #L.lines > 200 then
    lesson_error("LESSON.lines must list 1 to 200 lines")
  end
  local words, token_of = {}, {}
  for i, line in ipairs(L.lines) do
    if type(line) ~= "table" then lesson_error("lines[%d] must be a table", i) end
    check_role(i, "role", line.role)
    if type(line.say) ~= "string" or line.say == "" or #line.say > 200 then
      lesson_error("lines[%d].say must be the line's text (1 to 200 characters)", i)
    end
    if line.say:find("[^\32-\126]") then lesson_error("lines[%d].say must be printable ASCII", i) end
    if line.say:find("_") then lesson_error("lines[%d].say must not contain _ (prompts use it for spaces)", i) end
    for r in line.say:gmatch("{(.-)}") do check_role(i, "say {" .. r .. "}", r) end
    local gestures = 0
    for _, g in ipairs(GESTURES) do
      if line[g] ~= nil then gestures = gestures + 1 end
    end
    if gestures > 1 then lesson_error("lines[%d]: one gesture per line at most", i) end
    if line.point ~= nil then check_role(i, "point", line.point) end
    if line.head_turn ~= nil then check_role(i, "head_turn", line.head_turn) end
    if (line.point == line.role or line.head_turn == line.role) and line.role ~= nil then
      lesson_error("lines[%d]: role %s cannot point or turn toward itself", i, line.role)
    end
    if line.hands_up ~= nil and line.hands_up ~= true then lesson_error("lines[%d].hands_up must be true", i) end
    local rh = line.raise_hand
    if rh ~= nil and rh ~= true and rh ~= "left" and rh ~= "right" then
      lesson_error("lines[%d].raise_hand must be true, \"left\" or \"right\"", i)
    end
    for k in pairs(line) do
      if type(k) ~= "string" or not (k == "role" or k == "say" or LABEL_OF[k]) then
        lesson_error("lines[%d]: unknown field %s", i, tostring(k))
      end
    end
    if not token_of[line.say] then
      words[#words + 1] = line.say
      token_of[line.say] = #words - 1
    end
  end
  return words
end

-- Participants -----------------------------------------------------------------

local name_of = rhp.name

-- The lesson's text with {R} replaced by the name of who plays R.
local function fill(st, text)
  return (text:gsub("{(%u)}", function(r) return st.cast[r] and name_of(st.cast[r]) or r end))
end

local function contains(list, x)
  for _, v in ipairs(list) do
    if v == x then return true end
  end
  return false
end

local function lesson_scenario(L)
  local words = validate(L)
  local S = {
    name = "lesson:" .. L.name,
    words = words,
    min_players = #L.roles + 1,
    max_players = 41, -- a teacher and a 40-student classroom
    transfer_rules = L.transfer_rules or "seated", -- students sit at their desks
    on_error = "end",
  }
  local title = L.title or L.name
  local function token(text)
    for i, w in ipairs(words) do
      if w == text then return i - 1 end
    end
  end

  local function summary(st)
    local parts = {}
    for _, id in ipairs(st.students) do
      local role = st.role_of[id + 1]
      parts[#parts + 1] = string.format("%s%s: %d", name_of(id), role and (" (" .. role .. ")") or "",
        rhp.score(id))
    end
    return table.concat(parts, "; ")
  end

  local function finish(st)
    st.phase = "done"
    for _, p in ipairs(rhp.participants()) do rhp.prompt(p.id, nil) end
    local result = "Lesson " .. L.name .. " finished. " .. summary(st)
    rhp.show(title .. ": the end\n" .. summary(st):gsub("; ", "\n"))
    rhp.bubble(st.teacher, "Well done, everyone!")
    rhp.finish(result)
  end

  -- The story on the classroom screen: every line, roles replaced by names.
  local function gesture_text(st, line)
    if line.point then return "points at " .. name_of(st.cast[line.point]) end
    if line.head_turn then return "turns to " .. name_of(st.cast[line.head_turn]) end
    if line.hands_up then return "puts both hands up" end
    if line.raise_hand == "left" or line.raise_hand == "right" then
      return "raises the " .. line.raise_hand .. " hand"
    end
    if line.raise_hand then return "raises a hand" end
  end

  local function story(st)
    local out = {title}
    for i, line in ipairs(L.lines) do
      local g = gesture_text(st, line)
      out[#out + 1] = string.format("%d. %s (%s): %s%s", i, line.role, name_of(st.cast[line.role]),
        fill(st, line.say), g and (" [" .. g .. "]") or "")
    end
    return table.concat(out, "\n")
  end

  -- Lines -----------------------------------------------------------------------

  local function line_prompt(st, line)
    local items = {"say:" .. line.say:gsub(" ", "_")}
    if line.point then items[#items + 1] = "point:" .. st.cast[line.point] end
    if line.head_turn then items[#items + 1] = "head_turn:" .. st.cast[line.head_turn] end
    if line.hands_up then items[#items + 1] = "hands_up" end
    if line.raise_hand == true then items[#items + 1] = "raise_hand" end
    if line.raise_hand == "left" or line.raise_hand == "right" then
      items[#items + 1] = "raise_hand:" .. line.raise_hand
    end
    return table.concat(items, " ")
  end

  local function ask_line(st)
    local line = L.lines[st.line]
    local actor = st.cast[line.role]
    st.said = false
    st.acted = gesture_text(st, line) == nil
    rhp.prompt(actor, line_prompt(st, line))
    rhp.timer("line", LINE_TICKS)
  end

  local function next_line(st)
    local actor = st.cast[L.lines[st.line].role]
    rhp.prompt(actor, nil)
    st.line = st.line + 1
    st.tries = 0
    if st.line > #L.lines then return finish(st) end
    ask_line(st)
  end

  local function miss(st, why)
    local line = L.lines[st.line]
    local actor = st.cast[line.role]
    rhp.cancel("line")
    rhp.score(actor, -1)
    st.tries = st.tries + 1
    if st.tries >= MAX_TRIES then
      local g = gesture_text(st, line)
      local answer = string.format("The line is \"%s\"%s.", fill(st, line.say), g and (" and " .. name_of(actor) ..
        " " .. g) or "")
      rhp.feedback(actor, string.format("%s %s. Teacher: %s", name_of(actor), why, answer))
      rhp.bubble(st.teacher, answer)
      return next_line(st)
    end
    rhp.feedback(actor, string.format("%s %s. Try again (%d of %d).", name_of(actor), why, st.tries + 1, MAX_TRIES))
    ask_line(st)
  end

  local function want_text(st, line)
    return gesture_text(st, line) or "no gesture"
  end

  local function on_line_symbol(st, who, sym)
    local line = L.lines[st.line]
    local actor = st.cast[line.role]
    if who == st.teacher then return end
    if who ~= actor then
      rhp.feedback(who, string.format("It is %s's line (role %s), not yours, %s.", name_of(actor), line.role,
        name_of(who)))
      rhp.score(who, -1)
      return
    end
    if sym.label == "say" then
      if sym.token ~= token(line.say) then
        return miss(st, string.format("said \"%s\" instead of \"%s\"", fill(st, sym.word or "?"), fill(st, line.say)))
      end
      st.said = true
    else
      local want = LABEL_OF[line.point and "point" or line.head_turn and "head_turn" or line.hands_up and "hands_up"
        or line.raise_hand and "raise_hand" or ""]
      if sym.label ~= want then
        return miss(st, string.format("did %s instead of: %s", sym.label, want_text(st, line)))
      end
      local target_role = line.point or line.head_turn
      if target_role then
        local target = st.cast[target_role]
        if sym.target == nil then
          return miss(st, string.format("did %s at nobody instead of toward %s", sym.label, name_of(target)))
        end
        if sym.target ~= target then
          local whom = sym.target == who and "yourself" or name_of(sym.target)
          return miss(st, string.format("did %s toward %s instead of %s", sym.label, whom, name_of(target)))
        end
      end
      if (line.raise_hand == "left" or line.raise_hand == "right") and sym.side ~= line.raise_hand then
        return miss(st, string.format("raised the %s hand instead of the %s", tostring(sym.side), line.raise_hand))
      end
      st.acted = true
    end
    if st.said and st.acted then
      rhp.cancel("line")
      rhp.score(actor, 1)
      rhp.bubble(actor, fill(st, line.say))
      next_line(st)
    end
  end

  -- Casting ---------------------------------------------------------------------

  local function role_being_cast(st) return L.roles[st.casting] end

  local function ask_role(st)
    local role = role_being_cast(st)
    local question = "Who wants to play the role of " .. role .. "?"
    st.raised = {}
    rhp.show(title .. "\n" .. question)
    rhp.bubble(st.teacher, question)
    rhp.prompt(st.teacher, nil)
    for _, id in ipairs(st.students) do
      if st.role_of[id + 1] then
        rhp.prompt(id, nil)
      else
        rhp.prompt(id, "raise_hand")
      end
    end
    rhp.timer("cast", CAST_TICKS)
  end

  local function start_lines(st)
    st.phase = "lines"
    st.line = 1
    st.tries = 0
    for _, p in ipairs(rhp.participants()) do rhp.prompt(p.id, nil) end
    rhp.show(story(st))
    ask_line(st)
  end

  local function assign(st, id)
    local role = role_being_cast(st)
    rhp.cancel("cast")
    st.cast[role] = id
    st.role_of[id + 1] = role
    rhp.bubble(st.teacher, string.format("O.K. Please play the role of %s, %s.", role, name_of(id)))
    rhp.log(name_of(id) .. " plays " .. role)
    st.casting = st.casting + 1
    st.cast_tries = 0
    if st.casting > #L.roles then return start_lines(st) end
    ask_role(st)
  end

  local function prompt_teacher(st)
    rhp.prompt(st.teacher, "point:" .. st.raised[1])
    rhp.timer("cast", CAST_TICKS)
  end

  local function on_cast_symbol(st, who, sym)
    local role = role_being_cast(st)
    if sym.label == "raise_hand" and who ~= st.teacher then
      if st.role_of[who + 1] then
        rhp.feedback(who, string.format("%s, you already play %s.", name_of(who), st.role_of[who + 1]))
      elseif not contains(st.raised, who) then
        st.raised[#st.raised + 1] = who
        rhp.prompt(who, nil)
        if #st.raised == 1 then prompt_teacher(st) end
      end
    elseif sym.label == "pointing" and who == st.teacher then
      local t = sym.target
      if t ~= nil and contains(st.raised, t) then return assign(st, t) end
      local why
      if t == nil then
        why = "pointed at nobody"
      elseif t == st.teacher then
        why = "pointed at yourself"
      elseif st.role_of[t + 1] then
        why = name_of(t) .. " already plays " .. st.role_of[t + 1]
      else
        why = name_of(t) .. " did not raise a hand"
      end
      rhp.feedback(who, string.format("%s: point at a student who raised a hand for role %s.", why, role))
      st.cast_tries = st.cast_tries + 1
      if #st.raised > 0 then prompt_teacher(st) end
    end
  end

  local function on_cast_timer(st)
    st.cast_tries = st.cast_tries + 1
    local role = role_being_cast(st)
    if st.cast_tries >= MAX_TRIES then
      local id = st.raised[1]
      if id == nil then
        for _, s in ipairs(st.students) do
          if not st.role_of[s + 1] then
            id = s
            break
          end
        end
      end
      rhp.feedback(nil, string.format("Time is up: the teacher gives role %s to %s.", role, name_of(id)))
      return assign(st, id)
    end
    if #st.raised == 0 then
      rhp.feedback(nil, "Nobody raised a hand for role " .. role .. ".")
      return ask_role(st)
    end
    rhp.feedback(st.teacher, string.format("Please choose who plays %s: point at a student who raised a hand.", role))
    prompt_teacher(st)
  end

  -- Handlers --------------------------------------------------------------------

  function S.start(game)
    local st = game.state
    local ps = rhp.participants()
    st.teacher = ps[1].id
    for _, p in ipairs(ps) do
      if p.role == "teacher" then
        st.teacher = p.id
        break
      end
    end
    st.students = {}
    for _, p in ipairs(ps) do
      if p.id ~= st.teacher then st.students[#st.students + 1] = p.id end
    end
    st.cast = {} -- role -> participant id
    st.role_of = {} -- participant id + 1 -> role
    st.casting = 1
    st.cast_tries = 0
    st.phase = "casting"
    rhp.log("lesson " .. L.name .. ", teacher " .. name_of(st.teacher))
    ask_role(st)
  end

  function S.on_symbol(game, who, sym)
    local st = game.state
    if sym.edge ~= "start" or not LINE_LABELS[sym.label] then return end
    if st.phase == "casting" then
      on_cast_symbol(st, who, sym)
    elseif st.phase == "lines" then
      on_line_symbol(st, who, sym)
    end
  end

  function S.on_timer(game, name)
    local st = game.state
    if name == "cast" and st.phase == "casting" then
      on_cast_timer(st)
    elseif name == "line" and st.phase == "lines" then
      miss(st, "was too slow")
    end
  end

  return S
end

return lesson_scenario(LESSON)
