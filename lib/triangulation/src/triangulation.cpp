#include "spinstrike/triangulation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace spinstrike {

Violations TriangulationOptions::Validate() const {
  Violations v;
  if (!(pixel_sd_px > 0) || !std::isfinite(pixel_sd_px)) v.push_back("pixel_sd_px: expected > 0");
  if (!(epipolar_sigmas > 0) || !std::isfinite(epipolar_sigmas)) v.push_back("epipolar_sigmas: expected > 0");
  if (!(epipolar_threshold_px >= 0) || !std::isfinite(epipolar_threshold_px))
    v.push_back("epipolar_threshold_px: expected >= 0 (0: from the noise)");
  return v;
}

const char* ToString(StereoStatus status) {
  switch (status) {
    case StereoStatus::kOk: return "ok";
    case StereoStatus::kMissing: return "missing";
    case StereoStatus::kEpipolar: return "epipolar";
    case StereoStatus::kBehindCamera: return "behind_camera";
  }
  return "?";
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// cv::undistortPoints' termination: TermCriteria(COUNT + EPS, 50, 1e-10), the EPS test on
// the distance (px) between the detection and the reprojection of the current estimate.
constexpr int kUndistortMaxIterations = 50;
constexpr double kUndistortEpsPx = 1e-10;
// Lindstrom's iteration: stop when a step moves the pair by less than this (px).
constexpr double kCorrectionTolPx = 1e-12;
constexpr int kCorrectionMaxSteps = 10;

// OpenCV's sensor-tilt matrices (calib3d distortion_model.hpp, computeTiltProjectionMatrix).
void TiltMatrices(double tau_x, double tau_y, Matrix3d& tilt, Matrix3d& inv_tilt) {
  const double ctx = std::cos(tau_x), stx = std::sin(tau_x), cty = std::cos(tau_y), sty = std::sin(tau_y);
  Matrix3d rot_x, rot_y, proj_z, inv_proj_z;
  rot_x << 1, 0, 0, 0, ctx, stx, 0, -stx, ctx;
  rot_y << cty, 0, -sty, 0, 1, 0, sty, 0, cty;
  const Matrix3d rot_xy = rot_y * rot_x;
  proj_z << rot_xy(2, 2), 0, -rot_xy(0, 2), 0, rot_xy(2, 2), -rot_xy(1, 2), 0, 0, 1;
  tilt = proj_z * rot_xy;
  const double inv = 1.0 / rot_xy(2, 2);
  inv_proj_z << inv, 0, inv * rot_xy(0, 2), 0, inv, inv * rot_xy(1, 2), 0, 0, 1;
  inv_tilt = rot_xy.transpose() * inv_proj_z;
}

}  // namespace

Result<LensModel> LensModel::Create(const Eigen::Matrix3d& K, const std::vector<double>& D, const std::string& name_K,
                                    const std::string& name_D) {
  if (!K.allFinite()) return Error{"stereo calibration: " + name_K + ": expected a finite 3x3 camera matrix"};
  LensModel lens;
  lens.K = K;
  if (!(K(0, 0) > 0) || !(K(1, 1) > 0))
    return Error{"stereo calibration: " + name_K + ": expected positive focal lengths"};
  const size_t n = D.size();
  if (n == 0) return lens;
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    return Error{"stereo calibration: " + name_D + ": expected 4, 5, 8, 12 or 14 distortion coefficients, got " +
                 std::to_string(n)};
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(D[i])) return Error{"stereo calibration: " + name_D + ": expected finite distortion coefficients"};
    lens.k[i] = D[i];
    lens.distorted = lens.distorted || lens.k[i] != 0.0;
  }
  if (lens.k[12] != 0.0 || lens.k[13] != 0.0) TiltMatrices(lens.k[12], lens.k[13], lens.tilt, lens.inv_tilt);
  return lens;
}

// The iteration of OpenCV 4.6's cvUndistortPointsInternal (undistort.dispatch.cpp), for one
// point with R = I and P = K, in the same order of operations: a fixed-point iteration on
// the normalized coordinates, the EPS test on the reprojection of the new estimate, and
// OpenCV's fallback to the distorted coordinates when the radial factor turns negative.
Eigen::Vector2d LensModel::Undistort(const Eigen::Vector2d& raw_px) const noexcept {
  const double fx = K(0, 0), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2);
  const double ifx = 1.0 / fx, ify = 1.0 / fy;
  const double u = raw_px[0], v = raw_px[1];
  double x = (u - cx) * ifx, y = (v - cy) * ify;
  if (distorted) {
    const Vector3d untilt = inv_tilt * Vector3d(x, y, 1);
    const double inv_proj = untilt[2] ? 1.0 / untilt[2] : 1.0;
    const double x0 = x = inv_proj * untilt[0];
    const double y0 = y = inv_proj * untilt[1];
    double error = std::numeric_limits<double>::max();
    for (int j = 0;; ++j) {
      if (j >= kUndistortMaxIterations) break;
      if (error < kUndistortEpsPx) break;
      double r2 = x * x + y * y;
      const double icdist = (1 + ((k[7] * r2 + k[6]) * r2 + k[5]) * r2) / (1 + ((k[4] * r2 + k[1]) * r2 + k[0]) * r2);
      if (icdist < 0) {
        x = (u - cx) * ifx;
        y = (v - cy) * ify;
        break;
      }
      const double dx = 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) + k[8] * r2 + k[9] * r2 * r2;
      const double dy = k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y + k[10] * r2 + k[11] * r2 * r2;
      x = (x0 - dx) * icdist;
      y = (y0 - dy) * icdist;
      // Reprojection of the new estimate into raw pixels.
      r2 = x * x + y * y;
      const double r4 = r2 * r2, r6 = r4 * r2;
      const double a1 = 2 * x * y, a2 = r2 + 2 * x * x, a3 = r2 + 2 * y * y;
      const double cdist = 1 + k[0] * r2 + k[1] * r4 + k[4] * r6;
      const double icdist2 = 1. / (1 + k[5] * r2 + k[6] * r4 + k[7] * r6);
      const double xd0 = x * cdist * icdist2 + k[2] * a1 + k[3] * a2 + k[8] * r2 + k[9] * r4;
      const double yd0 = y * cdist * icdist2 + k[2] * a3 + k[3] * a1 + k[10] * r2 + k[11] * r4;
      const Vector3d t = tilt * Vector3d(xd0, yd0, 1);
      const double ip = t[2] ? 1.0 / t[2] : 1.0;
      const double ex = ip * t[0] * fx + cx - u, ey = ip * t[1] * fy + cy - v;
      error = std::sqrt(ex * ex + ey * ey);
    }
  }
  // Into ideal pixels of K (OpenCV: P = K, the full matrix including any skew).
  const double xx = K(0, 0) * x + K(0, 1) * y + K(0, 2);
  const double yy = K(1, 0) * x + K(1, 1) * y + K(1, 2);
  const double ww = 1. / (K(2, 0) * x + K(2, 1) * y + K(2, 2));
  return {xx * ww, yy * ww};
}

// Lindstrom (2010). With p^ = p - a, q^ = q - b (a, b the 2-D displacements of the left and
// right point), the constraint q^T F p = 0 reads c - n1.a - n2.b + b^T Fs a = 0 (Fs the
// upper-left 2x2 of F, n1 and n2 its gradients at the detections). The optimum displaces
// each point along the constraint's gradient at the corrected pair: a = l m1, b = l m2 with
// m1 = n1 - Fs^T b, m2 = n2 - Fs a. Each step takes the gradients at the current pair and
// solves the constraint exactly for l (a quadratic; its smaller root).
void CorrectToEpipolar(const Eigen::Matrix3d& F, Eigen::Vector2d& x1, Eigen::Vector2d& x2) noexcept {
  const Vector3d p(x1[0], x1[1], 1.0), q(x2[0], x2[1], 1.0);
  const Vector3d Fp = F * p, Ftq = F.transpose() * q;
  const double c = q.dot(Fp);
  const Vector2d n1(Ftq[0], Ftq[1]), n2(Fp[0], Fp[1]);
  const Eigen::Matrix2d Fs = F.topLeftCorner<2, 2>();
  Vector2d a(0, 0), b(0, 0);
  for (int step = 0; step < kCorrectionMaxSteps; ++step) {
    const Vector2d m1 = n1 - Fs.transpose() * b, m2 = n2 - Fs * a;
    const double alpha = m2.dot(Fs * m1);
    const double beta = 0.5 * (n1.dot(m1) + n2.dot(m2));
    const double disc = beta * beta - alpha * c;
    const double den = beta + std::sqrt(disc > 0 ? disc : 0.0);
    const double lambda = den != 0 ? c / den : 0.0;
    const Vector2d a_new = lambda * m1, b_new = lambda * m2;
    const Vector2d da = a_new - a, db = b_new - b;
    a = a_new;
    b = b_new;
    if (da.dot(da) + db.dot(db) < kCorrectionTolPx * kCorrectionTolPx) break;
  }
  x1 -= a;
  x2 -= b;
}

Result<StereoTriangulator> StereoTriangulator::Create(const StereoGeometry& g, const TriangulationOptions& o) {
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("triangulation options", v);
  if (!g.right_from_left.linear().allFinite()) return Error{"stereo calibration: R: expected a finite 3x3 matrix"};
  if (!g.right_from_left.translation().allFinite()) return Error{"stereo calibration: T: expected 3 finite values"};
  if (!g.world_from_left.linear().allFinite())
    return Error{"stereo calibration: R_world: expected a finite 3x3 matrix"};
  if (!g.world_from_left.translation().allFinite())
    return Error{"stereo calibration: t_world_cm: expected 3 finite values"};
  auto left = LensModel::Create(g.K1, g.D1, "K1", "D1");
  if (!left) return left.error();
  auto right = LensModel::Create(g.K2, g.D2, "K2", "D2");
  if (!right) return right.error();
  StereoTriangulator t;
  t.left_ = *left;
  t.right_ = *right;
  t.R_ = g.right_from_left.linear();
  t.T_ = g.right_from_left.translation();
  t.R_world_ = g.world_from_left.linear();
  t.t_world_ = g.world_from_left.translation();
  // F for undistorted pixels, from K, R, T (not the file's F, so the two cannot disagree).
  Matrix3d tx;
  tx << 0, -t.T_[2], t.T_[1], t.T_[2], 0, -t.T_[0], -t.T_[1], t.T_[0], 0;
  const Matrix3d K1_inv = t.left_.K.inverse(), K2_inv = t.right_.K.inverse();
  const Matrix3d F = K2_inv.transpose() * (tx * t.R_) * K1_inv;
  const double norm = F.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return Error{"stereo calibration: degenerate epipolar geometry (T = 0?)"};
  t.F_ = F * (1.0 / norm);
  t.K1_inv_ = K1_inv;
  t.K2_inv_ = K2_inv;
  t.Rt_ = t.R_.transpose();
  t.C2_ = -(t.Rt_ * t.T_);
  t.width_ = g.image_width;
  t.height_ = g.image_height;
  t.threshold_px_ = o.ThresholdPx();
  return t;
}

StereoPoint StereoTriangulator::Triangulate(double lu, double lv, double ru, double rv) const noexcept {
  StereoPoint out;
  if (!std::isfinite(lu) || !std::isfinite(lv) || !std::isfinite(ru) || !std::isfinite(rv)) return out;
  const Vector2d l_ud = left_.Undistort({lu, lv}), r_ud = right_.Undistort({ru, rv});
  // Sampson distance (first-order geometric error, in pixels).
  const Vector3d x1(l_ud[0], l_ud[1], 1.0), x2(r_ud[0], r_ud[1], 1.0);
  const Vector3d Fx1 = F_ * x1, Ftx2 = F_.transpose() * x2;
  const double e = x2.dot(Fx1);
  const double den = std::sqrt(Fx1[0] * Fx1[0] + Fx1[1] * Fx1[1] + Ftx2[0] * Ftx2[0] + Ftx2[1] * Ftx2[1]);
  out.epipolar_px = den > 0 ? e / den : std::numeric_limits<double>::infinity();
  if (!(std::abs(out.epipolar_px) <= threshold_px_)) {
    out.status = StereoStatus::kEpipolar;
    return out;
  }
  // Optimal correction onto the epipolar geometry, then the rays' intersection.
  Vector2d l_c = l_ud, r_c = r_ud;
  CorrectToEpipolar(F_, l_c, r_c);
  // Rays in the left camera's frame: s1 * d1 from the origin and C2 + s2 * d2. They meet
  // (to rounding); the point is the midpoint of their closest points (2x2 normal equations).
  const Vector3d d1 = K1_inv_ * Vector3d(l_c[0], l_c[1], 1.0);
  const Vector3d d2 = Rt_ * (K2_inv_ * Vector3d(r_c[0], r_c[1], 1.0));
  const double a11 = d1.dot(d1), a12 = d1.dot(d2), a22 = d2.dot(d2);
  const double g1 = d1.dot(C2_), g2 = d2.dot(C2_);
  const double det = a11 * a22 - a12 * a12;
  const double s1 = (a22 * g1 - a12 * g2) / det, s2 = (a12 * g1 - a11 * g2) / det;
  const Vector3d pc = 0.5 * (s1 * d1 + (C2_ + s2 * d2));
  // Parallel rays: a point at infinity (as a homogeneous |w| <= 1e-12 from a DLT).
  if (!(det > 0) || !(pc.norm() < 1e12)) {
    out.status = StereoStatus::kBehindCamera;
    return out;
  }
  const Vector3d pr = R_ * pc + T_;
  if (!(pc[2] > 0) || !(pr[2] > 0)) {
    out.status = StereoStatus::kBehindCamera;
    return out;
  }
  out.world_cm = R_world_ * pc + t_world_;
  const double dl = (l_c - l_ud).norm(), dr = (r_c - r_ud).norm();
  out.reprojection_px = std::sqrt(0.5 * (dl * dl + dr * dr));
  out.status = out.world_cm.allFinite() ? StereoStatus::kOk : StereoStatus::kBehindCamera;
  return out;
}

void ApplyIntrinsicsChange(const double change[5], RigCamera* camera) {
  Eigen::Matrix3d& K = camera->K;
  const double f = 1.0 + change[0];
  K(0, 0) *= f;
  K(0, 1) *= f;
  K(1, 1) *= f;
  K(0, 2) += change[1];
  K(1, 2) += change[2];
  if (camera->D.size() < 5) camera->D.resize(5, 0.0);
  camera->D[0] += change[3];
  camera->D[1] += change[4];
}

int RigGeometry::Find(const std::string& name) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].name == name) return static_cast<int>(i);
  return -1;
}

Violations ValidateRig(const RigGeometry& rig) {
  Violations v;
  if (rig.cameras.size() < 2)
    v.push_back("cameras: expected at least 2 cameras, got " + std::to_string(rig.cameras.size()));
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    const std::string at = "cameras[" + std::to_string(i) + "].";
    if (c.name.empty()) v.push_back(at + "name: expected a name");
    for (size_t j = 0; j < i; ++j)
      if (!c.name.empty() && rig.cameras[j].name == c.name) v.push_back(at + "name: '" + c.name + "' repeated");
    if (c.image_width <= 0 || c.image_height <= 0) v.push_back(at + "image_width: expected a positive image size");
    if (auto lens = LensModel::Create(c.K, c.D, "K", "D"); !lens) {
      std::string m = lens.error().message;
      const std::string prefix = "stereo calibration: ";
      if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
      v.push_back(at + m);
    } else if (c.K(2, 2) != 1.0 || c.K(1, 0) != 0.0 || c.K(2, 0) != 0.0 || c.K(2, 1) != 0.0) {
      v.push_back(at + "K: expected a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
    }
    const Matrix3d R = c.cam_from_world.linear();
    if (!R.allFinite() || !c.cam_from_world.translation().allFinite()) {
      v.push_back(at + "R_cam_from_world: expected a finite pose");
    } else if ((R * R.transpose() - Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() <= 0) {
      v.push_back(at + "R_cam_from_world: expected a rotation matrix (orthonormal, det +1)");
    }
    if (!std::isfinite(c.time_offset_ms)) v.push_back(at + "time_offset_ms: expected a finite number");
  }
  return v;
}

StereoGeometry PairGeometry(const RigGeometry& rig, int a, int b) {
  const RigCamera& l = rig.cameras[static_cast<size_t>(a)];
  const RigCamera& r = rig.cameras[static_cast<size_t>(b)];
  StereoGeometry g;
  g.K1 = l.K;
  g.K2 = r.K;
  g.D1 = l.D;
  g.D2 = r.D;
  g.world_from_left = l.cam_from_world.inverse(Eigen::Isometry);
  g.right_from_left = r.cam_from_world * g.world_from_left;
  g.image_width = l.image_width;
  g.image_height = l.image_height;
  return g;
}

RigGeometry RigFromStereo(const StereoGeometry& s, const std::string& left_name, const std::string& right_name) {
  RigGeometry rig;
  RigCamera l, r;
  l.name = left_name;
  r.name = right_name;
  l.image_width = r.image_width = s.image_width;
  l.image_height = r.image_height = s.image_height;
  l.K = s.K1;
  r.K = s.K2;
  l.D = s.D1;
  r.D = s.D2;
  l.cam_from_world = s.world_from_left.inverse(Eigen::Isometry);
  r.cam_from_world = s.right_from_left * l.cam_from_world;
  rig.cameras = {l, r};
  return rig;
}

bool ProjectWorld(const RigCamera& camera, const LensModel& lens, const Eigen::Vector3d& p_world_cm,
                  Eigen::Vector2d* uv) {
  const Vector3d pc = camera.cam_from_world * p_world_cm;
  if (!(pc.z() > 0)) return false;
  double out[2];
  ProjectToRaw(lens, pc.data(), out);
  *uv = {out[0], out[1]};
  return std::isfinite(out[0]) && std::isfinite(out[1]);
}

}  // namespace spinstrike
