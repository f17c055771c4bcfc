#include "spinstrike/stereo.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace spinstrike {

std::string TriangulationOptions::Validate() const {
  if (!(pixel_sd_px > 0) || !std::isfinite(pixel_sd_px)) return "pixel_sd_px: expected > 0";
  if (!(epipolar_sigmas > 0) || !std::isfinite(epipolar_sigmas)) return "epipolar_sigmas: expected > 0";
  if (!(epipolar_threshold_px >= 0) || !std::isfinite(epipolar_threshold_px))
    return "epipolar_threshold_px: expected >= 0 (0: from the noise)";
  return {};
}

const char* ToString(StereoStatus status) {
  switch (status) {
    case StereoStatus::kOk: return "ok";
    case StereoStatus::kMissing: return "missing";
    case StereoStatus::kEpipolar: return "epipolar";
    case StereoStatus::kBehindCamera: return "behind_camera";
  }
  return "?";
}

Result<StereoTriangulator> StereoTriangulator::Create(const StereoCalibration& c, const TriangulationOptions& o) {
  if (std::string v = o.Validate(); !v.empty()) return Error{"triangulation options: " + v};
  if (c.K1.empty() || c.K2.empty() || c.R.empty() || c.T.empty() || c.R_world.empty() || c.t_world_cm.empty())
    return Error{"stereo calibration: K1, K2, R, T, R_world and t_world_cm are required"};
  StereoTriangulator t;
  c.K1.convertTo(t.K1_, CV_64F);
  c.K2.convertTo(t.K2_, CV_64F);
  c.D1.convertTo(t.D1_, CV_64F);
  c.D2.convertTo(t.D2_, CV_64F);
  cv::Mat R, T, Rw, tw;
  c.R.convertTo(R, CV_64F);
  c.T.reshape(1, 3).convertTo(T, CV_64F);
  c.R_world.convertTo(Rw, CV_64F);
  c.t_world_cm.reshape(1, 3).convertTo(tw, CV_64F);
  t.R_ = cv::Matx33d(R);
  t.T_ = cv::Vec3d(T);
  t.R_world_ = cv::Matx33d(Rw);
  t.t_world_ = cv::Vec3d(tw);
  // F for undistorted pixels, from K, R, T (not the file's F, so the two cannot disagree).
  const cv::Matx33d tx(0, -t.T_[2], t.T_[1], t.T_[2], 0, -t.T_[0], -t.T_[1], t.T_[0], 0);
  const cv::Matx33d K1(t.K1_), K2(t.K2_);
  cv::Matx33d F = K2.inv().t() * (tx * t.R_) * K1.inv();
  const double norm = cv::norm(F);
  if (!(norm > 0) || !std::isfinite(norm)) return Error{"stereo calibration: degenerate epipolar geometry (T = 0?)"};
  t.F_ = cv::Mat(F * (1.0 / norm));
  cv::Matx34d P1 = cv::Matx34d::zeros(), P2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P1(i, j) = i == j ? 1.0 : 0.0;
    for (int j = 0; j < 3; ++j) P2(i, j) = t.R_(i, j);
    P2(i, 3) = t.T_[i];
  }
  t.P1_ = cv::Mat(K1 * P1);
  t.P2_ = cv::Mat(K2 * P2);
  t.width_ = c.image_width;
  t.height_ = c.image_height;
  t.threshold_px_ = o.ThresholdPx();
  return t;
}

StereoPoint StereoTriangulator::Triangulate(double lu, double lv, double ru, double rv) const {
  StereoPoint out;
  if (!std::isfinite(lu) || !std::isfinite(lv) || !std::isfinite(ru) || !std::isfinite(rv)) return out;
  const cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10);
  cv::Vec2d l_raw(lu, lv), r_raw(ru, rv), l_ud, r_ud;
  {
    cv::Mat src(1, 1, CV_64FC2, l_raw.val), dst(1, 1, CV_64FC2, l_ud.val);
    cv::undistortPoints(src, dst, K1_, D1_, cv::noArray(), K1_, crit);
  }
  {
    cv::Mat src(1, 1, CV_64FC2, r_raw.val), dst(1, 1, CV_64FC2, r_ud.val);
    cv::undistortPoints(src, dst, K2_, D2_, cv::noArray(), K2_, crit);
  }
  // Sampson distance (first-order geometric error, in pixels).
  const cv::Matx33d F(F_);
  const cv::Vec3d x1(l_ud[0], l_ud[1], 1.0), x2(r_ud[0], r_ud[1], 1.0);
  const cv::Vec3d Fx1 = F * x1, Ftx2 = F.t() * x2;
  const double e = x2.dot(Fx1);
  const double den = std::sqrt(Fx1[0] * Fx1[0] + Fx1[1] * Fx1[1] + Ftx2[0] * Ftx2[0] + Ftx2[1] * Ftx2[1]);
  out.epipolar_px = den > 0 ? e / den : std::numeric_limits<double>::infinity();
  if (!(std::abs(out.epipolar_px) <= threshold_px_)) {
    out.status = StereoStatus::kEpipolar;
    return out;
  }
  // Hartley-Sturm correction onto the epipolar geometry, then exact intersection.
  cv::Vec2d l_c, r_c;
  {
    cv::Mat p1(1, 1, CV_64FC2, l_ud.val), p2(1, 1, CV_64FC2, r_ud.val);
    cv::Mat n1, n2;
    cv::correctMatches(F_, p1, p2, n1, n2);
    l_c = n1.at<cv::Vec2d>(0);
    r_c = n2.at<cv::Vec2d>(0);
  }
  cv::Vec4d X;
  {
    cv::Mat a(2, 1, CV_64F, l_c.val), b(2, 1, CV_64F, r_c.val), Xm(4, 1, CV_64F, X.val);
    cv::triangulatePoints(P1_, P2_, a, b, Xm);
  }
  if (!(std::abs(X[3]) > 1e-12)) {
    out.status = StereoStatus::kBehindCamera;
    return out;
  }
  const cv::Vec3d pc(X[0] / X[3], X[1] / X[3], X[2] / X[3]);
  const cv::Vec3d pr = R_ * pc + T_;
  if (!(pc[2] > 0) || !(pr[2] > 0)) {
    out.status = StereoStatus::kBehindCamera;
    return out;
  }
  const cv::Vec3d pw = R_world_ * pc + t_world_;
  const double dl = cv::norm(l_c - l_ud), dr = cv::norm(r_c - r_ud);
  out.reprojection_px = std::sqrt(0.5 * (dl * dl + dr * dr));
  out.world_cm = {pw[0], pw[1], pw[2]};
  out.status = out.world_cm.allFinite() ? StereoStatus::kOk : StereoStatus::kBehindCamera;
  return out;
}

}  // namespace spinstrike
