// The paper scenario's stereo rig as the renderer draws it (configs/paper-scenario.yml,
// spinstrike_render): loaded once per test binary, for tests that render frames.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "spinstrike/render.hpp"

namespace spinstrike::test {

struct RenderedRig {
  Scenario scenario;
  StereoRig rig;
  RenderOptions options;
  std::optional<CameraRenderer> left, right;
};

inline const RenderedRig& PaperRenderedRig() {
  static const RenderedRig shared = [] {
    RenderedRig s;
    auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    EXPECT_TRUE(sc.ok());
    s.scenario = *sc;
    s.rig = MakeRig(s.scenario.rig);
    s.options.exposure_ms = s.scenario.rig.exposure_ms;
    auto l = CameraRenderer::Create(s.rig.left, s.scenario.geometry, s.options);
    auto r = CameraRenderer::Create(s.rig.right, s.scenario.geometry, s.options);
    EXPECT_TRUE(l.ok() && r.ok());
    s.left.emplace(std::move(*l));
    s.right.emplace(std::move(*r));
    return s;
  }();
  return shared;
}

}  // namespace spinstrike::test
