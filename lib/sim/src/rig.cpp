#include <Eigen/Geometry>
#include <cmath>

#include "spinstrike/sim.hpp"

namespace spinstrike {

PinholeCamera PinholeCamera::FromConfig(const CameraConfig& c, int width, int height) {
  PinholeCamera cam;
  cam.K << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  cam.distortion = c.distortion;
  cam.width = width;
  cam.height = height;
  const Eigen::Vector3d forward = (c.look_at_cm - c.position_cm).normalized();
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) right = Eigen::Vector3d::UnitX();  // looking straight up or down
  right.normalize();
  Eigen::Vector3d down = forward.cross(right);
  const double roll = DegToRad(c.roll_deg);
  const Eigen::Vector3d x_axis = std::cos(roll) * right + std::sin(roll) * down;
  const Eigen::Vector3d y_axis = -std::sin(roll) * right + std::cos(roll) * down;
  cam.R_cam_from_world.row(0) = x_axis.transpose();
  cam.R_cam_from_world.row(1) = y_axis.transpose();
  cam.R_cam_from_world.row(2) = forward.transpose();
  cam.t_cam_from_world_cm = -cam.R_cam_from_world * c.position_cm;
  return cam;
}

Eigen::Vector3d PinholeCamera::ToCamera(const Eigen::Vector3d& p) const {
  return R_cam_from_world * p + t_cam_from_world_cm;
}

Eigen::Vector2d PinholeCamera::ProjectCamera(const Eigen::Vector3d& pc) const {
  const double x = pc.x() / pc.z(), y = pc.y() / pc.z();
  double k[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3 k4 k5 k6
  for (size_t i = 0; i < distortion.size() && i < 8; ++i) k[i] = distortion[i];
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1 + k[5] * r2 + k[6] * r4 + k[7] * r6);
  const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
  return {K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2)};
}

double PinholeCamera::ApparentRadiusPx(const Eigen::Vector3d& p_world_cm, double radius_cm) const {
  const double d = ToCamera(p_world_cm).norm();
  if (d <= radius_cm) return 0.0;
  return 0.5 * (K(0, 0) + K(1, 1)) * radius_cm / std::sqrt(d * d - radius_cm * radius_cm);
}

bool PinholeCamera::Sees(const Eigen::Vector3d& p_world_cm, double radius_cm) const {
  const Eigen::Vector3d pc = ToCamera(p_world_cm);
  if (pc.z() < 10.0) return false;
  // Beyond a wide cone the distortion polynomial folds back: treat as outside.
  if (std::hypot(pc.x(), pc.y()) > 1.5 * pc.z()) return false;
  const Eigen::Vector2d uv = ProjectCamera(pc);
  const double r = ApparentRadiusPx(p_world_cm, radius_cm);
  return uv.x() - r >= 0 && uv.y() - r >= 0 && uv.x() + r <= width - 1 && uv.y() + r <= height - 1;
}

StereoRig MakeRig(const RigConfig& config) {
  StereoRig rig;
  rig.left = PinholeCamera::FromConfig(config.left, config.image_width, config.image_height);
  rig.right = PinholeCamera::FromConfig(config.right, config.image_width, config.image_height);
  rig.right_time_offset_ms = config.right_time_offset_ms;
  return rig;
}

namespace {
cv::Mat ToMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}
cv::Mat Distortion(const std::vector<double>& d) {
  std::vector<double> v = d;
  if (v.empty()) v.assign(5, 0.0);
  return cv::Mat(v, true).reshape(1, 1);
}
}  // namespace

StereoCalibration StereoRig::ToCalibration() const {
  StereoCalibration c;
  c.image_width = left.width;
  c.image_height = left.height;
  c.K1 = ToMat(left.K);
  c.K2 = ToMat(right.K);
  c.D1 = Distortion(left.distortion);
  c.D2 = Distortion(right.distortion);
  const Eigen::Matrix3d R = right.R_cam_from_world * left.R_cam_from_world.transpose();
  const Eigen::Vector3d T = right.t_cam_from_world_cm - R * left.t_cam_from_world_cm;
  c.R = ToMat(R);
  c.T = ToMat(T);
  c.R_world = ToMat(left.R_cam_from_world.transpose());
  c.t_world_cm = ToMat(-left.R_cam_from_world.transpose() * left.t_cam_from_world_cm);
  c.rms_px = 0.0;
  CompleteStereoCalibration(c);
  return c;
}

}  // namespace spinstrike
