// spinstrike tune-fuzzy — fit the tilt controllers' membership sets to ideal tilts (truth), or
// learn them from logged strike outcomes (--strikes).
#include <cmath>
#include <filesystem>
#include <map>
#include <iostream>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike.hpp"
#include "spinstrike/strike_learning.hpp"
#include "spinstrike/tune.hpp"

namespace spinstrike::cli {
namespace {

// The controller inputs of a training throw as the robot sees them: the runtime controller
// (evaluate-dataset's decisions on the dataset and its _points.csv), set up to strike with
// `predictor` as simulate --strike is, gives the committed command's tilt inputs (z_hp and
// |az_vy11|). Throws it did not plan are counted in *unplanned and left out. The ideal tilt
// stays the truth's.
Result<TuningInputs> MakeTuningInputs(const Dataset& ds, const std::string& regs_path, const RegressorsFile& regs,
                                      const FuzzyParams& fuzzy, const RobotParams& robot, const std::string& predictor,
                                      int* unplanned) {
  auto points = ReadThrowPoints(DatasetPointsPath(ds.path));
  if (!points) return Error{points.error().message + " (the controller runs on the throws' points)"};
  RuntimeParams params;
  params.regressors = regs.regs;
  params.fuzzy = fuzzy;
  params.robot = robot;
  ExtractionOptions extract;
  extract.features.point = regs.regs.feature_point;
  UseExtractionOptions(extract, &params);
  if (Status s = UsePredictorOption(predictor, regs_path, &params); !s) return s.error();
  auto evals = EvaluateDataset(ds, *points, params, &regs);
  if (!evals) return evals.error();
  auto inputs = std::make_shared<std::map<int, std::pair<double, double>>>();
  for (const ThrowEvaluation& e : *evals) {
    const StrikeCommand& c = e.decision.last;
    if (e.decision.planned && c.refined.ok && c.tilt_status == TiltStatus::kOk)
      (*inputs)[e.throw_id] = {c.tilt_z_cm, c.tilt_spin_per_s};
    else
      ++*unplanned;
  }
  return TuningInputs([inputs](const DatasetRow& row, double* z_hp_cm, double* spin_per_s) {
    auto it = inputs->find(row.throw_id);
    *z_hp_cm = it != inputs->end() ? it->second.first : std::nan("");
    *spin_per_s = it != inputs->end() ? it->second.second : std::nan("");
  });
}

// tune-fuzzy --strikes: the sets and the next practice round from logged strikes alone.
int RunFromStrikes(const std::vector<std::string>& logs, const std::string& fuzzy_path, const std::string& robot_path,
                   const std::string& out, const std::string& practice_out, const std::string& report,
                   StrikeLearningOptions options, bool quiet) {
  const char* cmd = "tune-fuzzy";
  auto start = LoadFuzzyParams(fuzzy_path);
  if (!start) return Fail(cmd, start.error());
  auto robot = LoadRobotParams(robot_path);
  if (!robot) return Fail(cmd, robot.error());
  std::vector<StrikeOutcome> strikes;
  StrikeLogSummary read;
  for (const std::string& log : logs)
    if (Status st = ReadStrikeOutcomes(log, &strikes, &read); !st) return Fail(cmd, st.error());
  if (!quiet)
    std::cerr << "tune-fuzzy: " << read.rows << " strikes read from " << logs.size() << " log(s): " << read.used
              << " with the controller's inputs and tilt, " << read.unplanned << " without a plan, " << read.no_class
              << " of class none\n";
  auto summary = TuneFromStrikes(*start, strikes, *robot, options);
  if (!summary) {
    std::string files;
    for (const std::string& log : logs) files += (files.empty() ? "" : ", ") + log;
    return Fail(cmd, Error{files + ": " + summary.error().message});
  }
  std::vector<std::string> inputs = logs;
  inputs.push_back(fuzzy_path);
  inputs.push_back(robot_path);
  if (Status st = SaveFuzzyParams(out, summary->tuned, CommandLine(), inputs); !st) return Fail(cmd, st.error());
  if (Status st = SavePracticePlan(practice_out, summary->practice,
                                   "tilt offsets of the next practice round (tune-fuzzy --strikes)", CommandLine(), inputs);
      !st)
    return Fail(cmd, st.error());
  if (!report.empty())
    if (Status st = WriteStrikeLearningReport(report, *summary, strikes, CommandLine()); !st) return Fail(cmd, st.error());
  std::cout << summary->BriefReport() << "\n" << summary->FullReport();
  std::cout << "wrote: " << out << " " << practice_out;
  if (!report.empty()) std::cout << " " << JoinPath(report, "tune-fuzzy.md");
  std::cout << std::endl;
  return kExitOk;
}

void RegisterTuneFuzzy(CLI::App& app, Runner& runner) {
  struct Args {
    std::vector<std::string> strikes;
    std::string practice_out;
    StrikeLearningOptions learning;
    std::string dataset, regressors, out, report, truth, scenario, strike;
    std::string predictor = "refined";
    std::string loss = "window";
    std::string robot, fuzzy;  // empty: the shipped robot.yml, fuzzy-default.yml (ShippedConfig)
    TuneOptions tune;
    long long seed = 1;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "tune-fuzzy",
      "Tune the membership sets of both racket-tilt controllers to the ideal tilts of training throws,\n"
      "or learn them from the robot's strike outcomes (--strikes, below).\n"
      "The controller inputs are the runtime controller's (the robot's decision path on the dataset's points,\n"
      "striking with --predictor): the predicted z_hp and |az_vy11| it commits with.\n"
      "For every top/back throw of --dataset the ideal tilt (the middle of the success window of tilt, or the\n"
      "tilt landing on strike.yml's target) is found in\n"
      "the strike simulation with the true ball at the hitting plane (--truth truth.csv of simulate, or\n"
      "the dataset's columns vx_hit_cm_s..wz_hit_rad_s); Ceres fits the sets (rules unchanged) on a\n"
      "training split; held-out tilt error and strike success before/after are printed; --out gets the\n"
      "tuned fuzzy.yml with provenance, --report a Markdown report with plots.\n"
      "With --strikes CSV... instead (what a robot logs: strikes.csv of simulate --strike or the robot's own),\n"
      "the sets are learned from the strike outcomes alone — no truth, no simulator: per spin class a model\n"
      "of the verdict (net: face too closed, long: too open, ok inside) against the tilt used given the\n"
      "controller's inputs z_hp and spin_per_s, whose window centre the sets are fitted to (--fuzzy: the\n"
      "sets the strikes were made with or the last round's); --practice-out gets the next practice round's\n"
      "tilt offsets, exploring where the model is unsure at a bounded cost (docs/strike-learning.md).\n"
      "Example: spinstrike tune-fuzzy --dataset out/dataset.csv --regressors out/regressors.yml --truth out/sim/truth.csv --out fuzzy.yml --report reports/tune\n"
      "Example: spinstrike tune-fuzzy --strikes round1/strikes.csv --fuzzy configs/fuzzy-default.yml --out round1/fuzzy.yml");
  CLI::Option* dataset_opt = sub->add_option("--dataset", args->dataset, "Dataset CSV (INTERFACES.md)");
  CLI::Option* regressors_opt = sub->add_option(
      "--regressors", args->regressors, "regressors.yml: the controller inputs are the predicted z_hp (as the robot sees it)");
  CLI::Option* strikes = sub->add_option("--strikes", args->strikes,
                                         "Strikes CSV(s) to learn from (INTERFACES.md: z_hp, spin_per_s, tilt_deg, reason)");
  strikes->excludes(dataset_opt)->excludes(regressors_opt);
  sub->add_option("--practice-out", args->practice_out,
                  "--strikes: the next practice round's tilt offsets (practice.yml; default: beside --out)");
  sub->add_option("--explore-budget", args->learning.explore_budget,
                  "--strikes: expected returns a practice round may give up for exploring (share of its strikes)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--explore-share", args->learning.explore_share_max, "--strikes: share of strikes explored at most")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--min-strikes", args->learning.min_strikes,
                  "--strikes: strikes with a verdict on the tilt (ok, net, long) a class needs to be learned")
      ->check(CLI::Range(3, 1000000))
      ->capture_default_str();
  AddPredictorOption(*sub, args->predictor);
  sub->add_option("--out", args->out, "Tuned fuzzy.yml to write")->required();
  sub->add_option("--truth", args->truth, "truth.csv of spinstrike simulate (ball state at the plane per throw)");
  sub->add_option("--robot", args->robot, "robot.yml (default: the shipped configs/robot.yml)");
  sub->add_option("--fuzzy", args->fuzzy, "Start fuzzy.yml (default: the shipped configs/fuzzy-default.yml)");
  sub->add_option("--strike", args->strike, "strike.yml (racket model and target; built-in defaults otherwise)");
  sub->add_option("--scenario", args->scenario, "Scenario file whose ball and table model to use (defaults otherwise)");
  sub->add_option("--report", args->report, "Report folder (Markdown + PNG plots)");
  sub->add_option("--seed", args->seed, "Seed of the train/held-out split")->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--holdout", args->tune.holdout_fraction, "Share of throws held out")
      ->check(CLI::Range(0.01, 0.99))
      ->capture_default_str();
  sub->add_option("--iterations", args->tune.max_iterations, "Ceres iterations at most")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--loss", args->loss,
                  "window (default): the margin fit, then one with a dead zone of --dead-fraction of each half\n"
                  "window; margin: tilt error in units of each throw's half success window; tilt: plain error")
      ->check(CLI::IsMember({"window", "margin", "tilt"}))
      ->capture_default_str();
  sub->add_option("--dead-fraction", args->tune.dead_fraction, "window loss: dead zone as a share of the half window")
      ->check(CLI::Range(0.01, 0.99))
      ->capture_default_str();
  sub->add_option("--prior-weight", args->tune.prior_weight, "Pull toward the start sets (deg per logit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const char* cmd = "tune-fuzzy";
      if (!args->strikes.empty()) {
        if (args->fuzzy.empty()) {
          std::cerr << "spinstrike tune-fuzzy: error: --strikes needs --fuzzy: the sets the strikes were made with (or "
                       "the last round's)\nRun with --help for more information.\n";
          return kExitBadUsage;
        }
        if (Status s = DefaultToShipped(&args->robot, "robot.yml"); !s) return Fail(cmd, s.error());
        if (args->practice_out.empty())
          args->practice_out = JoinPath(std::filesystem::path(args->out).parent_path().string(), "practice.yml");
        args->learning.sets.seed = static_cast<std::uint64_t>(args->seed);
        args->learning.sets.max_iterations = args->tune.max_iterations;
        args->learning.sets.prior_weight = args->tune.prior_weight;
        args->learning.sets.dead_fraction = args->tune.dead_fraction;
        TuneLossFromString(args->loss, &args->learning.sets.loss);
        return RunFromStrikes(args->strikes, args->fuzzy, args->robot, args->out, args->practice_out, args->report,
                              args->learning, args->common.quiet);
      }
      if (args->dataset.empty() || args->regressors.empty()) {
        std::cerr << "spinstrike tune-fuzzy: error: expected --dataset and --regressors (tune to the truth's ideal tilts) "
                     "or --strikes (learn from strike outcomes)\nRun with --help for more information.\n";
        return kExitBadUsage;
      }
      auto dataset = ReadDataset(args->dataset);
      if (!dataset) return Fail(cmd, dataset.error());
      auto regs = LoadRegressors(args->regressors);
      if (!regs) return Fail(cmd, regs.error());
      for (auto [path, name] : {std::pair{&args->robot, "robot.yml"}, {&args->fuzzy, "fuzzy-default.yml"}})
        if (Status s = DefaultToShipped(path, name); !s) return Fail(cmd, s.error());
      auto robot = LoadRobotParams(args->robot);
      if (!robot) return Fail(cmd, robot.error());
      auto start = LoadFuzzyParams(args->fuzzy);
      if (!start) return Fail(cmd, start.error());
      StrikeParams strike;
      if (!args->strike.empty()) {
        auto s = LoadStrikeParams(args->strike);
        if (!s) return Fail(cmd, s.error());
        strike = *s;
      }
      if (!args->scenario.empty()) {
        auto sc = LoadScenario(args->scenario);
        if (!sc) return Fail(cmd, sc.error());
        strike.model.ball = sc->ball;
        strike.model.table = sc->table;
        strike.model.geometry = sc->geometry;
      }
      auto states = args->truth.empty() ? DatasetPlaneStates(*dataset, robot->hitting_plane_y_cm)
                                        : ReadTruthPlaneStates(args->truth, robot->hitting_plane_y_cm);
      if (!states) return Fail(cmd, states.error());
      int unplanned = 0;
      auto inputs = MakeTuningInputs(*dataset, args->regressors, *regs, *start, *robot, args->predictor, &unplanned);
      if (!inputs) return Fail(cmd, inputs.error());
      if (unplanned > 0 && !args->common.quiet)
        std::cerr << "tune-fuzzy: note: the controller planned no strike for " << unplanned << " throws (left out)\n";
      Progress progress("ideal tilts", args->common.quiet);
      SampleBuildSummary built;
      auto samples = BuildTuningSamples(*dataset, *states, strike.model, *robot, strike.ideal, *inputs,
                                        &built, 30.0, 5.0,
                                        [&progress](int done, int total) { progress.Update(done, total); });
      progress.Done();
      if (!samples) return Fail(cmd, samples.error());
      std::cout << "ideal tilts: " << built.used << " of " << built.rows << " throws (no spin class "
                << built.no_spin_class << ", no plane state within 30 ms " << built.no_plane_state
                << ", " << (strike.ideal.aim == IdealAim::kWindowCentre ? "no success window "
                                                                         : "no tilt landing within 5 cm of the target ")
                << built.no_ideal << "); ideal = " << ToString(strike.ideal.aim) << ", loss " << args->loss << "\n";
      args->tune.seed = static_cast<std::uint64_t>(args->seed);
      TuneLossFromString(args->loss, &args->tune.loss);
      auto summary = TuneFuzzy(*start, *samples, strike.model, *robot, args->tune);
      if (!summary) return Fail(cmd, Error{args->dataset + ": " + summary.error().message});
      std::vector<std::string> input_files = {args->dataset, args->regressors, args->robot, args->fuzzy};
      for (const std::string* p : {&args->truth, &args->strike, &args->scenario})
        if (!p->empty()) input_files.push_back(*p);
      if (Status st = SaveFuzzyParams(args->out, summary->tuned, CommandLine(), input_files); !st) return Fail(cmd, st.error());
      if (!args->report.empty()) {
        if (Status st = WriteTuneReport(args->report, *summary, *samples, CommandLine()); !st)
          return Fail(cmd, st.error());
      }
      std::cout << summary->BriefReport() << "\n" << summary->FullReport();
      std::cout << "wrote: " << args->out;
      if (!args->report.empty()) std::cout << " " << JoinPath(args->report, "tune-fuzzy.md");
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(50, RegisterTuneFuzzy);

}  // namespace
}  // namespace spinstrike::cli
