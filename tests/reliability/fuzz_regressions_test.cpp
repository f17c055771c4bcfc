// Every input a fuzzer found crashing (tests/fuzz/regressions/<corpus>/) goes through the
// same calls as its fuzz target, in the normal build: each must give an Error, not a crash,
// an exception or an out-of-memory. New files in those folders are picked up by themselves.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "spinstrike/calib.hpp"
#include "spinstrike/fit.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Inputs(const std::string& corpus) {
  std::vector<std::string> files;
  const fs::path dir = fs::path(SPINSTRIKE_SOURCE_DIR) / "tests/fuzz/regressions" / corpus;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) files.push_back(e.path().string());
  return files;
}

TEST(FuzzRegressions, ParameterFilesAreErrors) {
  const auto files = Inputs("params");
  EXPECT_GE(files.size(), 3u);
  for (const auto& f : files) {
    EXPECT_FALSE(LoadScenario(f).ok()) << f;
    auto s = LoadStereoCalibration(f);
    EXPECT_FALSE(s.ok()) << f;
    if (!s.ok()) {
      EXPECT_EQ(s.error().message.rfind(f, 0), 0u) << s.error().message;
    }
  }
}

TEST(FuzzRegressions, ModelFilesAreErrors) {
  for (const auto& f : Inputs("models")) {
    EXPECT_FALSE(LoadFuzzyParams(f).ok()) << f;
    EXPECT_FALSE(LoadRobotParams(f).ok()) << f;
    EXPECT_FALSE(LoadRegressors(f).ok()) << f;
  }
}

TEST(FuzzRegressions, ImageListsAreErrors) {
  for (const auto& f : Inputs("imagelist")) EXPECT_FALSE(calib::PairsFromList(f).ok()) << f;
}

}  // namespace
}  // namespace spinstrike
