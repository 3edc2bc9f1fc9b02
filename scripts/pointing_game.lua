-- The pointing-and-hands-up party game (paper 5.1), for 3 to 8 players.
--
-- The leader says "A" and points at another participant; that one says "B"
-- and points at another; that one says "C", puts both hands up and becomes
-- the leader. Every good turn scores a point. The game ends when someone
-- fails — acts out of turn, does the wrong action, says the wrong word, points
-- at themself, or is too slow — or after the last round.
local S = {
  name = "pointing",
  words = {"A", "B", "C"},
  min_players = 3,
  max_players = 8,
  transfer_rules = "standing", -- players stand in a circle (assets/transfer_rules/default.json)
  on_error = "end",
}

local TURN_TICKS = 150 -- 5 s at 30 ticks per second
local ROUNDS = 6
local NEXT_WORD = {A = "B", B = "C"}

local name_of = rhp.name

local function ask(st)
  st.said, st.acted, st.target = false, false, nil
  local who = st.turn
  local want
  if st.word == "C" then
    want = "say C and put both hands up"
    rhp.prompt(who, "say:C hands_up")
  else
    want = "say " .. st.word .. " and point at someone else"
    rhp.prompt(who, "say:" .. st.word .. " point:other")
  end
  rhp.show(string.format("Round %d of %d\n%s: %s", st.round, ROUNDS, name_of(who), want))
  rhp.timer("turn", TURN_TICKS)
end

-- Ends the game: `headline`, then everyone's score, on the screen and as the result.
local function game_over(headline)
  local lines = {headline}
  for _, p in ipairs(rhp.participants()) do
    lines[#lines + 1] = string.format("%s: %d", p.name, rhp.score(p.id))
  end
  rhp.show("Game over\n" .. table.concat(lines, "\n"))
  rhp.finish(table.concat(lines, "; "))
end

local function fail(st, who, why)
  rhp.cancel("turn")
  rhp.feedback(who, name_of(who) .. " " .. why)
  rhp.score(who, -1)
  game_over(name_of(who) .. " " .. why .. " in round " .. st.round .. ".")
end

-- Both parts of the turn are done: pass it on.
local function complete(st)
  local who = st.turn
  rhp.cancel("turn")
  rhp.score(who, 1)
  rhp.prompt(who, nil)
  if st.word == "C" then
    st.leader = who
    if st.round >= ROUNDS then return game_over("All " .. ROUNDS .. " rounds played.") end
    st.round = st.round + 1
    st.word = "A"
    rhp.log(name_of(who) .. " leads round " .. st.round)
  else
    st.word = NEXT_WORD[st.word]
    st.turn = st.target
  end
  ask(st)
end

function S.start(game)
  local st = game.state
  local players = rhp.participants()
  st.round = 1
  st.leader = players[rhp.random(#players)].id
  st.turn = st.leader
  st.word = "A"
  rhp.log(name_of(st.leader) .. " leads round 1")
  ask(st)
end

local GAME_LABELS = {say = true, pointing = true, hands_up = true, raise_hand = true}

function S.on_symbol(game, who, sym)
  local st = game.state
  if sym.edge ~= "start" or not GAME_LABELS[sym.label] then return end
  if who ~= st.turn then
    return fail(st, who, "acted out of turn (it was " .. name_of(st.turn) .. "'s turn)")
  end
  if sym.label == "say" then
    if sym.word ~= st.word then
      return fail(st, who, "said " .. tostring(sym.word) .. " instead of " .. st.word)
    end
    st.said = true
  elseif st.word == "C" then
    if sym.label ~= "hands_up" then
      return fail(st, who, "did " .. sym.label .. " instead of putting both hands up")
    end
    st.acted = true
  else
    if sym.label ~= "pointing" then
      return fail(st, who, "did " .. sym.label .. " instead of pointing")
    end
    if sym.target == nil then
      return fail(st, who, "pointed at nobody in particular")
    end
    if sym.target == who then
      return fail(st, who, "pointed at themself")
    end
    st.acted, st.target = true, sym.target
  end
  if st.said and st.acted then complete(st) end
end

function S.on_timer(game, name)
  local st = game.state
  if name == "turn" then fail(st, st.turn, "was too slow") end
end

return S
