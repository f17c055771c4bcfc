// One decision path: on the same simulated serves, the closed loop (simulate --strike),
// evaluate-dataset (on the dataset extract-dataset makes of the positions log) and replay
// (the log frame by frame) make the same decisions — every throw, not only those whose
// point-11 class is clear, to 1e-6.
#include "one_path.hpp"

namespace spinstrike {
namespace {

using namespace test;  // NOLINT: the check's helpers
namespace fs = std::filesystem;

TEST(OneDecisionPath, ClosedLoopEvaluateDatasetAndReplayDecideEveryThrowAlike) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_one_path_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // A parameter folder, loaded as replay and simulate --strike load it.
  const fs::path params_dir = dir / "params";
  fs::create_directories(params_dir);
  fs::copy_file(kConfigs + "paper-regressors.yml", params_dir / "regressors.yml");
  fs::copy_file(kConfigs + "fuzzy-default.yml", params_dir / "fuzzy.yml");
  fs::copy_file(kConfigs + "robot.yml", params_dir / "robot.yml");
  auto scenario = LoadScenario(kConfigs + "paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  for (StrikePredictor kind : {StrikePredictor::kRefined, StrikePredictor::kPaper}) {
    SCOPED_TRACE(ToString(kind));
    RuntimeParams params = FolderParams(params_dir);
    ASSERT_EQ(UsePredictor(kind, &params), "");
    params.all_predictors = true;
    const PathReport r = CheckOneDecisionPath(params, *scenario, 60, 23, dir);
    EXPECT_EQ(r.throws, 60);
    EXPECT_GE(r.undecided, 1) << "the serves should include weak spins";
    Print(ToString(kind), r);
    fs::remove_all(dir / "sim");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
