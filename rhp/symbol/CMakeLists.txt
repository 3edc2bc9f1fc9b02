rhp_module(symbol DETERMINISTIC
  SOURCES symbol.cpp codec.cpp transfer_rules.cpp recognizer.cpp raw_motion.cpp symbolizer.cpp
  DEPS rhp::body rhp::core
  PRIVATE_DEPS rhp::json)
