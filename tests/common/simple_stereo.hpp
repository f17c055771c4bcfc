// A plain stereo geometry for tests and benchmarks that link only the runtime (no lib/sim):
// two undistorted 1280x1024 cameras 1 m apart, the left at (-50, -200, 150) cm behind the
// robot looking at (0, 160, 0) down the table, and the pinhole projection into them.
#pragma once

#include <Eigen/Geometry>

#include "spinstrike/triangulation.hpp"

namespace spinstrike::test {

inline StereoGeometry SimpleStereoGeometry() {
  StereoGeometry g;
  g.K1 << 1100, 0, 640, 0, 1100, 512, 0, 0, 1;
  g.K2 = g.K1;
  const Eigen::Vector3d c1(-50, -200, 150), z = (Eigen::Vector3d(0, 160, 0) - c1).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized(), y = z.cross(x);
  g.world_from_left.linear().col(0) = x, g.world_from_left.linear().col(1) = y, g.world_from_left.linear().col(2) = z;
  g.world_from_left.translation() = c1;
  g.right_from_left.translation() = Eigen::Vector3d(-100, 0, 0);  // right camera 100 cm along the left camera's x
  g.image_width = 1280;
  g.image_height = 1024;
  return g;
}

// The pixel of world point w (cm) in the left (right = false) or right camera of g (no
// distortion: g.D1, g.D2 empty).
inline Eigen::Vector2d ProjectSimple(const StereoGeometry& g, const Eigen::Vector3d& w, bool right) {
  Eigen::Vector3d p = g.world_from_left.inverse() * w;
  if (right) p = g.right_from_left * p;
  const Eigen::Vector3d q = (right ? g.K2 : g.K1) * (p / p.z());
  return {q.x(), q.y()};
}

}  // namespace spinstrike::test
