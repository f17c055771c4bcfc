// The one segmenter (spinstrike/features.hpp) of extract-dataset, the runtime controller and
// the closed loop: its rules on ballistic flights sampled at 60 fps with planted false
// detections, gaps, a new launch and the length limit.
#include <gtest/gtest.h>

#include <vector>

#include "spinstrike/features.hpp"

namespace spinstrike {
namespace {

constexpr double kG = 981.0;
constexpr double kPeriodMs = 1000.0 / 60.0;

// A serve from y = y0 toward -Y (no drag: the gate is wide enough), point i at t0 + i period.
WorldPoint Ball(double t0_ms, double y0_cm, int i) {
  const double t = i * kPeriodMs / 1000.0;
  return {t0_ms + i * kPeriodMs, 5.0 - 10.0 * t, y0_cm - 600.0 * t, 40.0 + 150.0 * t - 0.5 * kG * t * t};
}

struct Recorder {
  std::vector<std::vector<long long>> tracks;  // ids of every closed track
  std::vector<long long> active;
  int closed = 0, started = 0, rejected = 0;
  void Apply(const Segmenter::Step& st) {
    if (st.closed) {
      ++closed;
      EXPECT_EQ(st.closed_points, static_cast<int>(active.size()));
      tracks.push_back(active);
      active.clear();
    }
    if (st.started) {
      ++started;
      active.clear();
    }
    for (int k = 0; k < st.count; ++k) active.push_back(st.ids[k]);
    rejected += st.rejected;
  }
};

TEST(Segmenter, OneFlightIsOneTrackAndAFalseDetectionIsAnOutlier) {
  Segmenter seg(SegmentOptions{}, kG);
  Recorder r;
  long long id = 0;
  for (int i = 0; i < 30; ++i) {
    if (i == 12) {  // a false detection 50 cm off, between two frames
      WorldPoint f = Ball(0, 280, i);
      f.t_ms -= 0.5 * kPeriodMs;
      f.z_cm += 50;
      const Segmenter::Step st = seg.Add(f, true, 1000);
      EXPECT_TRUE(st.rejected);
      EXPECT_EQ(st.count, 0);
    }
    r.Apply(seg.Add(Ball(0, 280, i), true, id++));
    if (i >= 2) {
      EXPECT_TRUE(seg.active());
    }
  }
  r.Apply(seg.Finish());
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].size(), 30u);
  for (size_t k = 0; k < r.tracks[0].size(); ++k) EXPECT_EQ(r.tracks[0][k], static_cast<long long>(k));
  EXPECT_EQ(seg.outliers(), 1);
  EXPECT_EQ(seg.fragments(), 0);
  EXPECT_EQ(r.started, 1);
}

TEST(Segmenter, AGapEndsTheTrackAndAShortTrackIsAFragment) {
  Segmenter seg(SegmentOptions{}, kG);
  Recorder r;
  for (int i = 0; i < 20; ++i) r.Apply(seg.Add(Ball(0, 280, i), true, i));
  // Frames without a measurement: the time alone ends the track after max_gap_ms.
  r.Apply(seg.Add({20 * kPeriodMs + 50, 0, 0, 0}, false));
  EXPECT_EQ(r.closed, 0);
  r.Apply(seg.Add({20 * kPeriodMs + 120, 0, 0, 0}, false));
  EXPECT_EQ(r.closed, 1);
  EXPECT_FALSE(seg.active());
  for (int i = 0; i < 4; ++i) r.Apply(seg.Add(Ball(2000, 280, i), true, 100 + i));
  r.Apply(seg.Finish());
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].size(), 20u);
  EXPECT_EQ(r.tracks[1].size(), 4u);
  EXPECT_EQ(seg.fragments(), 1);
  EXPECT_EQ(seg.outliers(), 4);  // the fragment's points
}

TEST(Segmenter, ANewLaunchBehindTheActiveBallReplacesItsTrack) {
  Segmenter seg(SegmentOptions{}, kG);
  Recorder r;
  for (int i = 0; i < 25; ++i) r.Apply(seg.Add(Ball(0, 280, i), true, i));
  // The next serve appears at the launcher while the first ball would still be tracked.
  const double t0 = 25 * kPeriodMs;
  for (int i = 0; i < 3; ++i) r.Apply(seg.Add(Ball(t0, 290, i), true, 100 + i));
  EXPECT_EQ(r.closed, 1);
  EXPECT_EQ(r.started, 2);
  ASSERT_EQ(r.active.size(), 3u);
  EXPECT_EQ(r.active[0], 100);
  EXPECT_EQ(r.tracks[0].size(), 25u);
}

TEST(Segmenter, ATrackIsClosedAtMaxPoints) {
  SegmentOptions o;
  o.max_points = 10;
  Segmenter seg(o, kG);
  Recorder r;
  for (int i = 0; i < 16; ++i) r.Apply(seg.Add(Ball(0, 280, i), true, i));
  r.Apply(seg.Finish());
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].size(), 10u);
  EXPECT_EQ(r.tracks[1].size(), 6u);  // the rest starts a new track (three-point start)
  EXPECT_EQ(r.tracks[1][0], 10);
}

TEST(Segmenter, OptionsAreValidated) {
  EXPECT_TRUE(SegmentOptions{}.Validate().empty());
  SegmentOptions o;
  o.gate_cm = 0;
  EXPECT_EQ(o.Validate(), Violations{"gate_cm: expected > 0"});
  o = {};
  o.min_points = 2;
  o.max_points = 1;
  EXPECT_EQ(o.Validate(), (Violations{"min_points: expected >= 3", "max_points: expected >= min_points"}));
}

}  // namespace
}  // namespace spinstrike
