// Prediction time per throw for each predictor (60 fps frame = 16.7 ms; target < 1 ms).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

struct Fixture {
  Regressors regs;
  std::vector<WorldPoint> points;  // a whole noisy throw at 60 fps
  PlaneFeatures features;
  Fixture() {
    regs.physics.ball.k_drag_per_m = 0.14;
    regs.physics.ball.k_magnus_per_rad = 0.002;
    regs.physics.table.restitution = 0.9;
    for (int c = 0; c < 2; ++c) {
      regs.has_class[static_cast<size_t>(c)] = true;
      ClassModels& m = regs.models[static_cast<size_t>(c)];
      m.paper_z_hp = {PaperFeatures(), {34.3083, 0.256, -0.016, 0.028, -0.007, -0.379}, {}};
      m.paper_t_h = {PaperFeatures(), {134.079, 0.261, 2.148, 0.006, -0.162, -0.334}, {}};
      m.hybrid_z_hp = {{Feature::kZPhys, Feature::kTPhys, Feature::kKwx}, {0.1, 1.0, 0.001, 0.2}, {}};
      m.hybrid_t_h = {{Feature::kZPhys, Feature::kTPhys, Feature::kKwx}, {0.1, 0.001, 1.0, 2.0}, {}};
      m.hybrid_x_hp = {{Feature::kXPhys, Feature::kXEq6}, {0.0, 0.8, 0.2}, {}};
    }
    BallState s;
    s.p_m = {0.0, 3.0, 0.4};
    s.v_mps = {0.05, -6.9, 1.3};
    s.w_radps = {250, 0, 0};
    FlightOptions o;
    const FlightPath path = FlightPath::Integrate(regs.physics.ball, regs.physics.table, regs.physics.geometry, s, 0, o);
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 0.3);
    for (double t = 0; t < SToMs(path.Find(FlightEventType::kHittingPlane)->t_s); t += 1000.0 / 60.0) {
      const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(MsToS(t)).p_m;
      points.push_back({t, q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
    }
    features = {points[1].x_cm, points[1].y_cm, points[1].z_cm, points[10].x_cm, points[10].y_cm, points[10].z_cm,
                5.0, -650.0, 80.0, -300.0, 0.46};
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

void BM_PaperPredictor(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state) {
    const FeatureVector x = MakeFeatures(f.features, -42.0, nullptr);
    benchmark::DoNotOptimize(PredictPaper(f.regs, SpinClass::kTop, x));
  }
}
BENCHMARK(BM_PaperPredictor);

void BM_PhysicsPredictor(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state)
    benchmark::DoNotOptimize(PredictPhysics(f.regs, f.points.data(), static_cast<int>(f.points.size())));
}
BENCHMARK(BM_PhysicsPredictor)->Unit(benchmark::kMicrosecond);

void BM_HybridPredictor(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state) {
    const PhysicsPrediction ph = PredictPhysics(f.regs, f.points.data(), static_cast<int>(f.points.size()));
    const FeatureVector x = MakeFeatures(f.features, -42.0, &ph);
    benchmark::DoNotOptimize(PredictHybrid(f.regs, SpinClass::kTop, x));
  }
}
BENCHMARK(BM_HybridPredictor)->Unit(benchmark::kMicrosecond);

// The refinement's worst single update (a refit with every point up to the deadline) and a
// whole throw (all updates from point 11 to the commit).
void BM_RefinedWholeThrow(benchmark::State& state) {
  const Fixture& f = F();
  RefiningPredictor rp(f.regs, SpinClass::kTop);
  int updates = 0;
  for (auto _ : state) {
    rp.Reset();
    for (const auto& p : f.points) {
      if (rp.committed()) break;
      benchmark::DoNotOptimize(rp.AddPoint(p));
      ++updates;
    }
  }
  state.counters["updates_per_throw"] = benchmark::Counter(updates, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RefinedWholeThrow)->Unit(benchmark::kMicrosecond);

void BM_PropagateToPlane(benchmark::State& state) {
  const Fixture& f = F();
  BallState s;
  s.p_m = {0.0, 2.0, 0.5};
  s.v_mps = {0.05, -6.5, 0.3};
  s.w_radps = {250, 0, 0};
  for (auto _ : state) benchmark::DoNotOptimize(PropagateToPlane(f.regs.physics, s, 0.0, -42.0));
}
BENCHMARK(BM_PropagateToPlane)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace spinstrike

BENCHMARK_MAIN();
