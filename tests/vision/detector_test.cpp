#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spinstrike/vision.hpp"
#include "synthetic_scene.hpp"

namespace spinstrike {
namespace {

using synthetic::Ball;

struct Errors {
  double centre_mean = 0, centre_max = 0, radius_mean = 0;
  int found = 0, total = 0;
};

// Detects `n` random balls (radius in [r_lo, r_hi], blur up to blur_max px in a random
// direction) on a 640x512 table frame with the given noise; errors against the truth.
Errors Measure(CentreMethod method, int n, double r_lo, double r_hi, double blur_max, double noise_sd,
               std::uint64_t seed, double shading = 0.0) {
  DetectorOptions config;
  config.centre_method = method;
  BallDetector detector(config);
  const cv::Mat background = synthetic::TableBackground({640, 512}, seed);
  cv::RNG rng(seed + 1);
  Errors e;
  for (int i = 0; i < n; ++i) {
    Ball b;
    b.radius_px = rng.uniform(r_lo, r_hi);
    b.u_px = rng.uniform(60.0, 580.0);
    b.v_px = rng.uniform(60.0, 450.0);
    const double len = rng.uniform(0.0, blur_max), ang = rng.uniform(0.0, 2 * kPi);
    b.blur_du_px = len * std::cos(ang);
    b.blur_dv_px = len * std::sin(ang);
    b.shading = shading;
    const cv::Mat frame = synthetic::Frame(background, {b}, noise_sd, rng);
    const Detection d = detector.Detect(frame);
    ++e.total;
    if (!d.found) continue;
    ++e.found;
    const double err = std::hypot(d.u_px - b.u_px, d.v_px - b.v_px);
    e.centre_mean += err;
    e.centre_max = std::max(e.centre_max, err);
    e.radius_mean += std::abs(d.radius_px - b.radius_px);
  }
  if (e.found) {
    e.centre_mean /= e.found;
    e.radius_mean /= e.found;
  }
  return e;
}

void Print(const char* what, const Errors& e) {
  std::printf("%-40s found %d/%d  centre mean %.3f max %.3f px  radius mean %.3f px\n", what, e.found, e.total,
              e.centre_mean, e.centre_max, e.radius_mean);
}

TEST(BallDetector, FindsStillBallsWithSubPixelCentreAndRadius) {
  const Errors e = Measure(CentreMethod::kSoftMoments, 40, 3.0, 14.0, 0.0, 3.0, 11);
  Print("still, soft moments", e);
  EXPECT_EQ(e.found, e.total);
  EXPECT_LE(e.centre_mean, 0.3);
  EXPECT_LE(e.radius_mean, 0.3);
}

TEST(BallDetector, FindsMotionBlurredBallsAtMidExposure) {
  // Up to 20 px of blur: more than the ball's diameter for the smaller balls.
  const Errors e = Measure(CentreMethod::kSoftMoments, 40, 4.0, 12.0, 20.0, 3.0, 12);
  Print("blurred, soft moments", e);
  EXPECT_EQ(e.found, e.total);
  EXPECT_LE(e.centre_mean, 0.3);
  EXPECT_LE(e.radius_mean, 0.5);
}

TEST(BallDetector, SoftMomentsAreAtLeastAsAccurateAsMaskMomentsAndEnclosingCircle) {
  const Errors soft = Measure(CentreMethod::kSoftMoments, 30, 4.0, 10.0, 12.0, 3.0, 13);
  const Errors mask = Measure(CentreMethod::kMaskMoments, 30, 4.0, 10.0, 12.0, 3.0, 13);
  const Errors circle = Measure(CentreMethod::kEnclosingCircle, 30, 4.0, 10.0, 12.0, 3.0, 13);
  Print("blurred, soft moments", soft);
  Print("blurred, mask moments", mask);
  Print("blurred, enclosing circle", circle);
  EXPECT_LE(soft.centre_mean, mask.centre_mean);
  EXPECT_LE(soft.centre_mean, circle.centre_mean);
}

TEST(BallDetector, ToleratesShadingAndStrongerNoise) {
  const Errors e = Measure(CentreMethod::kSoftMoments, 30, 4.0, 12.0, 10.0, 6.0, 14, 0.3);
  Print("shaded 30 %, noise 6, soft moments", e);
  EXPECT_EQ(e.found, e.total);
  EXPECT_LE(e.centre_mean, 0.5);
}

cv::Mat Background() { return synthetic::TableBackground({640, 512}, 21); }

TEST(BallDetector, RejectsNonCircularOrangeBlobs) {
  BallDetector detector;
  cv::RNG rng(3);
  const std::vector<std::vector<cv::Point2d>> shapes = {
      {{300, 200}, {316, 200}, {316, 216}, {300, 216}},  // square
      {{300, 200}, {324, 200}, {312, 221}},              // triangle
      {{200, 300}, {300, 306}, {299, 312}, {199, 306}},  // long bar
      {{300, 200}, {330, 200}, {330, 206}, {306, 206}, {306, 230}, {300, 230}},  // L
  };
  for (const auto& shape : shapes) {
    cv::Mat frame = Background();
    synthetic::DrawOrangePolygon(frame, shape);
    synthetic::AddNoise(frame, 3.0, rng);
    const Detection d = detector.Detect(frame);
    EXPECT_FALSE(d.found) << "shape at " << shape[0] << " accepted at " << d.u_px << "," << d.v_px;
    EXPECT_EQ(d.status, DetectStatus::kNotRound) << ToString(d.status);
    // With a ball in the same frame, the ball is the one found.
    Ball b;
    b.u_px = 480.3;
    b.v_px = 120.7;
    b.radius_px = 7.0;
    synthetic::DrawBall(frame, b);
    const Detection with_ball = detector.Detect(frame);
    ASSERT_TRUE(with_ball.found) << ToString(with_ball.status);
    EXPECT_NEAR(with_ball.u_px, b.u_px, 0.3);
    EXPECT_NEAR(with_ball.v_px, b.v_px, 0.3);
  }
}

TEST(BallDetector, RejectsBallsOutsideTheRadiusRange) {
  DetectorOptions config;
  config.min_radius_px = 4.0;
  config.max_radius_px = 20.0;
  BallDetector detector(config);
  cv::RNG rng(4);
  for (double r : {2.5, 30.0}) {
    Ball b;
    b.u_px = 320.4;
    b.v_px = 250.2;
    b.radius_px = r;
    const Detection d = detector.Detect(synthetic::Frame(Background(), {b}, 3.0, rng));
    EXPECT_FALSE(d.found) << r;
    EXPECT_EQ(d.status, r < 4 ? DetectStatus::kTooSmall : DetectStatus::kTooLarge) << ToString(d.status);
  }
  Ball ok;
  ok.u_px = 320.4;
  ok.v_px = 250.2;
  ok.radius_px = 10.0;
  EXPECT_TRUE(detector.Detect(synthetic::Frame(Background(), {ok}, 3.0, rng)).found);
}

TEST(BallDetector, ReportsABallCutByTheImageBorderInsteadOfABiasedCentre) {
  BallDetector detector;
  cv::RNG rng(5);
  Ball b;
  b.u_px = 3.0;
  b.v_px = 200.0;
  b.radius_px = 8.0;
  const Detection d = detector.Detect(synthetic::Frame(Background(), {b}, 3.0, rng));
  EXPECT_FALSE(d.found);
  EXPECT_EQ(d.status, DetectStatus::kAtImageBorder) << ToString(d.status);
}

TEST(BallDetector, ReportsAnEmptyTableAsNoBlob) {
  BallDetector detector;
  cv::RNG rng(6);
  const Detection d = detector.Detect(synthetic::Frame(Background(), {}, 3.0, rng));
  EXPECT_FALSE(d.found);
  EXPECT_EQ(d.status, DetectStatus::kNoBlob);
}

TEST(BallDetector, ReturnsAStatusForEmptyOrNonBgrImages) {
  BallDetector detector;
  EXPECT_EQ(detector.Detect(cv::Mat()).status, DetectStatus::kEmptyImage);
  EXPECT_EQ(detector.Detect(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))).status, DetectStatus::kWrongImageType);
  EXPECT_EQ(detector.Detect(cv::Mat(100, 100, CV_8UC4, cv::Scalar(0))).status, DetectStatus::kWrongImageType);
  EXPECT_EQ(detector.Detect(cv::Mat(100, 100, CV_16UC3, cv::Scalar(0))).status, DetectStatus::kWrongImageType);
  EXPECT_EQ(detector.Detect(cv::Mat(100, 100, CV_32FC3, cv::Scalar(0))).status, DetectStatus::kWrongImageType);
  ImagePrediction p;
  p.u_px = 50;
  p.v_px = 50;
  p.radius_px = 5;
  EXPECT_EQ(detector.Detect(cv::Mat(), p).status, DetectStatus::kEmptyImage);
  // Tiny frames and predictions far outside the frame are handled, not crashed on.
  EXPECT_FALSE(detector.Detect(cv::Mat(2, 2, CV_8UC3, cv::Scalar(20, 110, 240))).found);
  p.u_px = -1e9;
  p.v_px = std::nan("");
  EXPECT_FALSE(detector.DetectInWindow(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0)), p).found);
}

TEST(BallDetector, BuiltFromAnInvalidConfigReportsItPerFrame) {
  DetectorOptions config;
  config.min_radius_px = 30;
  config.max_radius_px = 10;
  BallDetector detector(config);
  EXPECT_EQ(detector.Detect(Background()).status, DetectStatus::kInvalidConfig);
}

TEST(BallDetector, WindowSearchLooksOnlyInsideTheWindow) {
  BallDetector detector;
  cv::RNG rng(7);
  Ball b;
  b.u_px = 400.2;
  b.v_px = 300.6;
  b.radius_px = 6.0;
  const cv::Mat frame = synthetic::Frame(Background(), {b}, 3.0, rng);
  ImagePrediction near;
  near.u_px = 396;
  near.v_px = 305;
  near.radius_px = 6;
  near.margin_px = 4;
  const Detection d = detector.DetectInWindow(frame, near);
  ASSERT_TRUE(d.found);
  EXPECT_FALSE(d.full_frame);
  EXPECT_LE(d.roi.width, 2 * (3 * 6 + 6 + 4) + 2);
  EXPECT_NEAR(d.u_px, b.u_px, 0.3);
  ImagePrediction far = near;
  far.u_px = 150;
  EXPECT_FALSE(detector.DetectInWindow(frame, far).found);
  const Detection fallback = detector.Detect(frame, far);
  ASSERT_TRUE(fallback.found);
  EXPECT_TRUE(fallback.full_frame);
  EXPECT_NEAR(fallback.v_px, b.v_px, 0.3);
}

TEST(BallDetector, WindowCuttingTheBallIsGrownToHoldIt) {
  BallDetector detector;
  cv::RNG rng(8);
  Ball b;
  b.u_px = 300.5;
  b.v_px = 200.5;
  b.radius_px = 8.0;
  b.blur_du_px = 14.0;
  const cv::Mat frame = synthetic::Frame(Background(), {b}, 3.0, rng);
  ImagePrediction p;
  p.u_px = 272;  // the window's right edge cuts the streak
  p.v_px = 200;
  p.radius_px = 8;
  const Detection d = detector.DetectInWindow(frame, p);
  ASSERT_TRUE(d.found) << ToString(d.status);
  EXPECT_NEAR(d.u_px, b.u_px, 0.3);
  EXPECT_NEAR(d.streak_px, 14.0, 2.0);
}

}  // namespace
}  // namespace spinstrike
