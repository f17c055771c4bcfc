// The closed loop on simulated throws: the truth + error predictor's statistics, and the
// records it writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "../common/shipped_params.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/io.hpp"
#include "test_util.hpp"

namespace spinstrike {
namespace {

struct Observed {
  SimulatedThrow ball;
  std::vector<WorldPoint> points;
};

// Simulated throws with what the rig observed of each.
std::vector<Observed> Simulate(int throws, long long seed) {
  std::vector<Observed> out;
  SimulationOptions opt;
  opt.out_dir = test::TempPath("sim-" + std::to_string(seed));
  opt.throws = throws;
  opt.seed = seed;
  opt.on_throw = [&out](const SimulatedThrow& th, const std::vector<WorldPoint>& pts) {
    out.push_back({th, pts});
    return Status::Ok();
  };
  auto s = RunSimulation(test::PaperScenario(), opt);
  if (!s) throw std::runtime_error(s.error().message);
  return out;
}

RuntimeParams DefaultParams() {
  RuntimeParams p;
  auto fuzzy = LoadFuzzyParams(test::kSource + "/configs/fuzzy-default.yml");
  if (!fuzzy) throw std::runtime_error(fuzzy.error().message);
  p.fuzzy = *fuzzy;
  p.robot = test::Robot();
  return p;
}

TEST(TruthPlusErrorPredictor, HasTheConfiguredErrorSizesAroundTheTruth) {
  const auto throws = Simulate(120, 5);
  const BallModel ball = test::PaperScenario().ball;
  PredictionErrors e;
  Rng rng(1);
  double sz = 0, st = 0;
  int n = 0;
  for (const auto& o : throws) {
    if (o.ball.spin != SpinClass::kTop) continue;
    for (int rep = 0; rep < 20; ++rep) {
      const ContactPrediction p = PredictTruthPlusError(o.ball, o.points, ball, e, rng);
      ASSERT_TRUE(p.valid) << p.why_invalid;
      EXPECT_EQ(p.spin, SpinClass::kTop);
      EXPECT_DOUBLE_EQ(p.t_origin_ms, Point11TimeMs(o.points));
      const double dz = p.z_hp_cm - test::TrueZ(o.ball);
      const double dt = p.t_origin_ms + p.t_h_ms - SToMs(o.ball.plane()->t_s);
      sz += dz * dz;
      st += dt * dt;
      ++n;
    }
  }
  ASSERT_GT(n, 500);
  // The sample sd of n normal draws is within ~3 / sqrt(2n) of the truth.
  EXPECT_NEAR(std::sqrt(sz / n), e.z_sd_cm_top, 3.0 * e.z_sd_cm_top / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(st / n), e.t_sd_ms_top, 3.0 * e.t_sd_ms_top / std::sqrt(2.0 * n));
}

TEST(TruthPlusErrorPredictor, ItsSpinStrengthIsTheMagnusAccelerationOverVy) {
  const auto throws = Simulate(20, 6);
  const BallModel ball = test::PaperScenario().ball;
  const PredictionErrors exact{0, 0, 0, 0, 0, 0, 0.0, 0.0};
  Rng rng(1);
  for (const auto& o : throws) {
    const ContactPrediction p = PredictTruthPlusError(o.ball, o.points, ball, exact, rng);
    ASSERT_TRUE(p.valid);
    EXPECT_DOUBLE_EQ(p.z_hp_cm, test::TrueZ(o.ball));
    // s = k_M |w| roughly for a lateral spin axis (PHYSICS.md): within the axis jitter.
    const double s_expected = ball.k_magnus_per_rad * RevPerSToRadPerS(o.ball.spin_rev_s);
    EXPECT_NEAR(p.spin_per_s, s_expected, 0.15 * s_expected);
  }
  const std::vector<WorldPoint> few(throws[0].points.begin(), throws[0].points.begin() + 10);
  const ContactPrediction p = PredictTruthPlusError(throws[0].ball, few, ball, exact, rng);
  EXPECT_FALSE(p.valid);
  EXPECT_EQ(p.why_invalid, "fewer than 11 observed points");
}

TEST(ClosedLoopStriker, PerfectPredictionsRecordZeroErrorsAndTheTableCountsEveryThrow) {
  const auto throws = Simulate(30, 8);
  const Scenario sc = test::PaperScenario();
  PredictionErrors exact{0, 0, 0, 0, 0, 0, 0.0, 0.0};
  auto striker = ClosedLoopStriker::CreateTruthPlusError(DefaultParams(), test::ModelFor(sc), exact, 2);
  ASSERT_TRUE(striker.ok()) << striker.error().message;
  for (const auto& o : throws) {
    const StrikeRecord& r = striker->Strike(o.ball, o.points);
    EXPECT_EQ(r.plan_status, "ok");
    EXPECT_NEAR(r.contact_err_cm, 0.0, 1e-9);
    EXPECT_NEAR(r.t_err_ms, 0.0, 1e-9);
    EXPECT_TRUE(r.judgement.contact) << "throw " << r.throw_id;  // a perfect prediction never misses
  }
  int total = 0;
  for (const auto& [spin, cell] : striker->table().by_spin) total += cell.success + cell.failed;
  EXPECT_EQ(total, 30);
  const std::string csv = test::TempPath("strikes.csv");
  ASSERT_TRUE(striker->WriteCsv(csv).ok());
  auto reader = CsvReader::Open(csv, {"throw", "spin", "launch_deg", "success", "reason", "contact_err_cm", "t_err_ms",
                                      "land_x_cm", "land_y_cm"});
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  int rows = 0;
  while (*reader->Next()) {
    StrikeReason reason;
    EXPECT_TRUE(StrikeReasonFromString(reader->Text(reader->Column("reason")), &reason));
    EXPECT_EQ(*reader->Number(reader->Column("success")), reason == StrikeReason::kOk ? 1.0 : 0.0);
    ++rows;
  }
  EXPECT_EQ(rows, 30);
}

TEST(ClosedLoopStriker, TheControllerStrikesEveryThrowItPlannedAndWritesItsInputs) {
  // The robot's decision path on the rig's points: the shipped paper regressors, refined.
  const auto throws = Simulate(40, 9);
  const Scenario sc = test::PaperScenario();
  RuntimeParams params = test::ShippedRuntimeParams();
  ASSERT_EQ(UsePredictor(StrikePredictor::kRefined, &params), "");
  auto striker = ClosedLoopStriker::Create(params, test::ModelFor(sc));
  ASSERT_TRUE(striker.ok()) << striker.error().message;
  int planned = 0, ok = 0, committed = 0;
  for (const auto& o : throws) {
    const StrikeRecord& r = striker->Strike(o.ball, o.points);
    planned += r.planned;
    committed += r.command.committed;
    ok += r.judgement.success();
    if (!r.planned) continue;
    EXPECT_LT(r.contact_err_cm, 5.0) << "throw " << r.throw_id;
    EXPECT_LT(std::abs(r.t_err_ms), 30.0) << "throw " << r.throw_id;
    // The committed command aims at its refined prediction before the contact it predicts.
    EXPECT_LT(r.command.t_latest_ms, r.command.t_contact_ms) << "throw " << r.throw_id;
  }
  EXPECT_GE(planned, 38);
  EXPECT_EQ(committed, planned);
  EXPECT_GE(ok, 1);  // the default sets return some balls; Table 5 measures how many
  const std::string csv = test::TempPath("controller-strikes.csv");
  ASSERT_TRUE(striker->WriteCsv(csv).ok());
  auto reader = CsvReader::Open(csv, {"z_hp", "spin_per_s", "tilt_deg", "plan_spin", "spin_pred"});
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto tilt = TiltController::Create(params.fuzzy);
  ASSERT_TRUE(tilt.ok());
  int rows = 0;
  while (*reader->Next()) {
    const double z = *reader->Number(reader->Column("z_hp")), s = *reader->Number(reader->Column("spin_per_s"));
    if (!std::isfinite(z)) continue;
    SpinClass c = SpinClass::kNone;
    ASSERT_TRUE(SpinClassFromString(reader->Text(reader->Column("plan_spin")), &c));
    // strikes.csv holds what tune-fuzzy --strikes learns from: the tilt follows from its inputs.
    EXPECT_NEAR(tilt->Evaluate(c, z, s).tilt_deg, *reader->Number(reader->Column("tilt_deg")), 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, planned);
}

// The arm's own motion (ExecuteOnArm): instant joints carry the plan out as planned; slow ones
// fall short of the posture by what their speed allows; a plan that arrives after its swing
// start starts the swing late.
TEST(ArmExecution, SlowJointsFallShortAndLatePlansStartTheSwingLate) {
  RobotParams robot = test::Robot();
  robot.swing_latency_ms = 20;
  robot.rail_speed_cm_s = robot.arm_speed_deg_s = robot.tilt_speed_deg_s = 0;
  StrikePlan plan = PlanStrike(robot, 10.0, 25.0, 300.0, 12.0);
  ASSERT_EQ(plan.status, KinematicsStatus::kOk);
  // Planned at t = 0 for a crossing at 300 ms: the swing starts at 200 ms.
  ArmExecution a = ExecuteOnArm(robot, {{0.0, plan}});
  EXPECT_DOUBLE_EQ(a.late_ms, 0.0);
  EXPECT_NEAR(a.posture_gap_cm, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(a.plan.rail_x_cm, plan.rail_x_cm);
  EXPECT_DOUBLE_EQ(a.plan.tilt_deg, 12.0);
  // A rail of 20 cm/s from home (-40 cm) toward -30 cm: 280 ms from the arrival (20 ms) to
  // the crossing (300 ms) take it 5.6 cm.
  robot.rail_speed_cm_s = 20;
  a = ExecuteOnArm(robot, {{0.0, plan}});
  EXPECT_NEAR(a.plan.rail_x_cm, robot.home_rail_x_cm + 20 * 0.280, 1e-9);
  EXPECT_NEAR(a.posture_gap_cm, plan.rail_x_cm - a.plan.rail_x_cm, 1e-6);
  // A first plan aiming elsewhere, then the final one: the rail heads for each in turn.
  StrikePlan first = PlanStrike(robot, -20.0, 25.0, 300.0, 12.0);
  ASSERT_EQ(first.status, KinematicsStatus::kOk);
  a = ExecuteOnArm(robot, {{0.0, first}, {100.0, plan}});
  const double after_first = robot.home_rail_x_cm - 20 * 0.100;  // toward -60 for 100 ms
  EXPECT_NEAR(a.plan.rail_x_cm, after_first + 20 * 0.180, 1e-9);
  // The tilt at 30 deg/s from 0: 8.4 of its 12 deg.
  robot.rail_speed_cm_s = 0;
  robot.tilt_speed_deg_s = 30;
  a = ExecuteOnArm(robot, {{0.0, plan}});
  EXPECT_NEAR(a.plan.tilt_deg, 30 * 0.280, 1e-9);
  // Planned at 190 ms: it arrives at 210, 10 ms after its swing start.
  robot.tilt_speed_deg_s = 0;
  StrikePlan late = plan;
  a = ExecuteOnArm(robot, {{190.0, late}});
  EXPECT_NEAR(a.late_ms, 10.0, 1e-9);
  EXPECT_NEAR(a.plan.swing_start_ms, plan.swing_start_ms + 10.0, 1e-9);
}

// The controller makes its command final while the next frame's would still reach the arm
// before the swing must start: every committed plan's swing starts no earlier than its
// frame plus the latency, and more latency commits earlier.
TEST(ClosedLoopStriker, TheCommittedPlanReachesTheArmBeforeItsSwingStarts) {
  const auto throws = Simulate(120, 9);
  const Scenario sc = test::PaperScenario();
  std::map<double, double> lead_mean;
  for (double latency : {0.0, 20.0, 45.0}) {
    RuntimeParams params = test::ShippedRuntimeParams();
    params.robot.swing_latency_ms = latency;
    ASSERT_EQ(UsePredictor(StrikePredictor::kRefined, &params), "");
    auto striker = ClosedLoopStriker::Create(params, test::ModelFor(sc));
    ASSERT_TRUE(striker.ok()) << striker.error().message;
    double sum = 0;
    int n = 0;
    std::vector<double> slack;
    for (const auto& o : throws) {
      const StrikeRecord& r = striker->Strike(o.ball, o.points);
      // A re-plan that would come too late leaves the arm the plan it has (KeepSentPlan): only
      // a ball too fast for the point-11 plan (none here) is too late.
      if (r.planned && r.command.t_contact_ms - r.command.t11_ms > 100.0 + latency + 17.0) {
        EXPECT_NE(r.command.plan.status, KinematicsStatus::kTooLate) << "throw " << r.throw_id << ", latency " << latency;
      }
      if (!r.command.ok) continue;
      EXPECT_GE(r.command.plan.swing_start_ms, r.command.t_planned_ms + latency - 1e-9) << "throw " << r.throw_id;
      EXPECT_DOUBLE_EQ(r.arm.late_ms, 0.0) << "throw " << r.throw_id;
      slack.push_back(r.command.plan.swing_start_ms - r.command.t_planned_ms - latency);
      sum += r.command.t_contact_ms - r.command.t_planned_ms;
      ++n;
    }
    ASSERT_GT(n, 100);
    // ... and, as a rule, with one frame (16.7 ms) more it would not have (a dropped frame
    // or a prediction that moves between frames can make it earlier).
    std::sort(slack.begin(), slack.end());
    EXPECT_LT(slack[slack.size() / 2], 16.7) << "latency " << latency;
    lead_mean[latency] = sum / n;
  }
  EXPECT_GT(lead_mean[20.0], lead_mean[0.0] + 10.0);
  EXPECT_GT(lead_mean[45.0], lead_mean[20.0] + 15.0);
}

}  // namespace
}  // namespace spinstrike
