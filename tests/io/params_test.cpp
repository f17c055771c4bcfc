#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_params_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

StereoCalibration Example() {
  StereoCalibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.K1 = (cv::Mat_<double>(3, 3) << 1100, 0, 640, 0, 1100, 512, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 1090, 0, 630, 0, 1091, 515, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.1, 0.05, 0, 0, 0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.12, 0.06, 0, 0, 0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.2, 0.02), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -95.0, 1.0, 20.0);
  c.R_world = cv::Mat::eye(3, 3, CV_64F);
  c.t_world_cm = (cv::Mat_<double>(3, 1) << 0, -200, 150);
  c.rms_px = 0.2;
  CompleteStereoCalibration(c);
  return c;
}

TEST(StereoFile, RoundTripsAndIsReadableByPlainFileStorage) {
  const std::string path = TempPath("stereo.yml");
  ASSERT_TRUE(SaveStereoCalibration(path, Example()).ok());
  auto c = LoadStereoCalibration(path);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(cv::norm(c->K1, Example().K1), 0.0);
  EXPECT_EQ(c->D2.cols, 5);
  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat q;
  fs["Q"] >> q;
  EXPECT_EQ(q.rows, 4);
  EXPECT_EQ(static_cast<std::string>(fs["format"]), "spinstrike-stereo");
}

TEST(StereoFile, ListsEveryProblemNamingFileAndKeys) {
  const std::string path = TempPath("bad.yml");
  ASSERT_TRUE(WriteParamFile(path, "spinstrike-stereo", 1, [](cv::FileStorage& fs) {
                fs << "image_width" << 1280 << "image_height" << 1024;
                fs << "K1" << cv::Mat::eye(2, 2, CV_64F);
                fs << "rms_px" << std::numeric_limits<double>::quiet_NaN();
              }).ok());
  auto c = LoadStereoCalibration(path);
  ASSERT_FALSE(c.ok());
  const std::string& m = c.error().message;
  EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("K1: expected a 3x3 matrix, got 2x2"), std::string::npos) << m;
  EXPECT_NE(m.find("K2: missing"), std::string::npos) << m;
  EXPECT_NE(m.find("rms_px: expected a finite number"), std::string::npos) << m;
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
