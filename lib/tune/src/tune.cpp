// tune-fuzzy: ideal tilts and the Ceres fit of the membership sets (spinstrike_tune).
#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "spinstrike/tune.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

constexpr int kGaps = 9;  // a 5-set Ruspini partition has 8 interior break points
constexpr double kMinGapShare = 1e-4;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// --- The partition parameterisation ---------------------------------------------------
// Universe order U0..U4 (U0 at the minimum). Label order may run against it (descending
// variables). U0 = [min, min, p1, p2], Uk = [p(2k-1), p(2k), p(2k+1), p(2k+2)],
// U4 = [p7, p8, max, max]; gaps g_i = (max - min) softmax(theta)_i, p_k = min + sum g.
bool Descending(const FuzzyVariable& v) { return v.sets[0].Centre() > v.sets[kFuzzySets - 1].Centre(); }

const MembershipSet& InUniverseOrder(const FuzzyVariable& v, int k) {
  return v.sets[static_cast<size_t>(Descending(v) ? kFuzzySets - 1 - k : k)];
}

// Logits of the start sets, projected onto a partition (exact for a Ruspini start).
std::array<double, kGaps> StartLogits(const FuzzyVariable& v) {
  std::array<double, kGaps + 1> p{};
  p[0] = v.min;
  for (int k = 0; k < 4; ++k) {
    p[static_cast<size_t>(2 * k + 1)] = InUniverseOrder(v, k).c;
    p[static_cast<size_t>(2 * k + 2)] = InUniverseOrder(v, k).d;
  }
  p[kGaps] = v.max;
  std::array<double, kGaps> theta{};
  const double floor = 1e-3 * (v.max - v.min);
  for (int i = 0; i < kGaps; ++i) {
    const double g = std::max(floor, p[static_cast<size_t>(i + 1)] - p[static_cast<size_t>(i)]);
    // ApplyLogits' inverse: share = kMinGapShare + (1 - 9 kMinGapShare) softmax.
    theta[static_cast<size_t>(i)] = std::log((g / (v.max - v.min) - kMinGapShare) / (1.0 - kGaps * kMinGapShare));
  }
  return theta;
}

// Fills v.sets from logits (v.min, v.max and the label direction kept).
void ApplyLogits(const double* theta, bool descending, FuzzyVariable& v) {
  double m = theta[0];
  for (int i = 1; i < kGaps; ++i) m = std::max(m, theta[i]);
  double e[kGaps], sum = 0.0;
  for (int i = 0; i < kGaps; ++i) sum += (e[i] = std::exp(theta[i] - m));
  // Every gap keeps a sliver (kMinGapShare of the universe): no set ever collapses to an
  // empty support, however far a step or a restart pushes a logit.
  double p[kGaps + 1];
  p[0] = v.min;
  for (int i = 0; i < kGaps; ++i)
    p[i + 1] = std::min(v.max, p[i] + (v.max - v.min) * (kMinGapShare + (1.0 - kGaps * kMinGapShare) * e[i] / sum));
  p[kGaps] = v.max;
  std::array<MembershipSet, kFuzzySets> u;
  u[0] = {v.min, v.min, p[1], p[2]};
  u[1] = {p[1], p[2], p[3], p[4]};
  u[2] = {p[3], p[4], p[5], p[6]};
  u[3] = {p[5], p[6], p[7], p[8]};
  u[4] = {p[7], p[8], v.max, v.max};
  for (int k = 0; k < kFuzzySets; ++k)
    v.sets[static_cast<size_t>(descending ? kFuzzySets - 1 - k : k)] = u[static_cast<size_t>(k)];
}

// The five parameter blocks: z (shared), top spin, top tilt, back spin, back tilt.
struct Blocks {
  std::array<double, kGaps> z, top_spin, top_tilt, back_spin, back_tilt;
  bool desc_z, desc_ts, desc_tt, desc_bs, desc_bt;
};

FuzzyParams ParamsFrom(const FuzzyParams& base, const double* z, const double* spin, const double* tilt, SpinClass c,
                       const Blocks& b) {
  FuzzyParams p = base;
  ApplyLogits(z, b.desc_z, p.z_hp_cm);
  SpinController& ctl = p.For(c);
  ApplyLogits(spin, c == SpinClass::kTop ? b.desc_ts : b.desc_bs, ctl.spin_per_s);
  ApplyLogits(tilt, c == SpinClass::kTop ? b.desc_tt : b.desc_bt, ctl.tilt_deg);
  return p;
}

// Residual of one throw: controller tilt - ideal tilt (deg).
struct TiltResidual {
  const FuzzyParams* base;
  const Blocks* blocks;
  SpinClass spin;
  double z, s, ideal;
  double scale = 1.0;  // margin loss: median half width / this throw's half width
  double dead = 0.0;   // window loss: soft dead zone (deg) e - dead tanh(e / dead) around the ideal
  bool operator()(double const* const* x, double* residual) const {
    const FuzzyParams p = ParamsFrom(*base, x[0], x[1], x[2], spin, *blocks);
    auto ctl = TiltController::Create(p);
    if (!ctl) return false;
    const TiltResult r = ctl->Evaluate(spin, z, s);
    if (r.status != TiltStatus::kOk) return false;
    const double e = r.tilt_deg - ideal;
    residual[0] = scale * (dead > 0.0 ? e - dead * std::tanh(e / dead) : e);
    return true;
  }
};

double Tilt(const TiltController& c, const TuningSample& s) { return c.Evaluate(s.spin, s.z_hp_cm, s.spin_per_s).tilt_deg; }

bool StruckOk(const TuningSample& s, double tilt, const StrikeModel& model, const RobotParams& robot) {
  const StrikePlan plan = PlanStrike(robot, s.x_true_cm, s.z_true_cm, s.t_h_ms, tilt);
  return JudgeStrike(model, robot, plan, s.plan_t0_ms, s.incoming).success();
}

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Widens a class's output universe to cover its training ideal tilts +- margin (within
// the robot's limits), growing the end shoulders; sets inside stay where they are.
void WidenOutput(FuzzyVariable& out, double lo_needed, double hi_needed, const RobotParams& robot) {
  const double lo = std::max(robot.tilt_min_deg, std::min(out.min, lo_needed));
  const double hi = std::min(robot.tilt_max_deg, std::max(out.max, hi_needed));
  for (auto& s : out.sets) {
    if (s.a == out.min) s.a = lo;
    if (s.b == out.min) s.b = lo;
    if (s.c == out.max) s.c = hi;
    if (s.d == out.max) s.d = hi;
  }
  out.min = lo;
  out.max = hi;
}

}  // namespace

BallState PlaneState::ToBallState() const {
  BallState b;
  b.p_m = CmToM(1.0) * p_cm;
  b.v_mps = CmToM(1.0) * v_cm_s;
  b.w_radps = w_rad_s;
  return b;
}

Result<std::vector<PlaneState>> ReadTruthPlaneStates(const std::string& path, double y_hp_cm) {
  auto truth = ReadTruthCsv(path);  // the format's one reader (spinstrike/sim.hpp)
  if (!truth) return truth.error();
  std::vector<PlaneState> out;
  out.reserve(truth->size());
  for (const TruthThrow& t : *truth) {
    PlaneState s;
    s.throw_id = t.throw_id;
    s.spin = ToString(t.spin);
    s.p_cm = {t.x_hit, y_hp_cm, t.z_hit};
    s.t_hit_abs_ms = t.t_hit_abs_ms;
    s.v_cm_s = t.v_hit_cm_s;
    s.w_rad_s = t.w_hit_rad_s;
    s.launch_deg = t.launch_deg;
    out.push_back(s);
  }
  return out;
}

Result<std::vector<PlaneState>> DatasetPlaneStates(const Dataset& ds, double y_hp_cm) {
  const std::vector<std::string> need = {"vx_hit_cm_s", "vy_hit_cm_s", "vz_hit_cm_s",
                                         "wx_hit_rad_s", "wy_hit_rad_s", "wz_hit_rad_s"};
  std::string missing;
  for (const auto& c : need)
    if (std::find(ds.extra_columns.begin(), ds.extra_columns.end(), c) == ds.extra_columns.end())
      missing += (missing.empty() ? "" : ", ") + c;
  if (!missing.empty())
    return Error{ds.path + ": no ball state at the hitting plane: pass --truth truth.csv (simulated data) or add the "
                           "columns " + missing + " (velocity and spin at the plane) to the dataset"};
  std::vector<PlaneState> out;
  for (size_t i = 0; i < ds.rows.size(); ++i) {
    const DatasetRow& r = ds.rows[i];
    double v[6];
    for (size_t k = 0; k < need.size(); ++k) {
      v[k] = ds.Extra(r, need[k]);
      if (!std::isfinite(v[k]))
        return Error{ds.path + ": line " + std::to_string(i + 2) + ": column " + need[k] + ": expected a finite number"};
    }
    PlaneState s;
    s.throw_id = r.throw_id;
    s.spin = r.spin;
    s.t_hit_abs_ms = r.t11_ms + r.t_hit_ms;
    s.p_cm = {r.x_hit, y_hp_cm, r.z_hit};
    s.v_cm_s = {v[0], v[1], v[2]};
    s.w_rad_s = {v[3], v[4], v[5]};
    out.push_back(s);
  }
  return out;
}

Result<std::vector<TuningSample>> BuildTuningSamples(const Dataset& ds, const std::vector<PlaneState>& states,
                                                     const StrikeModel& model, const RobotParams& robot,
                                                     const IdealTiltOptions& ideal, const TuningInputs& inputs,
                                                     SampleBuildSummary* summary, double max_match_ms,
                                                     double max_ideal_error_cm,
                                                     const std::function<void(int, int)>& progress) {
  SampleBuildSummary sum;
  std::vector<TuningSample> out;
  std::vector<PlaneState> sorted = states;
  std::sort(sorted.begin(), sorted.end(),
            [](const PlaneState& a, const PlaneState& b) { return a.t_hit_abs_ms < b.t_hit_abs_ms; });
  int done = 0;
  for (const DatasetRow& row : ds.rows) {
    ++sum.rows;
    if (progress) progress(++done, static_cast<int>(ds.rows.size()));
    if (row.spin != "top" && row.spin != "back") {
      ++sum.no_spin_class;
      continue;
    }
    const double t_cross = row.t11_ms + row.t_hit_ms;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), t_cross,
                               [](const PlaneState& s, double t) { return s.t_hit_abs_ms < t; });
    const PlaneState* match = nullptr;
    for (auto c : {it, it == sorted.begin() ? it : std::prev(it)}) {
      if (c == sorted.end()) continue;
      if (std::abs(c->t_hit_abs_ms - t_cross) <= max_match_ms &&
          (match == nullptr || std::abs(c->t_hit_abs_ms - t_cross) < std::abs(match->t_hit_abs_ms - t_cross)))
        match = &*c;
    }
    if (match == nullptr) {
      ++sum.no_plane_state;
      continue;
    }
    TuningSample s;
    s.throw_id = row.throw_id;
    s.spin = row.spin == "top" ? SpinClass::kTop : SpinClass::kBack;
    inputs(row, &s.z_hp_cm, &s.spin_per_s);
    if (!std::isfinite(s.z_hp_cm) || !std::isfinite(s.spin_per_s))
      return Error{ds.path + ": throw " + std::to_string(row.throw_id) + ": controller inputs are not finite"};
    s.incoming = FlightAround(model.ball, model.table, model.geometry, match->ToBallState(),
                              MsToS(match->t_hit_abs_ms));
    s.x_true_cm = match->p_cm.x();
    s.z_true_cm = match->p_cm.z();
    s.plan_t0_ms = row.t11_ms;
    s.t_h_ms = match->t_hit_abs_ms - row.t11_ms;
    s.vy_cm_s = match->v_cm_s.y();
    s.vz_cm_s = match->v_cm_s.z();
    s.spin_rev_s = match->w_rad_s.norm() / (2.0 * M_PI);
    s.launch_deg = match->launch_deg;
    const TiltWindow window =
        FindSuccessWindow(model, robot, s.incoming, s.x_true_cm, s.z_true_cm, s.t_h_ms, s.plan_t0_ms, ideal);
    const IdealTilt& it_ideal = window.drive;
    if (it_ideal.found) s.target_tilt_deg = it_ideal.tilt_deg;
    s.ideal_landing_error_cm = it_ideal.landing_error_cm;
    if (window.found) {
      s.window_lo_deg = window.lo_deg;
      s.window_hi_deg = window.hi_deg;
    }
    if (ideal.aim == IdealAim::kWindowCentre) {
      if (!window.found) {
        ++sum.no_ideal;
        continue;
      }
      s.ideal_tilt_deg = window.centre_deg();
    } else {
      if (!it_ideal.found || it_ideal.landing_error_cm > max_ideal_error_cm) {
        ++sum.no_ideal;
        continue;
      }
      s.ideal_tilt_deg = it_ideal.tilt_deg;
    }
    out.push_back(std::move(s));
    ++sum.used;
  }
  if (summary != nullptr) *summary = sum;
  return out;
}

const char* ToString(TuneLoss loss) noexcept {
  switch (loss) {
    case TuneLoss::kWindow: return "window";
    case TuneLoss::kMargin: return "margin";
    case TuneLoss::kTilt: return "tilt";
  }
  return "?";
}

bool TuneLossFromString(const std::string& text, TuneLoss* loss) noexcept {
  for (TuneLoss l : {TuneLoss::kWindow, TuneLoss::kMargin, TuneLoss::kTilt}) {
    if (text == ToString(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

Violations TuneOptions::Validate() const {
  const TuneOptions& o = *this;
  std::vector<std::string> out;
  if (!(o.holdout_fraction > 0.0 && o.holdout_fraction < 1.0)) out.push_back("--holdout: expected a fraction in (0, 1)");
  if (!(o.huber_deg > 0.0)) out.push_back("--huber-deg: expected > 0");
  if (!(o.prior_weight >= 0.0)) out.push_back("--prior-weight: expected >= 0");
  if (o.max_iterations < 1) out.push_back("--iterations: expected >= 1");
  if (o.restarts < 0 || o.restarts > 50) out.push_back("restarts: expected 0..50");
  if (!(o.output_margin_deg >= 0.0)) out.push_back("output margin: expected >= 0");
  if (!(o.dead_fraction > 0.0 && o.dead_fraction < 1.0)) out.push_back("--dead-fraction: expected a fraction in (0, 1)");
  return out;
}

Result<FuzzyParams> FitFuzzySets(const FuzzyParams& start, const std::vector<TiltTarget>& targets,
                                 const RobotParams& robot, const TuneOptions& opt, SetFitReport* report) {
  if (Violations v = opt.Validate(); !v.empty()) return ViolationError("tune options", v);
  if (Violations v = start.Validate(); !v.empty()) return ViolationError("start fuzzy sets", v);
  for (const TiltTarget& t : targets)
    if (!std::isfinite(t.z_hp_cm) || !std::isfinite(t.spin_per_s) || !std::isfinite(t.tilt_deg))
      return Error{"a tilt target is not finite (z_hp, spin_per_s, tilt)"};

  // Start point: output universes widened to reach the target tilts.
  FuzzyParams base = start;
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    double lo = 1e300, hi = -1e300;
    for (const TiltTarget& t : targets)
      if (t.spin == c) {
        lo = std::min(lo, t.tilt_deg - opt.output_margin_deg);
        hi = std::max(hi, t.tilt_deg + opt.output_margin_deg);
      }
    if (lo <= hi) WidenOutput(base.For(c).tilt_deg, lo, hi, robot);
  }
  Blocks b;
  b.desc_z = Descending(base.z_hp_cm);
  b.desc_ts = Descending(base.top.spin_per_s);
  b.desc_tt = Descending(base.top.tilt_deg);
  b.desc_bs = Descending(base.back.spin_per_s);
  b.desc_bt = Descending(base.back.tilt_deg);
  b.z = StartLogits(base.z_hp_cm);
  b.top_spin = StartLogits(base.top.spin_per_s);
  b.top_tilt = StartLogits(base.top.tilt_deg);
  b.back_spin = StartLogits(base.back.spin_per_s);
  b.back_tilt = StartLogits(base.back.tilt_deg);
  const Blocks b0 = b;

  // Margin loss: each target's residual in units of its half window, rescaled by the
  // median half width (a floor of 0.1 deg keeps a sliver window from dominating).
  auto half = [](const TiltTarget& t) {
    return std::isfinite(t.half_window_deg) ? std::max(0.1, t.half_window_deg) : kNaN;
  };
  double median_half = kNaN;
  if (opt.loss != TuneLoss::kTilt) {
    std::vector<double> h;
    for (const TiltTarget& t : targets)
      if (std::isfinite(half(t))) h.push_back(half(t));
    if (h.empty()) return Error{"--loss margin needs the success windows of the training throws"};
    std::nth_element(h.begin(), h.begin() + static_cast<long>(h.size() / 2), h.end());
    median_half = h[h.size() / 2];
  }

  // One Ceres solve; `dead_fraction` > 0: the window loss's dead zone, that share of each
  // target's half window.
  ceres::Solver::Summary cs;
  auto solve = [&](double dead_fraction) {
    ceres::Problem problem;
    for (const TiltTarget& t : targets) {
      double scale = 1.0, dead = 0.0;
      if (opt.loss != TuneLoss::kTilt && std::isfinite(half(t))) scale = median_half / half(t);
      if (dead_fraction > 0.0 && std::isfinite(half(t))) dead = dead_fraction * half(t);
      auto* cost = new ceres::DynamicNumericDiffCostFunction<TiltResidual, ceres::CENTRAL>(
          new TiltResidual{&base, &b, t.spin, t.z_hp_cm, t.spin_per_s, t.tilt_deg, scale, dead});
      for (int k = 0; k < 3; ++k) cost->AddParameterBlock(kGaps);
      cost->SetNumResiduals(1);
      const bool top = t.spin == SpinClass::kTop;
      problem.AddResidualBlock(cost, new ceres::HuberLoss(opt.huber_deg),
                               {b.z.data(), top ? b.top_spin.data() : b.back_spin.data(),
                                top ? b.top_tilt.data() : b.back_tilt.data()});
    }
    if (opt.prior_weight > 0.0) {
      const Eigen::MatrixXd A = opt.prior_weight * Eigen::MatrixXd::Identity(kGaps, kGaps);
      for (auto [block, block0] : {std::pair{b.z.data(), b0.z.data()}, {b.top_spin.data(), b0.top_spin.data()},
                                   {b.top_tilt.data(), b0.top_tilt.data()}, {b.back_spin.data(), b0.back_spin.data()},
                                   {b.back_tilt.data(), b0.back_tilt.data()}}) {
        const Eigen::VectorXd mean = Eigen::Map<const Eigen::VectorXd>(block0, kGaps);
        problem.AddResidualBlock(new ceres::NormalPrior(A, mean), nullptr, block);
      }
    }
    // A block no target reaches (a class without targets) is held by its prior alone.
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.max_iterations;
    so.logging_type = ceres::SILENT;
    so.num_threads = 1;
    ceres::Solve(so, &problem, &cs);
    return cs.termination_type != ceres::FAILURE;
  };
  double margin_from_start = kNaN, margin_best = kNaN;
  // The margin stage from the start sets and from `restarts` seeded perturbations of them
  // (each logit + N(0, 0.5)), keeping the lowest training cost: the loss has local optima, and
  // which one a single start lands in turned on small changes of the inputs (a refined
  // predictor 0.05 cm more accurate moved the tuned topspin held-out success from 94 % to
  // 85 %, margin-stage cost 1256 -> 1813; docs/fuzzy.md).
  {
    std::mt19937_64 rng(opt.seed * 7919ULL + 17ULL);
    std::normal_distribution<double> jitter(0.0, 0.5);
    Blocks best = b0;
    ceres::Solver::Summary best_cs;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= opt.restarts; ++r) {
      b = b0;
      if (r > 0)
        for (auto* block : {&b.z, &b.top_spin, &b.top_tilt, &b.back_spin, &b.back_tilt})
          for (double& v : *block) v += jitter(rng);
      if (!solve(0.0)) {
        if (r == 0) return Error{"Ceres failed: " + cs.message};
        continue;  // a perturbed start Ceres cannot begin from: the other starts remain
      }
      if (r == 0) margin_from_start = cs.final_cost;
      if (cs.final_cost < best_cost) {
        best_cost = cs.final_cost;
        best = b;
        best_cs = cs;
      }
    }
    b = best;
    cs = best_cs;
    margin_best = best_cost;
  }
  std::string stage1;
  if (opt.loss == TuneLoss::kWindow) {
    stage1 = cs.BriefReport();
    if (!solve(opt.dead_fraction)) return Error{"Ceres failed (window stage): " + cs.message};
  }
  FuzzyParams tuned = ParamsFrom(base, b.z.data(), b.top_spin.data(), b.top_tilt.data(), SpinClass::kTop, b);
  tuned = ParamsFrom(tuned, b.z.data(), b.back_spin.data(), b.back_tilt.data(), SpinClass::kBack, b);
  if (report != nullptr) {
    report->solver_report =
        stage1.empty() ? cs.BriefReport() : "margin stage: " + stage1 + "; window stage: " + cs.BriefReport();
    report->iterations = static_cast<int>(cs.iterations.size());
    report->margin_cost = margin_best;
    report->margin_cost_from_start = margin_from_start;
  }
  if (Violations v = tuned.Validate(); !v.empty()) return ViolationError("tuned sets", v);
  return tuned;
}

Result<TuneSummary> TuneFuzzy(const FuzzyParams& start, std::vector<TuningSample>& samples, const StrikeModel& model,
                              const RobotParams& robot, const TuneOptions& opt) {
  if (Violations v = opt.Validate(); !v.empty()) return ViolationError("tune options", v);
  if (Violations v = start.Validate(); !v.empty()) return ViolationError("start fuzzy sets", v);
  // Held-out split per class, deterministic from the seed.
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    std::vector<std::pair<std::uint64_t, TuningSample*>> keyed;
    for (auto& s : samples)
      if (s.spin == c) keyed.emplace_back(SplitMix(opt.seed ^ SplitMix(static_cast<std::uint64_t>(s.throw_id))), &s);
    std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const size_t held = static_cast<size_t>(std::lround(opt.holdout_fraction * static_cast<double>(keyed.size())));
    for (size_t i = 0; i < keyed.size(); ++i) keyed[i].second->held_out = i < held;
    const size_t train = keyed.size() - held;
    if (train < 5 || held < 1)
      return Error{std::string("only ") + std::to_string(train) + " training and " + std::to_string(held) +
                   " held-out " + ToString(c) + "spin throws with an ideal tilt; at least 5 and 1 are needed"};
  }
  std::vector<TiltTarget> targets;
  for (const TuningSample& s : samples)
    if (!s.held_out)
      targets.push_back({s.spin, s.z_hp_cm, s.spin_per_s, s.ideal_tilt_deg, 0.5 * (s.window_hi_deg - s.window_lo_deg)});
  SetFitReport fit;
  auto tuned = FitFuzzySets(start, targets, robot, opt, &fit);
  if (!tuned) return tuned.error();

  TuneSummary sum;
  sum.start = start;
  sum.tuned = *tuned;
  sum.solver_report = fit.solver_report;
  sum.iterations = fit.iterations;
  sum.margin_cost = fit.margin_cost;
  sum.margin_cost_from_start = fit.margin_cost_from_start;
  auto before = TiltController::Create(start);
  auto after = TiltController::Create(sum.tuned);
  if (!before) return before.error();
  if (!after) return Error{"tuned sets are invalid: " + after.error().message};
  for (const auto& s : samples) {
    ClassFigures& f = s.spin == SpinClass::kTop ? sum.top : sum.back;
    const double eb = Tilt(*before, s) - s.ideal_tilt_deg, ea = Tilt(*after, s) - s.ideal_tilt_deg;
    if (!s.held_out) {
      ++f.train;
      f.mae_train_before_deg += std::abs(eb);
      f.mae_train_after_deg += std::abs(ea);
      continue;
    }
    ++f.held_out;
    f.mae_held_before_deg += std::abs(eb);
    f.mae_held_after_deg += std::abs(ea);
    (s.spin == SpinClass::kTop ? sum.err_before_top : sum.err_before_back).push_back(eb);
    (s.spin == SpinClass::kTop ? sum.err_after_top : sum.err_after_back).push_back(ea);
    f.success_before += StruckOk(s, Tilt(*before, s), model, robot);
    f.success_after += StruckOk(s, Tilt(*after, s), model, robot);
    f.success_ideal += StruckOk(s, s.ideal_tilt_deg, model, robot);
    f.success_target += std::isfinite(s.target_tilt_deg) && StruckOk(s, s.target_tilt_deg, model, robot);
  }
  sum.window_analysis = WindowAnalysis(samples, *before, *after);
  for (ClassFigures* f : {&sum.top, &sum.back}) {
    f->mae_train_before_deg /= std::max(1, f->train);
    f->mae_train_after_deg /= std::max(1, f->train);
    f->mae_held_before_deg /= std::max(1, f->held_out);
    f->mae_held_after_deg /= std::max(1, f->held_out);
  }
  return sum;
}

std::string TuneSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "tuned on " << top.train << " top + " << back.train << " back throws; held-out tilt error: top "
     << Fmt(top.mae_held_before_deg, 2) << " -> " << Fmt(top.mae_held_after_deg, 2) << " deg, back "
     << Fmt(back.mae_held_before_deg, 2) << " -> " << Fmt(back.mae_held_after_deg, 2) << " deg; held-out success: top "
     << top.success_before << " -> " << top.success_after << " of " << top.held_out << ", back " << back.success_before
     << " -> " << back.success_after << " of " << back.held_out;
  return ss.str();
}

std::string TuneSummary::FullReport() const {
  std::ostringstream ss;
  auto pct = [](int n, int d) { return d > 0 ? Fmt(100.0 * n / d, 1) : std::string("—"); };
  ss << "| spin | train | held out | tilt MAE train before/after (deg) | tilt MAE held-out before/after (deg) | "
        "held-out success before | after | at the ideal tilt | at the landing-target tilt |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, f] : {std::pair{"top", &top}, {"back", &back}}) {
    ss << "| " << name << " | " << f->train << " | " << f->held_out << " | " << Fmt(f->mae_train_before_deg, 2) << " / "
       << Fmt(f->mae_train_after_deg, 2) << " | " << Fmt(f->mae_held_before_deg, 2) << " / "
       << Fmt(f->mae_held_after_deg, 2) << " | " << pct(f->success_before, f->held_out) << " % | "
       << pct(f->success_after, f->held_out) << " % | " << pct(f->success_ideal, f->held_out) << " % | "
       << pct(f->success_target, f->held_out) << " % |\n";
  }
  ss << "\nCeres: " << solver_report << "\n";
  if (!window_analysis.empty()) ss << "\n" << window_analysis;
  return ss.str();
}

std::string WindowAnalysis(const std::vector<TuningSample>& samples, const TiltController& before,
                           const TiltController& after) {
  std::ostringstream ss;
  auto pct = [](int n, int d) { return d > 0 ? Fmt(100.0 * n / d, 1) : std::string("—"); };
  ss << "Success windows of tilt (true contact point and time; FindSuccessWindow):\n\n"
        "| spin | throws | width min / 10 % / median / max (deg) | landing-target tilt inside | "
        "centre ~ quadratic(z_hp, s): resid sd (deg) / inside | + v_y, v_z, spin rate, launch: resid sd / inside | "
        "r(centre, z_hp / s / v_y / v_z / rev/s / launch) |\n|---|---|---|---|---|---|---|\n";
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    std::vector<const TuningSample*> w;
    for (const auto& s : samples)
      if (s.spin == c && std::isfinite(s.window_lo_deg)) w.push_back(&s);
    if (w.size() < 12) continue;
    const bool launch = std::all_of(w.begin(), w.end(), [](const TuningSample* s) { return std::isfinite(s->launch_deg); });
    std::vector<double> width;
    int target_in = 0;
    for (const auto* s : w) {
      width.push_back(s->window_hi_deg - s->window_lo_deg);
      target_in += s->target_tilt_deg >= s->window_lo_deg && s->target_tilt_deg <= s->window_hi_deg;
    }
    std::sort(width.begin(), width.end());
    auto q = [&](double f) { return width[static_cast<size_t>(std::lround(f * static_cast<double>(width.size() - 1)))]; };
    const int n = static_cast<int>(w.size());
    Eigen::VectorXd y(n);
    Eigen::MatrixXd vars(n, 6);
    for (int i = 0; i < n; ++i) {
      const TuningSample& s = *w[static_cast<size_t>(i)];
      y(i) = 0.5 * (s.window_lo_deg + s.window_hi_deg);
      vars.row(i) << s.z_hp_cm, s.spin_per_s, s.vy_cm_s, s.vz_cm_s, s.spin_rev_s, launch ? s.launch_deg : 0.0;
    }
    // Fits on standardised variables: quadratic in the controller's inputs, then linear
    // extra terms for what it does not see.
    Eigen::MatrixXd zs = vars;
    for (int k = 0; k < 6; ++k) {
      const double m = zs.col(k).mean();
      const double sd = std::sqrt((zs.col(k).array() - m).square().mean());
      zs.col(k) = (zs.col(k).array() - m) / (sd > 0 ? sd : 1.0);
    }
    auto fit = [&](bool extra, int* inside) {
      const int cols = 6 + (extra ? (launch ? 4 : 3) : 0);
      Eigen::MatrixXd A(n, cols);
      for (int i = 0; i < n; ++i) {
        const double z = zs(i, 0), sp = zs(i, 1);
        A(i, 0) = 1.0, A(i, 1) = z, A(i, 2) = sp, A(i, 3) = z * z, A(i, 4) = z * sp, A(i, 5) = sp * sp;
        for (int k = 6; k < cols; ++k) A(i, k) = zs(i, k - 4);
      }
      const Eigen::VectorXd r = y - A * A.colPivHouseholderQr().solve(y);
      *inside = 0;
      for (int i = 0; i < n; ++i) {
        const TuningSample& s = *w[static_cast<size_t>(i)];
        *inside += std::abs(r(i)) <= 0.5 * (s.window_hi_deg - s.window_lo_deg);
      }
      return std::sqrt(r.squaredNorm() / std::max(1, n - cols));
    };
    int in2 = 0, in_all = 0;
    const double sd2 = fit(false, &in2), sd_all = fit(true, &in_all);
    std::string corr;
    for (int k = 0; k < (launch ? 6 : 5); ++k) {
      const Eigen::ArrayXd a = vars.col(k).array() - vars.col(k).mean(), b = y.array() - y.mean();
      const double r = (a * b).sum() / std::sqrt(a.square().sum() * b.square().sum());
      corr += (corr.empty() ? "" : " / ") + Fmt(r, 2);
    }
    ss << "| " << ToString(c) << " | " << n << " | " << Fmt(width.front(), 2) << " / " << Fmt(q(0.1), 2) << " / "
       << Fmt(q(0.5), 2) << " / " << Fmt(width.back(), 2) << " | " << pct(target_in, n) << " % | " << Fmt(sd2, 2)
       << " / " << pct(in2, n) << " % | " << Fmt(sd_all, 2) << " / " << pct(in_all, n) << " % | " << corr << " |\n";
  }
  ss << "\nControllers on the held-out throws: tilt inside the window, below it (face too closed) or above "
        "(too open):\n\n| spin | controller | held out | inside | below | above | mean margin (deg) |\n"
        "|---|---|---|---|---|---|---|\n";
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    for (const auto& [name, ctl] : {std::pair{"start", &before}, {"tuned", &after}}) {
      int n = 0, in = 0, lo = 0, hi = 0;
      double margin = 0.0;
      for (const auto& s : samples) {
        if (s.spin != c || !s.held_out || !std::isfinite(s.window_lo_deg)) continue;
        const double t = ctl->Evaluate(c, s.z_hp_cm, s.spin_per_s).tilt_deg;
        ++n;
        if (t < s.window_lo_deg) ++lo;
        else if (t > s.window_hi_deg) ++hi;
        else ++in;
        margin += std::min(t - s.window_lo_deg, s.window_hi_deg - t);
      }
      if (n == 0) continue;
      ss << "| " << ToString(c) << " | " << name << " | " << n << " | " << pct(in, n) << " % | " << pct(lo, n)
         << " % | " << pct(hi, n) << " % | " << Fmt(margin / n, 2) << " |\n";
    }
  }
  return ss.str();
}

}  // namespace spinstrike
