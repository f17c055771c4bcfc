// The whole pipeline per stereo frame, as the robot runs it: ball detection in both
// 1280x1024 images (spinstrike_vision's BallTracker: window search around the prediction,
// full-frame search when untracked), triangulation (spinstrike_params' stereo.yml geometry, the rig's true
// calibration) and the runtime controller's Update (tracking, planning at point 11,
// refinement). Input: frames of one simulated serve of configs/paper-scenario.yml rendered
// by spinstrike_render (motion blur, anti-aliasing, sensor noise), 60 fps, from launch to
// the hitting plane. `allocs` counts heap allocations per frame inside the timed part.
// Run: build/bench/bench_pipeline   (OpenCV single-threaded, as a per-camera thread would)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "spinstrike/fit.hpp"
#include "spinstrike/render.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/vision.hpp"
#include "../tests/common/allocation_counter.hpp"

namespace spinstrike {
namespace {

const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

template <class T>
T Must(Result<T> r) {
  if (!r) {
    std::fprintf(stderr, "bench_pipeline: %s\n", r.error().message.c_str());
    std::exit(1);
  }
  return std::move(*r);
}

// One rendered serve: left/right images per 60 fps frame and the sample times.
struct Scene {
  Scenario scenario;
  StereoRig rig;
  std::vector<cv::Mat> left, right;
  std::vector<double> t_ms;  // the ball's time in the left image (mid-exposure)
  double right_offset_ms = 0;
};

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    s.scenario = Must(LoadScenario(kConfigs + "paper-scenario.yml"));
    s.rig = MakeRig(s.scenario.rig);
    s.right_offset_ms = s.scenario.rig.right_time_offset_ms;
    Rng rng(11);
    SimulatedThrow th;
    do th = LaunchThrow(s.scenario, rng, 100.0);
    while (th.outcome != ServeOutcome::kKept);
    RenderOptions o;
    o.exposure_ms = s.scenario.rig.exposure_ms;
    o.frame_period_ms = 1000.0 / s.scenario.rig.fps;
    const CameraRenderer left = Must(CameraRenderer::Create(s.rig.left, s.scenario.geometry, o));
    const CameraRenderer right = Must(CameraRenderer::Create(s.rig.right, s.scenario.geometry, o));
    const double radius_cm = MToCm(s.scenario.ball.radius_m);
    const int n = o.motion_samples;
    for (long long k = static_cast<long long>(std::ceil(100.0 / o.frame_period_ms));; ++k) {
      const double t = k * o.frame_period_ms;
      if (t > SToMs(th.plane()->t_s)) break;
      s.left.push_back(left.RenderBall(ExposureSamples(&th, t, o.exposure_ms, n), n, radius_cm, 2 * k));
      s.right.push_back(
          right.RenderBall(ExposureSamples(&th, t + s.right_offset_ms, o.exposure_ms, n), n, radius_cm, 2 * k + 1));
      s.t_ms.push_back(t + 0.5 * o.exposure_ms);
    }
    return s;
  }();
  return scene;
}

RuntimeParams Params(bool refine) {
  RuntimeParams p;
  p.regressors = Must(LoadRegressors(kConfigs + "paper-regressors.yml")).regs;
  p.fuzzy = Must(LoadFuzzyParams(kConfigs + "fuzzy-default.yml"));
  p.robot = Must(LoadRobotParams(kConfigs + "robot.yml"));
  p.refine = refine;
  return p;
}

// The robot's per-frame work on stereo frame i: both detections, triangulation, Update.
struct Pipeline {
  BallTracker left, right;
  StereoTriangulator triangulator;
  std::unique_ptr<Controller> controller;
  int found = 0, accepted = 0, planned = 0;

  FrameStatus Frame(const Scene& s, size_t i, double offset_ms) {
    const double t = s.t_ms[i] + offset_ms;
    const Detection dl = left.Track(s.left[i], t);
    const Detection dr = right.Track(s.right[i], t + s.right_offset_ms);
    spinstrike::Frame f;
    f.t_ms = t;
    if (dl.found && dr.found) {
      const StereoPoint p = triangulator.Triangulate(dl.u_px, dl.v_px, dr.u_px, dr.v_px);
      if (p.ok()) f = {t, true, p.world_cm.x(), p.world_cm.y(), p.world_cm.z()};
    }
    found += f.valid;
    const FrameStatus st = controller->Update(f);
    accepted += st == FrameStatus::kAccepted;
    planned += (controller->events() & kEventPlanned) != 0;
    return st;
  }
  void NewThrow() {  // the ball left the images: both trackers start untracked
    left.Reset();
    right.Reset();
  }
};

Pipeline MakePipeline(const Scene& s, bool refine) {
  Pipeline p{BallTracker{}, BallTracker{},
             Must(MakeStereoTriangulator(s.rig.ToCalibration(), TriangulationOptions{})),
             Must(Controller::Create(Params(refine)))};
  return p;
}

// Every frame of the serve from untracked (frame 1: full-frame searches), per frame.
void BM_StereoFrameWholeThrow(benchmark::State& state) {
  const Scene& s = TheScene();
  Pipeline p = MakePipeline(s, state.range(0) != 0);
  // One throw before counting: a fresh tracker sizes its full-frame buffers at its first
  // untracked frame (once per tracker, then reused); the count is the steady state.
  for (size_t i = 0; i < s.t_ms.size(); ++i) p.Frame(s, i, -10000.0);
  p.found = p.accepted = p.planned = 0;
  double offset = 0;
  // Counted around the throws only: Google Benchmark's loop allocates once per run itself.
  long long allocations = 0;
  for (auto _ : state) {
    const long long before = test::Allocations();
    p.NewThrow();
    for (size_t i = 0; i < s.t_ms.size(); ++i) benchmark::DoNotOptimize(p.Frame(s, i, offset));
    allocations += test::Allocations() - before;
    offset += 10000.0;
  }
  const double frames = static_cast<double>(s.t_ms.size());
  state.counters["per_frame"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(allocations) / frames,
                                                benchmark::Counter::kAvgIterations);
  state.counters["frames"] = frames;
  state.counters["found"] = p.found / (frames * static_cast<double>(state.iterations()));
  state.SetLabel(state.range(0) ? "refine" : "no refine");
}
BENCHMARK(BM_StereoFrameWholeThrow)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A tracked stereo frame (the window search in both images), one per iteration; the first
// three frames of each pass (untracked: full-frame searches) run with the timer paused.
void BM_StereoFrameTracked(benchmark::State& state) {
  const Scene& s = TheScene();
  Pipeline p = MakePipeline(s, state.range(0) != 0);
  constexpr size_t kWarm = 3;
  size_t i = s.t_ms.size();
  double offset = 0;
  long long allocs = 0;
  for (auto _ : state) {
    if (i == s.t_ms.size()) {
      state.PauseTiming();
      offset += 10000.0;
      p.NewThrow();
      for (i = 0; i < kWarm; ++i) p.Frame(s, i, offset);
      state.ResumeTiming();
    }
    const long long before = test::Allocations();
    benchmark::DoNotOptimize(p.Frame(s, i++, offset));
    allocs += test::Allocations() - before;
  }
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(allocs), benchmark::Counter::kAvgIterations);
  state.SetLabel(state.range(0) ? "refine" : "no refine");
}
BENCHMARK(BM_StereoFrameTracked)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The stages of a tracked frame alone: one camera's window search, one triangulation.
void BM_DetectTracked(benchmark::State& state) {
  const Scene& s = TheScene();
  BallTracker tracker;
  size_t i = s.t_ms.size();
  double offset = 0;
  for (auto _ : state) {
    if (i == s.t_ms.size()) {
      state.PauseTiming();
      offset += 10000.0;
      tracker.Reset();
      for (i = 0; i < 3; ++i) tracker.Track(s.left[i], s.t_ms[i] + offset);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tracker.Track(s.left[i], s.t_ms[i] + offset));
    ++i;
  }
  state.SetLabel("one camera");
}
BENCHMARK(BM_DetectTracked)->Unit(benchmark::kMicrosecond);

void BM_Triangulate(benchmark::State& state) {
  const Scene& s = TheScene();
  const StereoTriangulator tri = Must(MakeStereoTriangulator(s.rig.ToCalibration(), TriangulationOptions{}));
  const Eigen::Vector2d l = s.rig.left.Project(Eigen::Vector3d(10, 150, 40));
  const Eigen::Vector2d r = s.rig.right.Project(Eigen::Vector3d(10, 150, 40));
  const long long before = test::Allocations();
  for (auto _ : state) benchmark::DoNotOptimize(tri.Triangulate(l.x(), l.y(), r.x(), r.y()));
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(test::Allocations() - before),
                                                benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Triangulate);

// What the pipeline made of the serve (printed once, before the timings).
void PrintScene() {
  const Scene& s = TheScene();
  Pipeline p = MakePipeline(s, true);
  for (size_t i = 0; i < s.t_ms.size(); ++i) p.Frame(s, i, 0.0);
  const StrikeCommand& c = p.controller->command();
  std::printf("Rendered serve: %zu stereo frames 1280x1024 at 60 fps; triangulated %d, accepted %d, planned %d; "
              "command: spin %s, x_hp %.1f cm, z_hp %.1f cm, t_h %.1f ms (%s)\n",
              s.t_ms.size(), p.found, p.accepted, p.planned, ToString(c.spin), c.refined.x_hp_cm, c.refined.z_hp_cm,
              c.refined.t_h_ms, ToString(p.controller->state()));
  std::fflush(stdout);
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  spinstrike::PrintScene();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
