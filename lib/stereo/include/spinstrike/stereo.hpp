// spinstrike/stereo.hpp — ball positions from a pair of detections: undistortion with the
// calibrated lens model, rejection of pairs that break the epipolar constraint, optimal
// triangulation and the map into the world (table) frame with stereo.yml's R_world,
// t_world_cm. OpenCV calib3d; one call per frame, no per-log state.
//
// Method. Both detections are undistorted into ideal pixels of K1/K2 (iterative, to 1e-10
// px). The pair's Sampson distance to the epipolar constraint x2^T F x1 = 0 (F from K, R, T)
// is the first-order estimate of the smallest total pixel displacement that makes the two
// rays meet; under isotropic detector noise sigma per axis it is distributed N(0, sigma^2),
// so pairs beyond epipolar_sigmas * sigma are rejected (a false detection in one image, a
// mismatch). Kept pairs are corrected with cv::correctMatches (Hartley & Sturm 1997: the
// maximum-likelihood pair on the epipolar geometry under Gaussian pixel noise) and
// triangulated by cv::triangulatePoints; the corrected rays intersect exactly, so the
// linear step adds no error and the result is the optimal (ML) point. Its reprojection
// error (reported) equals the correction.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"

namespace spinstrike {

struct TriangulationOptions {
  double pixel_sd_px = 0.3;        // detector centre noise per image axis
  double epipolar_sigmas = 5.0;    // reject when |Sampson distance| > epipolar_sigmas * pixel_sd_px
  double epipolar_threshold_px = 0;  // > 0: use this threshold instead
  double ThresholdPx() const {
    return epipolar_threshold_px > 0 ? epipolar_threshold_px : epipolar_sigmas * pixel_sd_px;
  }
  // Empty when valid; otherwise the violated constraint ("pixel_sd_px: expected > 0").
  std::string Validate() const;
};

enum class StereoStatus {
  kOk,
  kMissing,       // a detection is absent (NaN)
  kEpipolar,      // the pair breaks the epipolar constraint
  kBehindCamera,  // the triangulated point is not in front of both cameras
};
const char* ToString(StereoStatus status);

struct StereoPoint {
  StereoStatus status = StereoStatus::kMissing;
  Eigen::Vector3d world_cm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double epipolar_px = std::numeric_limits<double>::quiet_NaN();      // signed Sampson distance
  double reprojection_px = std::numeric_limits<double>::quiet_NaN();  // rms over both images
  bool ok() const { return status == StereoStatus::kOk; }
};

// A calibrated stereo pair ready to triangulate. Invariant: the projection matrices and F
// were derived from one validated StereoCalibration.
class StereoTriangulator {
 public:
  static Result<StereoTriangulator> Create(const StereoCalibration& calib, const TriangulationOptions& options);
  // Detections in raw (distorted) pixels of the left and right image; NaN = not detected.
  StereoPoint Triangulate(double lu, double lv, double ru, double rv) const;
  int image_width() const { return width_; }
  int image_height() const { return height_; }
  double threshold_px() const { return threshold_px_; }

 private:
  StereoTriangulator() = default;
  cv::Mat K1_, D1_, K2_, D2_, F_, P1_, P2_;
  cv::Matx33d R_world_;
  cv::Vec3d t_world_;
  cv::Matx33d R_;
  cv::Vec3d T_;
  int width_ = 0, height_ = 0;
  double threshold_px_ = 1.5;
};

}  // namespace spinstrike
