// The runtime predictors on a throw's observed points (spinstrike_strike_sim).
#include <algorithm>
#include <cmath>

#include "observed_features.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/predict.hpp"
#include "spinstrike/strike.hpp"

namespace spinstrike {

const char* ToString(ObservedPredictor kind) noexcept {
  switch (kind) {
    case ObservedPredictor::kPaper: return "paper";
    case ObservedPredictor::kPhysics: return "physics";
    case ObservedPredictor::kHybrid: return "hybrid";
    case ObservedPredictor::kRefined: return "refined";
  }
  return "?";
}

bool ObservedPredictorFromString(const std::string& text, ObservedPredictor* kind) noexcept {
  for (ObservedPredictor k : {ObservedPredictor::kPaper, ObservedPredictor::kPhysics, ObservedPredictor::kHybrid,
                              ObservedPredictor::kRefined})
    if (text == ToString(k)) {
      *kind = k;
      return true;
    }
  return false;
}

ContactPrediction PredictFromObserved(const Regressors& regs, ObservedPredictor kind,
                                      const std::vector<WorldPoint>& observed) {
  ContactPrediction out;
  const ObservedFeatures of = ComputeObservedFeatures(observed, regs.feature_point);
  if (!of.ok) {
    out.why_invalid = of.why_invalid;
    return out;
  }
  const PlaneFeatures f{of.x2,   of.y2,   of.z2,   of.x11, of.y11,   of.z11,
                        of.vx11, of.vy11, of.vz11, of.az11, of.az_vy11};
  std::vector<WorldPoint> mp;
  mp.reserve(of.kept.size());
  for (const auto& p : of.kept) mp.push_back({p[0], p[1], p[2], p[3]});
  const int n = static_cast<int>(std::min<size_t>(mp.size(), kMaxEstimatorPoints));
  const bool need_physics = kind != ObservedPredictor::kPaper || regs.HasHybrid();
  PhysicsPrediction ph;
  if (need_physics) ph = PredictPhysics(regs, mp.data(), n);
  const FeatureVector x = MakeFeatures(f, regs.y_hp_cm, ph.prediction.ok ? &ph : nullptr);
  Prediction pred;
  switch (kind) {
    case ObservedPredictor::kPaper: pred = PredictPaper(regs, of.spin, x); break;
    case ObservedPredictor::kPhysics: pred = ph.prediction; break;
    case ObservedPredictor::kHybrid: pred = PredictHybrid(regs, of.spin, x); break;
    case ObservedPredictor::kRefined: {
      // As evaluate-dataset: from the feature point on the refinement starts from the
      // primary predictor's point-11 prediction and refits with every later point until
      // it commits (refine.deadline_ms before the predicted contact). Points at or past
      // the hitting plane are never fed (the ball is struck there).
      Prediction primary = regs.primary == PredictorKind::kPaper    ? PredictPaper(regs, of.spin, x)
                           : regs.primary == PredictorKind::kHybrid ? PredictHybrid(regs, of.spin, x)
                                                                    : ph.prediction;
      RefiningPredictor rp(regs, of.spin);
      for (int i = 0; i < n && !rp.committed(); ++i) {
        if (mp[i].y_cm <= regs.y_hp_cm) break;
        if (rp.latest().ok && mp[i].t_ms >= rp.latest().t_contact_ms) break;
        rp.AddPoint(mp[i]);
        if (i + 1 == regs.feature_point && primary.ok) rp.SetFeaturePointPrediction(primary);
      }
      if (rp.latest().ok) pred = rp.latest().prediction;
      break;
    }
  }
  if (!pred.ok || !std::isfinite(pred.z_hp_cm) || !std::isfinite(pred.t_h_ms) || !std::isfinite(pred.x_hp_cm)) {
    out.why_invalid = std::string(ToString(kind)) + " predictor failed";
    return out;
  }
  out.valid = true;
  out.spin = of.spin;
  out.x_hp_cm = pred.x_hp_cm;
  out.z_hp_cm = pred.z_hp_cm;
  out.t_h_ms = pred.t_h_ms;
  out.spin_per_s = std::abs(of.az_vy11);
  out.t_origin_ms = of.t11_ms;
  return out;
}

}  // namespace spinstrike
