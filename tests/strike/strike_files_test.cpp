// strike.yml and the --params folder: defaults, and every bad input a clear error.
#include <gtest/gtest.h>

#include <filesystem>

#include "spinstrike/io.hpp"
#include "test_util.hpp"

namespace spinstrike {
namespace {

const std::string kStrikeYml = test::kSource + "/configs/strike.yml";

std::string ParamsDir(const std::string& name, bool with_strike = true) {
  const std::string dir = test::TempPath(name);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(test::kSource + "/configs/fuzzy-default.yml", dir + "/fuzzy.yml",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(test::kSource + "/configs/robot.yml", dir + "/robot.yml",
                             std::filesystem::copy_options::overwrite_existing);
  if (with_strike)
    std::filesystem::copy_file(kStrikeYml, dir + "/strike.yml", std::filesystem::copy_options::overwrite_existing);
  return dir;
}

TEST(StrikeConfig, TheShippedFileHoldsTheBuiltInDefaults) {
  auto c = LoadStrikeConfig(kStrikeYml);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const StrikeConfig d;
  EXPECT_EQ(c->model.racket_radius_cm, d.model.racket_radius_cm);
  EXPECT_EQ(c->model.racket.restitution, d.model.racket.restitution);
  EXPECT_EQ(c->model.racket.friction, d.model.racket.friction);
  EXPECT_EQ(c->ideal.target_y_cm, d.ideal.target_y_cm);
  EXPECT_EQ(c->ideal.aim, d.ideal.aim);
  EXPECT_EQ(c->ideal.window_step_deg, d.ideal.window_step_deg);
  EXPECT_EQ(c->errors.z_sd_cm_top, d.errors.z_sd_cm_top);
  EXPECT_EQ(c->errors.t_sd_ms_back, d.errors.t_sd_ms_back);
}

TEST(StrikeConfig, ANanOrAnOutOfRangeValueIsAnErrorNamingFileAndKey) {
  std::string text = *ReadFile(kStrikeYml);
  text.replace(text.find("friction: 0.40"), 14, "friction: .nan");
  const std::string bad = test::WriteText(test::TempPath("nan-strike.yml"), text);
  auto c = LoadStrikeConfig(bad);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find(bad), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("racket.friction"), std::string::npos) << c.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("radius_cm: 7.5"), 14, "radius_cm: -1.");
  auto r = LoadStrikeConfig(test::WriteText(test::TempPath("neg-strike.yml"), text));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("racket.radius_cm"), std::string::npos) << r.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("\"window_centre\""), 15, "\"window_middle\"");
  auto a = LoadStrikeConfig(test::WriteText(test::TempPath("aim-strike.yml"), text));
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("ideal_tilt.aim"), std::string::npos) << a.error().message;
  EXPECT_NE(a.error().message.find("window_middle"), std::string::npos) << a.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("window_step_deg: 1"), 18, "window_step_deg: 0");
  auto w = LoadStrikeConfig(test::WriteText(test::TempPath("step-strike.yml"), text));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("ideal_tilt.window_step_deg"), std::string::npos) << w.error().message;

  text = *ReadFile(kStrikeYml);
  text.replace(text.find("racket:"), 7, "rackett:");
  auto u = LoadStrikeConfig(test::WriteText(test::TempPath("typo-strike.yml"), text));
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("rackett"), std::string::npos) << u.error().message;
}

TEST(ParamsFolder, LoadsFuzzyRobotAndOptionalStrike) {
  auto p = LoadParamsFolder(ParamsDir("params-ok"));
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->has_strike_file);
  EXPECT_EQ(p->files.size(), 3u);
  auto q = LoadParamsFolder(ParamsDir("params-nostrike", false));
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_FALSE(q->has_strike_file);
}

TEST(ParamsFolder, AMissingFolderOrFileIsAnErrorNamingIt) {
  auto none = LoadParamsFolder(test::TempPath("no-such-folder"));
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no-such-folder"), std::string::npos);
  const std::string dir = ParamsDir("params-nofuzzy");
  std::filesystem::remove(dir + "/fuzzy.yml");
  auto p = LoadParamsFolder(dir);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find(dir + "/fuzzy.yml: missing"), std::string::npos) << p.error().message;
}

TEST(ParamsFolder, AnUnknownParameterFileIsAnErrorNamingIt) {
  const std::string dir = ParamsDir("params-typo");
  std::filesystem::rename(dir + "/strike.yml", dir + "/strikes.yml");
  auto p = LoadParamsFolder(dir);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("unknown parameter file(s) strikes.yml"), std::string::npos) << p.error().message;
}

TEST(ParamsFolder, ABadFileInsideIsReportedWithItsOwnName) {
  const std::string dir = ParamsDir("params-badrobot");
  std::string text = *ReadFile(dir + "/robot.yml");
  text.replace(text.find("l3_cm: 25"), 9, "l3_cm: .nan");
  test::WriteText(dir + "/robot.yml", text);
  auto p = LoadParamsFolder(dir);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find(dir + "/robot.yml"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("arm.l3_cm"), std::string::npos) << p.error().message;
}

}  // namespace
}  // namespace spinstrike
