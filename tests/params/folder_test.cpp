// LoadParamFolder: a complete folder loads; the required files must be there; an unknown
// file is an error; a folder with several problems lists all of them, each with its file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";
const std::set<ParamFileKind> kController = {ParamFileKind::kRegressors, ParamFileKind::kFuzzy,
                                             ParamFileKind::kRobot};

std::string ParamDir(const std::string& name, bool with_regressors = true) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_params_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (with_regressors) fs::copy_file(kConfigs + "paper-regressors.yml", dir / "regressors.yml");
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

TEST(ParamFolder, AFolderOfTheShippedConfigsLoadsAndMakesAController) {
  const std::string dir = ParamDir("ok");
  auto set = LoadParamFolder(dir, kController);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_FALSE(set->stereo.has_value());
  EXPECT_FALSE(set->Has(ParamFileKind::kStrike));
  EXPECT_EQ(set->files.size(), 3u);
  EXPECT_DOUBLE_EQ(set->runtime.regressors.y_hp_cm, -42.0);
  EXPECT_TRUE(Controller::Create(set->runtime).ok());
  fs::remove_all(dir);
}

TEST(ParamFolder, EveryKnownFileIsReadWhenPresentAndStrikeDefaultsOtherwise) {
  const std::string dir = ParamDir("all");
  fs::copy_file(kConfigs + "strike.yml", dir + "/strike.yml");
  fs::copy_file(kConfigs + "extract-dataset.yml", dir + "/extract.yml");
  Replace(dir + "/strike.yml", "radius_cm: 7.5", "radius_cm: 7.0");
  auto set = LoadParamFolder(dir, kController);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_TRUE(set->Has(ParamFileKind::kStrike));
  EXPECT_TRUE(set->Has(ParamFileKind::kExtract));
  EXPECT_EQ(set->files.size(), 5u);
  EXPECT_DOUBLE_EQ(set->strike.model.racket_radius_cm, 7.0);
  auto plain = LoadParamFolder(ParamDir("nostrike"), kController);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_DOUBLE_EQ(plain->strike.model.racket_radius_cm, StrikeParams{}.model.racket_radius_cm);
  fs::remove_all(dir);
}

TEST(ParamFolder, AFolderWithoutRegressorsLoadsWhenTheyAreNotRequired) {
  const std::string dir = ParamDir("noregs", /*with_regressors=*/false);
  auto set = LoadParamFolder(dir, {ParamFileKind::kFuzzy, ParamFileKind::kRobot});
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_FALSE(set->regressors.has_value());
  auto need = LoadParamFolder(dir, kController);
  ASSERT_FALSE(need.ok());
  EXPECT_NE(need.error().message.find(dir + "/regressors.yml: missing"), std::string::npos) << need.error().message;
  fs::remove_all(dir);
}

TEST(ParamFolder, MissingStereoIsAnErrorWhenDetectionsNeedIt) {
  const std::string dir = ParamDir("nostereo");
  std::set<ParamFileKind> need = kController;
  need.insert(ParamFileKind::kStereo);
  auto set = LoadParamFolder(dir, need);
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.error().message.find(dir + "/stereo.yml: missing"), std::string::npos) << set.error().message;
  fs::remove_all(dir);
}

TEST(ParamFolder, AMissingFolderIsAnErrorNamingIt) {
  auto none = LoadParamFolder("/nonexistent/no-such-folder", kController);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no-such-folder"), std::string::npos);
}

TEST(ParamFolder, AnUnknownParameterFileIsAnErrorNamingIt) {
  const std::string dir = ParamDir("typo");
  fs::copy_file(kConfigs + "strike.yml", dir + "/strikes.yml");
  auto p = LoadParamFolder(dir, kController);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find(dir + "/strikes.yml: unknown parameter file"), std::string::npos)
      << p.error().message;
  fs::remove_all(dir);
}

TEST(ParamFolder, ABadFileInsideIsReportedWithItsOwnNameAndKey) {
  const std::string dir = ParamDir("badrobot");
  Replace(dir + "/robot.yml", "l3_cm: 25", "l3_cm: .nan");
  auto p = LoadParamFolder(dir, kController);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find(dir + "/robot.yml"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("arm.l3_cm"), std::string::npos) << p.error().message;
  fs::remove_all(dir);
}

TEST(ParamFolder, FilesFromDifferentRigsAreRejectedWithEveryProblemNamed) {
  const std::string dir = ParamDir("mismatch");
  Replace(dir + "/robot.yml", "hitting_plane_y_cm: -42", "hitting_plane_y_cm: -30");
  Replace(dir + "/regressors.yml", "feature_point: 11", "feature_point: 9");
  auto set = LoadParamFolder(dir, kController);
  ASSERT_FALSE(set.ok());
  const std::string& m = set.error().message;
  EXPECT_NE(m.find("hitting_plane_y_cm"), std::string::npos) << m;
  EXPECT_NE(m.find("feature_point"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(ParamFolder, BrokenFilesAreAllListed) {
  const std::string dir = ParamDir("broken");
  Replace(dir + "/fuzzy.yml", "format: spinstrike-fuzzy", "format: spinstrike-fuzz");
  fs::remove(dir + "/robot.yml");
  auto set = LoadParamFolder(dir, kController);
  ASSERT_FALSE(set.ok());
  const std::string& m = set.error().message;
  EXPECT_NE(m.find("fuzzy.yml"), std::string::npos) << m;
  EXPECT_NE(m.find("robot.yml: missing"), std::string::npos) << m;
  EXPECT_NE(m.find("2 problem(s)"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(ParamFolder, TheListOfFilesIsTheOneTheDocsName) {
  std::vector<std::string> names;
  for (const ParamFileInfo& f : ParamFolderFiles()) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"stereo.yml", "regressors.yml", "fuzzy.yml", "robot.yml", "extract.yml",
                                             "strike.yml", "rig.yml", "practice.yml"}));
}

}  // namespace
}  // namespace spinstrike
