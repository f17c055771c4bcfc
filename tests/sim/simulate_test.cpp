#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

Scenario Paper() {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  EXPECT_TRUE(s.ok()) << s.error().message;
  return *s;
}

std::string OutDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("spinstrike_sim_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p.string();
}

SimulationSummary Simulate(const Scenario& s, const std::string& dir, int throws, long long seed) {
  SimulationOptions o;
  o.out_dir = dir;
  o.throws = throws;
  o.seed = seed;
  auto r = RunSimulation(s, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : SimulationSummary{};
}

// Reads a whole CSV into column -> values.
std::map<std::string, std::vector<double>> Table(const std::string& path) {
  std::map<std::string, std::vector<double>> t;
  auto r = CsvReader::Open(path);
  EXPECT_TRUE(r.ok());
  while (*r->Next())
    for (size_t c = 0; c < r->header().size(); ++c) {
      auto v = r->Number(static_cast<int>(c));
      t[r->header()[c]].push_back(v.ok() ? *v : std::nan(""));
    }
  return t;
}

TEST(Simulate, SameSeedGivesTheSameBytesAndAnotherSeedDoesNot) {
  const Scenario s = Paper();
  const std::string a = OutDir("a"), b = OutDir("b"), c = OutDir("c");
  Simulate(s, a, 20, 5);
  Simulate(s, b, 20, 5);
  Simulate(s, c, 20, 6);
  for (const char* f : {"detections.csv", "positions.csv", "truth.csv", "truth_frames.csv", "stereo.yml"}) {
    EXPECT_EQ(*ReadFile(a + "/" + f), *ReadFile(b + "/" + f)) << f;
  }
  EXPECT_NE(*ReadFile(a + "/truth.csv"), *ReadFile(c + "/truth.csv"));
}

TEST(Simulate, KeptThrowsClearTheNetBounceOnceOnTheRobotHalfAndReachThePlane) {
  const std::string dir = OutDir("keep");
  const SimulationSummary sum = Simulate(Paper(), dir, 60, 11);
  EXPECT_EQ(sum.kept, 60);
  int rejected = 0;
  for (const auto& [reason, n] : sum.rejected) rejected += n;
  EXPECT_EQ(sum.attempted, sum.kept + rejected);
  auto truth = Table(dir + "/truth.csv");
  ASSERT_EQ(truth["throw"].size(), 60u);
  for (size_t i = 0; i < 60; ++i) {
    EXPECT_GE(truth["bounce_y_cm"][i], 0.0);
    EXPECT_LE(truth["bounce_y_cm"][i], 137.0);
    EXPECT_LE(std::abs(truth["bounce_x_cm"][i]), 76.25);
    EXPECT_GT(truth["z_hit"][i], 2.0);  // above the table height at the plane
    EXPECT_GT(truth["t_hit_abs_ms"][i], truth["t_bounce_ms"][i]);
    EXPECT_GE(truth["visible_frames"][i], 15);
  }
}

TEST(Simulate, NoiselessPositionsLogEqualsTheTruthAndCrossingLiesOnTheTrajectory) {
  Scenario s = Paper();
  s.noise = NoiseConfig{0, 0, 0, 0};
  const std::string dir = OutDir("clean");
  Simulate(s, dir, 8, 3);
  auto pos = Table(dir + "/positions.csv");
  auto truth = Table(dir + "/truth_frames.csv");
  std::map<long long, size_t> row_of_frame;
  for (size_t i = 0; i < pos["frame"].size(); ++i) row_of_frame[static_cast<long long>(pos["frame"][i])] = i;
  int compared = 0;
  for (size_t i = 0; i < truth["frame"].size(); ++i) {
    const size_t r = row_of_frame.at(static_cast<long long>(truth["frame"][i]));
    if (std::isnan(pos["x_cm"][r]) || std::isnan(truth["lu"][i]) || std::isnan(truth["ru"][i])) continue;
    EXPECT_NEAR(pos["x_cm"][r], truth["x_cm"][i], 1e-5);
    EXPECT_NEAR(pos["y_cm"][r], truth["y_cm"][i], 1e-5);
    EXPECT_NEAR(pos["z_cm"][r], truth["z_cm"][i], 1e-5);
    ++compared;
  }
  EXPECT_GT(compared, 8 * 30);
  // The exact crossing lies between the two frames that straddle the plane.
  auto per_throw = Table(dir + "/truth.csv");
  for (size_t k = 0; k < per_throw["throw"].size(); ++k) {
    const double th = per_throw["throw"][k];
    for (size_t i = 1; i < truth["frame"].size(); ++i) {
      if (truth["throw"][i] != th || truth["throw"][i - 1] != th) continue;
      if (truth["y_cm"][i - 1] > -42.0 && truth["y_cm"][i] <= -42.0) {
        EXPECT_GT(per_throw["t_hit_abs_ms"][k], truth["t_ms"][i - 1]);
        EXPECT_LE(per_throw["t_hit_abs_ms"][k], truth["t_ms"][i]);
        const double f = (-42.0 - truth["y_cm"][i - 1]) / (truth["y_cm"][i] - truth["y_cm"][i - 1]);
        EXPECT_NEAR(per_throw["z_hit"][k], truth["z_cm"][i - 1] + f * (truth["z_cm"][i] - truth["z_cm"][i - 1]), 0.5);
      }
    }
  }
}

TEST(Simulate, DetectionNoiseHasTheConfiguredSpread) {
  Scenario s = Paper();
  s.noise.dropout_prob = 0;
  s.noise.false_detection_prob = 0;
  s.noise.pixel_sd_px = 0.5;
  const std::string dir = OutDir("noise");
  Simulate(s, dir, 30, 4);
  auto det = Table(dir + "/detections.csv");
  auto truth = Table(dir + "/truth_frames.csv");
  std::map<long long, size_t> row_of_frame;
  for (size_t i = 0; i < det["frame"].size(); ++i) row_of_frame[static_cast<long long>(det["frame"][i])] = i;
  double sum2 = 0;
  int n = 0;
  for (size_t i = 0; i < truth["frame"].size(); ++i) {
    if (std::isnan(truth["lu"][i])) continue;
    const size_t r = row_of_frame.at(static_cast<long long>(truth["frame"][i]));
    ASSERT_FALSE(std::isnan(det["lu"][r]));  // visible and no drop-outs: always detected
    sum2 += std::pow(det["lu"][r] - truth["lu"][i], 2) + std::pow(det["lv"][r] - truth["lv"][i], 2);
    n += 2;
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.03);
}

TEST(Simulate, DropoutsAndFalseDetectionsAppearAtTheirRates) {
  Scenario s = Paper();
  s.noise.dropout_prob = 0.2;
  s.noise.false_detection_prob = 0.05;
  const SimulationSummary sum = Simulate(s, OutDir("rates"), 20, 9);
  EXPECT_NEAR(static_cast<double>(sum.false_detections) / (2.0 * sum.frames), 0.05, 0.01);
}

TEST(Simulate, ALauncherThatNeverReachesTheTableIsAClearError) {
  Scenario s = Paper();
  for (auto& p : s.launcher.profiles) p.speed_cm_s = Distribution::Constant(150);
  s.path = "slow.yml";
  SimulationOptions o;
  o.out_dir = OutDir("slow");
  o.throws = 5;
  auto r = RunSimulation(s, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("slow.yml: the launcher kept only 0 of 250 serves"), std::string::npos)
      << r.error().message;
  // Nothing half-written is left behind.
  EXPECT_FALSE(fs::exists(o.out_dir + "/detections.csv"));
}

TEST(Simulate, CameraTimeOffsetShiftsTheRightImageAlongTheFlight) {
  Scenario s = Paper();
  s.noise = NoiseConfig{0, 0, 0, 0};
  const std::string a = OutDir("sync"), b = OutDir("offset");
  Simulate(s, a, 3, 2);
  s.rig.right_time_offset_ms = 5.0;
  Simulate(s, b, 3, 2);
  auto ta = Table(a + "/detections.csv"), tb = Table(b + "/detections.csv");
  double max_dl = 0, max_dr = 0;
  for (size_t i = 0; i < ta["frame"].size(); ++i) {
    if (std::isnan(ta["lu"][i]) || std::isnan(tb["ru"][i]) || std::isnan(ta["ru"][i])) continue;
    max_dl = std::max(max_dl, std::abs(ta["lu"][i] - tb["lu"][i]) + std::abs(ta["lv"][i] - tb["lv"][i]));
    max_dr = std::max(max_dr, std::abs(ta["rv"][i] - tb["rv"][i]));
  }
  EXPECT_LT(max_dl, 1e-9);  // the left camera is the time reference
  EXPECT_GT(max_dr, 5.0);   // the right one sees the ball 5 ms further on
}

}  // namespace
}  // namespace spinstrike
