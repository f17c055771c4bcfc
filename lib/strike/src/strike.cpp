// The strike judge and the ideal tilt (spinstrike_strike). docs/strike.md.
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "spinstrike/strike.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ball centre relative to the racket at one time: signed distance of the ball's sphere
// from the face plane (cm, > 0 in front) and the lateral offset from the racket centre.
struct FaceGap {
  double gap_cm = 0.0;      // (p - c) . n - r
  double lateral_cm = 0.0;  // |(p - c) - ((p - c) . n) n|
};

FaceGap GapAt(const StrikeModel& model, const RobotParams& robot, const StrikePlan& plan, double plan_t0_ms,
              const FlightPath& path, double t_ms) {
  const BallState b = path.StateAt(MsToS(t_ms));
  const RacketState rk = RacketAt(robot, plan, t_ms - plan_t0_ms);
  const Eigen::Vector3d d = MToCm(1.0) * b.p_m - rk.centre_cm;
  const double along = d.dot(rk.normal);
  FaceGap g;
  g.gap_cm = along - MToCm(model.ball.radius_m);
  g.lateral_cm = (d - along * rk.normal).norm();
  return g;
}

bool InTable(double x_cm, double y_cm) {
  return std::abs(x_cm) <= 0.5 * table::kWidthCm && y_cm > table::kNetYCm && y_cm <= table::kLengthCm;
}

}  // namespace

const char* ToString(StrikeReason reason) noexcept {
  switch (reason) {
    case StrikeReason::kOk: return "ok";
    case StrikeReason::kMiss: return "miss";
    case StrikeReason::kNet: return "net";
    case StrikeReason::kLong: return "long";
    case StrikeReason::kWide: return "wide";
  }
  return "?";
}

bool StrikeReasonFromString(const std::string& text, StrikeReason* reason) noexcept {
  for (StrikeReason r : {StrikeReason::kOk, StrikeReason::kMiss, StrikeReason::kNet, StrikeReason::kLong,
                         StrikeReason::kWide}) {
    if (text == ToString(r)) {
      *reason = r;
      return true;
    }
  }
  return false;
}

Violations StrikeModel::Validate() const {
  const StrikeModel& m = *this;
  std::vector<std::string> out;
  auto positive = [&out](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0)) out.push_back(std::string(key) + ": expected a finite number > 0");
  };
  positive(m.racket_radius_cm, "racket.radius_cm");
  if (!(m.racket.restitution > 0.0 && m.racket.restitution <= 1.0))
    out.push_back("racket.restitution: expected 0 < e_r <= 1");
  if (!(m.racket.friction >= 0.0 && m.racket.friction <= 2.0))
    out.push_back("racket.friction: expected 0 <= mu_r <= 2");
  positive(m.contact_scan_ms, "contact.scan_step_ms");
  if (m.contact_scan_ms > 2.0) out.push_back("contact.scan_step_ms: at most 2 ms (a ball crosses 4 cm in ~3 ms)");
  positive(m.return_max_ms, "return.max_ms");
  positive(m.return_step_ms, "return.step_ms");
  if (m.return_step_ms > 1.0) out.push_back("return.step_ms: at most 1 ms");
  return out;
}

StrikeJudgement JudgeStrike(const StrikeModel& model, const RobotParams& robot, const StrikePlan& plan,
                            double plan_t0_ms, const FlightPath& incoming) {
  StrikeJudgement j;
  if (plan.status != KinematicsStatus::kOk) return j;

  // The swing, on the path clock, intersected with the ball's flight.
  const double swing_begin = plan_t0_ms + plan.swing_start_ms;
  const double swing_end = swing_begin + plan.swing.duration_ms();
  const double t_begin = std::max(swing_begin, SToMs(incoming.t_begin_s()));
  const double t_end = std::min(swing_end, SToMs(incoming.t_end_s()));
  if (!(t_end > t_begin)) return j;

  auto gap = [&](double t) { return GapAt(model, robot, plan, plan_t0_ms, incoming, t); };
  const double radius = model.racket_radius_cm;
  double best_miss = std::numeric_limits<double>::infinity();
  double t0 = t_begin;
  FaceGap g0 = gap(t0);
  bool found = false;
  double t_contact = 0.0;
  // Far from the racket no contact is possible for a while: the ball centre must come
  // within blade radius + ball radius of the racket centre, and the two close at most at
  // |v_ball| + the fastest blade point's speed. Those stretches are stepped over.
  const double reach_cm = radius + MToCm(model.ball.radius_m);
  const double blade_speed_cm_ms = 1e-3 * DegToRad(plan.swing.peak_speed_deg_s()) * (plan.swing_radius_cm + radius);
  auto safe_step = [&](double t) {
    const BallState b = incoming.StateAt(MsToS(t));
    const double dist = (MToCm(1.0) * b.p_m - RacketAt(robot, plan, t - plan_t0_ms).centre_cm).norm();
    const double close_cm_ms = 1e-1 * b.v_mps.norm() + blade_speed_cm_ms;
    return std::max(model.contact_scan_ms, 0.8 * (dist - reach_cm) / close_cm_ms);
  };
  while (t0 < t_end && !found) {
    const double t1 = std::min(t_end, t0 + safe_step(t0));
    const FaceGap g1 = gap(t1);
    // Distance from the ball centre to the blade disc, for a miss's report.
    const double out_of_disc = std::max(0.0, g1.lateral_cm - radius);
    best_miss = std::min(best_miss, std::hypot(std::max(0.0, g1.gap_cm), out_of_disc));
    if (g0.gap_cm > 0.0 && g1.gap_cm <= 0.0) {
      double root = t1;
      if (g1.gap_cm < 0.0) {
        std::uintmax_t iterations = 60;
        const auto bracket = boost::math::tools::toms748_solve(
            [&](double t) { return gap(t).gap_cm; }, t0, t1, g0.gap_cm, g1.gap_cm,
            boost::math::tools::eps_tolerance<double>(40), iterations);
        root = 0.5 * (bracket.first + bracket.second);
      }
      if (gap(root).lateral_cm <= radius) {
        found = true;
        t_contact = root;
      }
    }
    t0 = t1;
    g0 = g1;
  }
  if (!found) {
    j.miss_distance_cm = best_miss;
    return j;
  }

  // Impact at the touch point, with the racket's velocity there.
  const BallState before = incoming.StateAt(MsToS(t_contact));
  const RacketState rk = RacketAt(robot, plan, t_contact - plan_t0_ms);
  const Eigen::Vector3d n = rk.normal;
  const Eigen::Vector3d touch_cm = MToCm(1.0) * before.p_m - MToCm(model.ball.radius_m) * n;
  const double phi_dot_rad_s = DegToRad(plan.swing.SpeedAt(t_contact - plan_t0_ms - plan.swing_start_ms));
  const Eigen::Vector3d v_touch_cm_s =
      rk.velocity_cm_s + phi_dot_rad_s * Eigen::Vector3d::UnitZ().cross(touch_cm - rk.centre_cm);
  const ImpactResult impact =
      SurfaceImpact(model.racket, model.ball.radius_m, before, n, CmToM(1.0) * v_touch_cm_s);
  j.contact = true;
  j.t_contact_ms = t_contact;
  j.ball_at_contact_cm = MToCm(1.0) * before.p_m;
  const Eigen::Vector3d off = touch_cm - rk.centre_cm;
  j.contact_offset_cm = (off - off.dot(n) * n).norm();
  j.after = impact.state;
  j.impact_alpha = impact.alpha;

  // Return flight: the net is judged below, so the integrator's net never stops it; the
  // hitting plane is moved out of the way (it only counts crossings toward -Y anyway).
  TableGeometry open = model.geometry;
  open.net_height_m = -1e3;
  FlightOptions fo;
  fo.step_s = MsToS(model.return_step_ms);
  fo.max_duration_s = MsToS(model.return_max_ms);
  fo.hitting_plane_y_m = -1e6;
  const FlightPath ret = FlightPath::Integrate(model.ball, model.table, open, impact.state, MsToS(t_contact), fo);

  // First time the ball's bottom comes down to table height: the first table bounce if
  // there is one (nothing can pass below table height and come back up before it),
  // otherwise a root of z - r on the way to the floor.
  const double r_m = model.ball.radius_m;
  double t_land_s = kNaN;
  if (const FlightEvent* bounce = ret.Find(FlightEventType::kTableBounce)) {
    t_land_s = bounce->t_s;
  } else {
    const double h = 1e-3;
    double a = ret.t_begin_s();
    double za = ret.StateAt(a).p_m.z() - r_m;
    while (a < ret.t_end_s()) {
      const double b = std::min(a + h, ret.t_end_s());
      const double zb = ret.StateAt(b).p_m.z() - r_m;
      if (za > 0.0 && zb <= 0.0) {
        std::uintmax_t iterations = 60;
        const auto bracket = boost::math::tools::toms748_solve(
            [&](double t) { return ret.StateAt(t).p_m.z() - r_m; }, a, b, za, zb,
            boost::math::tools::eps_tolerance<double>(40), iterations);
        t_land_s = 0.5 * (bracket.first + bracket.second);
        break;
      }
      a = b;
      za = zb;
    }
  }
  if (std::isfinite(t_land_s)) {
    const BallState land = ret.StateAt(t_land_s);
    j.land_x_cm = MToCm(land.p_m.x());
    j.land_y_cm = MToCm(land.p_m.y());
  }
  // The net plane (the integrator records the crossing as kNetCleared with the net open).
  const FlightEvent* net = ret.Find(FlightEventType::kNetCleared);
  const bool net_before_landing = net != nullptr && (!std::isfinite(t_land_s) || net->t_s <= t_land_s);
  if (net_before_landing) {
    j.crossed_net_plane = true;
    const Eigen::Vector3d p = net->before.p_m;
    j.net_clearance_cm = MToCm(p.z() - r_m - model.geometry.net_height_m);
    const bool between_posts =
        std::abs(p.x()) < 0.5 * model.geometry.width_m + model.geometry.net_post_overhang_m;
    if (between_posts && j.net_clearance_cm < 0.0 && p.z() + r_m > 0.0) {
      j.reason = StrikeReason::kNet;
      return j;
    }
  }
  if (!std::isfinite(j.land_y_cm)) {
    j.reason = j.crossed_net_plane ? StrikeReason::kLong : StrikeReason::kNet;
    return j;
  }
  if (j.land_y_cm <= table::kNetYCm) {
    j.reason = StrikeReason::kNet;
  } else if (j.land_y_cm > table::kLengthCm) {
    j.reason = StrikeReason::kLong;
  } else if (!InTable(j.land_x_cm, j.land_y_cm)) {
    j.reason = StrikeReason::kWide;
  } else {
    j.reason = StrikeReason::kOk;
  }
  return j;
}

IdealTilt FindIdealTilt(const StrikeModel& model, const RobotParams& robot, const FlightPath& incoming,
                        double x_hp_cm, double z_hp_cm, double t_h_ms, double plan_t0_ms,
                        const IdealTiltOptions& options) {
  IdealTilt best;
  auto judge = [&](double tilt_deg) {
    ++best.judgements;
    return JudgeStrike(model, robot, PlanStrike(robot, x_hp_cm, z_hp_cm, t_h_ms, tilt_deg), plan_t0_ms, incoming);
  };
  // Signed landing error along Y (cm); NaN without contact or landing.
  auto error = [&](const StrikeJudgement& j) {
    return j.contact && std::isfinite(j.land_y_cm) ? j.land_y_cm - options.target_y_cm : kNaN;
  };
  auto finish = [&](double tilt) {
    best.judgement = judge(tilt);
    const double e = error(best.judgement);
    best.found = std::isfinite(e);
    best.tilt_deg = tilt;
    best.landing_error_cm = best.found ? std::abs(e) : std::numeric_limits<double>::infinity();
    return best;
  };

  // Grid from the most closed to the most open face. Closing the face lowers the return;
  // opening it first lengthens the drive, then (past the longest drive) turns it into a
  // lob that comes down short again. The first upward crossing of the target is the drive.
  const double lo = robot.tilt_min_deg, hi = robot.tilt_max_deg;
  const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / options.scan_step_deg)) + 1);
  const double step = (hi - lo) / (n - 1);
  std::vector<double> tilt(static_cast<size_t>(n)), err(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    tilt[static_cast<size_t>(k)] = lo + k * step;
    err[static_cast<size_t>(k)] = error(judge(tilt[static_cast<size_t>(k)]));
  }
  for (size_t k = 0; k + 1 < tilt.size(); ++k) {
    const double e0 = err[k], e1 = err[k + 1];
    if (!(std::isfinite(e0) && std::isfinite(e1) && e0 <= 0.0 && e1 >= 0.0)) continue;
    if (e0 == 0.0) return finish(tilt[k]);
    if (e1 == 0.0) return finish(tilt[k + 1]);
    std::uintmax_t iterations = 60;
    const auto bracket = boost::math::tools::toms748_solve(
        [&](double t) {
          const double e = error(judge(t));
          return std::isfinite(e) ? e : -1e6;  // contact lost inside a bracket: treat as short
        },
        tilt[k], tilt[k + 1], e0, e1, boost::math::tools::eps_tolerance<double>(options.brent_bits), iterations);
    return finish(0.5 * (bracket.first + bracket.second));
  }
  // No tilt reaches the target: the landing closest to it (Brent around the best node).
  int k_best = -1;
  for (int k = 0; k < n; ++k) {
    const double e = err[static_cast<size_t>(k)];
    if (std::isfinite(e) && (k_best < 0 || std::abs(e) < std::abs(err[static_cast<size_t>(k_best)]))) k_best = k;
  }
  if (k_best < 0) return finish(0.5 * (lo + hi));
  const double a = std::max(lo, lo + (k_best - 1) * step), b = std::min(hi, lo + (k_best + 1) * step);
  std::uintmax_t iterations = 100;
  const auto m = boost::math::tools::brent_find_minima(
      [&](double t) {
        const double e = error(judge(t));
        return std::isfinite(e) ? e * e : 1e12;
      },
      a, b, options.brent_bits, iterations);
  const double e_best = err[static_cast<size_t>(k_best)];
  return finish(m.second <= e_best * e_best ? m.first : tilt[static_cast<size_t>(k_best)]);
}

const char* ToString(IdealAim aim) noexcept {
  return aim == IdealAim::kWindowCentre ? "window_centre" : "landing_target";
}

bool IdealAimFromString(const std::string& text, IdealAim* aim) noexcept {
  for (IdealAim a : {IdealAim::kWindowCentre, IdealAim::kLandingTarget}) {
    if (text == ToString(a)) {
      *aim = a;
      return true;
    }
  }
  return false;
}

TiltWindow FindSuccessWindow(const StrikeModel& model, const RobotParams& robot, const FlightPath& incoming,
                             double x_hp_cm, double z_hp_cm, double t_h_ms, double plan_t0_ms,
                             const IdealTiltOptions& options, double edge_tol_deg) {
  TiltWindow w;
  auto ok = [&](double tilt_deg) {
    ++w.judgements;
    return JudgeStrike(model, robot, PlanStrike(robot, x_hp_cm, z_hp_cm, t_h_ms, tilt_deg), plan_t0_ms, incoming)
        .success();
  };
  const double lo = robot.tilt_min_deg, hi = robot.tilt_max_deg;
  const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / options.window_step_deg)) + 1);
  const double step = (hi - lo) / (n - 1);
  std::vector<char> good(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) good[static_cast<size_t>(k)] = ok(lo + k * step);
  w.drive = FindIdealTilt(model, robot, incoming, x_hp_cm, z_hp_cm, t_h_ms, plan_t0_ms, options);
  w.judgements += w.drive.judgements;
  const bool drive_ok = w.drive.found && w.drive.judgement.success();
  // The run of ok grid nodes [best0, best1] holding (or nearest to) the drive tilt;
  // without a drive, the widest.
  auto distance = [&](int k0, int k1) {
    const double a = lo + k0 * step, b = lo + k1 * step, t = w.drive.tilt_deg;
    return t < a ? a - t : (t > b ? t - b : 0.0);
  };
  int best0 = -1, best1 = -1;
  for (int k = 0; k < n;) {
    if (!good[static_cast<size_t>(k)]) {
      ++k;
      continue;
    }
    int e = k;
    while (e + 1 < n && good[static_cast<size_t>(e + 1)]) ++e;
    ++w.runs;
    w.grid_runs.emplace_back(lo + k * step, lo + e * step);
    const bool better = best0 < 0 || (w.drive.found ? distance(k, e) < distance(best0, best1)
                                                    : e - k > best1 - best0);
    if (better) best0 = k, best1 = e;
    k = e + 1;
  }
  // A drive window narrower than the grid, between two failing nodes.
  const bool drive_between = drive_ok && (best0 < 0 || distance(best0, best1) > step);
  double in_lo, in_hi;  // known ok
  double out_lo = kNaN, out_hi = kNaN;  // known not ok (NaN: the limit itself is ok)
  if (!drive_between && best0 >= 0) {
    in_lo = lo + best0 * step;
    in_hi = lo + best1 * step;
    if (best0 > 0) out_lo = in_lo - step;
    if (best1 < n - 1) out_hi = in_hi + step;
  } else {
    if (!drive_ok) return w;
    if (w.runs == 0) w.runs = 1;
    in_lo = in_hi = w.drive.tilt_deg;
    out_lo = std::max(lo, std::floor((in_lo - lo) / step) * step + lo);
    out_hi = std::min(hi, out_lo + step);
    if (out_lo >= in_lo) out_lo = kNaN;
    if (out_hi <= in_hi) out_hi = kNaN;
  }
  // Bisect each edge between the last ok and the first failing tilt.
  auto bisect = [&](double in, double out) {
    while (std::abs(out - in) > edge_tol_deg) {
      const double mid = 0.5 * (in + out);
      (ok(mid) ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  w.lo_deg = std::isfinite(out_lo) ? bisect(in_lo, out_lo) : in_lo;
  w.hi_deg = std::isfinite(out_hi) ? bisect(in_hi, out_hi) : in_hi;
  w.found = true;
  ++w.judgements;
  w.at_centre = JudgeStrike(model, robot, PlanStrike(robot, x_hp_cm, z_hp_cm, t_h_ms, w.centre_deg()), plan_t0_ms,
                            incoming);
  return w;
}

FlightPath FlightAround(const BallModel& ball, const SurfaceModel& table, const TableGeometry& geometry,
                        const BallState& state, double t_s, double before_s, double after_s) {
  // Backwards in steps of at most 0.5 ms (RK4 is happy with a negative step).
  const int steps = std::max(1, static_cast<int>(std::ceil(before_s / 0.5e-3)));
  const double h = before_s / steps;
  BallState s = state;
  for (int i = 0; i < steps; ++i) s = Rk4Step(ball, s, -h);
  FlightOptions fo;
  fo.max_duration_s = before_s + after_s;
  fo.hitting_plane_y_m = -1e6;  // not needed: the caller knows the crossing
  TableGeometry open = geometry;
  open.net_height_m = -1e3;  // a window near the hitting plane never meets the net
  return FlightPath::Integrate(ball, table, open, s, t_s - before_s, fo);
}

}  // namespace spinstrike
