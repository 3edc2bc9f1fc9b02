// game::app — counts heap allocations of the whole process (the `rhp` binary
// replaces global operator new). Benchmarks read it to show that a steady
// frame allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rhp::app {
std::uint64_t allocation_count();
// Heap bytes allocated through operator new and not yet freed.
std::size_t live_heap_bytes();
}  // namespace rhp::app
