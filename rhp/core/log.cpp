#include "rhp/core/log.h"

#include <atomic>
#include <cstdio>

namespace rhp {
namespace {
std::atomic<int> g_level{static_cast<int>(LogLevel::info)};
constexpr const char* kLevelNames[] = {"debug", "info", "warn", "error"};
}  // namespace

void set_log_level(LogLevel level) { g_level.store(static_cast<int>(level)); }

void log(LogLevel level, std::string_view module, std::string_view message) {
  if (static_cast<int>(level) < g_level.load()) return;
  std::fprintf(stderr, "[%s] %.*s: %.*s\n", kLevelNames[static_cast<int>(level)],
               static_cast<int>(module.size()), module.data(), static_cast<int>(message.size()),
               message.data());
}

}  // namespace rhp
