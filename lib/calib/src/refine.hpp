// Internal: the joint Ceres refinement of a stereo rig and its board poses.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "spinstrike/calib.hpp"

namespace spinstrike::calib::internal {

using Pose = std::array<double, 6>;  // angle-axis (rad) + translation (cm)

// Every estimated quantity of a stereo fit.
struct RigParams {
  std::array<double, 4> intr[2];  // fx fy cx cy per camera (0 left, 1 right)
  std::vector<double> dist[2];    // n coefficients each
  Pose right_from_left{};         // R, T
  std::vector<Pose> left_from_board;  // one per view
};

struct RigSigmas {  // standard deviations, same layout
  std::array<double, 4> intr[2]{};
  std::vector<double> dist[2];
  std::array<double, 6> right_from_left{};
  bool ok = false;
  bool truncated = false;  // pseudo-inverse: undetermined directions dropped, sd's too small
};

struct RefineResult {
  double cost = 0.0;  // Ceres cost (0.5 * sum of squared, robustified residuals)
  int iterations = 0;
  bool converged = false;
  std::string message;
  std::string linear_solver;
};

struct RefineSettings {
  RobustLoss loss = RobustLoss::kNone;
  double robust_scale_px = 1.0;
  int max_iterations = 200;
  int threads = 1;
  bool covariance = false;
  bool fix_cameras = false;  // only poses move (world-frame board)
};

// Minimises the reprojection error of every corner in both images over `params` (in
// place). `sigmas` (if covariance) are scaled by the residual variance.
RefineResult RefineRig(const std::vector<StereoView>& views, const std::vector<cv::Point3f>& object,
                       RigParams& params, const RefineSettings& settings, RigSigmas* sigmas);

// Residuals (dx, dy) of one view's corners in both images.
void ViewResiduals(const StereoView& view, const std::vector<cv::Point3f>& object, const RigParams& params,
                   size_t view_index, std::vector<cv::Point2d>* left, std::vector<cv::Point2d>* right);

}  // namespace spinstrike::calib::internal
