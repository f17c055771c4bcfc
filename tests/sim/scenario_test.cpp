#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

const std::string kPaper = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml";

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Writes the paper scenario with one textual substitution and returns the load result.
Result<Scenario> LoadEdited(const std::string& from, const std::string& to) {
  std::string text = Slurp(kPaper);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const auto path = std::filesystem::temp_directory_path() / ("scenario_" + std::to_string(::getpid()) + ".yml");
  EXPECT_TRUE(WriteFileAtomically(path.string(), text).ok());
  return LoadScenario(path.string());
}

TEST(Scenario, PaperDefaultLoadsWithThePaperElevations) {
  auto s = LoadScenario(kPaper);
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->launcher.profiles.size(), 2u);
  EXPECT_EQ(s->launcher.profiles[0].spin, SpinClass::kTop);
  EXPECT_EQ(s->launcher.profiles[0].elevation_deg.values, (std::vector<double>{11, 14.2, 17.4}));
  EXPECT_EQ(s->launcher.profiles[1].elevation_deg.values, (std::vector<double>{8, 9.6, 11.2}));
  EXPECT_EQ(s->rig.image_width, 1280);
  EXPECT_EQ(s->rig.fps, 60.0);
  EXPECT_LE(s->step_ms, 1.0);
}

TEST(Scenario, GyroJitterHasItsOwnKeyAndDefaultsToTheSidespinJitter) {
  auto s = LoadScenario(kPaper);
  ASSERT_TRUE(s.ok()) << s.error().message;
  // The paper scenario's measured values (docs/simulator.md): top 5 / 2.5 deg, back 2.5 / 1 deg.
  EXPECT_EQ(s->launcher.profiles[0].spin_axis_jitter_deg.sd, 5.0);
  EXPECT_EQ(s->launcher.profiles[0].spin_gyro_jitter_deg.sd, 2.5);
  EXPECT_EQ(s->launcher.profiles[1].spin_gyro_jitter_deg.sd, 1.0);
  auto no_key = LoadEdited("      spin_gyro_jitter_deg: { dist: normal, mean: 0, sd: 2.5 }\n", "");
  ASSERT_TRUE(no_key.ok()) << no_key.error().message;
  EXPECT_EQ(no_key->launcher.profiles[0].spin_gyro_jitter_deg.sd, 5.0);
  auto bad = LoadEdited("spin_gyro_jitter_deg: { dist: normal, mean: 0, sd: 2.5 }",
                        "spin_gyro_jitter_deg: { dist: uniform, min: -100, max: 0 }");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("profiles[0].spin_gyro_jitter_deg"), std::string::npos) << bad.error().message;
}

TEST(Scenario, UnknownKeyIsNamedWithItsPath) {
  auto s = LoadEdited("  restitution: 0.9", "  restitution: 0.9\n  restitutoin: 0.8");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("table.restitutoin: unknown key"), std::string::npos) << s.error().message;
}

TEST(Scenario, NegativeSpeedIsRejected) {
  auto s = LoadEdited("speed_cm_s: { dist: normal, mean: 720, sd: 25 }", "speed_cm_s: -300");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("launcher.profiles[0].speed_cm_s: expected positive speeds"), std::string::npos)
      << s.error().message;
}

TEST(Scenario, EmptyDistributionIsRejected) {
  auto s = LoadEdited("values: [ 11, 14.2, 17.4 ]", "values: [ ]");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("launcher.profiles[0].elevation_deg.values: empty distribution"),
            std::string::npos)
      << s.error().message;
}

TEST(Scenario, StepAboveOneMillisecondIsRejected) {
  auto s = LoadEdited("step_ms: 0.5", "step_ms: 2");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("integrator.step_ms: expected 0 < step <= 1 ms"), std::string::npos);
}

TEST(Scenario, WrongFormatAndTextForANumberAreNamed) {
  auto a = LoadEdited("format: spinstrike-scenario", "format: spinstrike-fuzzy");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("key 'format'"), std::string::npos);
  auto b = LoadEdited("k_drag_per_m: 0.14", "k_drag_per_m: fast");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("ball.k_drag_per_m: expected a number"), std::string::npos) << b.error().message;
}

// Ball-to-ball variation: every throw draws its own constants around the scenario's with the
// configured sd's; without the section every throw flies with the scenario's own.
TEST(Scenario, BallToBallDrawsEachThrowsConstantsWithTheConfiguredSpread) {
  auto fixed = LoadScenario(kPaper);
  ASSERT_TRUE(fixed.ok()) << fixed.error().message;
  EXPECT_FALSE(fixed->ball_to_ball.any());
  auto varied = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario-varied.yml");
  ASSERT_TRUE(varied.ok()) << varied.error().message;
  const BallToBall& b = varied->ball_to_ball;
  ASSERT_TRUE(b.any());
  Rng rng_fixed(3), rng_varied(3);
  const int n = 400;
  std::vector<double> kd, km, e, mu;
  for (int i = 0; i < n; ++i) {
    const SimulatedThrow f = LaunchThrow(*fixed, rng_fixed, 0.0);
    EXPECT_EQ(f.ball.k_drag_per_m, fixed->ball.k_drag_per_m);
    EXPECT_EQ(f.table.restitution, fixed->table.restitution);
    const SimulatedThrow v = LaunchThrow(*varied, rng_varied, 0.0);
    kd.push_back(v.ball.k_drag_per_m);
    km.push_back(v.ball.k_magnus_per_rad);
    e.push_back(v.table.restitution);
    mu.push_back(v.table.friction);
  }
  auto mean_sd = [](const std::vector<double>& x) {
    double m = 0, q = 0;
    for (double v : x) m += v / static_cast<double>(x.size());
    for (double v : x) q += (v - m) * (v - m) / static_cast<double>(x.size() - 1);
    return std::pair<double, double>{m, std::sqrt(q)};
  };
  const struct {
    const std::vector<double>* x;
    double mean, sd;
  } expect[] = {{&kd, varied->ball.k_drag_per_m, b.k_drag_sd_per_m},
                {&km, varied->ball.k_magnus_per_rad, b.k_magnus_sd_per_rad},
                {&e, varied->table.restitution, b.restitution_sd},
                {&mu, varied->table.friction, b.friction_sd}};
  for (const auto& c : expect) {
    const auto [m, sd] = mean_sd(*c.x);
    EXPECT_NEAR(m, c.mean, 4 * c.sd / std::sqrt(n));
    EXPECT_NEAR(sd, c.sd, 0.15 * c.sd);  // e's draws are cut at 1.0: a little less
  }
  for (double v : e) EXPECT_LE(v, 1.0);
}

TEST(Scenario, BallToBallAndServeValuesAreChecked) {
  auto a = LoadEdited("table:\n", "ball_to_ball:\n  k_drag_sd_per_m: -0.01\ntable:\n");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("ball_to_ball.k_drag_sd_per_m: expected 0 <= sd < 1"), std::string::npos)
      << a.error().message;
  auto b = LoadEdited("table:\n", "ball_to_ball:\n  restitution_sd: 0.02\n  restitutoin_sd: 1\ntable:\n");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("ball_to_ball.restitutoin_sd: unknown key"), std::string::npos) << b.error().message;
  auto c = LoadEdited("throws: 300", "throws: 300\nserve: 2");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("serve: expected 0"), std::string::npos) << c.error().message;
}

// Serve mode: every kept ball bounces first on the launcher's half, then only on the robot's.
TEST(Scenario, ServeModeKeepsBallsThatBounceOnTheLaunchersHalfFirst) {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/serve-scenario.yml");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_TRUE(s->serve);
  Rng rng(11);
  int kept = 0, twice_on_robot_half = 0;
  for (int i = 0; i < 300; ++i) {
    const SimulatedThrow t = LaunchThrow(*s, rng, 0.0);
    if (t.outcome != ServeOutcome::kKept) continue;
    ++kept;
    std::vector<double> y;
    for (const FlightEvent& e : t.path.events())
      if (e.type == FlightEventType::kTableBounce && e.t_s < t.plane()->t_s) y.push_back(e.before.p_m.y());
    ASSERT_GE(y.size(), 2u);
    EXPECT_GT(y[0], s->geometry.net_y_m);
    for (size_t k = 1; k < y.size(); ++k) EXPECT_LT(y[k], s->geometry.net_y_m);
    twice_on_robot_half += y.size() > 2;
  }
  std::printf("serve mode: %d of 300 kept, %d bounce more than once on the robot's half\n", kept, twice_on_robot_half);
  EXPECT_GT(kept, 150);
  // The same launch in the normal mode is not a kept throw (its first bounce is short).
  Scenario normal = *s;
  normal.serve = false;
  Rng rng2(11);
  int normal_kept = 0;
  for (int i = 0; i < 300; ++i) normal_kept += LaunchThrow(normal, rng2, 0.0).outcome == ServeOutcome::kKept;
  EXPECT_EQ(normal_kept, 0);
}

TEST(Distribution, SamplesStayInsideTheirBoundsAndChoiceOnlyGivesItsValues) {
  Rng rng(7);
  Distribution n;
  n.kind = Distribution::Kind::kNormal;
  n.value = 40;
  n.sd = 10;
  n.min = 30;
  n.max = 45;
  Distribution c;
  c.kind = Distribution::Kind::kChoice;
  c.values = {8, 9.6, 11.2};
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const double v = n.Sample(rng);
    ASSERT_GE(v, 30);
    ASSERT_LE(v, 45);
    const double k = c.Sample(rng);
    counts[k == 8 ? 0 : k == 9.6 ? 1 : 2]++;
  }
  for (int k : counts) EXPECT_GT(k, 900);
}

TEST(Rng, NormalHasUnitVarianceAndIsReproducible) {
  Rng a(42), b(42);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.Normal();
    ASSERT_EQ(x, b.Normal());
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

}  // namespace
}  // namespace spinstrike
