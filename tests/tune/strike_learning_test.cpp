// tune-fuzzy --strikes as a library: verdicts drawn from known success windows (ground truth
// the learner cannot see) are learned back; the sets follow; exploration stays in budget;
// bad strike logs are one error naming file, line and column.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike_learning.hpp"

namespace spinstrike {
namespace {

const std::string kSource = SPINSTRIKE_SOURCE_DIR;

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_strike_learning_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// The set fit without restarts: for tests about the verdict model and the plan.
StrikeLearningOptions Quick() {
  StrikeLearningOptions o;
  o.sets.restarts = 0;
  return o;
}

FuzzyParams DefaultSets() { return *LoadFuzzyParams(kSource + "/configs/fuzzy-default.yml"); }
RobotParams Robot() { return *LoadRobotParams(kSource + "/configs/robot.yml"); }

// The hidden truth: each class's success window [centre - half, centre + half] over the
// controller's inputs (shapes like the simulator's: docs/strike.md), and a verdict noise.
struct World {
  double Centre(SpinClass c, double z, double s) const {
    return c == SpinClass::kTop ? 1.0 - 0.6 * (z - 30.0) - 8.0 * (s - 0.5) : 18.0 - 0.5 * (z - 22.0) + 10.0 * (s - 0.5);
  }
  double Half(SpinClass c) const { return c == SpinClass::kTop ? 3.4 : 10.0; }
  double noise_deg = 0.7;
  void Input(SpinClass c, Rng& rng, double* z, double* s) const {
    *z = c == SpinClass::kTop ? rng.Uniform(24, 36) : rng.Uniform(15, 28);
    *s = rng.Uniform(0.3, 0.7);
  }
  StrikeReason Verdict(SpinClass c, double z, double s, double tilt, Rng& rng) const {
    const double e = tilt + noise_deg * rng.Normal() - Centre(c, z, s);
    return e < -Half(c) ? StrikeReason::kNet : e > Half(c) ? StrikeReason::kLong : StrikeReason::kOk;
  }
};

// n strikes per class at tilts around the true centre (spread +-spread_deg for topspin, as
// much wider for backspin as its window), or, with
// at_start, at the start sets' own tilts.
std::vector<StrikeOutcome> Strikes(const World& w, int n, double spread_deg, std::uint64_t seed,
                                   const TiltController* at_start = nullptr) {
  Rng rng(seed);
  std::vector<StrikeOutcome> out;
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    for (int i = 0; i < n; ++i) {
      StrikeOutcome o;
      o.throw_id = static_cast<int>(out.size()) + 1;
      o.spin = c;
      w.Input(c, rng, &o.z_hp_cm, &o.spin_per_s);
      // The spread in units of the topspin window (3.4 deg): both edges seen in both classes.
      const double spread = spread_deg * w.Half(c) / w.Half(SpinClass::kTop);
      o.tilt_deg = at_start ? at_start->Evaluate(c, o.z_hp_cm, o.spin_per_s).tilt_deg
                            : w.Centre(c, o.z_hp_cm, o.spin_per_s) + rng.Uniform(-spread, spread);
      o.reason = w.Verdict(c, o.z_hp_cm, o.spin_per_s, o.tilt_deg, rng);
      if (i % 25 == 0) o.reason = StrikeReason::kMiss;  // says nothing about the tilt
      out.push_back(o);
    }
  }
  return out;
}

TEST(StrikeLearning, RecoversAKnownWindowFromVerdictsAlone) {
  const World w;
  const auto strikes = Strikes(w, 400, 9.0, 11);
  auto sum = TuneFromStrikes(DefaultSets(), strikes, Robot(), Quick());
  ASSERT_TRUE(sum.ok()) << sum.error().message;
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    const ClassLearning& L = c == SpinClass::kTop ? sum->top : sum->back;
    ASSERT_TRUE(L.learned);
    EXPECT_EQ(L.model.other, 16);  // the misses were left out
    Rng rng(99);
    double se = 0, sd = 0;
    const int n = 500;
    for (int i = 0; i < n; ++i) {
      double z, s;
      w.Input(c, rng, &z, &s);
      se += std::pow(L.model.Centre(z, s) - w.Centre(c, z, s), 2);
      sd += std::pow(L.model.CentreSd(z, s), 2);
    }
    // The centre within 15 % of the half window (0.5 deg for topspin); the model's own
    // uncertainty of the same size.
    EXPECT_LT(std::sqrt(se / n), 0.15 * w.Half(c)) << ToString(c);
    EXPECT_LT(std::sqrt(se / n), 3.0 * std::sqrt(sd / n)) << ToString(c) << ": error far beyond the stated sd";
    EXPECT_NEAR(L.model.half_width_deg, w.Half(c), 0.1 * w.Half(c) + 0.3) << ToString(c);
  }
}

TEST(StrikeLearning, TheTunedSetsLandInsideTheTrueWindows) {
  const World w;
  auto sum = TuneFromStrikes(DefaultSets(), Strikes(w, 300, 9.0, 12), Robot(), StrikeLearningOptions{});
  ASSERT_TRUE(sum.ok()) << sum.error().message;
  auto start = TiltController::Create(DefaultSets());
  auto tuned = TiltController::Create(sum->tuned);
  ASSERT_TRUE(tuned.ok());
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    Rng rng(7);
    int inside_start = 0, inside_tuned = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      double z, s;
      w.Input(c, rng, &z, &s);
      inside_start += std::abs(start->Evaluate(c, z, s).tilt_deg - w.Centre(c, z, s)) < w.Half(c);
      inside_tuned += std::abs(tuned->Evaluate(c, z, s).tilt_deg - w.Centre(c, z, s)) < w.Half(c);
    }
    EXPECT_GE(inside_tuned, 0.95 * n) << ToString(c) << " (start sets: " << inside_start << ")";
  }
  // The rules stay the paper's; the sets stay a valid, ordered partition.
  EXPECT_EQ(sum->tuned.top.rules, DefaultSets().top.rules);
  EXPECT_EQ(sum->tuned.back.rules, DefaultSets().back.rules);
  EXPECT_TRUE(sum->tuned.Validate().empty());
}

TEST(StrikeLearning, StrikesAllInTheNetTurnTheFaceOpenAndExploreFurther) {
  // The default sets close the topspin face far too much: every strike is net. The verdict
  // says which way to turn; with no window seen yet the model is unsure, so the next round
  // explores, and wider than the window.
  World w;
  auto start = TiltController::Create(DefaultSets());
  auto strikes = Strikes(w, 80, 0.0, 13, &*start);
  int net = 0, top = 0;
  for (const auto& s : strikes)
    if (s.spin == SpinClass::kTop) ++top, net += s.reason == StrikeReason::kNet;
  ASSERT_GE(net, top - 4) << "the setup: the default topspin sets strike into the net";
  auto sum = TuneFromStrikes(DefaultSets(), strikes, Robot(), Quick());
  ASSERT_TRUE(sum.ok()) << sum.error().message;
  auto tuned = TiltController::Create(sum->tuned);
  double moved = 0;
  for (const auto& s : strikes)
    if (s.spin == SpinClass::kTop) moved += tuned->Evaluate(s.spin, s.z_hp_cm, s.spin_per_s).tilt_deg - s.tilt_deg;
  EXPECT_GT(moved / top, 3.0) << "the face opens";
  EXPECT_FALSE(sum->practice.top_offsets_deg.empty());
  EXPECT_GT(sum->top.explore_deg, sum->top.model.half_width_deg);
}

TEST(StrikeLearning, ExplorationStaysWithinItsBudgetAndShrinksAsTheCentreGrowsSure) {
  const World w;
  StrikeLearningOptions opt = Quick();
  opt.explore_budget = 0.1;
  opt.explore_share_max = 0.4;
  auto few = TuneFromStrikes(DefaultSets(), Strikes(w, 40, 6.0, 14), Robot(), opt);
  auto many = TuneFromStrikes(DefaultSets(), Strikes(w, 1500, 6.0, 15), Robot(), opt);
  ASSERT_TRUE(few.ok()) << few.error().message;
  ASSERT_TRUE(many.ok()) << many.error().message;
  for (const StrikeLearningSummary* s : {&*few, &*many}) {
    for (const ClassLearning* L : {&s->top, &s->back}) {
      EXPECT_LE(L->explore_cost, opt.explore_budget + 1e-9);
      EXPECT_LE(L->explore_share, opt.explore_share_max + 1e-9);
    }
  }
  EXPECT_LT(many->top.centre_sd_deg, 0.5 * few->top.centre_sd_deg);
  EXPECT_LT(many->top.explore_share, few->top.explore_share + 1e-9);
}

TEST(StrikeLearning, AClassWithTooFewVerdictsKeepsItsSetsAndNoneIsAnError) {
  const World w;
  auto strikes = Strikes(w, 200, 8.0, 16);
  std::vector<StrikeOutcome> top_only;
  for (const auto& s : strikes)
    if (s.spin == SpinClass::kTop || top_only.size() < 205) top_only.push_back(s);  // 5 backspin strikes
  auto sum = TuneFromStrikes(DefaultSets(), top_only, Robot(), Quick());
  ASSERT_TRUE(sum.ok()) << sum.error().message;
  EXPECT_TRUE(sum->top.learned);
  EXPECT_FALSE(sum->back.learned);
  const FuzzyParams defaults = DefaultSets();
  for (int k = 0; k < kFuzzySets; ++k) {
    const MembershipSet &a = sum->tuned.back.spin_per_s.sets[static_cast<size_t>(k)],
                        &b = defaults.back.spin_per_s.sets[static_cast<size_t>(k)];
    EXPECT_NEAR(a.b, b.b, 0.02 * (b.d - b.a) + 1e-9) << "backspin spin set " << k << " barely moves (its prior only; the z_hp sets are shared)";
  }
  EXPECT_TRUE(sum->practice.back_offsets_deg.empty());

  std::vector<StrikeOutcome> misses(30);
  for (auto& m : misses) m.reason = StrikeReason::kMiss;
  auto none = TuneFromStrikes(DefaultSets(), misses, Robot(), StrikeLearningOptions{});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("topspin: 0 strikes with a verdict on the tilt"), std::string::npos)
      << none.error().message;
}

std::string WriteCsv(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(StrikesCsv, ReadsWhatTheRobotLoggedAndCountsWhatItCannotUse) {
  const std::string path = WriteCsv("ok.csv",
                                    "throw,spin,launch_deg,success,reason,z_hp,spin_per_s,tilt_deg,plan_spin\n"
                                    "1,top,11,1,ok,30.5,0.41,2.5,top\n"
                                    "2,top,11,0,net,29,-0.5,-10,back\n"     // the backspin controller struck
                                    "3,back,8,0,miss,,,,\n"                  // no plan
                                    "4,none,8,0,miss,20,0.1,3,none\n");     // class none
  std::vector<StrikeOutcome> strikes;
  StrikeLogSummary sum;
  ASSERT_TRUE(ReadStrikeOutcomes(path, &strikes, &sum).ok());
  ASSERT_EQ(strikes.size(), 2u);
  EXPECT_EQ(strikes[1].spin, SpinClass::kBack);
  EXPECT_EQ(strikes[1].spin_per_s, 0.5);
  EXPECT_EQ(strikes[1].reason, StrikeReason::kNet);
  EXPECT_EQ(sum.rows, 4);
  EXPECT_EQ(sum.unplanned, 1);
  EXPECT_EQ(sum.no_class, 1);
}

TEST(StrikesCsv, BadLogsAreOneErrorNamingFileLineAndColumn) {
  const std::string head = "throw,spin,success,reason,z_hp,spin_per_s,tilt_deg\n";
  struct Case {
    std::string text, expect;
  } cases[] = {
      {"throw,spin,success,reason,z_hp,tilt_deg\n1,top,1,ok,30,2\n", "spin_per_s"},
      {head + "1,top,1,smash,30,0.4,2\n", "line 2: column reason: unknown reason 'smash'"},
      {head + "1,top,1,net,30,0.4,2\n", "line 2: column success: 1 disagrees with reason 'net'"},
      {head + "1,top,2,net,30,0.4,2\n", "line 2: column success: expected 1 or 0"},
      {head + "1,top,0,net,30,,2\n", "line 2: column spin_per_s: empty while the row's other controller inputs are given"},
      {head + "1,top,0,net,30,0.4,inf\n", "line 2: column tilt_deg: expected a finite number"},
      {head + "1,sidespin,0,net,30,0.4,1\n", "line 2: column spin: unknown spin 'sidespin'"},
      {head + "1,top,0,net,thirty,0.4,1\n", "z_hp"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteCsv("bad" + std::to_string(i++) + ".csv", c.text);
    std::vector<StrikeOutcome> strikes;
    const Status st = ReadStrikeOutcomes(path, &strikes, nullptr);
    ASSERT_FALSE(st.ok()) << c.text;
    EXPECT_NE(st.error().message.find(path), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find(c.expect), std::string::npos) << st.error().message;
  }
  std::vector<StrikeOutcome> strikes;
  EXPECT_FALSE(ReadStrikeOutcomes(TempPath("missing.csv"), &strikes, nullptr).ok());
}

}  // namespace
}  // namespace spinstrike
