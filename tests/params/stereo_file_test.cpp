// stereo.yml: round trip, readable by plain FileStorage, every problem listed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <tuple>
#include <opencv2/calib3d.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_stereo_file_" + std::to_string(::getpid()));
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

// A stereo.yml as another tool writes it: only the keys that do not follow from others.
std::string WithoutDerivedKeys(const std::string& name, const StereoCalibration& c, bool with_rms = true,
                               const cv::Mat& E = cv::Mat()) {
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteParamFile(path, "spinstrike-stereo", 1, [&](cv::FileStorage& fs) {
                fs << "image_width" << c.image_width << "image_height" << c.image_height;
                fs << "K1" << c.K1 << "D1" << c.D1 << "K2" << c.K2 << "D2" << c.D2 << "R" << c.R << "T" << c.T;
                if (!E.empty()) fs << "E" << E;
                if (with_rms) fs << "rms_px" << c.rms_px;
                fs << "R_world" << c.R_world << "t_world_cm" << c.t_world_cm;
              }).ok());
  return path;
}

TEST(StereoFile, DerivesTheKeysThatFollowFromOthersWhenAFileLacksThem) {
  const StereoCalibration written = Example();
  auto c = LoadStereoCalibration(WithoutDerivedKeys("foreign.yml", written));
  ASSERT_TRUE(c.ok()) << c.error().message;
  for (auto [got, want, name] : {std::tuple{&c->E, &written.E, "E"}, {&c->F, &written.F, "F"}, {&c->R1, &written.R1, "R1"},
                                 {&c->R2, &written.R2, "R2"}, {&c->P1, &written.P1, "P1"}, {&c->P2, &written.P2, "P2"},
                                 {&c->Q, &written.Q, "Q"}}) {
    ASSERT_EQ(got->size(), want->size()) << name;
    EXPECT_LE(cv::norm(*got, *want, cv::NORM_INF), 1e-9) << name;
  }
}

TEST(StereoFile, KeepsTheDerivedKeysAFileHasAndFillsTheRest) {
  const StereoCalibration written = Example();
  const cv::Mat E = 2.0 * written.E;  // not what K, R, T give: kept as written
  auto c = LoadStereoCalibration(WithoutDerivedKeys("partial.yml", written, true, E));
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(cv::norm(c->E, E, cv::NORM_INF), 0.0);
  EXPECT_LE(cv::norm(c->Q, written.Q, cv::NORM_INF), 1e-9);
}

TEST(StereoFile, RmsIsRequiredNotDerived) {
  auto c = LoadStereoCalibration(WithoutDerivedKeys("no-rms.yml", Example(), false));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("rms_px: missing"), std::string::npos) << c.error().message;
}

}  // namespace
}  // namespace spinstrike
