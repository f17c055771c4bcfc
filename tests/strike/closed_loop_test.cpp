// The closed loop on simulated throws: the truth + error predictor's statistics, and the
// records it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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

}  // namespace
}  // namespace spinstrike
