#include "spinstrike/physics.hpp"

#include <algorithm>
#include <cmath>

namespace spinstrike {

using Eigen::Vector3d;

Vector3d FlightAcceleration(const BallModel& ball, const Vector3d& v_mps, const Vector3d& w_radps) noexcept {
  Vector3d a = -ball.k_drag_per_m * v_mps.norm() * v_mps + ball.k_magnus_per_rad * w_radps.cross(v_mps);
  a.z() -= ball.gravity_mps2;
  return a;
}

BallState Rk4Step(const BallModel& ball, const BallState& s, double h) noexcept {
  // State derivative: (v, a(v, w), -decay w). The spin ODE is linear and decoupled, so its
  // RK4 stages are evaluated alongside for consistency with the velocity stages.
  const double d = ball.spin_decay_per_s;
  const Vector3d& p0 = s.p_m;
  const Vector3d& v0 = s.v_mps;
  const Vector3d& w0 = s.w_radps;

  const Vector3d k1p = v0;
  const Vector3d k1v = FlightAcceleration(ball, v0, w0);
  const Vector3d k1w = -d * w0;

  const Vector3d v2 = v0 + 0.5 * h * k1v;
  const Vector3d w2 = w0 + 0.5 * h * k1w;
  const Vector3d k2p = v2;
  const Vector3d k2v = FlightAcceleration(ball, v2, w2);
  const Vector3d k2w = -d * w2;

  const Vector3d v3 = v0 + 0.5 * h * k2v;
  const Vector3d w3 = w0 + 0.5 * h * k2w;
  const Vector3d k3p = v3;
  const Vector3d k3v = FlightAcceleration(ball, v3, w3);
  const Vector3d k3w = -d * w3;

  const Vector3d v4 = v0 + h * k3v;
  const Vector3d w4 = w0 + h * k3w;
  const Vector3d k4p = v4;
  const Vector3d k4v = FlightAcceleration(ball, v4, w4);
  const Vector3d k4w = -d * w4;

  BallState out;
  out.p_m = p0 + (h / 6.0) * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
  out.v_mps = v0 + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  out.w_radps = w0 + (h / 6.0) * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
  return out;
}

ImpactResult SurfaceImpact(const SurfaceModel& surface, double r, const BallState& before,
                           const Vector3d& normal, const Vector3d& surface_v) noexcept {
  ImpactResult result;
  result.state = before;
  const Vector3d n = normal.normalized();
  const Vector3d v_rel = before.v_mps - surface_v;
  const double v_n = v_rel.dot(n);
  if (!(v_n < 0.0)) return result;  // separating or grazing: no impulse

  const Vector3d u = v_rel + before.w_radps.cross(-r * n);  // contact-point velocity
  const Vector3d u_t = u - u.dot(n) * n;
  const double e = surface.restitution;
  const double slip = u_t.norm();
  constexpr double kRollingAlpha = 0.4;  // 2/5: slip ends during contact (thin shell)
  double alpha = kRollingAlpha;
  if (slip > 0.0) alpha = std::min(surface.friction * (1.0 + e) * std::abs(v_n) / slip, kRollingAlpha);
  result.alpha = alpha;
  result.rolling = alpha >= kRollingAlpha;

  const Vector3d v_rel_after = v_rel - (1.0 + e) * v_n * n - alpha * u_t;
  result.state.v_mps = surface_v + v_rel_after;
  result.state.w_radps = before.w_radps + (3.0 * alpha / (2.0 * r)) * n.cross(u_t);
  return result;
}

ImpactResult TableBounce(const SurfaceModel& table, double radius_m, const BallState& before) noexcept {
  return SurfaceImpact(table, radius_m, before, Vector3d::UnitZ(), Vector3d::Zero());
}

double BallEnergyJ(const BallModel& ball, const BallState& s) noexcept {
  const double inertia = (2.0 / 3.0) * ball.mass_kg * ball.radius_m * ball.radius_m;
  return 0.5 * ball.mass_kg * s.v_mps.squaredNorm() + 0.5 * inertia * s.w_radps.squaredNorm();
}

const char* ToString(FlightEventType type) {
  switch (type) {
    case FlightEventType::kTableBounce: return "table_bounce";
    case FlightEventType::kNetCleared: return "net_cleared";
    case FlightEventType::kNetHit: return "net_hit";
    case FlightEventType::kHittingPlane: return "hitting_plane";
    case FlightEventType::kFloor: return "floor";
    case FlightEventType::kTimeLimit: return "time_limit";
  }
  return "unknown";
}

}  // namespace spinstrike
