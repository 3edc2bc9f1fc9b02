return {name = "x", min_players = 1, behavior = "nosuch"}
