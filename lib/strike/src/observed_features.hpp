// Internal to spinstrike_strike_sim: the point-11 features and spin class of a throw's
// observed points, computed by spinstrike_features exactly as extract-dataset does. Kept
// apart from predict.hpp (they were split when both libraries named a struct PointFeatures).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

struct ObservedFeatures {
  bool ok = false;
  std::string why_invalid;
  SpinClass spin = SpinClass::kNone;   // ClassifySpin over the pre-bounce points
  bool spin_from_sign = false;         // classifier said none: class from the sign of a_z
  int n_pre_bounce = 0;
  std::vector<std::array<double, 4>> kept;  // gated points (t_ms, x, y, z cm), whole track
  double t11_ms = 0;
  double x2 = 0, y2 = 0, z2 = 0, x11 = 0, y11 = 0, z11 = 0;
  double vx11 = 0, vy11 = 0, vz11 = 0, az11 = 0, az_vy11 = 0;
};

// The defaults of configs/extract-dataset.yml (ExtractionOptions{}) with the feature point
// `feature_point`. False detections are gated out first (`kept`). Bounce: the first z
// minimum below the segmentation's bounce_max_z_cm.
ObservedFeatures ComputeObservedFeatures(const std::vector<WorldPoint>& points, int feature_point);

}  // namespace spinstrike
