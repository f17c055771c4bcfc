// spinstrike evaluate-dataset — every throw of a dataset through the runtime controller:
// predictions CSV + report.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"

namespace spinstrike::cli {
namespace {

void RegisterEvaluateDataset(CLI::App& app, Runner& runner) {
  struct Args {
    std::string dataset, regressors, fuzzy, robot, extract, predictions, report;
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
      "Example: spinstrike evaluate-dataset --dataset out/dataset.csv --regressors out/regressors.yml\n"
      "         --fuzzy out/fuzzy.yml --predictions out/predictions.csv --report reports/evaluation");
  sub->add_option("--dataset", args->dataset, "Dataset CSV (its _points.csv is read too)")->required();
  sub->add_option("--regressors", args->regressors, "regressors.yml (fit-regressors or configs/paper-regressors.yml)")
      ->required();
  sub->add_option("--fuzzy", args->fuzzy, "fuzzy.yml of the tilt (default: the shipped configs/fuzzy-default.yml)");
  sub->add_option("--robot", args->robot, "robot.yml (default: the shipped configs/robot.yml)");
  sub->add_option("--extract-config", args->extract,
                  "The extract-dataset config the dataset was made with (default: the built-in settings)");
  sub->add_option("--predictions", args->predictions, "Predictions CSV to write")->required();
  sub->add_option("--report", args->report, "Folder for the evaluation report (Markdown + PNG)");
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
      auto ds = ReadDataset(args->dataset);
      if (!ds) return Fail(cmd, ds.error());
      const std::string points_path = DatasetPointsPath(args->dataset);
      auto points = ReadThrowPoints(points_path);
      if (!points) return Fail(cmd, Error{points.error().message + " (the controller runs on the throws' points)"});
      Progress progress("evaluating", args->common.quiet);
      auto evals = EvaluateDataset(*ds, *points, params, &*regs, [&](int done, int total) { progress.Update(done, total); });
      progress.Done();
      if (!evals) return Fail(cmd, evals.error());
      std::vector<PredictionRow> rows;
      rows.reserve(evals->size());
      for (const ThrowEvaluation& e : *evals)
        rows.push_back({e.throw_id, ToString(e.spin), &e.decision, true, e.x_hit, e.z_hit, e.t_hit_ms});
      if (Status s = WritePredictionsCsv(args->predictions, rows); !s) return Fail(cmd, s.error());
      const bool same = !regs->dataset_hash.empty() && regs->dataset_hash == HashFile(args->dataset);
      if (!args->report.empty())
        if (Status s = WriteEvaluationReport(args->report, *evals, *regs, args->dataset, same); !s) return Fail(cmd, s.error());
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
      std::cout << "wrote: " << args->predictions
                << (args->report.empty() ? "" : " " + JoinPath(args->report, "evaluate-dataset.md")) << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(60, RegisterEvaluateDataset);

}  // namespace
}  // namespace spinstrike::cli
