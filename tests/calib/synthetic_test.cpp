// Ground truth the code cannot see: a known rig, projected corners + 0.1 px noise.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "spinstrike/calib.hpp"
#include "synthetic.hpp"

namespace {

using namespace spinstrike;
using namespace spinstrike::calib;

struct Errors {
  double focal_pct = 0.0;  // worst of the four focal lengths
  double baseline_pct = 0.0;
  double rotation_deg = 0.0;
};

Errors ErrorsOf(const synth::SyntheticRig& rig, const cv::Mat& K1, const cv::Mat& K2, const cv::Mat& R,
                const cv::Mat& T) {
  Errors e;
  const cv::Matx33d K[2] = {rig.K1, rig.K2};
  const cv::Mat Ke[2] = {K1, K2};
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 2; ++k)
      e.focal_pct = std::max(e.focal_pct, 100.0 * std::abs(Ke[c].at<double>(k, k) - K[c](k, k)) / K[c](k, k));
  e.baseline_pct = 100.0 * std::abs(cv::norm(T) - cv::norm(rig.T)) / cv::norm(rig.T);
  cv::Vec3d d;
  cv::Rodrigues(cv::Matx33d(R) * rig.R.t(), d);
  e.rotation_deg = RadToDeg(cv::norm(d));
  return e;
}

Errors OpenCvErrors(const synth::SyntheticRig& rig, const Board& board, const std::vector<StereoView>& views) {
  std::vector<std::vector<cv::Point3f>> obj(views.size(), board.ObjectPoints());
  std::vector<std::vector<cv::Point2f>> l, r;
  for (const auto& v : views) l.push_back(v.left), r.push_back(v.right);
  cv::Mat K1, D1, K2, D2, R, T, E, F;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, l, rig.size, K1, D1, rv, tv);
  cv::calibrateCamera(obj, r, rig.size, K2, D2, rv, tv);
  cv::stereoCalibrate(obj, l, r, K1, D1, K2, D2, rig.size, R, T, E, F, cv::CALIB_USE_INTRINSIC_GUESS,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9));
  return ErrorsOf(rig, K1, K2, R, T);
}

CalibrationOptions FastOptions() {
  CalibrationOptions o;
  o.cross_validate = false;
  return o;
}

TEST(SyntheticRig, RecoversFocalBaselineAndRotationWithinTheIssuesBounds) {
  const synth::SyntheticRig rig;
  const Board board{9, 6, 4.0};
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto set = synth::MakeViews(rig, board, 30, 0.1, seed);
    auto s = CalibrateStereo(set.views, board, rig.size, FastOptions());
    ASSERT_TRUE(s.ok()) << s.error().message;
    const auto& c = s->calibration;
    const Errors e = ErrorsOf(rig, c.K1, c.K2, c.R, c.T);
    EXPECT_LE(e.focal_pct, 0.05) << "seed " << seed;
    EXPECT_LE(e.baseline_pct, 0.25) << "seed " << seed;
    EXPECT_LE(e.rotation_deg, 0.08) << "seed " << seed;
    // Per-corner 2D RMS of N(0, 0.1 px) noise per axis is 0.1 * sqrt(2).
    EXPECT_NEAR(c.rms_px, 0.1 * std::sqrt(2.0), 0.02) << "seed " << seed;
    const Errors o = OpenCvErrors(rig, board, set.views);
    std::printf("seed %u: ours focal %.4f %% baseline %.4f %% rotation %.4f deg; cv::stereoCalibrate %.4f %% %.4f %% %.4f deg\n",
                seed, e.focal_pct, e.baseline_pct, e.rotation_deg, o.focal_pct, o.baseline_pct, o.rotation_deg);
    // Never worse than cv::stereoCalibrate on the same corners (up to solver round-off).
    EXPECT_LE(e.focal_pct, o.focal_pct * 1.01 + 1e-5) << "seed " << seed;
    EXPECT_LE(e.baseline_pct, o.baseline_pct * 1.01 + 1e-5) << "seed " << seed;
    EXPECT_LE(e.rotation_deg, o.rotation_deg * 1.01 + 1e-6) << "seed " << seed;
    for (const auto& v : s->views) EXPECT_FALSE(v.outlier) << v.name;
  }
}

TEST(SyntheticRig, ReportedStandardDeviationsCoverTheErrors) {
  const synth::SyntheticRig rig;
  const Board board{9, 6, 4.0};
  int covered = 0, total = 0;
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    const auto set = synth::MakeViews(rig, board, 15, 0.1, seed);
    auto s = CalibrateStereo(set.views, board, rig.size, FastOptions());
    ASSERT_TRUE(s.ok()) << s.error().message;
    const auto& c = s->calibration;
    ASSERT_FALSE(c.K1_sd.empty());
    auto check = [&](double est, double truth, double sd) {
      ASSERT_GT(sd, 0.0);
      covered += std::abs(est - truth) < 3.0 * sd ? 1 : 0;
      ++total;
    };
    const cv::Matx33d K[2] = {rig.K1, rig.K2};
    const cv::Mat Ke[2] = {c.K1, c.K2}, Ks[2] = {c.K1_sd, c.K2_sd};
    const cv::Mat De[2] = {c.D1, c.D2}, Ds[2] = {c.D1_sd, c.D2_sd};
    const std::vector<double> D[2] = {rig.D1, rig.D2};
    for (int cam = 0; cam < 2; ++cam) {
      for (auto [r, col] : {std::pair{0, 0}, {1, 1}, {0, 2}, {1, 2}})
        check(Ke[cam].at<double>(r, col), K[cam](r, col), Ks[cam].at<double>(r, col));
      for (int k = 0; k < 5; ++k) check(De[cam].at<double>(0, k), D[cam][static_cast<size_t>(k)], Ds[cam].at<double>(0, k));
    }
    cv::Vec3d rv_est, rv_true;
    cv::Rodrigues(c.R, rv_est);
    cv::Rodrigues(rig.R, rv_true);
    for (int k = 0; k < 3; ++k) {
      check(RadToDeg(rv_est[k]), RadToDeg(rv_true[k]), c.rvec_sd_deg.at<double>(k));
      check(c.T.at<double>(k), rig.T[k], c.T_sd_cm.at<double>(k));
    }
  }
  // 3 sd covers 99.7 % of a Gaussian; allow a few misses over 96 parameters.
  EXPECT_GE(covered, total * 9 / 10) << covered << " of " << total;
}

TEST(SyntheticRig, RationalModelKeepsEightCoefficientsInEveryStage) {
  synth::SyntheticRig rig;
  rig.D1 = {0.3, -0.1, 0.0005, -0.0003, 0.02, 0.55, -0.05, 0.04};
  rig.D2 = {0.25, -0.08, -0.0004, 0.0002, 0.01, 0.5, -0.04, 0.03};
  const Board board{9, 6, 4.0};
  const auto set = synth::MakeViews(rig, board, 20, 0.1, 5);
  CalibrationOptions o = FastOptions();
  o.model = DistortionModel::kRational;
  auto s = CalibrateStereo(set.views, board, rig.size, o);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->calibration.D1.cols, 8);
  EXPECT_EQ(s->calibration.D2.cols, 8);
  EXPECT_EQ(s->calibration.D1_sd.cols, 8);
  EXPECT_NEAR(s->calibration.rms_px, 0.1 * std::sqrt(2.0), 0.02);
  EXPECT_LE(ErrorsOf(rig, s->calibration.K1, s->calibration.K2, s->calibration.R, s->calibration.T).baseline_pct, 0.25);
}

TEST(SyntheticRig, LeaveOneOutSpreadIsSmallAndConsistentWithTheCovariance) {
  const synth::SyntheticRig rig;
  const Board board{9, 6, 4.0};
  const auto set = synth::MakeViews(rig, board, 12, 0.1, 21);
  auto s = CalibrateStereo(set.views, board, rig.size, CalibrationOptions{});
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->cross_validation, "leave-one-out (12 refits)");
  const double sd_fx = s->calibration.K1_sd.at<double>(0, 0);
  EXPECT_GT(s->fx_left.sd, 0.2 * sd_fx);
  EXPECT_LT(s->fx_left.sd, 5.0 * sd_fx);
  EXPECT_LT(s->fx_left.range, 1.0);
}

}  // namespace
