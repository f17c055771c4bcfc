#include <gtest/gtest.h>

#include <cmath>

#include "spinstrike/physics.hpp"

namespace spinstrike {
namespace {

using Eigen::Vector3d;

BallState Ball(Vector3d v, Vector3d w = Vector3d::Zero(), Vector3d p = Vector3d::Zero()) {
  BallState s;
  s.p_m = p;
  s.v_mps = v;
  s.w_radps = w;
  return s;
}

TEST(FlightAcceleration, DragOpposesVelocityWithSpeedSquared) {
  BallModel ball;
  ball.gravity_mps2 = 0.0;
  ball.k_magnus_per_rad = 0.0;
  const Vector3d v(3.0, -4.0, 0.0);
  const Vector3d a = FlightAcceleration(ball, v, Vector3d::Zero());
  EXPECT_NEAR(a.norm(), ball.k_drag_per_m * 25.0, 1e-12);
  EXPECT_NEAR(a.normalized().dot(-v.normalized()), 1.0, 1e-12);
}

TEST(FlightAcceleration, TopspinFlyingTowardMinusYIsPushedDown) {
  BallModel ball;
  ball.gravity_mps2 = 0.0;
  ball.k_drag_per_m = 0.0;
  // Topspin for a ball flying toward -Y: the top of the ball moves forward (-Y), w along +X.
  const Vector3d a_top = FlightAcceleration(ball, {0, -6, 0}, {2 * kPi * 40, 0, 0});
  EXPECT_LT(a_top.z(), 0.0);
  EXPECT_NEAR(a_top.x(), 0.0, 1e-12);
  // |a_M| = k_M w v: 0.002 * 251.3 * 6 = 3.02 m/s^2.
  EXPECT_NEAR(a_top.norm(), 0.002 * 2 * kPi * 40 * 6, 1e-9);
  const Vector3d a_back = FlightAcceleration(ball, {0, -6, 0}, {-2 * kPi * 40, 0, 0});
  EXPECT_GT(a_back.z(), 0.0);
}

TEST(FlightAcceleration, MagnusPartOfAzOverVyIsKmTimesSpin) {
  // PHYSICS.md: with pure top/backspin the Magnus a_z / v_y equals k_M * w_x.
  BallModel ball;
  ball.gravity_mps2 = 0.0;
  ball.k_drag_per_m = 0.0;
  const double w = 2 * kPi * 35;
  const Vector3d a = FlightAcceleration(ball, {0.3, -5.5, 1.2}, {w, 0, 0});
  EXPECT_NEAR(a.z() / -5.5, ball.k_magnus_per_rad * w, 1e-12);
}

TEST(TableBounce, NormalRestitutionIsExact) {
  SurfaceModel table;
  table.restitution = 0.876;
  const ImpactResult r = TableBounce(table, 0.02, Ball({1.0, -4.0, -2.5}, {10, 20, 5}));
  EXPECT_DOUBLE_EQ(r.state.v_mps.z(), 0.876 * 2.5);
}

TEST(TableBounce, AlphaIsCappedAtTwoFifthsAndContactThenRolls) {
  SurfaceModel table;
  table.friction = 0.9;  // large friction: slip ends during contact
  const double r = 0.02;
  const ImpactResult out = TableBounce(table, r, Ball({0.5, -3.0, -3.0}, {30, -10, 0}));
  EXPECT_TRUE(out.rolling);
  EXPECT_DOUBLE_EQ(out.alpha, 0.4);
  const BallState& s = out.state;
  // Rolling: the contact point has no tangential velocity after the bounce.
  EXPECT_NEAR(s.v_mps.x() - r * s.w_radps.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.v_mps.y() + r * s.w_radps.x(), 0.0, 1e-12);
}

TEST(TableBounce, NoSpinSlidingMatchesNakashimaEquations) {
  SurfaceModel table;
  table.restitution = 0.93;
  table.friction = 0.25;
  const double r = 0.02;
  const Vector3d v(0.3, -4.0, -3.2);
  const ImpactResult out = TableBounce(table, r, Ball(v));
  // Written out from Nakashima et al. 2010 (PHYSICS.md) for w = 0.
  const double slip = std::hypot(v.x(), v.y());
  const double alpha = 0.25 * (1 + 0.93) * 3.2 / slip;
  ASSERT_LT(alpha, 0.4);
  EXPECT_FALSE(out.rolling);
  EXPECT_NEAR(out.alpha, alpha, 1e-15);
  EXPECT_NEAR(out.state.v_mps.x(), (1 - alpha) * v.x(), 1e-12);
  EXPECT_NEAR(out.state.v_mps.y(), (1 - alpha) * v.y(), 1e-12);
  EXPECT_NEAR(out.state.v_mps.z(), -0.93 * v.z(), 1e-12);
  EXPECT_NEAR(out.state.w_radps.x(), -(3 * alpha / (2 * r)) * v.y(), 1e-9);
  EXPECT_NEAR(out.state.w_radps.y(), (3 * alpha / (2 * r)) * v.x(), 1e-9);
  EXPECT_DOUBLE_EQ(out.state.w_radps.z(), 0.0);
}

TEST(TableBounce, TopspinRollsAndKeepsSpeedWhileSlidingBouncesLoseTheCoulombLimit) {
  SurfaceModel table;
  const Vector3d v(0, -4.0, -2.0);
  const double w = 2 * kPi * 40;
  const ImpactResult top = TableBounce(table, 0.02, Ball(v, {w, 0, 0}));
  const ImpactResult none = TableBounce(table, 0.02, Ball(v));
  const ImpactResult back = TableBounce(table, 0.02, Ball(v, {-w, 0, 0}));
  EXPECT_TRUE(top.rolling);  // PHYSICS.md: topspin bounces roll, backspin ones slide
  EXPECT_FALSE(back.rolling);
  EXPECT_FALSE(none.rolling);
  EXPECT_LT(top.state.v_mps.y(), none.state.v_mps.y());  // keeps more speed toward -Y
  // While sliding, the tangential impulse is mu times the normal one whatever the spin.
  const double coulomb = table.friction * (1 + table.restitution) * 2.0;
  EXPECT_NEAR(none.state.v_mps.y() - v.y(), coulomb, 1e-12);
  EXPECT_NEAR(back.state.v_mps.y() - v.y(), coulomb, 1e-12);
  // Backspin leaves the table with less backspin than it came with; no spin gains topspin.
  EXPECT_GT(back.state.w_radps.x(), -w);
  EXPECT_GT(none.state.w_radps.x(), 0.0);
}

TEST(TableBounce, EnergyNeverGrows) {
  BallModel ball;
  SurfaceModel table;
  std::uint64_t x = 12345;
  auto next = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  for (int i = 0; i < 20000; ++i) {
    table.restitution = 0.5 + 0.5 * std::abs(next());
    table.friction = std::abs(next());
    const BallState before = Ball({8 * next(), 8 * next(), -0.01 - 8 * std::abs(next())},
                                  {400 * next(), 400 * next(), 400 * next()});
    const ImpactResult after = TableBounce(table, ball.radius_m, before);
    ASSERT_LE(BallEnergyJ(ball, after.state), BallEnergyJ(ball, before) * (1 + 1e-12)) << "case " << i;
  }
}

TEST(SurfaceImpact, MovingRacketReturnsBallAndMatchesTableFormInItsFrame) {
  SurfaceModel racket{0.78, 0.4};
  const Vector3d n = Vector3d(0, 1, 0.3).normalized();
  const Vector3d vr(0, 3.0, 0.5);
  const BallState in = Ball({0.2, -4.0, -0.5}, {100, 0, 20});
  const ImpactResult out = SurfaceImpact(racket, 0.02, in, n, vr);
  EXPECT_GT((out.state.v_mps - vr).dot(n), 0.0);  // separating after the hit
  const double vn_in = (in.v_mps - vr).dot(n);
  EXPECT_NEAR((out.state.v_mps - vr).dot(n), -0.78 * vn_in, 1e-12);
}

TEST(SurfaceImpact, SeparatingBallIsUnchanged) {
  const BallState in = Ball({0, -4, 1.0}, {10, 0, 0});
  const ImpactResult out = TableBounce(SurfaceModel{}, 0.02, in);
  EXPECT_EQ(out.state.v_mps, in.v_mps);
  EXPECT_EQ(out.alpha, 0.0);
}

}  // namespace
}  // namespace spinstrike
