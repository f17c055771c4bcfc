// Ceres fits through the flight + bounce model: one flight's state and spin (the 11-point
// reference fit), and k_D, k_M, e, mu from many logged flights (fit-physics).
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

// Residual of one measured axis with the Huber loss folded in: r'^2 = huber(r) * 2.
double HuberResidual(double r, double delta) {
  const double a = std::abs(r);
  if (a <= delta) return r;
  return std::copysign(std::sqrt(2.0 * delta * a - delta * delta), r);
}

// How the fits of logged flights bounce: wherever the model ball meets the table's plane.
// The fitted points end where the measured ball leaves the table over its end line, so every
// contact in the fitted span is a bounce the ball made; with the table outline instead, a
// model bounce near the side edge (a served ball's second bounce, say) would fall on or off
// the table with an infinitesimal change of a constant: a jump of the residuals that stalls
// the solver.
constexpr BounceMode kFitBounces = BounceMode::kInfinitePlane;

struct FlightResidual {
  PhysicsParams base;
  std::vector<WorldPoint> points;
  double sd_cm = 0.3;
  double kw_prior_sd = 0.5;
  Eigen::Vector3d kw_prior = Eigen::Vector3d::Zero();
  double step_ms = 4.0;
  bool operator()(double const* const* params, double* residuals) const {
    const double* th = params[0];
    PhysicsParams ph = base;
    if (!(ph.ball.k_magnus_per_rad > 0.0)) ph.ball.k_magnus_per_rad = 1.0;
    BallState s;
    s.p_m = {th[0], th[1], th[2]};
    s.v_mps = {th[3], th[4], th[5]};
    s.w_radps = Eigen::Vector3d(th[6], th[7], th[8]) / ph.ball.k_magnus_per_rad;
    const int n = static_cast<int>(points.size());
    std::vector<double> t(static_cast<size_t>(n));
    std::vector<Eigen::Vector3d> p(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) t[static_cast<size_t>(i)] = points[static_cast<size_t>(i)].t_ms;
    if (!PositionsAt(ph, s, t[0], t.data(), n, p.data(), BounceMode::kNone, step_ms)) return false;
    for (int i = 0; i < n; ++i) {
      const WorldPoint& m = points[static_cast<size_t>(i)];
      residuals[3 * i + 0] = (p[static_cast<size_t>(i)].x() - m.x_cm) / sd_cm;
      residuals[3 * i + 1] = (p[static_cast<size_t>(i)].y() - m.y_cm) / sd_cm;
      residuals[3 * i + 2] = (p[static_cast<size_t>(i)].z() - m.z_cm) / sd_cm;
    }
    for (int k = 0; k < 3; ++k) residuals[3 * n + k] = (th[6 + k] - kw_prior[k]) / kw_prior_sd;
    return true;
  }
};

// A whole logged flight with its bounce: params = state at the first point (6), spin w
// [rad/s] (3), globals (k_D, k_M, e, mu).
struct LoggedFlightResidual {
  PhysicsParams base;
  std::vector<WorldPoint> points;
  double huber_cm = 1.0;
  double step_ms = 1.0;
  bool operator()(double const* const* params, double* residuals) const {
    const double* st = params[0];
    const double* w = params[1];
    const double* g = params[2];
    PhysicsParams ph = base;
    ph.ball.k_drag_per_m = g[0];
    ph.ball.k_magnus_per_rad = g[1];
    ph.table.restitution = g[2];
    ph.table.friction = g[3];
    BallState s;
    s.p_m = {st[0], st[1], st[2]};
    s.v_mps = {st[3], st[4], st[5]};
    s.w_radps = {w[0], w[1], w[2]};
    const int n = static_cast<int>(points.size());
    std::vector<double> t(static_cast<size_t>(n));
    std::vector<Eigen::Vector3d> p(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) t[static_cast<size_t>(i)] = points[static_cast<size_t>(i)].t_ms;
    if (!PositionsAt(ph, s, t[0], t.data(), n, p.data(), kFitBounces, step_ms)) return false;
    for (int i = 0; i < n; ++i) {
      const WorldPoint& m = points[static_cast<size_t>(i)];
      residuals[3 * i + 0] = HuberResidual(p[static_cast<size_t>(i)].x() - m.x_cm, huber_cm);
      residuals[3 * i + 1] = HuberResidual(p[static_cast<size_t>(i)].y() - m.y_cm, huber_cm);
      residuals[3 * i + 2] = HuberResidual(p[static_cast<size_t>(i)].z() - m.z_cm, huber_cm);
    }
    return true;
  }
};

// Weak prior on a flight's spin (the component along the velocity is barely observable).
struct SpinPrior {
  double sd_rad_s;
  template <typename T>
  bool operator()(const T* w, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = w[k] / T(sd_rad_s);
    return true;
  }
};

BallState Backward(const BallModel& ball, BallState s, double dt_s) {
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  for (int i = 0; i < steps; ++i) s = Rk4Step(ball, s, -dt_s / steps);
  return s;
}

std::string Num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// The part of a logged flight FitPhysics fits: points up to max_flight_ms after its start
// and before the ball first crosses the robot's end line (y < 0);
// its first bounce on the table (the launcher's half for a served ball) needs 6 points
// before it; with fewer than 6 after it only the pre-bounce part is kept. `pts` is empty
// when the flight is not usable; `note` says why, or that it was cut.
struct PreparedFlight {
  std::vector<WorldPoint> pts;
  size_t bounce_index = 0;
  bool with_bounce = false;
  std::string note;
};

// The first bounce: the first point over the table below 10 cm that is the lowest of the
// points 3 either side and has the ball rising again after it, or the log's end (a ball past
// the end line falls on: no bounce). Returns pts.size() when there is none.
size_t FirstBounce(const std::vector<WorldPoint>& pts, double length_cm) {
  constexpr size_t kSide = 3;
  for (size_t i = kSide; i < pts.size(); ++i) {
    if (!(pts[i].y_cm > 0 && pts[i].y_cm < length_cm && pts[i].z_cm < 10.0)) continue;
    const size_t last = std::min(pts.size() - 1, i + kSide);  // a log may end at its bounce
    bool lowest = true;
    for (size_t j = i - kSide; j <= last && lowest; ++j) lowest = pts[j].z_cm >= pts[i].z_cm;
    if (lowest && (last == i || pts[last].z_cm > pts[i].z_cm)) return i;
  }
  return pts.size();
}

PreparedFlight Prepare(const LoggedFlight& fl, const PhysicsFitOptions& o) {
  PreparedFlight out;
  std::vector<WorldPoint> pts;
  for (const auto& p : fl.points) {
    if (p.t_ms - fl.points.front().t_ms > o.max_flight_ms || p.y_cm < 0.0) break;  // past the end line: see kFitBounces
    pts.push_back(p);
  }
  const size_t kmin = FirstBounce(pts, MToCm(o.initial.geometry.length_m));
  const std::string name = "flight " + std::to_string(fl.id);
  if (kmin < 6 || kmin >= pts.size()) {
    out.note = name + ": no bounce with 6 points before it";
    return out;
  }
  out.with_bounce = kmin + 6 <= pts.size();
  if (!out.with_bounce) {
    // The log ends at the bounce: the pre-bounce part still informs k_D and k_M.
    pts.resize(kmin - 2);
    out.note = name + ": fewer than 6 points after the bounce, pre-bounce part used";
  }
  out.bounce_index = kmin;
  out.pts = std::move(pts);
  return out;
}

// The nominal spin axis for a launch velocity v0: a0 = e_z x h (h: its horizontal heading),
// +a0 for topspin, -a0 for backspin (whichever w is closer to: `sign`).
struct NominalAxis {
  Eigen::Vector3d h, a0;
  double sign = 1.0;
  NominalAxis(const Eigen::Vector3d& w, const Eigen::Vector3d& v0)
      : h(Eigen::Vector3d(v0.x(), v0.y(), 0.0).normalized()), a0(Eigen::Vector3d::UnitZ().cross(h)),
        sign(w.dot(a0) >= 0 ? 1.0 : -1.0) {}
};

// A spin's tilts from its nominal axis, as FlightSpin documents; NaN below 20 rad/s.
void AxisTilts(const Eigen::Vector3d& w, const Eigen::Vector3d& v0, double* side_deg, double* gyro_deg) {
  const NominalAxis n(w, v0);
  const Eigen::Vector3d u_axis = n.sign * w;
  if (w.norm() >= 20.0) {
    *side_deg = RadToDeg(std::atan2(u_axis.z(), u_axis.dot(n.a0)));
    *gyro_deg = RadToDeg(std::atan2(-u_axis.dot(n.h), u_axis.dot(n.a0)));  // + turns a0 toward e_z x a0 = -h
  } else {
    *side_deg = *gyro_deg = std::numeric_limits<double>::quiet_NaN();
  }
}

// 1.4826 x the median absolute value: the sd of Gaussian residuals, blind to outliers.
// The median (the mean of the middle two for an even count); 0 for none.
double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t n = v.size();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (n % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

double RobustSd(std::vector<double> r) {
  for (double& x : r) x = std::abs(x);
  return 1.4826 * Median(std::move(r));
}

}  // namespace

FlightEstimate FitFlightCeres(const PhysicsParams& physics, const std::vector<WorldPoint>& points,
                              const EstimatorOptions& options) {
  FlightEstimate seed = EstimateFlight(physics, points.data(), static_cast<int>(points.size()), [&] {
    EstimatorOptions o = options;
    o.max_iterations = 1;  // only for the initial guess
    return o;
  }());
  FlightEstimate out;
  if (!seed.ok) return out;
  // Initial state at the first point from the one-iteration estimate.
  BallState s0 = Backward(physics.ball, seed.state, MsToS(points.back().t_ms - points.front().t_ms));
  double theta[9] = {s0.p_m.x(), s0.p_m.y(), s0.p_m.z(), s0.v_mps.x(), s0.v_mps.y(), s0.v_mps.z(),
                     seed.kw_per_s.x(), seed.kw_per_s.y(), seed.kw_per_s.z()};
  auto* functor = new FlightResidual{physics, points, options.position_sd_cm, options.kw_prior_sd_per_s,
                                     options.kw_prior_per_s, options.step_ms};
  auto* cost = new ceres::DynamicNumericDiffCostFunction<FlightResidual, ceres::CENTRAL>(functor);
  cost->AddParameterBlock(9);
  cost->SetNumResiduals(3 * static_cast<int>(points.size()) + 3);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, theta);
  if (!options.fit_spin) problem.SetManifold(theta, new ceres::SubsetManifold(9, {6, 7, 8}));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.logging_type = ceres::SILENT;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return out;
  PhysicsParams ph = physics;
  BallState s;
  s.p_m = {theta[0], theta[1], theta[2]};
  s.v_mps = {theta[3], theta[4], theta[5]};
  out.kw_per_s = {theta[6], theta[7], theta[8]};
  const double k_m = ph.ball.k_magnus_per_rad > 0 ? ph.ball.k_magnus_per_rad : 1.0;
  ph.ball.k_magnus_per_rad = k_m;
  s.w_radps = out.kw_per_s / k_m;
  out.state = Advance(ph, s, points.back().t_ms - points.front().t_ms, BounceMode::kNone, options.step_ms);
  out.t_ms = points.back().t_ms;
  out.points = static_cast<int>(points.size());
  out.iterations = static_cast<int>(summary.iterations.size());
  std::vector<double> res(3 * points.size() + 3);
  double const* blocks[] = {theta};
  (*functor)(blocks, res.data());
  double ss = 0;
  for (size_t i = 0; i < 3 * points.size(); ++i) ss += res[i] * res[i];
  out.rms_cm = std::sqrt(ss / static_cast<double>(points.size())) * options.position_sd_cm;
  out.ok = true;
  return out;
}

Result<std::vector<LoggedFlight>> ReadFlights(const std::string& positions_csv, const std::string& throws_csv,
                                              double gap_ms, int min_points) {
  auto r = CsvReader::Open(positions_csv, {"t_ms", "x_cm", "y_cm", "z_cm"});
  if (!r) return r.error();
  std::vector<WorldPoint> all;
  const int ct = r->Column("t_ms"), cx = r->Column("x_cm"), cy = r->Column("y_cm"), cz = r->Column("z_cm");
  // Every row's time must be finite and increase, measured or not (a NaN or out-of-order
  // time in an unmeasured row is a broken log too); rows without a finite position are
  // frames without a ball.
  double last_t = 0.0;
  bool have_t = false;
  while (true) {
    auto more = r->Next();
    if (!more) return more.error();
    if (!*more) break;
    double v[4];
    const int cols[4] = {ct, cx, cy, cz};
    bool finite = true;
    for (int k = 0; k < 4; ++k) {
      auto n = k == 0 ? r->FiniteNumber(cols[k]) : r->Number(cols[k]);
      if (!n) return n.error();
      v[k] = *n;
      finite = finite && std::isfinite(v[k]);
    }
    const std::string where = positions_csv + ":" + std::to_string(r->line()) + ": column 't_ms': ";
    if (have_t && v[0] == last_t) return Error{where + "duplicate time " + std::to_string(v[0]) + " ms"};
    if (have_t && !(v[0] > last_t)) return Error{where + "time does not increase"};
    last_t = v[0];
    have_t = true;
    if (!finite) continue;
    all.push_back({v[0], v[1], v[2], v[3]});
  }
  std::vector<LoggedFlight> flights;
  if (!throws_csv.empty()) {
    auto t = CsvReader::Open(throws_csv, {"throw", "spin", "t_first_ms"});
    if (!t) return t.error();
    // A flight ends at t_last_ms or after n_points measured points (as the bundled tables list them).
    const bool by_count = !t->Has("t_last_ms");
    if (by_count && !t->Has("n_points"))
      return Error{throws_csv + ": header: no column 't_last_ms' or 'n_points' (where each flight ends)"};
    int listed = 0;
    while (true) {
      auto more = t->Next();
      if (!more) return more.error();
      if (!*more) break;
      auto id = t->FiniteNumber(t->Column("throw"));
      auto t0 = t->FiniteNumber(t->Column("t_first_ms"));
      auto t1 = t->FiniteNumber(t->Column(by_count ? "n_points" : "t_last_ms"));
      if (!id) return id.error();
      if (!t0) return t0.error();
      if (!t1) return t1.error();
      if (by_count && !(*t1 >= 1 && *t1 == std::floor(*t1)))
        return Error{throws_csv + ":" + std::to_string(t->line()) + ": column 'n_points': not a positive integer"};
      if (!by_count && !(*t1 > *t0))
        return Error{throws_csv + ":" + std::to_string(t->line()) + ": column 't_last_ms': not after t_first_ms"};
      const std::string& spin = t->Text(t->Column("spin"));
      if (spin != "top" && spin != "back" && spin != "none")
        return Error{throws_csv + ":" + std::to_string(t->line()) + ": column 'spin': expected top, back or none, got '" +
                     spin + "'"};
      ++listed;
      LoggedFlight f;
      f.id = static_cast<int>(*id);
      f.spin = t->Text(t->Column("spin"));
      const auto first = std::lower_bound(all.begin(), all.end(), *t0 - 1e-6,
                                          [](const WorldPoint& p, double t_ms) { return p.t_ms < t_ms; });
      for (auto p = first; p != all.end(); ++p) {
        if (by_count ? f.points.size() >= static_cast<size_t>(*t1) : p->t_ms > *t1 + 1e-6) break;
        f.points.push_back(*p);
      }
      if (static_cast<int>(f.points.size()) >= min_points) flights.push_back(std::move(f));
    }
    if (listed == 0) return Error{throws_csv + ": no flights listed (header only)"};
  } else {
    LoggedFlight cur;
    for (size_t i = 0; i < all.size(); ++i) {
      if (!cur.points.empty() && all[i].t_ms - cur.points.back().t_ms > gap_ms) {
        if (static_cast<int>(cur.points.size()) >= min_points) flights.push_back(cur);
        cur = LoggedFlight{};
      }
      if (cur.points.empty()) cur.id = static_cast<int>(flights.size()) + 1;
      cur.points.push_back(all[i]);
    }
    if (static_cast<int>(cur.points.size()) >= min_points) flights.push_back(cur);
  }
  if (flights.empty())
    return Error{positions_csv + ": no flight with at least " + std::to_string(min_points) + " points"};
  return flights;
}

Violations PhysicsFitOptions::Validate() const {
  Violations v;
  if (!(huber_cm > 0)) v.push_back("huber_cm must be > 0");
  if (!(max_flight_ms > 100)) v.push_back("max_flight_ms must be > 100");
  if (!(step_ms > 0 && step_ms <= 5)) v.push_back("step_ms must be in (0, 5]");
  if (max_iterations < 1) v.push_back("max_iterations must be >= 1");
  return v;
}

std::vector<SpinAxisStats> SpinAxisStatistics(const std::vector<FlightSpin>& spins) {
  std::vector<SpinAxisStats> out;
  auto mean_sd = [](const std::vector<double>& v, double& mean, double& sd) {
    mean = sd = std::numeric_limits<double>::quiet_NaN();
    if (v.empty()) return;
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double q = 0;
    for (double x : v) q += (x - m) * (x - m);
    mean = m;
    sd = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<std::string> classes;
  for (const auto& f : spins)
    if (std::find(classes.begin(), classes.end(), f.spin) == classes.end()) classes.push_back(f.spin);
  for (const auto& c : classes) {
    SpinAxisStats st;
    st.spin = c;
    std::vector<double> w, side, gyro;
    for (const auto& f : spins) {
      if (f.spin != c) continue;
      ++st.flights;
      w.push_back(f.w_radps.norm());
      if (std::isfinite(f.side_deg)) side.push_back(f.side_deg);
      if (f.bounce_used && std::isfinite(f.gyro_deg)) gyro.push_back(f.gyro_deg);
      if (f.bounce_used) ++st.bounce_flights;
    }
    mean_sd(w, st.w_mean, st.w_sd);
    mean_sd(side, st.side_mean, st.side_sd);
    mean_sd(gyro, st.gyro_mean, st.gyro_sd);
    out.push_back(st);
  }
  return out;
}

std::string PhysicsFitSummary::BriefReport() const {
  const PhysicsParams& p = result.physics;
  return "fit-physics on " + std::to_string(flights_used) + " flights (" + std::to_string(result.points) +
         " points, rms " + Num(rms_cm, 2) + " cm): k_D " + Num(p.ball.k_drag_per_m, 4) + " +- " +
         Num(result.k_drag_sd, 4) + " 1/m, k_M " + Num(p.ball.k_magnus_per_rad, 5) + " +- " +
         Num(result.k_magnus_sd, 5) + " 1/rad, e " + Num(p.table.restitution, 3) + " +- " +
         Num(result.restitution_sd, 3) + ", mu " + Num(p.table.friction, 3) + " +- " + Num(result.friction_sd, 3);
}

std::string PhysicsFitSummary::FullReport() const {
  std::ostringstream ss;
  ss << BriefReport() << "\n";
  ss << "flights dropped: " << flights_dropped << "\n";
  for (const auto& n : notes) ss << "  " << n << "\n";
  return ss.str();
}

namespace {

// One used flight's cost blocks, owned here (the problems below do not take ownership) so
// that the same blocks enter the flight's own fits and the joint fit.
struct FlightCosts {
  std::unique_ptr<ceres::CostFunction> points;      // LoggedFlightResidual: (state, w, constants)
  std::unique_ptr<ceres::CostFunction> spin_prior;  // SpinPrior: (w)
  const LoggedFlightResidual* functor = nullptr;    // owned by `points`
};

FlightCosts MakeFlightCosts(const PhysicsFitOptions& o, std::vector<WorldPoint> pts) {
  FlightCosts c;
  auto* functor = new LoggedFlightResidual{o.initial, std::move(pts), o.huber_cm, o.step_ms};
  auto* cost = new ceres::DynamicNumericDiffCostFunction<LoggedFlightResidual, ceres::FORWARD>(functor);
  cost->AddParameterBlock(6);
  cost->AddParameterBlock(3);
  cost->AddParameterBlock(4);
  cost->SetNumResiduals(3 * static_cast<int>(functor->points.size()));
  c.points.reset(cost);
  c.spin_prior = std::make_unique<ceres::AutoDiffCostFunction<SpinPrior, 3, 3>>(new SpinPrior{1000.0});
  c.functor = functor;
  return c;
}

ceres::Problem::Options NotOwningCosts() {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return po;
}

// k_D [1/m], k_M [1/rad], e, mu: the physical range the fits keep them in.
constexpr double kConstantLower[4] = {0.0, 0.0, 0.5, 0.0};
constexpr double kConstantUpper[4] = {0.5, 0.01, 1.0, 1.0};

void BoundConstants(ceres::Problem& problem, double* constants) {
  for (int k = 0; k < 4; ++k) {
    problem.SetParameterLowerBound(constants, k, kConstantLower[k]);
    problem.SetParameterUpperBound(constants, k, kConstantUpper[k]);
  }
}

// A flight's own constants are held loosely at the population's with these sds (k_D 1/m,
// k_M 1/rad, e, mu): wide against what a flight with a bounce determines.
constexpr double kConstantPriorSd[4] = {0.1, 0.002, 0.1, 0.3};

// The prior: a constant a flight's points do not determine (e and mu without a bounce)
// stays at the population's.
struct ConstantsPrior {
  double mean[4];
  template <typename T>
  bool operator()(const T* g, T* r) const {
    for (int k = 0; k < 4; ++k) r[k] = (g[k] - T(mean[k])) / T(kConstantPriorSd[k]);
    return true;
  }
};

ceres::Solver::Options SolverOptions(const PhysicsFitOptions& o, ceres::LinearSolverType type) {
  ceres::Solver::Options so;
  so.linear_solver_type = type;
  so.max_num_iterations = o.max_iterations;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;  // deterministic: multi-threaded Schur elimination sums in thread order
  return so;
}

// The robust spread of one constant over flights: median, 1.4826 x MAD, the median standard
// error of a flight's estimate, and what is left when that error is taken out.
ConstantSpread Spread(const char* name, std::vector<double> values, std::vector<double> se) {
  ConstantSpread c;
  c.name = name;
  c.flights = static_cast<int>(values.size());
  if (values.empty()) return c;
  c.median = Median(values);
  for (double& v : values) v -= c.median;
  c.robust_sd = RobustSd(values);
  c.median_se = Median(std::move(se));
  c.spread = std::sqrt(std::max(0.0, c.robust_sd * c.robust_sd - c.median_se * c.median_se));
  return c;
}

}  // namespace

Result<PhysicsFitSummary> FitPhysics(const std::vector<LoggedFlight>& flights, const PhysicsFitOptions& o) {
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("options", v);
  PhysicsFitSummary summary;
  const double initial[4] = {o.initial.ball.k_drag_per_m, o.initial.ball.k_magnus_per_rad,
                             o.initial.table.restitution, o.initial.table.friction};
  double globals[4];
  std::copy(initial, initial + 4, globals);
  const double k_m0 = o.initial.ball.k_magnus_per_rad > 0 ? o.initial.ball.k_magnus_per_rad : 0.002;
  struct UsedFlight {
    const LoggedFlight* flight = nullptr;
    FlightCosts costs;
    double state[6];
    double w[3];
    bool bounce = false;
    int after = 0;  // points after the bounce
  };
  std::vector<UsedFlight> used;
  int total_points = 0;
  for (const LoggedFlight& fl : flights) {
    PreparedFlight prep = Prepare(fl, o);
    if (!prep.note.empty()) summary.notes.push_back(prep.note);
    if (prep.pts.empty()) {
      ++summary.flights_dropped;
      continue;
    }
    // Initial state from the pre-bounce points (the lowest few excluded).
    const int n_pre = static_cast<int>(prep.bounce_index) - 2;
    EstimatorOptions eo;
    eo.kw_prior_sd_per_s = 1.0;
    const FlightEstimate est = EstimateFlight(o.initial, prep.pts.data(), std::min(n_pre, kMaxEstimatorPoints), eo);
    if (!est.ok) {
      summary.notes.push_back("flight " + std::to_string(fl.id) + ": the pre-bounce flight fit failed");
      ++summary.flights_dropped;
      continue;
    }
    BallState s0 = est.state;
    s0.w_radps = est.kw_per_s / k_m0;
    s0 = Backward(o.initial.ball, s0, MsToS(est.t_ms - prep.pts.front().t_ms));
    UsedFlight u;
    u.flight = &fl;
    for (int k = 0; k < 3; ++k) {
      u.state[k] = s0.p_m[k];
      u.state[3 + k] = s0.v_mps[k];
      u.w[k] = est.kw_per_s[k] / k_m0;
    }
    const int n_points = static_cast<int>(prep.pts.size());
    u.bounce = prep.with_bounce;
    u.after = u.bounce ? n_points - static_cast<int>(prep.bounce_index) - 1 : 0;
    u.costs = MakeFlightCosts(o, std::move(prep.pts));
    total_points += n_points;
    used.push_back(std::move(u));
  }
  if (used.empty()) return Error{"no usable flight (each needs 6 points before its bounce on the table)"};

  std::clock_t stage_start = std::clock();
  auto stage_cpu_s = [&stage_start] {
    const std::clock_t now = std::clock();
    const double s = static_cast<double>(now - stage_start) / CLOCKS_PER_SEC;
    stage_start = now;
    return s;
  };
  // 1. Each flight alone with the starting constants: its state and spin, so that the joint
  //    fit starts near its minimum (few of its expensive iterations).
  for (UsedFlight& u : used) {
    double fixed[4];
    std::copy(initial, initial + 4, fixed);
    ceres::Problem problem(NotOwningCosts());
    problem.AddResidualBlock(u.costs.points.get(), nullptr, u.state, u.w, fixed);
    problem.AddResidualBlock(u.costs.spin_prior.get(), nullptr, u.w);
    problem.SetParameterBlockConstant(fixed);
    ceres::Solver::Summary cs;
    ceres::Solve(SolverOptions(o, ceres::DENSE_QR), &problem, &cs);
  }

  const double alone_cpu_s = stage_cpu_s();
  // 2. The joint fit: every flight's state and spin with the four shared constants.
  ceres::Problem problem(NotOwningCosts());
  for (UsedFlight& u : used) {
    problem.AddResidualBlock(u.costs.points.get(), nullptr, u.state, u.w, globals);
    problem.AddResidualBlock(u.costs.spin_prior.get(), nullptr, u.w);
  }
  // The same loose prior at the starting constants: negligible against the points where they
  // determine a constant, it holds one they do not (mu when every bounce rolls) instead of
  // letting the step run along a flat direction into a bound.
  ConstantsPrior population_prior;
  std::copy(initial, initial + 4, population_prior.mean);
  const auto population_cost =
      std::make_unique<ceres::AutoDiffCostFunction<ConstantsPrior, 4, 4>>(new ConstantsPrior(population_prior));
  problem.AddResidualBlock(population_cost.get(), nullptr, globals);
  BoundConstants(problem, globals);
  ceres::Solver::Options joint_options = SolverOptions(o, ceres::SPARSE_SCHUR);
  joint_options.function_tolerance = 1e-9;  // the constants settle well below their standard errors
  ceres::Solver::Summary cs;
  ceres::Solve(joint_options, &problem, &cs);
  if (!cs.IsSolutionUsable()) return Error{"the solver failed: " + cs.message};
  const int n_res = 3 * total_points;
  const int n_par = 9 * static_cast<int>(used.size()) + 4;
  const double sigma2 = 2.0 * cs.final_cost / std::max(1, n_res - n_par);
  PhysicsFile& r = summary.result;
  r.physics = o.initial;
  r.physics.ball.k_drag_per_m = globals[0];
  r.physics.ball.k_magnus_per_rad = globals[1];
  r.physics.table.restitution = globals[2];
  r.physics.table.friction = globals[3];
  // The constants' covariance from the sparse Jacobian (memory grows with the points, not
  // with points x flights as a dense one would).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{globals, globals}};
  double c[16];
  if (cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(globals, globals, c)) {
    r.k_drag_sd = std::sqrt(std::max(0.0, c[0] * sigma2));
    r.k_magnus_sd = std::sqrt(std::max(0.0, c[5] * sigma2));
    r.restitution_sd = std::sqrt(std::max(0.0, c[10] * sigma2));
    r.friction_sd = std::sqrt(std::max(0.0, c[15] * sigma2));
  } else {
    summary.notes.push_back("covariance of k_D, k_M, e, mu not computable (degenerate)");
  }
  static const char* const kConstantNames[4] = {"k_D", "k_M", "e", "mu"};
  for (int k = 0; k < 4; ++k)
    if (globals[k] - kConstantLower[k] < 1e-3 * (kConstantUpper[k] - kConstantLower[k]) ||
        kConstantUpper[k] - globals[k] < 1e-3 * (kConstantUpper[k] - kConstantLower[k]))
      summary.notes.push_back(std::string(kConstantNames[k]) + " ended at its bound [" + Num(kConstantLower[k], 3) + ", " +
                              Num(kConstantUpper[k], 3) + "]: the flight model does not fit these flights' bounces well");
  r.flights = static_cast<int>(used.size());
  r.points = total_points;
  summary.flights_used = r.flights;
  summary.rms_cm = std::sqrt(2.0 * cs.final_cost / std::max(1, total_points));
  r.rms_cm = summary.rms_cm;
  summary.notes.push_back("ceres: " + cs.BriefReport());
  const double joint_cpu_s = stage_cpu_s();

  for (UsedFlight& u : used) {
    FlightSpin fs;
    fs.id = u.flight->id;
    fs.spin = u.flight->spin;
    fs.w_radps = {u.w[0], u.w[1], u.w[2]};
    fs.v0_mps = {u.state[3], u.state[4], u.state[5]};
    fs.bounce_used = u.bounce;
    fs.points_after_bounce = u.after;
    fs.points = static_cast<int>(u.flight->points.size());
    AxisTilts(fs.w_radps, fs.v0_mps, &fs.side_deg, &fs.gyro_deg);
    fs.p0_m = {u.state[0], u.state[1], u.state[2]};
    // The fit's residuals per axis (unweighted), for EstimateSpinAxisNoise.
    const std::vector<WorldPoint>& pts = u.costs.functor->points;
    std::vector<double> t(pts.size());
    std::vector<Eigen::Vector3d> model(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) t[i] = pts[i].t_ms;
    BallState s0;
    s0.p_m = fs.p0_m;
    s0.v_mps = fs.v0_mps;
    s0.w_radps = fs.w_radps;
    if (PositionsAt(r.physics, s0, t[0], t.data(), static_cast<int>(t.size()), model.data(), kFitBounces,
                    o.step_ms)) {
      std::vector<double> res[3];
      for (size_t i = 0; i < pts.size(); ++i) {
        res[0].push_back(model[i].x() - pts[i].x_cm);
        res[1].push_back(model[i].y() - pts[i].y_cm);
        res[2].push_back(model[i].z() - pts[i].z_cm);
      }
      for (int k = 0; k < 3; ++k) fs.residual_sd_cm[k] = RobustSd(res[k]);
    }

    // 3. The flight's own constants (ball-to-ball variation), from the joint solution and
    //    held loosely at the population's; the flight's state and spin refitted with them.
    double state[6], w[3], own[4];
    std::copy(u.state, u.state + 6, state);
    std::copy(u.w, u.w + 3, w);
    std::copy(globals, globals + 4, own);
    ceres::Problem single(NotOwningCosts());
    single.AddResidualBlock(u.costs.points.get(), nullptr, state, w, own);
    single.AddResidualBlock(u.costs.spin_prior.get(), nullptr, w);
    ConstantsPrior prior;
    std::copy(globals, globals + 4, prior.mean);
    auto prior_cost = std::make_unique<ceres::AutoDiffCostFunction<ConstantsPrior, 4, 4>>(new ConstantsPrior(prior));
    single.AddResidualBlock(prior_cost.get(), nullptr, own);
    BoundConstants(single, own);
    ceres::Solver::Summary ss;
    ceres::Solve(SolverOptions(o, ceres::DENSE_QR), &single, &ss);
    if (ss.IsSolutionUsable()) {
      fs.constants.ok = true;
      fs.constants.value = Eigen::Vector4d(own[0], own[1], own[2], own[3]);
      const int n_single = 3 * static_cast<int>(pts.size());
      const double s2 = 2.0 * ss.final_cost / std::max(1, n_single - 13);
      ceres::Covariance::Options sco;
      sco.algorithm_type = ceres::DENSE_SVD;
      sco.null_space_rank = -1;
      ceres::Covariance single_cov(sco);
      std::vector<std::pair<const double*, const double*>> own_block = {{own, own}};
      double oc[16];
      if (single_cov.Compute(own_block, &single) && single_cov.GetCovarianceBlock(own, own, oc))
        for (int k = 0; k < 4; ++k) fs.constants.sd[k] = std::sqrt(std::max(0.0, oc[5 * k] * s2));
      else
        fs.constants.sd.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    summary.spins.push_back(fs);
  }
  summary.notes.push_back("CPU: each flight alone " + Num(alone_cpu_s, 1) + " s, joint fit " + Num(joint_cpu_s, 1) +
                          " s, each flight's own constants " + Num(stage_cpu_s(), 1) + " s");
  // The spread of each constant over the flights that determine it (e, mu and k_M, which
  // the flight shows only through the bounce, over flights with one).
  for (int k = 0; k < 4; ++k) {
    std::vector<double> values, se;
    for (const FlightSpin& fs : summary.spins) {
      if (!fs.constants.ok || (k > 0 && !fs.bounce_used)) continue;
      values.push_back(fs.constants.value[k]);
      if (std::isfinite(fs.constants.sd[k])) se.push_back(fs.constants.sd[k]);
    }
    summary.spreads.push_back(Spread(kConstantNames[k], std::move(values), std::move(se)));
  }
  return summary;
}

Result<std::vector<SpinAxisNoise>> EstimateSpinAxisNoise(const std::vector<LoggedFlight>& flights,
                                                         const PhysicsFitSummary& fit, const PhysicsFitOptions& o,
                                                         int replicates, std::uint64_t seed) {
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("options", v);
  if (replicates < 1) return Error{"--axis-noise: the spin-axis bootstrap needs at least one replicate"};
  const PhysicsParams& ph = fit.result.physics;
  struct Rebuilt {
    const FlightSpin* spin;
    std::vector<WorldPoint> model;  // noise-free points at the flight's own times
    BallState start;                   // at model.front().t_ms, spin on the nominal axis
  };
  std::vector<Rebuilt> rebuilt;
  for (const FlightSpin& fs : fit.spins) {
    if ((fs.spin != "top" && fs.spin != "back") || !std::isfinite(fs.side_deg)) continue;
    const auto it = std::find_if(flights.begin(), flights.end(), [&](const LoggedFlight& f) { return f.id == fs.id; });
    if (it == flights.end())
      return Error{"--axis-noise: flight " + std::to_string(fs.id) + " of the fit is not in the log"};
    const PreparedFlight prep = Prepare(*it, o);
    if (prep.pts.empty() || prep.with_bounce != fs.bounce_used)
      return Error{"--axis-noise: flight " + std::to_string(fs.id) + " does not prepare as in the fit"};
    Rebuilt rb;
    rb.spin = &fs;
    rb.start.p_m = fs.p0_m;
    rb.start.v_mps = fs.v0_mps;
    const NominalAxis nominal(fs.w_radps, fs.v0_mps);
    rb.start.w_radps = nominal.sign * fs.w_radps.norm() * nominal.a0;  // both tilts 0
    std::vector<double> t(prep.pts.size());
    std::vector<Eigen::Vector3d> p(prep.pts.size());
    for (size_t i = 0; i < t.size(); ++i) t[i] = prep.pts[i].t_ms;
    if (!PositionsAt(ph, rb.start, t[0], t.data(), static_cast<int>(t.size()), p.data(), kFitBounces, o.step_ms))
      return Error{"--axis-noise: flight " + std::to_string(fs.id) + ": its fitted flight cannot be propagated"};
    for (size_t i = 0; i < t.size(); ++i) rb.model.push_back({t[i], p[i].x(), p[i].y(), p[i].z()});
    rebuilt.push_back(std::move(rb));
  }
  if (rebuilt.empty())
    return Error{"--axis-noise: no topspin or backspin flight with a spin axis to bootstrap (label the flights with "
                 "--throws)"};

  // Every (draw r, flight k) has its own noise stream, seeded from (seed, r, k).
  struct TiltError {
    double side = 0, gyro = 0;
  };
  std::vector<std::vector<TiltError>> err(static_cast<size_t>(replicates), std::vector<TiltError>(rebuilt.size()));
  double globals[4] = {ph.ball.k_drag_per_m, ph.ball.k_magnus_per_rad, ph.table.restitution, ph.table.friction};
  for (int r = 0; r < replicates; ++r) {
    for (size_t k = 0; k < rebuilt.size(); ++k) {
      const Rebuilt& rb = rebuilt[k];
      std::mt19937_64 rng(seed + 1000003ULL * static_cast<std::uint64_t>(r) + k);
      std::normal_distribution<double> normal(0.0, 1.0);
      std::vector<WorldPoint> noisy = rb.model;
      const Eigen::Vector3d sd = rb.spin->residual_sd_cm.cwiseMax(0.01);
      for (auto& m : noisy) {
        m.x_cm += sd.x() * normal(rng);
        m.y_cm += sd.y() * normal(rng);
        m.z_cm += sd.z() * normal(rng);
      }
      double state[6] = {rb.start.p_m.x(), rb.start.p_m.y(), rb.start.p_m.z(),
                         rb.start.v_mps.x(), rb.start.v_mps.y(), rb.start.v_mps.z()};
      double w[3] = {rb.start.w_radps.x(), rb.start.w_radps.y(), rb.start.w_radps.z()};
      ceres::Problem problem;
      auto* cost = new ceres::DynamicNumericDiffCostFunction<LoggedFlightResidual, ceres::CENTRAL>(
          new LoggedFlightResidual{ph, noisy, o.huber_cm, o.step_ms});
      cost->AddParameterBlock(6);
      cost->AddParameterBlock(3);
      cost->AddParameterBlock(4);
      cost->SetNumResiduals(3 * static_cast<int>(noisy.size()));
      problem.AddResidualBlock(cost, nullptr, state, w, globals);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SpinPrior, 3, 3>(new SpinPrior{1000.0}), nullptr, w);
      problem.SetParameterBlockConstant(globals);
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = o.max_iterations;
      so.logging_type = ceres::SILENT;
      so.num_threads = 1;
      ceres::Solver::Summary cs;
      ceres::Solve(so, &problem, &cs);
      if (!cs.IsSolutionUsable())
        return Error{"--axis-noise: flight " + std::to_string(rb.spin->id) + ": a bootstrap refit failed: " + cs.message};
      double side, gyro;
      AxisTilts(Eigen::Vector3d(w[0], w[1], w[2]), Eigen::Vector3d(state[3], state[4], state[5]), &side, &gyro);
      err[static_cast<size_t>(r)][k] = {side, gyro};
    }
  }
  std::vector<SpinAxisNoise> out;
  for (const SpinAxisStats& st : SpinAxisStatistics(fit.spins)) {
    if (st.spin != "top" && st.spin != "back") continue;
    SpinAxisNoise n;
    n.spin = st.spin;
    n.replicates = replicates;
    double ss_side = 0, ss_gyro = 0;
    int n_side = 0, n_gyro = 0;
    for (size_t k = 0; k < rebuilt.size(); ++k) {
      if (rebuilt[k].spin->spin != st.spin) continue;
      ++n.flights;
      if (rebuilt[k].spin->bounce_used) ++n.bounce_flights;
      for (int r = 0; r < replicates; ++r) {
        const TiltError& e = err[static_cast<size_t>(r)][k];
        ss_side += e.side * e.side;
        ++n_side;
        if (rebuilt[k].spin->bounce_used) {
          ss_gyro += e.gyro * e.gyro;
          ++n_gyro;
        }
      }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    n.side_rms_deg = n_side > 0 ? std::sqrt(ss_side / n_side) : nan;
    n.gyro_rms_deg = n_gyro > 0 ? std::sqrt(ss_gyro / n_gyro) : nan;
    auto spread = [](double sd, double rms) {
      return std::isfinite(sd) && std::isfinite(rms) ? std::sqrt(std::max(0.0, sd * sd - rms * rms))
                                                     : std::numeric_limits<double>::quiet_NaN();
    };
    n.side_spread_deg = spread(st.side_sd, n.side_rms_deg);
    n.gyro_spread_deg = spread(st.gyro_sd, n.gyro_rms_deg);
    out.push_back(n);
  }
  return out;
}

}  // namespace spinstrike
