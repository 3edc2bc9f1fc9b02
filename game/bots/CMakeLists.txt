# Computer players: answer the scenario's prompts with symbols, like people.
rhp_module(bots NAMESPACE game SOURCES bot.cpp DEPS game::sim rhp::symbol rhp::core)
