// The runtime's causal triangulation of free-running cameras (RigTriangulator, through
// TriangulateCausally) against synthetic truth the code does not see: three or two cameras
// at their own rates and phases, clock offsets known to the rig, pixel noise, strays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../common/allocation_counter.hpp"
#include "synthetic_rig.hpp"

namespace spinstrike {
namespace {

using test::FourFlights;
using test::LfgLikeRig;
using test::MakeLog;
using test::SyntheticCamera;
using test::SyntheticLog;

const std::vector<SyntheticCamera> kCams = {{170, 0.0, 0.0, 0.05}, {165, 1.7, -4.5, 0.05}, {175, 3.1, 2.0, 0.05}};

// The rig with the true clock offsets (the fit's estimate, extract-dataset --rig-out).
RigGeometry RigWithOffsets(int n) {
  RigGeometry rig = LfgLikeRig(n);
  for (int c = 0; c < n; ++c) rig.cameras[static_cast<size_t>(c)].time_offset_ms = kCams[static_cast<size_t>(c)].offset_ms;
  return rig;
}

// The truth at a point's time (the flight covering it), or NaN.
Eigen::Vector3d Truth(const SyntheticLog& log, double t_ms) {
  for (const test::SyntheticFlight& f : log.flights)
    if (t_ms >= f.t_ms.front() && t_ms <= f.t_ms.back()) return f.Position(t_ms);
  return Eigen::Vector3d::Constant(NAN);
}

struct Errors {
  std::vector<double> cm;
  double Quantile(double q) const {
    std::vector<double> v = cm;
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
  }
};

Errors Compare(const SyntheticLog& log, const CausalTriangulation& c) {
  Errors e;
  for (const RigPoint& p : c.points)
    if (p.ok) e.cm.push_back((p.world_cm - Truth(log, p.t_ms)).norm());
  return e;
}

TEST(CausalTriangulation, ThreeFreeRunningCamerasGiveTheFlightWithinAFewMillimetres) {
  const RigGeometry rig = RigWithOffsets(3);
  const SyntheticLog log = MakeLog(rig, kCams, FourFlights(), 0.3, 25);
  auto c = TriangulateCausally(log.log, rig, {});
  ASSERT_TRUE(c.ok()) << c.error().message;
  const Errors e = Compare(log, *c);
  ASSERT_GT(e.cm.size(), 150u);
  std::printf("three cameras: %zu points, error median %.3f p90 %.3f max %.3f cm; %s\n", e.cm.size(), e.Quantile(0.5),
              e.Quantile(0.9), e.Quantile(1.0), c->BriefReport().c_str());
  EXPECT_LT(e.Quantile(0.5), 0.3);
  EXPECT_LT(e.Quantile(0.9), 0.6);
  EXPECT_LT(e.Quantile(1.0), 3.0) << "a stray was taken for the ball";
  // Points on one grid: 60 per second from the first detection.
  const double step = 1000.0 / 60.0;
  for (size_t i = 1; i < c->points.size(); ++i) {
    const double k = (c->points[i].t_ms - c->points[0].t_ms) / step;
    EXPECT_NEAR(k, std::round(k), 1e-6) << "point " << i;
  }
}

TEST(CausalTriangulation, EveryPairOfCamerasWorksAlone) {
  const RigGeometry rig = RigWithOffsets(3);
  const SyntheticLog log = MakeLog(rig, kCams, FourFlights(), 0.3, 10);
  for (std::vector<int> pair : {std::vector<int>{0, 1}, {0, 2}, {1, 2}}) {
    auto c = TriangulateCausally(log.log, rig, {}, pair);
    ASSERT_TRUE(c.ok()) << c.error().message;
    const Errors e = Compare(log, *c);
    std::printf("cameras %d+%d: %zu points, error median %.3f p90 %.3f cm\n", pair[0], pair[1], e.cm.size(),
                e.Quantile(0.5), e.Quantile(0.9));
    EXPECT_GT(e.cm.size(), 100u);
    EXPECT_LT(e.Quantile(0.5), 0.6);
  }
}

TEST(CausalTriangulation, WithoutTheClockOffsetsThePointsAreWorse) {
  const RigGeometry rig = RigWithOffsets(3);
  const SyntheticLog log = MakeLog(rig, kCams, FourFlights(), 0.3, 0);
  auto good = TriangulateCausally(log.log, rig, {});
  auto bad = TriangulateCausally(log.log, LfgLikeRig(3), {});
  ASSERT_TRUE(good.ok() && bad.ok());
  EXPECT_GT(Compare(log, *bad).Quantile(0.5), 3 * Compare(log, *good).Quantile(0.5));
}

TEST(CausalTriangulation, APointIsDecidedAtMostMaxWaitAfterItsTimeAndAddsDoNotAllocate) {
  const RigGeometry rig = RigWithOffsets(3);
  const SyntheticLog log = MakeLog(rig, kCams, FourFlights(), 0.3, 5);
  RigTriangulationOptions o;
  auto t = RigTriangulator::Create(rig, o);
  ASSERT_TRUE(t.ok());
  double worst_wait = 0, previous = -1e9;
  long long points = 0;
  const long long before = test::Allocations();
  for (const CameraDetection& d : log.log.detections) {
    ASSERT_EQ(t->Add(d.camera, d.t_ms, d.u, d.v), RigAddStatus::kStored);
    const double now = d.t_ms + rig.cameras[static_cast<size_t>(d.camera)].time_offset_ms;
    for (int k = 0; k < t->count(); ++k) {
      // Decided no later than the first detection max_wait_ms after it: the one before this
      // came too early (when every camera lost the ball, the next detection decides).
      const double T = t->points()[k].t_ms;
      EXPECT_LT(previous, T + o.max_wait_ms) << "grid time " << T << " was due at the detection before";
      if (now - previous <= 1000.0 / 160) worst_wait = std::max(worst_wait, now - T);  // detections flowing
      ++points;
    }
    previous = std::max(previous, now);
  }
  t->Flush();
  EXPECT_EQ(test::Allocations(), before);
  EXPECT_GT(points, 150);
  EXPECT_LT(worst_wait, o.max_wait_ms + 1000.0 / 160);  // at most one frame later
  std::printf("latency: at most %.2f ms after the point's time\n", worst_wait);
}

TEST(CausalTriangulation, BadDetectionsAreIgnoredAndCounted) {
  const RigGeometry rig = RigWithOffsets(2);
  auto t = RigTriangulator::Create(rig, {});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->Add(2, 10, 100, 100), RigAddStatus::kUnknownCamera);
  EXPECT_EQ(t->Add(-1, 10, 100, 100), RigAddStatus::kUnknownCamera);
  EXPECT_EQ(t->Add(0, NAN, 100, 100), RigAddStatus::kNotFinite);
  EXPECT_EQ(t->Add(0, 10, INFINITY, 100), RigAddStatus::kNotFinite);
  EXPECT_EQ(t->Add(0, 10, 100, 100), RigAddStatus::kStored);
  EXPECT_EQ(t->Add(0, 9, 100, 100), RigAddStatus::kTimeBackwards);
  for (int k = 1; k < RigTriangulator::kCandidates; ++k) EXPECT_EQ(t->Add(0, 10, 100 + k, 100), RigAddStatus::kStored);
  EXPECT_EQ(t->Add(0, 10, 200, 100), RigAddStatus::kCandidateDropped);
}

TEST(CausalTriangulation, CreateRefusesWhatItCannotDoInBoundedWork) {
  RigTriangulationOptions fine;
  fine.point_rate_hz = 2000;
  auto a = RigTriangulator::Create(LfgLikeRig(3), fine);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("point_rate_hz"), std::string::npos) << a.error().message;
  RigTriangulationOptions bad;
  bad.gate_px = NAN;
  auto b = RigTriangulator::Create(LfgLikeRig(3), bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("gate_px"), std::string::npos) << b.error().message;
  RigGeometry many;
  for (int k = 0; k < 9; ++k) {
    RigCamera c = LfgLikeRig(1).cameras[0];
    c.name = "c" + std::to_string(k);
    many.cameras.push_back(c);
  }
  auto m = RigTriangulator::Create(many, {});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("at most 8"), std::string::npos) << m.error().message;
  auto one = RigTriangulator::Create(LfgLikeRig(1), {});
  EXPECT_FALSE(one.ok());
}

}  // namespace
}  // namespace spinstrike
