// Allocation-free propagation of a ball state through flight and table bounces, built on
// physics.hpp's Rk4Step and TableBounce (the same models FlightPath integrates).
#include <cmath>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

constexpr int kBisections = 32;  // 1 ms / 2^32: far below the 1e-7 s documented

// Whether a ball meeting the table's plane at p_m touches the table: its centre within one
// radius of the outline (a ball over the edge still meets it; real edge balls bounce up,
// and a predictor that lets such a ball fall through the table misses by tens of cm).
bool OverTable(const TableGeometry& g, const Eigen::Vector3d& p_m, double radius_m) {
  return p_m.y() >= -radius_m && p_m.y() <= g.length_m + radius_m && std::abs(p_m.x()) <= 0.5 * g.width_m + radius_m;
}

// Height of the ball's bottom above the table plane.
double Clearance(const PhysicsParams& ph, const BallState& s) { return s.p_m.z() - ph.ball.radius_m; }

// A bounce inside the step from s (length h) as `mode` allows: the time into the step.
bool FindBounce(const PhysicsParams& ph, const BallState& s, const BallState& end, double h, BounceMode mode,
                double* t_hit) {
  if (mode == BounceMode::kNone) return false;
  if (!(Clearance(ph, s) >= 0.0 && Clearance(ph, end) < 0.0)) return false;
  double lo = 0.0, hi = h;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (Clearance(ph, Rk4Step(ph.ball, s, mid)) >= 0.0) lo = mid;
    else hi = mid;
  }
  const BallState at = Rk4Step(ph.ball, s, hi);
  if (!(at.v_mps.z() < 0.0)) return false;
  if (mode == BounceMode::kTable && !OverTable(ph.geometry, at.p_m, ph.ball.radius_m)) return false;
  *t_hit = hi;
  return true;
}

bool Finite(const BallState& s) { return s.p_m.allFinite() && s.v_mps.allFinite() && s.w_radps.allFinite(); }

}  // namespace

const char* ToString(TableHalf half) { return half == TableHalf::kLauncher ? "launcher" : "robot"; }

TableHalf HalfAt(const TableGeometry& g, const Eigen::Vector3d& p_m) noexcept {
  return p_m.y() > g.net_y_m ? TableHalf::kLauncher : TableHalf::kRobot;
}

BallState ApplyTableBounce(const PhysicsParams& ph, const BallState& before) noexcept {
  BallState after = TableBounce(ph.table, ph.ball.radius_m, before).state;
  const BounceCorrection& c = ph.bounce[static_cast<size_t>(HalfAt(ph.geometry, before.p_m))];
  if (!c.active) return after;
  const double r = ph.ball.radius_m;
  Eigen::Matrix<double, 7, 1> u;
  u << 1.0, before.v_mps, r * before.w_radps;
  BallState corrected = after;
  corrected.v_mps += c.coef * u;
  // A correction that would not lift the ball off the table (far outside the states it was
  // fitted on) is not applied: the propagation would meet the table again at once.
  if (!(corrected.v_mps.z() > 0.25 * after.v_mps.z()) || !corrected.v_mps.allFinite())
    return after;
  return corrected;
}

BallState Advance(const PhysicsParams& ph, const BallState& start, double dt_ms, BounceMode mode,
                  double step_ms) noexcept {
  BallState s = start;
  double left = MsToS(dt_ms);
  const double step = MsToS(step_ms > 0 ? step_ms : 2.0);
  while (left > 0.0) {
    const double h = std::min(step, left);
    const BallState end = Rk4Step(ph.ball, s, h);
    double tb = 0.0;
    if (FindBounce(ph, s, end, h, mode, &tb)) {
      s = ApplyTableBounce(ph, Rk4Step(ph.ball, s, tb));
      left -= tb;
      continue;
    }
    s = end;
    left -= h;
    if (!Finite(s)) break;
  }
  return s;
}

bool PositionsAt(const PhysicsParams& ph, const BallState& start, double t0_ms, const double* t_ms, int n,
                 Eigen::Vector3d* p_cm, BounceMode mode, double step_ms) noexcept {
  BallState s = start;
  double t = t0_ms;
  for (int i = 0; i < n; ++i) {
    if (t_ms[i] < t) return false;
    s = Advance(ph, s, t_ms[i] - t, mode, step_ms);
    t = t_ms[i];
    if (!Finite(s)) return false;
    p_cm[i] = MToCm(1.0) * s.p_m;
  }
  return true;
}

PlaneCrossing PropagateToPlane(const PhysicsParams& ph, const BallState& start, double t_ms, double y_hp_cm,
                               double step_ms, double max_duration_ms, BounceMode first_bounce) noexcept {
  PlaneCrossing out;
  const BounceMode first = first_bounce == BounceMode::kNone ? BounceMode::kTable : first_bounce;
  const double y_hp = CmToM(y_hp_cm);
  const double step = MsToS(step_ms > 0 ? step_ms : 1.0);
  const double t_end = MsToS(max_duration_ms);
  BallState s = start;
  double t = 0.0;
  if (!(s.p_m.y() >= y_hp) || !Finite(s)) return out;
  while (t < t_end) {
    const BallState end = Rk4Step(ph.ball, s, step);
    if (!Finite(end)) return out;
    double tb = 0.0;
    const bool bounce = FindBounce(ph, s, end, step, out.bounces == 0 ? first : BounceMode::kTable, &tb);
    const double h_event = bounce ? tb : step;
    const BallState at_event = bounce ? Rk4Step(ph.ball, s, tb) : end;
    if (at_event.p_m.y() < y_hp) {  // the plane comes first
      double lo = 0.0, hi = h_event;
      for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (Rk4Step(ph.ball, s, mid).p_m.y() >= y_hp) lo = mid;
        else hi = mid;
      }
      const BallState at = Rk4Step(ph.ball, s, hi);
      out.ok = true;
      out.at_plane = at;
      out.x_cm = MToCm(at.p_m.x());
      out.z_cm = MToCm(at.p_m.z());
      out.t_ms = t_ms + SToMs(t + hi);
      return out;
    }
    if (bounce) {
      s = ApplyTableBounce(ph, at_event);
      t += tb;
      if (out.bounces++ == 0) {
        out.t_bounce_ms = t_ms + SToMs(t);
        out.after_bounce = s;
      }
      continue;
    }
    s = end;
    t += step;
    if (s.p_m.z() < ph.geometry.floor_z_m + ph.ball.radius_m) return out;  // on the floor
    if (s.v_mps.y() >= 0.0) return out;  // no longer moving toward the robot
  }
  return out;
}

}  // namespace spinstrike
