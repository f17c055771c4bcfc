// extract-dataset --camera-detections --rig as a user runs it: a synthetic free-running
// rig's log and rig.yml in, the dataset, the positions log, the fitted rig and the tracks
// report out; bad input one line naming the file or flag, exit 1, nothing written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "synthetic_rig.hpp"

namespace spinstrike {
namespace {
namespace fs = std::filesystem;

class TracksCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spinstrike_tracks_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const RigGeometry rig = test::LfgLikeRig(3);
    const std::vector<test::SyntheticCamera> cams = {{170.0, 0.3, 0.0, 0.05}, {165.0, 2.1, -4.5, 0.05},
                                                      {175.0, 4.4, 2.0, 0.05}};
    const test::SyntheticLog s = test::MakeLog(rig, cams, test::FourFlights(), 0.5, 10);
    std::ofstream csv(dir_ / "cams.csv");
    csv << "camera,t_ms,u,v\n";
    csv.precision(10);
    for (const CameraDetection& d : s.log.detections)
      csv << rig.cameras[static_cast<size_t>(d.camera)].name << "," << d.t_ms << "," << d.u << "," << d.v << "\n";
    csv << "c2,99999,nan,3\n";  // one non-finite row: counted, not fatal
    RigFile file;
    file.rig = rig;
    ASSERT_TRUE(SaveRig((dir_ / "rig.yml").string(), file));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(TracksCli, ExtractsTheDatasetAndTheFittedRigFromFreeRunningCameras) {
  const auto r = test::RunSpinstrike("extract-dataset --camera-detections " + P("cams.csv") + " --rig " + P("rig.yml") +
                                         " --y-hp 20 --out " + P("out/dataset.csv") + " --positions-out " +
                                         P("out/positions.csv") + " --rig-out " + P("out/rig.yml") + " --report " +
                                         P("out/report") + " --leave-one-camera-out --quiet",
                                     dir_.string(), "", 600);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 non_finite"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracks: 4 throws"), std::string::npos) << r.out;
  auto data = ReadDataset(P("out/dataset.csv"));
  ASSERT_TRUE(data) << data.error().message;
  EXPECT_GE(data->rows.size(), 3u);
  auto positions = CsvReader::Open(P("out/positions.csv"), {"frame", "t_ms", "x_cm", "y_cm", "z_cm"});
  ASSERT_TRUE(positions) << positions.error().message;
  auto rig = LoadRig(P("out/rig.yml"));
  ASSERT_TRUE(rig) << rig.error().message;
  EXPECT_NEAR(rig->rig.cameras[1].time_offset_ms, -4.5, 0.15);
  EXPECT_NEAR(rig->rig.cameras[2].time_offset_ms, 2.0, 0.15);
  std::ifstream md(P("out/report/tracks.md"));
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("left out median px"), std::string::npos);
}

TEST_F(TracksCli, BadInputIsOneLineNamingTheFileOrFlagAndWritesNothing) {
  struct Case {
    std::string args, expect;
    int code;
  };
  std::ofstream(P("wrong.csv")) << "camera,t_ms,u,v\nzz,0,1,1\n";
  std::ofstream(P("nocol.csv")) << "camera,t_ms,u\nc1,0,1\n";
  const std::vector<Case> cases = {
      {"--camera-detections " + P("cams.csv"), "--rig", 2},
      {"--camera-detections " + P("missing.csv") + " --rig " + P("rig.yml"), "missing.csv", 1},
      {"--camera-detections " + P("wrong.csv") + " --rig " + P("rig.yml"), "no detection of a rig camera", 1},
      {"--camera-detections " + P("nocol.csv") + " --rig " + P("rig.yml"), "nocol.csv", 1},
      {"--camera-detections " + P("cams.csv") + " --rig " + P("cams.csv"), "cams.csv", 1},
      {"--camera-detections " + P("cams.csv") + " --rig " + P("rig.yml") + " --cameras c1,c7", "c7", 1},
  };
  for (const Case& c : cases) {
    const auto r = test::RunSpinstrike("extract-dataset " + c.args + " --out " + P("bad/dataset.csv") +
                                           " --positions-out " + P("bad/positions.csv") + " --quiet",
                                       dir_.string(), "", 120);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    if (c.code == 1) {
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    EXPECT_FALSE(fs::exists(P("bad/dataset.csv")));
    EXPECT_FALSE(fs::exists(P("bad/positions.csv")));
  }
}

}  // namespace
}  // namespace spinstrike
