// Cross-check against a real peer: the exported engines run in fuzzylite 6 (a test
// oracle only; it is never linked into a product target) and agree with our exact
// controller within the proven bound on fuzzylite's centroid sampling (fuzzy.hpp), which
// shrinks as its resolution grows — ours is the limit — and so within 0.01 deg at the
// resolution the exporter picks, on the defaults, tuned-looking and random valid sets.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "random_fuzzy.hpp"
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

// The worst |ours - fuzzylite| of one engine over pairs of probe inputs (every break
// point, the middles between them, points outside both universes): all pairs, or a
// random sample of `max_pairs` of them. fuzzylite's NaN (its aggregate sampled as empty)
// counts as an infinite difference.
struct Worst {
  double diff = 0.0, z = 0.0, s = 0.0;
};
Worst MaxDifferenceAtProbes(const TiltController& ours, SpinClass spin, fl::Engine& peer, size_t max_pairs,
                            std::mt19937_64& rng) {
  const std::vector<double> zs = test::ProbeInputs(ours.params().z_hp_cm, false);
  const std::vector<double> ss = test::ProbeInputs(ours.params().For(spin).spin_per_s, true);
  std::vector<std::pair<double, double>> pairs;
  for (double z : zs)
    for (double s : ss) pairs.emplace_back(z, s);
  if (pairs.size() > max_pairs) {
    std::shuffle(pairs.begin(), pairs.end(), rng);
    pairs.resize(max_pairs);
  }
  Worst worst;
  for (const auto& [z, s] : pairs) {
    const TiltResult r = ours.Evaluate(spin, z, s);
    EXPECT_EQ(r.status, TiltStatus::kOk);
    double d = std::fabs(r.tilt_deg - Peer(peer, z, s));
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
    if (d > worst.diff) worst = {d, z, s};
  }
  return worst;
}

// The state before the fix, for the record (docs/fuzzy.md): fuzzylite's usual Centroid
// 100 over every probe pair.
struct Before {
  double worst = 0.0;  // finite differences only
  int nans = 0, pairs = 0, engines = 0, engines_over = 0;  // over 0.01 deg or NaN
  void Add(const TiltController& ours, SpinClass spin, fl::Engine& peer) {
    const std::vector<double> zs = test::ProbeInputs(ours.params().z_hp_cm, false);
    const std::vector<double> ss = test::ProbeInputs(ours.params().For(spin).spin_per_s, true);
    bool over = false;
    for (double z : zs) {
      for (double s : ss) {
        const double d = std::fabs(ours.Evaluate(spin, z, s).tilt_deg - Peer(peer, z, s));
        ++pairs;
        if (std::isnan(d)) ++nans;
        else worst = std::max(worst, d);
        over = over || !(d <= 0.01);
      }
    }
    ++engines;
    if (over) ++engines_over;
  }
  std::string Text() const {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.3g deg (and NaN for %d of %d input pairs: no sample inside the aggregate); %d of %d engines "
                  "over 0.01 deg",
                  worst, nans, pairs, engines_over, engines);
    return buf;
  }
};

// Probe pairs one engine can afford: fuzzylite's cost is its resolution per evaluation.
size_t AffordablePairs(int resolution) {
  return static_cast<size_t>(std::clamp(3e6 / resolution, 12.0, 400.0));
}

// The requirement, on random valid sets (narrow, near-degenerate, asymmetric; seeded).
TEST(FuzzyliteOracle, RandomValidSetsAgreeWithin0p01DegAtTheExportedResolution) {
  test::RandomFuzzyParams gen(20240611);
  std::mt19937_64 rng(1);
  double worst_exported = 0.0;
  Before before;
  for (int trial = 0; trial < 30; ++trial) {
    const FuzzyParams p = gen.Next();
    auto ours = TiltController::Create(p);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      const CentroidSampling chosen = ChooseCentroidResolution(p, spin);
      // The target bound, or the cap (the bound is then reported, and the measured
      // difference below must still hold).
      if (chosen.resolution < kMaxCentroidResolution) {
        ASSERT_LE(chosen.sampling_deg, 1e-3);
      }
      auto peer = Import(ToFll(p, spin));
      const Worst w = MaxDifferenceAtProbes(*ours, spin, *peer, AffordablePairs(chosen.resolution), rng);
      worst_exported = std::max(worst_exported, w.diff);
      EXPECT_LE(w.diff, 0.01) << "trial " << trial << " " << ToString(spin) << " at z " << w.z << " s " << w.s
                              << ", resolution " << chosen.resolution;
      EXPECT_LE(w.diff, chosen.sampling_deg + chosen.tolerance_deg) << "trial " << trial << " " << ToString(spin);
      // The state before the fix: fuzzylite's usual Centroid 100, for the record (docs/fuzzy.md).
      auto at100 = Import(ToFll(p, spin, 100));
      before.Add(*ours, spin, *at100);
    }
  }
  std::printf("[fuzzylite] 30 random valid parameter sets: max |ours - fuzzylite| = %.3g deg at the exported "
              "resolution; at Centroid 100 %s\n",
              worst_exported, before.Text().c_str());
  RecordProperty("random_max_diff_exported_deg", std::to_string(worst_exported));
  RecordProperty("random_max_diff_res100_deg", std::to_string(before.worst));
}

// The bound is a bound: at coarse resolutions, where it is large, fuzzylite stays inside
// it on every probe pair of every random valid set.
TEST(FuzzyliteOracle, SamplingBoundHoldsForRandomValidSetsAtCoarseResolutions) {
  test::RandomFuzzyParams gen(77);
  std::mt19937_64 rng(2);
  double tightest = 0.0;  // largest difference / bound seen
  for (int trial = 0; trial < 60; ++trial) {
    const FuzzyParams p = gen.Next();
    auto ours = TiltController::Create(p);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      for (int resolution : {30, 300, 3000}) {
        const CentroidSampling b = CentroidSamplingBound(p, spin, resolution);
        auto peer = Import(ToFll(p, spin, resolution));
        const Worst w = MaxDifferenceAtProbes(*ours, spin, *peer, resolution < 3000 ? 100000 : 300, rng);
        EXPECT_LE(w.diff, b.sampling_deg + b.tolerance_deg)
            << "trial " << trial << " " << ToString(spin) << " resolution " << resolution << " at z " << w.z << " s "
            << w.s;
        tightest = std::max(tightest, w.diff / (b.sampling_deg + b.tolerance_deg));
      }
    }
  }
  std::printf("[fuzzylite] largest |ours - fuzzylite| / bound at resolutions 30, 300, 3000: %.3g\n", tightest);
}

// The one gap the exporter cannot close: fuzzylite drops rules firing <= its macheps
// (1e-6) whatever the resolution. On a valid set with narrow input overlaps (the third of
// seed 20240611, backspin: Z_L and Z_ML cross at 0.058) an input 5e-7 of a ramp inside a
// foot moves fuzzylite by more than 0.01 deg; the bound T covers it, and
// fl::fuzzylite::setMachEps(1e-12) removes it.
TEST(FuzzyliteOracle, ItsMachEpsAloneCanMoveNarrowOverlapSetsBeyond0p01DegWithinBoundT) {
  test::RandomFuzzyParams gen(20240611);
  gen.Next();
  gen.Next();
  const FuzzyParams p = gen.Next();
  const SpinClass spin = SpinClass::kBack;
  const int resolution = 5000;  // the effect does not depend on it; keeps the test fast
  const CentroidSampling b = CentroidSamplingBound(p, spin, resolution);
  auto peer = Import(ToFll(p, spin, resolution));
  std::vector<double> near_feet;
  for (const MembershipSet& set : p.z_hp_cm.sets) {
    if (set.b > set.a) near_feet.push_back(set.a + 5e-7 * (set.b - set.a));
    if (set.d > set.c) near_feet.push_back(set.d - 5e-7 * (set.d - set.c));
  }
  const double default_eps = fl::fuzzylite::macheps();
  double worst = 0.0;
  for (double z : near_feet) {
    for (double s : test::ProbeInputs(p.For(spin).spin_per_s, true)) {
      const double as_shipped = Peer(*peer, z, s);
      fl::fuzzylite::setMachEps(1e-12);
      const double strict = Peer(*peer, z, s);
      fl::fuzzylite::setMachEps(default_eps);
      worst = std::max(worst, std::fabs(as_shipped - strict));
    }
  }
  std::printf("[fuzzylite] macheps 1e-6 vs 1e-12 at inputs 5e-7 inside a foot: up to %.3g deg (bound T %.3g deg)\n",
              worst, b.tolerance_deg);
  EXPECT_GT(worst, 0.01);
  EXPECT_LE(worst, b.tolerance_deg);
}

// Sets as tune-fuzzy leaves them: Ruspini partitions U0 = [min, min, p1, p2],
// Uk = [p(2k-1), p(2k), p(2k+1), p(2k+2)], U4 = [p7, p8, max, max] (lib/tune), here with
// the default partitions' gaps scaled by random factors e^N(0, 1.5) (asymmetric, shifted)
// and three neighbouring gaps squeezed to 0.1%, 0.3% or 1% of the universe each: a set or
// a ramp-core pair a few tenths of the unit wide (0.12 to 1.2 deg on the backspin tilt).
void Retune(FuzzyVariable& v, std::mt19937_64& rng) {
  const bool descending = v.sets[0].Centre() > v.sets[kFuzzySets - 1].Centre();
  auto in_order = [&](int k) -> MembershipSet& { return v.sets[static_cast<size_t>(descending ? 4 - k : k)]; };
  std::array<double, 10> p{};
  p[0] = v.min;
  for (int k = 0; k < 4; ++k) {
    p[static_cast<size_t>(2 * k + 1)] = in_order(k).c;
    p[static_cast<size_t>(2 * k + 2)] = in_order(k).d;
  }
  p[9] = v.max;
  std::array<double, 9> gap{};
  std::normal_distribution<double> logit(0.0, 1.5);
  double sum = 0.0;
  for (size_t i = 0; i < gap.size(); ++i) sum += (gap[i] = std::max(p[i + 1] - p[i], 1e-3) * std::exp(logit(rng)));
  const size_t first = std::uniform_int_distribution<size_t>(0, 6)(rng);
  auto squeezed = [first](size_t i) { return i >= first && i < first + 3; };
  double rest = sum;
  for (size_t i = first; i < first + 3; ++i) rest -= gap[i];
  const double range = v.max - v.min;
  const double narrow = std::array<double, 3>{0.001, 0.003, 0.01}[std::uniform_int_distribution<size_t>(0, 2)(rng)];
  for (size_t i = 0; i < gap.size(); ++i)
    gap[i] = squeezed(i) ? narrow * range : gap[i] / rest * (1.0 - 3.0 * narrow) * range;
  for (size_t i = 0; i < gap.size(); ++i) p[i + 1] = std::min(v.max, p[i] + gap[i]);
  p[9] = v.max;
  in_order(0) = {v.min, v.min, p[1], p[2]};
  for (int k = 1; k < 4; ++k)
    in_order(k) = {p[static_cast<size_t>(2 * k - 1)], p[static_cast<size_t>(2 * k)], p[static_cast<size_t>(2 * k + 1)],
                   p[static_cast<size_t>(2 * k + 2)]};
  in_order(4) = {p[7], p[8], v.max, v.max};
}

TEST(FuzzyliteOracle, TunedLookingSetsAgreeWithin0p01DegAtTheExportedResolution) {
  std::mt19937_64 rng(3);
  double worst_exported[2] = {0.0, 0.0};
  Before before[2];
  for (int variant = 0; variant < 8; ++variant) {
    FuzzyParams p = test::DefaultParams();
    Retune(p.z_hp_cm, rng);
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      Retune(p.For(spin).spin_per_s, rng);
      Retune(p.For(spin).tilt_deg, rng);
    }
    auto ours = TiltController::Create(p);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      const size_t c = spin == SpinClass::kTop ? 0 : 1;
      const CentroidSampling chosen = ChooseCentroidResolution(p, spin);
      auto peer = Import(ToFll(p, spin));
      const Worst w = MaxDifferenceAtProbes(*ours, spin, *peer, AffordablePairs(chosen.resolution), rng);
      EXPECT_LE(w.diff, 0.01) << "variant " << variant << " " << ToString(spin) << " at z " << w.z << " s " << w.s;
      EXPECT_LE(w.diff, chosen.sampling_deg + chosen.tolerance_deg) << "variant " << variant << " " << ToString(spin);
      worst_exported[c] = std::max(worst_exported[c], w.diff);
      auto at100 = Import(ToFll(p, spin, 100));
      before[c].Add(*ours, spin, *at100);
    }
  }
  for (size_t c = 0; c < 2; ++c)
    std::printf("[fuzzylite] tuned-looking sets, %s: max |ours - fuzzylite| = %.3g deg at the exported resolution; "
                "at Centroid 100 %s\n",
                c == 0 ? "topspin" : "backspin", worst_exported[c], before[c].Text().c_str());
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

TEST(FuzzyliteOracle, DefaultSetsAgreeWithinTheirBoundAtTheExportedResolution) {
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    const CentroidSampling chosen = ChooseCentroidResolution(p, spin);
    EXPECT_LE(chosen.sampling_deg, 1e-3);
    auto peer = Import(ToFll(p, spin));
    const double worst = MaxDifference(*ours, spin, *peer, 0.5, 0.0125);
    auto at100 = Import(ToFll(p, spin, 100));  // the state before the fix, for the record
    std::printf("[fuzzylite] %s, exported resolution %d: max |ours - fuzzylite| = %.3g deg over 85x73 grid "
                "(bound %.3g sampling + %.3g tolerance; %.3g deg at Centroid 100)\n",
                ToString(spin), chosen.resolution, worst, chosen.sampling_deg, chosen.tolerance_deg,
                MaxDifference(*ours, spin, *at100, 0.5, 0.0125));
    RecordProperty(std::string(ToString(spin)) + "_max_diff_exported_deg", std::to_string(worst));
    EXPECT_LE(worst, chosen.sampling_deg + chosen.tolerance_deg);
    EXPECT_LT(worst, 1e-3);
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

// The FIS holds our sets and rules: imported by fuzzylite, with the tilt Range put back
// from the evalfis grid's widened one to the universe, it agrees at resolution 10000.
TEST(FuzzyliteOracle, MatlabFisExportImportsAndAgreesInsideTheUniverse) {
  const FuzzyParams p = test::DefaultParams();
  auto ours = TiltController::Create(p);
  ASSERT_TRUE(ours.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    fl::FisImporter importer;
    std::unique_ptr<fl::Engine> engine(importer.fromString(ToFis(p, spin)));
    std::string why;
    ASSERT_TRUE(engine->isReady(&why)) << why;
    fl::OutputVariable* tilt = engine->getOutputVariable("tilt");
    const FuzzyVariable& universe = p.For(spin).tilt_deg;
    const double half_cell = 0.5 * (universe.max - universe.min) / ChooseCentroidResolution(p, spin).resolution;
    EXPECT_DOUBLE_EQ(tilt->getMinimum(), universe.min - half_cell);
    EXPECT_DOUBLE_EQ(tilt->getMaximum(), universe.max + half_cell);
    tilt->setRange(universe.min, universe.max);
    auto* centroid = dynamic_cast<fl::IntegralDefuzzifier*>(tilt->getDefuzzifier());
    ASSERT_NE(centroid, nullptr);
    centroid->setResolution(10000);
    double worst = 0.0;
    for (double z = 10.0; z <= 40.0; z += 2.5)
      for (double s = 0.15; s <= 0.85 + 1e-9; s += 0.05)
        worst = std::max(worst, std::fabs(ours->Evaluate(spin, z, s).tilt_deg - Peer(*engine, z, s)));
    EXPECT_LT(worst, 1e-5) << ToString(spin);
  }
}

// MATLAB's evalfis centroid: the aggregate at NumSamplePoints evenly spaced points of the
// output Range, both ends included, then sum(x mu) / sum(mu) (MathWorks' evalfis and
// defuzz documentation); here on fuzzylite's aggregate of the imported FIS.
double EvalfisTilt(fl::Engine& engine, double z, double s, int points) {
  Peer(engine, z, s);  // fills the aggregate
  const fl::OutputVariable* out = engine.getOutputVariable("tilt");
  const double lo = out->getMinimum(), step = (out->getMaximum() - lo) / (points - 1);
  double area = 0.0, moment = 0.0;
  for (int i = 0; i < points; ++i) {
    const double x = lo + i * step, mu = out->fuzzyOutput()->membership(x);
    area += mu;
    moment += mu * x;
  }
  return moment / area;
}

TEST(FuzzyliteOracle, FisSampledAsEvalfisDoesAgreesWithinTheBoundAtTheNamedSamplePoints) {
  test::RandomFuzzyParams gen(5);
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 8; ++trial) {
    const FuzzyParams p = trial == 0 ? test::DefaultParams() : gen.Next();
    auto ours = TiltController::Create(p);
    ASSERT_TRUE(ours.ok());
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      const CentroidSampling chosen = ChooseCentroidResolution(p, spin);
      const std::string fis = ToFis(p, spin);
      const int points = chosen.resolution + 2;
      EXPECT_NE(fis.find("evalfisOptions('NumSamplePoints', " + std::to_string(points) + ")"), std::string::npos);
      std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromString(fis));
      std::string why;
      ASSERT_TRUE(engine->isReady(&why)) << why;
      const std::vector<double> zs = test::ProbeInputs(p.z_hp_cm, false);
      const std::vector<double> ss = test::ProbeInputs(p.For(spin).spin_per_s, true);
      double worst = 0.0;
      for (int k = 0; k < 40; ++k) {
        const double z = p.z_hp_cm.Clamp(zs[rng() % zs.size()]);  // FIS has no lock-range
        const double s = p.For(spin).spin_per_s.Clamp(ss[rng() % ss.size()]);
        worst = std::max(worst, std::fabs(ours->Evaluate(spin, z, s).tilt_deg - EvalfisTilt(*engine, z, s, points)));
      }
      EXPECT_LE(worst, chosen.sampling_deg + chosen.tolerance_deg) << "trial " << trial << " " << ToString(spin);
      EXPECT_LE(worst, 0.01) << "trial " << trial << " " << ToString(spin);
    }
  }
}

}  // namespace
}  // namespace spinstrike
