#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

RigConfig DefaultRig() {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  EXPECT_TRUE(s.ok());
  return s->rig;
}

cv::Mat ToCv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

TEST(PinholeCamera, ProjectionMatchesCvProjectPoints) {
  RigConfig rig = DefaultRig();
  rig.left.distortion = {-0.2, 0.1, 0.001, -0.002, 0.03, 0.01, -0.02, 0.005};  // rational model too
  for (const CameraConfig& cfg : {rig.left, rig.right}) {
    const PinholeCamera cam = PinholeCamera::FromConfig(cfg, 1280, 1024);
    std::vector<cv::Point3d> pts;
    for (double x = -70; x <= 70; x += 35)
      for (double y = -40; y <= 280; y += 40)
        for (double z = 0; z <= 60; z += 20) pts.emplace_back(x, y, z);
    cv::Mat rvec;
    cv::Rodrigues(ToCv(cam.R_cam_from_world), rvec);
    const cv::Vec3d tvec(cam.t_cam_from_world_cm.x(), cam.t_cam_from_world_cm.y(), cam.t_cam_from_world_cm.z());
    std::vector<cv::Point2d> cv_px;
    cv::projectPoints(pts, rvec, tvec, ToCv(cam.K), cv::Mat(cfg.distortion), cv_px);
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d uv = cam.Project({pts[i].x, pts[i].y, pts[i].z});
      EXPECT_NEAR(uv.x(), cv_px[i].x, 1e-6);
      EXPECT_NEAR(uv.y(), cv_px[i].y, 1e-6);
    }
  }
}

TEST(PinholeCamera, DefaultRigSeesTheWholeTableAndTheHittingPlane) {
  const StereoRig rig = MakeRig(DefaultRig());
  for (double x : {-76.0, 0.0, 76.0})
    for (double y : {-42.0, 0.0, 137.0, 274.0}) {
      EXPECT_TRUE(rig.left.Sees({x, y, 2.0}, 2.0)) << x << "," << y;
      EXPECT_TRUE(rig.right.Sees({x, y, 2.0}, 2.0)) << x << "," << y;
    }
  EXPECT_FALSE(rig.left.Sees({0, -300, 100}, 2.0));  // behind the camera
}

TEST(StereoRig, CalibrationMapsLeftCameraPointsIntoTheRightCamera) {
  const StereoRig rig = MakeRig(DefaultRig());
  const StereoCalibration c = rig.ToCalibration();
  const Eigen::Vector3d p(12.0, 80.0, 25.0);
  const Eigen::Vector3d pl = rig.left.ToCamera(p), pr = rig.right.ToCamera(p);
  cv::Mat x = c.R * (cv::Mat_<double>(3, 1) << pl.x(), pl.y(), pl.z()) + c.T;
  EXPECT_NEAR(x.at<double>(0), pr.x(), 1e-9);
  EXPECT_NEAR(x.at<double>(2), pr.z(), 1e-9);
  cv::Mat w = c.R_world * (cv::Mat_<double>(3, 1) << pl.x(), pl.y(), pl.z()) + c.t_world_cm;
  EXPECT_NEAR(w.at<double>(0), p.x(), 1e-9);
  EXPECT_NEAR(w.at<double>(1), p.y(), 1e-9);
  EXPECT_NEAR(w.at<double>(2), p.z(), 1e-9);
  EXPECT_NEAR(cv::norm(c.T), 100.0, 1e-9);  // the default baseline
}

TEST(PinholeCamera, ApparentRadiusShrinksWithDistance) {
  const StereoRig rig = MakeRig(DefaultRig());
  const double near_px = rig.left.ApparentRadiusPx({0, -42, 30}, 2.0);
  const double far_px = rig.left.ApparentRadiusPx({0, 274, 30}, 2.0);
  EXPECT_GT(near_px, 2.0 * far_px);
  EXPECT_NEAR(near_px, 1104.25 * 2.0 / rig.left.ToCamera({0, -42, 30}).norm(), 0.01);
}

}  // namespace
}  // namespace spinstrike
