// Per-frame detection must not allocate after warm-up: global operator new is counted
// while a flag is set, on the calling thread only. (OpenCV's TBB workers that run a part of
// cvtColor for the first time set up their thread-local state, e.g. cv::theRNG(): three
// allocations once per worker thread, at a time that depends on the scheduler — they made
// this test fail about one run in ten on a loaded machine, and they are not per frame.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "spinstrike/vision.hpp"
#include "synthetic_scene.hpp"

namespace {
thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace spinstrike {
namespace {

// Tracks a throw, loses it, finds a new one; counts the allocations of every Track call.
void ExpectNoAllocationPerFrame(bool with_background) {
  const cv::Mat background = synthetic::TableBackground({1280, 1024}, 51);
  cv::RNG rng(52);
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> truth;
  for (int i = 0; i < 24; ++i) {
    synthetic::Ball b;
    b.u_px = 100 + 40.0 * i;
    b.v_px = 300 + 8.0 * i + 0.4 * i * i;
    b.radius_px = 6;
    b.blur_du_px = 10;
    frames.push_back(synthetic::Frame(background, {b}, 3.0, rng));
    truth.emplace_back(b.u_px, b.v_px);
  }
  frames.push_back(synthetic::Frame(background, {}, 3.0, rng));  // ball gone: full-frame searches
  frames.push_back(frames.back());
  frames.push_back(frames.back());
  frames.push_back(frames.back());
  frames.push_back(frames[0]);  // a new throw
  DetectorOptions config;
  if (with_background) config.background_model = BackgroundModel::kMedian;
  BallTracker tracker(config);
  if (with_background) tracker.SetBackground(MedianBackground(frames).value());  // the ball moves: the scene
  // Warm-up: one full-frame search of this image size.
  EXPECT_TRUE(tracker.detector().DetectFullFrame(frames[0]).found);
  g_allocations = 0;
  g_counting = true;
  int found = 0;
  for (size_t i = 0; i < frames.size(); ++i) found += tracker.Track(frames[i], 16.7 * static_cast<double>(i)).found;
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(found, 25);
}

TEST(BallTracker, AllocatesNothingPerFrameAfterWarmUp) { ExpectNoAllocationPerFrame(false); }
TEST(BallTracker, AllocatesNothingPerFrameAfterWarmUpWithTheBackgroundModel) { ExpectNoAllocationPerFrame(true); }

}  // namespace
}  // namespace spinstrike
