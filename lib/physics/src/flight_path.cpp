#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "spinstrike/physics.hpp"

namespace spinstrike {
namespace {

// Event functions g(state); an event happens where g changes sign in the given direction.
enum EventFn { kTable = 0, kNet, kFloor, kPlane, kEventFnCount };

double EventValue(EventFn fn, const BallState& s, double r, const TableGeometry& g, double plane_y) {
  switch (fn) {
    case kTable: return s.p_m.z() - r;
    case kNet: return s.p_m.y() - g.net_y_m;
    case kFloor: return s.p_m.z() - (g.floor_z_m + r);
    case kPlane: return s.p_m.y() - plane_y;
    default: return 1.0;
  }
}

// Direction of the sign change that counts: +1 rising, -1 falling, 0 either.
int EventDirection(EventFn fn) {
  switch (fn) {
    case kTable: return -1;
    case kNet: return 0;
    case kFloor: return -1;
    case kPlane: return -1;
    default: return 0;
  }
}

bool Crosses(double g0, double g1, int direction) {
  if (direction < 0) return g0 > 0.0 && g1 <= 0.0;
  if (direction > 0) return g0 < 0.0 && g1 >= 0.0;
  return (g0 > 0.0 && g1 <= 0.0) || (g0 < 0.0 && g1 >= 0.0);
}

// Root of h -> g(Rk4Step(s, h)) on [0, h1] with g(0) = g0, g(h1) = g1 of opposite signs,
// by the Illinois variant of regula falsi (superlinear, always bracketed).
double LocateEvent(const BallModel& ball, const BallState& s, EventFn fn, double g0, double h1, double g1,
                   double r, const TableGeometry& geom, double plane_y, double tol_s) {
  double a = 0.0, fa = g0, b = h1, fb = g1;
  int side = 0;
  for (int it = 0; it < 200 && b - a > tol_s; ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = EventValue(fn, Rk4Step(ball, s, c), r, geom, plane_y);
    if (fc == 0.0) return c;
    if ((fc > 0.0) == (fb > 0.0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  // Return the end on the far side of the crossing so the event is never reported early.
  return b;
}

bool InsideTable(const Eigen::Vector3d& p, const TableGeometry& g) {
  return std::abs(p.x()) <= 0.5 * g.width_m && p.y() >= 0.0 && p.y() <= g.length_m;
}

}  // namespace

FlightPath FlightPath::Integrate(const BallModel& ball, const SurfaceModel& table, const TableGeometry& geom,
                                 const BallState& start, double t0_s, const FlightOptions& opt) {
  FlightPath path;
  path.ball_ = ball;
  path.segments_.push_back({{t0_s}, {start}});
  const double r = ball.radius_m;
  const double plane_y = opt.hitting_plane_y_m;
  double t = t0_s;
  double t_end = t0_s + opt.max_duration_s;
  BallState s = start;
  int skip_fn = -1;  // event located at the current node: not to be found again from it

  auto push_node = [&path](double tn, const BallState& sn) {
    path.segments_.back().t_s.push_back(tn);
    path.segments_.back().state.push_back(sn);
  };

  while (true) {
    const double h = std::min(opt.step_s, t_end - t);
    if (h <= 0.0) {
      path.events_.push_back({FlightEventType::kTimeLimit, t, s, s, false});
      break;
    }
    const BallState next = Rk4Step(ball, s, h);

    // Earliest located root among the event functions that change sign in this step.
    int hit_fn = -1;
    double hit_h = std::numeric_limits<double>::infinity();
    for (int fn = 0; fn < kEventFnCount; ++fn) {
      if (fn == skip_fn) continue;
      const auto efn = static_cast<EventFn>(fn);
      const double g0 = EventValue(efn, s, r, geom, plane_y);
      const double g1 = EventValue(efn, next, r, geom, plane_y);
      if (!Crosses(g0, g1, EventDirection(efn))) continue;
      const double root = LocateEvent(ball, s, efn, g0, h, g1, r, geom, plane_y, opt.event_tolerance_s);
      if (efn == kTable && !InsideTable(Rk4Step(ball, s, root).p_m, geom)) continue;  // beside the table
      if (root < hit_h) {
        hit_h = root;
        hit_fn = fn;
      }
    }
    skip_fn = -1;
    if (hit_fn < 0) {
      t += h;
      s = next;
      push_node(t, s);
      continue;
    }

    t += hit_h;
    s = Rk4Step(ball, s, hit_h);
    push_node(t, s);
    skip_fn = hit_fn;
    switch (static_cast<EventFn>(hit_fn)) {
      case kTable: {
        const ImpactResult impact = TableBounce(table, r, s);
        path.events_.push_back({FlightEventType::kTableBounce, t, s, impact.state, impact.rolling});
        s = impact.state;
        path.segments_.push_back({{t}, {s}});
        break;
      }
      case kNet: {
        const bool between_posts = std::abs(s.p_m.x()) < 0.5 * geom.width_m + geom.net_post_overhang_m;
        const bool below_top = s.p_m.z() - r < geom.net_height_m;
        const bool hit = between_posts && below_top && s.p_m.z() + r > 0.0;
        path.events_.push_back({hit ? FlightEventType::kNetHit : FlightEventType::kNetCleared, t, s, s, false});
        if (hit) return path;
        break;
      }
      case kFloor:
        path.events_.push_back({FlightEventType::kFloor, t, s, s, false});
        return path;
      case kPlane:
        path.events_.push_back({FlightEventType::kHittingPlane, t, s, s, false});
        if (opt.stop_after_plane_s >= 0.0) t_end = std::min(t_end, t + opt.stop_after_plane_s);
        break;
      default: break;
    }
  }
  return path;
}

BallState FlightPath::StateAt(double t_s) const {
  // The last segment whose start is <= t (a bounce time belongs to the segment after it).
  auto seg = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                              [](double t, const Segment& sg) { return t < sg.t_s.front(); });
  if (seg == segments_.begin()) return segments_.front().state.front();
  --seg;
  const auto& ts = seg->t_s;
  if (t_s >= ts.back()) {
    if (std::next(seg) == segments_.end()) return seg->state.back();
    return Rk4Step(ball_, seg->state.back(), t_s - ts.back());  // unreachable for ordered segments
  }
  const size_t k = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t_s) - ts.begin()) - 1;
  return Rk4Step(ball_, seg->state[k], t_s - ts[k]);
}

const FlightEvent* FlightPath::Find(FlightEventType type) const {
  for (const auto& e : events_)
    if (e.type == type) return &e;
  return nullptr;
}

int FlightPath::Count(FlightEventType type) const {
  return static_cast<int>(std::count_if(events_.begin(), events_.end(),
                                        [type](const FlightEvent& e) { return e.type == type; }));
}

}  // namespace spinstrike
