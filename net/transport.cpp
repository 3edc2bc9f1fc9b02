#include "net/transport.h"

#include <chrono>

namespace rhp::net {

std::int64_t steady_clock_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace rhp::net
