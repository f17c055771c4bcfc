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
    // The rig with its clock offsets (as extract-dataset --rig-out writes it) in a parameter
    // folder with the shipped regressors, fuzzy sets and robot: what replay reads.
    for (size_t c = 0; c < cams.size(); ++c) file.rig.cameras[c].time_offset_ms = cams[c].offset_ms;
    fs::create_directories(dir_ / "params");
    ASSERT_TRUE(SaveRig((dir_ / "params" / "rig.yml").string(), file));
    const fs::path configs = fs::path(SPINSTRIKE_SOURCE_DIR) / "configs";
    fs::copy_file(configs / "paper-regressors.yml", dir_ / "params" / "regressors.yml");
    fs::copy_file(configs / "fuzzy-default.yml", dir_ / "params" / "fuzzy.yml");
    fs::copy_file(configs / "robot.yml", dir_ / "params" / "robot.yml");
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

TEST_F(TracksCli, CausalExtractionAndReplayOfCameraDetectionsGiveTheSameThrows) {
  const auto x = test::RunSpinstrike("extract-dataset --camera-detections " + P("cams.csv") + " --rig " +
                                         P("params/rig.yml") + " --camera-method causal --out " + P("causal/dataset.csv") +
                                         " --positions-out " + P("causal/positions.csv") + " --quiet",
                                     dir_.string(), "", 120);
  ASSERT_EQ(x.code, 0) << x.out << x.err;
  EXPECT_NE(x.out.find("causal triangulation: "), std::string::npos) << x.out;
  EXPECT_NE(x.out.find("log: 1 non_finite"), std::string::npos) << x.out;
  auto data = ReadDataset(P("causal/dataset.csv"));
  ASSERT_TRUE(data) << data.error().message;
  EXPECT_GE(data->rows.size(), 2u);  // two of the four flights reach the default plane
  const auto r = test::RunSpinstrike("replay --camera-detections " + P("cams.csv") + " --params " + P("params") +
                                         " --out " + P("causal/replay.csv") + " --quiet",
                                     dir_.string(), "", 120);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  auto rows = CsvReader::Open(P("causal/replay.csv"), {"throw", "t11_ms", "z_hp"});
  ASSERT_TRUE(rows) << rows.error().message;
  std::vector<double> replay_t11;
  while (true) {
    auto row = rows->Next();
    ASSERT_TRUE(row);
    if (!*row) break;
    auto t11 = rows->Number(rows->Column("t11_ms"));
    ASSERT_TRUE(t11) << t11.error().message;
    replay_t11.push_back(*t11);
  }
  // Replay plans every throw that reaches point 11; the dataset keeps those with a label.
  EXPECT_EQ(replay_t11.size(), 4u);
  for (const DatasetRow& d : data->rows) {
    const bool found = std::any_of(replay_t11.begin(), replay_t11.end(), [&](double t) { return std::abs(t - d.t11_ms) < 1e-6; });
    EXPECT_TRUE(found) << "dataset throw " << d.throw_id << " (t11 " << d.t11_ms << ") not planned by replay";
  }
}

TEST_F(TracksCli, CausalModeRefusesTheFitsOptionsAndReplayNeedsARig) {
  for (const char* flag : {"--refine-rig", "--leave-one-camera-out", "--clock-offsets estimate", "--rig-out x.yml"}) {
    const auto r = test::RunSpinstrike("extract-dataset --camera-detections " + P("cams.csv") + " --rig " + P("rig.yml") +
                                           " --camera-method causal " + flag + " --out " + P("bad/dataset.csv"),
                                       dir_.string(), "", 60);
    EXPECT_EQ(r.code, 2) << flag << "\n" << r.err;
    EXPECT_NE(r.err.find("only with --camera-method fit"), std::string::npos) << flag << "\n" << r.err;
    EXPECT_FALSE(fs::exists(P("bad/dataset.csv")));
  }
  fs::create_directories(dir_ / "norig");
  for (const char* f : {"regressors.yml", "fuzzy.yml", "robot.yml"}) fs::copy_file(dir_ / "params" / f, dir_ / "norig" / f);
  const auto r = test::RunSpinstrike("replay --camera-detections " + P("cams.csv") + " --params " + P("norig") + " --out " +
                                         P("bad/replay.csv"),
                                     dir_.string(), "", 60);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("rig.yml: missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(P("bad/replay.csv")));
  std::ofstream(P("other.csv")) << "camera,t_ms,u,v\nzz,0,1,1\n";
  const auto o = test::RunSpinstrike("replay --camera-detections " + P("other.csv") + " --params " + P("params") +
                                         " --out " + P("bad/replay.csv"),
                                     dir_.string(), "", 60);
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("other.csv"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(fs::exists(P("bad/replay.csv")));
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
      {"--camera-detections " + P("cams.csv") + " --rig " + P("rig.yml") + " --refine-intrinsics", "--refine-rig", 2},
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
