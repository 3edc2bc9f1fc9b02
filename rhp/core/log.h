// rhp::core — logging with a module tag, to stderr. Deliberately tiny: a line
// per event, tagged so a transcript can be grepped by module.
#pragma once

#include <string_view>

namespace rhp {

enum class LogLevel { debug, info, warn, error };

// Messages below this level are dropped. Default: info.
void set_log_level(LogLevel level);
void log(LogLevel level, std::string_view module, std::string_view message);

inline void log_info(std::string_view module, std::string_view message) {
  log(LogLevel::info, module, message);
}
inline void log_warn(std::string_view module, std::string_view message) {
  log(LogLevel::warn, module, message);
}
inline void log_error(std::string_view module, std::string_view message) {
  log(LogLevel::error, module, message);
}

}  // namespace rhp
