// The strike judge's cost: one JudgeStrike (contact root, impact, return flight to the
// landing) and one FindIdealTilt (grid + TOMS 748 over the tilt limits), on a kept
// topspin and a kept backspin serve of the paper scenario.
// Run: build/bench/bench_strike
#include <benchmark/benchmark.h>

#include "spinstrike/sim.hpp"
#include "spinstrike/strike.hpp"

namespace {

using namespace spinstrike;

struct Setup {
  Scenario scenario;
  RobotParams robot;
  StrikeModel model;
  SimulatedThrow th;
  bool ok = false;
};

Setup MakeSetup(SpinClass spin) {
  Setup s;
  auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  auto robot = LoadRobotParams(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/robot.yml");
  if (!sc || !robot) return s;
  s.scenario = *sc;
  s.robot = *robot;
  s.model.ball = sc->ball;
  s.model.table = sc->table;
  s.model.geometry = sc->geometry;
  Rng rng(7);
  for (int i = 0; i < 1000 && !s.ok; ++i) {
    s.th = LaunchThrow(s.scenario, rng, 1000.0 * i);
    s.ok = s.th.outcome == ServeOutcome::kKept && s.th.spin == spin;
  }
  return s;
}

void BM_JudgeStrike(benchmark::State& state) {
  const Setup s = MakeSetup(state.range(0) == 0 ? SpinClass::kTop : SpinClass::kBack);
  if (!s.ok) {
    state.SkipWithError("setup failed");
    return;
  }
  const double t_plane = SToMs(s.th.plane()->t_s), t_h = 400.0;
  const StrikePlan plan = PlanStrike(s.robot, MToCm(s.th.plane()->before.p_m.x()),
                                     MToCm(s.th.plane()->before.p_m.z()), t_h, state.range(0) == 0 ? -8.0 : 10.0);
  for (auto _ : state) {
    StrikeJudgement j = JudgeStrike(s.model, s.robot, plan, t_plane - t_h, s.th.path);
    benchmark::DoNotOptimize(j);
  }
  state.SetLabel(state.range(0) == 0 ? "topspin" : "backspin");
}
BENCHMARK(BM_JudgeStrike)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_FindIdealTilt(benchmark::State& state) {
  const Setup s = MakeSetup(state.range(0) == 0 ? SpinClass::kTop : SpinClass::kBack);
  if (!s.ok) {
    state.SkipWithError("setup failed");
    return;
  }
  const double t_plane = SToMs(s.th.plane()->t_s), t_h = 400.0;
  int judgements = 0;
  for (auto _ : state) {
    IdealTilt it = FindIdealTilt(s.model, s.robot, s.th.path, MToCm(s.th.plane()->before.p_m.x()),
                                 MToCm(s.th.plane()->before.p_m.z()), t_h, t_plane - t_h, IdealTiltOptions{});
    judgements = it.judgements;
    benchmark::DoNotOptimize(it);
  }
  state.counters["judgements"] = judgements;
  state.SetLabel(state.range(0) == 0 ? "topspin" : "backspin");
}
BENCHMARK(BM_FindIdealTilt)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// tune-fuzzy's ideal per training throw: the success window (1-deg grid over the Joint-5
// limits, the landing-target tilt, both edges bisected to 0.02 deg).
void BM_FindSuccessWindow(benchmark::State& state) {
  const Setup s = MakeSetup(state.range(0) == 0 ? SpinClass::kTop : SpinClass::kBack);
  if (!s.ok) {
    state.SkipWithError("setup failed");
    return;
  }
  const double t_plane = SToMs(s.th.plane()->t_s), t_h = 400.0;
  int judgements = 0;
  for (auto _ : state) {
    TiltWindow w = FindSuccessWindow(s.model, s.robot, s.th.path, MToCm(s.th.plane()->before.p_m.x()),
                                     MToCm(s.th.plane()->before.p_m.z()), t_h, t_plane - t_h, IdealTiltOptions{});
    judgements = w.judgements;
    benchmark::DoNotOptimize(w);
  }
  state.counters["judgements"] = judgements;
  state.SetLabel(state.range(0) == 0 ? "topspin" : "backspin");
}
BENCHMARK(BM_FindSuccessWindow)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
