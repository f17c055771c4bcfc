// Runtime part of spinstrike_fuzzy: membership, Mamdani inference and the exact centroid.
#include <algorithm>
#include <cmath>
#include <limits>

#include "spinstrike/fuzzy.hpp"

namespace spinstrike {
namespace {

// A straight line v(y) = offset + slope * y.
struct Line {
  double offset = 0.0, slope = 0.0;
  double At(double y) const noexcept { return offset + slope * y; }
};

// The linear piece of min(strength, set(y)) that holds around y = m (m must not be a
// break point of that function; callers pass interval midpoints).
Line ClippedPiece(const MembershipSet& set, double strength, double m) noexcept {
  if (m <= set.a || m >= set.d) return {};
  if (m < set.b) {
    const double clip = set.a + strength * (set.b - set.a);
    if (m >= clip) return {strength, 0.0};
    const double k = 1.0 / (set.b - set.a);
    return {-set.a * k, k};
  }
  if (m <= set.c) return {strength, 0.0};
  const double clip = set.d - strength * (set.d - set.c);
  if (m <= clip) return {strength, 0.0};
  const double k = -1.0 / (set.d - set.c);
  return {-set.d * k, k};
}

// Sorts a small array in place (insertion sort: no allocation, fast for n <= 32).
template <size_t N>
void SortPrefix(std::array<double, N>& v, int n) noexcept {
  for (int i = 1; i < n; ++i) {
    const double x = v[static_cast<size_t>(i)];
    int j = i - 1;
    while (j >= 0 && v[static_cast<size_t>(j)] > x) {
      v[static_cast<size_t>(j + 1)] = v[static_cast<size_t>(j)];
      --j;
    }
    v[static_cast<size_t>(j + 1)] = x;
  }
}

// Adds the exact integrals of mu and y*mu over [y0, y1] where mu is linear (m0 -> m1).
inline void AddPiece(double y0, double y1, double m0, double m1, double& area, double& moment) noexcept {
  const double h = y1 - y0;
  area += 0.5 * h * (m0 + m1);
  moment += h * (y0 * (2.0 * m0 + m1) + y1 * (m0 + 2.0 * m1)) / 6.0;
}

}  // namespace


const std::array<const char*, kFuzzySets>& OutputLabels(SpinClass spin) noexcept {
  return spin == SpinClass::kTop ? kTopLabels : kBackLabels;
}

const char* ToString(TiltStatus status) noexcept {
  switch (status) {
    case TiltStatus::kOk:
      return "ok";
    case TiltStatus::kNonFiniteInput:
      return "non-finite input";
    case TiltStatus::kNoRuleFired:
      return "no rule fired";
  }
  return "unknown";
}

double MembershipSet::Membership(double x) const noexcept {
  if (x < a || x > d) return 0.0;
  if (x < b) return (x - a) / (b - a);
  if (x <= c) return 1.0;
  if (x < d) return (d - x) / (d - c);
  return c == d ? 1.0 : 0.0;  // x == d: 1 only for a vertical right edge (a right shoulder)
}

RuleTable PaperRuleTable(SpinClass spin) noexcept {
  // Indices into S, MS, M, MB, B. Table 1 (topspin) and Table 2 (backspin) as printed.
  constexpr int S = 0, MS = 1, M = 2, MB = 3, B = 4;
  if (spin == SpinClass::kTop) {
    return {{{S, S, MS, MS, M},      // Z_L
             {S, MS, MS, M, MB},     // Z_ML
             {MS, M, M, M, MB},      // Z_M
             {M, M, M, MB, MB},      // Z_MH
             {M, MB, MB, MB, B}}};   // Z_H
  }
  return {{{B, MB, MB, MB, M},       // Z_L
           {MB, MB, M, M, M},        // Z_ML
           {MB, MB, M, M, MS},       // Z_M
           {MB, M, M, MS, S},        // Z_MH
           {M, MS, MS, S, S}}};      // Z_H
}

double AggregateMembership(const FuzzyVariable& output, const std::array<double, kFuzzySets>& strength,
                           double y) noexcept {
  double mu = 0.0;
  for (int k = 0; k < kFuzzySets; ++k) {
    const auto i = static_cast<size_t>(k);
    if (strength[i] > 0.0) mu = std::max(mu, std::min(strength[i], output.sets[i].Membership(y)));
  }
  return mu;
}

double ExactCentroid(const FuzzyVariable& output, const std::array<double, kFuzzySets>& strength) noexcept {
  // Break points of every clipped set: feet, clip points; plus the universe ends.
  std::array<double, 2 + 4 * kFuzzySets> cuts{};
  std::array<int, kFuzzySets> active{};
  int n_active = 0, n = 0;
  cuts[static_cast<size_t>(n++)] = output.min;
  cuts[static_cast<size_t>(n++)] = output.max;
  for (int k = 0; k < kFuzzySets; ++k) {
    const double s = strength[static_cast<size_t>(k)];
    if (!(s > 0.0)) continue;
    const MembershipSet& t = output.sets[static_cast<size_t>(k)];
    active[static_cast<size_t>(n_active++)] = k;
    const double pts[4] = {t.a, t.a + s * (t.b - t.a), t.d - s * (t.d - t.c), t.d};
    for (double p : pts)
      if (p > output.min && p < output.max) cuts[static_cast<size_t>(n++)] = p;
  }
  if (n_active == 0) return std::numeric_limits<double>::quiet_NaN();
  SortPrefix(cuts, n);

  double area = 0.0, moment = 0.0;
  for (int c = 0; c + 1 < n; ++c) {
    const double p = cuts[static_cast<size_t>(c)], q = cuts[static_cast<size_t>(c + 1)];
    if (!(q > p)) continue;
    const double mid = 0.5 * (p + q);
    // On [p, q] every clipped set is one line; the aggregate is their upper envelope,
    // linear between the points where two lines cross.
    std::array<Line, kFuzzySets> lines{};
    int n_live = 0;  // lines not identically zero on [p, q]
    for (int i = 0; i < n_active; ++i) {
      const auto k = static_cast<size_t>(active[static_cast<size_t>(i)]);
      const Line line = ClippedPiece(output.sets[k], strength[k], mid);
      if (line.offset != 0.0 || line.slope != 0.0) lines[static_cast<size_t>(n_live++)] = line;
    }
    if (n_live == 0) continue;
    if (n_live == 1) {
      AddPiece(p, q, lines[0].At(p), lines[0].At(q), area, moment);
      continue;
    }
    const int n_lines = n_live;
    std::array<double, 2 + kFuzzySets * (kFuzzySets - 1) / 2> sub{};
    int m = 0;
    sub[static_cast<size_t>(m++)] = p;
    for (int i = 0; i < n_lines; ++i) {
      for (int j = i + 1; j < n_lines; ++j) {
        const Line& li = lines[static_cast<size_t>(i)];
        const Line& lj = lines[static_cast<size_t>(j)];
        const double dp = li.At(p) - lj.At(p), dq = li.At(q) - lj.At(q);
        if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
          const double y = p + (q - p) * dp / (dp - dq);
          if (y > p && y < q) sub[static_cast<size_t>(m++)] = y;
        }
      }
    }
    sub[static_cast<size_t>(m++)] = q;
    SortPrefix(sub, m);
    auto envelope = [&](double y) {
      double v = 0.0;
      for (int i = 0; i < n_lines; ++i) v = std::max(v, lines[static_cast<size_t>(i)].At(y));
      return v;
    };
    double y0 = sub[0], m0 = envelope(y0);
    for (int s = 1; s < m; ++s) {
      const double y1 = sub[static_cast<size_t>(s)], m1 = envelope(y1);
      AddPiece(y0, y1, m0, m1, area, moment);
      y0 = y1;
      m0 = m1;
    }
  }
  if (!(area > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return moment / area;
}

Result<TiltController> TiltController::Create(const FuzzyParams& params) {
  const auto problems = params.Validate();
  if (!problems.empty()) {
    std::string msg = "invalid fuzzy parameters: ";
    for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
    return Error{msg};
  }
  return TiltController(params);
}

TiltResult TiltController::Evaluate(SpinClass spin, double z_hp_cm, double spin_per_s) const noexcept {
  TiltResult r;
  if (!std::isfinite(z_hp_cm) || !std::isfinite(spin_per_s)) {
    r.status = TiltStatus::kNonFiniteInput;
    return r;
  }
  const double s_abs = std::fabs(spin_per_s);
  const double z = params_.z_hp_cm.Clamp(z_hp_cm);
  const SpinController& ctl = params_.For(spin);
  const double s = ctl.spin_per_s.Clamp(s_abs);
  r.z_clamped = z != z_hp_cm;
  r.spin_clamped = s != s_abs;
  std::array<double, kFuzzySets> mu_z{}, mu_s{};
  for (size_t i = 0; i < static_cast<size_t>(kFuzzySets); ++i) {
    mu_z[i] = params_.z_hp_cm.sets[i].Membership(z);
    mu_s[i] = ctl.spin_per_s.sets[i].Membership(s);
  }
  for (size_t i = 0; i < static_cast<size_t>(kFuzzySets); ++i) {
    if (mu_z[i] <= 0.0) continue;
    for (size_t j = 0; j < static_cast<size_t>(kFuzzySets); ++j) {
      const double w = std::min(mu_z[i], mu_s[j]);
      auto& slot = r.strength[static_cast<size_t>(ctl.rules[i][j])];
      slot = std::max(slot, w);
    }
  }
  const double tilt = ExactCentroid(ctl.tilt_deg, r.strength);
  if (!std::isfinite(tilt)) {
    r.status = TiltStatus::kNoRuleFired;
    return r;
  }
  r.tilt_deg = tilt;
  return r;
}

}  // namespace spinstrike
