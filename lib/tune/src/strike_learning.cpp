// tune-fuzzy --strikes: the verdict models, the set fit to their centres, the practice plan
// (spinstrike_tune).
#include "spinstrike/strike_learning.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTerms = 6;

std::string Fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Pct(double share) { return std::isfinite(share) ? Fmt(100.0 * share, 1) + " %" : "—"; }

// (1, z', s', z'^2, z's', s'^2) of standardised inputs.
std::array<double, kTerms> Terms(const OutcomeModel& m, double z_hp_cm, double spin_per_s) {
  const double z = (z_hp_cm - m.mean_z) / m.sd_z, s = (spin_per_s - m.mean_s) / m.sd_s;
  return {1.0, z, s, z * z, z * s, s * s};
}

double Logistic(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

template <typename T>
T Softplus(const T& x) {
  using std::exp;
  using std::log1p;
  if (x > T(0)) return x + log1p(exp(-x));
  return log1p(exp(x));
}

bool Informative(StrikeReason r) { return r == StrikeReason::kOk || r == StrikeReason::kNet || r == StrikeReason::kLong; }

// -log P(verdict | tilt) of the ordered logit, as the residual sqrt(2 nll) (nll > 0).
struct VerdictCost {
  std::array<double, kTerms> phi;
  double tilt_deg;
  StrikeReason reason;
  template <typename T>
  bool operator()(const T* beta, const T* log_h, const T* log_sigma, T* residual) const {
    using std::exp;
    using std::log;
    using std::sqrt;
    T mu = T(0);
    for (int k = 0; k < kTerms; ++k) mu += beta[k] * phi[static_cast<size_t>(k)];
    const T h = exp(log_h[0]), sigma = exp(log_sigma[0]);
    const T a = (T(tilt_deg) - (mu - h)) / sigma;  // above the lower edge
    const T b = (T(tilt_deg) - (mu + h)) / sigma;  // above the upper edge
    T nll;
    if (reason == StrikeReason::kNet) {
      nll = Softplus(a);
    } else if (reason == StrikeReason::kLong) {
      nll = Softplus(-b);
    } else {
      // P(ok) = L(a) - L(b) = L(a) L(-b) (1 - exp(-(a - b))), a - b = 2 h / sigma.
      nll = Softplus(-a) + Softplus(b) - log(T(1) - exp(-(a - b)));
    }
    residual[0] = sqrt(T(2) * nll);
    return true;
  }
};

struct ScalarPrior {
  double mean, sd;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[0] - T(mean)) / T(sd);
    return true;
  }
};

struct BetaPrior {
  std::array<double, kTerms> mean, sd;
  template <typename T>
  bool operator()(const T* beta, T* residual) const {
    for (int k = 0; k < kTerms; ++k)
      residual[k] = (beta[k] - T(mean[static_cast<size_t>(k)])) / T(sd[static_cast<size_t>(k)]);
    return true;
  }
};

double Sd(const std::vector<double>& v, double mean) {
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The MAP verdict model of one class's strikes; `start` gives the prior centre.
Result<OutcomeModel> FitOutcomeModel(const std::vector<const StrikeOutcome*>& all, SpinClass spin,
                                     const TiltController& start, const StrikeLearningOptions& opt) {
  OutcomeModel m;
  std::vector<const StrikeOutcome*> used;
  for (const StrikeOutcome* s : all) {
    ++m.strikes;
    switch (s->reason) {
      case StrikeReason::kOk: ++m.ok; break;
      case StrikeReason::kNet: ++m.net; break;
      case StrikeReason::kLong: ++m.long_; break;
      default: ++m.other; break;
    }
    if (Informative(s->reason)) used.push_back(s);
  }
  const std::string name = std::string(ToString(spin)) + "spin";
  if (static_cast<int>(used.size()) < opt.min_strikes)
    return Error{name + ": " + std::to_string(used.size()) + " strikes with a verdict on the tilt (ok, net, long); at least " +
                 std::to_string(opt.min_strikes) + " are needed"};
  std::vector<double> z, s;
  for (const StrikeOutcome* o : used) {
    z.push_back(o->z_hp_cm);
    s.push_back(o->spin_per_s);
  }
  m.mean_z = Mean(z);
  m.mean_s = Mean(s);
  m.sd_z = std::max(0.5, Sd(z, m.mean_z));
  m.sd_s = std::max(0.01, Sd(s, m.mean_s));

  // Prior centre: the start controller, projected onto the model's terms at the inputs.
  const int n = static_cast<int>(used.size());
  Eigen::MatrixXd A(n, kTerms);
  Eigen::VectorXd f0(n);
  for (int i = 0; i < n; ++i) {
    const StrikeOutcome& o = *used[static_cast<size_t>(i)];
    const auto phi = Terms(m, o.z_hp_cm, o.spin_per_s);
    for (int k = 0; k < kTerms; ++k) A(i, k) = phi[static_cast<size_t>(k)];
    const TiltResult t = start.Evaluate(spin, o.z_hp_cm, o.spin_per_s);
    f0(i) = t.status == TiltStatus::kOk ? t.tilt_deg : o.tilt_deg;
  }
  // Ridge-stabilised: few distinct inputs leave quadratic terms undetermined.
  const Eigen::MatrixXd AtA = A.transpose() * A + 1e-6 * n * Eigen::MatrixXd::Identity(kTerms, kTerms);
  const Eigen::VectorXd beta0 = AtA.ldlt().solve(A.transpose() * f0);
  if (!beta0.allFinite()) return Error{name + ": the prior centre is singular (inputs not finite?)"};

  std::array<double, kTerms> beta{};
  for (int k = 0; k < kTerms; ++k) beta[static_cast<size_t>(k)] = beta0(k);
  double log_h = std::log(opt.prior_half_width_deg), log_sigma = std::log(opt.prior_sigma_deg);
  ceres::Problem problem;
  for (const StrikeOutcome* o : used) {
    auto* cost = new ceres::AutoDiffCostFunction<VerdictCost, 1, kTerms, 1, 1>(
        new VerdictCost{Terms(m, o->z_hp_cm, o->spin_per_s), o->tilt_deg, o->reason});
    problem.AddResidualBlock(cost, nullptr, beta.data(), &log_h, &log_sigma);
  }
  BetaPrior prior;
  for (int k = 0; k < kTerms; ++k) {
    prior.mean[static_cast<size_t>(k)] = beta0(k);
    prior.sd[static_cast<size_t>(k)] =
        k == 0 ? opt.prior_centre_sd_deg : k < 3 ? opt.prior_slope_sd_deg : opt.prior_curvature_sd_deg;
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BetaPrior, kTerms, kTerms>(new BetaPrior(prior)), nullptr,
                           beta.data());
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScalarPrior, 1, 1>(
                               new ScalarPrior{std::log(opt.prior_half_width_deg), opt.prior_log_sd}),
                           nullptr, &log_h);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScalarPrior, 1, 1>(
                               new ScalarPrior{std::log(opt.prior_sigma_deg), opt.prior_log_sd}),
                           nullptr, &log_sigma);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE) return Error{name + ": the verdict model fit failed: " + summary.message};

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{beta.data(), beta.data()}};
  if (!covariance.Compute(blocks, &problem)) return Error{name + ": the verdict model's covariance is singular"};
  double cov[kTerms * kTerms];
  covariance.GetCovarianceBlock(beta.data(), beta.data(), cov);
  m.cov = Eigen::Map<const Eigen::Matrix<double, kTerms, kTerms, Eigen::RowMajor>>(cov);
  m.beta = beta;
  m.half_width_deg = std::exp(log_h);
  m.sigma_deg = std::exp(log_sigma);
  if (!m.cov.allFinite() || !std::isfinite(m.half_width_deg) || !std::isfinite(m.sigma_deg) ||
      !std::all_of(beta.begin(), beta.end(), [](double b) { return std::isfinite(b); }))
    return Error{name + ": the verdict model fit is not finite"};
  m.fitted = true;
  return m;
}

// The practice offsets of one class: +-d on a share of the cycle (rounded down, so the cost
// bound holds), evenly spread.
std::vector<double> PracticeCycle(double d, double share, int cycle) {
  std::vector<double> out(static_cast<size_t>(cycle), 0.0);
  const int m = static_cast<int>(std::floor(share * cycle + 1e-9));
  for (int j = 0; j < m; ++j)
    out[static_cast<size_t>(std::min(cycle - 1, static_cast<int>((j + 0.5) * cycle / m)))] = j % 2 == 0 ? d : -d;
  return out;
}

}  // namespace

Status ReadStrikeOutcomes(const std::string& path, std::vector<StrikeOutcome>* strikes, StrikeLogSummary* summary) {
  auto csv = CsvReader::Open(path, {"throw", "spin", "success", "reason", "z_hp", "spin_per_s", "tilt_deg"});
  if (!csv) return csv.error();
  const int c_throw = csv->Column("throw"), c_spin = csv->Column("spin"), c_success = csv->Column("success"),
            c_reason = csv->Column("reason"), c_plan = csv->Column("plan_spin");
  const int c_in[3] = {csv->Column("z_hp"), csv->Column("spin_per_s"), csv->Column("tilt_deg")};
  const char* in_names[3] = {"z_hp", "spin_per_s", "tilt_deg"};
  StrikeLogSummary sum;
  auto where = [&](const char* column) { return path + ": line " + std::to_string(csv->line()) + ": column " + column; };
  for (;;) {
    auto more = csv->Next();
    if (!more) return more.error();
    if (!*more) break;
    ++sum.rows;
    auto id = csv->FiniteNumber(c_throw);
    if (!id) return id.error();
    StrikeReason reason;
    if (!StrikeReasonFromString(csv->Text(c_reason), &reason))
      return Error{where("reason") + ": unknown reason '" + csv->Text(c_reason) + "', expected ok, miss, net, long or wide"};
    auto success = csv->FiniteNumber(c_success);
    if (!success) return success.error();
    if (*success != 0.0 && *success != 1.0) return Error{where("success") + ": expected 1 or 0"};
    if ((*success == 1.0) != (reason == StrikeReason::kOk))
      return Error{where("success") + ": " + Fmt(*success, 0) + " disagrees with reason '" + csv->Text(c_reason) + "'"};
    double in[3];
    int given = 0;
    for (int k = 0; k < 3; ++k) {
      auto v = csv->Number(c_in[k]);
      if (!v) return v.error();
      in[k] = *v;
      if (std::isinf(in[k])) return Error{where(in_names[k]) + ": expected a finite number"};
      given += std::isfinite(in[k]);
    }
    if (given == 0) {
      ++sum.unplanned;
      continue;
    }
    if (given < 3) {
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(in[k]))
          return Error{where(in_names[k]) + ": empty while the row's other controller inputs are given"};
    }
    // The controller that chose the tilt: plan_spin when logged, the throw's class otherwise.
    const std::string& cls = c_plan >= 0 && !csv->Text(c_plan).empty() ? csv->Text(c_plan) : csv->Text(c_spin);
    SpinClass spin;
    if (!SpinClassFromString(cls, &spin))
      return Error{where(c_plan >= 0 && !csv->Text(c_plan).empty() ? "plan_spin" : "spin") + ": unknown spin '" + cls +
                   "', expected top, back or none"};
    if (spin == SpinClass::kNone) {
      ++sum.no_class;
      continue;
    }
    StrikeOutcome o;
    o.throw_id = static_cast<int>(*id);
    o.spin = spin;
    o.z_hp_cm = in[0];
    o.spin_per_s = std::abs(in[1]);
    o.tilt_deg = in[2];
    o.reason = reason;
    strikes->push_back(o);
    ++sum.used;
  }
  if (summary != nullptr) {
    summary->rows += sum.rows;
    summary->used += sum.used;
    summary->unplanned += sum.unplanned;
    summary->no_class += sum.no_class;
  }
  return Status::Ok();
}

double OutcomeModel::Centre(double z_hp_cm, double spin_per_s) const {
  const auto phi = Terms(*this, z_hp_cm, spin_per_s);
  double mu = 0;
  for (int k = 0; k < kTerms; ++k) mu += beta[static_cast<size_t>(k)] * phi[static_cast<size_t>(k)];
  return mu;
}

double OutcomeModel::CentreSd(double z_hp_cm, double spin_per_s) const {
  const auto phi = Terms(*this, z_hp_cm, spin_per_s);
  const Eigen::Map<const Eigen::Matrix<double, kTerms, 1>> p(phi.data());
  return std::sqrt(std::max(0.0, p.dot(cov * p)));
}

double OutcomeModel::PNet(double z, double s, double tilt) const {
  return Logistic((Centre(z, s) - half_width_deg - tilt) / sigma_deg);
}

double OutcomeModel::PLong(double z, double s, double tilt) const {
  return Logistic((tilt - Centre(z, s) - half_width_deg) / sigma_deg);
}

double OutcomeModel::PSuccess(double z, double s, double tilt) const {
  const double mu = Centre(z, s);
  return std::max(0.0, Logistic((tilt - mu + half_width_deg) / sigma_deg) - Logistic((tilt - mu - half_width_deg) / sigma_deg));
}

Violations StrikeLearningOptions::Validate() const {
  Violations out = sets.Validate();
  for (auto [name, v] : {std::pair{"prior_centre_sd_deg", prior_centre_sd_deg}, {"prior_slope_sd_deg", prior_slope_sd_deg},
                         {"prior_curvature_sd_deg", prior_curvature_sd_deg}, {"prior_half_width_deg", prior_half_width_deg},
                         {"prior_sigma_deg", prior_sigma_deg}, {"prior_log_sd", prior_log_sd}})
    if (!(v > 0.0 && std::isfinite(v))) out.push_back(std::string(name) + ": expected a finite value > 0");
  if (min_strikes < 3) out.push_back("--min-strikes: expected >= 3");
  if (max_targets_per_class < 10) out.push_back("max_targets_per_class: expected >= 10");
  if (max_iterations < 1) out.push_back("max_iterations: expected >= 1");
  if (!(explore_budget >= 0.0 && explore_budget <= 1.0)) out.push_back("--explore-budget: expected a share in [0, 1]");
  if (!(explore_share_max >= 0.0 && explore_share_max <= 1.0)) out.push_back("--explore-share: expected a share in [0, 1]");
  if (!(explore_sd_factor > 0.0)) out.push_back("explore_sd_factor: expected > 0");
  if (!(explore_min_deg > 0.0 && explore_max_deg >= explore_min_deg && explore_max_deg <= 45.0))
    out.push_back("explore_min_deg/explore_max_deg: expected 0 < min <= max <= 45");
  if (practice_cycle < 2 || practice_cycle > 1000) out.push_back("practice_cycle: expected 2..1000");
  return out;
}

Result<StrikeLearningSummary> TuneFromStrikes(const FuzzyParams& start, const std::vector<StrikeOutcome>& strikes,
                                              const RobotParams& robot, const StrikeLearningOptions& opt) {
  if (Violations v = opt.Validate(); !v.empty()) return ViolationError("strike learning options", v);
  auto start_ctl = TiltController::Create(start);
  if (!start_ctl) return Error{"start fuzzy sets: " + start_ctl.error().message};
  StrikeLearningSummary sum;
  sum.start = start;
  std::vector<TiltTarget> targets;
  std::string not_learned;
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    ClassLearning& L = c == SpinClass::kTop ? sum.top : sum.back;
    std::vector<const StrikeOutcome*> mine;
    for (const StrikeOutcome& s : strikes)
      if (s.spin == c) mine.push_back(&s);
    L.logged = static_cast<int>(mine.size());
    for (const StrikeOutcome* s : mine) L.logged_ok += s->reason == StrikeReason::kOk;
    if (mine.empty()) {
      not_learned += std::string(not_learned.empty() ? "" : "; ") + ToString(c) + "spin: no strikes";
      continue;
    }
    auto model = FitOutcomeModel(mine, c, *start_ctl, opt);
    if (!model) {
      not_learned += (not_learned.empty() ? "" : "; ") + model.error().message;
      continue;
    }
    L.model = *model;
    L.learned = true;
    const size_t stride = (mine.size() + static_cast<size_t>(opt.max_targets_per_class) - 1) /
                          static_cast<size_t>(opt.max_targets_per_class);
    for (size_t i = 0; i < mine.size(); i += stride) {
      const StrikeOutcome* s = mine[i];
      const double mu = std::clamp(L.model.Centre(s->z_hp_cm, s->spin_per_s), robot.tilt_min_deg, robot.tilt_max_deg);
      targets.push_back({c, s->z_hp_cm, s->spin_per_s, mu, L.model.half_width_deg});
    }
  }
  if (!sum.top.learned && !sum.back.learned) return Error{"nothing to learn from: " + not_learned};

  auto tuned = FitFuzzySets(start, targets, robot, opt.sets, &sum.fit);
  if (!tuned) return tuned.error();
  sum.tuned = *tuned;
  auto tuned_ctl = TiltController::Create(sum.tuned);
  if (!tuned_ctl) return Error{"tuned sets are invalid: " + tuned_ctl.error().message};

  // Expected success at the logged inputs and the practice plan.
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    ClassLearning& L = c == SpinClass::kTop ? sum.top : sum.back;
    if (!L.learned) continue;
    const OutcomeModel& m = L.model;
    int n = 0;
    double sd2 = 0, gap = 0;
    std::vector<std::array<double, 2>> inputs;
    for (const StrikeOutcome& s : strikes) {
      if (s.spin != c) continue;
      const double mu = m.Centre(s.z_hp_cm, s.spin_per_s);
      const TiltResult t0 = start_ctl->Evaluate(c, s.z_hp_cm, s.spin_per_s);
      const TiltResult t1 = tuned_ctl->Evaluate(c, s.z_hp_cm, s.spin_per_s);
      L.expected_start += t0.status == TiltStatus::kOk ? m.PSuccess(s.z_hp_cm, s.spin_per_s, t0.tilt_deg) : 0.0;
      L.expected_tuned += t1.status == TiltStatus::kOk ? m.PSuccess(s.z_hp_cm, s.spin_per_s, t1.tilt_deg) : 0.0;
      L.expected_best += m.PSuccess(s.z_hp_cm, s.spin_per_s, mu);
      if (t1.status == TiltStatus::kOk) gap += std::abs(t1.tilt_deg - mu);
      const double sd = m.CentreSd(s.z_hp_cm, s.spin_per_s);
      sd2 += sd * sd;
      inputs.push_back({s.z_hp_cm, s.spin_per_s});
      ++n;
    }
    L.expected_start /= n;
    L.expected_tuned /= n;
    L.expected_best /= n;
    L.tuned_vs_centre_deg = gap / n;
    L.centre_sd_deg = std::sqrt(sd2 / n);
    // Explore at the edges of the window (the verdicts that locate it), further when mu is
    // unsure; on a share that the budget of expected lost returns allows, and less where mu
    // is sure.
    const double h = m.half_width_deg;
    L.explore_deg = std::clamp(std::max(h, opt.explore_sd_factor * L.centre_sd_deg), opt.explore_min_deg, opt.explore_max_deg);
    double loss = 0;
    for (const auto& x : inputs) {
      const double mu = m.Centre(x[0], x[1]);
      loss += m.PSuccess(x[0], x[1], mu) -
              0.5 * (m.PSuccess(x[0], x[1], mu + L.explore_deg) + m.PSuccess(x[0], x[1], mu - L.explore_deg));
    }
    loss /= n;
    double share = std::min(opt.explore_share_max, opt.explore_sd_factor * L.centre_sd_deg / h);
    if (loss > 1e-9) share = std::min(share, opt.explore_budget / loss);
    L.explore_share = std::max(0.0, share);
    std::vector<double> cycle = PracticeCycle(L.explore_deg, L.explore_share, opt.practice_cycle);
    int explored = 0;
    for (double o : cycle) explored += o != 0.0;
    L.explore_share = static_cast<double>(explored) / opt.practice_cycle;
    L.explore_cost = L.explore_share * std::max(0.0, loss);
    (c == SpinClass::kTop ? sum.practice.top_offsets_deg : sum.practice.back_offsets_deg) =
        explored > 0 ? cycle : std::vector<double>{};
  }
  return sum;
}

std::string StrikeLearningSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "learned from";
  for (const auto& [name, L] : {std::pair{"top", &top}, {"back", &back}}) {
    ss << (name == std::string("top") ? " " : "; ") << name << " " << L->logged << " strikes (" << L->logged_ok << " ok)";
    if (!L->learned) {
      ss << ", sets kept";
      continue;
    }
    ss << ", window half width " << Fmt(L->model.half_width_deg, 1) << " deg, expected success " << Pct(L->expected_start)
       << " -> " << Pct(L->expected_tuned) << ", next round explores " << Pct(L->explore_share) << " at +-"
       << Fmt(L->explore_deg, 1) << " deg";
  }
  return ss.str();
}

std::string StrikeLearningSummary::FullReport() const {
  std::ostringstream ss;
  ss << "| spin | strikes | ok / net / long / miss+wide | window half width h (deg) | verdict noise sigma (deg) | "
        "sd of the centre (deg, rms) | expected success: start sets | tuned sets | at the centre | "
        "tuned - centre (deg) | next round: explored share | offset (deg) | expected cost |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, L] : {std::pair{"top", &top}, {"back", &back}}) {
    const OutcomeModel& m = L->model;
    if (!L->learned) {
      ss << "| " << name << " | " << L->logged << " | not learned (too few strikes with a verdict on the tilt); sets kept "
         << "| | | | | | | | | | |\n";
      continue;
    }
    ss << "| " << name << " | " << m.strikes << " | " << m.ok << " / " << m.net << " / " << m.long_ << " / " << m.other
       << " | " << Fmt(m.half_width_deg, 2) << " | " << Fmt(m.sigma_deg, 2) << " | " << Fmt(L->centre_sd_deg, 2) << " | "
       << Pct(L->expected_start) << " | " << Pct(L->expected_tuned) << " | " << Pct(L->expected_best) << " | "
       << Fmt(L->tuned_vs_centre_deg, 2) << " | " << Pct(L->explore_share) << " | +-" << Fmt(L->explore_deg, 1) << " | "
       << Pct(L->explore_cost) << " |\n";
  }
  ss << "\nSet fit (Ceres): " << fit.solver_report << "\n";
  return ss.str();
}

}  // namespace spinstrike
