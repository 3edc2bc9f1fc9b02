-- Asking the way: A asks B, B sends A to C, C explains.
local LESSON = {
  name = "directions",
  title = "Role play: asking the way",
  roles = {"A", "B", "C"},
  lines = {
    {role = "A", say = "Excuse me, {B}.", head_turn = "B"},
    {role = "A", say = "Where is the station?"},
    {role = "B", say = "Sorry, I do not know. Ask {C}.", point = "C"},
    {role = "C", say = "Go straight and turn left.", raise_hand = "left"},
    {role = "A", say = "Thank you very much!", hands_up = true},
    {role = "C", say = "You are welcome."},
  },
}
