# nlohmann-json is public: the reader's accessors take the nlohmann DOM. Deterministic
# because the behavior model's Fixed values are read here.
rhp_module(json DETERMINISTIC
  SOURCES json_reader.cpp
  DEPS rhp::core nlohmann_json::nlohmann_json)
