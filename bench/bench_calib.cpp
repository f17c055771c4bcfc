// Stereo calibration time on the same corners: ours (mono init + joint Ceres fit +
// covariance; and with leave-one-out) against OpenCV's pipeline (calibrateCamera per
// camera + stereoCalibrate). Corners: OpenCV's 13 sample pairs (opencv-doc, detected once)
// and a synthetic 30-view rig.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "spinstrike/calib.hpp"
#include "synthetic.hpp"

namespace {

using namespace spinstrike;
using namespace spinstrike::calib;

struct Corners {
  Board board;
  cv::Size size;
  std::vector<StereoView> views;
};

const Corners& Samples() {
  static const Corners c = [] {
    Corners out{Board{9, 6, 1.0}, {}, {}};
    const std::string list = "/usr/share/doc/opencv-doc/examples/data/stereo_calib.xml";
    if (!std::filesystem::exists(list)) return out;
    auto pairs = PairsFromList(list);
    if (!pairs) return out;
    auto det = DetectBoards(*pairs, out.board, DetectionOptions{});
    if (!det) return out;
    out.size = det->image_size;
    out.views = UsableViews(*det);
    return out;
  }();
  return c;
}

const Corners& Synthetic() {
  static const Corners c = [] {
    const synth::SyntheticRig rig;
    Corners out{Board{9, 6, 4.0}, rig.size, {}};
    out.views = synth::MakeViews(rig, out.board, 30, 0.1, 1).views;
    return out;
  }();
  return c;
}

void Ours(benchmark::State& state, const Corners& c, bool cross_validate) {
  if (c.views.empty()) {
    state.SkipWithError("no corners (opencv-doc absent)");
    return;
  }
  CalibrationOptions o;
  o.cross_validate = cross_validate;
  o.threads = 1;
  double rms = 0.0;
  for (auto _ : state) {
    auto s = CalibrateStereo(c.views, c.board, c.size, o);
    rms = s ? s->calibration.rms_px : -1.0;
    benchmark::DoNotOptimize(rms);
  }
  state.counters["rms_px"] = rms;
}

void OpenCv(benchmark::State& state, const Corners& c) {
  if (c.views.empty()) {
    state.SkipWithError("no corners (opencv-doc absent)");
    return;
  }
  std::vector<std::vector<cv::Point3f>> obj(c.views.size(), c.board.ObjectPoints());
  std::vector<std::vector<cv::Point2f>> l, r;
  for (const auto& v : c.views) l.push_back(v.left), r.push_back(v.right);
  double rms = 0.0;
  for (auto _ : state) {
    cv::Mat K1, D1, K2, D2, R, T, E, F;
    std::vector<cv::Mat> rv, tv;
    cv::calibrateCamera(obj, l, c.size, K1, D1, rv, tv);
    cv::calibrateCamera(obj, r, c.size, K2, D2, rv, tv);
    rms = cv::stereoCalibrate(obj, l, r, K1, D1, K2, D2, c.size, R, T, E, F, cv::CALIB_USE_INTRINSIC_GUESS);
    benchmark::DoNotOptimize(rms);
  }
  state.counters["rms_px"] = rms;
}

void BM_OpenCvSamples_Ours(benchmark::State& s) { Ours(s, Samples(), false); }
void BM_OpenCvSamples_OursWithLeaveOneOut(benchmark::State& s) { Ours(s, Samples(), true); }
void BM_OpenCvSamples_CvStereoCalibrate(benchmark::State& s) { OpenCv(s, Samples()); }
void BM_Synthetic30_Ours(benchmark::State& s) { Ours(s, Synthetic(), false); }
void BM_Synthetic30_CvStereoCalibrate(benchmark::State& s) { OpenCv(s, Synthetic()); }

BENCHMARK(BM_OpenCvSamples_Ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvSamples_OursWithLeaveOneOut)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvSamples_CvStereoCalibrate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Synthetic30_Ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Synthetic30_CvStereoCalibrate)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
