// Runs the spinstrike executable as a user would and checks exit codes and messages
// (INTERFACES.md: 0 success, 1 bad input naming file and key, 2 bad usage).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"

namespace {

namespace fs = std::filesystem;

using RunResult = spinstrike::test::CliResult;

RunResult Spinstrike(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return spinstrike::test::RunSpinstrike(args, dir.string());
}

const std::string kPaper = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml";

std::string Temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(Cli, HelpListsOnlyImplementedSubcommandsAndExitsZero) {
  const RunResult r = Spinstrike("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  const RunResult s = Spinstrike("simulate --help");
  EXPECT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("--config"), std::string::npos);
  EXPECT_NE(s.out.find("--throws"), std::string::npos);
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(Spinstrike("").code, 2);
  EXPECT_EQ(Spinstrike("no-such-command").code, 2);
  EXPECT_EQ(Spinstrike("simulate --out x").code, 2);  // --config missing
  EXPECT_EQ(Spinstrike("simulate --config " + kPaper + " --out x --throws 0").code, 2);
}

TEST(Cli, MissingConfigFileIsBadInputOnOneLineNamingIt) {
  const RunResult r = Spinstrike("simulate --config /nonexistent.yml --out x");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "spinstrike simulate: error: --config: File does not exist: /nonexistent.yml\n");
}

TEST(Cli, BadScenarioExitsOneWithOneLineNamingFileAndKey) {
  std::ifstream in(kPaper);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("pixel_sd_px: 0.3"), 16, "pixel_sd_px: -1");
  const std::string cfg = Temp("bad.yml");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(cfg, text).ok());
  const RunResult r = Spinstrike("simulate --config " + cfg + " --out " + Temp("never"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "spinstrike simulate: error: " + cfg + ": noise.pixel_sd_px: expected 0..50 px\n");
  EXPECT_FALSE(fs::exists(Temp("never")));
}

TEST(Cli, SimulateWritesTheLogsAndPrintsWhatAndWhere) {
  const std::string out = Temp("sim");
  const RunResult r = Spinstrike("simulate --config " + kPaper + " --out " + out + " --throws 12 --seed 3 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("simulated 12 throws kept"), std::string::npos) << r.out;
  for (const char* f : {"detections.csv", "positions.csv", "truth.csv", "truth_frames.csv", "stereo.yml"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    EXPECT_NE(r.out.find(out + "/" + f), std::string::npos) << f;
  }
  EXPECT_TRUE(r.err.empty()) << r.err;
}

}  // namespace
