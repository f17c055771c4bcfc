// tune-fuzzy's library: plane states, ideal-tilt samples, and the fit reducing the
// held-out tilt error against ideal tilts the fit never saw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tuning_data.hpp"
#include "spinstrike/tune.hpp"

namespace spinstrike {
namespace {

TuningInputs MeasuredInputs() {
  return [](const DatasetRow& row, double* z, double* s) {
    *z = row.z_hit;
    *s = std::abs(row.az_vy11);
  };
}

// Tuning samples of 90 simulated throws (the truth's plane states, measured inputs).
Result<std::vector<TuningSample>> SimulatedSamples(const std::string& name, std::uint64_t seed, const RobotParams& robot,
                                                   const StrikeModel& model, SampleBuildSummary* built) {
  const auto data = test::SimulateDataset(name, 90, seed);
  auto ds = ReadDataset(data.dataset_csv);
  if (!ds) return ds.error();
  auto states = ReadTruthPlaneStates(data.truth_csv, robot.hitting_plane_y_cm);
  if (!states) return states.error();
  return BuildTuningSamples(*ds, *states, model, robot, IdealTiltOptions{}, MeasuredInputs(), built);
}

TEST(TuneFuzzy, TuningReducesTheHeldOutTiltErrorOnSimulatedThrows) {
  const RobotParams robot = test::Robot();
  const StrikeModel model = test::ModelFor(test::PaperScenario());
  SampleBuildSummary built;
  auto samples = SimulatedSamples("tune-lib", 21, robot, model, &built);
  ASSERT_TRUE(samples.ok()) << samples.error().message;
  EXPECT_EQ(built.no_plane_state, 0);
  EXPECT_GE(built.used, 80);
  // Every sample's ideal tilt is the middle of its success window, and struck there the
  // throw really is returned (ground truth check).
  for (const auto& s : *samples) {
    EXPECT_NEAR(s.ideal_tilt_deg, 0.5 * (s.window_lo_deg + s.window_hi_deg), 1e-9) << s.throw_id;
    EXPECT_GT(s.window_hi_deg - s.window_lo_deg, 1.0) << s.throw_id;
    const StrikePlan plan = PlanStrike(robot, s.x_true_cm, s.z_true_cm, s.t_h_ms, s.ideal_tilt_deg);
    EXPECT_TRUE(JudgeStrike(model, robot, plan, s.plan_t0_ms, s.incoming).success()) << s.throw_id;
  }

  TuneOptions opt;
  auto sum = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, opt);
  ASSERT_TRUE(sum.ok()) << sum.error().message;
  EXPECT_TRUE(sum->tuned.Validate().empty());
  for (const ClassFigures* f : {&sum->top, &sum->back}) {
    EXPECT_GT(f->held_out, 5);
    EXPECT_LT(f->mae_held_after_deg, 0.6 * f->mae_held_before_deg) << sum->FullReport();
    EXPECT_LT(f->mae_held_after_deg, 3.0) << sum->FullReport();
    EXPECT_GE(f->success_after, f->success_before) << sum->FullReport();
    EXPECT_EQ(f->success_ideal, f->held_out) << sum->FullReport();
  }
  EXPECT_NE(sum->FullReport().find("Success windows of tilt"), std::string::npos);
  // The rule tables are not touched.
  EXPECT_EQ(sum->tuned.top.rules, PaperRuleTable(SpinClass::kTop));
  EXPECT_EQ(sum->tuned.back.rules, PaperRuleTable(SpinClass::kBack));
  // The same seed gives the same split and the same fit.
  auto again = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, opt);
  ASSERT_TRUE(again.ok());
  EXPECT_DOUBLE_EQ(again->top.mae_held_after_deg, sum->top.mae_held_after_deg);
}

TEST(TuneFuzzy, EveryLossReducesTheHeldOutErrorAndTheLandingTargetAimStillWorks) {
  const auto data = test::SimulateDataset("tune-loss", 60, 23);
  auto ds = ReadDataset(data.dataset_csv);
  ASSERT_TRUE(ds.ok());
  const RobotParams robot = test::FastSwingRobot();  // its drive reaches the 235 cm target with both spins
  auto states = ReadTruthPlaneStates(data.truth_csv, robot.hitting_plane_y_cm);
  ASSERT_TRUE(states.ok());
  const StrikeModel model = test::ModelFor(test::PaperScenario());
  IdealTiltOptions aim;
  aim.aim = IdealAim::kLandingTarget;
  auto samples = BuildTuningSamples(*ds, *states, model, robot, aim, MeasuredInputs(), nullptr);
  ASSERT_TRUE(samples.ok());
  ASSERT_GE(samples->size(), 50u);
  for (const auto& s : *samples) {
    EXPECT_LT(s.ideal_landing_error_cm, 1.0) << s.throw_id;  // lands on the target
    EXPECT_DOUBLE_EQ(s.ideal_tilt_deg, s.target_tilt_deg);
  }
  for (TuneLoss loss : {TuneLoss::kTilt, TuneLoss::kMargin, TuneLoss::kWindow}) {
    TuneOptions opt;
    opt.loss = loss;
    auto sum = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, opt);
    ASSERT_TRUE(sum.ok()) << sum.error().message;
    for (const ClassFigures* f : {&sum->top, &sum->back})
      EXPECT_LT(f->mae_held_after_deg, 0.6 * f->mae_held_before_deg) << ToString(loss) << "\n" << sum->FullReport();
    TuneLoss back;
    ASSERT_TRUE(TuneLossFromString(ToString(loss), &back));
    EXPECT_EQ(back, loss);
  }
}

// Restarts keep the lowest training cost of the margin stage: never above the start sets'
// own, equal to it without restarts; deterministic for a seed.
TEST(TuneFuzzy, RestartsNeverEndAboveTheStartSetsCost) {
  const RobotParams robot = test::Robot();
  const StrikeModel model = test::ModelFor(test::PaperScenario());
  SampleBuildSummary built;
  auto samples = SimulatedSamples("tune-restarts", 23, robot, model, &built);
  ASSERT_TRUE(samples.ok()) << samples.error().message;
  TuneOptions single;
  single.restarts = 0;
  auto one = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, single);
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_DOUBLE_EQ(one->margin_cost, one->margin_cost_from_start);
  TuneOptions multi;
  multi.restarts = 4;
  auto many = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, multi);
  ASSERT_TRUE(many.ok()) << many.error().message;
  std::printf("margin-stage cost: start sets %.2f, best of 5 starts %.2f\n", many->margin_cost_from_start,
              many->margin_cost);
  EXPECT_DOUBLE_EQ(many->margin_cost_from_start, one->margin_cost_from_start);
  EXPECT_LE(many->margin_cost, many->margin_cost_from_start);
  auto again = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, multi);
  ASSERT_TRUE(again.ok());
  EXPECT_DOUBLE_EQ(again->margin_cost, many->margin_cost);
  TuneOptions bad;
  bad.restarts = -1;
  auto b = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("restarts"), std::string::npos) << b.error().message;
}

TEST(TuneFuzzy, TooFewThrowsOrBadOptionsAreClearErrors) {
  std::vector<TuningSample> none;
  const StrikeModel model;
  auto r = TuneFuzzy(test::DefaultFuzzy(), none, model, test::Robot(), TuneOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("at least 5"), std::string::npos) << r.error().message;
  TuneOptions bad;
  bad.holdout_fraction = 1.5;
  auto b = TuneFuzzy(test::DefaultFuzzy(), none, model, test::Robot(), bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("--holdout"), std::string::npos);
}

TEST(PlaneStates, TruthWithANanOrAMissingColumnIsAnErrorNamingFileAndColumn) {
  const auto data = test::SimulateDataset("tune-nan", 3, 4);
  std::string text = *ReadFile(data.truth_csv);
  // Blank the first row's vy_hit_cm_s (column 25, 0-based 24).
  const size_t line2 = text.find('\n') + 1;
  size_t pos = line2;
  for (int k = 0; k < 24; ++k) pos = text.find(',', pos) + 1;
  text.replace(pos, text.find(',', pos) - pos, "nan");
  const std::string bad = test::TempPath("nan-truth.csv");
  ASSERT_TRUE(WriteFileAtomically(bad, text).ok());
  auto s = ReadTruthPlaneStates(bad, -42.0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(bad), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("vy_hit_cm_s"), std::string::npos) << s.error().message;

  auto missing = ReadTruthPlaneStates(data.dataset_csv, -42.0);  // a dataset is not a truth file
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("t_hit_abs_ms"), std::string::npos) << missing.error().message;
}

TEST(PlaneStates, ADatasetWithoutPlaneColumnsSaysWhatIsNeeded) {
  const auto data = test::SimulateDataset("tune-nocols", 3, 5);
  auto ds = ReadDataset(data.dataset_csv);
  ASSERT_TRUE(ds.ok());
  auto s = DatasetPlaneStates(*ds, -42.0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("--truth"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("wz_hit_rad_s"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace spinstrike
