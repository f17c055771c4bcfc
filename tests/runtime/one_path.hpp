// The one-decision-path check shared by replay_test (60 serves) and the slow evidence run
// (500 held-out serves): the closed loop, evaluate-dataset and replay on the same serves.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "../common/shipped_params.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike::test {


namespace fs = std::filesystem;
inline const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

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

// What the three paths decided on one simulation, and how the undecided throws fared.
struct PathReport {
  int throws = 0, undecided = 0, replanned = 0;
  double worst = 0;
  // Per dataset class (top, back): throws undecided at point 11, their plan's mean |error|
  // against the labels, and those committed with another class's tilt controller.
  std::map<std::string, std::vector<double>> undecided_err_z_cm, undecided_err_t_ms;
  std::map<std::string, int> undecided_n, undecided_other_class;
};

// Simulates `throws` serves with the closed loop attached, extracts the dataset of the same
// log, evaluates it and replays the log: every throw's decisions compared to 1e-6.
inline PathReport CheckOneDecisionPath(const RuntimeParams& params, const Scenario& scenario, int throws, long long seed,
                                const fs::path& dir) {
  PathReport out;
  StrikeModel model;
  model.ball = scenario.ball;
  model.table = scenario.table;
  model.geometry = scenario.geometry;
  // The closed loop, during the simulation, on the points the rig triangulated.
  auto striker = ClosedLoopStriker::Create(params, model);
  EXPECT_TRUE(striker.ok()) << striker.error().message;
  if (!striker.ok()) return out;
  SimulationOptions so;
  so.out_dir = (dir / "sim").string();
  so.throws = throws;
  so.seed = seed;
  so.on_throw = [&](const SimulatedThrow& th, const std::vector<WorldPoint>& observed) {
    striker->Strike(th, observed);
    return Status::Ok();
  };
  EXPECT_TRUE(RunSimulation(scenario, so).ok());
  const std::string positions = (dir / "sim" / "positions.csv").string();

  // evaluate-dataset: extract-dataset -> files -> the controller on every throw's points.
  auto source = OpenPositionsLog(positions);
  EXPECT_TRUE(source.ok());
  auto extracted = ExtractDataset(**source, ExtractionOptions{});
  EXPECT_TRUE(extracted.ok()) << extracted.error().message;
  if (!extracted.ok()) return out;
  const std::string dataset_path = (dir / "dataset.csv").string();
  EXPECT_TRUE(WriteDataset(dataset_path, extracted->dataset).ok());
  EXPECT_TRUE(WriteThrowPoints(DatasetPointsPath(dataset_path), extracted->points).ok());
  auto dataset = ReadDataset(dataset_path);
  auto points = ReadThrowPoints(DatasetPointsPath(dataset_path));
  EXPECT_TRUE(dataset.ok() && points.ok());
  auto evals = EvaluateDataset(*dataset, *points, params, nullptr);
  EXPECT_TRUE(evals.ok()) << evals.error().message;
  if (!evals.ok()) return out;

  // replay: the whole log, frame by frame.
  auto controller = Controller::Create(params);
  EXPECT_TRUE(controller.ok());
  auto replay_source = OpenPositionsLog(positions);
  EXPECT_TRUE(replay_source.ok());
  std::vector<ThrowDecision> replayed;
  EXPECT_TRUE(Replay(**replay_source, **controller, &replayed).ok());

  // Match by the feature point's time (the same frame in all three).
  std::map<double, const ThrowDecision*> by_t11;
  for (const ThrowDecision& d : replayed) by_t11[d.first.t11_ms] = &d;
  std::map<double, const StrikeRecord*> struck;
  for (const StrikeRecord& r : striker->records())
    if (r.planned) struck[r.command.t11_ms] = &r;
  Compare cmp;
  for (const ThrowEvaluation& e : *evals) {
    EXPECT_TRUE(e.decision.planned) << "throw " << e.throw_id;
    if (!e.decision.planned) continue;
    const double t11 = e.decision.first.t11_ms;
    auto r = by_t11.find(t11);
    auto s = struck.find(t11);
    EXPECT_NE(r, by_t11.end()) << "throw " << e.throw_id << " was not planned by replay";
    EXPECT_NE(s, struck.end()) << "throw " << e.throw_id << " was not planned by the closed loop";
    if (r == by_t11.end() || s == struck.end()) continue;
    const std::string id = "throw " + std::to_string(e.throw_id);
    cmp.Same(e.decision.first, r->second->first, id + " at point 11, evaluate vs replay");
    cmp.Same(e.decision.last, r->second->last, id + " committed, evaluate vs replay");
    cmp.Same(e.decision.last, s->second->command, id + " committed, evaluate vs closed loop");
    ++out.throws;
    out.replanned += e.decision.last.replans > 0;
    if (!e.decision.first.spin_from_physics) continue;
    ++out.undecided;
    const std::string spin = ToString(e.spin);
    ++out.undecided_n[spin];
    out.undecided_other_class[spin] += e.decision.last.plan_spin != e.spin;
    if (e.primary.ok) {
      out.undecided_err_z_cm[spin].push_back(std::abs(e.primary.z_hp_cm - e.z_hit));
      out.undecided_err_t_ms[spin].push_back(std::abs(e.primary.t_h_ms - e.t_hit_ms));
    }
  }
  EXPECT_EQ(by_t11.size(), evals->size());
  out.worst = cmp.worst;
  return out;
}

inline double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

inline void Print(const char* what, const PathReport& r) {
  std::printf("%s: %d throws alike in all three paths (largest difference %.3g), %d undecided at point 11, "
              "%d re-planned\n",
              what, r.throws, r.worst, r.undecided, r.replanned);
  for (const auto& [spin, n] : r.undecided_n)
    std::printf("  undecided %s: %d, plan at point 11 |z| %.2f cm, |T_h| %.2f ms, committed with another class %d\n",
                spin.c_str(), n, Mean(r.undecided_err_z_cm.at(spin)), Mean(r.undecided_err_t_ms.at(spin)),
                r.undecided_other_class.at(spin));
}

inline RuntimeParams FolderParams(const fs::path& params_dir) {
  auto folder = LoadParamFolder(params_dir.string(), {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot});
  EXPECT_TRUE(folder.ok()) << folder.error().message;
  return folder.ok() ? folder->runtime : RuntimeParams{};
}

}  // namespace spinstrike::test
