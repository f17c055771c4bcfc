// The robot's practice as a user runs it: simulate --strike logs strikes, tune-fuzzy
// --strikes learns from them alone, simulate --practice strikes the next round with the
// proposed offsets, simulate --practice-rounds does it all; bad inputs exit 1 naming them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

#include "../common/run_spinstrike.hpp"

namespace spinstrike {
namespace {

const std::string kSource = SPINSTRIKE_SOURCE_DIR;
const std::string kScenario = kSource + "/configs/paper-scenario.yml";

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_practice_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

test::CliResult Spinstrike(const std::string& args) { return test::RunSpinstrike(args, TempPath("")); }

// The robot's folder: the default sets and the robot (20 ms latency); the closed loop strikes
// with the truth + error stand-in (strike.yml's default error sizes), so no training run is needed.
std::string Params(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::create_directories(dir);
  for (const auto& [from, to] : {std::pair{"fuzzy-default.yml", "fuzzy.yml"}, {"robot.yml", "robot.yml"}})
    std::filesystem::copy_file(kSource + "/configs/" + from, dir + "/" + to,
                               std::filesystem::copy_options::overwrite_existing);
  return dir;
}

double TopRate(const std::string& strikes_csv) {
  auto csv = CsvReader::Open(strikes_csv, {"spin", "success"});
  int n = 0, ok = 0;
  while (*csv->Next())
    if (csv->Text(csv->Column("spin")) == "top") ++n, ok += csv->Text(csv->Column("success")) == "1";
  return n > 0 ? 100.0 * ok / n : -1.0;
}

TEST(PracticeCommands, StrikeLearnStrikeAgainWithTheProposedOffsets) {
  const std::string params = Params("p1"), round1 = TempPath("round1");
  test::CliResult r = Spinstrike("simulate --config " + kScenario + " --out " + round1 + " --throws 60 --seed 21 --params " +
                                 params + " --strike --predictor truth-error --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto csv = CsvReader::Open(round1 + "/strikes.csv", {"z_hp", "spin_per_s", "tilt_deg", "tilt_offset_deg"});
  ASSERT_TRUE(csv.ok()) << csv.error().message;

  const std::string learned = Params("p2");
  r = Spinstrike("tune-fuzzy --strikes " + round1 + "/strikes.csv --fuzzy " + params + "/fuzzy.yml --robot " + params +
                 "/robot.yml --out " + learned + "/fuzzy.yml --report " + TempPath("report") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("learned from top"), std::string::npos) << r.out;
  ASSERT_TRUE(LoadFuzzyParams(learned + "/fuzzy.yml").ok());
  auto plan = LoadPracticePlan(learned + "/practice.yml");  // the default: beside --out
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_FALSE(plan->top_offsets_deg.empty()) << "every topspin strike was net: the next round explores";
  EXPECT_TRUE(std::filesystem::exists(TempPath("report") + "/verdicts_topspin.png"));
  const std::string text = *ReadFile(learned + "/fuzzy.yml");
  EXPECT_NE(text.find(round1 + "/strikes.csv"), std::string::npos) << "provenance names the log";

  // The next round with the proposed offsets: tilt_deg carries them.
  const std::string round2 = TempPath("round2");
  r = Spinstrike("simulate --config " + kScenario + " --out " + round2 + " --throws 60 --seed 22 --params " + learned +
                 " --strike --predictor truth-error --practice " + learned + "/practice.yml --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto csv2 = CsvReader::Open(round2 + "/strikes.csv", {"plan_spin", "tilt_offset_deg"});
  ASSERT_TRUE(csv2.ok());
  int explored = 0;
  while (*csv2->Next()) {
    auto o = csv2->Number(csv2->Column("tilt_offset_deg"));
    explored += o.ok() && std::isfinite(*o) && *o != 0.0;
  }
  EXPECT_GT(explored, 0);
  EXPECT_GT(TopRate(round2 + "/strikes.csv"), TopRate(round1 + "/strikes.csv"));
}

TEST(PracticeCommands, PracticeRoundsWriteEveryRoundAndTheReport) {
  const std::string out = TempPath("rounds");
  const test::CliResult r =
      Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 50 --seed 300 --eval-throws 40 " +
                 "--eval-seed 7 --params " + Params("p3") + " --strike --predictor truth-error --practice-rounds 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("practice: judged success (top / back) by round: 0:"), std::string::npos) << r.out;
  for (const char* f : {"practice.md", "practice.png", "start/strikes.csv", "round-1/practice/strikes.csv",
                        "round-1/fuzzy.yml", "round-1/practice.yml", "round-1/report/tune-fuzzy.md",
                        "round-2/eval/strikes.csv", "round-2/eval/strikes.md"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_GT(TopRate(out + "/round-2/eval/strikes.csv"), TopRate(out + "/start/strikes.csv"));
}

TEST(PracticeCommands, BadInputsExitOneNamingTheProblemAndWriteNothing) {
  const std::string params = Params("p4"), out = TempPath("never.yml");
  test::CliResult r = Spinstrike("tune-fuzzy --strikes " + TempPath("missing.csv") + " --fuzzy " + params +
                                 "/fuzzy.yml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos) << r.err;
  r = Spinstrike("tune-fuzzy --strikes " + TempPath("missing.csv") + " --out " + out);
  EXPECT_EQ(r.code, 2) << "bad usage";
  EXPECT_NE(r.err.find("--strikes needs --fuzzy"), std::string::npos) << r.err;
  const std::string nan_log = TempPath("nan.csv");
  std::ofstream(nan_log) << "throw,spin,success,reason,z_hp,spin_per_s,tilt_deg\n1,top,0,net,30,0.4,2\n2,top,0,net,nan,0.4,2\n";
  r = Spinstrike("tune-fuzzy --strikes " + nan_log + " --fuzzy " + params + "/fuzzy.yml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(nan_log + ": line 3: column z_hp: empty while"), std::string::npos) << r.err;
  const std::string few = TempPath("few.csv");
  std::ofstream(few) << "throw,spin,success,reason,z_hp,spin_per_s,tilt_deg\n1,top,0,net,30,0.4,2\n";
  r = Spinstrike("tune-fuzzy --strikes " + few + " --fuzzy " + params + "/fuzzy.yml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("topspin: 1 strikes with a verdict on the tilt"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(TempPath("practice.yml")));
  // The practice rounds need a judgement on other serves than they practise on.
  r = Spinstrike("simulate --config " + kScenario + " --out " + TempPath("y") + " --params " + params +
                 " --strike --predictor truth-error --practice-rounds 2 --seed 10 --eval-seed 12");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--eval-seed: equals a practice round's seed"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spinstrike
