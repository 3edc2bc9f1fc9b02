// game::app — counts heap allocations of the whole process (the `rhp` binary
// replaces global operator new). Benchmarks read it to show that a steady
// frame allocates nothing.
#pragma once

#include <cstdint>

namespace rhp::app {
std::uint64_t allocation_count();
}
