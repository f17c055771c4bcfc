// spinstrike export-fuzzy as a user runs it: files written, fuzzylite reads them, bad
// input exits 1 naming the file, bad usage exits 2.
#include <fl/Headers.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "../common/run_spinstrike.hpp"
#include "sim_dataset.hpp"
#include "spinstrike/io.hpp"
#include "test_util.hpp"

namespace spinstrike {
namespace {

using RunResult = test::CliResult;

RunResult Spinstrike(const std::string& args) {
  return test::RunSpinstrike(args, std::filesystem::path(test::TempPath("stdout")).parent_path().string());
}

TEST(ExportFuzzyCommand, WritesFllFilesThatFuzzyliteEvaluatesLikeOurController) {
  const std::string dir = test::TempPath("fll");
  const RunResult r = Spinstrike("export-fuzzy --fuzzy " + test::kDefaultFuzzy + " --format fll --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("topspin.fll"), std::string::npos);
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    const std::string name = spin == SpinClass::kTop ? "topspin.fll" : "backspin.fll";
    const CentroidSampling chosen = ChooseCentroidResolution(p, spin);
    EXPECT_NE(r.out.find(name + ": Centroid resolution " + std::to_string(chosen.resolution) + ", |fuzzylite"),
              std::string::npos)
        << r.out;
    fl::FllImporter importer;
    std::unique_ptr<fl::Engine> engine(importer.fromFile(dir + "/" + name));
    std::string why;
    ASSERT_TRUE(engine->isReady(&why)) << why;
    engine->getInputVariable("z_hp")->setValue(27.3);
    engine->getInputVariable("spin")->setValue(0.44);
    engine->process();
    EXPECT_NEAR(engine->getOutputVariable("tilt")->getValue(), ours->Evaluate(spin, 27.3, 0.44).tilt_deg, 1e-3);
  }
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(ExportFuzzyCommand, ExplicitResolutionIsWrittenAndATooCoarseOneIsWarnedAbout) {
  const std::string dir = test::TempPath("fll-coarse");
  const RunResult r =
      Spinstrike("export-fuzzy --fuzzy " + test::kDefaultFuzzy + " --format fll --resolution 20 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = ReadFile(dir + "/backspin.fll");
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("defuzzifier: Centroid 20\n"), std::string::npos);
  EXPECT_NE(r.err.find("warning: backspin.fll: the bound exceeds 0.01 deg (raise --resolution)"), std::string::npos)
      << r.err;
}

TEST(ExportFuzzyCommand, WritesMatlabFisFiles) {
  const std::string dir = test::TempPath("fis");
  const RunResult r = Spinstrike("export-fuzzy --fuzzy " + test::kDefaultFuzzy + " --format fis --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = ReadFile(dir + "/backspin.fis");
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("DefuzzMethod='centroid'"), std::string::npos);
  const int n = ChooseCentroidResolution(test::DefaultParams(), SpinClass::kBack).resolution;
  EXPECT_NE(text->find("evalfisOptions('NumSamplePoints', " + std::to_string(n + 2) + ")"), std::string::npos);
  EXPECT_NE(r.out.find("backspin.fis: Centroid resolution " + std::to_string(n) + " (NumSamplePoints " +
                       std::to_string(n + 2) + "), |evalfis"),
            std::string::npos)
      << r.out;
}

TEST(ExportFuzzyCommand, BadParameterFileExitsOneNamingFileAndKey) {
  std::string text = *ReadFile(test::kDefaultFuzzy);
  text.replace(text.find("version: 1"), 10, "version: 9");
  const std::string bad = test::WriteText("bad-version.yml", text);
  const RunResult r = Spinstrike("export-fuzzy --fuzzy " + bad + " --out " + test::TempPath("never"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(bad + ": key 'version'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(test::TempPath("never") + "/topspin.fll"));
}

TEST(ExportFuzzyCommand, UnknownFormatIsBadUsageAndHelpWorks) {
  EXPECT_EQ(Spinstrike("export-fuzzy --fuzzy " + test::kDefaultFuzzy + " --format xls --out x").code, 2);
  const RunResult help = Spinstrike("export-fuzzy --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--quiet"), std::string::npos);
}

// The tilt is reproducible: on a whole dataset, with sets tuned by tune-fuzzy (not only the
// defaults), fuzzylite on the exported FLL of each row's tilt controller (plan_spin), fed the
// row's own tilt_z_cm and tilt_spin_per_s, gives its tilt_deg within 0.01 deg — at the plan
// and at the commit.
TEST(ExportFuzzyCommand, FuzzyliteOnTheExportedTunedSetsReproducesEveryPredictionsRowsTilt) {
  const std::string dir = test::TempPath("fll-dataset");
  auto ds = testing::SimulatePaperDataset(SPINSTRIKE_SOURCE_DIR, dir, 120, 41);
  ASSERT_TRUE(ds.ok()) << ds.error().message;
  const std::string src = SPINSTRIKE_SOURCE_DIR;
  const std::string regs = src + "/configs/paper-regressors.yml", tuned = dir + "/tuned.yml";
  RunResult r = test::RunSpinstrike("tune-fuzzy --dataset " + ds->dataset.path + " --regressors " + regs +
                                        " --truth " + dir + "/truth.csv --scenario " + src +
                                        "/configs/paper-scenario.yml --out " + tuned + " --iterations 20 --quiet",
                                    dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto tuned_params = LoadFuzzyParams(tuned);
  ASSERT_TRUE(tuned_params.ok());
  const FuzzyParams defaults = test::DefaultParams();
  EXPECT_NE(tuned_params->top.tilt_deg.sets[2].b, defaults.top.tilt_deg.sets[2].b) << "the sets were tuned";
  const std::string pred = dir + "/predictions.csv";
  r = test::RunSpinstrike("evaluate-dataset --dataset " + ds->dataset.path + " --regressors " + regs + " --fuzzy " +
                              tuned + " --predictions " + pred + " --quiet",
                          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = test::RunSpinstrike("export-fuzzy --fuzzy " + tuned + " --format fll --out " + dir + "/fll", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::string, std::unique_ptr<fl::Engine>> engines;
  for (const char* spin : {"top", "back"}) {
    fl::FllImporter importer;
    engines[spin].reset(importer.fromFile(dir + "/fll/" + std::string(spin) + "spin.fll"));
    std::string why;
    ASSERT_TRUE(engines[spin]->isReady(&why)) << why;
  }
  auto csv = CsvReader::Open(pred, {"throw", "plan_spin", "tilt_z_cm", "tilt_spin_per_s", "tilt_deg", "plan_spin_refined",
                                    "tilt_z_cm_refined", "tilt_spin_per_s_refined", "tilt_deg_refined"});
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  int rows = 0;
  double worst = 0;
  while (*csv->Next()) {
    for (const char* suffix : {"", "_refined"}) {
      const std::string spin = csv->Text(csv->Column(std::string("plan_spin") + suffix));
      const double z = *csv->Number(csv->Column(std::string("tilt_z_cm") + suffix));
      const double s = *csv->Number(csv->Column(std::string("tilt_spin_per_s") + suffix));
      const double tilt = *csv->Number(csv->Column(std::string("tilt_deg") + suffix));
      ASSERT_TRUE(spin == "top" || spin == "back") << "throw " << csv->Text(0) << ": '" << spin << "'";
      fl::Engine& e = *engines.at(spin);
      e.getInputVariable("z_hp")->setValue(z);
      e.getInputVariable("spin")->setValue(s);
      e.process();
      const double d = std::abs(e.getOutputVariable("tilt")->getValue() - tilt);
      EXPECT_LE(d, 0.01) << "throw " << csv->Text(0) << suffix << ": z " << z << " s " << s;
      worst = std::max(worst, d);
      ++rows;
    }
  }
  std::printf("fuzzylite on the exported tuned FLL: %d tilts, largest difference %.3g deg\n", rows, worst);
  EXPECT_GE(rows, 2 * 100);
}

}  // namespace
}  // namespace spinstrike
