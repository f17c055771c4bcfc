// One decision path: on the same simulated serves, the closed loop (simulate --strike),
// evaluate-dataset (on the dataset extract-dataset makes of the positions log) and replay
// (the log frame by frame) make the same decisions — every throw, not only those whose
// point-11 class is clear, to 1e-6.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "../common/shipped_params.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

// Largest difference seen, and a failure per differing field.
struct Compare {
  double worst = 0;
  void Near(double a, double b, const std::string& what) {
    if (std::isnan(a) && std::isnan(b)) return;
    EXPECT_NEAR(a, b, 1e-6) << what;
    if (std::isfinite(a) && std::isfinite(b)) worst = std::max(worst, std::abs(a - b));
  }
  void Same(const Prediction& a, const Prediction& b, const std::string& what) {
    ASSERT_EQ(a.ok, b.ok) << what;
    if (!a.ok) return;
    Near(a.x_hp_cm, b.x_hp_cm, what + " x_hp");
    Near(a.z_hp_cm, b.z_hp_cm, what + " z_hp");
    Near(a.t_h_ms, b.t_h_ms, what + " t_h");
  }
  void Same(const StrikeCommand& a, const StrikeCommand& b, const std::string& what) {
    EXPECT_EQ(a.ok, b.ok) << what;
    EXPECT_EQ(a.spin, b.spin) << what;
    EXPECT_EQ(a.plan_spin, b.plan_spin) << what;
    EXPECT_EQ(a.spin_from_physics, b.spin_from_physics) << what;
    EXPECT_EQ(a.committed, b.committed) << what;
    EXPECT_EQ(a.replans, b.replans) << what;
    EXPECT_EQ(a.points, b.points) << what;
    Near(a.t11_ms, b.t11_ms, what + " t11");
    Same(a.primary, b.primary, what + " primary");
    Same(a.paper, b.paper, what + " paper");
    Same(a.physics, b.physics, what + " physics");
    Same(a.refined, b.refined, what + " refined");
    Near(a.t_contact_ms, b.t_contact_ms, what + " t_contact");
    Near(a.tilt_z_cm, b.tilt_z_cm, what + " tilt_z");
    Near(a.tilt_spin_per_s, b.tilt_spin_per_s, what + " tilt_spin");
    Near(a.tilt_deg, b.tilt_deg, what + " tilt");
    if (a.ok && b.ok) {
      Near(a.plan.rail_x_cm, b.plan.rail_x_cm, what + " rail");
      Near(a.plan.swing_start_ms, b.plan.swing_start_ms, what + " swing start");
    }
  }
};

TEST(OneDecisionPath, ClosedLoopEvaluateDatasetAndReplayDecideEveryThrowAlike) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_one_path_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // A parameter folder, loaded as replay and simulate --strike load it.
  const fs::path params_dir = dir / "params";
  fs::create_directories(params_dir);
  fs::copy_file(kConfigs + "paper-regressors.yml", params_dir / "regressors.yml");
  fs::copy_file(kConfigs + "fuzzy-default.yml", params_dir / "fuzzy.yml");
  fs::copy_file(kConfigs + "robot.yml", params_dir / "robot.yml");
  auto folder = LoadParamFolder(params_dir.string(), {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot});
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  auto scenario = LoadScenario(kConfigs + "paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  StrikeModel model;
  model.ball = scenario->ball;
  model.table = scenario->table;
  model.geometry = scenario->geometry;

  for (StrikePredictor kind : {StrikePredictor::kRefined, StrikePredictor::kPaper}) {
    SCOPED_TRACE(ToString(kind));
    RuntimeParams params = folder->runtime;
    ASSERT_EQ(UsePredictor(kind, &params), "");
    params.all_predictors = true;

    // The closed loop, during the simulation, on the points the rig triangulated.
    auto striker = ClosedLoopStriker::Create(params, model);
    ASSERT_TRUE(striker.ok()) << striker.error().message;
    SimulationOptions so;
    so.out_dir = (dir / "sim").string();
    so.throws = 60;
    so.seed = 23;
    so.on_throw = [&](const SimulatedThrow& th, const std::vector<WorldPoint>& observed) {
      striker->Strike(th, observed);
      return Status::Ok();
    };
    ASSERT_TRUE(RunSimulation(*scenario, so).ok());
    const std::string positions = (dir / "sim" / "positions.csv").string();

    // evaluate-dataset: extract-dataset -> files -> the controller on every throw's points.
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
    auto evals = EvaluateDataset(*dataset, *points, params, nullptr);
    ASSERT_TRUE(evals.ok()) << evals.error().message;
    ASSERT_GE(evals->size(), 50u);

    // replay: the whole log, frame by frame.
    auto controller = Controller::Create(params);
    ASSERT_TRUE(controller.ok());
    auto replay_source = OpenPositionsLog(positions);
    ASSERT_TRUE(replay_source.ok());
    std::vector<ThrowDecision> replayed;
    ASSERT_TRUE(Replay(**replay_source, **controller, &replayed).ok());

    // Match by the feature point's time (the same frame in all three).
    std::map<double, const ThrowDecision*> by_t11;
    for (const ThrowDecision& d : replayed) by_t11[d.first.t11_ms] = &d;
    std::map<double, const StrikeRecord*> struck;
    for (const StrikeRecord& r : striker->records())
      if (r.planned) struck[r.command.t11_ms] = &r;
    Compare cmp;
    int undecided = 0, replanned = 0;
    for (const ThrowEvaluation& e : *evals) {
      ASSERT_TRUE(e.decision.planned) << "throw " << e.throw_id;
      const double t11 = e.decision.first.t11_ms;
      auto r = by_t11.find(t11);
      ASSERT_NE(r, by_t11.end()) << "throw " << e.throw_id << " was not planned by replay";
      auto s = struck.find(t11);
      ASSERT_NE(s, struck.end()) << "throw " << e.throw_id << " was not planned by the closed loop";
      const std::string id = "throw " + std::to_string(e.throw_id);
      cmp.Same(e.decision.first, r->second->first, id + " at point 11, evaluate vs replay");
      cmp.Same(e.decision.last, r->second->last, id + " committed, evaluate vs replay");
      cmp.Same(e.decision.last, s->second->command, id + " committed, evaluate vs closed loop");
      undecided += e.decision.first.spin_from_physics;
      replanned += e.decision.last.replans > 0;
    }
    EXPECT_EQ(by_t11.size(), evals->size());
    std::printf("%s: %zu throws alike in all three paths (largest difference %.3g), %d undecided at point 11, "
                "%d re-planned\n",
                ToString(kind), evals->size(), cmp.worst, undecided, replanned);
    fs::remove_all(dir / "sim");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
