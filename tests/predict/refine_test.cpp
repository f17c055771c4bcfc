// Progressive refinement: commits at the deadline and converges on the true crossing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

struct Throw {
  std::vector<WorldPoint> points;
  double x_cm, z_cm, t_ms;
};

Throw Simulated(const PhysicsParams& p, const BallState& s, double noise_cm, std::uint64_t seed,
                double y_hp_m = -0.42) {
  FlightOptions o;
  o.step_s = 0.25e-3;
  o.hitting_plane_y_m = y_hp_m;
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

// A served ball: first bounce on the server's half, the second on the robot's, in a world
// whose bounce is not the model's (e 0.85 / mu 0.2 against 0.9 / 0.25). Each bounce's
// model error is measured away by the fit of the points after it; a fit across the second
// bounce (one post-bounce segment) is tens of cm off.
TEST(RefiningPredictor, AServedBallIsRefinedThroughBothBounces) {
  Regressors regs = Regs();
  regs.y_hp_cm = 20;  // inside the end line, as for the recorded real flights
  PhysicsParams world = regs.physics;
  world.table.restitution = 0.85;
  world.table.friction = 0.2;
  BallState s;
  s.p_m = {0.1, 3.1, 0.35};
  s.v_mps = {-0.2, -4.2, 0.2};
  s.w_radps = {120, 0, -40};
  FlightOptions fo;
  fo.step_s = 0.25e-3;
  fo.hitting_plane_y_m = CmToM(regs.y_hp_cm);
  const FlightPath path = FlightPath::Integrate(world.ball, world.table, world.geometry, s, 0.0, fo);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  ASSERT_NE(plane, nullptr);
  std::vector<double> bounce_y;
  for (const FlightEvent& e : path.events())
    if (e.type == FlightEventType::kTableBounce && e.t_s < plane->t_s) bounce_y.push_back(e.before.p_m.y());
  for (double y : bounce_y) std::printf("bounce y %.2f\n", y);
  ASSERT_EQ(bounce_y.size(), 2u);
  EXPECT_GT(bounce_y[0], 0.5 * world.geometry.length_m);  // on the server's half
  EXPECT_LT(bounce_y[1], 0.5 * world.geometry.length_m);
  double ez = 0, ex = 0, et = 0;
  const int reps = 10;
  for (int k = 0; k < reps; ++k) {
    const Throw t = Simulated(world, s, 0.2, 40 + static_cast<std::uint64_t>(k), CmToM(regs.y_hp_cm));
    RefiningPredictor rp(regs, SpinClass::kTop);
    for (const auto& p : t.points)
      if (!rp.committed()) rp.AddPoint(p);
    const auto& u = rp.latest();
    ASSERT_TRUE(u.ok);
    EXPECT_TRUE(u.post_bounce);
    ez += std::abs(u.prediction.z_hp_cm - t.z_cm) / reps;
    ex += std::abs(u.prediction.x_hp_cm - t.x_cm) / reps;
    et += std::abs(u.t_contact_ms - t.t_ms) / reps;
  }
  std::printf("served ball, refined at the commit: z %.2f cm, x %.2f cm, T %.2f ms\n", ez, ex, et);
  EXPECT_LT(ez, 0.7);
  EXPECT_LT(ex, 0.7);
  EXPECT_LT(et, 2.0);
}

// The model's bounce turns a backspin ball back toward the launcher (friction 0.6: its flight
// never reaches the plane) where the world's (friction 0.1) lets it go on: once the bounce is
// known, the measured points after it still refine, instead of the prediction freezing at
// the last one the model could make.
TEST(RefiningPredictor, RefinesAfterABounceTheModelGetsWrong) {
  Regressors regs = Regs();
  regs.physics.table.friction = 0.6;
  PhysicsParams world = regs.physics;
  world.table.friction = 0.1;
  BallState s;
  s.p_m = {0.0, 3.0, 0.4};
  s.v_mps = {0.0, -5.0, 0.8};
  s.w_radps = {-320, 0, 0};
  const Throw t = Simulated(world, s, 0.2, 9);
  // Precondition: from the true state the model misses the plane, the world does not.
  FlightOptions fo;
  fo.step_s = 0.25e-3;
  const FlightPath path = FlightPath::Integrate(world.ball, world.table, world.geometry, s, 0.0, fo);
  ASSERT_FALSE(PropagateToPlane(regs.physics, path.StateAt(0.2), 200.0, regs.y_hp_cm, 1.0, 2000.0, kPredictionBounce).ok);
  RefiningPredictor rp(regs, SpinClass::kBack);
  RefiningPredictor::Update u;
  for (const auto& p : t.points)
    if (!rp.committed()) u = rp.AddPoint(p);
  ASSERT_TRUE(rp.latest().ok);
  EXPECT_TRUE(rp.latest().post_bounce);
  EXPECT_NEAR(rp.latest().prediction.z_hp_cm, t.z_cm, 1.0);
  EXPECT_NEAR(rp.latest().t_contact_ms, t.t_ms, 3.0);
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
