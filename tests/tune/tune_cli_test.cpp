// spinstrike tune-fuzzy as a user runs it: files written, bad inputs exit 1 naming them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>

#include "sim_dataset.hpp"
#include "tuning_data.hpp"
#include "../common/run_spinstrike.hpp"
#include "spinstrike/fuzzy.hpp"

namespace spinstrike {
namespace {

using RunResult = test::CliResult;

RunResult Spinstrike(const std::string& args) {
  return test::RunSpinstrike(args, std::filesystem::path(test::TempPath("stdout")).parent_path().string(), test::kSource);
}

// A simulated dataset with its measured points (the controller's inputs) and truth.csv.
struct CliData {
  std::string dataset_csv, truth_csv;
};
const CliData& Data() {
  static const CliData data = [] {
    const std::string dir = test::TempPath("tune-cli");
    auto ds = testing::SimulatePaperDataset(test::kSource, dir, 40, 31);
    if (!ds) throw std::runtime_error(ds.error().message);
    return CliData{ds->dataset.path, dir + "/truth.csv"};
  }();
  return data;
}

TEST(TuneFuzzyCommand, WritesALoadableFuzzyFileWithProvenanceAndAReport) {
  const std::string out = test::TempPath("tuned.yml"), report = test::TempPath("report");
  const RunResult r = Spinstrike("tune-fuzzy --regressors configs/paper-regressors.yml --predictor paper --dataset " + Data().dataset_csv + " --truth " + Data().truth_csv +
                                 " --out " + out + " --report " + report + " --scenario configs/paper-scenario.yml --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("held-out tilt error"), std::string::npos) << r.out;
  auto tuned = LoadFuzzyParams(out);
  ASSERT_TRUE(tuned.ok()) << tuned.error().message;
  const std::string text = *ReadFile(out);
  EXPECT_NE(text.find("tune-fuzzy"), std::string::npos);       // the command
  EXPECT_NE(text.find(Data().truth_csv), std::string::npos);   // an input
  EXPECT_TRUE(std::filesystem::exists(report + "/tune-fuzzy.md"));
  EXPECT_TRUE(std::filesystem::exists(report + "/surface_topspin.png"));
  EXPECT_TRUE(std::filesystem::exists(report + "/membership_backspin_tilt.png"));
  EXPECT_TRUE(std::filesystem::exists(report + "/tilt_error_backspin.png"));
}

TEST(TuneFuzzyCommand, FindsItsShippedDefaultsFromAnyWorkingDirectory) {
  // No --robot, no --fuzzy, run from a folder outside the checkout: the defaults are the
  // shipped configs, found beside the executable or in its source tree, not in the cwd.
  const std::string out = test::TempPath("tuned-elsewhere.yml");
  const std::string elsewhere = std::filesystem::temp_directory_path().string();
  const RunResult r = test::RunSpinstrike(
      "tune-fuzzy --regressors " + test::kSource + "/configs/paper-regressors.yml --predictor paper --dataset " +
          Data().dataset_csv + " --truth " + Data().truth_csv + " --out " + out + " --iterations 2 --quiet",
      std::filesystem::path(test::TempPath("stdout")).parent_path().string(), elsewhere);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = *ReadFile(out);
  EXPECT_NE(text.find(test::kSource + "/configs/robot.yml"), std::string::npos) << "provenance names the default";
  const RunResult v = test::RunSpinstrike("--version", std::filesystem::path(out).parent_path().string(), elsewhere);
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("shipped configs: " + test::kSource + "/configs"), std::string::npos) << v.out;
}

TEST(TuneFuzzyCommand, WithoutTruthOrPlaneColumnsExitsOneSayingWhatIsNeeded) {
  const std::string out = test::TempPath("never.yml");
  const RunResult r = Spinstrike("tune-fuzzy --regressors configs/paper-regressors.yml --predictor paper --dataset " + Data().dataset_csv + " --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(Data().dataset_csv + ": no ball state at the hitting plane: pass --truth"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(TuneFuzzyCommand, MissingFilesExitOneNamingThem) {
  const std::string out = test::TempPath("never2.yml");
  RunResult r = Spinstrike("tune-fuzzy --regressors configs/paper-regressors.yml --predictor paper --dataset /nonexistent/d.csv --truth " + Data().truth_csv + " --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/d.csv"), std::string::npos) << r.err;
  r = Spinstrike("tune-fuzzy --regressors configs/paper-regressors.yml --predictor paper --dataset " + Data().dataset_csv + " --truth " + Data().truth_csv +
                 " --fuzzy /nonexistent/f.yml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/f.yml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(TuneFuzzyCommand, HelpAndBadUsage) {
  const RunResult help = Spinstrike("tune-fuzzy --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--truth"), std::string::npos);
  EXPECT_NE(help.out.find("--quiet"), std::string::npos);
  EXPECT_EQ(Spinstrike("tune-fuzzy --out x.yml").code, 2);
  EXPECT_EQ(Spinstrike("tune-fuzzy --dataset a --out b --holdout 3").code, 2);
}

}  // namespace
}  // namespace spinstrike
