#include "rhp/core/assert.h"

#include <cstdio>
#include <cstdlib>

namespace rhp::detail {

void assert_failed(const char* condition, std::string_view message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: RHP_ASSERT(%s) failed: %.*s\n", file, line, condition,
               static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace rhp::detail
