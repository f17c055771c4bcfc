// The strike judge: contact, impact, verdicts — against hand-computed cases and physics.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace spinstrike {
namespace {

TEST(RacketImpact, MatchesTheHandComputedMirrorLawWithFriction) {
  // Ball (0, -5, -1) m/s without spin on a racket moving (0, 2, 0) m/s, face normal +Y:
  // v_rel = (0, -7, -1), v_n = -7, u_T = (0, 0, -1); alpha = min(0.4 * 1.78 * 7 / 1, 0.4)
  // = 0.4 (capped); v_rel' = (0, -7 + 1.78 * 7, -1 + 0.4) = (0, 5.46, -0.6);
  // v' = (0, 7.46, -0.6); w' = 3 * 0.4 / (2 * 0.02) * (n x u_T) = 30 * (-1, 0, 0).
  BallState b;
  b.v_mps = {0.0, -5.0, -1.0};
  const ImpactResult r = SurfaceImpact({0.78, 0.40}, 0.02, b, Eigen::Vector3d::UnitY(), {0.0, 2.0, 0.0});
  EXPECT_NEAR(r.alpha, 0.4, 1e-12);
  EXPECT_NEAR((r.state.v_mps - Eigen::Vector3d(0.0, 7.46, -0.6)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.state.w_radps - Eigen::Vector3d(-30.0, 0.0, 0.0)).norm(), 0.0, 1e-10);
}

// A ball on a straight line (no gravity, drag or spin) along -Y through the planned point.
FlightPath StraightBall(double x_cm, double z_cm, double y_hp_cm, double t_plane_ms, double speed_cm_s) {
  BallModel ball;
  ball.gravity_mps2 = 0.0;
  ball.k_drag_per_m = 0.0;
  ball.k_magnus_per_rad = 0.0;
  BallState s;
  const double t0_ms = t_plane_ms - 300.0;
  s.p_m = CmToM(1.0) * Eigen::Vector3d(x_cm, y_hp_cm + speed_cm_s * 0.3, z_cm);
  s.v_mps = {0.0, -CmToM(speed_cm_s), 0.0};
  FlightOptions fo;
  fo.max_duration_s = 0.6;
  return FlightPath::Integrate(ball, {0.9, 0.25}, TableGeometry{}, s, MsToS(t0_ms), fo);
}

TEST(StrikeJudge, ContactIsWhereTheSphereTouchesTheFaceAndTheImpactUsesTheTouchPointVelocity) {
  const RobotParams robot = test::Robot();
  StrikeModel model;
  model.ball.gravity_mps2 = 0.0;
  model.ball.k_drag_per_m = 0.0;
  model.ball.k_magnus_per_rad = 0.0;
  const double t_plane = 1000.0, t0 = t_plane - test::kTh;
  const FlightPath ball = StraightBall(10.0, 25.0, robot.hitting_plane_y_cm, t_plane, 600.0);
  const StrikePlan plan = PlanStrike(robot, 10.0, 25.0, test::kTh, 0.0);
  ASSERT_EQ(plan.status, KinematicsStatus::kOk);
  const StrikeJudgement j = JudgeStrike(model, robot, plan, t0, ball);
  ASSERT_TRUE(j.contact);
  // Hand geometry: the sphere touches the face when (p - c) . n = r.
  const RacketState rk = RacketAt(robot, plan, j.t_contact_ms - t0);
  const BallState before = ball.StateAt(MsToS(j.t_contact_ms));
  const Eigen::Vector3d p = MToCm(1.0) * before.p_m;
  EXPECT_NEAR((p - rk.centre_cm).dot(rk.normal), 2.0, 1e-6);
  EXPECT_LT(j.t_contact_ms, t_plane);  // the face meets the ball's front before the plane
  // The touch point moves with the rotating arm: v = phi_dot e_z x (q - axis).
  const double phi_dot = DegToRad(plan.swing.SpeedAt(j.t_contact_ms - t0 - plan.swing_start_ms));
  const Eigen::Vector3d axis(plan.rail_x_cm, robot.hitting_plane_y_cm, p.z());
  const Eigen::Vector3d q = p - 2.0 * rk.normal;
  const Eigen::Vector3d v_q = phi_dot * Eigen::Vector3d::UnitZ().cross(q - axis);
  const Eigen::Vector3d n = rk.normal;
  const double vn_before = (MToCm(1.0) * before.v_mps - v_q).dot(n);
  const double vn_after = (MToCm(1.0) * j.after.v_mps - v_q).dot(n);
  EXPECT_LT(vn_before, 0.0);
  EXPECT_NEAR(vn_after, -0.78 * vn_before, 1e-6 * std::abs(vn_before));
  // A flat face at phi ~ 0 sends the ball back up the table toward +Y.
  EXPECT_GT(j.after.v_mps.y(), 5.0);
}

TEST(StrikeJudge, ARacketFarFromTheBallIsAMiss) {
  const Scenario sc = test::PaperScenario();
  const SimulatedThrow th = test::KeptThrow(sc, SpinClass::kTop);
  const RobotParams robot = test::Robot();
  const StrikePlan plan = PlanStrike(robot, test::TrueX(th) + 25.0, test::TrueZ(th), test::kTh, -10.0);
  ASSERT_EQ(plan.status, KinematicsStatus::kOk);
  const StrikeJudgement j = JudgeStrike(test::ModelFor(sc), robot, plan, test::PlanOrigin(th), th.path);
  EXPECT_EQ(j.reason, StrikeReason::kMiss);
  EXPECT_FALSE(j.contact);
  EXPECT_TRUE(std::isnan(j.land_y_cm));
  EXPECT_GT(j.miss_distance_cm, 10.0);
}

TEST(StrikeJudge, ASwingTooLateIsAMissAndAFailedPlanIsAMiss) {
  const Scenario sc = test::PaperScenario();
  const SimulatedThrow th = test::KeptThrow(sc, SpinClass::kBack);
  const RobotParams robot = test::Robot();
  const StrikePlan late = PlanStrike(robot, test::TrueX(th), test::TrueZ(th), test::kTh + 250.0, 10.0);
  EXPECT_EQ(JudgeStrike(test::ModelFor(sc), robot, late, test::PlanOrigin(th), th.path).reason, StrikeReason::kMiss);
  const StrikePlan unreachable = PlanStrike(robot, test::TrueX(th), 400.0, test::kTh, 10.0);
  ASSERT_NE(unreachable.status, KinematicsStatus::kOk);
  EXPECT_EQ(JudgeStrike(test::ModelFor(sc), robot, unreachable, test::PlanOrigin(th), th.path).reason,
            StrikeReason::kMiss);
}

TEST(StrikeJudge, AFaceClosedTooMuchDrivesTheBallIntoTheNetAndTooOpenSendsItLong) {
  const Scenario sc = test::PaperScenario();
  const RobotParams robot = test::FastSwingRobot();  // the fast drive of docs/strike.md's figures
  const StrikeModel model = test::ModelFor(sc);
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    for (std::uint64_t seed : {7u, 8u, 9u}) {
      const SimulatedThrow th = test::KeptThrow(sc, spin, seed);
      auto judge = [&](double tilt) {
        const StrikePlan plan = PlanStrike(robot, test::TrueX(th), test::TrueZ(th), test::kTh, tilt);
        return JudgeStrike(model, robot, plan, test::PlanOrigin(th), th.path);
      };
      const IdealTilt ideal = FindIdealTilt(model, robot, th.path, test::TrueX(th), test::TrueZ(th), test::kTh,
                                            test::PlanOrigin(th), IdealTiltOptions{});
      ASSERT_TRUE(ideal.found);
      const StrikeJudgement closed = judge(ideal.tilt_deg - 20.0), open = judge(ideal.tilt_deg + 15.0);
      EXPECT_EQ(closed.reason, StrikeReason::kNet) << ToString(spin) << " seed " << seed << " land_y " << closed.land_y_cm;
      EXPECT_EQ(open.reason, StrikeReason::kLong) << ToString(spin) << " seed " << seed << " land_y " << open.land_y_cm;
      // Up to the ideal tilt the landing moves away monotonically as the face opens.
      double last = -1e9;
      for (double tilt = ideal.tilt_deg - 30.0; tilt <= ideal.tilt_deg; tilt += 5.0) {
        const StrikeJudgement j = judge(tilt);
        ASSERT_TRUE(j.contact);
        EXPECT_GT(j.land_y_cm, last) << "tilt " << tilt;
        last = j.land_y_cm;
      }
    }
  }
}

TEST(StrikeJudge, ReasonNamesRoundTrip) {
  for (StrikeReason r : {StrikeReason::kOk, StrikeReason::kMiss, StrikeReason::kNet, StrikeReason::kLong,
                         StrikeReason::kWide}) {
    StrikeReason back = StrikeReason::kOk;
    ASSERT_TRUE(StrikeReasonFromString(ToString(r), &back));
    EXPECT_EQ(back, r);
  }
  StrikeReason unused;
  EXPECT_FALSE(StrikeReasonFromString("out", &unused));
}

}  // namespace
}  // namespace spinstrike
