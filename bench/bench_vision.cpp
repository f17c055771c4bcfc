// Ball detection per 1280x1024 frame: our tracker (window search) and full-frame search
// against the straightforward OpenCV pipeline (full-frame cvtColor to HSV, inRange,
// findContours, minEnclosingCircle of the largest contour), on the same frames with known
// centres: a synthetic throw (flat-coloured disc, tests/vision/synthetic_scene.hpp; argument
// 0) and a served ball from the real renderer (Lambert-shaded, lib/render, against the
// projection of the simulator's position at mid-exposure; argument 1). Prints the accuracy
// of each against the truth first.
// Run: build/bench/bench_vision   (OpenCV runs single-threaded, as a per-camera thread would)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "spinstrike/render.hpp"
#include "spinstrike/vision.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace spinstrike;

struct Throw {
  std::vector<cv::Mat> frames;
  std::vector<synthetic::Ball> truth;
  std::vector<double> t_ms;
};

// One serve crossing the frame at 60 fps with a bounce; blur over a 4 ms exposure.
const Throw& TheThrow() {
  static const Throw th = [] {
    Throw t;
    const cv::Mat background = synthetic::TableBackground({1280, 1024}, 7);
    cv::RNG rng(8);
    for (int i = 0; i < 48; ++i) {
      const double s = i / 60.0;
      synthetic::Ball b;
      b.u_px = 120.0 + 1400.0 * s;
      const double vel = 100.0 + 1400.0 * s;
      double v = 250.0 + 100.0 * s + 700.0 * s * s, vel_v = vel;
      if (v > 700.0) {
        v = 1400.0 - v;
        vel_v = -vel;
      }
      b.v_px = v;
      b.radius_px = 5.0 + 3.0 * s;
      b.blur_du_px = 1400.0 * 0.004;
      b.blur_dv_px = vel_v * 0.004;
      t.frames.push_back(synthetic::Frame(background, {b}, 3.0, rng));
      t.truth.push_back(b);
      t.t_ms.push_back(i * 1000.0 / 60.0);
    }
    return t;
  }();
  return th;
}

// The left camera's frames of one served ball (paper scenario) while it is wholly in the
// image, with the projected truth at each exposure's midpoint.
const Throw& RenderedThrow() {
  static const Throw th = [] {
    Throw t;
    auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    if (!sc) std::abort();
    const StereoRig rig = MakeRig(sc->rig);
    RenderOptions o;
    o.exposure_ms = sc->rig.exposure_ms;
    auto renderer = CameraRenderer::Create(rig.left, sc->geometry, o);
    if (!renderer) std::abort();
    Rng rng(21);
    const SimulatedThrow ball = LaunchThrow(*sc, rng, 0.0);
    const double r_cm = MToCm(sc->ball.radius_m);
    for (double time = 0; time + o.exposure_ms < ball.t_end_ms(); time += 1000.0 / 60.0) {
      const auto mid = ExposureSamples(&ball, time + o.exposure_ms / 2, 0.0, 1);
      const auto ends = ExposureSamples(&ball, time - o.exposure_ms / 2, 2 * o.exposure_ms, 2);
      if (mid.empty() || ends.size() != 2 || !rig.left.Sees(mid[0], r_cm)) continue;
      const Eigen::Vector2d uv = rig.left.Project(mid[0]);
      const double streak = (rig.left.Project(ends[1]) - rig.left.Project(ends[0])).norm();
      const double reach = rig.left.ApparentRadiusPx(mid[0], r_cm) + 0.5 * streak + 1.0;
      if (uv.x() < reach || uv.y() < reach || uv.x() + reach > 1279 || uv.y() + reach > 1023) continue;
      synthetic::Ball b;
      b.u_px = uv.x();
      b.v_px = uv.y();
      b.radius_px = rig.left.ApparentRadiusPx(mid[0], r_cm);
      b.blur_du_px = streak;  // length only (for the printout)
      t.frames.push_back(renderer->RenderBall(ExposureSamples(&ball, time, o.exposure_ms, o.motion_samples),
                                              o.motion_samples, r_cm, 1000 + t.frames.size()));
      t.truth.push_back(b);
      t.t_ms.push_back(time);
    }
    return t;
  }();
  return th;
}

const Throw& Frames(int which) { return which == 0 ? TheThrow() : RenderedThrow(); }

// The detector config of a benchmark: the defaults (second argument 0) or, with 1, the
// background model the extraction uses (the median of the throw's own frames, as
// extract-dataset learns it from the footage; colour box unchanged); 2: the background and
// any colour (what tune-detector writes for white and orange balls).
DetectorOptions Config(int background) {
  DetectorOptions c;
  if (background) c.background_model = BackgroundModel::kMedian;
  if (background == 2) {
    c.hue_min_deg = 0;
    c.hue_max_deg = 360;
    c.sat_min = 0;
    c.val_min = 0;
  }
  return c;
}
void UseBackground(const Throw& th, int background, BallDetector& detector) {
  if (!background) return;
  std::vector<cv::Mat> sample;
  for (size_t i = 0; i < th.frames.size() && sample.size() < 25; i += 2) sample.push_back(th.frames[i]);
  static std::map<const Throw*, Background> cache;
  if (!cache.count(&th)) cache[&th] = MedianBackground(sample).value();
  detector.SetBackground(cache[&th]);
}

// The straightforward pipeline; the hue box is the detector's (no wrap in the defaults).
struct Baseline {
  cv::Mat hsv, mask;
  std::vector<std::vector<cv::Point>> contours;
  bool Detect(const cv::Mat& bgr, const DetectorOptions& c, cv::Point2f& centre, float& radius) {
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(c.hue_min_deg / 2, c.sat_min, c.val_min),
                cv::Scalar(c.hue_max_deg / 2, c.sat_max, c.val_max), mask);
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    double best = 0;
    int index = -1;
    for (size_t i = 0; i < contours.size(); ++i) {
      const double a = cv::contourArea(contours[i]);
      if (a > best) best = a, index = static_cast<int>(i);
    }
    if (index < 0) return false;
    cv::minEnclosingCircle(contours[static_cast<size_t>(index)], centre, radius);
    return true;
  }
};

void BM_OpenCvBaseline(benchmark::State& state) {
  const Throw& th = Frames(static_cast<int>(state.range(0)));
  Baseline baseline;
  DetectorOptions config;
  for (auto _ : state) {
    for (const cv::Mat& f : th.frames) {
      cv::Point2f c;
      float r;
      benchmark::DoNotOptimize(baseline.Detect(f, config, c, r));
    }
  }
  state.counters["per_frame"] = benchmark::Counter(static_cast<double>(th.frames.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OpenCvBaseline)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_OursTracked(benchmark::State& state) {
  const Throw& th = Frames(static_cast<int>(state.range(0)));
  BallTracker tracker(Config(static_cast<int>(state.range(1))));
  UseBackground(th, static_cast<int>(state.range(1)), tracker.detector());
  for (auto _ : state) {
    tracker.Reset();  // each pass starts untracked: frame 1 is a full-frame search
    for (size_t i = 0; i < th.frames.size(); ++i) benchmark::DoNotOptimize(tracker.Track(th.frames[i], th.t_ms[i]));
  }
  state.counters["per_frame"] = benchmark::Counter(static_cast<double>(th.frames.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OursTracked)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);

void BM_OursFullFrame(benchmark::State& state) {
  const Throw& th = Frames(static_cast<int>(state.range(0)));
  BallDetector detector(Config(static_cast<int>(state.range(1))));
  UseBackground(th, static_cast<int>(state.range(1)), detector);
  for (auto _ : state)
    for (const cv::Mat& f : th.frames) benchmark::DoNotOptimize(detector.DetectFullFrame(f));
  state.counters["per_frame"] = benchmark::Counter(static_cast<double>(th.frames.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OursFullFrame)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// The window search alone, predicted from the truth of the two previous frames.
void BM_OursWindowOnly(benchmark::State& state) {
  const Throw& th = Frames(static_cast<int>(state.range(0)));
  BallDetector detector;
  for (auto _ : state) {
    for (size_t i = 2; i < th.frames.size(); ++i) {
      ImagePrediction p;
      p.u_px = 2 * th.truth[i - 1].u_px - th.truth[i - 2].u_px;
      p.v_px = 2 * th.truth[i - 1].v_px - th.truth[i - 2].v_px;
      p.radius_px = th.truth[i - 1].radius_px;
      p.margin_px = 2.0 + 0.5 * std::hypot(th.truth[i - 1].u_px - th.truth[i - 2].u_px,
                                           th.truth[i - 1].v_px - th.truth[i - 2].v_px);
      benchmark::DoNotOptimize(detector.DetectInWindow(th.frames[i], p));
    }
  }
  state.counters["per_frame"] = benchmark::Counter(static_cast<double>(th.frames.size() - 2),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OursWindowOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void PrintAccuracy(int which) {
  const Throw& th = Frames(which);
  const size_t n = th.frames.size();
  if (which == 0)
    std::printf("Accuracy on %zu synthetic 1280x1024 frames (radius 5-8 px, blur %.1f-%.1f px, noise sd 3), arg 0:\n", n,
                std::hypot(th.truth.front().blur_du_px, th.truth.front().blur_dv_px),
                std::hypot(th.truth.back().blur_du_px, th.truth.back().blur_dv_px));
  else
    std::printf("Accuracy on %zu rendered 1280x1024 frames of one serve (left camera, radius %.1f-%.1f px, shaded, "
                "4 ms blur, noise sd 2), arg 1:\n", n, th.truth.front().radius_px, th.truth.back().radius_px);
  std::vector<cv::Point2f> base(n);
  std::vector<bool> base_ok(n);
  {
    Baseline b;
    DetectorOptions c;
    double err = 0, rad = 0;
    int found = 0;
    for (size_t i = 0; i < n; ++i) {
      float r = 0;
      base_ok[i] = b.Detect(th.frames[i], c, base[i], r);
      if (!base_ok[i]) continue;
      ++found;
      err += std::hypot(base[i].x - th.truth[i].u_px, base[i].y - th.truth[i].v_px);
      rad += std::abs(r - th.truth[i].radius_px);
    }
    std::printf("  %-34s found %2d/%zu  centre error mean %.3f px  radius error mean %.3f px\n",
                "OpenCV baseline (enclosing circle)", found, n, err / found, rad / found);
  }
  for (int variant = 0; variant < 5; ++variant) {
    // soft moments, mask moments, enclosing circle; soft moments with the background model
    const CentreMethod m = variant == 1 ? CentreMethod::kMaskMoments
                           : variant == 2 ? CentreMethod::kEnclosingCircle
                                          : CentreMethod::kSoftMoments;
    const int background = variant == 3 ? 1 : variant == 4 ? 2 : 0;
    for (int tracked = 1; tracked >= 0; --tracked) {
      DetectorOptions c = Config(background);
      c.centre_method = m;
      BallTracker tracker(c);
      UseBackground(th, background, tracker.detector());
      double err = 0, err_max = 0, rad = 0, diff = 0;
      int found = 0, windowed = 0, both = 0;
      for (size_t i = 0; i < n; ++i) {
        const Detection d = tracked ? tracker.Track(th.frames[i], th.t_ms[i]) : tracker.detector().DetectFullFrame(th.frames[i]);
        if (!d.found) continue;
        ++found;
        windowed += !d.full_frame;
        const double e = std::hypot(d.u_px - th.truth[i].u_px, d.v_px - th.truth[i].v_px);
        err += e;
        err_max = std::max(err_max, e);
        rad += std::abs(d.radius_px - th.truth[i].radius_px);
        if (base_ok[i]) {
          diff += std::hypot(d.u_px - base[i].x, d.v_px - base[i].y);
          ++both;
        }
      }
      char name[64];
      std::snprintf(name, sizeof name, "ours %s%s, %s", ToString(m), background == 2 ? "+bg any colour" : background ? "+bg" : "",
                    tracked ? "tracked" : "full frame");
      std::printf("  %-34s found %2d/%zu  centre error mean %.3f max %.3f px  radius error mean %.3f px  "
                  "|ours - baseline| %.3f px  window hits %d\n",
                  name, found, n, err / found, err_max, rad / found, diff / std::max(both, 1), windowed);
    }
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  PrintAccuracy(0);
  PrintAccuracy(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
