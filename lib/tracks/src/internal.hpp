// spinstrike_tracks internals: seed points and throw segments, shared by the fit and the
// leave-one-camera-out check.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "spinstrike/tracks.hpp"

namespace spinstrike::tracks_internal {

// The q-quantile of the finite values (NaN when there are none); q = 0.5: the median.
inline double Quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  const size_t m = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
}

// One camera's frames: its detections sharing a timestamp, times on the rig clock.
struct Frame {
  double t_ms;
  std::vector<Eigen::Vector2d> uv;
};
std::vector<Frame> FramesOf(const CameraLog& log, int camera, double offset_ms);

// A point triangulated from two cameras' detections (the second interpolated linearly in
// time to the first one's frame time), on the rig clock.
struct SeedPoint {
  double t_ms = 0;
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero();
};

// A throw as the seeds see it: its points (time order), its bounces and the flight model's
// starting values for each arc (state at the arc's start).
struct SeedThrow {
  std::vector<SeedPoint> points;
  std::vector<double> bounce_t_ms;
  double t_first_ms = 0, t_last_ms = 0;
  std::vector<Eigen::Vector3d> arc_p_cm, arc_v_cm_s;  // at t_first (arc 0) and each bounce
};

// Detection times on the rig clock: t_ms + the camera's offset.
std::vector<SeedPoint> SeedPoints(const CameraLog& log, const RigGeometry& rig, const std::vector<int>& cameras,
                                  const TrackOptions& options);
// Throws from seed points; reasons for segments not kept counted in `dropped`.
std::vector<SeedThrow> SegmentThrows(const std::vector<SeedPoint>& points, const TrackOptions& options, int* segments,
                                     std::map<std::string, int>* dropped);

}  // namespace spinstrike::tracks_internal
