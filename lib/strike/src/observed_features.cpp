// Point-11 features and spin class of observed points (spinstrike_features, as extract-dataset).
#include "observed_features.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "spinstrike/dataset.hpp"
#include "spinstrike/features.hpp"
#include "spinstrike/io.hpp"

namespace spinstrike {

ObservedFeatures ComputeObservedFeatures(const std::vector<ThrowPoint>& points, int feature_point) {
  ObservedFeatures out;
  ExtractionOptions o;
  o.features.point = feature_point;
  o.spin.model = o.features.model;  // as ExtractDataset: one drag model for both
  if (std::string v = o.Validate(); !v.empty()) {
    out.why_invalid = "feature options: " + v;
    return out;
  }
  // False detections are gated out as extract-dataset's segmenter does: a point is kept
  // within gate_cm + gate_cm_per_s * dt of the straight extrapolation of the last two kept
  // points; a first pair faster than max_speed_cm_s is not one ball (the first is dropped).
  const SegmentationOptions& g = o.segmentation;
  std::vector<TrackPoint> pts;
  pts.reserve(std::min<size_t>(points.size(), kMaxFitPoints));
  for (const ThrowPoint& q : points) {
    if (pts.size() >= static_cast<size_t>(kMaxFitPoints)) break;
    const TrackPoint p{q.t_ms, q.x_cm, q.y_cm, q.z_cm};
    const Eigen::Vector3d v(p.x_cm, p.y_cm, p.z_cm);
    if (!v.allFinite() || !std::isfinite(p.t_ms)) continue;
    auto at = [](const TrackPoint& t) { return Eigen::Vector3d(t.x_cm, t.y_cm, t.z_cm); };
    if (pts.size() == 1) {
      const double dt = MsToS(p.t_ms - pts[0].t_ms);
      if (!(dt > 0)) continue;
      if ((v - at(pts[0])).norm() > g.max_speed_cm_s * dt + g.gate_cm) pts.clear();
    } else if (pts.size() >= 2) {
      const TrackPoint& a = pts[pts.size() - 2];
      const TrackPoint& b = pts.back();
      const double dt = p.t_ms - b.t_ms, dt_ab = b.t_ms - a.t_ms;
      if (!(dt > 0) || !(dt_ab > 0)) continue;
      const Eigen::Vector3d pred = at(b) + (at(b) - at(a)) * (dt / dt_ab);
      if ((v - pred).norm() > g.gate_cm + g.gate_cm_per_s * MsToS(dt)) continue;
    }
    pts.push_back(p);
  }
  const int n = static_cast<int>(pts.size());
  for (const TrackPoint& p : pts) out.kept.push_back({p.t_ms, p.x_cm, p.y_cm, p.z_cm});
  // Table bounce as extract-dataset: the first z minimum below bounce_max_z_cm; the points
  // before it are the pre-bounce flight (the minimum itself is left out: it may be after
  // the contact).
  int n_pre = n;
  for (int i = 1; i + 1 < n; ++i)
    if (pts[i].z_cm <= pts[i - 1].z_cm && pts[i].z_cm < pts[i + 1].z_cm &&
        pts[i].z_cm < o.segmentation.bounce_max_z_cm) {
      n_pre = i;
      break;
    }
  out.n_pre_bounce = n_pre;
  if (n_pre < feature_point) {
    out.why_invalid = "fewer than " + std::to_string(feature_point) + " points before the bounce";
    return out;
  }
  const SpinResult spin = ClassifySpin(pts.data(), n_pre, o.spin);
  if (spin.status != FitStatus::kOk) {
    out.why_invalid = std::string("spin classifier: ") + ToString(spin.status);
    return out;
  }
  PointFeatures f;
  if (FitStatus st = ComputeFeatures(pts.data(), n_pre, o.features, &f); st != FitStatus::kOk) {
    out.why_invalid = std::string("features: ") + ToString(st);
    return out;
  }
  if (!(f.vy11 < 0)) {
    out.why_invalid = "ball not moving toward the robot at the feature point";
    return out;
  }
  out.spin = spin.spin;
  if (out.spin == SpinClass::kNone) {
    // Within the classifier's noise: the controller still needs a class; the sign of the
    // unexplained vertical acceleration is the better guess than not striking.
    out.spin = spin.az_cm_s2 < 0 ? SpinClass::kTop : SpinClass::kBack;
    out.spin_from_sign = true;
  }
  out.t11_ms = f.t11_ms;
  out.x2 = f.x2, out.y2 = f.y2, out.z2 = f.z2;
  out.x11 = f.x11, out.y11 = f.y11, out.z11 = f.z11;
  out.vx11 = f.vx11, out.vy11 = f.vy11, out.vz11 = f.vz11;
  out.az11 = f.az11, out.az_vy11 = f.az_vy11;
  out.ok = true;
  return out;
}

}  // namespace spinstrike
