// A rig of up to four cameras placed like the real lfg rig (data/real/lfg-launcher,
// configs/rig-lfg.yml) for tests and benchmarks that link only the runtime: 1280x1024,
// mildly distorted, two behind the launcher at the sides, one behind the robot, one high.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "spinstrike/triangulation.hpp"

namespace spinstrike::test {

inline RigCamera LookAt(const std::string& name, const Eigen::Vector3d& centre_cm, const Eigen::Vector3d& target_cm) {
  RigCamera c;
  c.name = name;
  c.image_width = 1280;
  c.image_height = 1024;
  c.K << 1270, 0, 640, 0, 1272, 512, 0, 0, 1;
  c.D = {-0.12, 0.1, 0.0005, -0.0003, 0.0};
  const Eigen::Vector3d z = (target_cm - centre_cm).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right in the image
  const Eigen::Vector3d y = z.cross(x);                                        // down in the image
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  c.cam_from_world.linear() = R;
  c.cam_from_world.translation() = -R * centre_cm;
  return c;
}

// Up to 4 cameras: two behind the launcher at the sides, one behind the robot, one high.
inline RigGeometry LfgLikeRig(int cameras) {
  const Eigen::Vector3d target(0, 137, 0);
  RigGeometry rig;
  rig.cameras = {LookAt("c1", {228, 429, 177}, target), LookAt("c2", {-271, 404, 196}, target),
                 LookAt("c3", {-269, -178, 183}, target), LookAt("c4", {250, -150, 220}, target)};
  rig.cameras.resize(static_cast<size_t>(cameras));
  return rig;
}

}  // namespace spinstrike::test
