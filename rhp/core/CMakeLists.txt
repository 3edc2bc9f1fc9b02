rhp_module(core DETERMINISTIC
  SOURCES assert.cpp binary.cpp fixed.cpp log.cpp random.cpp
  DEPS glm::glm
  PRIVATE_DEPS PkgConfig::XXHASH)
