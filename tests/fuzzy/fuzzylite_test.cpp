// Cross-check against a real peer: the exported engines run in fuzzylite 6 (a test
// oracle only; it is never linked into a product target) and agree with our exact
// controller within fuzzylite's own centroid-sampling error, which shrinks as its
// resolution grows — ours is the limit.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "test_util.hpp"

namespace spinstrike {
namespace {

std::unique_ptr<fl::Engine> Import(const std::string& fll) {
  fl::FllImporter importer;
  std::unique_ptr<fl::Engine> engine(importer.fromString(fll));
  std::string why;
  EXPECT_TRUE(engine->isReady(&why)) << why;
  return engine;
}

double Peer(fl::Engine& engine, double z, double s) {
  engine.getInputVariable("z_hp")->setValue(z);
  engine.getInputVariable("spin")->setValue(s);
  engine.process();
  return engine.getOutputVariable("tilt")->getValue();
}

// Largest |ours - fuzzylite| over a grid that reaches outside both universes.
double MaxDifference(const TiltController& ours, SpinClass spin, fl::Engine& peer, double z_step, double s_step) {
  double worst = 0.0;
  for (double z = 4.0; z <= 46.0 + 1e-9; z += z_step) {
    for (double s = 0.05; s <= 0.95 + 1e-9; s += s_step) {
      const TiltResult r = ours.Evaluate(spin, z, s);
      EXPECT_EQ(r.status, TiltStatus::kOk);
      const double d = std::fabs(r.tilt_deg - Peer(peer, z, s));
      EXPECT_TRUE(std::isfinite(d)) << "z " << z << " s " << s;
      worst = std::max(worst, d);
    }
  }
  return worst;
}

TEST(FuzzyliteOracle, ExportedEnginesNameTheVariablesAsSpecified) {
  const FuzzyParams p = test::DefaultParams();
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    auto engine = Import(ToFll(p, spin));
    ASSERT_NE(engine->getInputVariable("z_hp"), nullptr);
    ASSERT_NE(engine->getInputVariable("spin"), nullptr);
    ASSERT_NE(engine->getOutputVariable("tilt"), nullptr);
    EXPECT_EQ(engine->getRuleBlock(0)->numberOfRules(), 25u);
    EXPECT_TRUE(engine->getInputVariable("spin")->isLockValueInRange());
  }
}

TEST(FuzzyliteOracle, AgreesWithinCentroidSamplingErrorAtResolution100) {
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    auto peer = Import(ToFll(p, spin, 100));
    const double worst = MaxDifference(*ours, spin, *peer, 0.5, 0.0125);
    std::printf("[fuzzylite] %s, resolution 100: max |ours - fuzzylite| = %.3g deg over 85x73 grid\n",
                ToString(spin), worst);
    RecordProperty(std::string(ToString(spin)) + "_max_diff_res100_deg", std::to_string(worst));
    // Midpoint-rule error of a 100-cell centroid over a 30-40 deg universe: a few 1e-3 deg.
    EXPECT_LT(worst, 0.02);
  }
}

TEST(FuzzyliteOracle, DifferenceShrinksQuadraticallyWithResolutionSoOursIsTheLimit) {
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    auto coarse = Import(ToFll(p, spin, 100));
    auto fine = Import(ToFll(p, spin, 10000));
    const double at100 = MaxDifference(*ours, spin, *coarse, 3.0, 0.07);
    const double at10000 = MaxDifference(*ours, spin, *fine, 3.0, 0.07);
    std::printf("[fuzzylite] %s: max diff %.3g deg at resolution 100, %.3g deg at 10000 (ratio %.0f)\n",
                ToString(spin), at100, at10000, at100 / at10000);
    // 100x finer sampling: the midpoint rule's error drops ~10^4; demand at least 10^3.
    EXPECT_LT(at10000, at100 * 1e-3);
    EXPECT_LT(at10000, 1e-5);
  }
}

TEST(FuzzyliteOracle, MatlabFisExportImportsAndAgreesInsideTheUniverse) {
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    fl::FisImporter importer;
    std::unique_ptr<fl::Engine> engine(importer.fromString(ToFis(p, spin)));
    std::string why;
    ASSERT_TRUE(engine->isReady(&why)) << why;
    auto* centroid = dynamic_cast<fl::IntegralDefuzzifier*>(engine->getOutputVariable("tilt")->getDefuzzifier());
    ASSERT_NE(centroid, nullptr);
    centroid->setResolution(10000);
    double worst = 0.0;
    for (double z = 10.0; z <= 40.0; z += 2.5)
      for (double s = 0.15; s <= 0.85 + 1e-9; s += 0.05)
        worst = std::max(worst, std::fabs(ours->Evaluate(spin, z, s).tilt_deg - Peer(*engine, z, s)));
    EXPECT_LT(worst, 1e-5) << ToString(spin);
  }
}

}  // namespace
}  // namespace spinstrike
