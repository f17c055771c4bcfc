// The evidence run of the one decision path (slow, opt-in): 500 held-out serves.
#include "one_path.hpp"
#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

using namespace test;  // NOLINT: the check's helpers
namespace fs = std::filesystem;

// The evidence run (slow): regressors fitted on 600 training serves (seed 1, as the
// pipeline), then 500 held-out serves (seed 20261217) through the three paths, refined and
// hybrid; how many are planned while the class is undecided, and how well.
TEST(OneDecisionPath, FiveHundredHeldOutServesDecideAlikeAndUndecidedThrowsAreCounted) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_one_path_500_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto scenario = LoadScenario(kConfigs + "paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  // Training: simulate, extract, fit (hybrid primary), as run-pipeline.sh does.
  SimulationOptions so;
  so.out_dir = (dir / "train").string();
  so.throws = 600;
  so.seed = 1;
  ASSERT_TRUE(RunSimulation(*scenario, so).ok());
  auto source = OpenPositionsLog((dir / "train" / "positions.csv").string());
  ASSERT_TRUE(source.ok());
  auto train = ExtractDataset(**source, ExtractionOptions{});
  ASSERT_TRUE(train.ok()) << train.error().message;
  auto fit = FitRegressors(train->dataset, &train->points, RegressorFitOptions{});
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  RuntimeParams base = test::EvaluationParams(fit->regs);
  for (StrikePredictor kind : {StrikePredictor::kRefined, StrikePredictor::kHybrid}) {
    SCOPED_TRACE(ToString(kind));
    RuntimeParams params = base;
    ASSERT_EQ(UsePredictor(kind, &params), "");
    const PathReport r = CheckOneDecisionPath(params, *scenario, 500, 20261217, dir / "test");
    EXPECT_EQ(r.throws, 500);
    Print(ToString(kind), r);
    fs::remove_all(dir / "test");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
