-- Introducing friends (paper 5.2, Figure 9): A introduces B and C, who greet.
local LESSON = {
  name = "introductions",
  title = "Role play: introducing friends",
  roles = {"A", "B", "C"},
  lines = {
    {role = "A", say = "This is {B}.", point = "B"},
    {role = "A", say = "He is my friend."},
    {role = "A", say = "This is {C}.", point = "C"},
    {role = "B", say = "Nice to meet you!", head_turn = "C"},
    {role = "C", say = "Nice to meet you!", hands_up = true},
  },
}
