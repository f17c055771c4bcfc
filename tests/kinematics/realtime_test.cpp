// The runtime path allocates nothing: operator new is counted while the fuzzy controller
// and the strike planner run.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "spinstrike/fuzzy.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/params.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace spinstrike {
namespace {

TEST(RealTime, TiltInferenceStrikePlanAndRacketStateDoNotAllocate) {
  auto fuzzy = LoadFuzzyParams(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/fuzzy-default.yml");
  ASSERT_TRUE(fuzzy.ok()) << fuzzy.error().message;
  auto ctl = TiltController::Create(*fuzzy);
  ASSERT_TRUE(ctl.ok());
  auto robot = LoadRobotParams(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/robot.yml");
  ASSERT_TRUE(robot.ok()) << robot.error().message;
  double sink = 0.0;
  const long before = g_allocations.load();
  for (int i = 0; i < 200; ++i) {
    const double z = 8 + 0.2 * i, s = 0.1 + 0.004 * i;
    const TiltResult tilt = ctl->Evaluate(i % 2 ? SpinClass::kTop : SpinClass::kBack, z, s);
    const StrikePlan plan = PlanStrike(*robot, -30 + 0.3 * i, z, 150 + i, tilt.tilt_deg);
    const RacketState racket = RacketAt(*robot, plan, plan.t_h_ms);
    sink += tilt.tilt_deg + racket.centre_cm.sum() + racket.normal.sum();
  }
  EXPECT_GT(before, 0) << "the counter sees the loaders' allocations";
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace spinstrike
