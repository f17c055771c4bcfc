// RobotParams::Validate: the invariants PlanStrike relies on (see kinematics.hpp).
#include <cmath>

#include "spinstrike/kinematics.hpp"

namespace spinstrike {

Violations RobotParams::Validate() const {
  const RobotParams& r = *this;
  std::vector<std::string> out;
  const std::pair<const char*, double> values[] = {
      {"hitting_plane_y_cm", r.hitting_plane_y_cm}, {"rail.x_min_cm", r.rail_x_min_cm},
      {"rail.x_max_cm", r.rail_x_max_cm}, {"swing_radius.min_cm", r.swing_radius_min_cm},
      {"swing_radius.max_cm", r.swing_radius_max_cm}, {"swing_radius.preferred_cm", r.swing_radius_preferred_cm},
      {"arm.joint2_height_cm", r.joint2_height_cm}, {"arm.joint2_offset_cm", r.joint2_offset_cm},
      {"arm.l2_cm", r.l2_cm}, {"arm.l3_cm", r.l3_cm}, {"arm.l4_cm", r.l4_cm},
      {"arm.theta2_deg", r.theta2_min_deg + r.theta2_max_deg}, {"arm.theta3_deg", r.theta3_min_deg + r.theta3_max_deg},
      {"arm.theta4_deg", r.theta4_min_deg + r.theta4_max_deg}, {"swing.start_behind_deg", r.swing_start_behind_deg},
      {"swing.total_deg", r.swing_total_deg}, {"swing.max_speed_deg_s", r.swing_max_speed_deg_s},
      {"swing.max_accel_deg_s2", r.swing_max_accel_deg_s2}, {"swing.latency_ms", r.swing_latency_ms},
      {"tilt_deg", r.tilt_min_deg + r.tilt_max_deg}, {"joints.rail_speed_cm_s", r.rail_speed_cm_s},
      {"joints.arm_speed_deg_s", r.arm_speed_deg_s}, {"joints.tilt_speed_deg_s", r.tilt_speed_deg_s},
      {"joints.home.rail_x_cm", r.home_rail_x_cm}, {"joints.home.z_cm", r.home_z_cm},
      {"joints.home.tilt_deg", r.home_tilt_deg}};
  for (const auto& [key, v] : values)
    if (!std::isfinite(v)) out.push_back(std::string(key) + ": expected finite numbers");
  if (!out.empty()) return out;
  if (std::fabs(r.hitting_plane_y_cm) > 1000)
    out.push_back("hitting_plane_y_cm: expected a plane within 1000 cm of the table's end line");
  auto range = [&](const char* key, double lo, double hi) {
    if (!(lo < hi)) out.push_back(std::string(key) + ": expected [min, max] with min < max");
  };
  range("rail", r.rail_x_min_cm, r.rail_x_max_cm);
  range("swing_radius", r.swing_radius_min_cm, r.swing_radius_max_cm);
  if (r.swing_radius_min_cm <= 0.0) out.push_back("swing_radius.min_cm: must be positive");
  if (!(r.swing_radius_preferred_cm >= r.swing_radius_min_cm && r.swing_radius_preferred_cm <= r.swing_radius_max_cm))
    out.push_back("swing_radius.preferred_cm: must lie inside [min_cm, max_cm]");
  for (const auto& [key, v] : {std::pair{"arm.l2_cm", r.l2_cm}, std::pair{"arm.l3_cm", r.l3_cm},
                               std::pair{"arm.l4_cm", r.l4_cm}})
    if (!(v > 0.0)) out.push_back(std::string(key) + ": link length must be positive");
  range("arm.theta2_deg", r.theta2_min_deg, r.theta2_max_deg);
  range("arm.theta3_deg", r.theta3_min_deg, r.theta3_max_deg);
  range("arm.theta4_deg", r.theta4_min_deg, r.theta4_max_deg);
  range("tilt_deg", r.tilt_min_deg, r.tilt_max_deg);
  if (!(r.swing_total_deg > 0.0 && r.swing_total_deg <= 360.0)) out.push_back("swing.total_deg: expected 0 < total <= 360");
  if (!(r.swing_start_behind_deg > 0.0 && r.swing_start_behind_deg < r.swing_total_deg))
    out.push_back("swing.start_behind_deg: expected 0 < start_behind < total_deg (the plane must be inside the swing)");
  if (!(r.swing_max_speed_deg_s > 0.0)) out.push_back("swing.max_speed_deg_s: must be positive");
  if (!(r.swing_max_accel_deg_s2 > 0.0)) out.push_back("swing.max_accel_deg_s2: must be positive");
  if (r.swing_latency_ms < 0.0) out.push_back("swing.latency_ms: must not be negative");
  for (const auto& [key, v] : {std::pair{"joints.rail_speed_cm_s", r.rail_speed_cm_s},
                               std::pair{"joints.arm_speed_deg_s", r.arm_speed_deg_s},
                               std::pair{"joints.tilt_speed_deg_s", r.tilt_speed_deg_s}})
    if (v < 0.0) out.push_back(std::string(key) + ": must not be negative (0: reached at once)");
  if (!(r.home_rail_x_cm >= r.rail_x_min_cm && r.home_rail_x_cm <= r.rail_x_max_cm))
    out.push_back("joints.home.rail_x_cm: must lie on the rail");
  if (!(r.home_tilt_deg >= r.tilt_min_deg && r.home_tilt_deg <= r.tilt_max_deg))
    out.push_back("joints.home.tilt_deg: must lie inside tilt_deg");
  return out;
}

}  // namespace spinstrike
