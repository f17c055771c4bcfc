// The ideal tilt: a perfectly predicted throw struck at the landing-target tilt lands on the
// target and succeeds; the success window of tilt is really the range of tilts that return
// the ball, around the drive.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace spinstrike {
namespace {

TEST(IdealTilt, APerfectlyPredictedThrowStruckAtTheIdealTiltLandsOnTargetAndSucceeds) {
  const Scenario sc = test::PaperScenario();
  const RobotParams robot = test::FastSwingRobot();  // its drive reaches y = 235 cm with both spins
  const StrikeModel model = test::ModelFor(sc);
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    for (std::uint64_t seed : {3u, 11u}) {
      const SimulatedThrow th = test::KeptThrow(sc, spin, seed);
      IdealTiltOptions opt;
      const IdealTilt ideal = FindIdealTilt(model, robot, th.path, test::TrueX(th), test::TrueZ(th), test::kTh,
                                            test::PlanOrigin(th), opt);
      ASSERT_TRUE(ideal.found) << ToString(spin);
      EXPECT_LT(ideal.landing_error_cm, 3.0) << ToString(spin) << " tilt " << ideal.tilt_deg;
      EXPECT_EQ(ideal.judgement.reason, StrikeReason::kOk) << ToString(spin) << " tilt " << ideal.tilt_deg;
      // Topspin needs a closed face, backspin an open one (the paper's §1).
      if (spin == SpinClass::kTop) {
        EXPECT_LT(ideal.tilt_deg, 0.0);
      } else {
        EXPECT_GT(ideal.tilt_deg, 0.0);
      }
      // Struck again at that tilt by hand, the judge agrees.
      const StrikePlan plan = PlanStrike(robot, test::TrueX(th), test::TrueZ(th), test::kTh, ideal.tilt_deg);
      const StrikeJudgement j = JudgeStrike(model, robot, plan, test::PlanOrigin(th), th.path);
      EXPECT_NEAR(j.land_y_cm, opt.target_y_cm, 3.0);
    }
  }
}

TEST(IdealTilt, ATargetOutOfReachOfEveryTiltStillReturnsTheClosestLanding) {
  const Scenario sc = test::PaperScenario();
  const RobotParams robot = test::Robot();
  const SimulatedThrow th = test::KeptThrow(sc, SpinClass::kTop);
  IdealTiltOptions opt;
  opt.target_y_cm = 5000.0;  // 50 m away: the most open face gets closest
  const IdealTilt ideal = FindIdealTilt(test::ModelFor(sc), robot, th.path, test::TrueX(th), test::TrueZ(th),
                                        test::kTh, test::PlanOrigin(th), opt);
  ASSERT_TRUE(ideal.found);
  EXPECT_GT(ideal.landing_error_cm, 100.0);
  EXPECT_EQ(ideal.judgement.reason, StrikeReason::kLong);
}

TEST(SuccessWindow, EveryTiltInsideReturnsTheBallAndJustOutsideItFails) {
  const Scenario sc = test::PaperScenario();
  const StrikeModel model = test::ModelFor(sc);
  for (const RobotParams& robot : {test::Robot(), test::FastSwingRobot()}) {
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      const SimulatedThrow th = test::KeptThrow(sc, spin, 3);
      auto judge = [&](double tilt) {
        const StrikePlan plan = PlanStrike(robot, test::TrueX(th), test::TrueZ(th), test::kTh, tilt);
        return JudgeStrike(model, robot, plan, test::PlanOrigin(th), th.path);
      };
      const TiltWindow w = FindSuccessWindow(model, robot, th.path, test::TrueX(th), test::TrueZ(th), test::kTh,
                                             test::PlanOrigin(th), IdealTiltOptions{});
      const std::string what = std::string(ToString(spin)) + " swing " + std::to_string(robot.swing_max_speed_deg_s);
      ASSERT_TRUE(w.found) << what;
      EXPECT_GT(w.width_deg(), 1.0) << what;
      EXPECT_TRUE(w.at_centre.success()) << what;
      // Sampled inside: every tilt returns the ball; 0.1 deg beyond either edge: it fails
      // (unless the edge is the Joint-5 limit).
      for (int k = 0; k <= 10; ++k) {
        const double t = w.lo_deg + 0.02 + (w.width_deg() - 0.04) * k / 10.0;
        EXPECT_TRUE(judge(t).success()) << what << " tilt " << t << " in [" << w.lo_deg << ", " << w.hi_deg << "]";
      }
      if (w.lo_deg > robot.tilt_min_deg) {
        EXPECT_FALSE(judge(w.lo_deg - 0.1).success()) << what;
      }
      if (w.hi_deg < robot.tilt_max_deg) {
        EXPECT_FALSE(judge(w.hi_deg + 0.1).success()) << what;
      }
      // It is the drive's window: the landing-target tilt lies in it when that succeeds.
      if (w.drive.judgement.success()) {
        EXPECT_GE(w.drive.tilt_deg, w.lo_deg - 1e-9) << what;
        EXPECT_LE(w.drive.tilt_deg, w.hi_deg + 1e-9) << what;
      }
    }
  }
}

TEST(SuccessWindow, ASlowerRacketWidensTheWindow) {
  // The measurement behind configs/robot.yml's swing (docs/strike.md "Swing speed").
  const Scenario sc = test::PaperScenario();
  const StrikeModel model = test::ModelFor(sc);
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    for (std::uint64_t seed : {3u, 11u}) {
      const SimulatedThrow th = test::KeptThrow(sc, spin, seed);
      auto width = [&](const RobotParams& robot) {
        return FindSuccessWindow(model, robot, th.path, test::TrueX(th), test::TrueZ(th), test::kTh,
                                 test::PlanOrigin(th), IdealTiltOptions{})
            .width_deg();
      };
      EXPECT_GT(width(test::Robot()), 1.5 * width(test::FastSwingRobot())) << ToString(spin) << " seed " << seed;
    }
  }
}

TEST(IdealAim, NamesRoundTrip) {
  for (IdealAim a : {IdealAim::kWindowCentre, IdealAim::kLandingTarget}) {
    IdealAim back;
    ASSERT_TRUE(IdealAimFromString(ToString(a), &back));
    EXPECT_EQ(back, a);
  }
  IdealAim x;
  EXPECT_FALSE(IdealAimFromString("centre", &x));
}

TEST(FlightAround, RebuildsTheTrueFlightFromItsStateAtThePlane) {
  const Scenario sc = test::PaperScenario();
  const SimulatedThrow th = test::KeptThrow(sc, SpinClass::kBack);
  const FlightEvent& plane = *th.plane();
  const FlightPath local = FlightAround(sc.ball, sc.table, sc.geometry, plane.before, plane.t_s);
  for (double dt : {-0.05, -0.01, 0.0, 0.03}) {
    const double t = plane.t_s + dt;
    EXPECT_LT((local.StateAt(t).p_m - th.path.StateAt(t).p_m).norm(), 1e-6) << dt;
  }
}

}  // namespace
}  // namespace spinstrike
