// Point-11 features and spin class of observed points (spinstrike_features, as extract-dataset).
#include "observed_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "spinstrike/dataset.hpp"
#include "spinstrike/features.hpp"
#include "spinstrike/io.hpp"

namespace spinstrike {

ObservedFeatures ComputeObservedFeatures(const std::vector<WorldPoint>& points, int feature_point) {
  ObservedFeatures out;
  ExtractionOptions o;
  o.features.point = feature_point;
  o.spin.model = o.features.model;  // as ExtractDataset: one drag model for both
  if (std::string v = o.Validate(); !v.empty()) {
    out.why_invalid = "feature options: " + v;
    return out;
  }
  // False detections are gated out by extract-dataset's own segmenter (the runtime's
  // Segmenter, spinstrike/features.hpp): the throw is the first track it closes with at
  // least min_points points; other tracks and the pool are outliers.
  const SegmentationOptions& g = o.segmentation;
  Segmenter seg(g, MToCm(o.features.model.gravity_m_s2));
  std::vector<WorldPoint> track, pts;
  auto apply = [&](const Segmenter::Step& st) {
    if (st.closed) {
      if (pts.empty() && st.closed_points >= g.min_points) pts = track;
      track.clear();
    }
    if (st.started) track.clear();
    for (int k = 0; k < st.count; ++k) track.push_back(st.points[k]);
  };
  double last_t = -std::numeric_limits<double>::infinity();
  for (const WorldPoint& q : points) {
    if (!pts.empty()) break;
    const WorldPoint p{q.t_ms, q.x_cm, q.y_cm, q.z_cm};
    if (!(p.t_ms > last_t) || !std::isfinite(p.t_ms)) continue;  // the segmenter takes increasing times
    last_t = p.t_ms;
    const bool finite = std::isfinite(p.x_cm) && std::isfinite(p.y_cm) && std::isfinite(p.z_cm);
    apply(seg.Add(p, finite));
  }
  if (pts.empty()) apply(seg.Finish());
  if (pts.size() > static_cast<size_t>(kMaxFitPoints)) pts.resize(static_cast<size_t>(kMaxFitPoints));
  const int n = static_cast<int>(pts.size());
  for (const WorldPoint& p : pts) out.kept.push_back({p.t_ms, p.x_cm, p.y_cm, p.z_cm});
  // Table bounce as extract-dataset: the first z minimum below bounce_max_z_cm; the points
  // before it are the pre-bounce flight (the minimum itself is left out: it may be after
  // the contact).
  const int n_pre = PreBounceCount(pts.data(), n, o.segmentation.bounce_max_z_cm);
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
