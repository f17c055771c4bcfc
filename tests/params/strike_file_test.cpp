// strike.yml: the shipped file holds the defaults, and every bad input is a clear error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {
namespace test {

const std::string kSource = SPINSTRIKE_SOURCE_DIR;

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_strike_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace test

const std::string kStrikeYml = test::kSource + "/configs/strike.yml";

TEST(StrikeParams, TheShippedFileHoldsTheBuiltInDefaults) {
  auto c = LoadStrikeParams(kStrikeYml);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const StrikeParams d;
  EXPECT_EQ(c->model.racket_radius_cm, d.model.racket_radius_cm);
  EXPECT_EQ(c->model.racket.restitution, d.model.racket.restitution);
  EXPECT_EQ(c->model.racket.friction, d.model.racket.friction);
  EXPECT_EQ(c->ideal.target_y_cm, d.ideal.target_y_cm);
  EXPECT_EQ(c->ideal.aim, d.ideal.aim);
  EXPECT_EQ(c->ideal.window_step_deg, d.ideal.window_step_deg);
  EXPECT_EQ(c->errors.z_sd_cm_top, d.errors.z_sd_cm_top);
  EXPECT_EQ(c->errors.t_sd_ms_back, d.errors.t_sd_ms_back);
}

TEST(StrikeParams, ANanOrAnOutOfRangeValueIsAnErrorNamingFileAndKey) {
  std::string text = *ReadFile(kStrikeYml);
  text.replace(text.find("friction: 0.40"), 14, "friction: .nan");
  const std::string bad = test::WriteText(test::TempPath("nan-strike.yml"), text);
  auto c = LoadStrikeParams(bad);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find(bad), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("racket.friction"), std::string::npos) << c.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("radius_cm: 7.5"), 14, "radius_cm: -1.");
  auto r = LoadStrikeParams(test::WriteText(test::TempPath("neg-strike.yml"), text));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("racket.radius_cm"), std::string::npos) << r.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("\"window_centre\""), 15, "\"window_middle\"");
  auto a = LoadStrikeParams(test::WriteText(test::TempPath("aim-strike.yml"), text));
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("ideal_tilt.aim"), std::string::npos) << a.error().message;
  EXPECT_NE(a.error().message.find("window_middle"), std::string::npos) << a.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("window_step_deg: 1"), 18, "window_step_deg: 0");
  auto w = LoadStrikeParams(test::WriteText(test::TempPath("step-strike.yml"), text));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("ideal_tilt.window_step_deg"), std::string::npos) << w.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("racket:"), 7, "rackett:");
  auto u = LoadStrikeParams(test::WriteText(test::TempPath("typo-strike.yml"), text));
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("rackett"), std::string::npos) << u.error().message;
}

}  // namespace
}  // namespace spinstrike
