// Bad input: every case is a one-line error naming the file and the line/column/key, or a
// documented drop; never a crash, and the CLI never leaves a half-written dataset.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

std::string Dir() {
  const fs::path d = fs::temp_directory_path() / ("spinstrike_badinput_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = Dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Runs ExtractDataset over a positions file; the error message, or "" on success.
std::string ExtractPositions(const std::string& path) {
  auto src = OpenPositionsLog(path);
  if (!src) return src.error().message;
  auto r = ExtractDataset(**src, ExtractionOptions{});
  return r ? "" : r.error().message;
}

TEST(BadInput, MissingPositionsColumnIsNamed) {
  const std::string p = Write("nocol.csv", "frame,t_ms,x_cm,y_cm\n1,0,1,2\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("nocol.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("z_cm"), std::string::npos) << e;
}

TEST(BadInput, MissingFileIsNamed) {
  const std::string e = ExtractPositions(Dir() + "/does-not-exist.csv");
  EXPECT_NE(e.find("does-not-exist.csv"), std::string::npos) << e;
}

TEST(BadInput, UnsortedTimesNameTheLine) {
  const std::string p = Write("unsorted.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,0,300,40\n2,16.7,0,290,41\n3,10,0,280,42\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("unsorted.csv:4"), std::string::npos) << e;
  EXPECT_NE(e.find("t_ms"), std::string::npos) << e;
}

TEST(BadInput, DuplicateTimesNameTheLine) {
  const std::string p = Write("dup.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,0,300,40\n2,0,0,290,41\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("dup.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
}

TEST(BadInput, DuplicateFramesNameTheLine) {
  const std::string p = Write("dupframe.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,0,300,40\n1,16,0,290,41\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("dupframe.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("frame"), std::string::npos) << e;
}

TEST(BadInput, NanTimeIsAnErrorButNanPositionIsNotMeasured) {
  const std::string p = Write("nantime.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,0,300,40\n2,nan,0,290,41\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("nantime.csv:3"), std::string::npos) << e;
  const std::string q = Write("nanpos.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,nan,300,40\n2,16,,,\n");
  const std::string f = ExtractPositions(q);
  EXPECT_NE(f.find("no throws found"), std::string::npos) << f;  // dropped, not an error per row
}

TEST(BadInput, TextInANumberColumnIsNamed) {
  const std::string p = Write("text.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,0,abc,300,40\n");
  const std::string e = ExtractPositions(p);
  EXPECT_NE(e.find("text.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("x_cm"), std::string::npos) << e;
}

TEST(BadInput, ALogWithoutThrowsIsAnError) {
  std::string text = "frame,t_ms,x_cm,y_cm,z_cm\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(i) + "," + std::to_string(i * 16.7) + ",,,\n";
  // A few scattered false points: fragments, not throws.
  text += "100,1670,10,50,30\n101,1686.7,-60,200,5\n";
  const std::string e = ExtractPositions(Write("empty.csv", text));
  EXPECT_NE(e.find("empty.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("no throws found"), std::string::npos) << e;
}

TEST(BadInput, ConfigErrorsNameFileAndKey) {
  const std::string p = Write("bad.yml",
                              "%YAML:1.0\n---\nformat: spinstrike-extract\nversion: 1\nfeatures:\n  window: 12\n"
                              "  colour: 3\nspin:\n  threshold_sigmas: -1\n");
  auto o = LoadExtractionOptions(p);
  ASSERT_FALSE(o.ok());
  EXPECT_NE(o.error().message.find("bad.yml"), std::string::npos) << o.error().message;
  EXPECT_NE(o.error().message.find("features.colour"), std::string::npos) << o.error().message;
  const std::string q = Write("wrongfmt.yml", "%YAML:1.0\n---\nformat: spinstrike-stereo\nversion: 1\n");
  auto w = LoadExtractionOptions(q);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("format"), std::string::npos) << w.error().message;
  const std::string r = Write("window.yml", "%YAML:1.0\n---\nformat: spinstrike-extract\nversion: 1\nfeatures:\n  window: 12\n");
  auto x = LoadExtractionOptions(r);
  ASSERT_FALSE(x.ok());
  EXPECT_NE(x.error().message.find("features.window"), std::string::npos) << x.error().message;
}

TEST(BadInput, ShippedConfigLoads) {
  auto o = LoadExtractionOptions(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/extract-dataset.yml");
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->features.point, 11);
}

// Detections whose pixels lie outside the calibrated image: the wrong stereo.yml.
TEST(BadInput, DetectionsOutsideTheCalibratedImageAreAnError) {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  ASSERT_TRUE(s.ok());
  StereoCalibration c = MakeRig(s->rig).ToCalibration();
  c.image_width = 640;
  c.image_height = 512;
  const std::string p = Write("big.csv", "frame,t_ms,lu,lv,lr,ru,rv,rr\n0,0,,,,,,\n1,16.7,900,400,5,880,410,5\n");
  auto src = OpenDetectionsLog(p, c, TriangulationOptions{});
  ASSERT_TRUE(src.ok());
  auto r = ExtractDataset(**src, ExtractionOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("big.csv:3"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("640x512"), std::string::npos) << r.error().message;
}

TEST(BadInput, MissingDetectionsColumnIsNamed) {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  ASSERT_TRUE(s.ok());
  const std::string p = Write("nolu.csv", "frame,t_ms,lv,ru,rv\n");
  auto src = OpenDetectionsLog(p, MakeRig(s->rig).ToCalibration(), TriangulationOptions{});
  ASSERT_FALSE(src.ok());
  EXPECT_NE(src.error().message.find("lu"), std::string::npos) << src.error().message;
}

// ---- the command line: exit codes, and no dataset written on failure.

struct CliRun {
  int code = -1;
  std::string err;
};
CliRun Spinstrike(const std::string& args) {
  const test::CliResult r = test::RunSpinstrike(args, Dir());
  return {r.code, r.err};
}

TEST(BadInputCli, FailuresExitOneAndLeaveNoDataset) {
  const std::string out = Dir() + "/never.csv";
  fs::remove(out);
  const std::string unsorted = Write("u.csv", "frame,t_ms,x_cm,y_cm,z_cm\n1,5,0,300,40\n2,4,0,290,41\n");
  CliRun r = Spinstrike("extract-dataset --positions " + unsorted + " --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("u.csv:3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const std::string stereo = Write("notstereo.yml", "%YAML:1.0\n---\nformat: spinstrike-fuzzy\nversion: 1\n");
  const std::string det = Write("d.csv", "frame,t_ms,lu,lv,lr,ru,rv,rr\n");
  r = Spinstrike("extract-dataset --detections " + det + " --stereo " + stereo + " --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("notstereo.yml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("format"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadInputCli, UsageErrorsExitTwo) {
  EXPECT_EQ(Spinstrike("extract-dataset --out x.csv").code, 2);  // no input
  const std::string det = Write("d2.csv", "frame,t_ms,lu,lv,lr,ru,rv,rr\n");
  EXPECT_EQ(Spinstrike("extract-dataset --detections " + det + " --out x.csv").code, 2);  // no --stereo
  // A named input that does not exist is bad input, not bad usage (docs/decisions.md).
  const CliRun missing = Spinstrike("extract-dataset --positions " + Dir() + "/missing.csv --out x.csv");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("missing.csv"), std::string::npos) << missing.err;
  const CliRun help = Spinstrike("extract-dataset --help");
  EXPECT_EQ(help.code, 0);
}

TEST(BadInputCli, AVideoThatIsNotAVideoIsNamed) {
  const std::string v = Write("left.avi", "x");
  const std::string stereo = Dir() + "/s.yml";
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(SaveStereoCalibration(stereo, MakeRig(s->rig).ToCalibration()).ok());
  const CliRun r = Spinstrike("extract-dataset --left-video " + v + " --right-video " + v + " --stereo " + stereo +
                           " --out " + Dir() + "/v.csv");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(v + ": cannot open as a video"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spinstrike
