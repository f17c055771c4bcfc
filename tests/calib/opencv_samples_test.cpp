// OpenCV's own 13 sample pairs (Debian opencv-doc): the goal on real images.
#include <gtest/gtest.h>

#include <filesystem>

#include "spinstrike/calib.hpp"

namespace {

using namespace spinstrike;
using namespace spinstrike::calib;

const std::string kList = "/usr/share/doc/opencv-doc/examples/data/stereo_calib.xml";

TEST(OpenCvSamples, ThirteenPairsCalibrateBelowPointTwoPixelsWithNoViewDropped) {
  if (!std::filesystem::exists(kList)) GTEST_SKIP() << kList << " absent (install opencv-doc)";
  auto pairs = PairsFromList(kList);
  ASSERT_TRUE(pairs.ok()) << pairs.error().message;
  ASSERT_EQ(pairs->size(), 13u);
  const Board board{9, 6, 1.0};
  auto det = DetectBoards(*pairs, board, DetectionOptions{});
  ASSERT_TRUE(det.ok()) << det.error().message;
  EXPECT_EQ(det->pairs_found(), 13);
  EXPECT_EQ(det->image_size, cv::Size(640, 480));
  auto s = CalibrateStereo(UsableViews(*det), board, det->image_size, CalibrationOptions{});
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_LE(s->calibration.rms_px, 0.20);
  EXPECT_EQ(s->views_used, 13);
  EXPECT_LE(s->fx_left.range, 1.0);
  EXPECT_LE(s->fx_right.range, 1.0);
  // The rig: about 3.33 squares apart, left camera on the left, rows aligned after rectification.
  EXPECT_NEAR(s->baseline_cm, 3.33, 0.03);
  EXPECT_LT(s->calibration.T.at<double>(0), 0.0);
  EXPECT_LT(s->rectified_row_error_px, 0.15);
  // OpenCV's sample (11x11 windows) reports ~0.63 px; the spacing-sized window is the difference.
  EXPECT_NEAR(s->calibration.K1.at<double>(0, 0), 533.5, 2.0);
}

TEST(OpenCvSamples, SectorBasedDetectorAlsoFindsEveryBoard) {
  if (!std::filesystem::exists(kList)) GTEST_SKIP() << kList << " absent (install opencv-doc)";
  auto pairs = PairsFromList(kList);
  ASSERT_TRUE(pairs.ok());
  DetectionOptions o;
  o.detector = Detector::kSectorBased;
  auto det = DetectBoards(*pairs, Board{9, 6, 1.0}, o);
  ASSERT_TRUE(det.ok());
  EXPECT_EQ(det->pairs_found(), 13);
}

TEST(OpenCvSamples, ImageWithoutABoardReturnsNotFoundQuickly) {
  if (!std::filesystem::exists(kList)) GTEST_SKIP() << kList << " absent (install opencv-doc)";
  auto image = ReadGrayImage("/usr/share/doc/opencv-doc/examples/data/left01.jpg");
  ASSERT_TRUE(image.ok());
  cv::Mat blank(image->size(), CV_8U, cv::Scalar(128));
  image->rowRange(0, 60).copyTo(blank.rowRange(0, 60));  // a strip of texture, no board
  const auto d = DetectBoard(blank, Board{9, 6, 1.0}, DetectionOptions{});
  EXPECT_FALSE(d.found);
}

}  // namespace
