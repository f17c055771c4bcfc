#include <Eigen/Geometry>
#include <cmath>

#include "spinstrike/sim.hpp"

namespace spinstrike {

const char* ToString(ServeOutcome o) {
  switch (o) {
    case ServeOutcome::kKept: return "kept";
    case ServeOutcome::kNet: return "net";
    case ServeOutcome::kShort: return "short";
    case ServeOutcome::kLong: return "long";
    case ServeOutcome::kWide: return "wide";
    case ServeOutcome::kDoubleBounce: return "double_bounce";
    case ServeOutcome::kNoPlane: return "no_plane";
    case ServeOutcome::kNotVisible: return "not_visible";
  }
  return "unknown";
}

SimulatedThrow LaunchThrow(const Scenario& s, Rng& rng, double t_launch_ms) {
  // Pick a profile by weight.
  double total = 0.0;
  for (const auto& p : s.launcher.profiles) total += p.weight;
  double pick = rng.Uniform() * total;
  const LaunchProfile* profile = &s.launcher.profiles.back();
  for (const auto& p : s.launcher.profiles) {
    if (pick < p.weight) {
      profile = &p;
      break;
    }
    pick -= p.weight;
  }

  SimulatedThrow t;
  t.spin = profile->spin;
  t.t_launch_ms = t_launch_ms;
  const Eigen::Vector3d p_cm(s.launcher.x_cm.Sample(rng), s.launcher.y_cm.Sample(rng), s.launcher.z_cm.Sample(rng));
  t.launch_deg = profile->elevation_deg.Sample(rng);
  t.speed_cm_s = profile->speed_cm_s.Sample(rng);
  t.azimuth_deg = profile->azimuth_deg.Sample(rng);
  t.spin_rev_s = profile->spin_rev_s.Sample(rng);
  const double tilt_deg = profile->spin_axis_jitter_deg.Sample(rng);
  const double gyro_deg = profile->spin_gyro_jitter_deg.Sample(rng);

  const double el = DegToRad(t.launch_deg), az = DegToRad(t.azimuth_deg);
  const Eigen::Vector3d heading(std::sin(az), -std::cos(az), 0.0);  // horizontal flight direction
  const Eigen::Vector3d dir = std::cos(el) * heading + std::sin(el) * Eigen::Vector3d::UnitZ();
  // Topspin axis for a ball flying along `heading`: w x v points down, i.e. w ~ e_z x heading.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(heading).normalized();
  axis = Eigen::AngleAxisd(DegToRad(tilt_deg), heading) * axis;                  // sidespin part
  axis = Eigen::AngleAxisd(DegToRad(gyro_deg), Eigen::Vector3d::UnitZ()) * axis;  // gyro part
  double sign = 1.0;
  if (t.spin == SpinClass::kBack) sign = -1.0;
  if (t.spin == SpinClass::kNone) {
    // Residual spin of a "no spin" serve about a random axis.
    const Eigen::Vector3d rnd(rng.Normal(), rng.Normal(), rng.Normal());
    axis = rnd.norm() > 1e-12 ? rnd.normalized() : Eigen::Vector3d::UnitX();
  }

  t.launch.p_m = 0.01 * p_cm;
  t.launch.v_mps = 0.01 * t.speed_cm_s * dir;
  t.launch.w_radps = sign * RevPerSToRadPerS(t.spin_rev_s) * axis;

  FlightOptions opt;
  opt.step_s = MsToS(s.step_ms);
  opt.max_duration_s = 4.0;
  opt.hitting_plane_y_m = CmToM(s.hitting_plane_y_cm);
  opt.stop_after_plane_s = MsToS(s.after_plane_ms);
  t.path = FlightPath::Integrate(s.ball, s.table, s.geometry, t.launch, MsToS(t_launch_ms), opt);
  t.outcome = ClassifyServe(s, t.path);
  return t;
}

ServeOutcome ClassifyServe(const Scenario& s, const FlightPath& path) {
  if (path.Find(FlightEventType::kNetHit) != nullptr) return ServeOutcome::kNet;
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  const double t_plane = plane != nullptr ? plane->t_s : 1e300;
  int bounces = 0;
  const FlightEvent* first = nullptr;
  for (const auto& e : path.events()) {
    if (e.type != FlightEventType::kTableBounce || e.t_s > t_plane) continue;
    if (first == nullptr) first = &e;
    ++bounces;
  }
  if (first == nullptr) {
    if (plane != nullptr) return ServeOutcome::kLong;
    const FlightEvent* floor = path.Find(FlightEventType::kFloor);
    if (floor != nullptr && std::abs(floor->before.p_m.x()) > 0.5 * s.geometry.width_m) return ServeOutcome::kWide;
    return ServeOutcome::kLong;
  }
  if (first->before.p_m.y() > s.geometry.net_y_m) return ServeOutcome::kShort;
  if (bounces > 1) return ServeOutcome::kDoubleBounce;
  if (plane == nullptr) return ServeOutcome::kNoPlane;
  return ServeOutcome::kKept;
}

}  // namespace spinstrike
