// The continuous-time fit against synthetic truth the code does not see: flights of the
// project's ball model through four free-running cameras with their own rates, phases,
// clock offsets, timing jitter, pixel noise and stray detections.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "synthetic_rig.hpp"

namespace spinstrike {
namespace {

const std::vector<test::SyntheticCamera> kCameras = {
    {170.0, 0.3, 0.0, 0.05}, {165.0, 2.1, -4.5, 0.05}, {175.0, 4.4, 2.0, 0.05}, {160.0, 1.0, 1.2, 0.05}};

// RMS and max distance (cm) between the fitted tracks and the truth at their inlier times.
struct TruthError {
  double rms_cm = 0, max_cm = 0;
  int tracks_matched = 0;
};
// The fit's clock is the reference camera's: truth time = fit time + its true offset.
TruthError CompareWithTruth(const TrackFit& fit, const test::SyntheticLog& s, double ref_offset_ms = 0.0) {
  TruthError e;
  double sum = 0;
  long n = 0;
  for (const FittedTrack& t : fit.tracks) {
    for (const test::SyntheticFlight& f : s.flights) {
      const double overlap = std::min(t.t_last_ms, f.t_ms.back()) - std::max(t.t_first_ms, f.t_ms.front());
      if (overlap < 0.5 * (t.t_last_ms - t.t_first_ms)) continue;
      ++e.tracks_matched;
      for (double tm : t.inlier_t_ms) {
        if (!t.Covers(tm)) return {INFINITY, INFINITY, 0};  // every inlier lies on the fitted span
        const double d = (t.Position(tm) - f.Position(tm + ref_offset_ms)).norm();
        sum += d * d;
        ++n;
        e.max_cm = std::max(e.max_cm, d);
      }
    }
  }
  e.rms_cm = n ? std::sqrt(sum / static_cast<double>(n)) : INFINITY;
  return e;
}

TEST(TrackFit, RecoversFlightsAndClockOffsetsOfThreeFreeRunningCameras) {
  const RigGeometry rig = test::LfgLikeRig(3);
  const test::SyntheticLog s = test::MakeLog(rig, kCameras, test::FourFlights(), 0.5, 30);
  auto fit = FitTracks(s.log, rig, TrackOptions{});
  ASSERT_TRUE(fit) << fit.error().message;
  ASSERT_EQ(fit->tracks.size(), 4u) << fit->summary.BriefReport();
  const TruthError e = CompareWithTruth(*fit, s);
  EXPECT_EQ(e.tracks_matched, 4);
  EXPECT_LT(e.rms_cm, 0.2) << fit->summary.BriefReport();
  // Offsets relative to the first camera (fixed at the rig's 0, its true offset).
  EXPECT_NEAR(fit->summary.time_offset_ms[1], -4.5, 0.1);
  EXPECT_NEAR(fit->summary.time_offset_ms[2], 2.0, 0.1);
  // The serve bounces twice on the table, the others once.
  int two = 0;
  for (const FittedTrack& t : fit->tracks) two += t.bounce_t_ms.size() == 2;
  EXPECT_GE(two, 1);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_LT(fit->summary.median_residual_px[c], 0.7);  // 0.5 px noise per axis: median 0.59 px
    EXPECT_GE(fit->summary.outliers[c], 10);  // the strays inside the throws' spans
  }
}

TEST(TrackFit, WorksWithEveryPairAndWithFourCameras) {
  const RigGeometry rig4 = test::LfgLikeRig(4);
  const test::SyntheticLog s = test::MakeLog(rig4, kCameras, test::FourFlights(), 0.5, 10, 11);
  for (std::vector<int> cams : {std::vector<int>{0, 1}, {0, 2}, {1, 2}, {0, 1, 2, 3}}) {
    TrackOptions o;
    o.cameras = cams;
    auto fit = FitTracks(s.log, rig4, o);
    ASSERT_TRUE(fit) << fit.error().message;
    EXPECT_EQ(fit->tracks.size(), 4u) << cams.size() << " cameras from " << cams[0] << ": "
                                      << fit->summary.BriefReport();
    // Relative to the first camera used (fixed at the rig's 0).
    const double ref = kCameras[static_cast<size_t>(cams[0])].offset_ms;
    EXPECT_LT(CompareWithTruth(*fit, s, ref).rms_cm, cams.size() == 2 ? 0.4 : 0.2) << fit->summary.BriefReport();
    for (int c : cams) {
      EXPECT_NEAR(fit->summary.time_offset_ms[static_cast<size_t>(c)], kCameras[static_cast<size_t>(c)].offset_ms - ref,
                  0.15);
    }
  }
}

TEST(TrackFit, BundleAdjustmentUndoesAPerturbedCameraPose) {
  const RigGeometry truth = test::LfgLikeRig(3);
  const test::SyntheticLog s = test::MakeLog(truth, kCameras, test::FourFlights(), 0.5, 0, 5);
  RigGeometry given = truth;
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180.0, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  delta.translation() = Eigen::Vector3d(0.8, -0.5, 0.4);
  given.cameras[2].cam_from_world = delta * given.cameras[2].cam_from_world;
  TrackOptions o;
  auto plain = FitTracks(s.log, given, o);
  ASSERT_TRUE(plain) << plain.error().message;
  o.refine_extrinsics = true;
  auto refined = FitTracks(s.log, given, o);
  ASSERT_TRUE(refined) << refined.error().message;
  EXPECT_GT(plain->summary.median_residual_px[2], 1.5) << plain->summary.BriefReport();
  EXPECT_LT(refined->summary.median_residual_px[2], 0.7) << refined->summary.BriefReport();
  // The priors share the perturbation among the cameras (the frame's gauge), so the tracks
  // move a little with it: within 0.6 cm of the truth against 2 cm without the refinement.
  EXPECT_LT(CompareWithTruth(*refined, s).rms_cm, 0.6);
  EXPECT_GT(CompareWithTruth(*plain, s).rms_cm, CompareWithTruth(*refined, s).rms_cm);
  std::cout << "perturbed camera: " << plain->summary.BriefReport() << "\nrefined: " << refined->summary.BriefReport()
            << "\ntruth rms " << CompareWithTruth(*plain, s).rms_cm << " -> " << CompareWithTruth(*refined, s).rms_cm
            << " cm\n";
  EXPECT_GT(refined->summary.pose_change_deg[2], 0.1);
}

TEST(TrackFit, IntrinsicsRefinementUndoesAWrongFocalLengthAndPrincipalPoint) {
  const RigGeometry truth = test::LfgLikeRig(3);
  const test::SyntheticLog s = test::MakeLog(truth, kCameras, test::FourFlights(), 0.5, 0, 5);
  RigGeometry given = truth;
  const double wrong[5] = {0.01, 4.0, -3.0, 0.0, 0.0};  // 1 % focal length, (4, -3) px
  ApplyIntrinsicsChange(wrong, &given.cameras[1]);
  TrackOptions o;
  o.refine_extrinsics = true;
  auto poses = FitTracks(s.log, given, o);
  o.refine_intrinsics = true;
  auto lenses = FitTracks(s.log, given, o);
  ASSERT_TRUE(poses && lenses);
  std::cout << "wrong lens, poses refined: " << poses->summary.BriefReport() << "\nlenses too: "
            << lenses->summary.BriefReport() << "\nfocal change " << 100 * lenses->summary.lens_change[1][0]
            << " %, principal point " << lenses->summary.lens_change[1][1] << ", " << lenses->summary.lens_change[1][2]
            << " px\n";
  // The poses alone absorb most of such an error (a camera moved along its axis, turned):
  // both fits land on the detections; the lens refinement takes most of it back where it
  // came from (truth: -1 %, -4 px, +3 px).
  EXPECT_LT(poses->summary.median_residual_px[1], 0.7);
  EXPECT_LT(lenses->summary.median_residual_px[1], 0.7);
  EXPECT_LT(lenses->summary.lens_change[1][0], -0.005) << "the focal length should come back toward the truth";
  EXPECT_LT(lenses->summary.lens_change[1][1], -1.0);
  EXPECT_GT(lenses->summary.lens_change[1][2], 0.5);
  // The refined rig writes the changed lens back.
  EXPECT_NEAR(lenses->summary.rig.cameras[1].K(0, 0), given.cameras[1].K(0, 0) * (1 + lenses->summary.lens_change[1][0]),
              1e-9);
}

TEST(TrackFit, LeaveOneCameraOutLandsOnTheLeftOutCamerasDetections) {
  const RigGeometry rig = test::LfgLikeRig(3);
  const test::SyntheticLog s = test::MakeLog(rig, kCameras, test::FourFlights(), 0.5, 10, 3);
  for (int c = 0; c < 3; ++c) {
    auto l = LeaveOneCameraOut(s.log, rig, TrackOptions{}, c);
    ASSERT_TRUE(l) << l.error().message;
    EXPECT_EQ(l->tracks, 4);
    EXPECT_LT(l->median_px, 1.0) << "camera " << c;
    // The left-out camera's clock against the first of the others (the fit's reference).
    const double ref = kCameras[c == 0 ? 1 : 0].offset_ms;
    EXPECT_NEAR(l->offset_ms, kCameras[static_cast<size_t>(c)].offset_ms - ref, 0.3);
    EXPECT_GT(l->detections, 300);
  }
}

// Where one of the fitting cameras no longer sees the ball, the left-out camera's frames count
// in the whole-span figures only: the track there is the model's extrapolation along one ray.
TEST(TrackFit, LeaveOneCameraOutComparesTriangulatedFramesApartFromTheWholeSpan) {
  const RigGeometry rig = test::LfgLikeRig(3);
  test::SyntheticLog s = test::MakeLog(rig, kCameras, test::FourFlights(), 0.5, 0, 3);
  // Camera 1 stops seeing each ball 120 ms before its flight's end.
  std::vector<CameraDetection> kept;
  for (const CameraDetection& d : s.log.detections) {
    bool late = false;
    for (const test::SyntheticFlight& f : s.flights)
      late |= d.camera == 1 && d.t_ms > f.t_ms.back() - 120.0 && d.t_ms <= f.t_ms.back() + 100.0;
    if (!late) kept.push_back(d);
  }
  s.log.detections = kept;
  s.log.per_camera[1] = 0;
  for (const CameraDetection& d : kept) s.log.per_camera[1] += d.camera == 1;
  auto l = LeaveOneCameraOut(s.log, rig, TrackOptions{}, 2);
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_EQ(l->tracks, 4);
  // Camera 2 at ~165 Hz: about 4 x 120 ms x 0.165 = 79 frames of the span are not triangulated.
  EXPECT_GT(l->span_detections - l->detections, 60);
  EXPECT_LT(l->span_detections - l->detections, 100);
  EXPECT_EQ(static_cast<long long>(l->errors_px.size()), l->detections);
  EXPECT_LT(l->median_px, 1.0);
  EXPECT_LE(l->median_px, l->span_median_px + 0.05);
}

TEST(TrackFit, ALogWithoutFlightsIsAnEmptyResultWithItsReasons) {
  const RigGeometry rig = test::LfgLikeRig(2);
  CameraLog log;
  log.file = "still";
  log.per_camera = {50, 50};
  for (int i = 0; i < 50; ++i) {
    log.detections.push_back({0, i * 6.0, 600.0, 500.0, NAN});
    log.detections.push_back({1, i * 6.0 + 1.0, 640.0, 480.0, NAN});
  }
  auto fit = FitTracks(log, rig, TrackOptions{});
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->tracks.empty());
}

TEST(TrackFit, InvalidOptionsAndRigsAreErrorsNamingTheField) {
  const RigGeometry rig = test::LfgLikeRig(2);
  CameraLog log;
  log.per_camera = {1, 1};
  log.detections = {{0, 0, 1, 1, NAN}, {1, 1, 1, 1, NAN}};
  TrackOptions o;
  o.pixel_sd_px = 0;
  auto bad = FitTracks(log, rig, o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("pixel_sd_px"), std::string::npos);
  RigGeometry one = rig;
  one.cameras.resize(1);
  auto small = FitTracks(log, one, TrackOptions{});
  ASSERT_FALSE(small);
  EXPECT_NE(small.error().message.find("cameras"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike
