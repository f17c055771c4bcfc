// Runtime part of spinstrike_kinematics: IK, swing profile, strike plan, racket state.
#include <algorithm>
#include <cmath>

#include "spinstrike/kinematics.hpp"

namespace spinstrike {
namespace {

// Wraps an angle to (-180, 180].
double WrapDeg(double a) noexcept {
  a = std::fmod(a, 360.0);
  if (a <= -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

bool Within(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }

bool PoseWithinLimits(const RobotParams& r, const ArmPose& p) noexcept {
  return Within(p.theta2_deg, r.theta2_min_deg, r.theta2_max_deg) &&
         Within(p.theta3_deg, r.theta3_min_deg, r.theta3_max_deg) &&
         Within(p.theta4_deg, r.theta4_min_deg, r.theta4_max_deg);
}

}  // namespace

const char* ToString(KinematicsStatus status) noexcept {
  switch (status) {
    case KinematicsStatus::kOk:
      return "ok";
    case KinematicsStatus::kNonFiniteInput:
      return "non-finite input";
    case KinematicsStatus::kRailLimit:
      return "rail limit";
    case KinematicsStatus::kOutOfReach:
      return "out of reach";
    case KinematicsStatus::kJointLimit:
      return "joint limit";
    case KinematicsStatus::kTiltLimit:
      return "tilt limit";
    case KinematicsStatus::kTooLate:
      return "too late";
  }
  return "unknown";
}

ArmPoint ArmForward(const RobotParams& r, const ArmPose& p) noexcept {
  const double a2 = DegToRad(p.theta2_deg);
  const double a3 = a2 + DegToRad(p.theta3_deg);
  const double a4 = a3 + DegToRad(p.theta4_deg);
  return {r.joint2_offset_cm + r.l2_cm * std::cos(a2) + r.l3_cm * std::cos(a3) + r.l4_cm * std::cos(a4),
          r.joint2_height_cm + r.l2_cm * std::sin(a2) + r.l3_cm * std::sin(a3) + r.l4_cm * std::sin(a4)};
}

KinematicsStatus ArmInverse(const RobotParams& r, const ArmPoint& target, ArmPose* pose) noexcept {
  if (!std::isfinite(target.radial_cm) || !std::isfinite(target.z_cm)) return KinematicsStatus::kNonFiniteInput;
  // Wrist (Joint-4) point: l4 is horizontal and radial, so it sits l4 inside the target.
  const double wu = target.radial_cm - r.joint2_offset_cm - r.l4_cm;
  const double ww = target.z_cm - r.joint2_height_cm;
  const double d2 = wu * wu + ww * ww;
  const double l2 = r.l2_cm, l3 = r.l3_cm;
  const double c3 = (d2 - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
  if (!(c3 >= -1.0 && c3 <= 1.0)) return KinematicsStatus::kOutOfReach;
  const double base = std::atan2(ww, wu);
  for (int branch = 0; branch < 2; ++branch) {
    // Elbow up (the elbow above the shoulder-wrist line) bends link 3 clockwise: theta3 < 0.
    const bool up = (branch == 0) == r.elbow_up;
    const double t3 = (up ? -1.0 : 1.0) * std::acos(c3);
    const double t2 = base - std::atan2(l3 * std::sin(t3), l2 + l3 * std::cos(t3));
    ArmPose p;
    p.theta2_deg = WrapDeg(RadToDeg(t2));
    p.theta3_deg = WrapDeg(RadToDeg(t3));
    p.theta4_deg = WrapDeg(-(p.theta2_deg + p.theta3_deg));
    if (PoseWithinLimits(r, p)) {
      *pose = p;
      return KinematicsStatus::kOk;
    }
  }
  return KinematicsStatus::kJointLimit;
}

SwingProfile SwingProfile::Make(double total_deg, double max_speed_deg_s, double max_accel_deg_s2) noexcept {
  SwingProfile s;
  s.total_deg_ = total_deg;
  s.accel_deg_s2_ = max_accel_deg_s2;
  // Accelerating to v and braking from it takes v^2 / a degrees.
  if (max_speed_deg_s * max_speed_deg_s / max_accel_deg_s2 <= total_deg) {
    s.peak_deg_s_ = max_speed_deg_s;
    s.t_acc_s_ = max_speed_deg_s / max_accel_deg_s2;
    s.t_cruise_s_ = (total_deg - max_speed_deg_s * s.t_acc_s_) / max_speed_deg_s;
  } else {  // triangle: the peak speed is never reached
    s.peak_deg_s_ = std::sqrt(total_deg * max_accel_deg_s2);
    s.t_acc_s_ = s.peak_deg_s_ / max_accel_deg_s2;
    s.t_cruise_s_ = 0.0;
  }
  return s;
}

double SwingProfile::AngleAt(double tau_ms) const noexcept {
  const double t = std::clamp(MsToS(tau_ms), 0.0, 2.0 * t_acc_s_ + t_cruise_s_);
  const double a = accel_deg_s2_, v = peak_deg_s_;
  if (t <= t_acc_s_) return 0.5 * a * t * t;
  const double acc_deg = 0.5 * a * t_acc_s_ * t_acc_s_;
  if (t <= t_acc_s_ + t_cruise_s_) return acc_deg + v * (t - t_acc_s_);
  const double left = 2.0 * t_acc_s_ + t_cruise_s_ - t;  // time to the stop
  return total_deg_ - 0.5 * a * left * left;
}

double SwingProfile::SpeedAt(double tau_ms) const noexcept {
  const double t = MsToS(tau_ms);
  const double end = 2.0 * t_acc_s_ + t_cruise_s_;
  if (t <= 0.0 || t >= end) return 0.0;
  if (t <= t_acc_s_) return accel_deg_s2_ * t;
  if (t <= t_acc_s_ + t_cruise_s_) return peak_deg_s_;
  return accel_deg_s2_ * (end - t);
}

double SwingProfile::TimeAtAngle(double angle_deg) const noexcept {
  const double th = std::clamp(angle_deg, 0.0, total_deg_);
  const double a = accel_deg_s2_, v = peak_deg_s_;
  const double acc_deg = 0.5 * a * t_acc_s_ * t_acc_s_;
  double t;
  if (th <= acc_deg) {
    t = std::sqrt(2.0 * th / a);
  } else if (th <= total_deg_ - acc_deg) {
    t = t_acc_s_ + (th - acc_deg) / v;
  } else {
    t = 2.0 * t_acc_s_ + t_cruise_s_ - std::sqrt(2.0 * (total_deg_ - th) / a);
  }
  return SToMs(t);
}

StrikePlan PlanStrike(const RobotParams& r, double x_hp_cm, double z_hp_cm, double t_h_ms, double tilt_deg) noexcept {
  StrikePlan plan;
  plan.x_hp_cm = x_hp_cm;
  plan.z_hp_cm = z_hp_cm;
  plan.t_h_ms = t_h_ms;
  plan.tilt_deg = tilt_deg;
  plan.swing = SwingProfile::Make(r.swing_total_deg, r.swing_max_speed_deg_s, r.swing_max_accel_deg_s2);
  if (!std::isfinite(x_hp_cm) || !std::isfinite(z_hp_cm) || !std::isfinite(t_h_ms) || !std::isfinite(tilt_deg)) {
    plan.status = KinematicsStatus::kNonFiniteInput;
    return plan;
  }
  // Joint-0: the racket is r to the +X side of the base at phi = 0, so radii the rail
  // allows are x_hp - rail_max .. x_hp - rail_min, intersected with the window.
  const double r_lo = std::max(r.swing_radius_min_cm, x_hp_cm - r.rail_x_max_cm);
  const double r_hi = std::min(r.swing_radius_max_cm, x_hp_cm - r.rail_x_min_cm);
  if (!(r_lo <= r_hi)) {
    plan.status = KinematicsStatus::kRailLimit;
    return plan;
  }
  // Joints 2-4: the preferred radius first, then a bounded sweep over the allowed ones.
  constexpr int kTries = 9;
  const double preferred = std::clamp(r.swing_radius_preferred_cm, r_lo, r_hi);
  KinematicsStatus ik = KinematicsStatus::kOutOfReach;
  for (int i = 0; i <= kTries; ++i) {
    const double radius = i == 0 ? preferred : r_lo + (r_hi - r_lo) * (i - 1) / (kTries - 1);
    ArmPose pose;
    const KinematicsStatus st = ArmInverse(r, {radius, z_hp_cm}, &pose);
    if (st == KinematicsStatus::kOk) {
      ik = st;
      plan.swing_radius_cm = radius;
      plan.rail_x_cm = x_hp_cm - radius;
      plan.arm = pose;
      break;
    }
    if (st == KinematicsStatus::kJointLimit) ik = st;  // report the nearer miss
  }
  if (ik != KinematicsStatus::kOk) {
    plan.status = ik;
    return plan;
  }
  if (!Within(tilt_deg, r.tilt_min_deg, r.tilt_max_deg)) {
    plan.status = KinematicsStatus::kTiltLimit;
    return plan;
  }
  // Joint-1: the plane is start_behind degrees into the swing.
  plan.swing_start_ms = t_h_ms - plan.swing.TimeAtAngle(r.swing_start_behind_deg);
  if (plan.swing_start_ms < r.swing_latency_ms) plan.status = KinematicsStatus::kTooLate;
  return plan;
}

RacketState RacketAt(const RobotParams& r, const StrikePlan& plan, double t_ms) noexcept {
  RacketState s;
  const double tau = t_ms - plan.swing_start_ms;
  s.swing_deg = plan.swing.AngleAt(tau) - r.swing_start_behind_deg;
  const double phi = DegToRad(s.swing_deg);
  const double phi_dot = DegToRad(plan.swing.SpeedAt(tau));  // rad/s
  const Eigen::Vector3d e_r(std::cos(phi), std::sin(phi), 0.0);
  const Eigen::Vector3d e_t(-std::sin(phi), std::cos(phi), 0.0);
  const ArmPoint p = ArmForward(r, plan.arm);
  s.centre_cm = Eigen::Vector3d(plan.rail_x_cm, r.hitting_plane_y_cm, p.z_cm) + p.radial_cm * e_r;
  const double tilt = DegToRad(plan.tilt_deg);
  s.normal = std::cos(tilt) * e_t + std::sin(tilt) * Eigen::Vector3d::UnitZ();
  s.velocity_cm_s = phi_dot * p.radial_cm * e_t;
  return s;
}

}  // namespace spinstrike
