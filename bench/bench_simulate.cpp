// Simulation throughput: whole runs of the paper scenario with all logs written.
// Run: build/bench/bench_simulate [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>

#include "spinstrike/sim.hpp"

namespace {

using namespace spinstrike;

void BM_SimulateWithLogs(benchmark::State& state) {
  auto scenario = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  if (!scenario) {
    state.SkipWithError(scenario.error().message.c_str());
    return;
  }
  const auto dir = std::filesystem::temp_directory_path() / "spinstrike_bench_sim";
  SimulationOptions opt;
  opt.out_dir = dir.string();
  opt.throws = static_cast<int>(state.range(0));
  long long frames = 0;
  for (auto _ : state) {
    auto r = RunSimulation(*scenario, opt);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    frames = r->frames;
  }
  state.counters["throws"] = static_cast<double>(opt.throws);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["throws_per_s"] = benchmark::Counter(static_cast<double>(opt.throws), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SimulateWithLogs)->Arg(1000)->Unit(benchmark::kSecond)->Iterations(3);

void BM_FlightOneServe(benchmark::State& state) {
  auto scenario = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(LaunchThrow(*scenario, rng, 0.0));
}
BENCHMARK(BM_FlightOneServe)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
