#include "tools/bench/bench_support.h"

#include <vector>

namespace rhp::bench {

double run_one_benchmark(const std::string& name, double min_time_s,
                         const std::function<void(benchmark::State&)>& body) {
  benchmark::RegisterBenchmark(name.c_str(), [&body](benchmark::State& state) { body(state); })
      ->Unit(benchmark::kNanosecond)
      ->MinTime(min_time_s)
      ->UseRealTime();
  struct Capture : benchmark::BenchmarkReporter {
    double seconds = 0.0;
    bool ReportContext(const Context&) override { return true; }
    void ReportRuns(const std::vector<Run>& runs) override {
      for (const Run& r : runs) seconds = r.real_accumulated_time;
    }
  } capture;
  benchmark::RunSpecifiedBenchmarks(&capture);
  benchmark::ClearRegisteredBenchmarks();
  return capture.seconds;
}

}  // namespace rhp::bench
