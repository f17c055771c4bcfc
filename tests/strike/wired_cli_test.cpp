// The closed loop with the real predictors, as a user runs it: simulate -> extract-dataset
// -> fit-regressors -> simulate --strike --predictor hybrid; evaluate-dataset --fuzzy and
// tune-fuzzy --regressors on the same files; bad regressors files exit 1 naming them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "spinstrike/io.hpp"

#include "../common/run_spinstrike.hpp"

namespace spinstrike {
namespace {

const std::string kSource = SPINSTRIKE_SOURCE_DIR;
const std::string kScenario = kSource + "/configs/paper-scenario.yml";

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_wired_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

using RunResult = test::CliResult;

RunResult Spinstrike(const std::string& args) { return test::RunSpinstrike(args, TempPath(""), kSource); }

// A parameter folder with the default fuzzy sets, the robot and optionally a regressors.yml.
std::string Params(const std::string& name, const std::string& regressors = "") {
  const std::string dir = TempPath(name);
  std::filesystem::create_directories(dir);
  for (const auto& [from, to] : {std::pair{"fuzzy-default.yml", "fuzzy.yml"}, {"robot.yml", "robot.yml"}})
    std::filesystem::copy_file(kSource + "/configs/" + from, dir + "/" + to,
                               std::filesystem::copy_options::overwrite_existing);
  if (!regressors.empty())
    std::filesystem::copy_file(regressors, dir + "/regressors.yml", std::filesystem::copy_options::overwrite_existing);
  return dir;
}

// Training run (seed 11): simulate -> extract-dataset -> fit-regressors (with hybrid models).
struct Trained {
  std::string sim, dataset, regressors;
  bool ok = false;
  std::string why;
};
const Trained& Train() {
  static const Trained t = [] {
    Trained r;
    r.sim = TempPath("train_sim");
    r.dataset = TempPath("train_dataset.csv");
    r.regressors = TempPath("train_regressors.yml");
    for (const std::string& cmd :
         {"simulate --config " + kScenario + " --out " + r.sim + " --throws 120 --seed 11 --quiet",
          "extract-dataset --positions " + r.sim + "/positions.csv --out " + r.dataset + " --quiet",
          "fit-regressors --dataset " + r.dataset + " --out " + r.regressors + " --quiet"}) {
      const RunResult run = Spinstrike(cmd);
      if (run.code != 0) {
        r.why = cmd + ": " + run.err;
        return r;
      }
    }
    r.ok = true;
    return r;
  }();
  return t;
}

// A numeric field; NaN when empty, "nan" or not a number.
double Num(const CsvReader& csv, const std::string& column) {
  auto v = csv.Number(csv.Column(column));
  return v.ok() ? *v : std::nan("");
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

TEST(WiredClosedLoop, TheHybridPredictorFromTriangulatedPointsMeetsTheTrueContactWithinCentimetres) {
  ASSERT_TRUE(Train().ok) << Train().why;
  const std::string out = TempPath("strike_hybrid");
  const RunResult r = Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 30 --seed 12 --params " +
                                 Params("p_hybrid", Train().regressors) + " --strike --predictor hybrid --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto csv = CsvReader::Open(out + "/strikes.csv", {"throw", "reason", "contact_err_cm", "t_err_ms", "plan_status"});
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  std::vector<double> contact, timing;
  int rows = 0;
  while (*csv->Next()) {
    ++rows;
    const double c = Num(*csv, "contact_err_cm"), t = Num(*csv, "t_err_ms");
    if (std::isfinite(c)) contact.push_back(c);
    if (std::isfinite(t)) timing.push_back(std::abs(t));
  }
  EXPECT_EQ(rows, 30);
  // Predicted on the rig's points, judged against the simulator's truth it never saw.
  EXPECT_GE(contact.size(), 27u);  // at most a few throws without a prediction
  EXPECT_LT(Median(contact), 3.0);
  EXPECT_LT(Median(timing), 10.0);
  EXPECT_NE(ReadFile(out + "/strikes.md")->find("Predictor: hybrid"), std::string::npos);
}

TEST(WiredClosedLoop, TheRefinedPredictorIsTheDefaultAndBeatsThePaperPredictorOnTiming) {
  ASSERT_TRUE(Train().ok) << Train().why;
  auto median_t_err = [](const std::string& out) {
    auto csv = CsvReader::Open(out + "/strikes.csv", {"t_err_ms"});
    std::vector<double> t;
    while (csv.ok() && *csv->Next())
      if (std::isfinite(Num(*csv, "t_err_ms"))) t.push_back(std::abs(Num(*csv, "t_err_ms")));
    return Median(t);
  };
  const std::string params = Params("p_default", Train().regressors);
  const std::string refined = TempPath("strike_refined"), paper = TempPath("strike_paper");
  RunResult r = Spinstrike("simulate --config " + kScenario + " --out " + refined + " --throws 20 --seed 13 --params " +
                           params + " --strike --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(ReadFile(refined + "/strikes.md")->find("Predictor: refined"), std::string::npos);
  r = Spinstrike("simulate --config " + kScenario + " --out " + paper + " --throws 20 --seed 13 --params " + params +
                 " --strike --predictor paper --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(median_t_err(refined), median_t_err(paper));
}

TEST(WiredClosedLoop, WithoutRegressorsTheRealPredictorsExitOneNamingTheFileAndWriteNoStrikes) {
  const std::string dir = Params("p_none"), out = TempPath("never1");
  const RunResult r = Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 3 --params " + dir +
                                 " --strike --predictor hybrid");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(dir + "/regressors.yml: missing"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/strikes.csv"));
  // The stand-in needs none.
  EXPECT_EQ(Spinstrike("simulate --config " + kScenario + " --out " + TempPath("te") + " --throws 3 --params " + dir +
                       " --strike --predictor truth-error --quiet")
                .code,
            0);
}

TEST(WiredClosedLoop, ARegressorsFileOfAnotherVersionExitsOneNamingFileAndKey) {
  ASSERT_TRUE(Train().ok) << Train().why;
  std::string text = *ReadFile(Train().regressors);
  const size_t at = text.find("\nversion: 1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "\nversion: 7");
  const std::string dir = Params("p_v7"), out = TempPath("never2");
  ASSERT_TRUE(WriteFileAtomically(dir + "/regressors.yml", text).ok());
  const RunResult r = Spinstrike("simulate --config " + kScenario + " --out " + out + " --throws 3 --params " + dir +
                                 " --strike --predictor paper");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(dir + "/regressors.yml: key 'version': unsupported version 7"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/strikes.csv"));
  const RunResult t = Spinstrike("tune-fuzzy --dataset " + Train().dataset + " --regressors " + dir +
                                 "/regressors.yml --truth " + Train().sim + "/truth.csv --out " + TempPath("never.yml"));
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find("unsupported version 7"), std::string::npos) << t.err;
}

TEST(WiredClosedLoop, EvaluateDatasetFillsTiltFromTheFuzzyControllerOnThePredictedContact) {
  ASSERT_TRUE(Train().ok) << Train().why;
  const std::string pred = TempPath("predictions.csv");
  const RunResult r = Spinstrike("evaluate-dataset --dataset " + Train().dataset + " --regressors " + Train().regressors +
                                 " --fuzzy configs/fuzzy-default.yml --predictions " + pred + " --predictor paper --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto csv = CsvReader::Open(pred, {"spin_pred", "plan_spin", "tilt_deg"});
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  int top = 0, back = 0;
  double top_sum = 0, back_sum = 0;
  while (*csv->Next()) {
    const double tilt = Num(*csv, "tilt_deg");
    // An undecided class (spin_pred none) plans with the physics estimate's class (plan_spin).
    EXPECT_NE(csv->Text(csv->Column("plan_spin")), "none");
    if (csv->Text(csv->Column("plan_spin")) == "top") {
      ASSERT_TRUE(std::isfinite(tilt));
      ++top, top_sum += tilt;
    } else if (csv->Text(csv->Column("plan_spin")) == "back") {
      ASSERT_TRUE(std::isfinite(tilt));
      ++back, back_sum += tilt;
    }
  }
  ASSERT_GT(top, 10);
  ASSERT_GT(back, 10);
  // The default sets close the face for topspin and open it for backspin (docs/fuzzy.md).
  EXPECT_LT(top_sum / top, back_sum / back);
  const RunResult bad = Spinstrike("evaluate-dataset --dataset " + Train().dataset + " --regressors " +
                                   Train().regressors + " --fuzzy /nonexistent/f.yml --predictions " +
                                   TempPath("never.csv"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("/nonexistent/f.yml"), std::string::npos) << bad.err;
}

TEST(WiredClosedLoop, TuneFuzzyTakesItsInputsFromTheRegressors) {
  ASSERT_TRUE(Train().ok) << Train().why;
  const std::string out = TempPath("tuned.yml");
  const RunResult r = Spinstrike("tune-fuzzy --dataset " + Train().dataset + " --regressors " + Train().regressors +
                                 " --predictor hybrid --truth " + Train().sim +
                                 "/truth.csv --scenario configs/paper-scenario.yml --out " + out + " --iterations 5 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(ReadFile(out)->find(Train().regressors), std::string::npos);  // provenance names it
  EXPECT_EQ(Spinstrike("tune-fuzzy --dataset " + Train().dataset + " --truth " + Train().sim + "/truth.csv --out " +
                       TempPath("never3.yml"))
                .code,
            2);  // --regressors is required
}

}  // namespace
}  // namespace spinstrike
