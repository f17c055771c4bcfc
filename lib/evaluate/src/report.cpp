// The evaluation report of evaluate-dataset: Markdown with PLplot figures.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "spinstrike/evaluate.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike {
namespace {

using report::Fixed;

std::string Cell(const ErrorStats& s, int decimals) { return report::MaeSd(s.mae, s.sd, s.n, decimals); }

const char* kPredictors[] = {"paper", "physics", "hybrid", "refined"};

double Quantity(const Prediction& p, int q) { return !p.ok ? std::nan("") : q == 0 ? p.z_hp_cm : q == 1 ? p.t_h_ms : p.x_hp_cm; }
double Truth(const ThrowEvaluation& e, int q) { return q == 0 ? e.z_hit : q == 1 ? e.t_hit_ms : e.x_hit; }

// The leave-one-out mean baseline of quantity q for every throw: the mean label of the
// training throws of its class (all throws of the class when there is no training split),
// the throw itself left out. NaN where no other throw of the class is in the pool.
std::vector<double> MeanBaseline(const std::vector<ThrowEvaluation>& evals, int q) {
  bool any_train = false;
  for (const auto& e : evals) any_train = any_train || e.train;
  double sum[kSpinClassCount] = {}, n[kSpinClassCount] = {};
  auto in_pool = [any_train](const ThrowEvaluation& e) { return e.train || !any_train; };
  for (const auto& e : evals)
    if (in_pool(e)) {
      sum[static_cast<int>(e.spin)] += Truth(e, q);
      ++n[static_cast<int>(e.spin)];
    }
  std::vector<double> out;
  out.reserve(evals.size());
  for (const auto& e : evals) {
    const int c = static_cast<int>(e.spin);
    const double s = sum[c] - (in_pool(e) ? Truth(e, q) : 0.0), m = n[c] - (in_pool(e) ? 1.0 : 0.0);
    out.push_back(m > 0 ? s / m : std::nan(""));
  }
  return out;
}

// One bounce (the first on the robot's half, none after it before the plane), served (the
// first on the launcher's half, past the net) or bounces again (the robot's half, twice).
const char* BouncePattern(const ThrowEvaluation& e, const TableGeometry& g) {
  if (!std::isfinite(e.first_bounce_y_cm) || e.bounces < 1) return "unknown";
  if (e.first_bounce_y_cm > MToCm(g.net_y_m)) return "served";
  return e.bounces == 1 ? "one bounce" : "bounces again";
}

}  // namespace

Status WriteEvaluationReport(const std::string& dir, const std::vector<ThrowEvaluation>& evals,
                             const RegressorsFile& regs, const std::string& dataset_path, bool same_dataset) {
  if (Status s = EnsureDirectory(dir); !s) return s;
  report::Markdown md;
  md.Heading(1, "evaluate-dataset");
  md.Paragraph("Dataset `" + dataset_path + "`, regressors fitted on `" + regs.dataset + "`. " +
               (same_dataset ? "Same dataset as the fit: rows are split into the fit's train and test throws."
                             : "Another dataset than the fit's: every throw is unseen and counted as test.") +
               " Errors against the dataset's labels (x_hit, z_hit, t_hit_ms); mean |error| ± sd of the signed error (n). "
               "Every throw's measured points went through the runtime controller (the robot's decision path); its "
               "point-11 plan gives `paper` = Eq. 6 + Eq. 7/8 with the file's coefficients of the plan's class, "
               "`physics` = drag + Magnus fit of points 1.." +
               std::to_string(regs.regs.feature_point) + " through the Nakashima bounce; `hybrid` = linear models on "
               "physics-informed features; `refined` = progressive refinement committed " +
               Fixed(regs.regs.refine.deadline_ms, 0) + " ms before the predicted contact, through the bounce " +
               (regs.regs.learned_bounce[0].active || regs.regs.learned_bounce[1].active
                    ? "the fit learned from its training throws (" + regs.bounce_source + ")"
                    : std::string("of Nakashima")) +
               ". Primary predictor: " + ToString(regs.regs.primary) + ".");
  md.Paragraph("`mean` is the leave-one-out mean baseline: every throw predicted by the mean label of the other "
               "training throws of its class (of the other throws of its class when there is no training split).");
  const char* quantity[] = {"z_hp (cm)", "T_h (ms)", "x_hp (cm)"};
  std::vector<double> baseline[3];
  for (int q = 0; q < 3; ++q) baseline[q] = MeanBaseline(evals, q);
  for (int q = 0; q < 3; ++q) {
    md.Heading(2, std::string("Mean absolute error of ") + quantity[q]);
    std::vector<std::string> header = {"spin", "phase"};
    if (q < 2) header.push_back("Sun et al. 2024");
    header.push_back("mean");
    for (const char* p : kPredictors) header.push_back(p);
    std::vector<std::vector<std::string>> rows;
    for (const char* spin : {"top", "back", "none"}) {
      for (const char* phase : {"train", "test"}) {
        std::vector<std::string> row = {spin, phase};
        if (q < 2) {
          std::string paper = "—";
          for (const auto& r : PaperTables())
            if (std::string(r.spin) == spin && std::string(r.phase) == phase)
              paper = q == 0 ? Fixed(r.z_mae_cm, 2) + " ± " + Fixed(r.z_sd_cm, 2) : Fixed(r.t_mae_ms, 2) + " ± " + Fixed(r.t_sd_ms, 2);
          row.push_back(paper);
        }
        {
          std::vector<double> err;
          for (size_t i = 0; i < evals.size(); ++i)
            if (std::string(ToString(evals[i].spin)) == spin && evals[i].train == (std::string(phase) == "train"))
              err.push_back(baseline[q][i] - Truth(evals[i], q));
          row.push_back(Cell(AbsErrorStats(err), 2));
        }
        bool any = false;
        for (const char* p : kPredictors) {
          std::vector<double> err;
          for (const auto& e : evals) {
            if (std::string(ToString(e.spin)) != spin || e.train != (std::string(phase) == "train")) continue;
            auto it = e.by_predictor.find(p);
            if (it != e.by_predictor.end()) err.push_back(Quantity(it->second, q) - Truth(e, q));
          }
          const ErrorStats s = AbsErrorStats(err);
          any = any || s.n > 0;
          row.push_back(Cell(s, 2));
        }
        if (any) rows.push_back(row);
      }
    }
    md.Table(header, rows);
  }
  // Per bounce pattern, over every class: test throws (all throws without a split).
  {
    bool any_test = false;
    for (const auto& e : evals) any_test = any_test || !e.train;
    const TableGeometry& g = regs.regs.physics.geometry;
    md.Heading(2, "Mean absolute error by bounce pattern (test throws, every class): z_hp cm / T_h ms / x_hp cm");
    md.Paragraph("`one bounce`: the first bounce on the robot's half and none after it before the plane; `served`: the "
                 "first bounce on the launcher's half (past the net, y > " +
                 Fixed(MToCm(g.net_y_m), 0) + " cm); `bounces again`: on the robot's half, more than once before the "
                 "plane. From the dataset's `bounce_y` and `n_bounces`; n throws in brackets.");
    std::vector<std::string> header = {"pattern", "throws", "mean"};
    for (const char* p : kPredictors) header.push_back(p);
    std::vector<std::vector<std::string>> rows;
    for (const char* pattern : {"one bounce", "served", "bounces again", "unknown", "all"}) {
      std::vector<size_t> idx;
      for (size_t i = 0; i < evals.size(); ++i)
        if ((!evals[i].train || !any_test) &&
            (std::string(pattern) == "all" || BouncePattern(evals[i], g) == std::string(pattern)))
          idx.push_back(i);
      if (idx.empty()) continue;
      auto cell = [&](auto&& predicted) {
        std::string out;
        int n = 0;
        for (int q = 0; q < 3; ++q) {
          std::vector<double> err;
          for (size_t i : idx) err.push_back(predicted(i, q) - Truth(evals[i], q));
          const ErrorStats s = AbsErrorStats(err);
          out += (q ? " / " : "") + (s.n ? Fixed(s.mae, q == 1 ? 0 : 1) : std::string("—"));
          n = std::max(n, s.n);
        }
        return out + " (" + std::to_string(n) + ")";
      };
      std::vector<std::string> row = {pattern, std::to_string(idx.size()),
                                      cell([&](size_t i, int q) { return baseline[q][i]; })};
      for (const char* p : kPredictors)
        row.push_back(cell([&](size_t i, int q) {
          auto it = evals[i].by_predictor.find(p);
          return it == evals[i].by_predictor.end() ? std::nan("") : Quantity(it->second, q);
        }));
      rows.push_back(row);
    }
    md.Table(header, rows);
  }
  // Spin classification: the controller's class at the plan and at the commit.
  bool have_truth = false;
  for (const auto& e : evals) have_truth = have_truth || e.spin_true >= 0;
  {
    struct View {
      const char* what;
      SpinClass (*of)(const ThrowEvaluation&);
    };
    const View views[] = {
        {"The controller's classifier at point 11 (`spin_pred`; none = undecided):",
         [](const ThrowEvaluation& e) { return e.decision.first.spin; }},
        {"The class the plan at point 11 used (`plan_spin`: the classifier's, or the physics estimate's when undecided):",
         [](const ThrowEvaluation& e) { return e.decision.first.plan_spin; }},
        {"The class struck with (`plan_spin_refined`, at the commit):",
         [](const ThrowEvaluation& e) { return e.decision.last.plan_spin; }},
    };
    md.Heading(2, std::string("Spin classification (rows: ") + (have_truth ? "true" : "dataset") +
                      " spin, columns: the controller's)");
    for (const View& view : views) {
      int m[3][3] = {};
      for (const auto& e : evals) {
        if (!e.decision.planned) continue;
        const int row = have_truth ? e.spin_true : static_cast<int>(e.spin);
        if (row >= 0) ++m[row][static_cast<int>(view.of(e))];
      }
      std::vector<std::vector<std::string>> rows;
      for (int t = 0; t < 3; ++t)
        rows.push_back({ToString(static_cast<SpinClass>(t)), std::to_string(m[t][0]), std::to_string(m[t][1]), std::to_string(m[t][2])});
      md.Paragraph(view.what);
      md.Table({std::string(have_truth ? "true" : "dataset") + " \\ controller", "top", "back", "none"}, rows);
    }
    // Throws planned while the class was undecided: how well the class-free plan aimed.
    std::vector<std::vector<std::string>> rows;
    for (const char* spin : {"top", "back"}) {
      std::vector<double> ez, et;
      int n = 0, replanned = 0, wrong = 0;
      for (const auto& e : evals) {
        if (!e.decision.planned || !e.decision.first.spin_from_physics || std::string(ToString(e.spin)) != spin) continue;
        ++n;
        replanned += e.decision.last.replans > 0;
        wrong += e.decision.last.plan_spin != e.spin;
        if (e.primary.ok) {
          ez.push_back(e.primary.z_hp_cm - e.z_hit);
          et.push_back(e.primary.t_h_ms - e.t_hit_ms);
        }
      }
      if (n == 0) continue;
      rows.push_back({spin, std::to_string(n), Cell(AbsErrorStats(ez), 2), Cell(AbsErrorStats(et), 2),
                      std::to_string(replanned), std::to_string(wrong)});
    }
    md.Heading(2, "Throws planned while the spin class was undecided");
    if (rows.empty()) {
      md.Paragraph("None: the point-11 classifier decided every planned throw.");
    } else {
      md.Paragraph("The plan used the physics estimate's class (the sign of the fitted k_M w_x) for its models and "
                   "tilt controller; later pre-bounce points re-classified and re-planned. Errors of the point-11 plan "
                   "against the labels; `struck with another class` counts throws whose committed tilt controller is "
                   "not the dataset's class.");
      md.Table({"spin (dataset)", "undecided at point 11", "z_hp error (cm)", "T_h error (ms)", "re-planned",
                "struck with another class"},
               rows);
    }
  }
  // Plots.
  auto split_label = [](const ThrowEvaluation& e) { return !e.train; };
  {
    report::Plot plot;
    plot.title = "z_hp predicted vs actual (test throws)";
    plot.x_label = "actual z_hit (cm)";
    plot.y_label = "predicted z_hp (cm)";
    plot.identity_line = true;
    plot.equal_axes = true;
    for (const char* p : {"paper", ToString(regs.regs.primary), "refined"}) {
      report::Series s;
      s.label = p;
      s.style = report::Series::Style::kPoints;
      for (const auto& e : evals) {
        if (!split_label(e)) continue;
        auto it = e.by_predictor.find(p);
        if (it == e.by_predictor.end() || !it->second.ok) continue;
        s.x.push_back(e.z_hit);
        s.y.push_back(it->second.z_hp_cm);
      }
      if (!s.x.empty()) plot.series.push_back(s);
    }
    if (!plot.series.empty()) {
      if (Status st = report::WritePng(plot, JoinPath(dir, "z_pred_vs_actual.png")); !st) return st;
      md.Image("z_pred_vs_actual.png", "z predicted vs actual");
    }
  }
  const char* hist_name[] = {"err_z_hist.png", "err_t_hist.png", "err_x_hist.png"};
  const char* hist_unit[] = {"z error (cm)", "T_h error (ms)", "x error (cm)"};
  const double hist_range[] = {6.0, 30.0, 8.0};
  for (int q = 0; q < 3; ++q) {
    report::Plot plot;
    plot.title = std::string("Test error histogram: ") + quantity[q];
    plot.x_label = hist_unit[q];
    plot.y_label = "throws";
    for (const char* p : kPredictors) {
      std::vector<double> err;
      for (const auto& e : evals) {
        if (!split_label(e)) continue;
        auto it = e.by_predictor.find(p);
        if (it != e.by_predictor.end()) err.push_back(Quantity(it->second, q) - Truth(e, q));
      }
      std::vector<double> finite;
      for (double v : err)
        if (std::isfinite(v)) finite.push_back(std::clamp(v, -hist_range[q], hist_range[q]));
      if (finite.size() > 1) plot.series.push_back(report::Histogram(p, finite, 40, -hist_range[q], hist_range[q]));
    }
    if (!plot.series.empty()) {
      if (Status st = report::WritePng(plot, JoinPath(dir, hist_name[q])); !st) return st;
      md.Image(hist_name[q], hist_unit[q]);
    }
  }
  {
    report::Plot plot;
    plot.title = "z_hp test error vs spin strength";
    plot.x_label = "true spin (rev/s; backspin negative)";
    plot.y_label = "z error (cm)";
    for (const char* p : {"paper", ToString(regs.regs.primary)}) {
      report::Series s;
      s.label = p;
      s.style = report::Series::Style::kPoints;
      for (const auto& e : evals) {
        auto it = e.by_predictor.find(p);
        if (!split_label(e) || !std::isfinite(e.spin_rev_s) || it == e.by_predictor.end() || !it->second.ok) continue;
        s.x.push_back(e.spin == SpinClass::kBack ? -e.spin_rev_s : e.spin_rev_s);
        s.y.push_back(it->second.z_hp_cm - e.z_hit);
      }
      if (!s.x.empty()) plot.series.push_back(s);
    }
    if (!plot.series.empty()) {
      if (Status st = report::WritePng(plot, JoinPath(dir, "err_vs_spin.png")); !st) return st;
      md.Image("err_vs_spin.png", "error vs spin");
    }
  }
  {
    // Refinement: mean |error| in 20 ms bins of the true time to contact.
    const double bin = 20.0;
    const int bins = 25;
    std::vector<double> sum[3], cnt(bins, 0.0);
    for (auto& s : sum) s.assign(bins, 0.0);
    for (const auto& e : evals) {
      if (!split_label(e)) continue;
      for (size_t i = 0; i < e.trace_ttc_ms.size(); ++i) {
        const int b = static_cast<int>(e.trace_ttc_ms[i] / bin);
        if (b < 0 || b >= bins) continue;
        sum[0][static_cast<size_t>(b)] += std::abs(e.trace_err_z_cm[i]);
        sum[1][static_cast<size_t>(b)] += std::abs(e.trace_err_t_ms[i]) / 10.0;
        sum[2][static_cast<size_t>(b)] += std::abs(e.trace_err_x_cm[i]);
        cnt[static_cast<size_t>(b)] += 1;
      }
    }
    report::Plot plot;
    plot.title = "Refinement: mean |error| vs time to contact (test throws)";
    plot.x_label = "time to contact (ms)";
    plot.y_label = "cm (z, x) or 10 ms (T_h)";
    const char* labels[] = {"z (cm)", "T_h (10 ms)", "x (cm)"};
    for (int q = 0; q < 3; ++q) {
      report::Series s;
      s.label = labels[q];
      s.style = report::Series::Style::kLinePoints;
      for (int b = 0; b < bins; ++b)
        if (cnt[static_cast<size_t>(b)] >= 3) {
          s.x.push_back((b + 0.5) * bin);
          s.y.push_back(sum[q][static_cast<size_t>(b)] / cnt[static_cast<size_t>(b)]);
        }
      if (!s.x.empty()) plot.series.push_back(s);
    }
    if (!plot.series.empty()) {
      plot.x_min = 500;
      plot.x_max = 0;
      if (Status st = report::WritePng(plot, JoinPath(dir, "refine_err_vs_ttc.png")); !st) return st;
      md.Image("refine_err_vs_ttc.png", "refinement error vs time to contact");
    }
  }
  return md.Write(JoinPath(dir, "evaluate-dataset.md"));
}

}  // namespace spinstrike
