// The closed loop on simulated throws: the truth + error predictor's statistics, and the
// records it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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

ParamFolder DefaultFolder() {
  ParamFolder p;
  auto fuzzy = LoadFuzzyParams(test::kSource + "/configs/fuzzy-default.yml");
  if (!fuzzy) throw std::runtime_error(fuzzy.error().message);
  p.runtime.fuzzy = *fuzzy;
  p.runtime.robot = test::Robot();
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
  auto rng = std::make_shared<Rng>(2);
  auto striker = ClosedLoopStriker::Create(DefaultFolder(), test::ModelFor(sc),
                                           [&](const SimulatedThrow& th, const std::vector<WorldPoint>& pts) {
                                             return PredictTruthPlusError(th, pts, sc.ball, exact, *rng);
                                           });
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

}  // namespace
}  // namespace spinstrike
