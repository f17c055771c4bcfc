// Rendered ball frames against the simulator's geometric truth: the ball's image centre
// and size against PinholeCamera::Project / ApparentRadiusPx, still and motion-blurred.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "../common/rendered_rig.hpp"
#include "spinstrike/render.hpp"

namespace spinstrike {
namespace {

using Shared = test::RenderedRig;
const Shared& Rig() { return test::PaperRenderedRig(); }

// What a colour detector with a background model measures. The ball pixels are found by
// colour alone (orange: red well above green and blue); each pixel's ball coverage c is
// unmixed from pixel - background = a * orange - c * background (any shading a), and the
// blob's centre is the coverage-weighted centroid. Also the centroid of the c > 0.5 mask.
struct Blob {
  bool found = false;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero(), mask_centroid = Eigen::Vector2d::Zero();
  double area = 0;  // sum of coverage, px^2
};

Blob Measure(const cv::Mat& image, const cv::Mat& background, const cv::Vec3d& orange) {
  cv::Mat mask(image.size(), CV_8U);
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      mask.at<uchar>(v, u) = (p[2] > p[1] + 40 && p[2] > p[0] + 60) ? 255 : 0;
    }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids);
  int best = -1;
  for (int i = 1; i < n; ++i)
    if (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  Blob b;
  if (best < 0) return b;
  cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
               stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  box = cv::Rect(box.x - 4, box.y - 4, box.width + 8, box.height + 8) & cv::Rect(0, 0, image.cols, image.rows);
  double sw = 0, su = 0, sv = 0, mw = 0, mu = 0, mv = 0;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u) {
      const cv::Vec3f bg = background.at<cv::Vec3f>(v, u);
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      Eigen::Matrix<double, 3, 2> A;
      Eigen::Vector3d d;
      for (int k = 0; k < 3; ++k) {
        A(k, 0) = orange[k];
        A(k, 1) = -bg[k];
        d(k) = p[k] - bg[k];
      }
      const Eigen::Vector2d x = A.colPivHouseholderQr().solve(d);
      const double c = std::clamp(x(1), 0.0, 1.0);
      sw += c;
      su += c * u;
      sv += c * v;
      if (c > 0.5) {
        mw += 1;
        mu += u;
        mv += v;
      }
    }
  b.found = sw > 0 && mw > 0;
  b.centroid = {su / sw, sv / sw};
  b.mask_centroid = {mu / mw, mv / mw};
  b.area = sw;
  return b;
}

// Area in px^2 of the sphere's exact outline: its tangent circle projected through the
// distorted camera model (an ellipse off-axis, not pi r^2).
double SilhouetteArea(const PinholeCamera& cam, const Eigen::Vector3d& p_world, double r_cm) {
  const Eigen::Vector3d c = cam.ToCamera(p_world);
  const double D = c.norm();
  const Eigen::Vector3d axis = c / D;
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const Eigen::Vector3d centre = c - (r_cm * r_cm / D) * axis;
  const double rho = r_cm * std::sqrt(1 - r_cm * r_cm / (D * D));
  std::vector<cv::Point2f> outline;
  for (int k = 0; k < 256; ++k) {
    const double phi = 2 * kPi * k / 256;
    const Eigen::Vector2d uv = cam.ProjectCamera(centre + rho * (std::cos(phi) * e1 + std::sin(phi) * e2));
    outline.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  return cv::contourArea(outline);
}

TEST(CameraRenderer, RayTableReprojectsToItsPixelAtSubPixelPositions) {
  const Shared& s = Rig();
  double worst = 0;
  for (double v = 0.3; v < 1024; v += 97.7)
    for (double u = 0.2; u < 1280; u += 101.3) {
      const Eigen::Vector2d x = s.left->RayAt(u, v);
      ASSERT_TRUE(x.allFinite());
      worst = std::max(worst, (s.rig.left.ProjectCamera({x.x(), x.y(), 1.0}) - Eigen::Vector2d(u, v)).norm());
    }
  EXPECT_LT(worst, 1e-3) << "bilinear ray table vs the camera model, px";
}

TEST(CameraRenderer, StillBallCentreAndSizeMatchTheProjectedTruth) {
  const Shared& s = Rig();
  const double r_cm = MToCm(s.scenario.ball.radius_m);
  int n = 0;
  double worst = 0, worst_mask = 0, sum2 = 0, worst_area = 0;
  std::uint64_t seed = 1;
  for (double x : {-60.0, 0.0, 55.0})
    for (double y : {15.0, 90.0, 180.0, 260.0})
      for (double z : {12.0, 45.0}) {
        const Eigen::Vector3d p(x, y, z);
        for (int cam = 0; cam < 2; ++cam) {
          const CameraRenderer& r = cam == 0 ? *s.left : *s.right;
          if (!r.camera().Sees(p, r_cm)) continue;
          const cv::Mat img = r.RenderBall({p}, 1, r_cm, ++seed);
          const Blob b = Measure(img, r.background(), s.options.ball_bgr);
          ASSERT_TRUE(b.found) << p.transpose();
          const Eigen::Vector2d truth = r.camera().Project(p);
          const double e = (b.centroid - truth).norm();
          worst = std::max(worst, e);
          worst_mask = std::max(worst_mask, (b.mask_centroid - truth).norm());
          worst_area = std::max(worst_area, std::abs(b.area / SilhouetteArea(r.camera(), p, r_cm) - 1));
          sum2 += e * e;
          ++n;
        }
      }
  ASSERT_GT(n, 30);
  std::printf("still ball, %d views: centroid error rms %.3f max %.3f px; c>0.5 mask centroid max %.3f px; "
              "area vs the outline worst %.1f%%\n", n, std::sqrt(sum2 / n), worst, worst_mask, 100 * worst_area);
  EXPECT_LT(worst, 0.3);
  EXPECT_LT(worst_mask, 0.3);
  EXPECT_LT(worst_area, 0.05);  // includes clamped noise around the blob
}

TEST(CameraRenderer, MotionBlurredBallCentresOnTheExposureMidpoint) {
  const Shared& s = Rig();
  Rng rng(7);
  const SimulatedThrow th = LaunchThrow(s.scenario, rng, 0.0);
  const double r_cm = MToCm(s.scenario.ball.radius_m), e_ms = s.options.exposure_ms;
  int n = 0;
  double worst = 0, sum2 = 0, longest = 0;
  for (double t = 40; t + e_ms < th.t_end_ms(); t += 1000.0 / 60.0) {
    const auto mid = ExposureSamples(&th, t + e_ms / 2, 0.0, 1);
    const auto ends = ExposureSamples(&th, t - e_ms / 2, 2 * e_ms, 2);
    ASSERT_EQ(mid.size(), 1u);
    ASSERT_EQ(ends.size(), 2u);
    if (!s.rig.left.Sees(ends[0], r_cm) || !s.rig.left.Sees(ends[1], r_cm)) continue;
    const cv::Mat img = s.left->RenderBall(ExposureSamples(&th, t, e_ms, s.options.motion_samples),
                                           s.options.motion_samples, r_cm, 100 + n);
    const Blob b = Measure(img, s.left->background(), s.options.ball_bgr);
    ASSERT_TRUE(b.found) << "t = " << t;
    const double err = (b.centroid - s.rig.left.Project(mid[0])).norm();
    longest = std::max(longest, (s.rig.left.Project(ends[1]) - s.rig.left.Project(ends[0])).norm());
    worst = std::max(worst, err);
    sum2 += err * err;
    ++n;
  }
  ASSERT_GT(n, 20);
  std::printf("blurred ball, %d frames (streaks up to %.1f px): centroid vs exposure midpoint rms %.3f max %.3f px\n",
              n, longest, std::sqrt(sum2 / n), worst);
  EXPECT_GT(longest, 3.0) << "the exposure should smear a served ball visibly";
  EXPECT_LT(worst, 0.3);
}

TEST(CameraRenderer, SameSeedGivesTheSameBytesAndAnotherSeedDoesNot) {
  const Shared& s = Rig();
  auto again = CameraRenderer::Create(s.rig.left, s.scenario.geometry, s.options);
  ASSERT_TRUE(again.ok());
  const std::vector<Eigen::Vector3d> ball{{3, 120, 30}, {3, 118, 30.5}};
  const cv::Mat a = s.left->RenderBall(ball, 4, 2.0, 42), b = again->RenderBall(ball, 4, 2.0, 42);
  const cv::Mat c = s.left->RenderBall(ball, 4, 2.0, 43);
  ASSERT_EQ(a.total() * a.elemSize(), b.total() * b.elemSize());
  EXPECT_EQ(0, std::memcmp(a.data, b.data, a.total() * a.elemSize()));
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(CameraRenderer, NoiseHasTheRequestedSigma) {
  const Shared& s = Rig();
  const cv::Mat img = s.left->RenderBall({}, 1, 2.0, 9);
  cv::Mat diff;
  img.convertTo(diff, CV_32FC3);
  diff -= s.left->background();
  // Bright, unclipped region: the wall at the top of the image.
  cv::Scalar mean, sd;
  cv::meanStdDev(diff(cv::Rect(100, 20, 1000, 200)), mean, sd);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(sd[k], std::hypot(s.options.noise_sd, 1 / std::sqrt(12.0)), 0.1);  // plus rounding
    EXPECT_NEAR(mean[k], 0.0, 0.05);
  }
}

TEST(CameraRenderer, BadSettingsAreRejectedNamingTheFlag) {
  const Shared& s = Rig();
  RenderOptions o = s.options;
  o.noise_sd = -1;
  auto r = CameraRenderer::Create(s.rig.left, s.scenario.geometry, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("--render-noise"), std::string::npos) << r.error().message;
  o = s.options;
  o.exposure_ms = 30;
  ASSERT_EQ(o.Validate().size(), 1u);
  EXPECT_EQ(o.Validate()[0].rfind("cameras.exposure_ms", 0), 0u);
  EXPECT_FALSE(RenderModeFromString("movie").ok());
}

}  // namespace
}  // namespace spinstrike
