// The Table 5 analogue of docs/strike.md (slow): tune on 300 simulated throws, then run the
// closed loop with the truth + error predictor (paper-sized errors) on 300 fresh throws
// with the default and the tuned sets. Prints the tables; the tuned sets must do better.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sim_dataset.hpp"
#include "spinstrike/tune.hpp"

namespace spinstrike {
namespace {

StrikeTable RunClosedLoop(const test::SimulatedData& data, const FuzzyParams& fuzzy, const PredictionErrors& errors) {
  const Scenario sc = test::PaperScenario();
  ParamsFolder folder;
  folder.fuzzy = fuzzy;
  folder.robot = test::Robot();
  auto rng = std::make_shared<Rng>(12345);
  auto striker = ClosedLoopStriker::Create(folder, test::ModelFor(sc),
                                           [&](const SimulatedThrow& th, const std::vector<ThrowPoint>& pts) {
                                             return PredictTruthPlusError(th, pts, sc.ball, errors, *rng);
                                           });
  if (!striker) throw std::runtime_error(striker.error().message);
  for (size_t i = 0; i < data.throws.size(); ++i) striker->Strike(data.throws[i], data.observed[i]);
  return striker->table();
}

double Rate(const StrikeTable& t, const std::string& spin) {
  const auto& c = t.by_spin.at(spin);
  return static_cast<double>(c.success) / (c.success + c.failed);
}

TEST(Table5, TunedSetsReturnMoreBallsThanTheDefaultsWithPaperSizedPredictionErrors) {
  const auto train = test::SimulateDataset("table5-train", 300, 101);
  const auto eval = test::SimulateDataset("table5-eval", 300, 202);
  auto ds = ReadDataset(train.dataset_csv);
  ASSERT_TRUE(ds.ok());
  const RobotParams robot = test::Robot();
  auto states = ReadTruthPlaneStates(train.truth_csv, robot.hitting_plane_y_cm);
  ASSERT_TRUE(states.ok());
  const StrikeModel model = test::ModelFor(test::PaperScenario());
  auto samples = BuildTuningSamples(*ds, *states, model, robot, IdealTiltOptions{},
                                    [](const DatasetRow& r, double* z, double* s) {
                                      *z = r.z_hit;
                                      *s = std::abs(r.az_vy11);
                                    },
                                    nullptr);
  ASSERT_TRUE(samples.ok());
  auto tuned = TuneFuzzy(test::DefaultFuzzy(), *samples, model, robot, TuneOptions{});
  ASSERT_TRUE(tuned.ok()) << tuned.error().message;
  std::cout << "## tuning\n" << tuned->BriefReport() << "\n" << tuned->FullReport();
  ASSERT_TRUE(SaveFuzzyParams(test::TempPath("tuned.yml"), tuned->tuned, "table5_test", {}).ok());
  std::cout << "tuned sets: " << test::TempPath("tuned.yml") << "\n";

  const PredictionErrors paper;
  PredictionErrors perfect{0, 0, 0, 0, 0, 0, 0.0, 0.0};
  for (const auto& [name, errors] : {std::pair{"paper-sized errors", paper}, {"perfect prediction", perfect}}) {
    const StrikeTable def = RunClosedLoop(eval, test::DefaultFuzzy(), errors);
    const StrikeTable tun = RunClosedLoop(eval, tuned->tuned, errors);
    std::cout << "\n## default sets, " << name << "\n" << def.BriefReport() << "\n" << def.Markdown();
    std::cout << "\n## tuned sets, " << name << "\n" << tun.BriefReport() << "\n" << tun.Markdown();
    EXPECT_GT(Rate(tun, "top"), Rate(def, "top"));
    EXPECT_GT(Rate(tun, "back"), Rate(def, "back"));
  }
}

}  // namespace
}  // namespace spinstrike
