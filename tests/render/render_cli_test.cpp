// `spinstrike simulate --render ... --chessboards ...` as a user runs it: exit codes,
// messages and the files it promises.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"

namespace {

namespace fs = std::filesystem;

using RunResult = spinstrike::test::CliResult;

std::string Temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_render_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

RunResult Spinstrike(const std::string& args) {
  return spinstrike::test::RunSpinstrike(args, std::filesystem::path(Temp("stdout")).parent_path().string());
}

const std::string kPaper = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml";

// column -> values of a CSV.
std::map<std::string, std::vector<double>> Table(const std::string& path) {
  std::map<std::string, std::vector<double>> t;
  auto r = spinstrike::CsvReader::Open(path);
  EXPECT_TRUE(r.ok()) << path;
  if (!r.ok()) return t;
  while (*r->Next())
    for (size_t c = 0; c < r->header().size(); ++c) {
      auto v = r->Number(static_cast<int>(c));
      t[r->header()[c]].push_back(v.ok() ? *v : std::nan(""));
    }
  return t;
}

TEST(RenderCli, BadFlagValueIsBadUsage) {
  const RunResult r = Spinstrike("simulate --config " + kPaper + " --out " + Temp("x") + " --render movie");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render"), std::string::npos) << r.err;
  EXPECT_EQ(Spinstrike("simulate --config " + kPaper + " --out " + Temp("x") + " --render-throws -2").code, 2);
}

TEST(RenderCli, BadRenderSettingExitsOneNamingItAndWritesNothing) {
  const std::string out = Temp("never");
  RunResult r = Spinstrike("simulate --config " + kPaper + " --out " + out + " --render images --render-noise -1");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "spinstrike simulate: error: render settings: --render-noise: expected 0..50 grey levels\n");
  r = Spinstrike("simulate --config " + kPaper + " --out " + out + " --chessboards 2 --square-cm 0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--square-cm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, VideoOfOneThrowHasOneTimestampRowPerFrameMatchingTheLog) {
  const std::string out = Temp("video");
  fs::remove_all(out);
  const RunResult r = Spinstrike("simulate --config " + kPaper + " --out " + out +
                                 " --throws 2 --seed 4 --render video --render-throws 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(lossless)"), std::string::npos) << r.out;  // HuffYUV where it reads back bit-exact, else FFV1
  auto frames = Table(out + "/frames.csv");
  auto truth = Table(out + "/render_truth.csv");
  auto det = Table(out + "/detections.csv");
  const size_t n = frames["frame"].size();
  ASSERT_GT(n, 30u);
  EXPECT_EQ(truth["frame"].size(), n);
  for (const char* name : {"left.avi", "right.avi"}) {
    cv::VideoCapture cap(out + "/" + name);
    ASSERT_TRUE(cap.isOpened()) << name;
    EXPECT_EQ(static_cast<size_t>(cap.get(cv::CAP_PROP_FRAME_COUNT)), n) << name;
    cv::Mat first;
    ASSERT_TRUE(cap.read(first));
    EXPECT_EQ(first.cols, 1280);
    EXPECT_EQ(first.rows, 1024);
  }
  // Timestamps are the log's: frame k has the detections' t_ms; only throw 1 is rendered,
  // with a few idle frames around it; the ball's truth is filled while it is seen.
  int visible = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(frames["frame"][i]);
    EXPECT_DOUBLE_EQ(frames["t_ms"][i], det["t_ms"][k]);
    EXPECT_EQ(frames["index"][i], static_cast<double>(i));
    EXPECT_LE(frames["throw"][i], 1.0);
    if (i > 0) {
      EXPECT_GT(frames["frame"][i], frames["frame"][i - 1]);
    }
    visible += std::isfinite(truth["lu"][i]);
  }
  EXPECT_GT(visible, 20);
  EXPECT_EQ(frames["throw"].front(), 0.0);
  EXPECT_EQ(frames["throw"].back(), 0.0);
}

TEST(RenderCli, ImagesAndChessboardsLandWhereTheHelpSays) {
  const std::string out = Temp("images");
  fs::remove_all(out);
  const RunResult r = Spinstrike("simulate --config " + kPaper + " --out " + out +
                                 " --throws 1 --seed 2 --render images --render-throws 1 --chessboards 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto frames = Table(out + "/frames.csv");
  ASSERT_FALSE(frames["frame"].empty());
  for (double f : frames["frame"]) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", static_cast<int>(f));
    for (const char* side : {"left", "right"}) {
      const cv::Mat img = cv::imread(out + "/" + side + "/" + name);
      ASSERT_FALSE(img.empty()) << side << "/" << name;
    }
  }
  for (const char* f : {"left_01.png", "right_02.png", "stereo_calib.xml", "truth.yml", "stereo.yml"})
    EXPECT_TRUE(fs::exists(out + "/chessboards/" + f)) << f;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
