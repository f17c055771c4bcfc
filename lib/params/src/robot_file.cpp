// robot.yml (spinstrike_params).
#include <opencv2/core.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

// A required [min, max] pair.
void Range(NodeReader& reader, const cv::FileNode& parent, const std::string& key, const std::string& path,
           double& lo, double& hi) {
  const auto v = reader.Numbers(parent, key, path, {}, true);
  if (v.empty()) return;
  if (v.size() != 2) {
    reader.Fail(path, "expected [min, max]");
    return;
  }
  lo = v[0];
  hi = v[1];
}

cv::FileNode Section(NodeReader& reader, const cv::FileNode& root, const std::string& key,
                     const std::vector<std::string>& known) {
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone() || !n.isMap()) {
    reader.Fail(key, "missing, expected a map");
    return {};
  }
  reader.RejectUnknownKeys(n, key, known);
  return n;
}

}  // namespace

Result<RobotParams> LoadRobotParams(const std::string& path) {
  auto file = OpenParamFile(path, kRobotFormat, {kRobotVersion});
  if (!file) return file.error();
  const cv::FileNode root = file->fs.root();
  NodeReader rd(path);
  rd.RejectUnknownKeys(root, "",
                       {"format", "version", "description", "provenance", "hitting_plane_y_cm", "rail", "swing_radius",
                        "arm", "swing", "tilt_deg", "joints"});
  RobotParams r;
  r.hitting_plane_y_cm = rd.Number(root, "hitting_plane_y_cm", "hitting_plane_y_cm", r.hitting_plane_y_cm, true);
  Range(rd, root, "tilt_deg", "tilt_deg", r.tilt_min_deg, r.tilt_max_deg);
  if (const cv::FileNode n = Section(rd, root, "rail", {"x_cm"}); !n.empty()) Range(rd, n, "x_cm", "rail.x_cm", r.rail_x_min_cm, r.rail_x_max_cm);
  if (const cv::FileNode n = Section(rd, root, "swing_radius", {"range_cm", "preferred_cm"}); !n.empty()) {
    Range(rd, n, "range_cm", "swing_radius.range_cm", r.swing_radius_min_cm, r.swing_radius_max_cm);
    r.swing_radius_preferred_cm = rd.Number(n, "preferred_cm", "swing_radius.preferred_cm", 0.0, true);
  }
  if (const cv::FileNode n = Section(rd, root, "arm",
                                     {"joint2_height_cm", "joint2_offset_cm", "l2_cm", "l3_cm", "l4_cm", "theta2_deg",
                                      "theta3_deg", "theta4_deg", "elbow"});
      !n.empty()) {
    r.joint2_height_cm = rd.Number(n, "joint2_height_cm", "arm.joint2_height_cm", 0.0, true);
    r.joint2_offset_cm = rd.Number(n, "joint2_offset_cm", "arm.joint2_offset_cm", 0.0, true);
    r.l2_cm = rd.Number(n, "l2_cm", "arm.l2_cm", 0.0, true);
    r.l3_cm = rd.Number(n, "l3_cm", "arm.l3_cm", 0.0, true);
    r.l4_cm = rd.Number(n, "l4_cm", "arm.l4_cm", 0.0, true);
    Range(rd, n, "theta2_deg", "arm.theta2_deg", r.theta2_min_deg, r.theta2_max_deg);
    Range(rd, n, "theta3_deg", "arm.theta3_deg", r.theta3_min_deg, r.theta3_max_deg);
    Range(rd, n, "theta4_deg", "arm.theta4_deg", r.theta4_min_deg, r.theta4_max_deg);
    const std::string elbow = rd.Text(n, "elbow", "arm.elbow", "up", true);
    if (elbow != "up" && elbow != "down") rd.Fail("arm.elbow", "expected 'up' or 'down', got '" + elbow + "'");
    r.elbow_up = elbow != "down";
  }
  if (const cv::FileNode n = Section(rd, root, "swing",
                                     {"start_behind_deg", "total_deg", "max_speed_deg_s", "max_accel_deg_s2",
                                      "latency_ms"});
      !n.empty()) {
    r.swing_start_behind_deg = rd.Number(n, "start_behind_deg", "swing.start_behind_deg", 0.0, true);
    r.swing_total_deg = rd.Number(n, "total_deg", "swing.total_deg", 0.0, true);
    r.swing_max_speed_deg_s = rd.Number(n, "max_speed_deg_s", "swing.max_speed_deg_s", 0.0, true);
    r.swing_max_accel_deg_s2 = rd.Number(n, "max_accel_deg_s2", "swing.max_accel_deg_s2", 0.0, true);
    r.swing_latency_ms = rd.Number(n, "latency_ms", "swing.latency_ms", 0.0, true);
  }
  // Optional: without it the posture joints reach their targets at once.
  if (const cv::FileNode n = root["joints"]; !n.empty()) {
    if (!n.isMap()) {
      rd.Fail("joints", "expected a map");
    } else {
      rd.RejectUnknownKeys(n, "joints", {"rail_speed_cm_s", "arm_speed_deg_s", "tilt_speed_deg_s", "home"});
      r.rail_speed_cm_s = rd.Number(n, "rail_speed_cm_s", "joints.rail_speed_cm_s", 0.0, true);
      r.arm_speed_deg_s = rd.Number(n, "arm_speed_deg_s", "joints.arm_speed_deg_s", 0.0, true);
      r.tilt_speed_deg_s = rd.Number(n, "tilt_speed_deg_s", "joints.tilt_speed_deg_s", 0.0, true);
      const cv::FileNode h = n["home"];
      if (h.empty() || !h.isMap()) {
        rd.Fail("joints.home", "missing, expected a map");
      } else {
        rd.RejectUnknownKeys(h, "joints.home", {"rail_x_cm", "z_cm", "tilt_deg"});
        r.home_rail_x_cm = rd.Number(h, "rail_x_cm", "joints.home.rail_x_cm", 0.0, true);
        r.home_z_cm = rd.Number(h, "z_cm", "joints.home.z_cm", 0.0, true);
        r.home_tilt_deg = rd.Number(h, "tilt_deg", "joints.home.tilt_deg", 0.0, true);
      }
    }
  }
  if (!rd.ok()) return rd.ToError();
  for (const auto& problem : r.Validate())
    rd.Fail(problem.substr(0, problem.find(": ")), problem.substr(problem.find(": ") + 2));
  if (!rd.ok()) return rd.ToError();
  return r;
}

}  // namespace spinstrike
