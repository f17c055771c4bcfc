// Arm kinematics and swing: IK round trips, reach and limits, the trapezoid's area, and
// a swing that puts the racket on the ball's contact point exactly at T_h.
#include <gtest/gtest.h>

#include <cmath>

#include "spinstrike/kinematics.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

const std::string kRobot = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/robot.yml";

RobotParams Robot() {
  auto r = LoadRobotParams(kRobot);
  if (!r) throw std::runtime_error(r.error().message);
  return *r;
}

void ExpectRoundTrips(const RobotParams& robot, int* reached) {
  for (double radial = 38.0; radial <= 52.0; radial += 0.5) {
    for (double z = 0.0; z <= 50.0; z += 1.25) {
      ArmPose pose;
      if (ArmInverse(robot, {radial, z}, &pose) != KinematicsStatus::kOk) {
        // The assumed geometry reaches the whole swing-radius window at table heights.
        EXPECT_FALSE(radial >= 40.0 && radial <= 50.0) << "unreachable r " << radial << " z " << z;
        continue;
      }
      ++*reached;
      const ArmPoint p = ArmForward(robot, pose);
      EXPECT_NEAR(p.radial_cm, radial, 1e-9);
      EXPECT_NEAR(p.z_cm, z, 1e-9);
      EXPECT_NEAR(pose.theta2_deg + pose.theta3_deg + pose.theta4_deg, 0.0, 1e-9) << "l4 stays horizontal";
      EXPECT_GE(pose.theta2_deg, robot.theta2_min_deg);
      EXPECT_LE(pose.theta2_deg, robot.theta2_max_deg);
    }
  }
}

TEST(ArmKinematics, ForwardOfInverseReturnsTheTargetOverTheWorkspace) {
  int reached = 0;
  ExpectRoundTrips(Robot(), &reached);
  EXPECT_GT(reached, 900);  // the whole 29 x 41 grid of hitting heights is reachable
}

TEST(ArmKinematics, ElbowDownBranchAlsoRoundTripsAndBendsTheOtherWay) {
  RobotParams down = Robot();
  down.elbow_up = false;
  int reached = 0;
  ExpectRoundTrips(down, &reached);
  EXPECT_GT(reached, 900);
  ArmPose up_pose, down_pose;
  ASSERT_EQ(ArmInverse(Robot(), {45, 25}, &up_pose), KinematicsStatus::kOk);
  ASSERT_EQ(ArmInverse(down, {45, 25}, &down_pose), KinematicsStatus::kOk);
  EXPECT_LT(up_pose.theta3_deg, 0.0);
  EXPECT_GT(down_pose.theta3_deg, 0.0);
}

TEST(ArmKinematics, UnreachableTargetsReturnAStatus) {
  const RobotParams robot = Robot();
  ArmPose pose;
  EXPECT_EQ(ArmInverse(robot, {45, 200}, &pose), KinematicsStatus::kOutOfReach);
  EXPECT_EQ(ArmInverse(robot, {120, 20}, &pose), KinematicsStatus::kOutOfReach);
  EXPECT_EQ(ArmInverse(robot, {std::nan(""), 20}, &pose), KinematicsStatus::kNonFiniteInput);
  RobotParams stiff = robot;
  stiff.theta2_min_deg = 80;  // link 2 may only point nearly straight up
  stiff.theta2_max_deg = 100;
  EXPECT_EQ(ArmInverse(stiff, {45, 10}, &pose), KinematicsStatus::kJointLimit);
  EXPECT_EQ(PlanStrike(robot, 10, 200, 300, 0).status, KinematicsStatus::kOutOfReach);
  EXPECT_EQ(PlanStrike(robot, 500, 25, 300, 0).status, KinematicsStatus::kRailLimit);
  EXPECT_EQ(PlanStrike(robot, 10, 25, 300, 80).status, KinematicsStatus::kTiltLimit);
  EXPECT_EQ(PlanStrike(stiff, 10, 10, 300, 0).status, KinematicsStatus::kJointLimit);
}

TEST(ArmKinematics, RailKeepsTheSwingRadiusInsideItsWindow) {
  const RobotParams robot = Robot();
  for (double x = -170.0; x <= 140.0; x += 5.0) {
    const StrikePlan plan = PlanStrike(robot, x, 25, 300, 0);
    if (plan.status != KinematicsStatus::kOk) {
      EXPECT_EQ(plan.status, KinematicsStatus::kRailLimit) << x;
      EXPECT_TRUE(x - robot.rail_x_max_cm > robot.swing_radius_max_cm ||
                  x - robot.rail_x_min_cm < robot.swing_radius_min_cm) << x;
      continue;
    }
    EXPECT_GE(plan.swing_radius_cm, robot.swing_radius_min_cm);
    EXPECT_LE(plan.swing_radius_cm, robot.swing_radius_max_cm);
    EXPECT_GE(plan.rail_x_cm, robot.rail_x_min_cm);
    EXPECT_LE(plan.rail_x_cm, robot.rail_x_max_cm);
    EXPECT_NEAR(plan.rail_x_cm + plan.swing_radius_cm, x, 1e-12);
  }
  EXPECT_EQ(PlanStrike(robot, 0, 25, 300, 0).swing_radius_cm, robot.swing_radius_preferred_cm);
}

// Trapezoid rule over the speed curve, independent of the profile's own AngleAt.
double IntegratedSpeed(const SwingProfile& s) {
  const int n = 200000;
  const double h = s.duration_ms() / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += 0.5 * (s.SpeedAt(i * h) + s.SpeedAt((i + 1) * h)) * h * 1e-3;
  return sum;
}

TEST(SwingProfile, TrapezoidAreaEqualsTheSwingAngle) {
  const SwingProfile s = SwingProfile::Make(120, 600, 6000);
  EXPECT_NEAR(IntegratedSpeed(s), 120.0, 1e-6);
  EXPECT_NEAR(s.AngleAt(s.duration_ms()), 120.0, 1e-12);
  EXPECT_NEAR(s.peak_speed_deg_s(), 600.0, 1e-12);
  EXPECT_NEAR(s.accel_ms(), 100.0, 1e-9);
  EXPECT_NEAR(s.cruise_ms(), 100.0, 1e-9);  // 60 deg at 600 deg/s
  EXPECT_NEAR(s.duration_ms(), 300.0, 1e-9);
}

TEST(SwingProfile, ShortSwingBecomesATriangleWithTheSameArea) {
  const SwingProfile s = SwingProfile::Make(120, 2000, 6000);  // 2000 deg/s is never reached
  EXPECT_EQ(s.cruise_ms(), 0.0);
  EXPECT_LT(s.peak_speed_deg_s(), 2000.0);
  EXPECT_NEAR(IntegratedSpeed(s), 120.0, 1e-6);
  EXPECT_NEAR(s.AngleAt(s.duration_ms()), 120.0, 1e-9);
}

TEST(SwingProfile, TimeAtAngleInvertsAngleAt) {
  for (const SwingProfile& s : {SwingProfile::Make(120, 600, 6000), SwingProfile::Make(120, 500, 9000),
                                SwingProfile::Make(90, 2000, 3000)})
    for (double th = 0.0; th <= s.total_deg(); th += 2.5) EXPECT_NEAR(s.AngleAt(s.TimeAtAngle(th)), th, 1e-9);
}

TEST(StrikePlan, RacketMeetsTheContactPointExactlyAtTh) {
  const RobotParams robot = Robot();
  for (double tilt : {-20.0, 0.0, 15.0}) {
    const StrikePlan plan = PlanStrike(robot, 12.5, 27.0, 260.0, tilt);
    ASSERT_EQ(plan.status, KinematicsStatus::kOk) << ToString(plan.status);
    const RacketState at = RacketAt(robot, plan, plan.t_h_ms);
    EXPECT_NEAR(at.centre_cm.x(), 12.5, 1e-9);
    EXPECT_NEAR(at.centre_cm.y(), robot.hitting_plane_y_cm, 1e-9);
    EXPECT_NEAR(at.centre_cm.z(), 27.0, 1e-9);
    EXPECT_NEAR(at.swing_deg, 0.0, 1e-9);
    // Moving toward the opponent (+Y) at r * phi_dot; the normal pitched by the tilt.
    const double speed = DegToRad(plan.swing.SpeedAt(plan.t_h_ms - plan.swing_start_ms)) * plan.swing_radius_cm;
    EXPECT_NEAR(at.velocity_cm_s.y(), speed, 1e-9);
    EXPECT_NEAR(at.velocity_cm_s.x(), 0.0, 1e-9);
    EXPECT_NEAR(at.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(at.normal.y(), std::cos(DegToRad(tilt)), 1e-12);
    EXPECT_NEAR(at.normal.z(), std::sin(DegToRad(tilt)), 1e-12);
    // Behind the plane before T_h, past it after.
    EXPECT_LT(RacketAt(robot, plan, plan.t_h_ms - 5).centre_cm.y(), robot.hitting_plane_y_cm);
    EXPECT_GT(RacketAt(robot, plan, plan.t_h_ms + 5).centre_cm.y(), robot.hitting_plane_y_cm);
    // Waits 30 deg behind the plane before the start.
    EXPECT_NEAR(RacketAt(robot, plan, plan.swing_start_ms - 50).swing_deg, -robot.swing_start_behind_deg, 1e-12);
  }
}

TEST(StrikePlan, RacketVelocityIsTheTimeDerivativeOfItsCentre) {
  const RobotParams robot = Robot();
  const StrikePlan plan = PlanStrike(robot, -20, 18, 300, 5);
  ASSERT_EQ(plan.status, KinematicsStatus::kOk);
  for (double t = plan.swing_start_ms + 10; t < plan.swing_start_ms + plan.swing.duration_ms() - 10; t += 17) {
    const double h = 1e-4;  // ms
    const Eigen::Vector3d numeric =
        (RacketAt(robot, plan, t + h).centre_cm - RacketAt(robot, plan, t - h).centre_cm) / (2 * h * 1e-3);
    EXPECT_LT((numeric - RacketAt(robot, plan, t).velocity_cm_s).norm(), 1e-3) << t;
  }
}

TEST(StrikePlan, TooShortHittingTimeIsReported) {
  RobotParams robot = Robot();
  robot.swing_latency_ms = 0;
  // The plane is 100 ms into the default swing.
  EXPECT_EQ(PlanStrike(robot, 0, 25, 99.0, 0).status, KinematicsStatus::kTooLate);
  const StrikePlan just = PlanStrike(robot, 0, 25, 100.0, 0);
  EXPECT_EQ(just.status, KinematicsStatus::kOk);
  EXPECT_NEAR(just.swing_start_ms, 0.0, 1e-9);
  RobotParams slow = robot;
  slow.swing_latency_ms = 30;
  EXPECT_EQ(PlanStrike(slow, 0, 25, 120.0, 0).status, KinematicsStatus::kTooLate);
  EXPECT_EQ(PlanStrike(robot, 0, 25, std::nan(""), 0).status, KinematicsStatus::kNonFiniteInput);
}

}  // namespace
}  // namespace spinstrike
