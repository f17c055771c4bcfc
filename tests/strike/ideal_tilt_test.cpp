// The ideal tilt: a perfectly predicted throw struck at it lands on the target and succeeds.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace spinstrike {
namespace {

TEST(IdealTilt, APerfectlyPredictedThrowStruckAtTheIdealTiltLandsOnTargetAndSucceeds) {
  const Scenario sc = test::PaperScenario();
  const RobotParams robot = test::Robot();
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
