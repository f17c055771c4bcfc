// spinstrike simulate --strike and tune-fuzzy as a user runs them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "spinstrike/io.hpp"

#include "../common/run_spinstrike.hpp"

namespace spinstrike {
namespace {

const std::string kSource = SPINSTRIKE_SOURCE_DIR;

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_strike_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

using RunResult = test::CliResult;

RunResult Spinstrike(const std::string& args) { return test::RunSpinstrike(args, TempPath("")); }

std::string Params(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::create_directories(dir);
  for (const auto& [from, to] : {std::pair{"fuzzy-default.yml", "fuzzy.yml"}, {"robot.yml", "robot.yml"}})
    std::filesystem::copy_file(kSource + "/configs/" + from, dir + "/" + to,
                               std::filesystem::copy_options::overwrite_existing);
  return dir;
}

const std::string kScenario = kSource + "/configs/paper-scenario.yml";

TEST(SimulateStrikeCommand, WritesStrikesCsvAndPrintsTheTable5Analogue) {
  const std::string out = TempPath("sim");
  const RunResult r =
      Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 12 --seed 2 --params " +
                 Params("p1") + " --strike --predictor truth-error --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| spin | angle (deg) | successful return | failed | success rate (%)"), std::string::npos)
      << r.out;
  auto csv = CsvReader::Open(out + "/strikes.csv", {"throw", "spin", "launch_deg", "success", "reason",
                                                    "contact_err_cm", "t_err_ms", "land_x_cm", "land_y_cm"});
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  int rows = 0;
  while (*csv->Next()) ++rows;
  EXPECT_EQ(rows, 12);
  EXPECT_TRUE(std::filesystem::exists(out + "/strikes.md"));
  EXPECT_TRUE(std::filesystem::exists(out + "/truth.csv"));  // the usual outputs stay
}

TEST(SimulateStrikeCommand, StrikeWithoutParamsIsBadUsage) {
  EXPECT_EQ(Spinstrike("simulate --config " + kScenario + " --out " + TempPath("x") + " --strike").code, 2);
  EXPECT_EQ(Spinstrike("simulate --config " + kScenario + " --out " + TempPath("x") + " --params " + Params("p2")).code,
            2);
}

TEST(SimulateStrikeCommand, AnUnknownFileInTheParamsFolderExitsOneNamingItAndWritesNothing) {
  const std::string dir = Params("p3");
  std::filesystem::copy_file(kSource + "/configs/robot.yml", dir + "/robt.yml");
  const std::string out = TempPath("never");
  const RunResult r = Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 3 --params " + dir +
                                 " --strike");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("robt.yml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/strikes.csv"));
}

}  // namespace
}  // namespace spinstrike
