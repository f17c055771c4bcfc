#include <gtest/gtest.h>

#include <cmath>

#include "spinstrike/physics.hpp"

namespace spinstrike {
namespace {

using Eigen::Vector3d;

BallState Launch(Vector3d p, Vector3d v, Vector3d w = Vector3d::Zero()) {
  BallState s;
  s.p_m = p;
  s.v_mps = v;
  s.w_radps = w;
  return s;
}

FlightOptions Options(double step_s = 0.5e-3) {
  FlightOptions o;
  o.step_s = step_s;
  o.max_duration_s = 2.0;
  o.hitting_plane_y_m = -0.42;
  return o;
}

TEST(FlightPath, DragAndSpinFreeFlightIsTheClosedFormParabola) {
  BallModel ball;
  ball.k_drag_per_m = 0.0;
  ball.k_magnus_per_rad = 0.0;
  TableGeometry geom;
  geom.floor_z_m = -100.0;  // nothing in the way
  const BallState s0 = Launch({0.1, 3.0, 5.0}, {0.4, -6.0, 2.0});
  FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, geom, s0, 0.0, Options(1e-3));
  for (double t : {0.0, 0.0123, 0.3337, 0.61, 0.9}) {
    const BallState s = path.StateAt(t);
    const Vector3d expect = s0.p_m + s0.v_mps * t + Vector3d(0, 0, -0.5 * ball.gravity_mps2 * t * t);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.p_m[i], expect[i], 1e-6 * std::max(1.0, std::abs(expect[i])));
  }
  // The hitting-plane crossing is located, not snapped: y(t*) = -0.42 exactly.
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  ASSERT_NE(plane, nullptr);
  EXPECT_NEAR(plane->t_s, (3.0 + 0.42) / 6.0, 1e-10);
  EXPECT_NEAR(plane->before.p_m.y(), -0.42, 1e-10);
}

TEST(FlightPath, DragOnlyFlightAgreesWithAHundredTimesFinerStep) {
  BallModel ball;
  ball.k_magnus_per_rad = 0.0;
  TableGeometry geom;
  geom.floor_z_m = -100.0;
  const BallState s0 = Launch({0.0, 3.0, 5.0}, {0.3, -7.0, 1.5});
  FlightPath coarse = FlightPath::Integrate(ball, SurfaceModel{}, geom, s0, 0.0, Options(1e-3));
  FlightPath fine = FlightPath::Integrate(ball, SurfaceModel{}, geom, s0, 0.0, Options(1e-5));
  for (double t : {0.1, 0.25, 0.5, 0.7}) {
    const Vector3d a = coarse.StateAt(t).p_m, b = fine.StateAt(t).p_m;
    EXPECT_LT((a - b).norm(), 1e-9) << "t = " << t;
  }
  EXPECT_NEAR(coarse.Find(FlightEventType::kHittingPlane)->t_s, fine.Find(FlightEventType::kHittingPlane)->t_s, 1e-10);
}

TEST(FlightPath, TableContactIsLocatedAtBallRadius) {
  BallModel ball;
  const BallState s0 = Launch({0.0, 1.2, 0.3}, {0.0, -5.0, 0.0}, {250, 0, 0});
  FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, TableGeometry{}, s0, 0.0, Options());
  const FlightEvent* bounce = path.Find(FlightEventType::kTableBounce);
  ASSERT_NE(bounce, nullptr);
  EXPECT_NEAR(bounce->before.p_m.z(), ball.radius_m, 1e-9);
  EXPECT_LT(bounce->before.v_mps.z(), 0.0);
  EXPECT_GT(bounce->after.v_mps.z(), 0.0);
  // Just after the bounce StateAt returns the post-bounce branch.
  EXPECT_GT(path.StateAt(bounce->t_s + 1e-6).v_mps.z(), 0.0);
  EXPECT_GT(path.StateAt(bounce->t_s + 1e-3).p_m.z(), ball.radius_m);
}

TEST(FlightPath, BallIntoTheNetStopsThereAndIsNeverPassedThrough) {
  BallModel ball;
  // Low and flat: the centre crosses y = 1.37 m below the net top.
  const BallState s0 = Launch({0.0, 2.9, 0.10}, {0.0, -8.0, 0.0});
  FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, TableGeometry{}, s0, 0.0, Options());
  const FlightEvent* net = path.Find(FlightEventType::kNetHit);
  ASSERT_NE(net, nullptr);
  EXPECT_NEAR(net->before.p_m.y(), 1.37, 1e-9);
  EXPECT_EQ(path.Find(FlightEventType::kHittingPlane), nullptr);
  EXPECT_GE(path.StateAt(path.t_end_s() + 1.0).p_m.y(), 1.37 - 1e-9);
}

TEST(FlightPath, BallBesideTheTableFallsToTheFloor) {
  BallModel ball;
  const BallState s0 = Launch({1.2, 2.0, 0.3}, {0.0, -2.0, 0.0});
  FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, TableGeometry{}, s0, 0.0, Options());
  EXPECT_EQ(path.Count(FlightEventType::kTableBounce), 0);
  const FlightEvent* floor = path.Find(FlightEventType::kFloor);
  ASSERT_NE(floor, nullptr);
  EXPECT_NEAR(floor->before.p_m.z(), -0.76 + ball.radius_m, 1e-9);
}

TEST(FlightPath, TopspinDipsAndBackspinFloatsAgainstNoSpin) {
  BallModel ball;
  TableGeometry geom;
  const Vector3d p0(0, 3.0, 0.4), v0(0, -6.5, 1.2);
  auto z_at = [&](Vector3d w) {
    FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, geom, Launch(p0, v0, w), 0.0, Options());
    return path.StateAt(0.2).p_m.z();
  };
  const double w = 2 * kPi * 40;
  EXPECT_LT(z_at({w, 0, 0}), z_at({0, 0, 0}));
  EXPECT_GT(z_at({-w, 0, 0}), z_at({0, 0, 0}));
}

TEST(FlightPath, StopsTheConfiguredTimeAfterThePlane) {
  BallModel ball;
  TableGeometry geom;
  geom.floor_z_m = -100;
  FlightOptions o = Options();
  o.stop_after_plane_s = 0.1;
  FlightPath path = FlightPath::Integrate(ball, SurfaceModel{}, geom, Launch({0, 1.0, 1.0}, {0, -5, 0}), 0.0, o);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  ASSERT_NE(plane, nullptr);
  EXPECT_NEAR(path.t_end_s(), plane->t_s + 0.1, 1e-12);
  EXPECT_NE(path.Find(FlightEventType::kTimeLimit), nullptr);
}

}  // namespace
}  // namespace spinstrike
