// `spinstrike replay` end to end: a simulated log through the command, and bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";

// Exit code; stderr is copied to err_file.
int RunCli(const std::string& args, const std::string& err_file) {
  const test::CliResult r = test::RunSpinstrike(args, fs::path(err_file).parent_path().string());
  std::ofstream(err_file) << r.err;
  return r.code;
}

TEST(ReplayCommand, WritesOneCommandPerThrowAndRejectsBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_replay_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto scenario = LoadScenario(kConfigs + "paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  SimulationOptions so;
  so.out_dir = (dir / "sim").string();
  so.throws = 8;
  so.seed = 3;
  ASSERT_TRUE(RunSimulation(*scenario, so).ok());
  const fs::path params = dir / "params";
  fs::create_directories(params);
  fs::copy_file(kConfigs + "paper-regressors.yml", params / "regressors.yml");
  fs::copy_file(kConfigs + "fuzzy-default.yml", params / "fuzzy.yml");
  fs::copy_file(kConfigs + "robot.yml", params / "robot.yml");
  fs::copy_file(dir / "sim" / "stereo.yml", params / "stereo.yml");
  const std::string err = (dir / "err.txt").string();
  const std::string out = (dir / "replay.csv").string();
  for (const char* input : {"--positions", "--detections"}) {
    const std::string log = (dir / "sim" / (std::string(input) == "--positions" ? "positions.csv" : "detections.csv")).string();
    ASSERT_EQ(RunCli(std::string("replay ") + input + " " + log + " --params " + params.string() + " --out " + out, err), 0);
    auto csv = CsvReader::Open(out);
    ASSERT_TRUE(csv.ok());
    EXPECT_EQ(csv->header(), PredictionColumns());
    int rows = 0;
    while (*csv->Next()) ++rows;
    EXPECT_GE(rows, 6) << input;  // most of the 8 throws reach point 11
  }
  // Bad input: a parameter folder without files -> exit 1, one line naming the files.
  fs::create_directories(dir / "empty");
  EXPECT_EQ(RunCli("replay --positions " + (dir / "sim" / "positions.csv").string() + " --params " +
                    (dir / "empty").string() + " --out " + (dir / "x.csv").string(), err), 1);
  std::ifstream in(err);
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("regressors.yml"), std::string::npos) << line;
  EXPECT_NE(line.find("robot.yml"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
  // Both logs or neither: usage error.
  EXPECT_EQ(RunCli("replay --params " + params.string() + " --out " + out, err), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spinstrike
