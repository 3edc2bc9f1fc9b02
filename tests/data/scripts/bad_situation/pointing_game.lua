return {name = "x", min_players = 1, transfer_rules = "nowhere"}
