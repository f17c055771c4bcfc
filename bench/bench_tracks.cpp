// The continuous-time track fit's cost (spinstrike_tracks): reading a camera detections log,
// fitting a recording of three free-running cameras (four throws, synthetic, with clock
// offsets), and the same with the extrinsics refined.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../tests/tracks/synthetic_rig.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {
namespace {

const std::vector<test::SyntheticCamera> kCameras = {{170.0, 0.3, 0.0, 0.05}, {165.0, 2.1, -4.5, 0.05},
                                                      {175.0, 4.4, 2.0, 0.05}};

const test::SyntheticLog& Log() {
  static const test::SyntheticLog log = test::MakeLog(test::LfgLikeRig(3), kCameras, test::FourFlights(), 0.5, 20);
  return log;
}

void BM_ReadCameraLog(benchmark::State& state) {
  const RigGeometry rig = test::LfgLikeRig(3);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("spinstrike_bench_camlog_" + std::to_string(::getpid()) + ".csv")).string();
  {
    std::ofstream out(path);
    out << "camera,t_ms,u,v\n";
    out.precision(10);
    for (const CameraDetection& d : Log().log.detections)
      out << rig.cameras[static_cast<size_t>(d.camera)].name << "," << d.t_ms << "," << d.u << "," << d.v << "\n";
  }
  for (auto _ : state) {
    auto log = ReadCameraLog(path, rig);
    if (!log) state.SkipWithError(log.error().message.c_str());
    benchmark::DoNotOptimize(log);
  }
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(Log().log.detections.size()) *
                                                    static_cast<double>(state.iterations()),
                                                benchmark::Counter::kIsRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReadCameraLog)->Unit(benchmark::kMillisecond);

void BM_FitTracks(benchmark::State& state) {
  const RigGeometry rig = test::LfgLikeRig(3);
  TrackOptions o;
  o.refine_extrinsics = state.range(0) != 0;
  for (auto _ : state) {
    auto fit = FitTracks(Log().log, rig, o);
    if (!fit || fit->tracks.size() != 4) state.SkipWithError("fit failed");
    benchmark::DoNotOptimize(fit);
  }
  state.counters["throws/s"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["detections"] = static_cast<double>(Log().log.detections.size());
}
BENCHMARK(BM_FitTracks)->Arg(0)->Arg(1)->ArgName("refine_extrinsics")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace spinstrike

BENCHMARK_MAIN();
