#include <cmath>

#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

// Reads a Distribution from a number or a {dist: ...} map at parent[key].
Distribution ReadDistribution(NodeReader& r, const cv::FileNode& parent, const std::string& key,
                              const std::string& path, const Distribution& fallback) {
  // operator[] on a scalar or a list throws (found by fuzz_params); NodeReader's own reads
  // of `parent` say it is not a map.
  if (!parent.isMap()) {
    if (!parent.empty() && !parent.isNone()) r.Fail(path, "its parent is not a map of keys");
    return fallback;
  }
  const cv::FileNode n = parent[key];
  if (n.empty() || n.isNone()) return fallback;
  if (n.isInt() || n.isReal()) return Distribution::Constant(r.Number(parent, key, path, 0.0));
  if (!n.isMap()) {
    r.Fail(path, "expected a number or a map {dist: uniform|normal|choice, ...}");
    return fallback;
  }
  Distribution d;
  const std::string kind = r.Text(n, "dist", path + ".dist", "", true);
  if (kind == "uniform") {
    r.RejectUnknownKeys(n, path, {"dist", "min", "max"});
    d.kind = Distribution::Kind::kUniform;
    d.min = r.Number(n, "min", path + ".min", 0.0, true);
    d.max = r.Number(n, "max", path + ".max", 0.0, true);
    if (d.min > d.max) r.Fail(path, "uniform needs min <= max");
  } else if (kind == "normal") {
    r.RejectUnknownKeys(n, path, {"dist", "mean", "sd", "min", "max"});
    d.kind = Distribution::Kind::kNormal;
    d.value = r.Number(n, "mean", path + ".mean", 0.0, true);
    d.sd = r.Number(n, "sd", path + ".sd", 0.0, true);
    d.min = r.Number(n, "min", path + ".min", -1e300);
    d.max = r.Number(n, "max", path + ".max", 1e300);
    if (d.sd < 0) r.Fail(path + ".sd", "expected sd >= 0");
    if (d.min > d.max) r.Fail(path, "normal needs min <= max");
    else if (d.value < d.min - 3 * d.sd || d.value > d.max + 3 * d.sd)
      r.Fail(path, "mean lies far outside [min, max]: nothing could be drawn");
  } else if (kind == "choice") {
    r.RejectUnknownKeys(n, path, {"dist", "values"});
    d.kind = Distribution::Kind::kChoice;
    d.values = r.Numbers(n, "values", path + ".values", {}, true);
    if (d.values.empty() && n["values"].isSeq()) r.Fail(path + ".values", "empty distribution: give at least one value");
  } else if (!kind.empty()) {
    r.Fail(path + ".dist", "unknown distribution '" + kind + "' (expected uniform, normal or choice)");
  }
  return d;
}

Eigen::Vector3d ReadVec3(NodeReader& r, const cv::FileNode& parent, const std::string& key, const std::string& path,
                         const Eigen::Vector3d& fallback) {
  const cv::FileNode n = parent[key];
  if (n.empty() || n.isNone()) return fallback;
  const std::vector<double> v = r.Numbers(parent, key, path, {});
  if (v.size() != 3) {
    if (r.ok() || !v.empty()) r.Fail(path, "expected [x, y, z]");
    return fallback;
  }
  return {v[0], v[1], v[2]};
}

const std::vector<std::string> kCameraKeys = {"fx", "fy", "cx", "cy", "distortion", "position_cm", "look_at_cm", "roll_deg"};

// `more_keys`: keys the caller reads from the same map (free-running cameras).
CameraConfig ReadCamera(NodeReader& r, const cv::FileNode& n, const std::string& path, const CameraConfig& d,
                        const std::vector<std::string>& more_keys = {}) {
  CameraConfig c = d;
  if (n.empty() || n.isNone()) return c;
  if (!n.isMap()) {
    r.Fail(path, "expected a map");
    return c;
  }
  std::vector<std::string> known = kCameraKeys;
  known.insert(known.end(), more_keys.begin(), more_keys.end());
  r.RejectUnknownKeys(n, path, known);
  c.fx = r.Number(n, "fx", path + ".fx", d.fx);
  c.fy = r.Number(n, "fy", path + ".fy", d.fy);
  c.cx = r.Number(n, "cx", path + ".cx", d.cx);
  c.cy = r.Number(n, "cy", path + ".cy", d.cy);
  c.distortion = r.Numbers(n, "distortion", path + ".distortion", d.distortion);
  c.position_cm = ReadVec3(r, n, "position_cm", path + ".position_cm", d.position_cm);
  c.look_at_cm = ReadVec3(r, n, "look_at_cm", path + ".look_at_cm", d.look_at_cm);
  c.roll_deg = r.Number(n, "roll_deg", path + ".roll_deg", d.roll_deg);
  return c;
}

// The `free_running_cameras` list (FreeRunningCameraConfig); an absent section is none.
std::vector<FreeRunningCameraConfig> ReadFreeRunningCameras(NodeReader& r, const cv::FileNode& root, int width,
                                                            int height) {
  std::vector<FreeRunningCameraConfig> out;
  const cv::FileNode list = root["free_running_cameras"];
  if (list.empty() || list.isNone()) return out;
  if (!list.isSeq()) {
    r.Fail("free_running_cameras", "expected a list of 2 to 4 cameras (- name: ..., fps: ..., position_cm: ...)");
    return out;
  }
  for (int i = 0; i < static_cast<int>(list.size()); ++i) {
    const std::string at = "free_running_cameras[" + std::to_string(i) + "]";
    const cv::FileNode n = list[i];
    FreeRunningCameraConfig c;
    if (!n.isMap()) {
      r.Fail(at, "expected a map (name, fps, position_cm, look_at_cm, ...)");
      out.push_back(c);
      continue;
    }
    const cv::FileNode name = n["name"];
    c.name = name.isInt() ? std::to_string(static_cast<int>(name)) : r.Text(n, "name", at + ".name", "", true);
    c.image_width = r.Integer(n, "image_width", at + ".image_width", width);
    c.image_height = r.Integer(n, "image_height", at + ".image_height", height);
    c.fps = r.Number(n, "fps", at + ".fps", 0.0, true);
    c.time_offset_ms = r.Number(n, "time_offset_ms", at + ".time_offset_ms", 0.0);
    c.jitter_ms = r.Number(n, "jitter_ms", at + ".jitter_ms", 0.0);
    c.phase_ms = r.Number(n, "phase_ms", at + ".phase_ms", 0.0);
    for (const char* key : {"position_cm", "look_at_cm"})
      if (n[key].empty() || n[key].isNone()) r.Fail(at + "." + key, "missing, expected [x, y, z] in cm (table frame)");
    CameraConfig d;  // the principal point defaults to the image centre
    d.cx = 0.5 * c.image_width;
    d.cy = 0.5 * c.image_height;
    c.camera = ReadCamera(r, n, at, d,
                          {"name", "image_width", "image_height", "fps", "time_offset_ms", "jitter_ms", "phase_ms"});
    out.push_back(c);
  }
  return out;
}

void CheckDistribution(std::vector<std::string>& bad, const Distribution& d, const std::string& path, double lo,
                       double hi, const std::string& what) {
  if (d.kind == Distribution::Kind::kChoice && d.values.empty()) {
    bad.push_back(path + ": empty distribution: give at least one value");
    return;
  }
  if (d.Lowest() < lo || d.Highest() > hi)
    bad.push_back(path + ": " + what + " (can draw " + std::to_string(d.Lowest()) + " .. " +
                  std::to_string(d.Highest()) + ")");
}

}  // namespace

Status ValidateScenario(const Scenario& s) {
  std::vector<std::string> bad;
  auto need = [&bad](bool ok, const std::string& path, const std::string& what) {
    if (!ok) bad.push_back(path + ": " + what);
  };
  need(s.ball.radius_m > 0 && s.ball.radius_m < 0.1, "ball.radius_mm", "expected 0 < radius < 100 mm");
  need(s.ball.mass_kg > 0, "ball.mass_g", "expected a positive mass");
  need(s.ball.gravity_mps2 >= 0, "ball.gravity_mps2", "expected >= 0");
  need(s.ball.k_drag_per_m >= 0 && s.ball.k_drag_per_m < 5, "ball.k_drag_per_m", "expected 0 <= k_D < 5");
  need(std::abs(s.ball.k_magnus_per_rad) < 0.1, "ball.k_magnus_per_rad", "expected |k_M| < 0.1");
  need(s.ball.spin_decay_per_s >= 0, "ball.spin_decay_per_s", "expected >= 0");
  need(s.table.restitution > 0 && s.table.restitution <= 1, "table.restitution", "expected 0 < e <= 1");
  need(s.table.friction >= 0 && s.table.friction <= 2, "table.friction", "expected 0 <= mu <= 2");
  const BallToBall& b = s.ball_to_ball;
  need(b.k_drag_sd_per_m >= 0 && b.k_drag_sd_per_m < 1, "ball_to_ball.k_drag_sd_per_m", "expected 0 <= sd < 1");
  need(b.k_magnus_sd_per_rad >= 0 && b.k_magnus_sd_per_rad < 0.05, "ball_to_ball.k_magnus_sd_per_rad",
       "expected 0 <= sd < 0.05");
  need(b.restitution_sd >= 0 && b.restitution_sd < 0.5, "ball_to_ball.restitution_sd", "expected 0 <= sd < 0.5");
  need(b.friction_sd >= 0 && b.friction_sd < 1, "ball_to_ball.friction_sd", "expected 0 <= sd < 1");
  need(s.geometry.floor_z_m < 0, "table.floor_below_cm", "expected a positive height of the table above the floor");
  need(s.step_ms > 0 && s.step_ms <= 1.0, "integrator.step_ms", "expected 0 < step <= 1 ms");
  need(s.hitting_plane_y_cm < 100 && s.hitting_plane_y_cm > -200, "hitting_plane_y_cm",
       "expected a plane on the robot's side, -200 < y < 100 cm (behind its end line or inside it)");
  need(s.after_plane_ms >= 0 && s.after_plane_ms <= 2000, "after_plane_ms", "expected 0..2000 ms");
  need(s.throws > 0 && s.throws <= 1000000, "throws", "expected 1..1000000");
  need(s.max_attempts_per_throw >= 1, "max_attempts_per_throw", "expected >= 1");
  need(s.min_visible_frames >= 11, "min_visible_frames", "expected >= 11 (the features use point 11)");
  CheckDistribution(bad, s.gap_ms, "gap_ms", 0, 1e7, "expected gaps >= 0 ms");
  CheckDistribution(bad, s.launcher.x_cm, "launcher.x_cm", -200, 200, "expected the launcher within 2 m of the centre line");
  CheckDistribution(bad, s.launcher.y_cm, "launcher.y_cm", 137, 600, "expected the launcher on the far side, 137..600 cm");
  CheckDistribution(bad, s.launcher.z_cm, "launcher.z_cm", 0, 200, "expected a height of 0..200 cm above the table");
  need(!s.launcher.profiles.empty(), "launcher.profiles", "empty: give at least one launch profile");
  for (size_t i = 0; i < s.launcher.profiles.size(); ++i) {
    const LaunchProfile& p = s.launcher.profiles[i];
    const std::string at = "launcher.profiles[" + std::to_string(i) + "]";
    need(p.weight > 0, at + ".weight", "expected a positive weight");
    CheckDistribution(bad, p.elevation_deg, at + ".elevation_deg", -60, 60, "expected elevations within +-60 deg");
    CheckDistribution(bad, p.speed_cm_s, at + ".speed_cm_s", 1e-9, 5000, "expected positive speeds below 5000 cm/s");
    CheckDistribution(bad, p.spin_rev_s, at + ".spin_rev_s", 0, 300, "expected spin rates 0..300 rev/s");
    CheckDistribution(bad, p.azimuth_deg, at + ".azimuth_deg", -45, 45, "expected azimuths within +-45 deg");
    CheckDistribution(bad, p.spin_axis_jitter_deg, at + ".spin_axis_jitter_deg", -90, 90,
                      "expected jitter within +-90 deg");
    CheckDistribution(bad, p.spin_gyro_jitter_deg, at + ".spin_gyro_jitter_deg", -90, 90,
                      "expected jitter within +-90 deg");
  }
  const RigConfig& rig = s.rig;
  need(rig.image_width > 0 && rig.image_height > 0, "cameras.image_width", "expected a positive image size");
  need(rig.fps > 0 && rig.fps <= 10000, "cameras.fps", "expected 0 < fps <= 10000");
  need(rig.exposure_ms >= 0 && rig.exposure_ms <= 1000.0 / std::max(rig.fps, 1e-9), "cameras.exposure_ms",
       "expected 0 <= exposure <= frame period");
  need(std::abs(rig.right_time_offset_ms) < 1000.0 / std::max(rig.fps, 1e-9), "cameras.right_time_offset_ms",
       "expected |offset| below one frame period");
  for (const auto& [cam, name] : {std::pair{&rig.left, "cameras.left"}, std::pair{&rig.right, "cameras.right"}}) {
    const std::string at = name;
    need(cam->fx > 0 && cam->fy > 0, at + ".fx", "expected positive focal lengths");
    const size_t nd = cam->distortion.size();
    need(nd == 0 || nd == 4 || nd == 5 || nd == 8, at + ".distortion", "expected 0, 4, 5 or 8 coefficients");
    need((cam->look_at_cm - cam->position_cm).norm() > 1.0, at + ".look_at_cm", "must differ from position_cm");
  }
  need((rig.left.position_cm - rig.right.position_cm).norm() > 1.0, "cameras.right.position_cm",
       "expected a baseline of more than 1 cm");
  const std::vector<FreeRunningCameraConfig>& free = s.free_running_cameras;
  need(free.empty() || (free.size() >= 2 && free.size() <= 4), "free_running_cameras",
       "expected 2 to 4 cameras, got " + std::to_string(free.size()));
  for (size_t i = 0; i < free.size(); ++i) {
    const FreeRunningCameraConfig& c = free[i];
    const std::string at = "free_running_cameras[" + std::to_string(i) + "]";
    need(!c.name.empty() && c.name.find_first_of(",\"\r\n") == std::string::npos &&
             c.name.find_first_not_of(" \t") == 0 && c.name.find_last_not_of(" \t") == c.name.size() - 1,
         at + ".name", "expected a name without commas, quotes or surrounding blanks (it is a CSV field)");
    for (size_t j = 0; j < i; ++j)
      need(c.name != free[j].name, at + ".name",
           "'" + c.name + "' is also free_running_cameras[" + std::to_string(j) + "]'s name");
    need(c.image_width > 0 && c.image_height > 0, at + ".image_width", "expected a positive image size");
    const bool fps_ok = c.fps > 0 && c.fps <= 10000;
    need(fps_ok, at + ".fps", "expected 0 < fps <= 10000");
    need(std::abs(c.time_offset_ms) < 1000, at + ".time_offset_ms", "expected |offset| < 1000 ms");
    if (fps_ok) {
      need(c.jitter_ms >= 0 && c.jitter_ms <= 0.1 * c.period_ms(), at + ".jitter_ms",
           "expected 0 <= jitter <= a tenth of the frame period (" + std::to_string(0.1 * c.period_ms()) +
               " ms), so frames keep their order");
      need(c.phase_ms >= 0 && c.phase_ms < c.period_ms(), at + ".phase_ms",
           "expected 0 <= phase < the frame period (" + std::to_string(c.period_ms()) + " ms)");
    }
    need(c.camera.fx > 0 && c.camera.fy > 0, at + ".fx", "expected positive focal lengths");
    const size_t nd = c.camera.distortion.size();
    need(nd == 0 || nd == 4 || nd == 5 || nd == 8, at + ".distortion", "expected 0, 4, 5 or 8 coefficients");
    need((c.camera.look_at_cm - c.camera.position_cm).norm() > 1.0, at + ".look_at_cm", "must differ from position_cm");
  }
  const NoiseConfig& n = s.noise;
  need(n.pixel_sd_px >= 0 && n.pixel_sd_px < 50, "noise.pixel_sd_px", "expected 0..50 px");
  need(n.radius_sd_px >= 0 && n.radius_sd_px < 50, "noise.radius_sd_px", "expected 0..50 px");
  need(n.dropout_prob >= 0 && n.dropout_prob <= 1, "noise.dropout_prob", "expected a probability 0..1");
  need(n.false_detection_prob >= 0 && n.false_detection_prob <= 1, "noise.false_detection_prob",
       "expected a probability 0..1");
  if (bad.empty()) return Status::Ok();
  std::string msg = (s.path.empty() ? std::string("scenario") : s.path) + ": ";
  for (size_t i = 0; i < bad.size(); ++i) msg += (i ? "; " : "") + bad[i];
  return Error{msg};
}

Result<Scenario> LoadScenario(const std::string& path) {
  auto pf = OpenParamFile(path, kScenarioFormat, {kScenarioVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader r(path);
  Scenario s;
  s.path = path;
  r.RejectUnknownKeys(root, "", {"format", "version", "seed", "throws", "ball", "table", "integrator",
                                  "hitting_plane_y_cm", "after_plane_ms", "gap_ms", "max_attempts_per_throw",
                                  "min_visible_frames", "launcher", "cameras", "noise", "description",
                                  "ball_to_ball", "serve", "free_running_cameras"});
  s.seed = static_cast<std::uint64_t>(std::max(0, r.Integer(root, "seed", "seed", 1)));
  s.throws = r.Integer(root, "throws", "throws", s.throws);
  s.hitting_plane_y_cm = r.Number(root, "hitting_plane_y_cm", "hitting_plane_y_cm", s.hitting_plane_y_cm);
  s.after_plane_ms = r.Number(root, "after_plane_ms", "after_plane_ms", s.after_plane_ms);
  s.max_attempts_per_throw = r.Integer(root, "max_attempts_per_throw", "max_attempts_per_throw", s.max_attempts_per_throw);
  s.min_visible_frames = r.Integer(root, "min_visible_frames", "min_visible_frames", s.min_visible_frames);
  s.gap_ms = ReadDistribution(r, root, "gap_ms", "gap_ms", Distribution::Constant(800));

  const cv::FileNode ball = root["ball"];
  r.RejectUnknownKeys(ball, "ball", {"radius_mm", "mass_g", "gravity_mps2", "k_drag_per_m", "k_magnus_per_rad",
                                     "spin_decay_per_s"});
  s.ball.radius_m = r.Number(ball, "radius_mm", "ball.radius_mm", 20.0) * 1e-3;
  s.ball.mass_kg = r.Number(ball, "mass_g", "ball.mass_g", 2.7) * 1e-3;
  s.ball.gravity_mps2 = r.Number(ball, "gravity_mps2", "ball.gravity_mps2", s.ball.gravity_mps2);
  s.ball.k_drag_per_m = r.Number(ball, "k_drag_per_m", "ball.k_drag_per_m", s.ball.k_drag_per_m);
  s.ball.k_magnus_per_rad = r.Number(ball, "k_magnus_per_rad", "ball.k_magnus_per_rad", s.ball.k_magnus_per_rad);
  s.ball.spin_decay_per_s = r.Number(ball, "spin_decay_per_s", "ball.spin_decay_per_s", s.ball.spin_decay_per_s);

  const cv::FileNode table = root["table"];
  r.RejectUnknownKeys(table, "table", {"restitution", "friction", "floor_below_cm"});
  s.table.restitution = r.Number(table, "restitution", "table.restitution", s.table.restitution);
  s.table.friction = r.Number(table, "friction", "table.friction", s.table.friction);
  s.geometry.floor_z_m = -0.01 * r.Number(table, "floor_below_cm", "table.floor_below_cm", 76.0);

  const cv::FileNode b2b = root["ball_to_ball"];
  r.RejectUnknownKeys(b2b, "ball_to_ball", {"k_drag_sd_per_m", "k_magnus_sd_per_rad", "restitution_sd", "friction_sd"});
  BallToBall& b = s.ball_to_ball;
  b.k_drag_sd_per_m = r.Number(b2b, "k_drag_sd_per_m", "ball_to_ball.k_drag_sd_per_m", 0.0);
  b.k_magnus_sd_per_rad = r.Number(b2b, "k_magnus_sd_per_rad", "ball_to_ball.k_magnus_sd_per_rad", 0.0);
  b.restitution_sd = r.Number(b2b, "restitution_sd", "ball_to_ball.restitution_sd", 0.0);
  b.friction_sd = r.Number(b2b, "friction_sd", "ball_to_ball.friction_sd", 0.0);
  const int serve = r.Integer(root, "serve", "serve", 0);
  if (serve != 0 && serve != 1) r.Fail("serve", "expected 0 (one bounce, on the robot's half) or 1 (served)");
  s.serve = serve == 1;

  const cv::FileNode integ = root["integrator"];
  r.RejectUnknownKeys(integ, "integrator", {"step_ms"});
  s.step_ms = r.Number(integ, "step_ms", "integrator.step_ms", s.step_ms);

  const cv::FileNode launcher = root["launcher"];
  r.RejectUnknownKeys(launcher, "launcher", {"x_cm", "y_cm", "z_cm", "profiles"});
  s.launcher.x_cm = ReadDistribution(r, launcher, "x_cm", "launcher.x_cm", Distribution::Constant(0));
  s.launcher.y_cm = ReadDistribution(r, launcher, "y_cm", "launcher.y_cm", Distribution::Constant(300));
  s.launcher.z_cm = ReadDistribution(r, launcher, "z_cm", "launcher.z_cm", Distribution::Constant(25));
  const cv::FileNode profiles = launcher.isMap() ? launcher["profiles"] : cv::FileNode();
  if (profiles.empty() || profiles.isNone()) {
    r.Fail("launcher.profiles", "missing: give at least one launch profile");
  } else if (!profiles.isSeq()) {
    r.Fail("launcher.profiles", "expected a list of profiles");
  } else {
    int i = 0;
    for (const auto& pn : profiles) {
      const std::string at = "launcher.profiles[" + std::to_string(i++) + "]";
      r.RejectUnknownKeys(pn, at, {"spin", "weight", "elevation_deg", "speed_cm_s", "spin_rev_s", "azimuth_deg",
                                   "spin_axis_jitter_deg", "spin_gyro_jitter_deg"});
      LaunchProfile p;
      const std::string spin = r.Text(pn, "spin", at + ".spin", "", true);
      if (spin == "top") p.spin = SpinClass::kTop;
      else if (spin == "back") p.spin = SpinClass::kBack;
      else if (spin == "none") p.spin = SpinClass::kNone;
      else if (!spin.empty()) r.Fail(at + ".spin", "expected top, back or none, got '" + spin + "'");
      p.weight = r.Number(pn, "weight", at + ".weight", 1.0);
      p.elevation_deg = ReadDistribution(r, pn, "elevation_deg", at + ".elevation_deg", Distribution::Constant(10));
      p.speed_cm_s = ReadDistribution(r, pn, "speed_cm_s", at + ".speed_cm_s", Distribution::Constant(500));
      p.spin_rev_s = ReadDistribution(r, pn, "spin_rev_s", at + ".spin_rev_s", Distribution::Constant(0));
      p.azimuth_deg = ReadDistribution(r, pn, "azimuth_deg", at + ".azimuth_deg", Distribution::Constant(0));
      p.spin_axis_jitter_deg =
          ReadDistribution(r, pn, "spin_axis_jitter_deg", at + ".spin_axis_jitter_deg", Distribution::Constant(0));
      p.spin_gyro_jitter_deg =
          ReadDistribution(r, pn, "spin_gyro_jitter_deg", at + ".spin_gyro_jitter_deg", p.spin_axis_jitter_deg);
      s.launcher.profiles.push_back(p);
    }
  }

  const cv::FileNode cams = root["cameras"];
  r.RejectUnknownKeys(cams, "cameras", {"image_width", "image_height", "fps", "right_time_offset_ms", "exposure_ms",
                                        "left", "right"});
  s.rig.image_width = r.Integer(cams, "image_width", "cameras.image_width", s.rig.image_width);
  s.rig.image_height = r.Integer(cams, "image_height", "cameras.image_height", s.rig.image_height);
  s.rig.fps = r.Number(cams, "fps", "cameras.fps", s.rig.fps);
  s.rig.right_time_offset_ms = r.Number(cams, "right_time_offset_ms", "cameras.right_time_offset_ms", 0.0);
  s.rig.exposure_ms = r.Number(cams, "exposure_ms", "cameras.exposure_ms", s.rig.exposure_ms);
  CameraConfig left_default, right_default;
  left_default.position_cm = {-50, -200, 150};
  left_default.look_at_cm = {0, 160, 0};
  right_default.position_cm = {50, -200, 150};
  right_default.look_at_cm = {0, 160, 0};
  s.rig.left = ReadCamera(r, cams.isMap() ? cams["left"] : cv::FileNode(), "cameras.left", left_default);
  s.rig.right = ReadCamera(r, cams.isMap() ? cams["right"] : cv::FileNode(), "cameras.right", right_default);

  s.free_running_cameras = ReadFreeRunningCameras(r, root, s.rig.image_width, s.rig.image_height);

  const cv::FileNode noise = root["noise"];
  r.RejectUnknownKeys(noise, "noise", {"pixel_sd_px", "radius_sd_px", "dropout_prob", "false_detection_prob"});
  s.noise.pixel_sd_px = r.Number(noise, "pixel_sd_px", "noise.pixel_sd_px", s.noise.pixel_sd_px);
  s.noise.radius_sd_px = r.Number(noise, "radius_sd_px", "noise.radius_sd_px", s.noise.radius_sd_px);
  s.noise.dropout_prob = r.Number(noise, "dropout_prob", "noise.dropout_prob", s.noise.dropout_prob);
  s.noise.false_detection_prob =
      r.Number(noise, "false_detection_prob", "noise.false_detection_prob", s.noise.false_detection_prob);

  if (!r.ok()) return r.ToError();
  if (Status v = ValidateScenario(s); !v) return v.error();
  return s;
}

}  // namespace spinstrike
