// tools/bench — running one Google Benchmark function and reading back how
// long its final (longest) run took, for the `rhp bench` reports.
#pragma once

#include <benchmark/benchmark.h>

#include <functional>
#include <string>

namespace rhp::bench {

// Registers `body` under `name`, runs it for at least `min_time_s` of real
// time and returns the accumulated real seconds of the run Google Benchmark
// reports (it calls `body` several times while it settles the iteration
// count; the last call is that run). 0 when nothing ran.
double run_one_benchmark(const std::string& name, double min_time_s,
                         const std::function<void(benchmark::State&)>& body);

}  // namespace rhp::bench
