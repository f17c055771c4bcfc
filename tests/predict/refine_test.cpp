// Progressive refinement: commits at the deadline and converges on the true crossing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

struct Throw {
  std::vector<WorldPoint> points;
  double x_cm, z_cm, t_ms;
};

Throw Simulated(const PhysicsParams& p, const BallState& s, double noise_cm, std::uint64_t seed) {
  FlightOptions o;
  o.step_s = 0.25e-3;
  const FlightPath path = FlightPath::Integrate(p.ball, p.table, p.geometry, s, 0.0, o);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  Throw t{{}, MToCm(plane->before.p_m.x()), MToCm(plane->before.p_m.z()), SToMs(plane->t_s)};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_cm);
  for (double tm = 0; tm < t.t_ms; tm += 1000.0 / 60.0) {
    const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(MsToS(tm)).p_m;
    t.points.push_back({tm, q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
  }
  return t;
}

Regressors Regs() {
  Regressors r;
  r.physics.ball.k_drag_per_m = 0.14;
  r.physics.ball.k_magnus_per_rad = 0.002;
  r.physics.table.restitution = 0.9;
  r.physics.table.friction = 0.25;
  return r;
}

TEST(RefiningPredictor, CommitsOnceContactIsWithinTheDeadlineAndThenIgnoresPoints) {
  const Regressors regs = Regs();
  BallState s;
  s.p_m = {0.0, 3.0, 0.4};
  s.v_mps = {0.05, -6.9, 1.3};
  s.w_radps = {250, 0, 0};
  // Mean |error| over noisy repetitions of one serve (0.2 cm noise per axis).
  double ez = 0, ex = 0, et = 0;
  const int reps = 20;
  for (int k = 0; k < reps; ++k) {
    const Throw t = Simulated(regs.physics, s, 0.2, 3 + static_cast<std::uint64_t>(k));
    RefiningPredictor rp(regs, SpinClass::kTop);
    RefiningPredictor::Update last;
    size_t i = 0;
    for (; i < t.points.size() && !rp.committed(); ++i) {
      last = rp.AddPoint(t.points[i]);
      if (i + 1 < 11) {
        EXPECT_FALSE(last.ok);
      }
    }
    ASSERT_TRUE(rp.committed());
    EXPECT_LE(last.t_contact_ms - last.t_latest_ms, regs.refine.deadline_ms);
    EXPECT_GT(t.t_ms - last.t_latest_ms, regs.refine.deadline_ms - 40.0);  // not long before
    EXPECT_TRUE(last.post_bounce);
    ez += std::abs(last.prediction.z_hp_cm - t.z_cm) / reps;
    ex += std::abs(last.prediction.x_hp_cm - t.x_cm) / reps;
    et += std::abs(last.t_contact_ms - t.t_ms) / reps;
    // Later points change nothing.
    const RefiningPredictor::Update after = rp.AddPoint(t.points[i]);
    EXPECT_EQ(after.t_latest_ms, last.t_latest_ms);
  }
  EXPECT_LT(ez, 0.7);
  EXPECT_LT(ex, 0.7);
  EXPECT_LT(et, 2.0);
}

TEST(RefiningPredictor, BackspinWithAnUnknownSpinStillConvergesAfterTheBounce) {
  const Regressors regs = Regs();
  BallState s;
  s.p_m = {0.0, 3.0, 0.4};
  s.v_mps = {-0.1, -6.3, 1.1};
  s.w_radps = {-230, 15, 10};
  const Throw t = Simulated(regs.physics, s, 0.2, 5);
  RefiningPredictor rp(regs, SpinClass::kBack);
  for (const auto& p : t.points)
    if (!rp.committed()) rp.AddPoint(p);
  const auto& u = rp.latest();
  ASSERT_TRUE(u.ok);
  EXPECT_NEAR(u.prediction.z_hp_cm, t.z_cm, 0.7);
  EXPECT_NEAR(u.prediction.x_hp_cm, t.x_cm, 0.7);
  EXPECT_NEAR(u.t_contact_ms, t.t_ms, 2.0);
}

TEST(RefiningPredictor, IgnoresPointsOutOfTimeOrder) {
  const Regressors regs = Regs();
  RefiningPredictor rp(regs, SpinClass::kTop);
  rp.AddPoint({10, 0, 300, 40});
  const auto u = rp.AddPoint({5, 0, 290, 40});
  EXPECT_FALSE(u.ok);
  rp.Reset();
  EXPECT_FALSE(rp.latest().ok);
}

}  // namespace
}  // namespace spinstrike
