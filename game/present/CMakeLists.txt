# Presentation at one site: avatar packs, and per avatar the path from planner
# events to skinning palettes (motion → retarget → palette).
rhp_module(present NAMESPACE game
  SOURCES avatar_pack.cpp avatar_presenter.cpp
  DEPS rhp::figure rhp::motion rhp::behavior rhp::body rhp::core
  PRIVATE_DEPS rhp::json)
