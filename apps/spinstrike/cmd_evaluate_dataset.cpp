// spinstrike evaluate-dataset — every predictor on every throw: predictions CSV + report.
#include <cmath>
#include <iostream>
#include <optional>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/fuzzy.hpp"

namespace spinstrike::cli {
namespace {

void RegisterEvaluateDataset(CLI::App& app, Runner& runner) {
  struct Args {
    std::string dataset, regressors, fuzzy, predictions, report;
    bool no_refine = false;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "evaluate-dataset",
      "Predict every throw of a dataset with the paper's predictors, the physics, hybrid and refined ones,\n"
      "and compare with the labels. Writes the predictions CSV (throw,spin,spin_pred,x_hp,z_hp,t_h_ms,\n"
      "tilt_deg,err_x_cm,err_z_cm,err_t_ms, then x_hp_<p>,z_hp_<p>,t_h_ms_<p> per predictor and *_refined)\n"
      "and prints the mean absolute test errors; --report adds tables like the paper's Tables 3-4 and plots.\n"
      "Example: spinstrike evaluate-dataset --dataset out/dataset.csv --regressors out/regressors.yml\n"
      "         --predictions out/predictions.csv --report reports/evaluation");
  sub->add_option("--dataset", args->dataset, "Dataset CSV (its _points.csv is read too)")->required();
  sub->add_option("--regressors", args->regressors, "regressors.yml (fit-regressors or configs/paper-regressors.yml)")
      ->required();
  sub->add_option("--fuzzy", args->fuzzy, "fuzzy.yml: tilt_deg from the primary z_hp and |az_vy11| (empty without it)");
  sub->add_option("--predictions", args->predictions, "Predictions CSV to write")->required();
  sub->add_option("--report", args->report, "Folder for the evaluation report (Markdown + PNG)");
  sub->add_flag("--no-refine", args->no_refine, "Skip the progressive refinement");
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const std::string cmd = "evaluate-dataset";
      auto regs = LoadRegressors(args->regressors);
      if (!regs) return Fail(cmd, regs.error());
      // tilt_deg: the fuzzy controller on the primary prediction's z_hp and |az_vy11|, per
      // the dataset's (predicted) spin class; empty without --fuzzy or for spin none.
      std::optional<TiltController> controller;
      if (!args->fuzzy.empty()) {
        auto fuzzy = LoadFuzzyParams(args->fuzzy);
        if (!fuzzy) return Fail(cmd, fuzzy.error());
        auto c = TiltController::Create(*fuzzy);
        if (!c) return Fail(cmd, Error{args->fuzzy + ": " + c.error().message});
        controller = std::move(*c);
      }
      auto ds = ReadDataset(args->dataset);
      if (!ds) return Fail(cmd, ds.error());
      const std::string points_path = DatasetPointsPath(args->dataset);
      Result<ThrowPoints> points = ThrowPoints{};
      const bool have_points = ReadFile(points_path).ok();
      if (have_points) {
        points = ReadThrowPoints(points_path);
        if (!points) return Fail(cmd, points.error());
      }
      EvaluationOptions eo;
      eo.refine = !args->no_refine && have_points;
      Progress progress("evaluating", args->common.quiet);
      auto evals = EvaluateDataset(*ds, have_points ? &*points : nullptr, *regs, eo);
      progress.Done();
      if (!evals) return Fail(cmd, evals.error());
      std::vector<std::string> predictors = {"paper"};
      if (have_points) predictors.push_back("physics");
      if (regs->regs.HasHybrid()) predictors.push_back("hybrid");
      if (eo.refine) predictors.push_back("refined");
      std::vector<std::string> header = {"throw", "spin", "spin_pred", "spin_physics", "x_hp", "z_hp", "t_h_ms",
                                         "tilt_deg", "err_x_cm", "err_z_cm", "err_t_ms"};
      for (const auto& p : predictors)
        for (const char* q : {"x_hp_", "z_hp_", "t_h_ms_"}) header.push_back(q + p);
      auto csv = CsvWriter::Open(args->predictions, header, 8);
      if (!csv) return Fail(cmd, csv.error());
      const double nan = std::nan("");
      for (size_t k = 0; k < evals->size(); ++k) {
        const ThrowEvaluation& e = (*evals)[k];
        const Prediction& p = e.primary;
        double tilt = nan;
        if (controller && p.ok && e.spin_pred != SpinClass::kNone) {
          const TiltResult t = controller->Evaluate(e.spin_pred, p.z_hp_cm, std::abs(ds->rows[k].az_vy11));
          if (t.status == TiltStatus::kOk) tilt = t.tilt_deg;
        }
        std::vector<CsvWriter::Field> row = {e.throw_id, ToString(e.spin), ToString(e.spin_pred), ToString(e.spin_physics),
                                             p.ok ? p.x_hp_cm : nan, p.ok ? p.z_hp_cm : nan, p.ok ? p.t_h_ms : nan, tilt,
                                             p.ok ? p.x_hp_cm - e.x_hit : nan, p.ok ? p.z_hp_cm - e.z_hit : nan,
                                             p.ok ? p.t_h_ms - e.t_hit_ms : nan};
        for (const auto& name : predictors) {
          auto it = e.by_predictor.find(name);
          const bool ok = it != e.by_predictor.end() && it->second.ok;
          row.emplace_back(ok ? it->second.x_hp_cm : nan);
          row.emplace_back(ok ? it->second.z_hp_cm : nan);
          row.emplace_back(ok ? it->second.t_h_ms : nan);
        }
        csv->Row(row);
      }
      if (Status s = csv->Commit(); !s) return Fail(cmd, s.error());
      const bool same = !regs->dataset_hash.empty() && regs->dataset_hash == HashFile(args->dataset);
      if (!args->report.empty())
        if (Status s = WriteEvaluationReport(args->report, *evals, *regs, args->dataset, same); !s) return Fail(cmd, s.error());
      std::cout << "evaluate-dataset: " << evals->size() << " throws, primary predictor " << ToString(regs->regs.primary)
                << (same ? " (test throws of the fit's split)" : " (all throws unseen)") << "\n";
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
