// spinstrike/triangulation.hpp — ball positions from a pair of detections in raw pixels:
// undistortion with the calibrated lens model, rejection of pairs that break the epipolar
// constraint, optimal triangulation and the map into the world (table) frame with
// stereo.yml's R_world, t_world_cm. Eigen only: the runtime controller triangulates pixel
// detections with it (Controller::UpdateStereo(const StereoFrame&)), and offline code builds it
// from stereo.yml through spinstrike/params.hpp (MakeStereoTriangulator). Triangulate is
// noexcept and allocates nothing (fixed-size arithmetic); one call per frame, no state.
//
// Method. Both detections are undistorted into ideal pixels of K1/K2 by OpenCV's own
// fixed-point iteration (the one in cv::undistortPoints, OpenCV 4.6, stopped after 50
// iterations or when the estimate reprojects within 1e-10 px of the detection). The pair's
// Sampson distance to the epipolar constraint x2^T F x1 = 0 (F from K, R, T) is the
// first-order estimate of the smallest total pixel displacement that makes the two rays
// meet; under isotropic detector noise sigma per axis it is distributed N(0, sigma^2), so
// pairs beyond epipolar_sigmas * sigma are rejected (a false detection in one image, a
// mismatch). Kept pairs are moved onto the epipolar geometry by Lindstrom's iteration
// ("Triangulation made easy", CVPR 2010) run to convergence: the pair nearest to the
// detections (least total squared pixel displacement, the maximum-likelihood pair under
// Gaussian pixel noise; the same optimum as Hartley & Sturm's cv::correctMatches). The
// corrected rays intersect exactly, so their closest point is the optimal (ML) point. Its
// reprojection error (reported) equals the correction. Against the OpenCV functions it
// replaced (tests/stereo/stereo_opencv_test.cpp, docs/dataset.md; random pairs over the
// whole image, strong distortion of every size): undistorted pixels within 1.1e-10 px of
// cv::undistortPoints (bit-identical but for the tilted sensor and where OpenCV's own
// iteration does not converge), corrected pixels within 5e-13 px of cv::correctMatches,
// world points within 1.1e-10 cm of cv::triangulatePoints' on them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

struct TriangulationOptions {
  double pixel_sd_px = 0.3;        // detector centre noise per image axis
  double epipolar_sigmas = 5.0;    // reject when |Sampson distance| > epipolar_sigmas * pixel_sd_px
  double epipolar_threshold_px = 0;  // > 0: use this threshold instead
  double ThresholdPx() const {
    return epipolar_threshold_px > 0 ? epipolar_threshold_px : epipolar_sigmas * pixel_sd_px;
  }
  // Every violated constraint ("pixel_sd_px: expected > 0"); empty when valid.
  Violations Validate() const;
};

enum class StereoStatus {
  kOk,
  kMissing,       // a detection is absent (NaN)
  kEpipolar,      // the pair breaks the epipolar constraint
  kBehindCamera,  // the triangulated point is not in front of both cameras
};
const char* ToString(StereoStatus status);

struct StereoPoint {
  StereoStatus status = StereoStatus::kMissing;
  Eigen::Vector3d world_cm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double epipolar_px = std::numeric_limits<double>::quiet_NaN();      // signed Sampson distance
  double reprojection_px = std::numeric_limits<double>::quiet_NaN();  // rms over both images
  bool ok() const { return status == StereoStatus::kOk; }
};

// One camera's lens: K and OpenCV's distortion model (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4
// [tau_x tau_y]]]]: 4, 5, 8, 12 or 14 coefficients, or none) in fixed-size storage.
// Invariant: k holds all 14 coefficients (the absent ones 0) and tilt / inv_tilt are the
// sensor-tilt matrices of k[12], k[13] (identity when both are 0).
struct LensModel {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 14> k{};
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity(), inv_tilt = Eigen::Matrix3d::Identity();
  bool distorted = false;  // some coefficient is non-zero

  // K: finite with fx, fy > 0; D: empty or 4, 5, 8, 12 or 14 finite values. Errors name the
  // field (`name_K`, `name_D`).
  static Result<LensModel> Create(const Eigen::Matrix3d& K, const std::vector<double>& D, const std::string& name_K,
                                  const std::string& name_D);
  // The ideal pixel (of K) of a raw, distorted pixel: the same iteration and result as
  // cv::undistortPoints(raw, K, D, noArray(), K, TermCriteria(COUNT + EPS, 50, 1e-10)).
  // Real-time safe (noexcept, no allocation).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& raw_px) const noexcept;
};

// Moves a pair of ideal pixels (x1 left, x2 right) onto the epipolar geometry x2^T F x1 = 0
// with the least total squared displacement: Lindstrom's iteration (each step lands exactly
// on the constraint), repeated until a step moves the points by < 1e-12 px (at most 10
// steps; 2 is Lindstrom's niter2). The same optimum as cv::correctMatches (Hartley-Sturm)
// when the correction is small against the distance to the epipoles. Real-time safe.
void CorrectToEpipolar(const Eigen::Matrix3d& F, Eigen::Vector2d& x1, Eigen::Vector2d& x2) noexcept;

// A stereo calibration (stereo.yml, INTERFACES.md) in plain Eigen types, transforms named
// for their frames (x_right = right_from_left * x_left), translations in cm:
// right_from_left is stereo.yml's R, T (OpenCV stereoCalibrate), world_from_left its
// R_world, t_world_cm.
struct StereoGeometry {
  Eigen::Matrix3d K1 = Eigen::Matrix3d::Identity(), K2 = Eigen::Matrix3d::Identity();
  std::vector<double> D1, D2;  // OpenCV distortion coefficients (empty: none)
  Eigen::Isometry3d right_from_left = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_from_left = Eigen::Isometry3d::Identity();
  int image_width = 0, image_height = 0;
};

// A calibrated stereo pair ready to triangulate. Invariant: the lens models, F and the
// rays' geometry were derived from one validated StereoGeometry.
class StereoTriangulator {
 public:
  // Errors: invalid options, a non-finite K/R/T/R_world/t_world_cm, a distortion vector of
  // an unsupported size (naming D1/D2), T = 0. Messages start "stereo calibration: FIELD".
  static Result<StereoTriangulator> Create(const StereoGeometry& geometry, const TriangulationOptions& options);
  // Detections in raw (distorted) pixels of the left and right image; NaN = not detected.
  // Real-time safe: noexcept, allocates nothing.
  StereoPoint Triangulate(double lu, double lv, double ru, double rv) const noexcept;
  int image_width() const { return width_; }
  int image_height() const { return height_; }
  double threshold_px() const { return threshold_px_; }
  const LensModel& left_lens() const { return left_; }
  const LensModel& right_lens() const { return right_; }
  // For ideal pixels: x2^T F x1 = 0, unit Frobenius norm.
  const Eigen::Matrix3d& fundamental() const { return F_; }

 private:
  StereoTriangulator() = default;
  LensModel left_, right_;
  Eigen::Matrix3d F_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d K1_inv_, K2_inv_;  // ideal pixel -> ray in its camera
  Eigen::Matrix3d R_world_;
  Eigen::Vector3d t_world_;
  Eigen::Matrix3d R_;   // left camera -> right camera
  Eigen::Vector3d T_;
  Eigen::Matrix3d Rt_;  // R^T: right-camera directions in the left camera's frame
  Eigen::Vector3d C2_;  // the right camera's centre in the left camera's frame, -R^T T
  int width_ = 0, height_ = 0;
  double threshold_px_ = 1.5;
};

// ---------------------------------------------------------------------------------------
// Rigs of N >= 2 cameras (rig.yml, INTERFACES.md), each on its own clock.

// The raw (distorted) pixel of a point in a camera's coordinates (z > 0): OpenCV's
// projection (cv::projectPoints) with the lens's 14-coefficient model, sensor tilt included.
// A template so Ceres can differentiate it (T = double or a Jet). `change`, when given, is a
// change of the lens: {relative focal length change (fx, fy and the skew scale together),
// principal point change u, v (px), k1 change, k2 change} (the rig refinement's intrinsics).
template <typename T>
void ProjectToRaw(const LensModel& lens, const T p_cam[3], T uv[2], const T* change = nullptr) {
  const T x = p_cam[0] / p_cam[2], y = p_cam[1] / p_cam[2];
  const std::array<double, 14>& k = lens.k;
  const T k0 = change ? T(k[0]) + change[3] : T(k[0]);
  const T k1 = change ? T(k[1]) + change[4] : T(k[1]);
  const T r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const T radial = (1.0 + k0 * r2 + k1 * r4 + k[4] * r6) / (1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6);
  T xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x) + k[8] * r2 + k[9] * r4;
  T yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y + k[10] * r2 + k[11] * r4;
  if (k[12] != 0.0 || k[13] != 0.0) {
    const Eigen::Matrix3d& t = lens.tilt;
    const T w = t(2, 0) * xd + t(2, 1) * yd + t(2, 2);
    const T xt = (t(0, 0) * xd + t(0, 1) * yd + t(0, 2)) / w;
    const T yt = (t(1, 0) * xd + t(1, 1) * yd + t(1, 2)) / w;
    xd = xt;
    yd = yt;
  }
  if (change) {
    const T f = 1.0 + change[0];
    uv[0] = f * (lens.K(0, 0) * xd + lens.K(0, 1) * yd) + lens.K(0, 2) + change[1];
    uv[1] = f * lens.K(1, 1) * yd + lens.K(1, 2) + change[2];
  } else {
    uv[0] = lens.K(0, 0) * xd + lens.K(0, 1) * yd + lens.K(0, 2);
    uv[1] = lens.K(1, 1) * yd + lens.K(1, 2);
  }
}

// One camera of a rig: x_cam_cm = cam_from_world * x_world_cm (OpenCV camera axes), its
// timestamps plus time_offset_ms on the rig's common clock.
struct RigCamera {
  std::string name;  // as in camera-detection logs
  int image_width = 0, image_height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> D;  // OpenCV distortion coefficients (empty: none)
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  double time_offset_ms = 0.0;
};

// The camera with a lens change as ProjectToRaw takes it applied to its K and D (D grown to
// 5 coefficients when shorter).
void ApplyIntrinsicsChange(const double change[5], RigCamera* camera);

struct RigGeometry {
  std::vector<RigCamera> cameras;
  // The index of the camera called `name`, or -1.
  int Find(const std::string& name) const;
};

// Every problem of a rig ("cameras[1].K: expected positive focal lengths"): fewer than two
// cameras, empty or repeated names, a non-positive image size, a bad K or D (as
// LensModel::Create), a non-finite pose, a rotation that is not one, a non-finite offset.
Violations ValidateRig(const RigGeometry& rig);
// Cameras a and b of a rig as a stereo pair, a the left camera (world_from_left its pose).
StereoGeometry PairGeometry(const RigGeometry& rig, int a, int b);
// A stereo pair as a two-camera rig (the cameras called `left_name` and `right_name`).
RigGeometry RigFromStereo(const StereoGeometry& stereo, const std::string& left_name = "left",
                          const std::string& right_name = "right");
// The raw pixel where camera c of the rig sees a world point; false behind the camera.
bool ProjectWorld(const RigCamera& camera, const LensModel& lens, const Eigen::Vector3d& p_world_cm,
                  Eigen::Vector2d* uv);

// ---------------------------------------------------------------------------------------
// Causal triangulation of free-running cameras (the runtime's path: Controller::UpdateCamera,
// and extract-dataset --camera-method causal).
//
// Method (docs/rig.md, "The runtime's causal triangulation"). Detections arrive one at a time
// in log order (camera, its own timestamp, raw pixel; the candidates of one frame as
// consecutive calls with one timestamp). Each is undistorted into its camera's normalized
// image coordinates and stored in a fixed ring of that camera's last frames, on the rig
// clock (timestamp + time_offset_ms). Points are made on a regular grid of the rig clock
// (every 1000 / point_rate_hz ms, the rate the predictors were trained at, from the first
// detection after Reset): at grid
// time T each camera's ball position in normalized coordinates is interpolated linearly
// between its two frames around T (at most max_gap_ms apart); a camera with no frames around
// T is not used. The candidate combination that most cameras agree on (every pair of cameras
// and candidates proposes a point; each other camera contributes its candidate nearest to
// the point's projection within gate_px; most cameras, then the least squared residual, win)
// is solved as the N-view point of least squared ray distances weighted by each camera's
// focal length over depth (the first-order reprojection error), two passes. Grid time T is
// decided as soon as every camera has a frame at or after T, or a detection is max_wait_ms
// past T: the latency is at most one frame of the slowest camera (or max_wait_ms). The grid
// points the ball was seen around give a point (ok) or a miss (not ok, fewer than two
// cameras agree); grid points in a gap of every camera are skipped.
//
// Bounded, allocation-free work: an Add costs one undistortion and, when grid points
// complete, their solves (at most kCandidates^2 candidates per camera and a pair loop).
struct RigTriangulationOptions {
  double point_rate_hz = 60.0;  // grid of the points (the predictors' frame rate)
  double max_gap_ms = 35.0;     // a camera's two frames around T at most this far apart (real cameras drop frames)
  double max_wait_ms = 10.0;    // T is decided at the latest this long after T
  double gate_px = 6.0;         // a camera farther than this from the point is not used
  Violations Validate() const;
};

struct RigPoint {
  double t_ms = 0;  // grid time on the rig clock
  bool ok = false;  // two or more cameras agree
  Eigen::Vector3d world_cm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int cameras = 0;       // cameras used
  double rms_px = std::numeric_limits<double>::quiet_NaN();  // their residual (ideal pixels)
};

enum class RigAddStatus {
  kStored,        // kept (points may have completed: count > 0)
  kNotFinite,     // NaN/inf time or pixel: ignored
  kUnknownCamera, // no such camera index: ignored
  kTimeBackwards, // before the camera's latest frame: ignored
  kCandidateDropped,  // a frame with more than kCandidates detections: ignored
};
const char* ToString(RigAddStatus status) noexcept;

class RigTriangulator {
 public:
  static constexpr int kMaxCameras = 8;   // cameras of a rig
  static constexpr int kFrames = 6;       // frames kept per camera
  static constexpr int kCandidates = 4;   // detections kept per frame
  static constexpr int kMaxPoints = 8;    // grid points one call can complete

  // Errors: an invalid rig (ValidateRig) or options, more than kMaxCameras cameras, a grid
  // finer than one call can complete (max_gap_ms + max_wait_ms over kMaxPoints points).
  static Result<RigTriangulator> Create(const RigGeometry& rig, const RigTriangulationOptions& options);

  // One detection; the grid points it completes are points()[0 .. count-1] afterwards.
  // noexcept, allocation-free.
  RigAddStatus Add(int camera, double t_ms, double u_px, double v_px) noexcept;
  // The end of the log: decides the grid points still open (points() as after Add).
  void Flush() noexcept;
  void Reset() noexcept;
  int count() const noexcept { return count_; }
  const RigPoint* points() const noexcept { return out_.data(); }
  int cameras() const noexcept { return n_cameras_; }

 private:
  struct Frame {
    double t_ms = 0;  // rig clock
    double raw_t_ms = 0;
    int n = 0;
    std::array<Eigen::Vector2d, kCandidates> xy{};  // normalized image coordinates
  };
  struct Camera {
    LensModel lens;
    Eigen::Matrix3d K_inv = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();      // cam_from_world
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // in the world
    double focal_px = 1;
    double offset_ms = 0;
    std::array<Frame, kFrames> ring{};
    int frames = 0, head = 0;  // ring[head] is the latest frame
    const Frame& Back(int k) const { return ring[static_cast<size_t>((head - k + kFrames) % kFrames)]; }
  };
  RigTriangulator() = default;
  void Advance(double now_ms, bool flush) noexcept;   // decide the grid points that are due
  void ResumeGrid(double now_ms) noexcept;  // the grid goes on, its phase kept, at or after now_ms
  RigPoint Solve(double t_ms) const noexcept;         // the point at a grid time
  // The camera's interpolated candidates at t_ms (count; 0: no frames around t_ms).
  int Around(const Camera& c, double t_ms, std::array<Eigen::Vector2d, kCandidates * kCandidates>* xy) const noexcept;

  RigTriangulationOptions options_;
  double interval_ms_ = 1000.0 / 60.0;
  std::array<Camera, kMaxCameras> cams_{};
  int n_cameras_ = 0;
  bool started_ = false;      // a detection was seen since Reset (the grid's phase is set)
  bool active_ = false;       // a grid point is open
  double next_grid_ms_ = 0;   // the next grid time to decide
  double last_seen_ms_ = 0;   // the latest detection's time (rig clock)
  std::array<RigPoint, kMaxPoints> out_{};
  int count_ = 0;
};

}  // namespace spinstrike
