// The cost of PerformanceMonitor's scopes, off and on: "off costs nothing
// measurable" is measured here, against a loop without any scope.
//   build/bench/aura-bench-perf --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/perf/PerformanceMonitor.h"

namespace {

// The work a scope would surround: next to nothing, so the scope's own cost shows.
void noScope(benchmark::State& state) {
  std::uint64_t x = 0;
  for (auto _ : state) benchmark::DoNotOptimize(++x);
}
BENCHMARK(noScope);

void disabledScope(benchmark::State& state) {
  aura::PerformanceMonitor monitor;  // as with <Performance enabled="off">
  std::uint64_t x = 0;
  for (auto _ : state) {
    const aura::PerfScope scope(&monitor, "render");
    benchmark::DoNotOptimize(++x);
  }
}
BENCHMARK(disabledScope);

void enabledScope(benchmark::State& state) {
  aura::Config::Performance settings;
  settings.enabled = true;
  settings.output = (std::filesystem::temp_directory_path() / "aura-bench-perf-%s.csv").string();
  aura::PerformanceMonitor monitor(settings, "bench");
  monitor.BeginFrame();
  std::uint64_t x = 0;
  for (auto _ : state) {
    const aura::PerfScope scope(&monitor, "render");
    benchmark::DoNotOptimize(++x);
  }
  monitor.EndFrame(0);
  std::filesystem::remove(monitor.Path());
}
BENCHMARK(enabledScope);

}  // namespace

BENCHMARK_MAIN();
