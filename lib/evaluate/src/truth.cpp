// evaluate-dataset --truth: a simulated dataset, its labels and the controller's predictions
// against the simulator's truth, with the simulator's own flight model (FlightPath).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "spinstrike/evaluate.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike {
namespace {

using report::Fixed;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// truth_frames.csv holds 10 significant digits: a frame this close to a point's time is at it.
constexpr double kTimeToleranceMs = 1e-3;
const char* const kPredictors[] = {"paper", "physics", "hybrid", "refined"};
const char* const kClasses[] = {"top", "back", "none"};

double MeanOf(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double MeanAbs(const std::vector<double>& v) {
  std::vector<double> a;
  a.reserve(v.size());
  for (double x : v) a.push_back(std::abs(x));
  return MeanOf(a);
}
double MaxAbs(const std::vector<double>& v) {
  double m = v.empty() ? kNaN : 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
double PopulationSd(const std::vector<double>& v) {
  const double m = MeanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? kNaN : std::sqrt(s / static_cast<double>(v.size()));
}
double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return kNaN;
  const double ma = MeanOf(a), mb = MeanOf(b);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : kNaN;
}

FlightOptions ScenarioFlight(const Scenario& sc) {
  FlightOptions o;
  o.step_s = MsToS(sc.step_ms);
  o.hitting_plane_y_m = CmToM(sc.hitting_plane_y_cm);
  return o;
}

// The true ball (SI) at t_ms: the throw's last truth frame at or before t_ms, before the
// bounce, propagated to t_ms with the scenario's model; the spin is the launch spin decayed
// by spin_decay_per_s. False when there is no such frame or the bounce comes first.
bool TrueStateAt(const TruthThrow& t, const std::vector<const TruthFrame*>& frames, double t_ms, const Scenario& sc,
                 BallState* out) {
  const TruthFrame* from = nullptr;
  for (const TruthFrame* f : frames) {
    if (f->after_bounce || f->t_ms > t_ms + kTimeToleranceMs) break;
    from = f;
  }
  if (from == nullptr) return false;
  BallState s;
  s.p_m = CmToM(1.0) * from->p_cm;
  s.v_mps = CmToM(1.0) * from->v_cm_s;
  s.w_radps = t.w0_rad_s * std::exp(-sc.ball.spin_decay_per_s * MsToS(from->t_ms - t.t_launch_ms));
  if (t_ms - from->t_ms > kTimeToleranceMs) {
    FlightOptions o = ScenarioFlight(sc);
    o.max_duration_s = MsToS(t_ms - from->t_ms);
    const FlightPath path = FlightPath::Integrate(sc.ball, sc.table, sc.geometry, s, MsToS(from->t_ms), o);
    if (path.Find(FlightEventType::kTableBounce) != nullptr) return false;
    s = path.StateAt(MsToS(t_ms));
  }
  *out = s;
  return true;
}

// x (cm) where the flight from `start` at t_ms crosses the scenario's hitting plane; NaN if never.
double XAtPlane(const Scenario& sc, const BallState& start, double t_ms) {
  FlightOptions o = ScenarioFlight(sc);
  o.stop_after_plane_s = 0.0;
  const FlightPath path = FlightPath::Integrate(sc.ball, sc.table, sc.geometry, start, MsToS(t_ms), o);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  return plane != nullptr ? MToCm(plane->before.p_m.x()) : kNaN;
}

// The crossing (x, z cm; t ms) of the flight from `start` at t_ms; NaN if never.
Eigen::Vector3d CrossingAtPlane(const Scenario& sc, const BallState& start, double t_ms) {
  FlightOptions o = ScenarioFlight(sc);
  o.stop_after_plane_s = 0.0;
  const FlightPath path = FlightPath::Integrate(sc.ball, sc.table, sc.geometry, start, MsToS(t_ms), o);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  if (plane == nullptr) return Eigen::Vector3d::Constant(kNaN);
  return {MToCm(plane->before.p_m.x()), MToCm(plane->before.p_m.z()), SToMs(plane->t_s)};
}

// The scenario with the constants this throw flew with (they vary ball to ball under
// `ball_to_ball`; the truth file records them).
Scenario ThrowScenario(const Scenario& sc, const TruthThrow& t) {
  Scenario s = sc;
  s.ball.k_drag_per_m = t.k_drag_per_m;
  s.ball.k_magnus_per_rad = t.k_magnus_per_rad;
  s.table.restitution = t.restitution;
  s.table.friction = t.friction;
  return s;
}

BallState WithSpin(BallState s, const Eigen::Vector3d& w) {
  s.w_radps = w;
  return s;
}

// The horizontal launch heading (the flight's direction seen from above).
Eigen::Vector3d Heading(const TruthThrow& t) {
  const double az = DegToRad(t.azimuth_deg);
  return {std::sin(az), -std::cos(az), 0.0};
}

// Largest distance (mm) between the flights from `start` at t0_ms with spins w_a and w_b at
// the times of points 2.. up to t_last_ms.
double LargestShiftMm(const Scenario& sc, const BallState& start, double t0_ms, const Eigen::Vector3d& w_a,
                      const Eigen::Vector3d& w_b, const std::vector<WorldPoint>& pts, double t_last_ms) {
  FlightOptions o = ScenarioFlight(sc);
  o.max_duration_s = MsToS(t_last_ms - t0_ms) + 1e-3;
  const FlightPath a = FlightPath::Integrate(sc.ball, sc.table, sc.geometry, WithSpin(start, w_a), MsToS(t0_ms), o);
  const FlightPath b = FlightPath::Integrate(sc.ball, sc.table, sc.geometry, WithSpin(start, w_b), MsToS(t0_ms), o);
  double worst = 0.0;
  for (size_t k = 1; k < pts.size() && pts[k].t_ms <= t_last_ms + kTimeToleranceMs; ++k) {
    const double ts = MsToS(pts[k].t_ms);
    worst = std::max(worst, 1000.0 * (a.StateAt(ts).p_m - b.StateAt(ts).p_m).norm());
  }
  return worst;
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < parts.size(); ++i) s += (i ? sep : "") + parts[i];
  return s;
}

std::string Signed(double v, int decimals) { return (v >= 0 ? "+" : "") + Fixed(v, decimals); }

// A check that should be ~0: fixed decimals, or two significant digits below 1e-3.
std::string Check(double v) {
  if (!(std::abs(v) < 1e-3)) return Fixed(v, 4);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

std::string Stat(const ErrorStats& s, int decimals) {
  return s.n == 0 ? "—" : Fixed(s.mae, decimals) + " ± " + Fixed(s.sd, decimals);
}

// Per-throw x decomposition values.
constexpr int kConstantViews = XDecompositionRow::kConstantViews;

struct XThrow {
  double exact, no_gyro, no_heading, no_side, wy;
  // x, z cm; t ms with the scenario's constants: all, then k_D, k_M, e, mu alone.
  std::array<Eigen::Vector3d, kConstantViews> population;
  std::map<std::string, double> predictor;
  double shift_mm = kNaN;
};

}  // namespace

std::string TruthOptions::Validate() const {
  if (!(gross_miss_cm > 0.0) || !std::isfinite(gross_miss_cm)) return "gross_miss_cm must be a positive number";
  if (!(near_end_line_cm >= 0.0) || !std::isfinite(near_end_line_cm)) return "near_end_line_cm must be >= 0";
  return "";
}

Result<TruthSummary> EvaluateAgainstTruth(const Dataset& ds, const ThrowPoints& points,
                                          const std::vector<ThrowEvaluation>& evals, const SimTruth& truth,
                                          const Scenario& sc, const TruthOptions& options) {
  if (std::string v = options.Validate(); !v.empty()) return Error{"truth options: " + v};
  if (evals.size() != ds.rows.size())
    return Error{ds.path + ": " + std::to_string(evals.size()) + " evaluated throws for " +
                 std::to_string(ds.rows.size()) + " rows: the evaluations are of another dataset"};
  if (std::find(ds.extra_columns.begin(), ds.extra_columns.end(), "frame1") == ds.extra_columns.end())
    return Error{ds.path + ": no column 'frame1' (extract-dataset writes it): --truth joins each throw to the truth "
                           "throw in flight at its first frame"};
  TruthSummary sum;
  sum.dataset_path = ds.path;
  sum.truth_path = truth.truth_path;
  sum.frames_path = truth.frames_path;
  sum.scenario_path = sc.path;
  sum.dataset_throws = static_cast<int>(ds.rows.size());
  sum.truth_throws = static_cast<int>(truth.throws.size());
  sum.options = options;
  sum.ball = sc.ball;
  sum.table = sc.table;
  sum.step_ms = sc.step_ms;
  sum.hitting_plane_y_cm = sc.hitting_plane_y_cm;

  // The join: frame1 inside a truth throw's frames.
  std::vector<const TruthThrow*> match(ds.rows.size(), nullptr);
  std::set<int> joined;
  for (size_t i = 0; i < ds.rows.size(); ++i) {
    const DatasetRow& row = ds.rows[i];
    const std::string where = ds.path + ":" + std::to_string(i + 2) + ": throw " + std::to_string(row.throw_id);
    if (evals[i].throw_id != row.throw_id)
      return Error{where + ": the evaluations are of another dataset (throw " + std::to_string(evals[i].throw_id) + ")"};
    const double f1 = ds.Extra(row, "frame1");
    if (!std::isfinite(f1) || f1 != std::floor(f1))
      return Error{where + ": column 'frame1': expected a frame number (the truth join needs it)"};
    const TruthThrow* t = truth.ThrowAtFrame(static_cast<long long>(f1));
    if (t == nullptr)
      return Error{where + ": column 'frame1': frame " + std::to_string(static_cast<long long>(f1)) +
                   " is in no throw of " + truth.truth_path +
                   " (first_frame..last_frame): the dataset is not of this simulation"};
    match[i] = t;
    joined.insert(t->throw_id);
  }
  for (const TruthThrow& t : truth.throws)
    if (!joined.count(t.throw_id)) sum.truth_without_row.push_back(t.throw_id);
  std::sort(sum.truth_without_row.begin(), sum.truth_without_row.end());

  // Labels and spin classes.
  {
    std::map<std::string, std::vector<double>> ex, ez, et;
    for (size_t i = 0; i < ds.rows.size(); ++i) {
      const DatasetRow& r = ds.rows[i];
      const TruthThrow& t = *match[i];
      const std::string spin = ToString(t.spin);
      for (const std::string& key : {spin, std::string("all")}) {
        ex[key].push_back(r.x_hit - t.x_hit);
        ez[key].push_back(r.z_hit - t.z_hit);
        et[key].push_back(r.t_hit_ms + r.t11_ms - t.t_hit_abs_ms);
      }
      ++sum.confusion[{spin, r.spin}];
    }
    for (const char* key : {"top", "back", "none", "all"}) {
      if (!ex.count(key)) continue;
      LabelTruthRow l;
      l.spin = key;
      l.n = static_cast<int>(ex[key].size());
      l.x_mae_cm = MeanAbs(ex[key]);
      l.x_max_cm = MaxAbs(ex[key]);
      l.z_mae_cm = MeanAbs(ez[key]);
      l.z_max_cm = MaxAbs(ez[key]);
      l.z_mean_cm = MeanOf(ez[key]);
      l.t_mae_ms = MeanAbs(et[key]);
      l.t_max_ms = MaxAbs(et[key]);
      sum.labels.push_back(l);
    }
  }

  // Predictors against the exact crossing (test throws when the fit's split is known).
  for (const ThrowEvaluation& e : evals) sum.test_split = sum.test_split || e.train;
  auto prediction = [](const ThrowEvaluation& e, const std::string& name) -> const Prediction* {
    if (name == "plan") return e.decision.planned && e.primary.ok ? &e.primary : nullptr;
    auto it = e.by_predictor.find(name);
    return it != e.by_predictor.end() && it->second.ok ? &it->second : nullptr;
  };
  std::vector<std::string> names(std::begin(kPredictors), std::end(kPredictors));
  names.push_back("plan");
  for (size_t i = 0; i < evals.size(); ++i) sum.evaluated_throws += !evals[i].train;
  for (const char* spin : kClasses) {
    for (const std::string& name : names) {
      std::vector<double> ez, et, ex;
      for (size_t i = 0; i < evals.size(); ++i) {
        const TruthThrow& t = *match[i];
        const Prediction* p = prediction(evals[i], name);
        if (evals[i].train || std::string(ToString(t.spin)) != spin || p == nullptr) continue;
        ez.push_back(p->z_hp_cm - t.z_hit);
        et.push_back(p->t_h_ms - (t.t_hit_abs_ms - ds.rows[i].t11_ms));
        ex.push_back(p->x_hp_cm - t.x_hit);
      }
      if (ez.empty()) continue;
      sum.predictors.push_back({spin, name, AbsErrorStats(ez), AbsErrorStats(et), AbsErrorStats(ex)});
    }
  }

  // Gross misses over every throw.
  for (const char* spin : kClasses) {
    int throws = 0, near = 0;
    for (size_t i = 0; i < evals.size(); ++i) {
      if (std::string(ToString(match[i]->spin)) != spin) continue;
      ++throws;
      near += match[i]->bounce_y_cm < options.near_end_line_cm;
    }
    if (throws == 0) continue;
    for (const char* name : kPredictors) {
      GrossMissRow g{spin, name, throws, near, {}};
      bool any = false;
      for (size_t i = 0; i < evals.size(); ++i) {
        const TruthThrow& t = *match[i];
        const Prediction* p = prediction(evals[i], name);
        if (std::string(ToString(t.spin)) != spin || p == nullptr) continue;
        any = true;
        const double err = p->z_hp_cm - t.z_hit;
        if (std::abs(err) > options.gross_miss_cm) g.misses.push_back({evals[i].throw_id, err, t.bounce_y_cm});
      }
      if (any) sum.gross_misses.push_back(g);
    }
  }

  // The x decomposition on the true state at point 11 (test throws).
  std::map<std::string, std::vector<XThrow>> xs;
  for (size_t i = 0; i < evals.size(); ++i) {
    if (evals[i].train) continue;
    const DatasetRow& row = ds.rows[i];
    const TruthThrow& t = *match[i];
    const Scenario own = ThrowScenario(sc, t);
    const std::vector<const TruthFrame*> frames = truth.FramesOf(t.throw_id);
    BallState s11;
    if (!TrueStateAt(t, frames, row.t11_ms, own, &s11)) {
      ++sum.x_without_state;
      continue;
    }
    const Eigen::Vector3d w = s11.w_radps, h = Heading(t);
    XThrow x;
    x.exact = XAtPlane(own, s11, row.t11_ms) - t.x_hit;
    x.no_gyro = XAtPlane(own, WithSpin(s11, {w.x(), 0.0, w.z()}), row.t11_ms) - t.x_hit;
    x.no_heading = XAtPlane(own, WithSpin(s11, w - w.dot(h) * h), row.t11_ms) - t.x_hit;
    x.no_side = XAtPlane(own, WithSpin(s11, {w.x(), 0.0, 0.0}), row.t11_ms) - t.x_hit;
    x.wy = t.w0_rad_s.y();
    // Everything true but the constants: the population's (the scenario's) instead of the
    // ball's, all of them, then one at a time (k_D, k_M, e, mu).
    for (int k = 0; k < kConstantViews; ++k) {
      Scenario mixed = k == 0 ? sc : own;
      if (k == 1) mixed.ball.k_drag_per_m = sc.ball.k_drag_per_m;
      if (k == 2) mixed.ball.k_magnus_per_rad = sc.ball.k_magnus_per_rad;
      if (k == 3) mixed.table.restitution = sc.table.restitution;
      if (k == 4) mixed.table.friction = sc.table.friction;
      const Eigen::Vector3d pop = CrossingAtPlane(mixed, s11, row.t11_ms);
      x.population[static_cast<size_t>(k)] = {pop.x() - t.x_hit, pop.y() - t.z_hit, pop.z() - t.t_hit_abs_ms};
    }
    if (!std::isfinite(x.exact) || !std::isfinite(x.no_gyro) || !std::isfinite(x.no_heading) || !std::isfinite(x.no_side)) {
      ++sum.x_without_state;
      continue;
    }
    for (const char* name : kPredictors)
      if (const Prediction* p = prediction(evals[i], name)) x.predictor[name] = p->x_hp_cm - t.x_hit;
    auto pts = points.find(row.throw_id);
    BallState s1;
    if (pts != points.end() && pts->second.size() >= 2 && TrueStateAt(t, frames, pts->second[0].t_ms, own, &s1)) {
      const Eigen::Vector3d w1 = s1.w_radps;
      x.shift_mm = LargestShiftMm(own, s1, pts->second[0].t_ms, w1, w1 - w1.dot(h) * h, pts->second, row.t11_ms);
    }
    xs[ToString(t.spin)].push_back(x);
  }
  for (const char* spin : kClasses) {
    auto it = xs.find(spin);
    if (it == xs.end()) continue;
    const std::vector<XThrow>& rows = it->second;
    XDecompositionRow r;
    r.spin = spin;
    r.n = static_cast<int>(rows.size());
    std::vector<double> exact, gyro, heading, side, wy, shift;
    for (const XThrow& x : rows) {
      exact.push_back(x.exact);
      gyro.push_back(x.no_gyro);
      heading.push_back(x.no_heading);
      side.push_back(x.no_side);
      wy.push_back(x.wy);
      if (std::isfinite(x.shift_mm)) shift.push_back(x.shift_mm);
    }
    for (int k = 0; k < kConstantViews; ++k) {
      std::vector<double> px, pz, pt;
      for (const XThrow& x : rows) {
        px.push_back(x.population[static_cast<size_t>(k)].x());
        pz.push_back(x.population[static_cast<size_t>(k)].y());
        pt.push_back(x.population[static_cast<size_t>(k)].z());
      }
      r.population[static_cast<size_t>(k)] = {MeanAbs(pz), MeanAbs(pt), MeanAbs(px)};
    }
    r.exact_cm = MeanAbs(exact);
    r.no_gyro_cm = MeanAbs(gyro);
    r.no_heading_cm = MeanAbs(heading);
    r.no_side_cm = MeanAbs(side);
    r.wy_sd_rad_s = PopulationSd(wy);
    for (const char* name : kPredictors) {
      std::vector<double> err, rest, ng;
      for (const XThrow& x : rows) {
        auto p = x.predictor.find(name);
        if (p == x.predictor.end()) continue;
        err.push_back(p->second);
        rest.push_back(p->second - x.no_gyro);
        ng.push_back(x.no_gyro);
      }
      if (err.empty()) continue;
      r.predictors[name] = {MeanAbs(err), MeanAbs(rest)};
      if (std::string(name) == "hybrid") r.hybrid_corr = Correlation(err, ng);
    }
    if (!r.predictors.count("hybrid")) r.hybrid_corr = kNaN;
    r.heading_n = static_cast<int>(shift.size());
    r.heading_shift_mean_mm = MeanOf(shift);
    r.heading_shift_max_mm = MaxAbs(shift);
    sum.x_decomposition.push_back(r);
  }
  return sum;
}

std::string TruthSummary::BriefReport() const {
  std::ostringstream ss;
  int agree = 0;
  for (const auto& [key, n] : confusion)
    if (key.first == key.second) agree += n;
  ss << "truth: " << dataset_throws << " dataset throws joined to " << truth_path << " (" << truth_throws << " throws, "
     << truth_without_row.size() << " without a dataset row); spin class agrees on " << agree << "\n";
  for (const LabelTruthRow& l : labels)
    if (l.spin == "all")
      ss << "  labels - exact crossing: mean |error| x " << Fixed(l.x_mae_cm, 3) << " cm, z " << Fixed(l.z_mae_cm, 3)
         << " cm (signed " << Signed(l.z_mean_cm, 3) << "), t " << Fixed(l.t_mae_ms, 3) << " ms; max x "
         << Fixed(l.x_max_cm, 3) << ", z " << Fixed(l.z_max_cm, 3) << ", t " << Fixed(l.t_max_ms, 3) << "\n";
  ss << "  predictors - exact crossing (" << (test_split ? "test throws" : "all throws") << ", mean |error|):\n";
  for (const PredictorTruthRow& p : predictors) {
    char line[160];
    std::snprintf(line, sizeof line, "    %-4s %-8s n %4d  z %6.2f cm  T_h %6.2f ms  x %6.2f cm\n", p.spin.c_str(),
                  p.predictor.c_str(), p.z_cm.n, p.z_cm.mae, p.t_ms.mae, p.x_cm.mae);
    ss << line;
  }
  std::vector<std::string> floor, check;
  for (const XDecompositionRow& x : x_decomposition) {
    floor.push_back(x.spin + " " + Fixed(x.no_heading_cm, 2) + " cm");
    check.push_back(x.spin + " " + Check(x.exact_cm));
  }
  if (!floor.empty())
    ss << "  x_hp floor at point 11 (true state, spin along the heading unknown): " << Join(floor, ", ")
       << " (exact propagation: " << Join(check, ", ") << " cm)\n";
  const char* views[] = {"all", "k_D", "k_M", "e", "mu"};
  for (const XDecompositionRow& x : x_decomposition) {
    std::vector<std::string> parts;
    for (size_t k = 0; k < x.population.size(); ++k)
      parts.push_back(std::string(views[k]) + " " + Fixed(x.population[k].x(), 2) + " / " +
                      Fixed(x.population[k].y(), 2) + " / " + Fixed(x.population[k].z(), 2));
    ss << "  " << x.spin << " point-11 floor of the ball's own constants (true state and spin, the scenario's "
       << "constants instead of the throw's), z cm / T_h ms / x cm: " << Join(parts, "; ") << "\n";
  }
  std::map<std::string, int> misses;
  std::map<std::string, int> near;
  for (const GrossMissRow& g : gross_misses) {
    misses[g.predictor] += static_cast<int>(g.misses.size());
    near[g.spin] = g.near_end_line;
  }
  std::vector<std::string> m;
  for (const char* name : kPredictors)
    if (misses.count(name)) m.push_back(std::string(name) + " " + std::to_string(misses[name]));
  int near_all = 0;
  for (const auto& [spin, n] : near) near_all += n;
  ss << "  z_hp misses > " << Fixed(options.gross_miss_cm, 0) << " cm: " << Join(m, ", ") << "; serves bouncing within "
     << Fixed(options.near_end_line_cm, 0) << " cm of the end line: " << near_all << "\n";
  return ss.str();
}

std::string TruthSummary::FullReport() const {
  report::Markdown md;
  md.Heading(1, "Against the simulator's truth");
  std::string missing;
  if (!truth_without_row.empty()) {
    std::vector<std::string> ids;
    for (size_t i = 0; i < truth_without_row.size() && i < 30; ++i) ids.push_back(std::to_string(truth_without_row[i]));
    missing = ": " + Join(ids, ", ") + (truth_without_row.size() > 30 ? ", ..." : "");
  }
  md.Paragraph("`" + dataset_path + "` (" + std::to_string(dataset_throws) + " throws) against `" + truth_path + "` (" +
               std::to_string(truth_throws) + " throws; " + std::to_string(truth_without_row.size()) +
               " without a dataset row" + missing +
               "). Each dataset throw is the truth throw whose frames (first_frame..last_frame) contain its frame1; "
               "classes below are the true ones. Errors: measured or predicted - the simulator's exact crossing." +
               (command.empty() ? "" : " Made by `" + command + "`."));

  md.Heading(2, "Measured labels against the exact crossing");
  {
    std::vector<std::vector<std::string>> rows;
    for (const LabelTruthRow& l : labels)
      rows.push_back({l.spin, std::to_string(l.n), Fixed(l.x_mae_cm, 3) + " / " + Fixed(l.x_max_cm, 3),
                      Fixed(l.z_mae_cm, 3) + " / " + Fixed(l.z_max_cm, 3), Signed(l.z_mean_cm, 3),
                      Fixed(l.t_mae_ms, 3) + " / " + Fixed(l.t_max_ms, 3)});
    md.Table({"spin (truth)", "n", "x mean / max |err| cm", "z mean / max |err| cm", "z signed mean cm",
              "t mean / max |err| ms"},
             rows);
    md.Paragraph("t: t11_ms + t_hit_ms against t_hit_abs_ms.");
  }

  md.Heading(2, "Spin class (rows: truth, columns: dataset)");
  {
    std::vector<std::vector<std::string>> rows;
    for (const char* a : kClasses) {
      bool any = false;
      std::vector<std::string> row = {a};
      for (const char* b : kClasses) {
        auto it = confusion.find({a, b});
        any = any || it != confusion.end();
        row.push_back(std::to_string(it == confusion.end() ? 0 : it->second));
      }
      if (any) rows.push_back(row);
    }
    md.Table({"truth", "top", "back", "none"}, rows);
  }

  md.Heading(2, "Predictors against the exact crossing");
  md.Paragraph(std::string(test_split ? "The fit's test throws" : "Every throw (the fit saw none of them)") + ", " +
               std::to_string(evaluated_throws) +
               " throws; mean |error| ± sd of the signed error. The controller's decision on each throw's measured "
               "points (evaluate-dataset): paper, physics, hybrid at point 11, refined = the committed command's aim, "
               "plan = the point-11 plan's aim (the predictions CSV's x_hp, z_hp, t_h_ms).");
  {
    std::vector<std::vector<std::string>> rows;
    for (const PredictorTruthRow& p : predictors)
      rows.push_back({p.spin, p.predictor, std::to_string(p.z_cm.n), Stat(p.z_cm, 2), Stat(p.t_ms, 2), Stat(p.x_cm, 2)});
    md.Table({"spin (truth)", "predictor", "n", "z_hp cm", "T_h ms", "x_hp cm"}, rows);
  }

  md.Heading(2, "Gross misses of the point-11 predictors");
  md.Paragraph("Every throw; throws whose z_hp misses the exact crossing by more than " +
               Fixed(options.gross_miss_cm, 0) + " cm, with the serve's true bounce y (the end line is y = 0).");
  {
    std::vector<std::vector<std::string>> rows;
    for (const GrossMissRow& g : gross_misses) {
      std::vector<std::string> list;
      for (const GrossMiss& m : g.misses)
        list.push_back(std::to_string(m.throw_id) + ": " + Signed(m.z_err_cm, 1) + ", " + Fixed(m.bounce_y_cm, 1));
      rows.push_back({g.spin, std::to_string(g.throws), std::to_string(g.near_end_line), g.predictor,
                      std::to_string(g.misses.size()) + (list.empty() ? "" : ": " + Join(list, "; "))});
    }
    md.Table({"spin (truth)", "throws", "true bounce within " + Fixed(options.near_end_line_cm, 0) + " cm of the end line",
              "predictor", "misses > " + Fixed(options.gross_miss_cm, 0) + " cm (throw: error cm, true bounce y cm)"},
             rows);
  }

  md.Heading(2, "x_hp error decomposition on the true state at point 11");
  md.Paragraph(
      std::string(test_split ? "The fit's test throws" : "Every throw") +
      ". Each throw's TRUE state at point 11 (`" + frames_path +
      "`; spin: truth.csv's launch spin decayed at " + Fixed(ball.spin_decay_per_s, 4) +
      " /s) propagated to the plane with the simulator's model (`" + scenario_path + "`: k_D " +
      Fixed(ball.k_drag_per_m, 4) + " /m, k_M " + Fixed(ball.k_magnus_per_rad, 4) + ", e " + Fixed(table.restitution, 3) +
      ", mu " + Fixed(table.friction, 3) + ", RK4 " + Fixed(step_ms, 2) + " ms with located events, plane y " +
      Fixed(hitting_plane_y_cm, 1) +
      " cm), mean |x - x_hit| cm: exact = everything true (checks the integrator); no gyro = w_y (spin along the "
      "flight) set to 0; no gyro (heading) = only the spin along the launch's horizontal heading removed (the rest "
      "of w_y follows from the heading the flight shows: the floor of a point-11 predictor); no side = w_y and w_z "
      "set to 0. 'p - (no gyro)' is the predictor's error with the no-gyro error (an ideal predictor's miss) "
      "removed: noise + model + the observable lateral part." +
      (x_without_state > 0 ? " " + std::to_string(x_without_state) + " throws had no true pre-bounce state at point 11." : ""));
  {
    std::vector<std::string> header = {"spin (truth)", "n", "exact (check)", "no gyro: w_y unknown",
                                       "no gyro (heading): spin along the heading unknown", "no side: w_y, w_z unknown"};
    std::vector<std::string> present;
    for (const char* name : kPredictors)
      for (const XDecompositionRow& x : x_decomposition)
        if (x.predictors.count(name)) {
          present.push_back(name);
          break;
        }
    for (const std::string& p : present) {
      header.push_back(p);
      header.push_back(p + " - (no gyro)");
    }
    std::vector<std::vector<std::string>> rows;
    for (const XDecompositionRow& x : x_decomposition) {
      std::vector<std::string> row = {x.spin, std::to_string(x.n), Check(x.exact_cm), Fixed(x.no_gyro_cm, 2),
                                      Fixed(x.no_heading_cm, 2), Fixed(x.no_side_cm, 2)};
      for (const std::string& p : present) {
        auto it = x.predictors.find(p);
        row.push_back(it == x.predictors.end() ? "—" : Fixed(it->second.first, 2));
        row.push_back(it == x.predictors.end() ? "—" : Fixed(it->second.second, 2));
      }
      rows.push_back(row);
    }
    md.Table(header, rows);
    std::vector<std::string> bullets;
    for (const XDecompositionRow& x : x_decomposition) {
      std::string b = x.spin + ": sd of the launch w_y " + Fixed(x.wy_sd_rad_s, 1) + " rad/s";
      if (std::isfinite(x.hybrid_corr)) b += "; corr(hybrid x error, no-gyro x error) " + Fixed(x.hybrid_corr, 2);
      if (x.heading_n > 0)
        b += "; the spin along the heading moves points 2..11 (from the true state at point 1) by " +
             Fixed(x.heading_shift_mean_mm, 3) + " mm on average, " + Fixed(x.heading_shift_max_mm, 3) +
             " mm at most over " + std::to_string(x.heading_n) + " throws";
      bullets.push_back(b);
    }
    if (!bullets.empty()) md.Bullets(bullets);
  }
  md.Heading(2, "Point-11 floor of the ball's own constants (test throws)");
  md.Paragraph("The true state and spin at point 11 propagated with the scenario's constants instead of the throw's "
               "own (they differ under the scenario's `ball_to_ball`; 0 otherwise): what a point-11 predictor that knew "
               "everything but this ball's constants would miss, mean |error| z cm / T_h ms / x cm; then each constant "
               "alone at the scenario's value.");
  {
    std::vector<std::vector<std::string>> rows;
    for (const XDecompositionRow& x : x_decomposition) {
      std::vector<std::string> row = {x.spin, std::to_string(x.n)};
      for (const Eigen::Vector3d& v : x.population)
        row.push_back(Fixed(v.x(), 2) + " / " + Fixed(v.y(), 2) + " / " + Fixed(v.z(), 2));
      rows.push_back(row);
    }
    md.Table({"spin (truth)", "n", "all constants", "k_D", "k_M", "e", "mu"}, rows);
  }
  return md.text();
}

Status WriteTruthReport(const std::string& path, const TruthSummary& summary) {
  return WriteFileAtomically(path, summary.FullReport());
}

}  // namespace spinstrike
