// The background model: the median scene from frames with a moving ball, and detection of
// what differs from it (a white ball, clutter of the ball's colour).
#include <gtest/gtest.h>

#include <cmath>

#include "spinstrike/vision.hpp"
#include "synthetic_scene.hpp"

namespace spinstrike {
namespace {

using synthetic::Ball;

// 25 frames of a ball crossing the table, noise sd 2.
std::vector<cv::Mat> MovingBallFrames(const cv::Mat& scene, cv::Vec3d colour, std::vector<Ball>* truth = nullptr) {
  cv::RNG rng(5);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 25; ++i) {
    Ball b;
    b.u_px = 40 + 22.0 * i;
    b.v_px = 120 + 9.0 * i;
    b.radius_px = 7;
    b.blur_du_px = 6;
    b.blur_dv_px = 2;
    b.bgr = colour;
    frames.push_back(synthetic::Frame(scene, {b}, 2.0, rng));
    if (truth) truth->push_back(b);
  }
  return frames;
}

// The table with clutter: a static white disc and a static orange disc of the ball's size.
cv::Mat ClutteredScene() {
  cv::Mat scene = synthetic::TableBackground({640, 512}, 3);
  Ball white_clutter, orange_clutter;
  white_clutter.u_px = 500;
  white_clutter.v_px = 420;
  white_clutter.radius_px = 7;
  white_clutter.bgr = {235, 235, 235};
  orange_clutter.u_px = 120;
  orange_clutter.v_px = 430;
  orange_clutter.radius_px = 7;
  synthetic::DrawBall(scene, white_clutter);
  synthetic::DrawBall(scene, orange_clutter);
  return scene;
}

// Whether the ball (with its blur) overlaps a white table line of the scene: a white ball
// there is invisible against its background, part of it or all.
bool OverWhite(const cv::Mat& scene, const Ball& b) {
  const double reach = b.radius_px + 0.5 * std::hypot(b.blur_du_px, b.blur_dv_px) + 1;
  for (int y = static_cast<int>(b.v_px - reach); y <= static_cast<int>(b.v_px + reach); ++y)
    for (int x = static_cast<int>(b.u_px - reach); x <= static_cast<int>(b.u_px + reach); ++x) {
      if (x < 0 || y < 0 || x >= scene.cols || y >= scene.rows) continue;
      const cv::Vec3b p = scene.at<cv::Vec3b>(y, x);
      if (p[0] > 150 && p[1] > 150 && p[2] > 150) return true;
    }
  return false;
}

// Any colour, only what differs from the background (threshold 12): what tune-detector
// writes for white or mixed balls.
DetectorOptions AnyColourWithBackground() {
  DetectorOptions c;
  c.hue_max_deg = 360;
  c.sat_min = 0;
  c.val_min = 0;
  c.background_model = BackgroundModel::kMedian;
  c.background_threshold = 12;
  return c;
}

TEST(MedianBackground, IsTheSceneWithoutTheMovingBall) {
  const cv::Mat scene = ClutteredScene();
  auto bg = MedianBackground(MovingBallFrames(scene, {20, 110, 240}));
  ASSERT_TRUE(bg.ok()) << bg.error().message;
  EXPECT_EQ(bg->frames, 25);
  cv::Mat diff;
  cv::absdiff(bg->median, scene, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 6.0);  // noise sd 2, median of 25: no trace of the ball anywhere
  double spread_max = 0;
  cv::minMaxLoc(bg->spread, nullptr, &spread_max);
  EXPECT_LE(spread_max, 12.0);  // interquartile range of the noise, nothing from the ball
}

TEST(MedianBackground, RejectsNoFramesAndFramesThatDoNotMatch) {
  EXPECT_FALSE(MedianBackground({}).ok());
  const cv::Mat a(10, 10, CV_8UC3, cv::Scalar::all(0)), b(10, 12, CV_8UC3, cv::Scalar::all(0));
  auto r = MedianBackground({a, b});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("frame 1"), std::string::npos) << r.error().message;
  const cv::Mat grey(10, 10, CV_8UC1, cv::Scalar::all(0));
  EXPECT_FALSE(MedianBackground({a, grey}).ok());
}

TEST(BackgroundSampleFrames, SpreadsOverTheSpanAndKeepsShortFootageWhole) {
  DetectorOptions c;
  c.background_frames = 5;
  c.background_span_frames = 100;
  EXPECT_EQ(BackgroundSampleFrames(c, 1000), (std::vector<long long>{0, 24, 49, 74, 99}));
  EXPECT_EQ(BackgroundSampleFrames(c, 3), (std::vector<long long>{0, 1, 2}));
  EXPECT_EQ(BackgroundSampleFrames(c, 0).size(), 5u);  // length unknown: over the span
}

// The vectorised difference mask gives what the scalar rule gives, near the clipping point
// and at every gain.
TEST(BackgroundDifference, VectorisedRunEqualsTheScalarRule) {
  cv::RNG rng(17);
  const int n = 1000 + 7;  // a tail after the 16-pixel blocks
  std::vector<std::uint8_t> f(3 * n), b(3 * n), limit(n), mask(n);
  for (int g128 : {64, 100, 128, 150, 200, 256}) {
    for (int i = 0; i < 3 * n; ++i) {
      b[static_cast<size_t>(i)] = static_cast<std::uint8_t>(rng.uniform(0, 4) == 0 ? rng.uniform(240, 256) : rng.uniform(0, 256));
      f[static_cast<size_t>(i)] = cv::saturate_cast<std::uint8_t>(b[static_cast<size_t>(i)] * g128 / 128.0 + rng.uniform(-40, 41));
    }
    for (int i = 0; i < n; ++i) limit[static_cast<size_t>(i)] = static_cast<std::uint8_t>(rng.uniform(1, 60));
    vision_detail::DifferenceMaskRun(f.data(), b.data(), limit.data(), mask.data(), n, g128);
    int set = 0;
    for (int i = 0; i < n; ++i) {
      const bool expected = vision_detail::BackgroundDifference(&f[3 * static_cast<size_t>(i)], &b[3 * static_cast<size_t>(i)], g128) >
                            limit[static_cast<size_t>(i)];
      ASSERT_EQ(mask[static_cast<size_t>(i)], expected ? 1 : 0) << "gain " << g128 << " pixel " << i;
      set += expected;
    }
    EXPECT_GT(set, n / 10);  // both outcomes occur
    EXPECT_LT(set, n - n / 10);
  }
  // Clipped background: any frame value from g x 250 to 255 is no difference.
  const std::uint8_t bright[3] = {255, 255, 255}, frame[3] = {240, 252, 255};
  EXPECT_LE(vision_detail::BackgroundDifference(frame, bright, 123), 0);
  EXPECT_GT(vision_detail::BackgroundDifference(frame, bright, 128), 0);  // 240 < 250 at gain 1
}

TEST(BackgroundDetector, FindsAWhiteBallThatColourAloneCannotAndIgnoresStaticClutter) {
  const cv::Mat scene = ClutteredScene();
  std::vector<Ball> truth;
  const std::vector<cv::Mat> frames = MovingBallFrames(scene, {230, 232, 235}, &truth);
  auto bg = MedianBackground(frames);
  ASSERT_TRUE(bg.ok());
  // Colour alone (any colour): the clutter and the white table lines compete with the ball.
  const DetectorOptions with_bg = AnyColourWithBackground();
  DetectorOptions any_colour = with_bg;
  any_colour.background_model = BackgroundModel::kNone;
  BallDetector colour_only(any_colour), subtracting(with_bg);
  subtracting.SetBackground(*bg);
  ASSERT_TRUE(subtracting.has_background());
  int colour_hits = 0, found = 0, clear = 0;
  double worst = 0;
  for (size_t i = 1; i + 1 < frames.size(); ++i) {  // the first and last touch the image edge
    // Over a white line the ball is (partly) invisible against its background: not asked.
    if (OverWhite(scene, truth[i])) continue;
    ++clear;
    const Detection a = colour_only.DetectFullFrame(frames[i]);
    colour_hits += a.found && std::hypot(a.u_px - truth[i].u_px, a.v_px - truth[i].v_px) < 1.0;
    const Detection d = subtracting.DetectFullFrame(frames[i]);
    if (!d.found) continue;
    ++found;
    worst = std::max(worst, std::hypot(d.u_px - truth[i].u_px, d.v_px - truth[i].v_px));
  }
  EXPECT_GE(clear, 15);
  EXPECT_LE(colour_hits, clear / 4);  // colour alone mostly finds something else
  EXPECT_EQ(found, clear);
  EXPECT_LE(worst, 0.25);
}

TEST(BackgroundDetector, ColourClutterOfTheBallsOwnColourIsNotTheBall) {
  const cv::Mat scene = ClutteredScene();
  std::vector<Ball> truth;
  const std::vector<cv::Mat> frames = MovingBallFrames(scene, {20, 110, 240}, &truth);
  DetectorOptions c;
  c.background_model = BackgroundModel::kMedian;
  BallDetector detector(c);
  detector.SetBackground(MedianBackground(frames).value());
  cv::RNG rng(9);
  // A ball-free frame: the static orange disc is background, so nothing is found.
  const cv::Mat empty = synthetic::Frame(scene, {}, 2.0, rng);
  EXPECT_FALSE(detector.DetectFullFrame(empty).found);
  BallDetector colour_only{DetectorOptions{}};
  EXPECT_TRUE(colour_only.DetectFullFrame(empty).found);  // the paper's method takes the clutter
  for (size_t i = 1; i + 1 < frames.size(); ++i) {
    const Detection d = detector.DetectFullFrame(frames[i]);
    ASSERT_TRUE(d.found) << i;
    EXPECT_LE(std::hypot(d.u_px - truth[i].u_px, d.v_px - truth[i].v_px), 0.2) << i;
  }
}

// The light changes after the background was learned (auto exposure, a cloud): frames 25 %
// brighter on one side and 15 % darker on the other still show the ball and nothing else.
TEST(BackgroundDetector, FollowsALightChangeAcrossTheImage) {
  const cv::Mat scene = ClutteredScene();
  std::vector<Ball> truth;
  const std::vector<cv::Mat> frames = MovingBallFrames(scene, {20, 110, 240}, &truth);
  const DetectorOptions c = AnyColourWithBackground();
  BallDetector detector(c);
  detector.SetBackground(MedianBackground(frames).value());
  auto relit = [](const cv::Mat& f) {
    cv::Mat out = f.clone();
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x) {
        const double g = 1.25 - 0.4 * x / out.cols;  // smooth, 1.25 .. 0.85
        cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
        for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(g * p[k]);
      }
    return out;
  };
  cv::RNG rng(4);
  const cv::Mat empty = relit(synthetic::Frame(scene, {}, 2.0, rng));
  EXPECT_FALSE(detector.DetectFullFrame(empty).found);
  int found = 0;
  for (size_t i = 1; i + 1 < frames.size(); ++i) {
    const Detection d = detector.DetectFullFrame(relit(frames[i]));
    if (!d.found) continue;
    ++found;
    EXPECT_LE(std::hypot(d.u_px - truth[i].u_px, d.v_px - truth[i].v_px), 0.3) << i;
  }
  EXPECT_EQ(found, static_cast<int>(frames.size()) - 2);
}

TEST(BackgroundDetector, TrackerUsesTheBackgroundAndAFrameOfAnotherSizeIsReported) {
  const cv::Mat scene = ClutteredScene();
  std::vector<Ball> truth;
  const std::vector<cv::Mat> frames = MovingBallFrames(scene, {230, 232, 235}, &truth);
  const DetectorOptions c = AnyColourWithBackground();
  BallTracker tracker(c);
  tracker.SetBackground(MedianBackground(frames).value());
  int windowed = 0, clear = 0;
  for (size_t i = 1; i + 1 < frames.size(); ++i) {
    const Detection d = tracker.Track(frames[i], 1000.0 * static_cast<double>(i) / 60.0);
    if (OverWhite(scene, truth[i])) continue;
    ++clear;
    ASSERT_TRUE(d.found) << i;
    windowed += !d.full_frame;
    EXPECT_LE(std::hypot(d.u_px - truth[i].u_px, d.v_px - truth[i].v_px), 0.25) << i;
  }
  EXPECT_GE(windowed, clear - 3);
  const cv::Mat other(256, 320, CV_8UC3, cv::Scalar::all(40));
  EXPECT_EQ(tracker.detector().DetectFullFrame(other).status, DetectStatus::kBackgroundMismatch);
  // Without a background a median config detects by colour alone.
  BallDetector no_background(c);
  EXPECT_FALSE(no_background.has_background());
  EXPECT_NE(no_background.DetectFullFrame(other).status, DetectStatus::kBackgroundMismatch);
}

}  // namespace
}  // namespace spinstrike
