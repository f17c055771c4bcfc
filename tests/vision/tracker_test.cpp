#include <gtest/gtest.h>

#include <cmath>

#include "spinstrike/vision.hpp"
#include "synthetic_scene.hpp"

namespace spinstrike {
namespace {

using synthetic::Ball;

// A served ball in the image: moving left to right, falling under "gravity" in pixels,
// bouncing once at v = 400; blur = the motion during a 4 ms exposure of a 60 fps frame.
Ball BallAt(double t_ms) {
  const double t = t_ms / 1000.0;
  Ball b;
  b.u_px = 40.0 + 1100.0 * t;       // px/s
  double v = 120.0 + 50.0 * t + 0.5 * 1500.0 * t * t;
  const double vel = 50.0 + 1500.0 * t;
  double vel_v = vel;
  if (v > 400.0) {                  // mirror at the bounce
    v = 800.0 - v;
    vel_v = -vel;
  }
  b.v_px = v;
  b.radius_px = 6.0 + 2.0 * t;
  b.blur_du_px = 1100.0 * 0.004;
  b.blur_dv_px = vel_v * 0.004;
  return b;
}

TEST(BallTracker, FollowsAMovingBouncingBallThroughItsWindow) {
  BallTracker tracker;
  const cv::Mat background = synthetic::TableBackground({640, 512}, 31);
  cv::RNG rng(32);
  int found = 0, in_window = 0, frames = 0;
  double err_sum = 0;
  for (int i = 0; i < 30; ++i) {
    const double t_ms = i * 1000.0 / 60.0;
    const Ball b = BallAt(t_ms);
    if (b.u_px > 620) break;
    ++frames;
    const Detection d = tracker.Track(synthetic::Frame(background, {b}, 3.0, rng), t_ms);
    if (!d.found) continue;
    ++found;
    in_window += !d.full_frame;
    err_sum += std::hypot(d.u_px - b.u_px, d.v_px - b.v_px);
  }
  ASSERT_GT(frames, 20);
  EXPECT_EQ(found, frames);
  EXPECT_GE(in_window, frames - 2);  // only the first frame (and at most the bounce) needs the full frame
  EXPECT_LE(err_sum / found, 0.3);
}

TEST(BallTracker, LosesTheBallWhenItLeavesAndRecoversWhenItReEnters) {
  DetectorOptions config;
  config.max_missed_frames = 2;
  BallTracker tracker(config);
  const cv::Mat background = synthetic::TableBackground({640, 512}, 33);
  cv::RNG rng(34);
  auto ball = [](double x) {
    Ball b;
    b.u_px = x;
    b.v_px = 250.3;
    b.radius_px = 7;
    b.blur_du_px = 6;
    return b;
  };
  double t = 0;
  // Moving right by 25 px per frame, it leaves the 640-px frame.
  for (double x = 450; x < 760; x += 25, t += 16.7) {
    const std::vector<Ball> balls = x < 640 + 10 ? std::vector<Ball>{ball(x)} : std::vector<Ball>{};
    const Detection d = tracker.Track(synthetic::Frame(background, balls, 3.0, rng), t);
    if (x + 7 + 3 + 2 < 639) {
      EXPECT_TRUE(d.found) << x;
      EXPECT_NEAR(d.u_px, x, 0.3);
    } else {
      EXPECT_FALSE(d.found) << x;
    }
  }
  EXPECT_FALSE(tracker.tracking());  // lost after max_missed_frames misses
  // It comes back from the left: found by the full-frame search, then tracked again.
  const Detection again = tracker.Track(synthetic::Frame(background, {ball(100.6)}, 3.0, rng), t += 16.7);
  ASSERT_TRUE(again.found);
  EXPECT_TRUE(again.full_frame);
  EXPECT_NEAR(again.u_px, 100.6, 0.3);
  for (double x = 125.6; x < 300; x += 25) {
    const Detection d = tracker.Track(synthetic::Frame(background, {ball(x)}, 3.0, rng), t += 16.7);
    ASSERT_TRUE(d.found) << x;
    EXPECT_NEAR(d.u_px, x, 0.3);
  }
  EXPECT_TRUE(tracker.tracking());
}

TEST(BallTracker, StartsANewTrackWhenANewBallAppearsElsewhere) {
  BallTracker tracker;
  const cv::Mat background = synthetic::TableBackground({640, 512}, 35);
  cv::RNG rng(36);
  Ball b;
  b.radius_px = 6;
  for (int i = 0; i < 4; ++i) {
    b.u_px = 100.0 + 20 * i;
    b.v_px = 100.0 + 10 * i;
    ASSERT_TRUE(tracker.Track(synthetic::Frame(background, {b}, 3.0, rng), i * 16.7).found);
  }
  // The next serve: the old ball is gone, the new one is far from the prediction.
  b.u_px = 520.4;
  b.v_px = 400.8;
  const Detection d = tracker.Track(synthetic::Frame(background, {b}, 3.0, rng), 4 * 16.7);
  ASSERT_TRUE(d.found);
  EXPECT_TRUE(d.full_frame);
  EXPECT_NEAR(d.u_px, 520.4, 0.3);
  // The new track has one sample: the next prediction is centred on it, not extrapolated.
  const auto p = tracker.Predict(5 * 16.7);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->u_px, d.u_px, 1e-9);
}

TEST(BallTracker, IgnoresAnOrangeDistractorAwayFromTheBall) {
  BallTracker tracker;
  cv::Mat background = synthetic::TableBackground({640, 512}, 37);
  synthetic::DrawOrangePolygon(background, {{500, 60}, {540, 60}, {540, 100}, {500, 100}});  // a shirt
  cv::RNG rng(38);
  for (int i = 0; i < 12; ++i) {
    const double t_ms = i * 1000.0 / 60.0;
    const Ball b = BallAt(t_ms);
    const Detection d = tracker.Track(synthetic::Frame(background, {b}, 3.0, rng), t_ms);
    ASSERT_TRUE(d.found) << i;
    EXPECT_NEAR(d.u_px, b.u_px, 0.4) << i;
    EXPECT_NEAR(d.v_px, b.v_px, 0.4) << i;
  }
}

TEST(BallTracker, BadFramesDoNotCountAsMisses) {
  BallTracker tracker;
  const cv::Mat background = synthetic::TableBackground({640, 512}, 39);
  cv::RNG rng(40);
  Ball b;
  b.u_px = 200;
  b.v_px = 200;
  ASSERT_TRUE(tracker.Track(synthetic::Frame(background, {b}, 3.0, rng), 0).found);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(tracker.Track(cv::Mat(), 1.0 + i).status, DetectStatus::kEmptyImage);
  EXPECT_TRUE(tracker.tracking());
}

}  // namespace
}  // namespace spinstrike
