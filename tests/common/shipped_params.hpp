// RuntimeParams from the shipped configs/ (the paper's Eq. 9-12 regressors, the default
// fuzzy sets, the robot), for tests and benchmarks that need a working controller without
// a training run. A shipped file that does not load is a broken checkout: it aborts with
// the loader's message (a test or benchmark cannot go on without it).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "spinstrike/params.hpp"
#include "spinstrike/runtime.hpp"

namespace spinstrike::test {

template <typename T>
T ShippedOrDie(Result<T> r, const char* what) {
  if (!r.ok()) {
    std::fprintf(stderr, "shipped %s does not load: %s\n", what, r.error().message.c_str());
    std::abort();
  }
  return std::move(*r);
}

inline RuntimeParams ShippedRuntimeParams(PredictorKind primary = PredictorKind::kPaper, bool refine = true,
                                          bool all_predictors = true) {
  const std::string configs = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/";
  RuntimeParams p;
  p.regressors = ShippedOrDie(LoadRegressors(configs + "paper-regressors.yml"), "paper-regressors.yml").regs;
  p.regressors.primary = primary;
  p.fuzzy = ShippedOrDie(LoadFuzzyParams(configs + "fuzzy-default.yml"), "fuzzy-default.yml");
  p.robot = ShippedOrDie(LoadRobotParams(configs + "robot.yml"), "robot.yml");
  p.refine = refine;
  p.all_predictors = all_predictors;
  return p;
}

// The runtime parameters evaluate-dataset runs `regs` with by default: the shipped fuzzy sets
// and robot, the built-in extraction settings at regs' feature point, every predictor.
inline RuntimeParams EvaluationParams(const Regressors& regs, bool refine = true) {
  RuntimeParams p = ShippedRuntimeParams(regs.primary, refine, /*all_predictors=*/true);
  p.regressors = regs;
  ExtractionOptions extract;
  extract.features.point = regs.feature_point;
  UseExtractionOptions(extract, &p);
  return p;
}

}  // namespace spinstrike::test
