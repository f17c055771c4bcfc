// Triangulation against the simulator's rig: true world points projected with its own
// camera model (lib/sim PinholeCamera, OpenCV distortion), with and without pixel noise.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "spinstrike/sim.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

StereoRig PaperRig() {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  EXPECT_TRUE(s.ok());
  return MakeRig(s->rig);
}

// A random point over the table where the ball flies, seen by both cameras.
Eigen::Vector3d BallPoint(const StereoRig& rig, Rng& rng) {
  while (true) {
    const Eigen::Vector3d p(rng.Uniform(-70, 70), rng.Uniform(-40, 300), rng.Uniform(2, 60));
    if (rig.left.Sees(p, 2.0) && rig.right.Sees(p, 2.0)) return p;
  }
}

TEST(Stereo, NoiseFreeDetectionsTriangulateToTheTruePoint) {
  const StereoRig rig = PaperRig();
  auto tri = MakeStereoTriangulator(rig.ToCalibration(), TriangulationOptions{});
  ASSERT_TRUE(tri.ok()) << tri.error().message;
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p = BallPoint(rig, rng);
    const Eigen::Vector2d l = rig.left.Project(p), r = rig.right.Project(p);
    const StereoPoint s = tri->Triangulate(l.x(), l.y(), r.x(), r.y());
    ASSERT_TRUE(s.ok()) << ToString(s.status);
    EXPECT_LT((s.world_cm - p).norm(), 1e-4);
    EXPECT_LT(std::abs(s.epipolar_px), 1e-5);
  }
}

// Under isotropic pixel noise sigma the Sampson distance is ~N(0, sigma^2): the threshold
// epipolar_sigmas * sigma keeps all but a tiny fraction of true pairs.
TEST(Stereo, EpipolarDistanceSpreadMatchesThePixelNoise) {
  const StereoRig rig = PaperRig();
  TriangulationOptions o;
  o.pixel_sd_px = 0.3;
  auto tri = MakeStereoTriangulator(rig.ToCalibration(), o);
  ASSERT_TRUE(tri.ok());
  Rng rng(5);
  double sum2 = 0;
  int n = 0, rejected = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d p = BallPoint(rig, rng);
    const Eigen::Vector2d l = rig.left.Project(p), r = rig.right.Project(p);
    const StereoPoint s = tri->Triangulate(l.x() + 0.3 * rng.Normal(), l.y() + 0.3 * rng.Normal(),
                                           r.x() + 0.3 * rng.Normal(), r.y() + 0.3 * rng.Normal());
    if (std::isfinite(s.epipolar_px)) {
      sum2 += s.epipolar_px * s.epipolar_px;
      ++n;
    }
    rejected += s.status == StereoStatus::kEpipolar;
  }
  const double sd = std::sqrt(sum2 / n);
  EXPECT_NEAR(sd, 0.3, 0.03);
  EXPECT_LE(rejected, 4);  // 5 sigma: ~6e-7 expected
}

// The optimal correction (the maximum-likelihood point): on average at least as close to the truth
// as OpenCV's linear triangulation of the same (undistorted) noisy pixels.
TEST(Stereo, OptimalTriangulationIsNoWorseThanOpenCvLinear) {
  const StereoRig rig = PaperRig();
  const StereoCalibration c = rig.ToCalibration();
  auto tri = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_TRUE(tri.ok());
  cv::Matx34d P1 = cv::Matx34d::eye(), P2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P2(i, j) = c.R.at<double>(i, j);
    P2(i, 3) = c.T.at<double>(i);
  }
  Rng rng(9);
  double se_opt = 0, se_lin = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = BallPoint(rig, rng);
    const Eigen::Vector2d l = rig.left.Project(p) + 0.5 * Eigen::Vector2d(rng.Normal(), rng.Normal());
    const Eigen::Vector2d r = rig.right.Project(p) + 0.5 * Eigen::Vector2d(rng.Normal(), rng.Normal());
    const StereoPoint s = tri->Triangulate(l.x(), l.y(), r.x(), r.y());
    ASSERT_NE(s.status, StereoStatus::kBehindCamera);
    if (!s.ok()) continue;
    se_opt += (s.world_cm - p).squaredNorm();
    std::vector<cv::Point2d> pl{{l.x(), l.y()}}, pr{{r.x(), r.y()}}, nl, nr;
    cv::undistortPoints(pl, nl, c.K1, c.D1, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
    cv::undistortPoints(pr, nr, c.K2, c.D2, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
    cv::Mat X;
    cv::triangulatePoints(P1, P2, nl, nr, X);
    X.convertTo(X, CV_64F);
    cv::Mat pc = X.rowRange(0, 3) / X.at<double>(3);
    cv::Mat pw = c.R_world * pc + c.t_world_cm;
    se_lin += (Eigen::Vector3d(pw.at<double>(0), pw.at<double>(1), pw.at<double>(2)) - p).squaredNorm();
  }
  const double rms_opt = std::sqrt(se_opt / n), rms_lin = std::sqrt(se_lin / n);
  EXPECT_LE(rms_opt, rms_lin * 1.01);
  EXPECT_LT(rms_opt, 1.5);  // 0.5 px at 2.5-5 m: mm-level lateral, cm-level depth
  std::printf("rms error at 0.5 px: optimal %.3f cm, OpenCV linear %.3f cm\n", rms_opt, rms_lin);
}

TEST(Stereo, AFalseDetectionInOneImageIsRejectedByTheEpipolarTest) {
  const StereoRig rig = PaperRig();
  auto tri = MakeStereoTriangulator(rig.ToCalibration(), TriangulationOptions{});
  ASSERT_TRUE(tri.ok());
  Rng rng(4);
  int rejected = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d l = rig.left.Project(BallPoint(rig, rng));
    const StereoPoint s = tri->Triangulate(l.x(), l.y(), rng.Uniform(0, 1279), rng.Uniform(0, 1023));
    rejected += s.status == StereoStatus::kEpipolar;
  }
  EXPECT_GT(rejected, 0.98 * n);
}

TEST(Stereo, MissingDetectionsAndDegenerateCalibrationsAreReported) {
  const StereoRig rig = PaperRig();
  StereoCalibration c = rig.ToCalibration();
  auto tri = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_TRUE(tri.ok());
  EXPECT_EQ(tri->Triangulate(std::nan(""), 10, 20, 30).status, StereoStatus::kMissing);
  c.T = cv::Mat::zeros(3, 1, CV_64F);
  auto bad = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("T = 0"), std::string::npos);
  TriangulationOptions o;
  o.pixel_sd_px = -1;
  auto bad_opt = MakeStereoTriangulator(rig.ToCalibration(), o);
  ASSERT_FALSE(bad_opt.ok());
  EXPECT_NE(bad_opt.error().message.find("pixel_sd_px"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike
