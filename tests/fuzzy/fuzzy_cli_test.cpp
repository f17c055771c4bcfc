// spinstrike export-fuzzy as a user runs it: files written, fuzzylite reads them, bad
// input exits 1 naming the file, bad usage exits 2.
#include <fl/Headers.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "../common/run_spinstrike.hpp"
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

}  // namespace
}  // namespace spinstrike
