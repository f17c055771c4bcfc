// The issue's accuracy goals on simulator ground truth (~3 s). Fit on one seed,
// evaluate on another never used in development (seed 9001), >= 100 test throws per class.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim_dataset.hpp"
#include "../common/shipped_params.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_acc_" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(Accuracy, HybridAndRefinedPredictorsMeetTheIssueGoalsOnAnUnseenSeed) {
  auto train = testing::SimulatePaperDataset(SPINSTRIKE_SOURCE_DIR, TempDir("train"), 800, 4242);
  auto test = testing::SimulatePaperDataset(SPINSTRIKE_SOURCE_DIR, TempDir("test"), 260, 9001);
  ASSERT_TRUE(train.ok() && test.ok());
  RegressorFitOptions o;
  o.physics.ball.k_drag_per_m = 0.14;
  o.physics.ball.k_magnus_per_rad = 0.002;
  o.physics.table.restitution = 0.9;
  o.physics.table.friction = 0.25;
  o.test_fraction = 0.0;
  auto fit = FitRegressors(train->dataset, &train->points, o);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  auto evals = EvaluateDataset(test->dataset, test->points, test::EvaluationParams(fit->regs), &*fit);
  ASSERT_TRUE(evals.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    std::map<std::string, std::vector<double>> ez, et, ex;
    for (const auto& e : *evals) {
      if (e.spin != spin) continue;
      for (const auto& [name, p] : e.by_predictor) {
        ez[name].push_back(p.z_hp_cm - e.z_hit);
        et[name].push_back(p.t_h_ms - e.t_hit_ms);
        ex[name].push_back(p.x_hp_cm - e.x_hit);
      }
    }
    ASSERT_GE(ez["hybrid"].size(), 100u);
    const double t_goal = spin == SpinClass::kTop ? 5.0 : 8.0;
    EXPECT_LE(AbsErrorStats(ez["hybrid"]).mae, 1.5) << ToString(spin);
    EXPECT_LE(AbsErrorStats(et["hybrid"]).mae, t_goal) << ToString(spin);
    EXPECT_LE(AbsErrorStats(ez["refined"]).mae, 0.7) << ToString(spin);
    EXPECT_LE(AbsErrorStats(ex["refined"]).mae, 0.7) << ToString(spin);
    EXPECT_LE(AbsErrorStats(et["refined"]).mae, 2.0) << ToString(spin);
    // x at point 11 is limited by the spin-axis jitter (w along the flight is unobservable
    // before the bounce): documented in docs/predict.md, checked against 3 cm here.
    EXPECT_LE(AbsErrorStats(ex["hybrid"]).mae, 3.0) << ToString(spin);
  }
}

}  // namespace
}  // namespace spinstrike
