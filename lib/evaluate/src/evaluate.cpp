// evaluate-dataset: every throw of a dataset through the runtime controller, against the labels.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "spinstrike/evaluate.hpp"

namespace spinstrike {

const std::vector<PaperTableRow>& PaperTables() {
  // Sun et al. 2024, Tables 3 (contact point z, cm) and 4 (hitting time, ms).
  static const std::vector<PaperTableRow> rows = {
      {"top", "train", 2.6079, 3.2872, 5.8810, 7.5929},
      {"top", "test", 2.7724, 3.2875, 6.432, 8.2375},
      {"back", "train", 2.5160, 3.2102, 10.5436, 13.2606},
      {"back", "test", 3.0552, 3.6970, 13.4743, 15.6570},
  };
  return rows;
}

namespace {

// The controller's point-11 features must be the dataset's (same points, same code): a
// difference means other extraction settings. Tolerances cover the dataset's 10 digits.
std::string FeatureMismatch(const DatasetRow& row, const StrikeCommand& plan) {
  std::ostringstream ss;
  ss.precision(10);
  if (!(std::abs(plan.t11_ms - row.t11_ms) <= 1e-6 * std::max(1.0, std::abs(row.t11_ms))))
    ss << "t11_ms " << plan.t11_ms << " (dataset " << row.t11_ms << ")";
  else if (!(std::abs(plan.spin_az_vy_per_s - row.az_vy11) <= 1e-3 * std::max(0.01, std::abs(row.az_vy11))))
    ss << "az_vy11 " << plan.spin_az_vy_per_s << " (dataset " << row.az_vy11 << ")";
  return ss.str();
}

}  // namespace

Result<std::vector<ThrowEvaluation>> EvaluateDataset(const Dataset& ds, const ThrowPoints& points,
                                                     const RuntimeParams& params, const RegressorsFile* fit,
                                                     const std::function<void(int, int)>& progress) {
  auto created = Controller::Create(params);
  if (!created) return created.error();
  Controller& controller = **created;
  std::set<int> train_ids;
  const bool same = fit != nullptr && !fit->dataset_hash.empty() && fit->dataset_hash == HashFile(ds.path);
  if (same)
    for (const auto& [key, list] : fit->split)
      if (key.size() > 6 && key.compare(key.size() - 6, 6, "_train") == 0) train_ids.insert(list.begin(), list.end());

  std::vector<ThrowEvaluation> out;
  out.reserve(ds.rows.size());
  for (const DatasetRow& row : ds.rows) {
    auto it = points.find(row.throw_id);
    if (it == points.end()) return Error{DatasetPointsPath(ds.path) + ": no points for throw " + std::to_string(row.throw_id)};
    ThrowEvaluation ev;
    ev.throw_id = row.throw_id;
    SpinClassFromString(row.spin, &ev.spin);
    ev.train = train_ids.count(row.throw_id) != 0;
    ev.x_hit = row.x_hit;
    ev.z_hit = row.z_hit;
    ev.t_hit_ms = row.t_hit_ms;
    const double code = ds.Extra(row, "spin_true");
    ev.spin_true = std::isfinite(code) ? static_cast<int>(code > 0 ? SpinClass::kTop : code < 0 ? SpinClass::kBack : SpinClass::kNone) : -1;
    ev.spin_rev_s = ds.Extra(row, "spin_rev_s");
    ev.first_bounce_y_cm = ds.Extra(row, "bounce_y");
    const double bounces = ds.Extra(row, "n_bounces");
    ev.bounces = std::isfinite(bounces) ? static_cast<int>(bounces) : 0;
    const double t_contact = row.t11_ms + row.t_hit_ms;  // the labelled contact, frame clock
    ev.decision = controller.Decide(it->second.data(), static_cast<int>(it->second.size()), [&](const StrikeCommand& c) {
      if (!params.refine || !c.refined.ok) return;
      ev.trace_ttc_ms.push_back(t_contact - c.t_latest_ms);
      ev.trace_err_z_cm.push_back(c.refined.z_hp_cm - row.z_hit);
      ev.trace_err_x_cm.push_back(c.refined.x_hp_cm - row.x_hit);
      ev.trace_err_t_ms.push_back(c.refined.t_h_ms - row.t_hit_ms);
    });
    const ThrowDecision& d = ev.decision;
    if (d.planned) {
      if (std::string why = FeatureMismatch(row, d.first); !why.empty())
        return Error{ds.path + ": throw " + std::to_string(row.throw_id) + ": the controller's point-11 " + why +
                     " differs from the dataset's: it was extracted with other settings (pass its extract config)"};
      ev.primary = d.first.primary;
      ev.by_predictor["paper"] = d.first.paper;
      ev.by_predictor["physics"] = d.first.physics;
      if (params.regressors.HasHybrid()) ev.by_predictor["hybrid"] = d.first.hybrid;
      if (params.refine) {
        ev.by_predictor["refined"] = d.last.refined;
        ev.refined_ttc_ms = d.last.refined.ok ? t_contact - d.last.t_latest_ms : std::nan("");
      }
    }
    out.push_back(std::move(ev));
    if (progress) progress(static_cast<int>(out.size()), static_cast<int>(ds.rows.size()));
  }
  return out;
}

}  // namespace spinstrike
