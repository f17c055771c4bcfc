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

// The controller inputs of a training throw as the robot sees them: z_hp PREDICTED by
// `predictor` (evaluate-dataset's code on the dataset and its _points.csv) and the measured
// spin strength |az_vy11| of point 11. A throw the predictor fails on falls back to the
// paper predictor (counted in *fallbacks). The ideal tilt stays the truth's.
Result<TuningInputs> MakeTuningInputs(const Dataset& ds, const RegressorsFile& regs, const std::string& predictor,
                                      int* fallbacks) {
  const std::string points_path = DatasetPointsPath(ds.path);
  const bool have_points = ReadFile(points_path).ok();
  Result<ThrowPoints> points = ThrowPoints{};
  if (have_points) points = ReadThrowPoints(points_path);
  if (!points) return points.error();
  if (predictor != "paper" && !have_points)
    return Error{points_path + ": file not found (--predictor " + predictor + " needs the throw points)"};
  if (predictor == "hybrid" && !regs.regs.HasHybrid())
    return Error{"regressors: no hybrid models for --predictor hybrid"};
  EvaluationOptions eo;
  eo.refine = predictor == "refined";
  auto evals = EvaluateDataset(ds, have_points ? &*points : nullptr, regs, eo);
  if (!evals) return evals.error();
  auto z = std::make_shared<std::map<int, double>>();
  for (const ThrowEvaluation& e : *evals) {
    auto it = e.by_predictor.find(predictor);
    if (it != e.by_predictor.end() && it->second.ok && std::isfinite(it->second.z_hp_cm)) {
      (*z)[e.throw_id] = it->second.z_hp_cm;
      continue;
    }
    auto paper = e.by_predictor.find("paper");
    if (paper != e.by_predictor.end() && paper->second.ok) {
      (*z)[e.throw_id] = paper->second.z_hp_cm;
      ++*fallbacks;
    }
  }
  return TuningInputs([z](const DatasetRow& row, double* z_hp_cm, double* spin_per_s) {
    auto it = z->find(row.throw_id);
    *z_hp_cm = it != z->end() ? it->second : std::nan("");
    *spin_per_s = std::abs(row.az_vy11);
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
      "The controller inputs are the z_hp predicted with --regressors (--predictor) and |az_vy11|.\n"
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
  sub->add_option("--predictor", args->predictor, "Predictor of z_hp: refined (default), hybrid, physics or paper")
      ->check(CLI::IsMember({"refined", "hybrid", "physics", "paper"}))
      ->capture_default_str();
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
      for (auto [path, name] : {std::pair{&args->robot, "robot.yml"}, {&args->fuzzy, "fuzzy-default.yml"}}) {
        if (!path->empty()) continue;
        auto shipped = ShippedConfig(name);
        if (!shipped) return Fail(cmd, shipped.error());
        *path = *shipped;
      }
      auto robot = LoadRobotParams(args->robot);
      if (!robot) return Fail(cmd, robot.error());
      auto start = LoadFuzzyParams(args->fuzzy);
      if (!start) return Fail(cmd, start.error());
      StrikeConfig strike;
      if (!args->strike.empty()) {
        auto s = LoadStrikeConfig(args->strike);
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
      int fallbacks = 0;
      auto inputs = MakeTuningInputs(*dataset, *regs, args->predictor, &fallbacks);
      if (!inputs) return Fail(cmd, inputs.error());
      if (fallbacks > 0 && !args->common.quiet)
        std::cerr << "tune-fuzzy: note: " << fallbacks << " throws use the paper predictor's z_hp (" << args->predictor
                  << " failed)\n";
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
