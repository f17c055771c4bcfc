// spinstrike stereo-calibrate as a user runs it: outputs, and every bad input exits 1
// with a message naming the file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kData = "/usr/share/doc/opencv-doc/examples/data";

using RunResult = spinstrike::test::CliResult;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("spinstrike_calib_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

RunResult Spinstrike(const std::string& args) {
  return spinstrike::test::RunSpinstrike(args, TempDir().string());
}

const char* kBoard = " --board-cols 9 --board-rows 6 --square-cm 1 --quiet";

// A list file of (left, right) paths.
std::string WriteList(const std::string& name, const std::vector<std::pair<std::string, std::string>>& pairs) {
  const fs::path p = TempDir() / name;
  std::ofstream f(p);
  f << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n";
  for (const auto& [l, r] : pairs) f << "\"" << l << "\"\n\"" << r << "\"\n";
  f << "</imagelist>\n</opencv_storage>\n";
  return p.string();
}

std::vector<std::pair<std::string, std::string>> SamplePairs(int n) {
  const char* ids[] = {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"};
  std::vector<std::pair<std::string, std::string>> v;
  for (int i = 0; i < n; ++i) v.emplace_back(kData + "/left" + ids[i] + ".jpg", kData + "/right" + ids[i] + ".jpg");
  return v;
}

class StereoCalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kData + "/left01.jpg")) GTEST_SKIP() << "opencv-doc sample images absent";
  }
};

TEST_F(StereoCalibrateCli, OpenCvListWritesALoadableStereoYmlAndReport) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "stereo.yml").string(), rep = (dir / "report").string();
  const auto r = Spinstrike("stereo-calibrate --list " + kData + "/stereo_calib.xml" + kBoard + " --out " + out +
                            " --report " + rep);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("stereo RMS"), std::string::npos);
  auto c = spinstrike::LoadStereoCalibration(out);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_LE(c->rms_px, 0.20);
  EXPECT_FALSE(c->K1_sd.empty());
  EXPECT_FALSE(c->T_sd_cm.empty());
  EXPECT_EQ(cv::norm(c->R_world - cv::Mat::eye(3, 3, CV_64F)), 0.0);
  const auto md = spinstrike::ReadFile(rep + "/calibration.md");
  ASSERT_TRUE(md.ok());
  EXPECT_NE(md->find("left14.jpg"), std::string::npos);
  EXPECT_NE(md->find("rectified row error"), std::string::npos);
  EXPECT_NE(md->find("R_world = identity"), std::string::npos);
  EXPECT_TRUE(fs::exists(rep + "/residuals_scatter.png"));
  EXPECT_TRUE(fs::exists(rep + "/rms_per_view.png"));
}

// Two runs on the same images write the same stereo.yml but for its provenance (command,
// time). Ceres' 2-thread Schur elimination used to sum in thread order, so two runs differed
// in the last bits (docs/decisions.md). (Inside one process two calibrations can still differ
// at ~1e-8 once earlier work has changed the heap: the linear algebra's rounding depends on
// buffer alignment. A fresh process, as every command is, starts from the same state.)
TEST_F(StereoCalibrateCli, TwoRunsWriteTheSameCalibration) {
  const fs::path dir = TempDir();
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = (dir / ("same" + std::to_string(i) + ".yml")).string();
    const auto r = Spinstrike("stereo-calibrate --list " + kData + "/stereo_calib.xml" + kBoard + " --threads 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto t = spinstrike::ReadFile(out);
    ASSERT_TRUE(t.ok());
    text[i] = t->substr(0, t->find("provenance"));
  }
  EXPECT_GT(text[0].size(), 1000u);
  EXPECT_EQ(text[0], text[1]);
}

TEST_F(StereoCalibrateCli, GlobsPairBySortedOrder) {
  const std::string out = (TempDir() / "glob.yml").string();
  const auto r = Spinstrike("stereo-calibrate --left '" + kData + "/left0*.jpg' --right '" + kData + "/right0*.jpg'" +
                            kBoard + " --no-cross-validation --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("9/9 views"), std::string::npos) << r.out;
}

TEST_F(StereoCalibrateCli, EmptyGlobNamesTheGlob) {
  const auto r = Spinstrike("stereo-calibrate --left '/nonexistent/l*.png' --right '" + kData + "/right0*.jpg'" + kBoard +
                            " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/l*.png"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, DifferentImageCountsNameBothGlobs) {
  const auto r = Spinstrike("stereo-calibrate --left '" + kData + "/left0*.jpg' --right '" + kData + "/right1*.jpg'" +
                            kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("right1*.jpg"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, MissingListEntryNamesTheEntry) {
  auto pairs = SamplePairs(5);
  pairs[2].second = "no_such_right.jpg";
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("missing.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no_such_right.jpg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.xml"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, TruncatedImageIsReportedNotUsed) {
  const fs::path bad = TempDir() / "left_truncated.jpg";
  {
    std::ifstream in(kData + "/left03.jpg", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(bad, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  }
  auto pairs = SamplePairs(6);
  pairs[2].first = bad.string();
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("truncated.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("left_truncated.jpg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, UndecodableImageIsNamed) {
  const fs::path bad = TempDir() / "garbage.png";
  std::ofstream(bad, std::ios::binary) << "this is not an image";
  auto pairs = SamplePairs(5);
  pairs[1].second = bad.string();
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("garbage.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("garbage.png"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, MismatchedImageSizeNamesTheFile) {
  const fs::path small = TempDir() / "right_small.png";
  cv::Mat img = cv::imread(kData + "/right02.jpg", cv::IMREAD_GRAYSCALE), half;
  cv::resize(img, half, cv::Size(320, 240));
  cv::imwrite(small.string(), half);
  auto pairs = SamplePairs(5);
  pairs[1].second = small.string();
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("sizes.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("right_small.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, BoardFoundNowhereNamesTheInputs) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int i = 0; i < 4; ++i) {
    const std::string l = (TempDir() / ("blank_l" + std::to_string(i) + ".png")).string();
    const std::string r = (TempDir() / ("blank_r" + std::to_string(i) + ".png")).string();
    cv::imwrite(l, cv::Mat(480, 640, CV_8U, cv::Scalar(40 * i)));
    cv::imwrite(r, cv::Mat(480, 640, CV_8U, cv::Scalar(40 * i)));
    pairs.emplace_back(l, r);
  }
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("blank.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("blank.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("found in any of the 8 images"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, TooFewPairsNamesTheListAndTheMinimum) {
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("three.xml", SamplePairs(3)) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("three.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least 4"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, ExchangedLeftAndRightForTheWholeSetIsAnError) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& [l, r] : SamplePairs(8)) pairs.emplace_back(r, l);
  const auto r = Spinstrike("stereo-calibrate --list " + WriteList("exchanged.xml", pairs) + kBoard + " --out x.yml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("exchanged"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exchanged.xml"), std::string::npos) << r.err;
}

TEST_F(StereoCalibrateCli, WorldBoardSetsRWorldAndAWorldImageWithoutBoardIsNamed) {
  const std::string out = (TempDir() / "world.yml").string();
  const std::string list = WriteList("world.xml", SamplePairs(8));
  const auto r = Spinstrike("stereo-calibrate --list " + list + kBoard + " --no-cross-validation --out " + out +
                            " --world-left " + kData + "/left11.jpg --world-right " + kData +
                            "/right11.jpg --world-origin-cm 10,20 --world-yaw-deg 30");
  ASSERT_EQ(r.code, 0) << r.err;
  auto c = spinstrike::LoadStereoCalibration(out);
  ASSERT_TRUE(c.ok()) << c.error().message;  // the loader checks R_world is a rotation
  EXPECT_GT(cv::norm(c->R_world - cv::Mat::eye(3, 3, CV_64F)), 0.1);
  const fs::path blank = TempDir() / "world_blank.png";
  cv::imwrite(blank.string(), cv::Mat(480, 640, CV_8U, cv::Scalar(90)));
  const auto bad = Spinstrike("stereo-calibrate --list " + list + kBoard + " --no-cross-validation --out " + out +
                              " --world-left " + blank.string() + " --world-right " + kData + "/right11.jpg");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("world_blank.png"), std::string::npos) << bad.err;
}

TEST_F(StereoCalibrateCli, NoInputsIsBadUsage) {
  EXPECT_EQ(Spinstrike("stereo-calibrate" + std::string(kBoard) + " --out x.yml").code, 2);
  EXPECT_EQ(Spinstrike("stereo-calibrate --left 'a*' --list b.xml" + std::string(kBoard) + " --out x.yml").code, 2);
}

}  // namespace
