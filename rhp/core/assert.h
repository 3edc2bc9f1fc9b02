// rhp::core — the one assert macro. It is for programmer errors only (a broken
// invariant, a misuse of an API); anything the outside world can cause is an
// rhp::Error instead. It stays on in release builds: a broken invariant in a
// lockstep sim is worse than a crash with a message.
#pragma once

#include <string_view>

namespace rhp::detail {
[[noreturn]] void assert_failed(const char* condition, std::string_view message, const char* file, int line);
}

#define RHP_ASSERT(condition, message)                                         \
  do {                                                                         \
    if (!(condition)) [[unlikely]] {                                           \
      ::rhp::detail::assert_failed(#condition, (message), __FILE__, __LINE__); \
    }                                                                          \
  } while (false)
