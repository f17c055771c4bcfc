// Calibration of the simulated rig from its rendered chessboard pairs (lib/render), checked
// against the rig's true parameters, which the calibration never sees, and against
// cv::stereoCalibrate on the same corners.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "spinstrike/calib.hpp"
#include "spinstrike/render.hpp"

namespace spinstrike::calib {
namespace {

struct RenderedRun {
  StereoCalibration truth;
  CalibrationSummary ours;
  cv::Mat K1_cv, K2_cv, R_cv, T_cv;
};

double RotationDeg(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat rvec;
  cv::Rodrigues(a * b.t(), rvec);
  return cv::norm(rvec) * 180.0 / kPi;
}

const RenderedRun& Calibrated() {
  static RenderedRun run = [] {
    RenderedRun r;
    auto scenario = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    EXPECT_TRUE(scenario.ok());
    const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_rendered_calib_" + std::to_string(::getpid()));
    ChessboardOptions boards;
    boards.pairs = 14;
    boards.board.square_cm = 4.0;
    boards.seed = 7;
    auto set = WriteChessboardSet(dir.string(), *scenario, boards, Provenance{});
    EXPECT_TRUE(set.ok()) << (set.ok() ? "" : set.error().message);
    r.truth = MakeRig(scenario->rig).ToCalibration();

    Board board;
    board.cols = boards.board.cols;
    board.rows = boards.board.rows;
    board.square_cm = boards.board.square_cm;
    auto pairs = PairsFromList((dir / "stereo_calib.xml").string());
    EXPECT_TRUE(pairs.ok());
    auto det = DetectBoards(*pairs, board, DetectionOptions{});
    EXPECT_TRUE(det.ok());
    const std::vector<StereoView> views = UsableViews(*det);
    EXPECT_EQ(views.size(), 14u);
    CalibrationOptions opt;
    opt.cross_validate = false;
    auto ours = CalibrateStereo(views, board, det->image_size, opt);
    EXPECT_TRUE(ours.ok()) << (ours.ok() ? "" : ours.error().message);
    r.ours = *ours;

    // OpenCV on the same corners: each camera, then stereo with fixed intrinsics (its sample).
    std::vector<std::vector<cv::Point3f>> object(views.size(), board.ObjectPoints());
    std::vector<std::vector<cv::Point2f>> left, right;
    for (const auto& v : views) left.push_back(v.left), right.push_back(v.right);
    cv::Mat D1, D2, E, F;
    std::vector<cv::Mat> rv, tv;
    cv::calibrateCamera(object, left, det->image_size, r.K1_cv, D1, rv, tv);
    cv::calibrateCamera(object, right, det->image_size, r.K2_cv, D2, rv, tv);
    cv::stereoCalibrate(object, left, right, r.K1_cv, D1, r.K2_cv, D2, det->image_size, r.R_cv, r.T_cv, E, F,
                        cv::CALIB_USE_INTRINSIC_GUESS);
    std::filesystem::remove_all(dir);
    return r;
  }();
  return run;
}

void CheckRecoversTheTrueFocalLengthsBaselineAndRotation() {
  const RenderedRun& r = Calibrated();
  const StereoCalibration& c = r.ours.calibration;
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat& K = cam == 0 ? c.K1 : c.K2;
    const cv::Mat& Kt = cam == 0 ? r.truth.K1 : r.truth.K2;
    for (int i = 0; i < 2; ++i) {
      const double rel = std::abs(K.at<double>(i, i) / Kt.at<double>(i, i) - 1.0);
      EXPECT_LT(rel, 0.0005) << "camera " << cam << " f" << (i ? "y" : "x") << " " << K.at<double>(i, i);
    }
  }
  EXPECT_LT(std::abs(cv::norm(c.T) / cv::norm(r.truth.T) - 1.0), 0.0025) << cv::norm(c.T);
  EXPECT_LT(RotationDeg(c.R, r.truth.R), 0.08);
  EXPECT_LT(r.ours.calibration.rms_px, 0.1);
}

void CheckNeverWorseThanCvStereoCalibrate() {
  const RenderedRun& r = Calibrated();
  const StereoCalibration& c = r.ours.calibration;
  auto focal_err = [&](const cv::Mat& K1, const cv::Mat& K2) {
    double e = 0;
    for (int i = 0; i < 2; ++i) {
      e = std::max(e, std::abs(K1.at<double>(i, i) / r.truth.K1.at<double>(i, i) - 1.0));
      e = std::max(e, std::abs(K2.at<double>(i, i) / r.truth.K2.at<double>(i, i) - 1.0));
    }
    return e;
  };
  const double ours_f = focal_err(c.K1, c.K2), cv_f = focal_err(r.K1_cv, r.K2_cv);
  const double ours_b = std::abs(cv::norm(c.T) / cv::norm(r.truth.T) - 1.0);
  const double cv_b = std::abs(cv::norm(r.T_cv) / cv::norm(r.truth.T) - 1.0);
  const double ours_r = RotationDeg(c.R, r.truth.R), cv_r = RotationDeg(r.R_cv, r.truth.R);
  // A small tolerance: both sit at nearly the same optimum of the same corners.
  EXPECT_LE(ours_f, cv_f * 1.01 + 1e-6) << ours_f << " vs " << cv_f;
  EXPECT_LE(ours_b, cv_b * 1.01 + 1e-6) << ours_b << " vs " << cv_b;
  EXPECT_LE(ours_r, cv_r * 1.01 + 1e-4) << ours_r << " vs " << cv_r;
  std::printf("rendered pairs: focal error %.4f %% (cv %.4f %%), baseline %.4f %% (cv %.4f %%), rotation %.4f deg (cv %.4f)\n",
              100 * ours_f, 100 * cv_f, 100 * ours_b, 100 * cv_b, ours_r, cv_r);
}

void CheckStandardDeviationsCoverTheErrors() {
  const RenderedRun& r = Calibrated();
  const StereoCalibration& c = r.ours.calibration;
  ASSERT_FALSE(c.K1_sd.empty());
  int covered = 0, total = 0;
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat& K = cam == 0 ? c.K1 : c.K2;
    const cv::Mat& Kt = cam == 0 ? r.truth.K1 : r.truth.K2;
    const cv::Mat& sd = cam == 0 ? c.K1_sd : c.K2_sd;
    for (auto [i, j] : {std::pair{0, 0}, std::pair{1, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      ++total;
      covered += std::abs(K.at<double>(i, j) - Kt.at<double>(i, j)) < 3.0 * sd.at<double>(i, j) + 1e-9;
    }
  }
  // Rendered corners carry a small systematic error that no covariance models; most of the
  // eight intrinsics must still lie within 3 sd.
  EXPECT_GE(covered, 6) << covered << " of " << total;
}

// One test, so the boards are rendered and calibrated once per process (ctest runs each
// TEST in its own process).
TEST(RenderedCalibration, RecoversTheTrueRigAtLeastAsWellAsOpenCvWithHonestUncertainty) {
  {
    SCOPED_TRACE("true focal lengths, baseline and rotation");
    CheckRecoversTheTrueFocalLengthsBaselineAndRotation();
  }
  {
    SCOPED_TRACE("never worse than cv::stereoCalibrate");
    CheckNeverWorseThanCvStereoCalibrate();
  }
  {
    SCOPED_TRACE("standard deviations cover the errors");
    CheckStandardDeviationsCoverTheErrors();
  }
}

}  // namespace
}  // namespace spinstrike::calib
