// Rendering cost: one stereo ball frame (motion blur, anti-aliasing, noise), its PNG
// encoding, one chessboard pair, and the per-camera precomputation.
// Run: build/bench/bench_render
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>

#include "spinstrike/render.hpp"

namespace {

using namespace spinstrike;

struct Setup {
  Scenario scenario;
  StereoRig rig;
  RenderOptions options;
  std::optional<CameraRenderer> left, right;
};

const Setup* Shared() {
  static const Setup* setup = [] {
    auto* s = new Setup;
    auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    if (!sc) return static_cast<Setup*>(nullptr);
    s->scenario = *sc;
    s->rig = MakeRig(s->scenario.rig);
    s->options.exposure_ms = s->scenario.rig.exposure_ms;
    auto l = CameraRenderer::Create(s->rig.left, s->scenario.geometry, s->options);
    auto r = CameraRenderer::Create(s->rig.right, s->scenario.geometry, s->options);
    if (!l || !r) return static_cast<Setup*>(nullptr);
    s->left.emplace(std::move(*l));
    s->right.emplace(std::move(*r));
    return s;
  }();
  return setup;
}

void BM_CreateCameraRenderer(benchmark::State& state) {
  const Setup* s = Shared();
  if (s == nullptr) return state.SkipWithError("setup failed");
  for (auto _ : state) {
    auto r = CameraRenderer::Create(s->rig.left, s->scenario.geometry, s->options);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CreateCameraRenderer)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RenderStereoBallFrame(benchmark::State& state) {
  const Setup* s = Shared();
  if (s == nullptr) return state.SkipWithError("setup failed");
  Rng rng(3);
  const SimulatedThrow th = LaunchThrow(s->scenario, rng, 0.0);
  const int n = s->options.motion_samples;
  const double e = s->options.exposure_ms;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const double t = 350.0 + static_cast<double>(seed % 20) * 16.7;  // served ball over the table
    cv::Mat l = s->left->RenderBall(ExposureSamples(&th, t, e, n), n, 2.0, ++seed);
    cv::Mat r = s->right->RenderBall(ExposureSamples(&th, t, e, n), n, 2.0, ++seed);
    benchmark::DoNotOptimize(l.data);
    benchmark::DoNotOptimize(r.data);
  }
}
BENCHMARK(BM_RenderStereoBallFrame)->Unit(benchmark::kMillisecond);

void BM_EncodeStereoPng(benchmark::State& state) {
  const Setup* s = Shared();
  if (s == nullptr) return state.SkipWithError("setup failed");
  const cv::Mat img = s->left->RenderBall({}, 1, 2.0, 1);
  std::vector<uchar> bytes;
  for (auto _ : state) {
    for (int k = 0; k < 2; ++k)
      cv::imencode(".png", img, bytes,
                   {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY});
  }
  state.counters["bytes_per_image"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_EncodeStereoPng)->Unit(benchmark::kMillisecond);

// Encoding and writing rendered stereo frames into a scratch AVI (what `simulate --render
// video` does per frame after rendering): argument 0 FFV1, 1 HuffYUV (the default where it
// reads back bit-exact, lib/render/src/log_renderer.cpp).
void BM_WriteStereoVideo(benchmark::State& state) {
  const Setup* s = Shared();
  if (s == nullptr) return state.SkipWithError("setup failed");
  Rng rng(3);
  const SimulatedThrow th = LaunchThrow(s->scenario, rng, 0.0);
  const int n = s->options.motion_samples;
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 8; ++k)
    frames.push_back(s->left->RenderBall(ExposureSamples(&th, 350.0 + 16.7 * k, s->options.exposure_ms, n), n, 2.0, k + 1));
  const std::string path = (std::filesystem::temp_directory_path() / "spinstrike_bench_video.avi").string();
  cv::VideoWriter writer;
  const int fourcc = state.range(0) == 0 ? cv::VideoWriter::fourcc('F', 'F', 'V', '1')
                                         : cv::VideoWriter::fourcc('H', 'F', 'Y', 'U');
  if (!writer.open(path, cv::CAP_FFMPEG, fourcc, 60.0, frames[0].size(), true))
    return state.SkipWithError("no such video writer");
  size_t i = 0;
  for (auto _ : state) {
    writer.write(frames[i++ % frames.size()]);
    writer.write(frames[i++ % frames.size()]);
  }
  writer.release();
  state.counters["bytes_per_image"] = static_cast<double>(std::filesystem::file_size(path)) / (2.0 * state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteStereoVideo)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RenderChessboardPair(benchmark::State& state) {
  const Setup* s = Shared();
  if (s == nullptr) return state.SkipWithError("setup failed");
  ChessboardOptions o;
  Rng rng(5);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    double tilt;
    auto pose = DrawBoardPose(s->rig, o, rng, &tilt);
    if (!pose) return state.SkipWithError(pose.error().message.c_str());
    ChessboardPair p = RenderChessboardPair(*s->left, *s->right, s->rig, o, *pose, ++seed);
    benchmark::DoNotOptimize(p.left.data);
  }
}
BENCHMARK(BM_RenderChessboardPair)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
