// Internal: OpenCV's pinhole + distortion model, templated so Ceres can differentiate it.
// The same function projects in the cost, in ProjectPoint() and in the residual tables,
// so every stage uses exactly one model (tests compare it with cv::projectPoints).
#pragma once

#include <ceres/rotation.h>

namespace spinstrike::calib::internal {

// intrinsics = fx, fy, cx, cy; distortion = k1 k2 p1 p2 [k3 [k4 k5 k6]], n = 0, 4, 5 or 8.
template <typename T>
void ProjectCam(const T* intrinsics, const T* distortion, int n, const T* p_cam, T* uv) {
  const T x = p_cam[0] / p_cam[2];
  const T y = p_cam[1] / p_cam[2];
  const T r2 = x * x + y * y;
  T radial = T(1.0);
  T xd = x, yd = y;
  if (n >= 4) {
    const T k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3];
    const T k3 = n >= 5 ? distortion[4] : T(0.0);
    T num = T(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
    if (n >= 8) {
      const T den = T(1.0) + r2 * (distortion[5] + r2 * (distortion[6] + r2 * distortion[7]));
      radial = num / den;
    } else {
      radial = num;
    }
    const T xy = x * y;
    xd = x * radial + T(2.0) * p1 * xy + p2 * (r2 + T(2.0) * x * x);
    yd = y * radial + p1 * (r2 + T(2.0) * y * y) + T(2.0) * p2 * xy;
  }
  uv[0] = intrinsics[0] * xd + intrinsics[2];
  uv[1] = intrinsics[1] * yd + intrinsics[3];
}

// pose = angle-axis (3) + translation (3): x_cam = R(pose) x + t.
template <typename T>
void TransformPoint(const T* pose, const T* x, T* y) {
  ceres::AngleAxisRotatePoint(pose, x, y);
  y[0] += pose[3];
  y[1] += pose[4];
  y[2] += pose[5];
}

}  // namespace spinstrike::calib::internal
