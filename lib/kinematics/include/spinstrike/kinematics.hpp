// spinstrike/kinematics.hpp — the arm of Sun et al. 2024 (§2.1, §4): Joint-0 slide,
// Joint-1 swing, planar Joints 2-4, Joint-5 racket tilt; posture, inverse kinematics,
// the trapezoidal swing and the racket's pose and velocity at any time.
//
// Geometry (docs/kinematics.md has the sketch and every assumed value):
// - Joint-0 slides the base along world X on a rail in the hitting plane y = y_hp.
// - Joint-1 turns the arm about a vertical axis through the base (x = rail_x_cm,
//   y = y_hp): the paper's "swing along Z". The swing angle phi is 0 when the arm lies in
//   the hitting plane pointing +X, negative behind it (y < y_hp); the swing runs from
//   -start_behind_deg to total_deg - start_behind_deg, counter-clockwise seen from above.
// - Joints 2-4 are a planar chain in the arm's vertical plane: link l2 from Joint-2 (at
//   height joint2_height_cm, radial offset joint2_offset_cm), l3, then l4 (handle to
//   racket centre) held horizontal and radial (theta2 + theta3 + theta4 = 0), so the
//   racket centre sits at swing radius r = horizontal distance from the Joint-1 axis.
// - Joint-5 turns the racket about l4 (the radial axis): tilt_deg pitches the face
//   normal n = cos(tilt) e_t + sin(tilt) e_z, where e_t is the swing direction (+Y at
//   phi = 0). Positive tilt opens the face (backspin), negative closes it (topspin) —
//   the sign of spinstrike/fuzzy.hpp.
// Angles: theta2 from the horizontal radial direction, up positive; theta3, theta4
// relative to the previous link, counter-clockwise in the (radial, up) plane.
//
// Units: cm, ms, deg in every name; the time origin is the caller's (the predictors'
// T_h counts from point 11). Everything in the runtime part is noexcept and allocates
// nothing. Target spinstrike_kinematics (Eigen only); robot.yml is read by
// spinstrike/params.hpp (LoadRobotParams).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

// Robot geometry and limits (robot.yml, format spinstrike-robot, version 1).
struct RobotParams {
  double hitting_plane_y_cm = table::kDefaultHittingPlaneYCm;
  // Joint-0 rail.
  double rail_x_min_cm = -130.0, rail_x_max_cm = 90.0;
  // Swing radius window (the paper's 40-50 cm) and the radius aimed for.
  double swing_radius_min_cm = 40.0, swing_radius_max_cm = 50.0, swing_radius_preferred_cm = 45.0;
  // Joints 2-4.
  double joint2_height_cm = 20.0, joint2_offset_cm = 0.0;
  double l2_cm = 25.0, l3_cm = 25.0, l4_cm = 20.0;
  double theta2_min_deg = -90.0, theta2_max_deg = 150.0;
  double theta3_min_deg = -160.0, theta3_max_deg = 160.0;
  double theta4_min_deg = -160.0, theta4_max_deg = 160.0;
  bool elbow_up = true;  // preferred branch; the other is tried when limits forbid it
  // Joint-1 swing.
  double swing_start_behind_deg = 30.0, swing_total_deg = 120.0;
  double swing_max_speed_deg_s = 600.0, swing_max_accel_deg_s2 = 6000.0;
  // Latency from a frame's exposure to the motor command it leads to (transfer, processing,
  // communication): a plan made from a frame at t can start its swing no earlier than t + latency.
  double swing_latency_ms = 0.0;
  // Joint-5.
  double tilt_min_deg = -45.0, tilt_max_deg = 45.0;
  // The posture joints' speed limits (Joint-0 cm/s; Joints 2-4 and 5 deg/s; 0: reached at once)
  // and the posture they wait in between throws (rail position, racket height at the preferred
  // radius, tilt). Used by the closed loop's arm (spinstrike/closed_loop.hpp), not by planning.
  double rail_speed_cm_s = 0.0, arm_speed_deg_s = 0.0, tilt_speed_deg_s = 0.0;
  double home_rail_x_cm = -40.0, home_z_cm = 20.0, home_tilt_deg = 0.0;
  // Every violated constraint, each naming its robot.yml key. Empty when valid.
  Violations Validate() const;
};

enum class KinematicsStatus {
  kOk = 0,
  kNonFiniteInput,
  kRailLimit,    // no rail position keeps the swing radius inside its window
  kOutOfReach,   // the planar chain cannot reach the contact height at any allowed radius
  kJointLimit,   // reachable, but only outside the joint limits
  kTiltLimit,    // requested tilt outside Joint-5's limits
  kTooLate,      // T_h is too short: the swing would have to start before the latency
};
const char* ToString(KinematicsStatus status) noexcept;

// Joints 2-4.
struct ArmPose {
  double theta2_deg = 0.0, theta3_deg = 0.0, theta4_deg = 0.0;
};
// A point in the arm plane: radial distance from the Joint-1 axis and height above the
// table surface (cm).
struct ArmPoint {
  double radial_cm = 0.0, z_cm = 0.0;
};

// Racket centre of a pose. Real-time safe.
ArmPoint ArmForward(const RobotParams& robot, const ArmPose& pose) noexcept;
// The pose that puts the racket centre at `target` with l4 horizontal; tries the
// preferred elbow branch first. kOutOfReach / kJointLimit when impossible. Real-time safe.
KinematicsStatus ArmInverse(const RobotParams& robot, const ArmPoint& target, ArmPose* pose) noexcept;

// Joint-1 trapezoidal point-to-point profile from rest to rest: accelerate at the
// maximum, cruise at the peak speed, decelerate. Invariant: the area under the speed
// curve equals total_deg (a triangle when the maximum speed is never reached).
class SwingProfile {
 public:
  SwingProfile() = default;
  // Requires total_deg, max_speed_deg_s, max_accel_deg_s2 > 0 (RobotParams::Validate).
  static SwingProfile Make(double total_deg, double max_speed_deg_s, double max_accel_deg_s2) noexcept;
  double total_deg() const noexcept { return total_deg_; }
  double peak_speed_deg_s() const noexcept { return peak_deg_s_; }
  double accel_ms() const noexcept { return 1e3 * t_acc_s_; }
  double cruise_ms() const noexcept { return 1e3 * t_cruise_s_; }
  double duration_ms() const noexcept { return 1e3 * (2.0 * t_acc_s_ + t_cruise_s_); }
  // Angle travelled and speed at tau_ms after the start (clamped to [0, duration]).
  double AngleAt(double tau_ms) const noexcept;
  double SpeedAt(double tau_ms) const noexcept;  // deg/s
  // Time after the start at which the travelled angle is angle_deg (in [0, total]).
  double TimeAtAngle(double angle_deg) const noexcept;

 private:
  double total_deg_ = 0.0, accel_deg_s2_ = 0.0, peak_deg_s_ = 0.0, t_acc_s_ = 0.0, t_cruise_s_ = 0.0;
};

// A planned strike: all joint targets and the swing's start time.
struct StrikePlan {
  KinematicsStatus status = KinematicsStatus::kOk;
  double x_hp_cm = 0.0, z_hp_cm = 0.0, t_h_ms = 0.0;  // what was asked for
  double rail_x_cm = 0.0;                             // Joint-0
  double swing_radius_cm = 0.0;
  ArmPose arm;                                        // Joints 2-4
  double tilt_deg = 0.0;                              // Joint-5
  SwingProfile swing;                                 // Joint-1
  double swing_start_ms = 0.0;  // same clock as t_h_ms; the racket crosses the plane at t_h_ms
};

// Plans the strike that meets a ball at (x_hp, y_hp, z_hp) at time t_h_ms with the given
// tilt. Joint-0 puts the swing radius at its preferred value (or the nearest the rail
// allows), other radii in the window are tried when the chain cannot reach; the swing
// starts so that 30 deg (start_behind) into it — the hitting plane — falls on t_h_ms.
// On failure the status says why; fields computed so far are filled. Real-time safe.
StrikePlan PlanStrike(const RobotParams& robot, double x_hp_cm, double z_hp_cm, double t_h_ms,
                      double tilt_deg) noexcept;

// The racket at time t_ms (same clock as the plan): centre, unit face normal, velocity.
// Before the swing starts the arm waits at the start angle; after it ends, at the end.
struct RacketState {
  Eigen::Vector3d centre_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  Eigen::Vector3d velocity_cm_s = Eigen::Vector3d::Zero();
  double swing_deg = 0.0;  // Joint-1 angle phi, 0 in the hitting plane
};
RacketState RacketAt(const RobotParams& robot, const StrikePlan& plan, double t_ms) noexcept;

}  // namespace spinstrike
