// Spin classes, features, linear models and the paper's Eq. 6.
#include <cmath>
#include <limits>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kFeatureNames[kFeatureCount] = {"z11",    "y11",    "vz11",   "vy11",      "az_vy11",
                                                      "x11",    "vx11",   "az11",   "x_eq6",     "x_phys",
                                                      "z_phys", "t_phys_ms", "kwx", "kwy", "kwz"};
}  // namespace

const char* ToString(Feature feature) {
  const int i = static_cast<int>(feature);
  return i >= 0 && i < kFeatureCount ? kFeatureNames[i] : "?";
}

bool FeatureFromString(const std::string& text, Feature* feature) {
  for (int i = 0; i < kFeatureCount; ++i) {
    if (text == kFeatureNames[i]) {
      *feature = static_cast<Feature>(i);
      return true;
    }
  }
  return false;
}

bool IsPhysicsFeature(Feature feature) { return static_cast<int>(feature) >= static_cast<int>(Feature::kXPhys); }

const std::vector<Feature>& PaperFeatures() {
  static const std::vector<Feature> f = {Feature::kZ11, Feature::kY11, Feature::kVz11, Feature::kVy11,
                                         Feature::kAzVy11};
  return f;
}

bool LinearModel::Valid() const {
  if (coef.size() != features.size() + 1) return false;
  if (!se.empty() && se.size() != coef.size()) return false;
  for (double c : coef)
    if (!std::isfinite(c)) return false;
  return true;
}

double LinearModel::Evaluate(const FeatureVector& x) const noexcept {
  if (coef.size() != features.size() + 1) return kNaN;
  double y = coef[0];
  for (size_t i = 0; i < features.size(); ++i) y += coef[i + 1] * x[static_cast<size_t>(features[i])];
  return y;  // NaN propagates from any NaN feature
}

double PaperXhp(const PlaneFeatures& f, double y_hp_cm) noexcept {
  const double dy = f.y11 - f.y2;
  if (dy == 0.0) return kNaN;
  return f.x11 + (f.x11 - f.x2) / dy * (y_hp_cm - f.y11);
}

const char* ToString(PredictorKind kind) {
  switch (kind) {
    case PredictorKind::kPaper: return "paper";
    case PredictorKind::kPhysics: return "physics";
    case PredictorKind::kHybrid: return "hybrid";
  }
  return "paper";
}

bool PredictorKindFromString(const std::string& text, PredictorKind* kind) {
  for (PredictorKind k : {PredictorKind::kPaper, PredictorKind::kPhysics, PredictorKind::kHybrid}) {
    if (text == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

SpinClass Regressors::ModelClass(SpinClass spin) const {
  const int i = static_cast<int>(spin);
  if (has_class[static_cast<size_t>(i)]) return spin;
  return none_uses;
}

bool Regressors::HasHybrid() const {
  for (size_t i = 0; i < models.size(); ++i)
    if (has_class[i] && !models[i].hybrid_z_hp.empty()) return true;
  return false;
}

FeatureVector MakeFeatures(const PlaneFeatures& f, double y_hp_cm, const PhysicsPrediction* physics) noexcept {
  FeatureVector x;
  x.fill(kNaN);
  auto set = [&x](Feature k, double v) { x[static_cast<size_t>(k)] = v; };
  set(Feature::kZ11, f.z11);
  set(Feature::kY11, f.y11);
  set(Feature::kVz11, f.vz11);
  set(Feature::kVy11, f.vy11);
  set(Feature::kAzVy11, f.az_vy11);
  set(Feature::kX11, f.x11);
  set(Feature::kVx11, f.vx11);
  set(Feature::kAz11, f.az11);
  set(Feature::kXEq6, PaperXhp(f, y_hp_cm));
  if (physics != nullptr && physics->prediction.ok) {
    set(Feature::kXPhys, physics->prediction.x_hp_cm);
    set(Feature::kZPhys, physics->prediction.z_hp_cm);
    set(Feature::kTPhys, physics->prediction.t_h_ms);
    set(Feature::kKwx, physics->flight.kw_per_s.x());
    set(Feature::kKwy, physics->flight.kw_per_s.y());
    set(Feature::kKwz, physics->flight.kw_per_s.z());
  }
  return x;
}

Prediction PredictPaper(const Regressors& regs, SpinClass spin, const FeatureVector& x) noexcept {
  const ClassModels& m = regs.models[static_cast<size_t>(regs.ModelClass(spin))];
  Prediction p;
  p.x_hp_cm = x[static_cast<size_t>(Feature::kXEq6)];
  p.z_hp_cm = m.paper_z_hp.Evaluate(x);
  p.t_h_ms = m.paper_t_h.Evaluate(x);
  p.ok = std::isfinite(p.x_hp_cm) && std::isfinite(p.z_hp_cm) && std::isfinite(p.t_h_ms);
  return p;
}

Prediction PredictHybrid(const Regressors& regs, SpinClass spin, const FeatureVector& x) noexcept {
  const ClassModels& m = regs.models[static_cast<size_t>(regs.ModelClass(spin))];
  Prediction p;
  if (m.hybrid_z_hp.empty() || m.hybrid_t_h.empty() || m.hybrid_x_hp.empty()) return p;
  p.x_hp_cm = m.hybrid_x_hp.Evaluate(x);
  p.z_hp_cm = m.hybrid_z_hp.Evaluate(x);
  p.t_h_ms = m.hybrid_t_h.Evaluate(x);
  p.ok = std::isfinite(p.x_hp_cm) && std::isfinite(p.z_hp_cm) && std::isfinite(p.t_h_ms);
  return p;
}

}  // namespace spinstrike
