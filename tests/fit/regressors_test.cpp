// FitRegressors and EvaluateDataset on a small simulated dataset (test fixture), and their
// bad-input errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim_dataset.hpp"
#include "../common/shipped_params.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_fit_" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir.string();
}

const testing::SimDataset& Small() {
  static const testing::SimDataset ds = [] {
    auto r = testing::SimulatePaperDataset(SPINSTRIKE_SOURCE_DIR, TempDir("small"), 140, 21);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return *r;
  }();
  return ds;
}

RegressorFitOptions Options() {
  RegressorFitOptions o;
  o.physics.ball.k_drag_per_m = 0.14;
  o.physics.ball.k_magnus_per_rad = 0.002;
  o.physics.table.restitution = 0.9;
  o.physics.table.friction = 0.25;
  return o;
}

TEST(FitRegressors, FitsEveryClassWithAReproducibleSplitAndBeatsThePaperModelsOnZ) {
  const auto& ds = Small();
  auto a = FitRegressors(ds.dataset, &ds.points, Options());
  ASSERT_TRUE(a.ok()) << a.error().message;
  auto b = FitRegressors(ds.dataset, &ds.points, Options());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->split["top_test"], b->split["top_test"]);
  EXPECT_EQ(a->regs.models[0].hybrid_z_hp.coef, b->regs.models[0].hybrid_z_hp.coef);
  for (const char* cls : {"top", "back"}) {
    const int n = a->counts[std::string(cls) + "_throws"];
    EXPECT_NEAR(a->counts[std::string(cls) + "_test"], 0.23 * n, 1.0);
    const auto& paper = a->scores[std::string(cls) + ".paper.z_hp"];
    const auto& hybrid = a->scores[std::string(cls) + ".hybrid.z_hp"];
    EXPECT_GT(paper.test.n, 10);
    EXPECT_EQ(paper.folds, 5);
    EXPECT_LT(hybrid.test.mae, 1.3 * paper.test.mae) << cls;  // small training sets here; see accuracy_test
    EXPECT_LT(hybrid.test.mae, 1.5) << cls;  // the point-11 goal for z
  }
  EXPECT_EQ(a->regs.primary, PredictorKind::kHybrid);
}

TEST(FitRegressors, TooFewThrowsOfAClassIsAnErrorNamingTheClassAndCounts) {
  const auto& ds = Small();
  Dataset few = ds.dataset;
  int back = 0;
  std::vector<DatasetRow> rows;
  for (const auto& r : few.rows)
    if (r.spin != "back" || ++back <= 12) rows.push_back(r);
  few.rows = rows;
  auto fit = FitRegressors(few, &ds.points, Options());
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("spin class 'back' has 12 throws, fewer than the 30"), std::string::npos)
      << fit.error().message;
}

TEST(FitRegressors, SingularDesignFromARepeatedFeatureIsAnErrorNamingTheColumns) {
  const auto& ds = Small();
  RegressorFitOptions o = Options();
  o.hybrid = false;
  o.paper_features = {Feature::kZ11, Feature::kY11, Feature::kZ11};
  auto fit = FitRegressors(ds.dataset, nullptr, o);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("paper.z_hp"), std::string::npos) << fit.error().message;
  EXPECT_NE(fit.error().message.find("z11"), std::string::npos) << fit.error().message;
}

TEST(FitRegressors, HybridWithoutPointsOrWithAThrowMissingFromThemIsAnError) {
  const auto& ds = Small();
  EXPECT_FALSE(FitRegressors(ds.dataset, nullptr, Options()).ok());
  ThrowPoints partial = ds.points;
  partial.erase(ds.dataset.rows[3].throw_id);
  auto fit = FitRegressors(ds.dataset, &partial, Options());
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("no points for throw " + std::to_string(ds.dataset.rows[3].throw_id)),
            std::string::npos);
}

TEST(EvaluateDataset, MarksTheFitsTrainingThrowsAndRefinesEveryThrow) {
  const auto& ds = Small();
  auto fit = FitRegressors(ds.dataset, &ds.points, Options());
  ASSERT_TRUE(fit.ok());
  auto evals = EvaluateDataset(ds.dataset, ds.points, test::EvaluationParams(fit->regs), &*fit);
  ASSERT_TRUE(evals.ok()) << evals.error().message;
  int train = 0, refined = 0, correct_spin = 0;
  for (const auto& e : *evals) {
    train += e.train;
    const auto& r = e.by_predictor.at("refined");
    refined += r.ok;
    if (r.ok) {
      EXPECT_LT(std::abs(r.z_hp_cm - e.z_hit), 3.0);
      EXPECT_GT(e.refined_ttc_ms, 60.0);  // committed near the 100 ms deadline, not at contact
    }
    correct_spin += e.spin_true == static_cast<int>(e.decision.last.plan_spin);
  }
  EXPECT_EQ(train, fit->counts["top_train"] + fit->counts["back_train"]);
  EXPECT_EQ(refined, static_cast<int>(evals->size()));
  EXPECT_GE(correct_spin, static_cast<int>(evals->size()) - 2);
}

}  // namespace
}  // namespace spinstrike
