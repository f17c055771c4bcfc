// The detector on frames of the real renderer (lib/render: Lambert-shaded, motion-blurred,
// anti-aliased ball over the textured table scene, sensor noise) against the projection of
// the simulator's true ball position at each exposure's midpoint — truth the detector never
// sees. A few throws per camera, tracked as the extraction tracks them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "../common/rendered_rig.hpp"
#include "spinstrike/render.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace {

using Rig = test::RenderedRig;
const Rig& TheRig() { return test::PaperRenderedRig(); }

struct Figures {
  int visible = 0, found = 0;
  double sum = 0, max = 0;
  double along_light = 0;  // signed error toward the light (the shading bias), summed
  double mean() const { return found ? sum / found : NAN; }
  double light_bias() const { return found ? along_light / found : NAN; }
};

// Tracks `throws` served balls (seeded) in one camera at 60 fps over each whole flight;
// counts frames where the whole blurred ball is inside the image.
Figures Measure(CentreMethod method, int cam, int throws, std::uint64_t seed, bool verbose) {
  const Rig& s = TheRig();
  const PinholeCamera& c = cam == 0 ? s.rig.left : s.rig.right;
  const CameraRenderer& renderer = cam == 0 ? *s.left : *s.right;
  const double r_cm = MToCm(s.scenario.ball.radius_m), e_ms = s.options.exposure_ms;
  const int n_sub = s.options.motion_samples;
  DetectorOptions config;
  config.centre_method = method;
  Figures f;
  Rng rng(seed);
  for (int k = 0; k < throws; ++k) {
    const SimulatedThrow th = LaunchThrow(s.scenario, rng, 0.0);
    BallTracker tracker(config);
    int frame = 0;
    for (double t = 0; t + e_ms < th.t_end_ms(); t += 1000.0 / 60.0, ++frame) {
      const auto mid = ExposureSamples(&th, t + e_ms / 2, 0.0, 1);
      if (mid.empty() || !c.Sees(mid[0], r_cm)) continue;
      const Eigen::Vector2d uv = c.Project(mid[0]);
      // The whole blurred ball: radius + half the streak over the exposure + 1 px.
      const auto ends = ExposureSamples(&th, t - e_ms / 2, 2 * e_ms, 2);
      const double streak = ends.size() == 2 ? (c.Project(ends[1]) - c.Project(ends[0])).norm() : 0.0;
      const double r = c.ApparentRadiusPx(mid[0], r_cm) + 0.5 * streak + 1.0;
      const cv::Mat img = renderer.RenderBall(ExposureSamples(&th, t, e_ms, n_sub), n_sub, r_cm,
                                              seed * 1000 + static_cast<std::uint64_t>(k * 100 + frame));
      const Detection d = tracker.Track(img, t);
      const bool inside = uv.x() - r >= 0 && uv.x() + r <= c.width - 1 && uv.y() - r >= 0 && uv.y() + r <= c.height - 1;
      if (!inside) continue;
      ++f.visible;
      if (!d.found) {
        if (verbose) std::printf("  cam %d throw %d frame %d: missed (%s)\n", cam, k, frame, ToString(d.status));
        continue;
      }
      ++f.found;
      const double du = d.u_px - uv.x(), dv = d.v_px - uv.y();
      const double e = std::hypot(du, dv);
      f.sum += e;
      f.max = std::max(f.max, e);
      // The light's direction in the image at the ball.
      const Eigen::Vector2d l_img = (c.Project(mid[0] + 0.5 * s.options.light_dir_world.normalized()) - uv).normalized();
      f.along_light += du * l_img.x() + dv * l_img.y();
      if (verbose) {
        // The exposure's mean projection (what a centroid measures on a bent path).
        Eigen::Vector2d avg = Eigen::Vector2d::Zero();
        const auto subs = ExposureSamples(&th, t, e_ms, n_sub);
        for (const auto& p : subs) avg += c.Project(p);
        avg /= static_cast<double>(subs.size());
        std::printf("  cam %d throw %d frame %2d: r %.2f blur %.1f@%4.0f  err (%+.3f, %+.3f) |%.3f| along light %+.3f"
                    "  vs mean projection |%.3f| z %.1f\n",
                    cam, k, frame, d.radius_px, d.streak_px, d.streak_angle_deg, du, dv, e,
                    du * l_img.x() + dv * l_img.y(), std::hypot(d.u_px - avg.x(), d.v_px - avg.y()), mid[0].z());
      }
    }
  }
  return f;
}

bool Verbose() { return std::getenv("SPINSTRIKE_VISION_VERBOSE") != nullptr; }

// Before the shading-aware unmixing the soft-moment centre sat ~0.5 px toward the light
// (mean 0.54 px here); now ~0.07 px. The bounce frame is the largest error (~0.6 px): on a
// bent path the blurred ball's centroid is the exposure's mean position, not its midpoint.
TEST(RenderedFrames, SoftMomentCentreHasNoShadingBiasAgainstTheProjectedTruth) {
  for (int cam = 0; cam < 2; ++cam) {
    const Figures f = Measure(CentreMethod::kSoftMoments, cam, 2, 21, Verbose());
    std::printf("%s camera, soft moments: found %d/%d, centre error mean %.3f max %.3f px, toward the light %+.3f px\n",
                cam == 0 ? "left" : "right", f.found, f.visible, f.mean(), f.max, f.light_bias());
    ASSERT_GT(f.visible, 40);
    EXPECT_GE(f.found, f.visible - 1);
    EXPECT_LT(f.mean(), 0.15);
    EXPECT_LT(std::abs(f.light_bias()), 0.1);
    EXPECT_LT(f.max, 1.0);
  }
}

}  // namespace
}  // namespace spinstrike
