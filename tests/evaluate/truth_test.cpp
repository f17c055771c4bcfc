// evaluate-dataset --truth as a library: a small simulated run, extracted from its
// positions log, evaluated by the runtime controller and compared with the simulator's
// truth (EvaluateAgainstTruth). Ground truth the code cannot see: the simulator's own
// flights, labels shifted on purpose, predictions moved on purpose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "../common/shipped_params.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

struct Run {
  Scenario scenario;
  SimTruth truth;
  ExtractionResult extracted;
  std::vector<ThrowEvaluation> evals;
};

// 40 throws of a scenario (configs/, default the paper's); the dataset from extract-dataset's
// library call on the positions log (measured labels), every throw through the controller
// (paper regressors). Made once per scenario.
const Run& Data(const std::string& config = "paper-scenario.yml") {
  static std::map<std::string, Run> runs;
  if (auto it = runs.find(config); it != runs.end()) return it->second;
  Run r;
  const std::string dir =
      (fs::temp_directory_path() / ("spinstrike_truth_" + std::to_string(::getpid()) + "_" + config)).string();
  fs::remove_all(dir);
  auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/" + config);
  EXPECT_TRUE(sc.ok());
  r.scenario = *sc;
  SimulationOptions o;
  o.out_dir = dir;
  o.throws = 40;
  o.seed = 21;
  EXPECT_TRUE(RunSimulation(r.scenario, o).ok());
  auto src = OpenPositionsLog(dir + "/positions.csv");
  EXPECT_TRUE(src.ok());
  auto ex = ExtractDataset(**src, ExtractionOptions{});
  EXPECT_TRUE(ex.ok()) << (ex.ok() ? "" : ex.error().message);
  r.extracted = std::move(*ex);
  r.extracted.dataset.path = dir + "/dataset.csv";
  const RuntimeParams params = test::EvaluationParams(test::ShippedRuntimeParams().regressors);
  auto evals = EvaluateDataset(r.extracted.dataset, r.extracted.points, params, nullptr);
  EXPECT_TRUE(evals.ok()) << (evals.ok() ? "" : evals.error().message);
  r.evals = std::move(*evals);
  auto truth = ReadSimTruth(dir);
  EXPECT_TRUE(truth.ok()) << (truth.ok() ? "" : truth.error().message);
  r.truth = std::move(*truth);
  return runs.emplace(config, std::move(r)).first->second;
}

Result<TruthSummary> Compare(const Dataset& ds, const std::vector<ThrowEvaluation>& evals) {
  return EvaluateAgainstTruth(ds, Data().extracted.points, evals, Data().truth, Data().scenario);
}

const LabelTruthRow& LabelRow(const TruthSummary& s, const std::string& spin) {
  for (const auto& l : s.labels)
    if (l.spin == spin) return l;
  static const LabelTruthRow none;
  ADD_FAILURE() << "no label row " << spin;
  return none;
}

TEST(TruthEvaluation, ExtractedLabelsAreWithinMillimetresOfTheExactCrossing) {
  auto s = Compare(Data().extracted.dataset, Data().evals);
  ASSERT_TRUE(s.ok()) << s.error().message;
  std::printf("%s", s->BriefReport().c_str());
  EXPECT_EQ(s->dataset_throws, 40);
  EXPECT_EQ(s->truth_throws, 40);
  EXPECT_TRUE(s->truth_without_row.empty());
  const LabelTruthRow& all = LabelRow(*s, "all");
  EXPECT_EQ(all.n, 40);
  EXPECT_LT(all.x_mae_cm, 0.1);
  EXPECT_LT(all.z_mae_cm, 0.2);
  EXPECT_LT(std::abs(all.z_mean_cm), 0.1);  // the true rig: no height offset
  EXPECT_LT(all.t_mae_ms, 0.5);
  EXPECT_LT(all.x_max_cm, 0.3);
  EXPECT_LT(all.z_max_cm, 0.6);
  EXPECT_LT(all.t_max_ms, 1.5);
  int agree = 0;
  for (const auto& [key, n] : s->confusion) agree += key.first == key.second ? n : 0;
  EXPECT_EQ(agree, 40);
  // Every predictor of the controller appears, against the exact crossing.
  for (const char* p : {"paper", "physics", "refined", "plan"}) {
    bool found = false;
    for (const auto& row : s->predictors) found = found || row.predictor == p;
    EXPECT_TRUE(found) << p;
  }
  for (const auto& row : s->predictors)
    if (row.predictor == "refined") {
      // Measured 0.55 cm (top) with configs/robot.yml's 20 ms latency: the command is final
      // at the last frame at least lead + latency (120 ms) before the crossing.
      EXPECT_LT(row.z_cm.mae, 0.7) << row.spin;
    }
}

TEST(TruthEvaluation, TheTruePoint11StatePropagatedWithTheScenarioModelReproducesTheCrossing) {
  auto s = Compare(Data().extracted.dataset, Data().evals);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->x_without_state, 0);
  int n = 0;
  for (const XDecompositionRow& x : s->x_decomposition) {
    n += x.n;
    EXPECT_LT(x.exact_cm, 1e-3) << x.spin;  // the integrator, started mid-flight, finds the simulator's crossing
    EXPECT_GT(x.no_side_cm, 10 * x.exact_cm) << x.spin;  // removing spin does move the crossing
    EXPECT_GT(x.heading_n, 0);
    EXPECT_LT(x.heading_shift_max_mm, 2.0) << x.spin;  // the spin along the heading hides in the first 11 points
  }
  EXPECT_EQ(n, 40);  // no fit: every throw is a test throw
}

// Per-throw constants (configs/paper-scenario-varied.yml): the decomposition propagates each
// throw with its own constants (the exact check holds), and the floor of not knowing them is
// measured; with fixed constants that floor is zero.
TEST(TruthEvaluation, TheOwnConstantsFloorIsZeroForFixedConstantsAndMeasuredForVariedOnes) {
  auto fixed = Compare(Data().extracted.dataset, Data().evals);
  ASSERT_TRUE(fixed.ok()) << fixed.error().message;
  for (const XDecompositionRow& x : fixed->x_decomposition)
    for (const Eigen::Vector3d& v : x.population) EXPECT_LT(v.maxCoeff(), 1e-4) << x.spin;  // event location
  const auto& varied = Data("paper-scenario-varied.yml");
  auto s = EvaluateAgainstTruth(varied.extracted.dataset, varied.extracted.points, varied.evals, varied.truth,
                                varied.scenario);
  ASSERT_TRUE(s.ok()) << s.error().message;
  std::printf("%s", s->BriefReport().c_str());
  ASSERT_FALSE(s->x_decomposition.empty());
  for (const XDecompositionRow& x : s->x_decomposition) {
    EXPECT_LT(x.exact_cm, 1e-3) << x.spin;
    EXPECT_GT(x.population[0].x(), 0.3) << x.spin;  // z: e and k_D move it by ~1 cm
    EXPECT_GT(x.population[0].y(), 1.0) << x.spin;  // T_h: k_D by several ms
    EXPECT_GT(x.population[1].y(), 1.0) << x.spin;  // k_D alone
  }
  EXPECT_NE(s->FullReport().find("## Point-11 floor of the ball's own constants"), std::string::npos);
}

TEST(TruthEvaluation, AShiftedLabelShowsUpInTheLabelTableAndNotInThePredictorTable) {
  const auto before = Compare(Data().extracted.dataset, Data().evals);
  ASSERT_TRUE(before.ok());
  Dataset shifted = Data().extracted.dataset;
  DatasetRow& row = shifted.rows[5];
  row.z_hit += 3.0;
  const std::string spin = ToString(Data().truth.ThrowAtFrame(static_cast<long long>(shifted.Extra(row, "frame1")))->spin);
  auto after = Compare(shifted, Data().evals);
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_NEAR(LabelRow(*after, spin).z_max_cm, 3.0, 0.6);
  EXPECT_NEAR(LabelRow(*after, "all").z_mean_cm - LabelRow(*before, "all").z_mean_cm, 3.0 / 40, 1e-9);
  // The predictors are compared with the truth, not with the labels.
  ASSERT_EQ(after->predictors.size(), before->predictors.size());
  for (size_t i = 0; i < after->predictors.size(); ++i) EXPECT_EQ(after->predictors[i].z_cm.mae, before->predictors[i].z_cm.mae);
}

TEST(TruthEvaluation, APredictionFarFromTheCrossingIsAGrossMissWithItsTrueBounce) {
  std::vector<ThrowEvaluation> evals = Data().evals;
  ThrowEvaluation& e = evals[7];
  ASSERT_TRUE(e.by_predictor.count("physics"));
  e.by_predictor["physics"].z_hp_cm += 25.0;
  auto s = Compare(Data().extracted.dataset, evals);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const TruthThrow* t = Data().truth.ThrowAtFrame(
      static_cast<long long>(Data().extracted.dataset.Extra(Data().extracted.dataset.rows[7], "frame1")));
  ASSERT_NE(t, nullptr);
  int listed = 0;
  for (const GrossMissRow& g : s->gross_misses)
    for (const GrossMiss& m : g.misses) {
      if (g.predictor != "physics") continue;
      ++listed;
      EXPECT_EQ(m.throw_id, e.throw_id);
      EXPECT_EQ(g.spin, ToString(t->spin));
      EXPECT_NEAR(m.z_err_cm, Data().evals[7].by_predictor.at("physics").z_hp_cm + 25.0 - t->z_hit, 1e-9);
      EXPECT_EQ(m.bounce_y_cm, t->bounce_y_cm);
    }
  EXPECT_EQ(listed, 1);
}

TEST(TruthEvaluation, ARowWithoutATruthThrowAtItsFrame1IsAnErrorNamingTheFileRowAndColumn) {
  const Dataset& good = Data().extracted.dataset;
  const size_t col = static_cast<size_t>(
      std::find(good.extra_columns.begin(), good.extra_columns.end(), "frame1") - good.extra_columns.begin());
  ASSERT_LT(col, good.extra_columns.size());
  Dataset far = good;
  far.rows[2].extra[col] = 99999999;
  auto r = Compare(far, Data().evals);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(good.path + ":4: throw " + std::to_string(good.rows[2].throw_id) + ": column 'frame1'"),
            std::string::npos)
      << r.error().message;
  EXPECT_NE(r.error().message.find("99999999"), std::string::npos) << r.error().message;

  Dataset nan = good;
  nan.rows[3].extra[col] = std::nan("");
  r = Compare(nan, Data().evals);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(good.path + ":5:"), std::string::npos) << r.error().message;

  Dataset no_column = good;
  no_column.extra_columns[col] = "frame_one";
  r = Compare(no_column, Data().evals);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'frame1'"), std::string::npos) << r.error().message;

  std::vector<ThrowEvaluation> fewer(Data().evals.begin(), Data().evals.end() - 1);
  r = Compare(good, fewer);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("another dataset"), std::string::npos) << r.error().message;
}

TEST(TruthEvaluation, TheReportHasEveryTableAndTheScenarioItUsed) {
  auto s = Compare(Data().extracted.dataset, Data().evals);
  ASSERT_TRUE(s.ok());
  const std::string md = s->FullReport();
  for (const char* h : {"## Measured labels against the exact crossing", "## Spin class", "## Predictors against the exact crossing",
                        "## Gross misses", "## x_hp error decomposition", "exact (check)", "paper-scenario.yml",
                        "truth_frames.csv"})
    EXPECT_NE(md.find(h), std::string::npos) << h;
}

}  // namespace
}  // namespace spinstrike
