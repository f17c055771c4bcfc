// One code path: the controller replaying a simulated positions log gives the numbers
// evaluate-dataset computes from the dataset extract-dataset made of the same log.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "spinstrike/evaluate.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

TEST(Replay, EqualsEvaluateDatasetOnTheSameSimulatedThrows) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_replay_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto scenario = LoadScenario(kConfigs + "paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  SimulationOptions so;
  so.out_dir = (dir / "sim").string();
  so.throws = 40;
  so.seed = 23;
  ASSERT_TRUE(RunSimulation(*scenario, so).ok());
  const std::string positions = (dir / "sim" / "positions.csv").string();

  // Offline path: extract-dataset -> files -> evaluate-dataset.
  auto source = OpenPositionsLog(positions);
  ASSERT_TRUE(source.ok());
  auto extracted = ExtractDataset(**source, ExtractionOptions{});
  ASSERT_TRUE(extracted.ok()) << extracted.error().message;
  const std::string dataset_path = (dir / "dataset.csv").string();
  ASSERT_TRUE(WriteDataset(dataset_path, extracted->dataset).ok());
  ASSERT_TRUE(WriteThrowPoints(DatasetPointsPath(dataset_path), extracted->points).ok());
  auto dataset = ReadDataset(dataset_path);
  ASSERT_TRUE(dataset.ok());
  auto points = ReadThrowPoints(DatasetPointsPath(dataset_path));
  ASSERT_TRUE(points.ok());
  auto regs = LoadRegressors(kConfigs + "paper-regressors.yml");
  ASSERT_TRUE(regs.ok());
  auto evals = EvaluateDataset(*dataset, &*points, *regs, EvaluationOptions{});
  ASSERT_TRUE(evals.ok()) << evals.error().message;
  ASSERT_GE(evals->size(), 30u);

  // Runtime path: a parameter folder, the controller over the same log.
  const fs::path params = dir / "params";
  fs::create_directories(params);
  fs::copy_file(kConfigs + "paper-regressors.yml", params / "regressors.yml");
  fs::copy_file(kConfigs + "fuzzy-default.yml", params / "fuzzy.yml");
  fs::copy_file(kConfigs + "robot.yml", params / "robot.yml");
  fs::copy_file(dir / "sim" / "stereo.yml", params / "stereo.yml");
  auto set = LoadParamFolder(params.string(), {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot, ParamFileKind::kStereo});
  ASSERT_TRUE(set.ok()) << set.error().message;
  set->runtime.all_predictors = true;
  auto controller = Controller::Create(set->runtime);
  ASSERT_TRUE(controller.ok());
  auto replay_source = OpenPositionsLog(positions);
  ASSERT_TRUE(replay_source.ok());
  std::vector<ReplayRow> rows;
  auto sum = Replay(**replay_source, **controller, &rows);
  ASSERT_TRUE(sum.ok());
  std::map<int, const ReplayRow*> by_id;
  for (const ReplayRow& r : rows) by_id[r.throw_id] = &r;
  ASSERT_TRUE(WriteReplayCsv((dir / "replay.csv").string(), rows).ok());

  int matched = 0, same_spin = 0, same_spin_at_commit = 0, refined_compared = 0;
  double worst = 0;
  auto expect_same = [&](const Prediction& offline, const Prediction& runtime, int id, const char* what) {
    ASSERT_EQ(offline.ok, runtime.ok) << "throw " << id << " " << what;
    if (!offline.ok) return;
    EXPECT_NEAR(runtime.x_hp_cm, offline.x_hp_cm, 1e-6) << "throw " << id << " " << what;
    EXPECT_NEAR(runtime.z_hp_cm, offline.z_hp_cm, 1e-6) << "throw " << id << " " << what;
    EXPECT_NEAR(runtime.t_h_ms, offline.t_h_ms, 1e-6) << "throw " << id << " " << what;
    worst = std::max({worst, std::abs(runtime.x_hp_cm - offline.x_hp_cm), std::abs(runtime.z_hp_cm - offline.z_hp_cm),
                      std::abs(runtime.t_h_ms - offline.t_h_ms)});
  };
  for (size_t k = 0; k < evals->size(); ++k) {
    const ThrowEvaluation& e = (*evals)[k];
    const DatasetRow& row = dataset->rows[k];
    auto it = by_id.find(e.throw_id);
    ASSERT_NE(it, by_id.end()) << "throw " << e.throw_id << " was not planned by the controller";
    ++matched;
    const StrikeCommand& first = it->second->first;
    const StrikeCommand& last = it->second->last;
    EXPECT_NEAR(first.t11_ms, row.t11_ms, 1e-6);
    // The physics predictor does not depend on the spin class: equal on every throw.
    expect_same(e.by_predictor.at("physics"), first.physics, e.throw_id, "physics");
    // The paper models are chosen by the class; the runtime classifies from the first 11
    // points, the dataset from all pre-bounce points. Where they agree, equal numbers.
    // Until the commit the controller re-classifies from the pre-bounce points it has, so the
    // committed command carries the dataset's class (all pre-bounce points).
    same_spin_at_commit += last.spin == e.spin;
    if (first.spin != e.spin)
      std::printf("  throw %d: point 11 %s (score %.2f, %d points), commit %s (%d points), dataset %s\n", e.throw_id,
                  ToString(first.spin), first.spin_score, first.spin_points, ToString(last.spin), last.spin_points,
                  ToString(e.spin));
    if (first.spin == e.spin) {
      ++same_spin;
      expect_same(e.by_predictor.at("paper"), first.paper, e.throw_id, "paper");
      // The refinement is seeded with the primary prediction at point 11; evaluate-dataset
      // stops feeding at the labelled contact, the controller at its commit: compare when
      // the controller's last point came before the contact.
      if (last.committed && last.t_latest_ms < row.t11_ms + row.t_hit_ms) {
        ++refined_compared;
        expect_same(e.by_predictor.at("refined"), last.refined, e.throw_id, "refined");
      }
    }
  }
  std::printf("replay vs evaluate-dataset: %d throws matched, %d same spin class at point 11, %d at the commit, "
              "%d refined compared, largest difference %.3g\n",
              matched, same_spin, same_spin_at_commit, refined_compared, worst);
  EXPECT_GE(same_spin_at_commit, matched - 1);
  EXPECT_EQ(matched, static_cast<int>(evals->size()));
  EXPECT_GE(same_spin, matched * 3 / 4);
  EXPECT_GE(refined_compared, same_spin / 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
