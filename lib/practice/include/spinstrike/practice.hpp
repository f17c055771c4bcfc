// spinstrike/practice.hpp — practice rounds in the simulator (simulate --strike
// --practice-rounds N): what a robot does to learn its tilt controllers from its own
// strikes. Each round strikes `round_throws` fresh serves with the current sets plus the
// practice plan's exploration offsets, logs strikes.csv as a robot would, learns new sets
// and the next plan from every strike logged so far (TuneFromStrikes: outcomes only, no
// truth) and judges the new sets on `eval_throws` other fresh serves without exploration
// (the same serves every round, so the rounds compare like for like).
//
// Files under out_dir: start/ (the start sets judged), round-<r>/practice/ (the round's
// simulation and strikes.csv), round-<r>/ fuzzy.yml, practice.yml, the learning report in
// round-<r>/report/, round-<r>/eval/ (the judgement's strikes.csv and strikes.md).
// Offline (target spinstrike_practice).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike_learning.hpp"

namespace spinstrike {

struct PracticeOptions {
  int rounds = 4;
  int round_throws = 150;
  int eval_throws = 300;
  std::uint64_t seed = 1;        // round r's serves: seed + r
  std::uint64_t eval_seed = 0;   // the judgement's serves (must differ from every round's)
  StrikeLearningOptions learning;
  // Strike with the truth + error stand-in (ClosedLoopStriker::CreateTruthPlusError with these
  // errors, seeded by each run's serve seed) instead of the robot's controller.
  bool truth_error = false;
  PredictionErrors errors;
  std::string out_dir;
  std::string command_line;      // provenance of the files written
  // Called as work goes: a line of text ("round 2: practice ...").
  std::function<void(const std::string&)> progress;
  Violations Validate() const;
};

struct PracticeRound {
  int round = 0;                 // 0: the start sets (judged only)
  StrikeTable practice;          // the round's own strikes (with exploration)
  StrikeTable evaluation;        // the sets learned after the round, on the judgement's serves
  StrikeLearningSummary learned; // round >= 1
  double explore_top = 0, explore_back = 0;  // share of the round's strikes explored (plan)
};

struct PracticeSummary {
  std::vector<PracticeRound> rounds;  // [0] the start sets
  std::string BriefReport() const;    // success after every round
  std::string Markdown() const;       // the table per round
};

// Runs the rounds. `params` is the robot's (regressors, fuzzy: the start sets, robot;
// UsePredictor chose the prediction it strikes with; fuzzy and robot only for the stand-in). Errors: invalid options, the closed
// loop or the simulation failing, a round whose strikes teach nothing (TuneFromStrikes).
Result<PracticeSummary> RunPracticeRounds(const Scenario& scenario, const RuntimeParams& params,
                                          const StrikeModel& model, const PracticeOptions& options);

// practice.md (the table, the plot success-per-round practice.png) into `dir`.
Status WritePracticeReport(const std::string& dir, const PracticeSummary& summary, const std::string& command);

}  // namespace spinstrike
