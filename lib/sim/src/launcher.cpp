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

namespace {

// A normal draw around `mean` inside [lo, hi] (redrawn; the mean itself after 100 misses).
double DrawIn(Rng& rng, double mean, double sd, double lo, double hi) {
  if (!(sd > 0)) return mean;
  for (int k = 0; k < 100; ++k) {
    const double v = rng.Normal(mean, sd);
    if (v >= lo && v <= hi) return v;
  }
  return mean;
}

// This throw's constants (BallToBall), in the ranges ValidateScenario allows.
void DrawConstants(const Scenario& s, Rng& rng, BallModel* ball, SurfaceModel* table) {
  const BallToBall& b = s.ball_to_ball;
  ball->k_drag_per_m = DrawIn(rng, s.ball.k_drag_per_m, b.k_drag_sd_per_m, 0.0, 5.0);
  ball->k_magnus_per_rad = DrawIn(rng, s.ball.k_magnus_per_rad, b.k_magnus_sd_per_rad, -0.1, 0.1);
  table->restitution = DrawIn(rng, s.table.restitution, b.restitution_sd, 1e-3, 1.0);
  table->friction = DrawIn(rng, s.table.friction, b.friction_sd, 0.0, 2.0);
}

}  // namespace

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
  t.ball = s.ball;
  t.table = s.table;
  if (s.ball_to_ball.any()) DrawConstants(s, rng, &t.ball, &t.table);
  t.path = FlightPath::Integrate(t.ball, t.table, s.geometry, t.launch, MsToS(t_launch_ms), opt);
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
  const bool on_server_half = first->before.p_m.y() > s.geometry.net_y_m;
  if (s.serve) {
    // A served ball: first on the launcher's half, then on the robot's only (a slow one
    // bounces there more than once before the plane, as the real launcher's do).
    if (!on_server_half) return ServeOutcome::kLong;
    if (bounces < 2) return plane != nullptr ? ServeOutcome::kLong : ServeOutcome::kNoPlane;
    for (const auto& e : path.events())
      if (e.type == FlightEventType::kTableBounce && &e != first && e.t_s <= t_plane &&
          e.before.p_m.y() > s.geometry.net_y_m)
        return ServeOutcome::kShort;
  } else {
    if (on_server_half) return ServeOutcome::kShort;
    if (bounces > 1) return ServeOutcome::kDoubleBounce;
  }
  if (plane == nullptr) return ServeOutcome::kNoPlane;
  return ServeOutcome::kKept;
}

}  // namespace spinstrike
