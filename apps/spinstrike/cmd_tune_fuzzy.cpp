// spinstrike tune-fuzzy — fit the tilt controllers' membership sets to ideal tilts.
#include <cmath>
#include <filesystem>
#include <map>
#include <iostream>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike.hpp"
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

void RegisterTuneFuzzy(CLI::App& app, Runner& runner) {
  struct Args {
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
      "Tune the membership sets of both racket-tilt controllers to the ideal tilts of training throws.\n"
      "The controller inputs are the runtime controller's (the robot's decision path on the dataset's points,\n"
      "striking with --predictor): the predicted z_hp and |az_vy11| it commits with.\n"
      "For every top/back throw of --dataset the ideal tilt (the middle of the success window of tilt, or the\n"
      "tilt landing on strike.yml's target) is found in\n"
      "the strike simulation with the true ball at the hitting plane (--truth truth.csv of simulate, or\n"
      "the dataset's columns vx_hit_cm_s..wz_hit_rad_s); Ceres fits the sets (rules unchanged) on a\n"
      "training split; held-out tilt error and strike success before/after are printed; --out gets the\n"
      "tuned fuzzy.yml with provenance, --report a Markdown report with plots.\n"
      "Example: spinstrike tune-fuzzy --dataset out/dataset.csv --regressors out/regressors.yml --truth out/sim/truth.csv --out fuzzy.yml --report reports/tune");
  sub->add_option("--dataset", args->dataset, "Dataset CSV (INTERFACES.md)")->required();
  sub->add_option("--regressors", args->regressors,
                  "regressors.yml: the controller inputs are the predicted z_hp (as the robot sees it)")
      ->required();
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
