// spinstrike evaluate-dataset — every throw of a dataset through the runtime controller:
// predictions CSV + report; with --truth the comparison with the simulator's truth (truth.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"

namespace spinstrike::cli {
namespace {

void RegisterEvaluateDataset(CLI::App& app, Runner& runner) {
  struct Args {
    std::string dataset, regressors, fuzzy, robot, extract, predictions, report, truth, scenario;
    std::string predictor = "refined";
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "evaluate-dataset",
      "Run every throw of a dataset through the robot's runtime controller (the measured points of its\n"
      "_points.csv, frame by frame: spin class, the paper's, physics, hybrid and refined predictors, fuzzy\n"
      "tilt, swing), and compare with the labels. Writes the predictions CSV (throw,spin,spin_pred,x_hp,z_hp,\n"
      "t_h_ms,tilt_deg,err_x_cm,err_z_cm,err_t_ms, x_hp_<p>,z_hp_<p>,t_h_ms_<p> per predictor, the tilt\n"
      "controller's inputs tilt_z_cm,tilt_spin_per_s, the command) and prints the mean absolute test errors;\n"
      "--report adds tables like the paper's Tables 3-4 and plots. The same decisions as replay on the log.\n"
      "--truth (a simulated dataset) joins every throw to the simulator's truth throw in flight at its frame1\n"
      "and compares with the exact crossings: the labels and spin classes, every predictor (test throws), the\n"
      "z_hp misses over 10 cm, and the x_hp floor of a point-11 predictor (the true point-11 state propagated\n"
      "with the --scenario's flight model); a summary is printed, --report gets truth.md.\n"
      "Example: spinstrike evaluate-dataset --dataset out/dataset.csv --regressors out/regressors.yml\n"
      "         --fuzzy out/fuzzy.yml --predictions out/predictions.csv --report reports/evaluation --truth out/sim");
  sub->add_option("--dataset", args->dataset, "Dataset CSV (its _points.csv is read too)")->required();
  sub->add_option("--regressors", args->regressors, "regressors.yml (fit-regressors or configs/paper-regressors.yml)")
      ->required();
  sub->add_option("--fuzzy", args->fuzzy, "fuzzy.yml of the tilt (default: the shipped configs/fuzzy-default.yml)");
  sub->add_option("--robot", args->robot, "robot.yml (default: the shipped configs/robot.yml)");
  sub->add_option("--extract-config", args->extract,
                  "The extract-dataset config the dataset was made with (default: the built-in settings)");
  sub->add_option("--predictions", args->predictions, "Predictions CSV to write")->required();
  sub->add_option("--report", args->report, "Folder for the evaluation report (Markdown + PNG; truth.md with --truth)");
  CLI::Option* truth = sub->add_option(
      "--truth", args->truth, "A simulate output folder or its truth.csv (truth_frames.csv beside it): compare with the truth");
  sub->add_option("--scenario", args->scenario,
                  "Scenario file of the simulation (its flight model; default: the shipped configs/paper-scenario.yml)")
      ->needs(truth);
  AddPredictorOption(*sub, args->predictor);
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const std::string cmd = "evaluate-dataset";
      for (auto [path, name] : {std::pair{&args->robot, "robot.yml"}, {&args->fuzzy, "fuzzy-default.yml"}})
        if (Status s = DefaultToShipped(path, name); !s) return Fail(cmd, s.error());
      auto regs = LoadRegressors(args->regressors);
      if (!regs) return Fail(cmd, regs.error());
      RuntimeParams params;
      params.regressors = regs->regs;
      auto fuzzy = LoadFuzzyParams(args->fuzzy);
      if (!fuzzy) return Fail(cmd, fuzzy.error());
      params.fuzzy = *fuzzy;
      auto robot = LoadRobotParams(args->robot);
      if (!robot) return Fail(cmd, robot.error());
      params.robot = *robot;
      ExtractionOptions extract;
      extract.features.point = regs->regs.feature_point;
      if (!args->extract.empty()) {
        auto e = LoadExtractionOptions(args->extract);
        if (!e) return Fail(cmd, e.error());
        extract = *e;
      }
      UseExtractionOptions(extract, &params);
      if (Status s = UsePredictorOption(args->predictor, args->regressors, &params); !s) return Fail(cmd, s.error());
      params.all_predictors = true;
      // The truth first: a missing or broken truth file fails before the long evaluation.
      SimTruth sim_truth;
      Scenario scenario;
      if (!args->truth.empty()) {
        if (Status s = DefaultToShipped(&args->scenario, "paper-scenario.yml"); !s) return Fail(cmd, s.error());
        auto sc = LoadScenario(args->scenario);
        if (!sc) return Fail(cmd, sc.error());
        scenario = *sc;
        if (std::abs(scenario.hitting_plane_y_cm - regs->regs.y_hp_cm) > 1e-6) {
          std::ostringstream why;
          why << args->scenario << ": key 'hitting_plane_y_cm': " << scenario.hitting_plane_y_cm
              << " is not the plane the predictors of " << args->regressors << " aim at (y_hp_cm " << regs->regs.y_hp_cm << ")";
          return Fail(cmd, Error{why.str()});
        }
        auto t = ReadSimTruth(args->truth);
        if (!t) return Fail(cmd, t.error());
        sim_truth = std::move(*t);
      }
      auto ds = ReadDataset(args->dataset);
      if (!ds) return Fail(cmd, ds.error());
      const std::string points_path = DatasetPointsPath(args->dataset);
      auto points = ReadThrowPoints(points_path);
      if (!points) return Fail(cmd, Error{points.error().message + " (the controller runs on the throws' points)"});
      Progress progress("evaluating", args->common.quiet);
      auto evals = EvaluateDataset(*ds, *points, params, &*regs, [&](int done, int total) { progress.Update(done, total); });
      progress.Done();
      if (!evals) return Fail(cmd, evals.error());
      std::optional<TruthSummary> truth_summary;
      if (!args->truth.empty()) {
        auto ts = EvaluateAgainstTruth(*ds, *points, *evals, sim_truth, scenario);
        if (!ts) return Fail(cmd, ts.error());
        ts->command = CommandLine();
        truth_summary = std::move(*ts);
      }
      std::vector<PredictionRow> rows;
      rows.reserve(evals->size());
      for (const ThrowEvaluation& e : *evals)
        rows.push_back({e.throw_id, ToString(e.spin), &e.decision, true, e.x_hit, e.z_hit, e.t_hit_ms});
      if (Status s = WritePredictionsCsv(args->predictions, rows); !s) return Fail(cmd, s.error());
      const bool same = !regs->dataset_hash.empty() && regs->dataset_hash == HashFile(args->dataset);
      if (!args->report.empty())
        if (Status s = WriteEvaluationReport(args->report, *evals, *regs, args->dataset, same); !s) return Fail(cmd, s.error());
      const std::string truth_md = JoinPath(args->report, "truth.md");
      if (truth_summary && !args->report.empty())
        if (Status s = WriteTruthReport(truth_md, *truth_summary); !s) return Fail(cmd, s.error());
      int planned = 0, undecided = 0;
      for (const ThrowEvaluation& e : *evals) {
        planned += e.decision.planned;
        undecided += e.decision.planned && e.decision.first.spin_from_physics;
      }
      std::cout << "evaluate-dataset: " << evals->size() << " throws, " << planned << " planned (" << undecided
                << " with the spin class undecided at point 11), primary predictor " << ToString(regs->regs.primary)
                << (same ? " (test throws of the fit's split)" : " (all throws unseen)") << "\n";
      std::vector<std::string> predictors = {"paper", "physics"};
      if (regs->regs.HasHybrid()) predictors.push_back("hybrid");
      if (params.refine) predictors.push_back("refined");
      for (const char* spin : {"top", "back"}) {
        for (const auto& name : predictors) {
          std::vector<double> ez, et, ex;
          for (const auto& e : *evals) {
            if (e.train || std::string(ToString(e.spin)) != spin) continue;
            auto it = e.by_predictor.find(name);
            if (it == e.by_predictor.end() || !it->second.ok) continue;
            ez.push_back(it->second.z_hp_cm - e.z_hit);
            et.push_back(it->second.t_h_ms - e.t_hit_ms);
            ex.push_back(it->second.x_hp_cm - e.x_hit);
          }
          const ErrorStats z = AbsErrorStats(ez), t = AbsErrorStats(et), x = AbsErrorStats(ex);
          if (z.n == 0) continue;
          std::printf("  %-4s %-8s n %4d  z %6.2f cm  T_h %6.2f ms  x %6.2f cm\n", spin, name.c_str(), z.n, z.mae, t.mae, x.mae);
        }
      }
      if (truth_summary) std::cout << truth_summary->BriefReport();
      std::cout << "wrote: " << args->predictions
                << (args->report.empty() ? "" : " " + JoinPath(args->report, "evaluate-dataset.md"))
                << (truth_summary && !args->report.empty() ? " " + truth_md : "") << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(60, RegisterEvaluateDataset);

}  // namespace
}  // namespace spinstrike::cli
