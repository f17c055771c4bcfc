// LoadParams: a complete folder loads; a folder with several problems lists all of them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/runtime_io.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

std::string ParamDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_runtime_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kConfigs + "paper-regressors.yml", dir / "regressors.yml");
  fs::copy_file(kConfigs + "fuzzy-default.yml", dir / "fuzzy.yml");
  fs::copy_file(kConfigs + "robot.yml", dir / "robot.yml");
  return dir.string();
}

void Replace(const std::string& path, const std::string& from, const std::string& to) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(path) << text;
}

TEST(LoadParams, AFolderOfTheShippedConfigsLoadsAndMakesAController) {
  const std::string dir = ParamDir("ok");
  auto set = LoadParams(dir, /*need_stereo=*/false);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_FALSE(set->has_stereo);
  EXPECT_DOUBLE_EQ(set->runtime.regressors.y_hp_cm, -42.0);
  EXPECT_TRUE(Controller::Create(set->runtime).ok());
  fs::remove_all(dir);
}

TEST(LoadParams, MissingStereoIsAnErrorWhenDetectionsNeedIt) {
  const std::string dir = ParamDir("nostereo");
  auto set = LoadParams(dir, /*need_stereo=*/true);
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.error().message.find("stereo.yml"), std::string::npos) << set.error().message;
  fs::remove_all(dir);
}

TEST(LoadParams, FilesFromDifferentRigsAreRejectedWithEveryProblemNamed) {
  const std::string dir = ParamDir("mismatch");
  Replace(dir + "/robot.yml", "hitting_plane_y_cm: -42", "hitting_plane_y_cm: -30");
  Replace(dir + "/regressors.yml", "feature_point: 11", "feature_point: 9");
  auto set = LoadParams(dir, false);
  ASSERT_FALSE(set.ok());
  const std::string& m = set.error().message;
  EXPECT_NE(m.find("hitting_plane_y_cm"), std::string::npos) << m;
  EXPECT_NE(m.find("feature_point"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(LoadParams, BrokenFilesAreAllListed) {
  const std::string dir = ParamDir("broken");
  Replace(dir + "/fuzzy.yml", "format: spinstrike-fuzzy", "format: spinstrike-fuzz");
  fs::remove(dir + "/robot.yml");
  auto set = LoadParams(dir, false);
  ASSERT_FALSE(set.ok());
  const std::string& m = set.error().message;
  EXPECT_NE(m.find("fuzzy.yml"), std::string::npos) << m;
  EXPECT_NE(m.find("robot.yml"), std::string::npos) << m;
  EXPECT_NE(m.find("2 problem(s)"), std::string::npos) << m;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
