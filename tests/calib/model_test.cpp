// The projection inside the Ceres cost is OpenCV's model, and our RMS is OpenCV's.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "spinstrike/calib.hpp"
#include "synthetic.hpp"

namespace {

using namespace spinstrike;
using namespace spinstrike::calib;

void CompareWithOpenCv(const std::vector<double>& dist) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const cv::Matx33d K(812.5, 0, 655.2, 0, 808.1, 371.9, 0, 0, 1);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(60.0 * u(rng), 40.0 * u(rng), 100.0 + 30.0 * u(rng));
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist.empty() ? cv::Mat() : cv::Mat(dist), ref);
  for (size_t i = 0; i < pts.size(); ++i) {
    const cv::Point2d ours = ProjectPoint(K, dist, pts[i]);
    EXPECT_NEAR(ours.x, ref[i].x, 1e-9) << "coefficients " << dist.size();
    EXPECT_NEAR(ours.y, ref[i].y, 1e-9) << "coefficients " << dist.size();
  }
}

TEST(ProjectionModel, MatchesCvProjectPointsForEveryDistortionLength) {
  CompareWithOpenCv({});
  CompareWithOpenCv({-0.28, 0.11, 0.001, -0.0007});
  CompareWithOpenCv({-0.28, 0.11, 0.001, -0.0007, -0.03});
  CompareWithOpenCv({0.4, -0.2, 0.001, -0.0007, 0.05, 0.7, -0.1, 0.08});
}

TEST(ProjectionModel, StereoRmsFollowsOpenCvsStereoCalibrateConvention) {
  const synth::SyntheticRig rig;
  const Board board{9, 6, 4.0};
  const auto set = synth::MakeViews(rig, board, 8, 0.3, 3);
  // OpenCV's convention, read off its own outputs: the returned RMS is the root mean of
  // the per-view, per-camera RMS values squared (equal corner counts), i.e. per-corner 2D
  // error over both images.
  std::vector<std::vector<cv::Point3f>> obj(set.views.size(), board.ObjectPoints());
  std::vector<std::vector<cv::Point2f>> l, r;
  for (const auto& v : set.views) l.push_back(v.left), r.push_back(v.right);
  cv::Mat K1(rig.K1), K2(rig.K2), D1 = synth::ToMat(rig.D1), D2 = synth::ToMat(rig.D2), R, T, E, F, per_view;
  const double cv_rms = cv::stereoCalibrate(obj, l, r, K1, D1, K2, D2, rig.size, R, T, E, F, per_view,
                                            cv::CALIB_USE_INTRINSIC_GUESS);
  double mean_sq = 0.0;
  for (int i = 0; i < per_view.rows; ++i)
    for (int c = 0; c < 2; ++c) mean_sq += per_view.at<double>(i, c) * per_view.at<double>(i, c);
  EXPECT_NEAR(cv_rms, std::sqrt(mean_sq / (2.0 * per_view.rows)), 1e-9 * cv_rms);
  // Ours with the true rig and poses against the same definition computed with projectPoints.
  StereoCalibration c;
  c.K1 = cv::Mat(rig.K1), c.K2 = cv::Mat(rig.K2), c.D1 = synth::ToMat(rig.D1), c.D2 = synth::ToMat(rig.D2);
  c.R = cv::Mat(rig.R), c.T = cv::Mat(rig.T);
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < set.views.size(); ++i) {
    cv::Matx33d Rb;
    cv::Rodrigues(set.rvecs[i], Rb);
    cv::Vec3d rr;
    cv::Rodrigues(rig.R * Rb, rr);
    std::vector<cv::Point2f> pl, pr;
    cv::projectPoints(board.ObjectPoints(), set.rvecs[i], set.tvecs[i], c.K1, c.D1, pl);
    cv::projectPoints(board.ObjectPoints(), rr, rig.R * set.tvecs[i] + rig.T, c.K2, c.D2, pr);
    for (size_t k = 0; k < pl.size(); ++k) {
      const cv::Point2d el = pl[k] - set.views[i].left[k], er = pr[k] - set.views[i].right[k];
      sum += el.dot(el) + er.dot(er);
      n += 2;
    }
  }
  EXPECT_NEAR(StereoRms(c, board, set.views, set.rvecs, set.tvecs), std::sqrt(sum / n), 1e-5);
}

}  // namespace
