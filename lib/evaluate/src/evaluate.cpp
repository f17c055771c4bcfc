// evaluate-dataset: every predictor on every throw, plus the refinement's trace.
#include <cmath>
#include <set>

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

Result<std::vector<ThrowEvaluation>> EvaluateDataset(const Dataset& ds, const ThrowPoints* points,
                                                     const RegressorsFile& file, const EvaluationOptions& options) {
  const Regressors& regs = file.regs;
  const bool need_points = regs.HasHybrid() || regs.primary != PredictorKind::kPaper || options.refine;
  if (need_points && points == nullptr) return Error{ds.path + ": the physics predictors need the throw-points file"};
  std::set<int> train_ids;
  const bool same = !file.dataset_hash.empty() && file.dataset_hash == HashFile(ds.path);
  if (same)
    for (const auto& [key, list] : file.split)
      if (key.size() > 6 && key.compare(key.size() - 6, 6, "_train") == 0) train_ids.insert(list.begin(), list.end());

  std::vector<ThrowEvaluation> out;
  std::vector<WorldPoint> mp;
  for (const DatasetRow& row : ds.rows) {
    ThrowEvaluation ev;
    ev.throw_id = row.throw_id;
    SpinClassFromString(row.spin, &ev.spin);
    ev.spin_pred = ev.spin;
    ev.train = train_ids.count(row.throw_id) != 0;
    ev.x_hit = row.x_hit;
    ev.z_hit = row.z_hit;
    ev.t_hit_ms = row.t_hit_ms;
    const double code = ds.Extra(row, "spin_true");
    ev.spin_true = std::isfinite(code) ? static_cast<int>(code > 0 ? SpinClass::kTop : code < 0 ? SpinClass::kBack : SpinClass::kNone) : -1;
    ev.spin_rev_s = ds.Extra(row, "spin_rev_s");
    const PlaneFeatures f{row.x2, row.y2, row.z2, row.x11, row.y11, row.z11, row.vx11, row.vy11, row.vz11, row.az11, row.az_vy11};
    PhysicsPrediction ph;
    mp.clear();
    if (points != nullptr) {
      auto it = points->find(row.throw_id);
      if (it == points->end() && need_points)
        return Error{DatasetPointsPath(ds.path) + ": no points for throw " + std::to_string(row.throw_id)};
      if (it != points->end())
        for (const WorldPoint& p : it->second) mp.push_back({p.t_ms, p.x_cm, p.y_cm, p.z_cm});
      ph = PredictPhysics(regs, mp.data(), static_cast<int>(mp.size()));
    }
    const FeatureVector x = MakeFeatures(f, regs.y_hp_cm, ph.prediction.ok ? &ph : nullptr);
    ev.spin_physics = ph.flight.ok && ph.flight.kw_per_s.x() < 0 ? SpinClass::kBack : SpinClass::kTop;
    ev.by_predictor["paper"] = PredictPaper(regs, ev.spin, x);
    if (points != nullptr) ev.by_predictor["physics"] = ph.prediction;
    if (regs.HasHybrid()) ev.by_predictor["hybrid"] = PredictHybrid(regs, ev.spin, x);
    auto primary = ev.by_predictor.find(ToString(regs.primary));
    ev.primary = primary != ev.by_predictor.end() ? primary->second : Prediction{};
    if (options.refine && !mp.empty()) {
      RefiningPredictor rp(regs, ev.spin);
      const double t_contact = row.t11_ms + row.t_hit_ms;
      for (size_t i = 0; i < mp.size() && !rp.committed(); ++i) {
        if (mp[i].t_ms >= t_contact) break;
        RefiningPredictor::Update u = rp.AddPoint(mp[i]);
        if (static_cast<int>(i + 1) == regs.feature_point && ev.primary.ok) {
          rp.SetFeaturePointPrediction(ev.primary);
          u = rp.latest();
        }
        if (!u.ok) continue;
        ev.trace_ttc_ms.push_back(t_contact - mp[i].t_ms);
        ev.trace_err_z_cm.push_back(u.prediction.z_hp_cm - row.z_hit);
        ev.trace_err_x_cm.push_back(u.prediction.x_hp_cm - row.x_hit);
        ev.trace_err_t_ms.push_back(u.prediction.t_h_ms - row.t_hit_ms);
      }
      ev.by_predictor["refined"] = rp.latest().ok ? rp.latest().prediction : Prediction{};
      ev.refined_ttc_ms = rp.latest().ok ? t_contact - rp.latest().t_latest_ms : std::nan("");
    }
    out.push_back(std::move(ev));
  }
  return out;
}

}  // namespace spinstrike
