-- Free play: a warm-up for a room of any size (1 to 64). Every few seconds
-- the screen asks someone to make a gesture toward someone else; a gesture
-- made when asked scores a point. Nobody fails and it never ends by itself:
-- it is the social room, and the benchmark of a full classroom.
local S = {
  name = "free_play",
  words = {"hello", "yes", "no"},
  min_players = 1,
  max_players = 64,
  on_error = "continue",
}

local ASK_EVERY = 60 -- ticks (2 s)
local ASKS = {
  {prompt = "point:other", label = "pointing", text = "point at someone"},
  {prompt = "hands_up", label = "hands_up", text = "put both hands up"},
  {prompt = "raise_hand", label = "raise_hand", text = "raise a hand"},
  {prompt = "say:hello", label = "say", text = "say hello"},
}

function S.start(game)
  local st = game.state
  st.asked = {} -- participant id -> index into ASKS
  st.gestures = 0
  rhp.show("Free play: do what the screen asks")
  rhp.timer("ask", ASK_EVERY)
end

function S.on_timer(game, name)
  local st = game.state
  if name ~= "ask" then return end
  local players = rhp.participants()
  local who = players[rhp.random(#players)]
  local ask = rhp.random(#ASKS)
  st.asked[who.id] = ask
  rhp.prompt(who.id, ASKS[ask].prompt)
  rhp.show(who.name .. ": " .. ASKS[ask].text)
  rhp.timer("ask", ASK_EVERY)
end

function S.on_symbol(game, who, sym)
  local st = game.state
  if sym.edge ~= "start" then return end
  st.gestures = st.gestures + 1
  local ask = st.asked[who]
  if ask ~= nil and ASKS[ask].label == sym.label then
    st.asked[who] = nil
    rhp.score(who, 1)
    rhp.prompt(who, nil)
  end
end

return S
