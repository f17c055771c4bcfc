// spinstrike import-rig as a user runs it: the bundled lfg calibrations into a rig that loads
// (and equals the shipped configs/rig-lfg.yml, so that file is reproducible from docs/rig.md's
// command), and each kind of bad input: exit 1, one line naming the file or flag, nothing
// written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

const std::string kSource = SPINSTRIKE_SOURCE_DIR;
const std::string kCameras = kSource + "/data/real/lfg-launcher/cameras/";
const std::string kLfgTransform = "--world-from-source=\"-1 0 0 0 -1 0 0 0 1 39.6 36.6 0\"";

std::string Dir() {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_rig_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

std::string Temp(const std::string& name) { return Dir() + "/" + name; }

test::CliResult Spinstrike(const std::string& args) { return test::RunSpinstrike(args, Dir()); }

std::string LfgCameras() {
  std::string a;
  for (const char* serial : {"22276213", "22276209", "22276216"})
    a += std::string(" --camera ") + serial + "=" + kCameras + serial + "_calibration.yaml";
  return a;
}

// Exit 1, one line on stderr naming `what`, and `out` not written.
void ExpectBadInput(const test::CliResult& r, const std::string& what, const std::string& out) {
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("spinstrike import-rig: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST(ImportRigCli, BundledLfgCalibrationsMakeTheShippedThreeCameraRig) {
  const std::string out = Temp("rig-lfg.yml");
  fs::remove(out);
  const test::CliResult r = Spinstrike("import-rig" + LfgCameras() + " " + kLfgTransform + " --source-unit m --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* serial : {"22276213", "22276209", "22276216"}) EXPECT_NE(r.out.find(serial), std::string::npos);
  EXPECT_NE(r.out.find("wrote: " + out), std::string::npos) << r.out;
  auto rig = LoadRig(out);
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  ASSERT_EQ(rig->rig.cameras.size(), 3u);
  EXPECT_EQ(rig->rig.cameras[1].name, "22276209");
  EXPECT_EQ(rig->rig.cameras[2].image_width, 1280);
  // The shipped file is this command's output (docs/rig.md): the same cameras, bit for bit.
  auto shipped = LoadRig(kSource + "/configs/rig-lfg.yml");
  ASSERT_TRUE(shipped.ok()) << shipped.error().message;
  ASSERT_EQ(shipped->rig.cameras.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const RigCamera &a = rig->rig.cameras[i], &b = shipped->rig.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.K, b.K);
    EXPECT_EQ(a.D, b.D);
    EXPECT_EQ(a.cam_from_world.matrix(), b.cam_from_world.matrix()) << a.name;
  }
}

TEST(ImportRigCli, ProvenanceRecordsACommandThatPastesBackIntoAShell) {
  const std::string out = Temp("rig-provenance.yml"), again = Temp("rig-provenance-again.yml");
  fs::remove(out);
  fs::remove(again);
  const test::CliResult r = Spinstrike("import-rig" + LfgCameras() + " " + kLfgTransform + " --source-unit m --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  auto rig = LoadRig(out);
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  const std::string& cmd = rig->provenance.command;
  EXPECT_NE(cmd.find("\"--world-from-source=-1 0 0 0 -1 0 0 0 1 39.6 36.6 0\""), std::string::npos) << cmd;
  // The recorded words, run again by a shell (the executable's path for "spinstrike"), make the same rig.
  std::string words = cmd.substr(std::string("spinstrike ").size());
  words.replace(words.find(out), out.size(), again);
  ASSERT_EQ(Spinstrike(words).code, 0);
  auto rerun = LoadRig(again);
  ASSERT_TRUE(rerun.ok()) << rerun.error().message;
  for (size_t i = 0; i < 3; ++i)
    EXPECT_EQ(rerun->rig.cameras[i].cam_from_world.matrix(), rig->rig.cameras[i].cam_from_world.matrix());
}

TEST(ImportRigCli, TimeOffsetsAndAStereoYmlAsTwoCameras) {
  StereoCalibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.K1 = (cv::Mat_<double>(3, 3) << 1100, 0, 640, 0, 1100, 512, 0, 0, 1);
  c.K2 = c.K1.clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = c.D1.clone();
  cv::Rodrigues(cv::Vec3d(0.0, -0.3, 0.0), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -120.0, 0.0, 10.0);
  cv::Rodrigues(cv::Vec3d(-2.0, 0.0, 0.0), c.R_world);
  c.t_world_cm = (cv::Mat_<double>(3, 1) << 50, -250, 140);
  CompleteStereoCalibration(c);
  const std::string stereo = Temp("stereo.yml"), out = Temp("rig-stereo.yml");
  ASSERT_TRUE(SaveStereoCalibration(stereo, c).ok());
  // --source-unit m does not apply to a stereo.yml (cm, table frame).
  const test::CliResult r = Spinstrike("import-rig --camera L=" + stereo + "#left --camera R=" + stereo +
                                       "#right --time-offset R=-2.5 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  auto rig = LoadRig(out);
  auto direct = LoadRig(stereo);
  ASSERT_TRUE(rig.ok() && direct.ok());
  ASSERT_EQ(rig->rig.cameras.size(), 2u);
  EXPECT_EQ(rig->rig.cameras[0].name, "L");
  EXPECT_EQ(rig->rig.cameras[1].time_offset_ms, -2.5);
  EXPECT_EQ(rig->rig.cameras[0].time_offset_ms, 0.0);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_LT((rig->rig.cameras[i].cam_from_world.matrix() - direct->rig.cameras[i].cam_from_world.matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
}

TEST(ImportRigCli, MissingFileIsOneLineNamingIt) {
  const std::string out = Temp("never.yml");
  fs::remove(out);
  ExpectBadInput(Spinstrike("import-rig --camera a=" + kCameras + "22276213_calibration.yaml --camera b=/nonexistent/cam.yaml --out " + out),
                 "/nonexistent/cam.yaml: file not found", out);
}

TEST(ImportRigCli, BadWorldFromSourceIsOneLineNamingTheFlag) {
  const std::string out = Temp("never.yml");
  fs::remove(out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --world-from-source=\"1 0 0 0 1 0\" --out " + out),
                 "--world-from-source: expected 12 numbers", out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --world-from-source=\"1 0 0 0 1 0 0 0 -1 0 0 0\" --out " + out),
                 "--world-from-source: R is a reflection", out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --world-from-source=\"2 0 0 0 1 0 0 0 1 0 0 0\" --out " + out),
                 "--world-from-source: R is not a rotation", out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --world-from-source=\"1 0 0 0 1 0 0 0 1 x 0 0\" --out " + out),
                 "--world-from-source: 'x' is not a finite number", out);
}

TEST(ImportRigCli, FewerThanTwoCamerasIsOneLineNamingTheFlag) {
  const std::string out = Temp("never.yml");
  fs::remove(out);
  ExpectBadInput(Spinstrike("import-rig --camera a=" + kCameras + "22276213_calibration.yaml --out " + out),
                 "--camera: expected at least 2 cameras", out);
}

TEST(ImportRigCli, FileWithoutCameraMatrixIsOneLineNamingFileAndKey) {
  const std::string bad = Temp("no-matrix.yaml"), out = Temp("never.yml");
  fs::remove(out);
  std::ofstream(bad) << "image_width: 1280\nimage_height: 1024\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
                        "  data: [0, 0, 0, 0, 0]\n";
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --camera bad=" + bad + " --out " + out),
                 bad + ": camera_matrix: missing", out);
}

TEST(ImportRigCli, BadInputLeavesAnExistingOutputAlone) {
  const std::string out = Temp("existing.yml");
  std::ofstream(out) << "keep me\n";
  const test::CliResult r = Spinstrike("import-rig --camera a=" + kCameras + "22276213_calibration.yaml --camera b=" +
                                       kCameras + "22276213_calibration.yaml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("within 1 cm of camera 'a'"), std::string::npos) << r.err;  // one camera twice
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "keep me\n");
}

TEST(ImportRigCli, EveryBadCameraIsListedOnTheOneLine) {
  const std::string out = Temp("never.yml");
  fs::remove(out);
  const test::CliResult r = Spinstrike("import-rig --camera a=/nonexistent/a.yaml --camera b=/nonexistent/b.yaml "
                                       "--time-offset a=1 --source-unit m --out " + out);
  ExpectBadInput(r, "/nonexistent/a.yaml: file not found", out);
  EXPECT_NE(r.err.find("/nonexistent/b.yaml: file not found"), std::string::npos) << r.err;
}

TEST(ImportRigCli, BadFlagValuesAreOneLineNamingTheFlag) {
  const std::string out = Temp("never.yml");
  fs::remove(out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --source-unit furlong --out " + out), "--source-unit 'furlong'", out);
  ExpectBadInput(Spinstrike("import-rig" + LfgCameras() + " --time-offset nobody=3 --out " + out),
                 "no --camera is called 'nobody'", out);
  ExpectBadInput(Spinstrike("import-rig --camera a" + LfgCameras() + " --out " + out), "--camera 'a': expected NAME=FILE", out);
}

}  // namespace
}  // namespace spinstrike
