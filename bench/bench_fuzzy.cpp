// One tilt inference: our exact-centroid controller vs fuzzylite 6 at its default
// Centroid resolution (100), same engine (exported FLL), same inputs, same process.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <memory>

#include "spinstrike/fuzzy.hpp"
#include "spinstrike/params.hpp"

namespace {

const std::string kDefault = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/fuzzy-default.yml";

// Inputs that fire 2x2 rules (between set centres) and a few edge cases.
constexpr double kZ[] = {27.3, 18.1, 33.9, 22.5, 12.0, 41.0, 29.6, 24.2};
constexpr double kS[] = {0.44, 0.31, 0.58, 0.69, 0.20, 0.52, 0.90, 0.41};

const spinstrike::TiltController& Ours() {
  static const spinstrike::TiltController ctl = *spinstrike::TiltController::Create(*spinstrike::LoadFuzzyParams(kDefault));
  return ctl;
}

void BM_SpinstrikeExactCentroid(benchmark::State& state) {
  const auto spin = static_cast<spinstrike::SpinClass>(state.range(0));
  const auto& ctl = Ours();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ctl.Evaluate(spin, kZ[i & 7], kS[i & 7]));
    ++i;
  }
}
BENCHMARK(BM_SpinstrikeExactCentroid)->Arg(0)->Arg(1)->ArgName("back");

void BM_FuzzyliteCentroid(benchmark::State& state) {
  const auto spin = static_cast<spinstrike::SpinClass>(state.range(0));
  fl::FllImporter importer;
  std::unique_ptr<fl::Engine> engine(importer.fromString(spinstrike::ToFll(Ours().params(), spin, static_cast<int>(state.range(1)))));
  fl::InputVariable* z = engine->getInputVariable("z_hp");
  fl::InputVariable* s = engine->getInputVariable("spin");
  fl::OutputVariable* tilt = engine->getOutputVariable("tilt");
  size_t i = 0;
  for (auto _ : state) {
    z->setValue(kZ[i & 7]);
    s->setValue(kS[i & 7]);
    engine->process();
    benchmark::DoNotOptimize(tilt->getValue());
    ++i;
  }
}
BENCHMARK(BM_FuzzyliteCentroid)->Args({0, 100})->Args({1, 100})->ArgNames({"back", "resolution"});

}  // namespace

BENCHMARK_MAIN();
