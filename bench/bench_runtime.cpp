// Benchmarks of the runtime controller (spinstrike/runtime.hpp). Every benchmark reports
// `allocs`: heap allocations per iteration inside the timed loop, counted by the global
// operator new of tests/common/allocation_counter.cpp (must be 0: the per-frame path
// allocates nothing).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <type_traits>

#include "spinstrike/fit.hpp"
#include "spinstrike/runtime.hpp"
#include "../tests/common/allocation_counter.hpp"
#include "../tests/common/shipped_params.hpp"
#include "../tests/common/simple_stereo.hpp"
#include "../tests/common/lfg_like_rig.hpp"

namespace spinstrike {
namespace {


RuntimeParams Params(PredictorKind primary, bool refine) {
  RuntimeParams p = test::ShippedRuntimeParams(primary == PredictorKind::kHybrid ? PredictorKind::kPaper : primary,
                                               refine, /*all_predictors=*/false);
  if (primary == PredictorKind::kHybrid) {
    // The shipped regressors have no hybrid models (fit-regressors writes them): models of
    // the hybrid's shape (its features, fitted-looking coefficients) cost what fitted ones do.
    for (ClassModels& m : p.regressors.models) {
      m.hybrid_z_hp = {{Feature::kZPhys, Feature::kTPhys, Feature::kKwx, Feature::kZ11, Feature::kVz11, Feature::kVy11,
                        Feature::kAzVy11},
                       {0.5, 0.9, 0.01, -6.0, 0.3, -0.05, -0.03, 6.0}, {}};
      m.hybrid_t_h = {{Feature::kZPhys, Feature::kTPhys, Feature::kKwx, Feature::kZ11, Feature::kVz11, Feature::kVy11,
                       Feature::kAzVy11},
                      {10.0, -0.2, 0.9, 90.0, -5.0, 1.1, 0.6, -100.0}, {}};
      m.hybrid_x_hp = {{Feature::kXPhys, Feature::kXEq6, Feature::kKwz, Feature::kKwy}, {0.0, 0.6, 0.4, 50.0, -2.0}, {}};
    }
    p.regressors.primary = PredictorKind::kHybrid;
  }
  return p;
}

// A topspin serve sampled every dt_ms from t0_ms until it passes the hitting plane.
std::vector<Frame> Flight(const RuntimeParams& params, double t0_ms, double dt_ms) {
  BallState s;
  s.p_m = {0.1, 2.6, 0.3};
  s.v_mps = {-0.1, -6.0, 1.0};
  s.w_radps = {150, 0, 0};
  const PhysicsParams& ph = params.regressors.physics;
  const PlaneCrossing c = PropagateToPlane(ph, s, t0_ms, params.regressors.y_hp_cm);
  std::vector<Frame> frames;
  for (double t = t0_ms; t < c.t_ms; t += dt_ms) {
    Eigen::Vector3d p;
    PositionsAt(ph, s, t0_ms, &t, 1, &p, BounceMode::kTable, 1.0);
    frames.push_back({t, true, p.x(), p.y(), p.z()});
  }
  return frames;
}

void Report(benchmark::State& state, long long allocations) {
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(allocations),
                                                benchmark::Counter::kAvgIterations);
}

// Tracking frames (gating and the buffers, no planning): 240 fps frames of one flight cut
// before the feature point, the log restarting after a gap (a new throw: the candidate
// pool and the three-point start) when it ends. `frames` are Frame (3-D points, Update) or
// StereoFrame (pixels, UpdateStereo).
template <typename F>
void TrackingLoop(benchmark::State& state, Controller& ctl, const std::vector<F>& frames, const char* label) {
  size_t i = 0;
  double offset = 0;
  const long long before = test::Allocations();
  for (auto _ : state) {
    F f = frames[i];
    f.t_ms += offset;
    if constexpr (std::is_same_v<F, StereoFrame>) benchmark::DoNotOptimize(ctl.UpdateStereo(f));
    else benchmark::DoNotOptimize(ctl.Update(f));
    if (++i == frames.size()) {
      i = 0;
      offset += 1000.0;
    }
  }
  Report(state, test::Allocations() - before);
  state.SetLabel(label);
}

std::vector<Frame> TrackingFlight(const RuntimeParams& p) {
  std::vector<Frame> flight = Flight(p, 0.0, 1000.0 / 240.0);
  flight.resize(static_cast<size_t>(p.regressors.feature_point - 1));
  return flight;
}

void BM_UpdateTracking(benchmark::State& state) {
  const RuntimeParams p = Params(PredictorKind::kPaper, false);
  auto c = Controller::Create(p);
  TrackingLoop(state, **c, TrackingFlight(p), "frame");
}
BENCHMARK(BM_UpdateTracking);

// The same frames as stereo pixel detections (tests/common/simple_stereo.hpp): the
// triangulation in the controller, then the tracking frame.
void BM_UpdateStereoTracking(benchmark::State& state) {
  RuntimeParams p = Params(PredictorKind::kPaper, false);
  p.stereo = test::SimpleStereoGeometry();
  auto c = Controller::Create(p);
  std::vector<StereoFrame> frames;
  for (const Frame& f : TrackingFlight(p)) {
    const Eigen::Vector3d w(f.x_cm, f.y_cm, f.z_cm);
    const Eigen::Vector2d l = test::ProjectSimple(*p.stereo, w, false), r = test::ProjectSimple(*p.stereo, w, true);
    frames.push_back({f.t_ms, l.x(), l.y(), r.x(), r.y()});
  }
  TrackingLoop(state, **c, frames, "stereo frame");
}
BENCHMARK(BM_UpdateStereoTracking);

// The planning step at point 11: features, spin class, the predictor(s), fuzzy tilt,
// kinematics.
void BM_Plan(benchmark::State& state, PredictorKind kind) {
  const RuntimeParams p = Params(kind, false);
  auto c = Controller::Create(p);
  const std::vector<Frame> flight = Flight(p, 0.0, 1000.0 / 60.0);
  std::vector<WorldPoint> pts;
  for (const Frame& f : flight) pts.push_back({f.t_ms, f.x_cm, f.y_cm, f.z_cm});
  const long long before = test::Allocations();
  for (auto _ : state) {
    StrikeCommand cmd = (*c)->Plan(pts.data(), 11);
    benchmark::DoNotOptimize(cmd);
  }
  Report(state, test::Allocations() - before);
}
BENCHMARK_CAPTURE(BM_Plan, paper_regressors, PredictorKind::kPaper)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Plan, physics, PredictorKind::kPhysics)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Plan, hybrid, PredictorKind::kHybrid)->Unit(benchmark::kMicrosecond);

// What Plan saves by fitting once (baseline in the same process): the point-11 features and
// the spin class as two fits (ComputeFeatures, then ClassifySpin on the same 11 points, the
// controller until 2026-12-16) against one fit serving both (ClassifySpin(fit)).
void BM_PointElevenFits(benchmark::State& state, bool shared) {
  const RuntimeParams p = Params(PredictorKind::kPaper, false);
  const std::vector<Frame> flight = Flight(p, 0.0, 1000.0 / 60.0);
  std::vector<WorldPoint> pts;
  for (const Frame& f : flight) pts.push_back({f.t_ms, f.x_cm, f.y_cm, f.z_cm});
  const long long before = test::Allocations();
  for (auto _ : state) {
    PointFeatures f;
    DragFit fit;
    benchmark::DoNotOptimize(ComputeFeatures(pts.data(), 11, p.features, &f, &fit));
    SpinResult spin = shared ? ClassifySpin(fit, p.spin) : ClassifySpin(pts.data(), 11, p.spin);
    benchmark::DoNotOptimize(spin);
  }
  Report(state, test::Allocations() - before);
}
BENCHMARK_CAPTURE(BM_PointElevenFits, two_fits_baseline, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PointElevenFits, one_shared_fit, true)->Unit(benchmark::kMicrosecond);

// Every frame of a whole 60 fps throw through Update without refinement (tracking frames
// and the one planning frame), per frame.
void BM_UpdateThrowPerFrame(benchmark::State& state) {
  const RuntimeParams p = Params(PredictorKind::kPaper, false);
  auto c = Controller::Create(p);
  Controller& ctl = **c;
  const std::vector<Frame> flight = Flight(p, 0.0, 1000.0 / 60.0);
  double offset = 0;
  size_t i = 0;
  const long long before = test::Allocations();
  for (auto _ : state) {
    Frame f = flight[i];
    f.t_ms += offset;
    benchmark::DoNotOptimize(ctl.Update(f));
    if (++i == flight.size()) {
      i = 0;
      offset += 1000.0;
    }
  }
  Report(state, test::Allocations() - before);
  state.counters["frames"] = static_cast<double>(flight.size());
  state.SetLabel("frame");
}
BENCHMARK(BM_UpdateThrowPerFrame);

// A whole 60 fps throw through Update with refinement (a physics fit per frame after
// point 11 until the commit), per throw; `frames` per throw as a counter.
void BM_ThrowRefined(benchmark::State& state) {
  const RuntimeParams p = Params(PredictorKind::kPaper, true);
  auto c = Controller::Create(p);
  Controller& ctl = **c;
  const std::vector<Frame> flight = Flight(p, 0.0, 1000.0 / 60.0);
  double offset = 0;
  const long long before = test::Allocations();
  for (auto _ : state) {
    for (Frame f : flight) {
      f.t_ms += offset;
      benchmark::DoNotOptimize(ctl.Update(f));
    }
    offset += 1000.0;
  }
  Report(state, test::Allocations() - before);
  state.counters["frames"] = static_cast<double>(flight.size());
}
BENCHMARK(BM_ThrowRefined)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------
// Free-running cameras (UpdateCamera): three cameras placed like the lfg rig at 170, 165 and
// 175 Hz with their own phases, the serve of Flight() seen by each (exact pixels).

struct CameraRow {
  int camera;
  double t_ms, u, v;
};

RigGeometry BenchRig() { return test::LfgLikeRig(3); }

// The detections of the serve from t0_ms until it passes the hitting plane, in time order.
std::vector<CameraRow> CameraFlight(const RuntimeParams& p, const RigGeometry& rig, double t0_ms) {
  const std::vector<Frame> fine = Flight(p, t0_ms, 0.1);
  const double fps[3] = {170, 165, 175}, phase[3] = {0.0, 1.7, 3.1};
  std::vector<CameraRow> rows;
  for (int c = 0; c < 3; ++c) {
    auto lens = LensModel::Create(rig.cameras[static_cast<size_t>(c)].K, rig.cameras[static_cast<size_t>(c)].D, "K", "D");
    for (int k = 0;; ++k) {
      const double t = t0_ms + phase[c] + k * 1000.0 / fps[c];
      const size_t i = static_cast<size_t>((t - t0_ms) / 0.1);
      if (i >= fine.size()) break;
      Eigen::Vector2d uv;
      if (ProjectWorld(rig.cameras[static_cast<size_t>(c)], *lens, {fine[i].x_cm, fine[i].y_cm, fine[i].z_cm}, &uv))
        rows.push_back({c, fine[i].t_ms, uv.x(), uv.y()});
    }
  }
  std::sort(rows.begin(), rows.end(), [](const CameraRow& a, const CameraRow& b) { return a.t_ms < b.t_ms; });
  return rows;
}

// Per detection while tracking (no planning): the serve's detections before its point 11,
// the log restarting after a gap when they end (as BM_UpdateTracking). Beside it in the
// same process: BM_UpdateTracking (a 3-D point) and BM_UpdateStereoTracking (a stereo pair).
void BM_UpdateCameraTracking(benchmark::State& state) {
  RuntimeParams p = Params(PredictorKind::kPaper, false);
  p.rig = BenchRig();
  auto c = Controller::Create(p);
  Controller& ctl = **c;
  std::vector<CameraRow> rows = CameraFlight(p, *p.rig, 0.0);
  // Up to 3 grid points before the feature point (11 at 60 Hz from the first detection).
  const double t_cut = rows.front().t_ms + (p.regressors.feature_point - 2) * 1000.0 / 60.0;
  rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const CameraRow& r) { return r.t_ms > t_cut; }), rows.end());
  size_t i = 0;
  double offset = 0;
  long long points = 0;
  const long long before = test::Allocations();
  for (auto _ : state) {
    const CameraRow& r = rows[i];
    benchmark::DoNotOptimize(ctl.UpdateCamera(r.camera, r.t_ms + offset, r.u, r.v));
    points += ctl.rig_point_count();
    if (++i == rows.size()) {
      i = 0;
      offset += 1000.0;
    }
  }
  Report(state, test::Allocations() - before);
  state.counters["points_per_detection"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
  state.SetLabel("camera detection");
}
BENCHMARK(BM_UpdateCameraTracking);

// A throw's plan from camera detections: the UpdateCamera call that completes the feature
// point (its grid point's triangulation, tracking, the planning step), timed alone; the
// detections before it are fed untimed after a Reset.
void BM_UpdateCameraPlan(benchmark::State& state, PredictorKind kind) {
  RuntimeParams p = Params(kind, false);
  p.rig = BenchRig();
  auto c = Controller::Create(p);
  Controller& ctl = **c;
  const std::vector<CameraRow> rows = CameraFlight(p, *p.rig, 0.0);
  // Find the planning detection once.
  size_t plan_at = rows.size();
  for (size_t i = 0; i < rows.size() && plan_at == rows.size(); ++i) {
    ctl.UpdateCamera(rows[i].camera, rows[i].t_ms, rows[i].u, rows[i].v);
    if (ctl.events() & kEventPlanned) plan_at = i;
  }
  if (plan_at == rows.size()) {
    state.SkipWithError("the serve was not planned");
    return;
  }
  long long allocations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ctl.Reset();
    for (size_t i = 0; i < plan_at; ++i) ctl.UpdateCamera(rows[i].camera, rows[i].t_ms, rows[i].u, rows[i].v);
    const long long before = test::Allocations();
    state.ResumeTiming();
    benchmark::DoNotOptimize(ctl.UpdateCamera(rows[plan_at].camera, rows[plan_at].t_ms, rows[plan_at].u, rows[plan_at].v));
    state.PauseTiming();
    allocations += test::Allocations() - before;
    if (!(ctl.events() & kEventPlanned)) state.SkipWithError("no plan");
    state.ResumeTiming();
  }
  Report(state, allocations);
  state.counters["detections_before"] = static_cast<double>(plan_at);
}
BENCHMARK_CAPTURE(BM_UpdateCameraPlan, paper_regressors, PredictorKind::kPaper)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_UpdateCameraPlan, hybrid, PredictorKind::kHybrid)->Unit(benchmark::kMicrosecond);

// Every detection of a throw from the first to the plan, per throw (the whole cost of the
// camera path up to the strike command).
void BM_CameraThrowToPlan(benchmark::State& state) {
  RuntimeParams p = Params(PredictorKind::kPaper, false);
  p.rig = BenchRig();
  auto c = Controller::Create(p);
  Controller& ctl = **c;
  const std::vector<CameraRow> rows = CameraFlight(p, *p.rig, 0.0);
  const long long before = test::Allocations();
  long long detections = 0;
  for (auto _ : state) {
    ctl.Reset();
    for (const CameraRow& r : rows) {
      ++detections;
      ctl.UpdateCamera(r.camera, r.t_ms, r.u, r.v);
      if (ctl.events() & kEventPlanned) break;
    }
  }
  Report(state, test::Allocations() - before);
  state.counters["detections"] = benchmark::Counter(static_cast<double>(detections), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CameraThrowToPlan)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace spinstrike

BENCHMARK_MAIN();
