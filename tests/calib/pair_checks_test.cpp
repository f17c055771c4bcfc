// Mistakes in the input are found and named: swapped pairs, reversed corner orders, an
// exchanged rig, outlier views, too few views; and the world frame from a table board.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>

#include "spinstrike/calib.hpp"
#include "synthetic.hpp"

namespace {

using namespace spinstrike;
using namespace spinstrike::calib;

const Board kBoard{9, 6, 4.0};

CalibrationOptions Fast() {
  CalibrationOptions o;
  o.cross_validate = false;
  o.covariance = false;
  return o;
}

// Largest difference of the camera matrices and T from a calibration of the clean views.
double DifferenceFromClean(const synth::SyntheticSet& clean, const cv::Size size, const StereoCalibration& c) {
  auto ref = CalibrateStereo(clean.views, kBoard, size, Fast());
  EXPECT_TRUE(ref.ok());
  return std::max({cv::norm(c.K1 - ref->calibration.K1, cv::NORM_INF), cv::norm(c.K2 - ref->calibration.K2, cv::NORM_INF),
                   cv::norm(c.T - ref->calibration.T, cv::NORM_INF)});
}

TEST(PairChecks, SwappedPairIsNamedAndSwappedBack) {
  const synth::SyntheticRig rig;
  const auto clean = synth::MakeViews(rig, kBoard, 15, 0.1, 31);
  auto set = clean;
  std::swap(set.views[3].left, set.views[3].right);
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_NE(s->views[3].note.find("exchanged"), std::string::npos) << s->views[3].note;
  EXPECT_FALSE(s->views[3].dropped);
  EXPECT_LT(DifferenceFromClean(clean, rig.size, s->calibration), 1e-4);
  EXPECT_LT(s->calibration.rms_px, 0.2);
}

TEST(PairChecks, ReversedCornerOrderInOneImageIsNamedAndReordered) {
  const synth::SyntheticRig rig;
  const auto clean = synth::MakeViews(rig, kBoard, 15, 0.1, 32);
  auto set = clean;
  std::reverse(set.views[5].right.begin(), set.views[5].right.end());
  std::reverse(set.views[9].left.begin(), set.views[9].left.end());
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_NE(s->views[5].note.find("reordered"), std::string::npos) << s->views[5].note;
  EXPECT_NE(s->views[9].note.find("reordered"), std::string::npos) << s->views[9].note;
  EXPECT_LT(s->calibration.rms_px, 0.2);
  EXPECT_LT(DifferenceFromClean(clean, rig.size, s->calibration), 1e-4);
}

TEST(PairChecks, AllSwappedRigIsAnErrorSayingLeftAndRightAreExchanged) {
  const synth::SyntheticRig rig;
  auto set = synth::MakeViews(rig, kBoard, 12, 0.1, 33);
  for (auto& v : set.views) std::swap(v.left, v.right);
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("exchanged"), std::string::npos) << s.error().message;
}

TEST(PairChecks, OutlierViewIsFlaggedAndDroppedUnlessKept) {
  const synth::SyntheticRig rig;
  auto set = synth::MakeViews(rig, kBoard, 15, 0.1, 34);
  cv::RNG rng(5);
  for (auto& p : set.views[7].left) p += cv::Point2f(float(rng.gaussian(1.5)), float(rng.gaussian(1.5)));
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->views[7].outlier);
  EXPECT_TRUE(s->views[7].dropped);
  EXPECT_EQ(s->views_used, 14);
  int flagged = 0;
  for (const auto& v : s->views) flagged += v.outlier ? 1 : 0;
  EXPECT_EQ(flagged, 1);
  EXPECT_LT(s->calibration.rms_px, 0.16);
  CalibrationOptions keep = Fast();
  keep.keep_outliers = true;
  auto k = CalibrateStereo(set.views, kBoard, rig.size, keep);
  ASSERT_TRUE(k.ok());
  EXPECT_TRUE(k->views[7].outlier);
  EXPECT_FALSE(k->views[7].dropped);
  EXPECT_EQ(k->views_used, 15);
}

TEST(PairChecks, TooFewViewsIsAnErrorNamingTheMinimum) {
  const synth::SyntheticRig rig;
  auto set = synth::MakeViews(rig, kBoard, 3, 0.1, 35);
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("at least 4"), std::string::npos) << s.error().message;
}

TEST(WorldFrame, BoardOnTheTableGivesTheLeftCamerasPoseInTheWorld) {
  const synth::SyntheticRig rig;
  auto set = synth::MakeViews(rig, kBoard, 15, 0.1, 36);
  auto s = CalibrateStereo(set.views, kBoard, rig.size, Fast());
  ASSERT_TRUE(s.ok());
  // Left camera behind the robot end looking along +Y and 35 deg down, at 100 cm height.
  const double t = DegToRad(35.0);
  const cv::Matx33d R_cam_from_world(1, 0, 0, 0, -std::sin(t), -std::cos(t), 0, std::cos(t), -std::sin(t));
  const cv::Vec3d c_world(-10.0, -120.0, 100.0);
  const cv::Vec3d t_cam_from_world = -(R_cam_from_world * c_world);
  // Board face up, origin at (-25, 20) cm, yaw 5 deg.
  const WorldBoard placement{-25.0, 20.0, 5.0};
  const double a = DegToRad(placement.yaw_deg);
  const cv::Matx33d R_wb(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
  std::vector<cv::Point3f> cam_pts;
  for (const auto& p : kBoard.ObjectPoints()) {
    const cv::Vec3d w = R_wb * cv::Vec3d(p.x, p.y, p.z) + cv::Vec3d(placement.origin_x_cm, placement.origin_y_cm, 0);
    const cv::Vec3d c = R_cam_from_world * w + t_cam_from_world;
    cam_pts.emplace_back(float(c[0]), float(c[1]), float(c[2]));
  }
  std::vector<cv::Point2f> l, r;
  cv::projectPoints(cam_pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), rig.K1, synth::ToMat(rig.D1), l);
  cv::Vec3d rig_r;
  cv::Rodrigues(rig.R, rig_r);
  cv::projectPoints(cam_pts, rig_r, rig.T, rig.K2, synth::ToMat(rig.D2), r);
  std::reverse(l.begin(), l.end());  // as a detector may return them
  StereoCalibration cal = s->calibration;
  double rms = 0.0;
  ASSERT_TRUE(SetWorldFrame(cal, kBoard, l, r, placement, &rms).ok());
  EXPECT_LT(rms, 0.1);
  const cv::Matx33d R_world(cal.R_world);
  const cv::Vec3d t_world(cal.t_world_cm);
  cv::Vec3d d;
  cv::Rodrigues(R_world * R_cam_from_world, d);  // world_from_cam * cam_from_world = I
  EXPECT_LT(RadToDeg(cv::norm(d)), 0.1);
  EXPECT_LT(cv::norm(t_world - c_world), 0.5);
}

}  // namespace
