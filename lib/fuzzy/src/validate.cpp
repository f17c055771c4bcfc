// FuzzyParams::Validate: the invariants TiltController relies on (see fuzzy.hpp).
#include <cmath>
#include <cstdio>

#include "spinstrike/fuzzy.hpp"

namespace spinstrike {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Checks one variable. `input`: shoulders at both ends. `allow_descending`: labels may
// run against the universe.
void CheckVariable(const FuzzyVariable& var, const std::string& key,
                   const std::array<const char*, kFuzzySets>& labels, bool input, bool allow_descending,
                   std::vector<std::string>& out) {
  const size_t before = out.size();
  if (!std::isfinite(var.min) || !std::isfinite(var.max)) {
    out.push_back(key + ".range: expected finite numbers");
    return;
  }
  if (!(var.min < var.max)) out.push_back(key + ".range: expected min < max, got [" + Num(var.min) + ", " + Num(var.max) + "]");
  for (size_t i = 0; i < var.sets.size(); ++i) {
    const MembershipSet& s = var.sets[i];
    const std::string k = key + ".sets." + labels[i];
    if (!std::isfinite(s.a) || !std::isfinite(s.b) || !std::isfinite(s.c) || !std::isfinite(s.d)) {
      out.push_back(k + ": expected finite numbers");
      continue;
    }
    if (!(s.a <= s.b && s.b <= s.c && s.c <= s.d))
      out.push_back(k + ": break points must satisfy a <= b <= c <= d, got [" + Num(s.a) + ", " + Num(s.b) + ", " +
                    Num(s.c) + ", " + Num(s.d) + "]");
    else if (!(s.a < s.d))
      out.push_back(k + ": empty support (a == d)");
    if (s.a < var.min || s.d > var.max)
      out.push_back(k + ": must lie inside the universe [" + Num(var.min) + ", " + Num(var.max) + "]");
  }
  if (out.size() != before) return;  // ordering checks need sane sets

  const auto& S = var.sets;
  constexpr size_t kLast = kFuzzySets - 1;
  // Monotone order: every break point moves the same way from S to B.
  bool ascending = true, descending = true;
  for (size_t i = 0; i + 1 < S.size(); ++i) {
    const MembershipSet &p = S[i], &q = S[i + 1];
    ascending = ascending && p.a <= q.a && p.b <= q.b && p.c <= q.c && p.d <= q.d && p.Centre() < q.Centre();
    descending = descending && p.a >= q.a && p.b >= q.b && p.c >= q.c && p.d >= q.d && p.Centre() > q.Centre();
  }
  if (!allow_descending) descending = false;
  if (!ascending && !descending) {
    out.push_back(key + ".sets: must be ordered along the universe " + labels[0] + " < ... < " + labels[kLast] +
                  (allow_descending ? " or " + std::string(labels[0]) + " > ... > " + labels[kLast] : std::string()) +
                  " (every break point monotone, core centres strictly)");
    return;
  }
  const MembershipSet& lowest = ascending ? S[0] : S[kLast];
  const MembershipSet& highest = ascending ? S[kLast] : S[0];
  const char* lowest_label = ascending ? labels[0] : labels[kLast];
  const char* highest_label = ascending ? labels[kLast] : labels[0];
  if (input && !(lowest.a == var.min && lowest.b == var.min))
    out.push_back(key + ".sets." + lowest_label + ": the set at the low end must be a shoulder (a == b == range min)");
  if (input && !(highest.c == var.max && highest.d == var.max))
    out.push_back(key + ".sets." + highest_label + ": the set at the high end must be a shoulder (c == d == range max)");
  if (!input && !(lowest.a == var.min && highest.d == var.max))
    out.push_back(key + ".sets: must cover the range exactly (" + lowest_label + ".a == range min, " + highest_label +
                  ".d == range max)");
  // Coverage: neighbours overlap, so some set is positive everywhere in between.
  for (size_t i = 0; i + 1 < S.size(); ++i) {
    const MembershipSet& lo = ascending ? S[i] : S[i + 1];
    const MembershipSet& hi = ascending ? S[i + 1] : S[i];
    if (!(hi.a < lo.d))
      out.push_back(key + ".sets: " + labels[i] + " and " + labels[i + 1] +
                    " do not overlap (a gap where no set is positive)");
  }
}

void CheckRules(const RuleTable& rules, const std::string& key, std::vector<std::string>& out) {
  for (size_t i = 0; i < rules.size(); ++i)
    for (size_t j = 0; j < rules[i].size(); ++j)
      if (rules[i][j] < 0 || rules[i][j] >= kFuzzySets)
        out.push_back(key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]: output set index out of range");
}

}  // namespace

Violations FuzzyParams::Validate() const {
  const FuzzyParams& params = *this;
  std::vector<std::string> out;
  CheckVariable(params.z_hp_cm, "z_hp_cm", kZLabels, true, false, out);
  for (const auto& [ctl, name] : {std::pair{&params.top, "topspin"}, std::pair{&params.back, "backspin"}}) {
    const std::string key(name);
    CheckVariable(ctl->spin_per_s, key + ".spin_per_s", kSpinLabels, true, true, out);
    if (ctl->spin_per_s.min < 0.0) out.push_back(key + ".spin_per_s.range: s = |a_z/v_y| cannot be negative");
    CheckVariable(ctl->tilt_deg, key + ".tilt_deg", OutputLabels(name[0] == 't' ? SpinClass::kTop : SpinClass::kBack),
                  false, true, out);
  }
  CheckRules(params.top.rules, "topspin.rules", out);
  CheckRules(params.back.rules, "backspin.rules", out);
  return out;
}

}  // namespace spinstrike
