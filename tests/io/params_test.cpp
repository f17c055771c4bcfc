#include <gtest/gtest.h>

#include <filesystem>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_params_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(ParamFile, RejectsWrongFormatUnknownVersionAndNonYaml) {
  const std::string a = TempPath("a.yml");
  ASSERT_TRUE(WriteParamFile(a, "spinstrike-fuzzy", 1, [](cv::FileStorage&) {}).ok());
  EXPECT_EQ(OpenParamFile(a, "spinstrike-stereo", {1}).error().message,
            a + ": key 'format': expected 'spinstrike-stereo', got 'spinstrike-fuzzy'");
  const std::string b = TempPath("b.yml");
  ASSERT_TRUE(WriteParamFile(b, "spinstrike-stereo", 7, [](cv::FileStorage&) {}).ok());
  EXPECT_EQ(OpenParamFile(b, "spinstrike-stereo", {1}).error().message,
            b + ": key 'version': unsupported version 7 (this build reads 1)");
  const std::string c = TempPath("c.yml");
  ASSERT_TRUE(WriteFileAtomically(c, "\x89PNG\r\n\x1a\n binary junk [[[ {{{").ok());
  auto bad = OpenParamFile(c, "spinstrike-stereo", {1});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind(c + ": ", 0), 0u) << bad.error().message;
  EXPECT_EQ(OpenParamFile(TempPath("none.yml"), "x", {1}).error().message, TempPath("none.yml") + ": file not found");
}

TEST(ParamFile, AcceptsPlainYamlWithoutTheOpenCvDirective) {
  const std::string p = TempPath("plain.yml");
  ASSERT_TRUE(WriteFileAtomically(p, "format: spinstrike-scenario\nversion: 1\nseed: 3\n").ok());
  auto pf = OpenParamFile(p, "spinstrike-scenario", {1});
  ASSERT_TRUE(pf.ok()) << pf.error().message;
  EXPECT_EQ(static_cast<int>(pf->fs["seed"]), 3);
}

}  // namespace
}  // namespace spinstrike

namespace spinstrike {
namespace {

// Inputs the fuzzers found crashing; each must now give an Error.
TEST(ParamFile, FuzzerFoundInputsAreErrorsNotCrashes) {
  for (const char* name : {"fuzz-params-length-error.yml"}) {
    const std::string path = std::string(SPINSTRIKE_SOURCE_DIR) + "/tests/io/regressions/" + name;
    auto pf = OpenParamFile(path, "spinstrike-scenario", {1});
    ASSERT_FALSE(pf.ok()) << name;
    EXPECT_EQ(pf.error().message.rfind(path + ": not valid YAML", 0), 0u) << pf.error().message;
  }
}

}  // namespace
}  // namespace spinstrike
