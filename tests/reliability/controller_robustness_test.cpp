// The runtime controller under random and adversarial frame streams (docs/reliability.md):
// garbage values, NaN/inf, huge values, time reversals, duplicated timestamps, bursts of
// drop-outs, teleports and two throws interleaved frame by frame. Whatever comes in, it
// must not crash (ASan/UBSan run this binary), must not allocate (every operator new of
// the binary is counted) and must never emit a non-finite command. Real serves are mixed
// in so that planning, refinement and commit run on broken streams too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../common/allocation_counter.hpp"
#include "../common/shipped_params.hpp"
#include "../common/simple_stereo.hpp"
#include "spinstrike/fit.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/runtime.hpp"

namespace spinstrike {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RuntimeParams Params(bool refine, PredictorKind primary) { return test::ShippedRuntimeParams(primary, refine); }

// A serve of the physics model sampled at 60 fps from t0_ms (randomised launch).
std::vector<Frame> Serve(const RuntimeParams& params, double t0_ms, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallState s;
  s.p_m = {0.1 * u(rng), 2.6 + 0.1 * u(rng), 0.3 + 0.05 * u(rng)};
  s.v_mps = {-0.1 + 0.2 * u(rng), -6.0 + 0.5 * u(rng), 1.0 + 0.3 * u(rng)};
  s.w_radps = {(u(rng) > 0 ? 1 : -1) * (150.0 + 50 * u(rng)), 0, 0};
  std::vector<Frame> frames;
  for (int i = 0; i < 60; ++i) {
    const double t = t0_ms + i * 1000.0 / 60.0;
    Eigen::Vector3d p;
    if (!PositionsAt(params.regressors.physics, s, t0_ms, &t, 1, &p, BounceMode::kTable, 1.0)) break;
    if (p.y() < -120) break;
    frames.push_back({t, true, p.x(), p.y(), p.z()});
  }
  return frames;
}

double Garbage(std::mt19937_64& rng) {
  static const double kSpecial[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e30, -1e30, 0.0, -0.0,
                                    std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest(), 1e-300};
  std::uniform_int_distribution<int> pick(0, 3);
  std::uniform_int_distribution<size_t> special(0, sizeof(kSpecial) / sizeof(kSpecial[0]) - 1);
  std::uniform_real_distribution<double> wide(-1e4, 1e4);
  switch (pick(rng)) {
    case 0: return kSpecial[special(rng)];
    case 1: return wide(rng);
    case 2: return std::ldexp(wide(rng), std::uniform_int_distribution<int>(-1000, 1000)(rng));
    default: {  // any bit pattern
      const std::uint64_t bits = rng();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
  }
}

// One adversarial stream: serves (some interleaved in pairs) with every kind of damage.
std::vector<Frame> AdversarialStream(const RuntimeParams& params, std::mt19937_64& rng) {
  std::vector<Frame> out;
  std::uniform_real_distribution<double> p01(0.0, 1.0);
  double t = 1000.0 * p01(rng);
  for (int serve = 0; serve < 12; ++serve) {
    std::vector<Frame> a = Serve(params, t, rng);
    if (p01(rng) < 0.3) {  // a second ball launched 50..150 ms later, frames interleaved
      const std::vector<Frame> b = Serve(params, t + 50 + 100 * p01(rng), rng);
      std::vector<Frame> merged;
      for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
        if (i < a.size()) merged.push_back(a[i]);
        if (i < b.size()) merged.push_back(b[i]);
      }
      a = merged;
    }
    const double damage = p01(rng) * 0.4;  // share of damaged frames in this serve
    for (size_t i = 0; i < a.size(); ++i) {
      Frame f = a[i];
      if (p01(rng) < damage) {
        switch (std::uniform_int_distribution<int>(0, 8)(rng)) {
          case 0: f.x_cm = Garbage(rng); break;
          case 1: f.y_cm = Garbage(rng); f.z_cm = Garbage(rng); break;
          case 2: f.t_ms = Garbage(rng); break;
          case 3: f.t_ms -= 1000 * p01(rng); break;  // time reversal
          case 4: if (!out.empty()) f.t_ms = out.back().t_ms; break;  // duplicated timestamp
          case 5: {  // burst of drop-outs
            const int n = std::uniform_int_distribution<int>(1, 12)(rng);
            for (int k = 0; k < n && i < a.size(); ++k, ++i) out.push_back({a[i].t_ms, false, 0, 0, 0});
            continue;
          }
          case 6: f.x_cm += 300 * (p01(rng) - 0.5); f.z_cm += 100 * p01(rng); break;  // teleport
          case 7: f.valid = false; f.x_cm = Garbage(rng); break;  // invalid frame with junk
          default: out.push_back(f); break;  // a repeated frame
        }
      }
      out.push_back(f);
    }
    t = (a.empty() ? t : a.back().t_ms) + 200 + 800 * p01(rng);
  }
  return out;
}

// Pure garbage: any time, any value, any validity.
std::vector<Frame> GarbageStream(std::mt19937_64& rng, int n) {
  std::vector<Frame> out;
  std::uniform_real_distribution<double> p01(0.0, 1.0);
  double t = 0;
  for (int i = 0; i < n; ++i) {
    Frame f;
    t += p01(rng) < 0.8 ? 16.7 : Garbage(rng);
    f.t_ms = p01(rng) < 0.9 ? t : Garbage(rng);
    f.valid = p01(rng) < 0.8;
    f.x_cm = p01(rng) < 0.5 ? 100 * (p01(rng) - 0.5) : Garbage(rng);
    f.y_cm = p01(rng) < 0.5 ? 300 * p01(rng) : Garbage(rng);
    f.z_cm = p01(rng) < 0.5 ? 40 * p01(rng) : Garbage(rng);
    out.push_back(f);
  }
  return out;
}

bool Finite(const Prediction& p) {
  return !p.ok || (std::isfinite(p.x_hp_cm) && std::isfinite(p.z_hp_cm) && std::isfinite(p.t_h_ms));
}

// A command a robot would act on (ok) must be finite in every number it carries; nullptr
// when it is (no std::string: the checks run inside the allocation count).
const char* CheckCommand(const StrikeCommand& c) {
  if (!c.ok) return nullptr;
  const double values[] = {c.t11_ms,         c.spin_az_vy_per_s,     c.spin_score,         c.t_contact_ms,
                           c.t_latest_ms,    c.tilt_deg,             c.plan.x_hp_cm,       c.plan.z_hp_cm,
                           c.plan.t_h_ms,    c.plan.rail_x_cm,       c.plan.swing_radius_cm, c.plan.arm.theta2_deg,
                           c.plan.arm.theta3_deg, c.plan.arm.theta4_deg, c.plan.tilt_deg, c.plan.swing_start_ms};
  for (double v : values)
    if (!std::isfinite(v)) return "non-finite number in an ok command";
  if (!Finite(c.primary) || !Finite(c.refined) || !Finite(c.paper) || !Finite(c.physics) || !Finite(c.hybrid))
    return "non-finite prediction in an ok command";
  if (!c.primary.ok && !c.refined.ok) return "ok command without a prediction to aim at";
  return nullptr;
}

struct RunStats {
  long long frames = 0, planned = 0, refined = 0, committed = 0, ended = 0, allocations = 0;
  const char* problem = nullptr;  // the first problem seen
};

RunStats Feed(Controller& ctl, const std::vector<Frame>& frames) {
  RunStats s;
  const long long before = test::Allocations();
  for (const Frame& f : frames) {
    (void)ctl.Update(f);
    ++s.frames;
    const unsigned ev = ctl.events();
    s.planned += (ev & kEventPlanned) != 0;
    s.refined += (ev & kEventRefined) != 0;
    s.committed += (ev & kEventCommitted) != 0;
    s.ended += (ev & kEventThrowEnded) != 0;
    // (A command with ok = false is emitted too -- e.g. out of reach -- and not acted on.)
    if (ev & (kEventPlanned | kEventRefined | kEventCommitted))
      if (const char* p = CheckCommand(ctl.command()); p && !s.problem) s.problem = p;
    if (ev & kEventThrowEnded)
      if (const char* p = CheckCommand(ctl.last_throw()); p && !s.problem) s.problem = p;
    if (ctl.points() < 0 && !s.problem) s.problem = "negative point count";
  }
  ctl.Finish();
  if (const char* p = CheckCommand(ctl.last_throw()); p && !s.problem) s.problem = p;
  s.allocations = test::Allocations() - before;
  return s;
}

std::string Text(const char* problem) { return problem ? problem : ""; }

struct Config {
  bool refine;
  PredictorKind primary;
};

class ControllerRobustness : public ::testing::TestWithParam<Config> {};

TEST_P(ControllerRobustness, AdversarialStreamsNeverAllocateOrEmitNonFiniteCommands) {
  const RuntimeParams params = Params(GetParam().refine, GetParam().primary);
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  std::mt19937_64 rng(20261216);
  RunStats total;
  for (int stream = 0; stream < 8; ++stream) {  // 8 x 12 serves: ~30 s under ASan
    const std::vector<Frame> frames = AdversarialStream(params, rng);  // allocated before counting
    const RunStats s = Feed(**c, frames);
    EXPECT_EQ(Text(s.problem), "") << "stream " << stream;
    EXPECT_EQ(s.allocations, 0) << "stream " << stream;
    total.frames += s.frames, total.planned += s.planned, total.committed += s.committed, total.ended += s.ended;
  }
  // The streams are damaged, not hopeless: the controller still plans and commits throws
  // (so the checks above ran on real commands, not only on rejected frames).
  EXPECT_GT(total.planned, 40) << total.frames << " frames";
  EXPECT_GT(total.committed, 20);
  std::cout << "frames " << total.frames << ", planned " << total.planned << ", committed " << total.committed
            << ", throws ended " << total.ended << "\n";
}

TEST_P(ControllerRobustness, PureGarbageNeverAllocatesOrEmitsNonFiniteCommands) {
  const RuntimeParams params = Params(GetParam().refine, GetParam().primary);
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  std::mt19937_64 rng(7);
  for (int stream = 0; stream < 4; ++stream) {
    const std::vector<Frame> frames = GarbageStream(rng, 3000);
    const RunStats s = Feed(**c, frames);
    EXPECT_EQ(Text(s.problem), "") << "stream " << stream;
    EXPECT_EQ(s.allocations, 0) << "stream " << stream;
  }
}

// Time that leaps to the ends of the double range and back: the gap and deadline
// arithmetic must not overflow into commands or stuck states.
TEST_P(ControllerRobustness, ExtremeClocksAreHarmless) {
  const RuntimeParams params = Params(GetParam().refine, GetParam().primary);
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  std::mt19937_64 rng(3);
  std::vector<Frame> frames;
  for (double t0 : {0.0, -1e12, 1e15, 1.7e12, 1e300, -1e300}) {
    for (Frame f : Serve(params, 0.0, rng)) {
      f.t_ms += t0;  // shifted clocks: large offsets lose the ms resolution at 1e300
      frames.push_back(f);
    }
  }
  const RunStats s = Feed(**c, frames);
  EXPECT_EQ(Text(s.problem), "");
  EXPECT_EQ(s.allocations, 0);
  // A fresh controller on a sane clock still works after all that.
  const std::vector<Frame> ok = Serve(params, 5000.0, rng);
  const RunStats after = Feed(**c, ok);
  EXPECT_GE(after.planned, 1);
  EXPECT_EQ(Text(after.problem), "");
}

// Stereo pixel frames: two undistorted cameras 1 m apart behind the robot, looking down the
// table. Serves projected into both, with random garbage pairs (off the epipolar geometry,
// NaN, inf, huge, one camera missing) mixed in: nothing allocates, commands stay finite, and
// the serves are still planned.
TEST_P(ControllerRobustness, StereoPixelFramesNeverAllocate) {
  RuntimeParams params = Params(GetParam().refine, GetParam().primary);
  const StereoGeometry g = test::SimpleStereoGeometry();
  params.stereo = g;
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  auto project = [&g](const Eigen::Vector3d& w, bool right) { return test::ProjectSimple(g, w, right); };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<StereoFrame> frames;
  double t0 = 0;
  for (int serve = 0; serve < 12; ++serve, t0 += 2000.0) {
    for (const Frame& f : Serve(params, t0, rng)) {
      const Eigen::Vector3d w(f.x_cm, f.y_cm, f.z_cm);
      const Eigen::Vector2d l = project(w, false), r = project(w, true);
      StereoFrame s{f.t_ms, l.x() + noise(rng), l.y() + noise(rng), r.x() + noise(rng), r.y() + noise(rng)};
      const double d = u(rng);
      if (d < 0.05) s.right_v_px += 50 + 500 * u(rng);                         // a false detection
      else if (d < 0.08) s.left_u_px = std::numeric_limits<double>::quiet_NaN();  // one camera missed it
      else if (d < 0.10) s.right_u_px = (u(rng) < 0.5 ? 1 : -1) * kInf;
      else if (d < 0.12) s.left_v_px = 1e300;
      else if (d < 0.14) s = {f.t_ms, 1280 * u(rng), 1024 * u(rng), 1280 * u(rng), 1024 * u(rng)};
      frames.push_back(s);
    }
  }
  Controller& ctl = **c;
  long long planned = 0, rejected = 0;
  const char* problem = nullptr;
  const long long before = test::Allocations();
  for (const StereoFrame& s : frames) {
    rejected += ctl.UpdateStereo(s) == FrameStatus::kStereoRejected;
    if (ctl.events() & kEventPlanned) {
      ++planned;
      if (const char* p = CheckCommand(ctl.command()); p && !problem) problem = p;
    }
  }
  ctl.Finish();
  const long long allocations = test::Allocations() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(Text(problem), "");
  EXPECT_GE(planned, 8) << frames.size() << " frames";
  EXPECT_GT(rejected, 10);
  std::cout << "stereo frames " << frames.size() << ", planned " << planned << ", rejected pairs " << rejected << "\n";
}

INSTANTIATE_TEST_SUITE_P(Configs, ControllerRobustness,
                         ::testing::Values(Config{true, PredictorKind::kPaper}, Config{false, PredictorKind::kPaper},
                                           Config{true, PredictorKind::kPhysics}),
                         [](const ::testing::TestParamInfo<Config>& p) {
                           return std::string(p.param.refine ? "refine_" : "norefine_") +
                                  (p.param.primary == PredictorKind::kPaper ? "paper" : "physics");
                         });

}  // namespace
}  // namespace spinstrike
