// Extraction throughput (frames/s) from the simulator's logs of the paper scenario, and the
// per-throw cost of the shared point-11 features and spin classifier.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include "spinstrike/dataset.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

const std::string& SimDir() {
  static const std::string dir = [] {
    const std::string d =
        (std::filesystem::temp_directory_path() / ("spinstrike_bench_dataset_" + std::to_string(::getpid()))).string();
    auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    SimulationOptions o;
    o.out_dir = d;
    o.throws = 200;
    o.seed = 3;
    if (!s || !RunSimulation(*s, o)) std::abort();
    return d;
  }();
  return dir;
}

void BM_ExtractFromDetectionsCsv(benchmark::State& state) {
  auto calib = LoadStereoCalibration(SimDir() + "/stereo.yml");
  long long frames = 0;
  for (auto _ : state) {
    ExtractionOptions o;
    auto src = OpenDetectionsLog(SimDir() + "/detections.csv", *calib, o.stereo);
    auto r = ExtractDataset(**src, o);
    benchmark::DoNotOptimize(r.ok());
    frames += r->summary.source.frames;
  }
  state.SetItemsProcessed(frames);
  state.SetLabel("items = frames");
}
BENCHMARK(BM_ExtractFromDetectionsCsv)->Unit(benchmark::kMillisecond);

void BM_ExtractFromPositionsCsv(benchmark::State& state) {
  long long frames = 0;
  for (auto _ : state) {
    auto src = OpenPositionsLog(SimDir() + "/positions.csv");
    auto r = ExtractDataset(**src, ExtractionOptions{});
    benchmark::DoNotOptimize(r.ok());
    frames += r->summary.source.frames;
  }
  state.SetItemsProcessed(frames);
  state.SetLabel("items = frames");
}
BENCHMARK(BM_ExtractFromPositionsCsv)->Unit(benchmark::kMillisecond);

// The runtime's call at point 11 and the classifier over ~18 pre-bounce points (60 Hz).
std::vector<WorldPoint> Flight(int n) {
  std::vector<WorldPoint> pts;
  ModelState s;
  s.p_cm = {0, 300, 40};
  s.v_cm_s = {5, -700, 150};
  for (int i = 0; i < n; ++i) {
    const ModelState at = Propagate(DragModel{}, s, i * 1000.0 / 60.0, Eigen::Vector3d(0, 0, -300));
    pts.push_back({at.t_ms, at.p_cm.x() + 0.1 * ((i * 7) % 5 - 2), at.p_cm.y() + 0.2 * ((i * 3) % 5 - 2),
                   at.p_cm.z() + 0.1 * ((i * 11) % 5 - 2)});
  }
  return pts;
}

void BM_FeaturesAtPoint11(benchmark::State& state) {
  const auto pts = Flight(11);
  PointFeatures f;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeFeatures(pts.data(), 11, FeatureOptions{}, &f));
}
BENCHMARK(BM_FeaturesAtPoint11)->Unit(benchmark::kMicrosecond);

void BM_ClassifySpin18Points(benchmark::State& state) {
  const auto pts = Flight(18);
  for (auto _ : state) benchmark::DoNotOptimize(ClassifySpin(pts.data(), 18, SpinOptions{}));
}
BENCHMARK(BM_ClassifySpin18Points)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace spinstrike

BENCHMARK_MAIN();
