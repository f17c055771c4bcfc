// Random VALID fuzzy parameters for the exporter's property tests, and the inputs worth
// probing them at. Deterministic for a seed; every returned FuzzyParams passes
// FuzzyParams::Validate (candidates it rejects are redrawn).
//
// Shapes covered: random universes; five ordered sets whose break points come from
// uneven (Dirichlet) gaps, so some sets are a few hundredths of the universe wide; cores
// that collapse to a point (triangles); ramps from 1e-3 of their room to all of it
// (near-vertical edges, near-degenerate triangles, asymmetric shoulders); output end sets
// that are shoulders or ramps; label order ascending or descending; the paper's rule
// tables or random ones.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "spinstrike/fuzzy.hpp"

namespace spinstrike::test {

class RandomFuzzyParams {
 public:
  explicit RandomFuzzyParams(std::uint64_t seed) : rng_(seed) {}

  FuzzyParams Next() {
    for (;;) {
      FuzzyParams p;
      p.z_hp_cm = Variable(Uniform(0.0, 20.0), Uniform(5.0, 50.0), /*input=*/true, /*descending=*/false);
      for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
        SpinController& c = p.For(spin);
        c.spin_per_s = Variable(Uniform(0.0, 0.3), Uniform(0.2, 1.5), true, Uniform(0.0, 1.0) < 0.5);
        c.tilt_deg = Variable(Uniform(-45.0, 10.0), Uniform(3.0, 60.0), false, Uniform(0.0, 1.0) < 0.5);
        const bool paper = Uniform(0.0, 1.0) < 0.5;
        for (int i = 0; i < kFuzzySets; ++i)
          for (int j = 0; j < kFuzzySets; ++j)
            c.rules[static_cast<size_t>(i)][static_cast<size_t>(j)] =
                paper ? PaperRuleTable(spin)[static_cast<size_t>(i)][static_cast<size_t>(j)]
                      : std::uniform_int_distribution<int>(0, kFuzzySets - 1)(rng_);
      }
      if (p.Validate().empty() && InputRampsWiderThan(p, 1e-5)) return p;
    }
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  // A fraction of the room an edge may take: mostly moderate, often steep, sometimes all.
  double RampFraction() {
    const double r = Uniform(0.0, 1.0);
    if (r < 0.3) return std::exp(Uniform(std::log(1e-3), std::log(0.05)));
    if (r < 0.8) return Uniform(0.05, 1.0);
    return 1.0;
  }

  // Five sets in universe order on [lo, lo + width], then reversed if descending.
  FuzzyVariable Variable(double lo, double width, bool input, bool descending) {
    FuzzyVariable v;
    v.min = lo;
    v.max = lo + width;
    // Ten core end points from Dirichlet(alpha) gaps: alpha < 1 makes some gaps tiny.
    const double alpha = std::array<double, 3>{0.3, 1.0, 3.0}[std::uniform_int_distribution<int>(0, 2)(rng_)];
    std::gamma_distribution<double> gamma(alpha, 1.0);
    std::array<double, 11> g{};
    double sum = 0.0;
    for (double& x : g) sum += (x = gamma(rng_) + 1e-12);
    std::array<double, 10> q{};
    double acc = 0.0;
    for (size_t k = 0; k < q.size(); ++k) q[k] = std::min(v.max, v.min + width * ((acc += g[k]) / sum));
    std::array<MembershipSet, kFuzzySets> u{};
    for (size_t i = 0; i < u.size(); ++i) {
      u[i].b = q[2 * i];
      u[i].c = Uniform(0.0, 1.0) < 0.35 ? q[2 * i] : q[2 * i + 1];  // triangle or trapezoid
    }
    if (input || Uniform(0.0, 1.0) < 0.5) u[0].b = v.min;  // shoulder at the low end
    if (input || Uniform(0.0, 1.0) < 0.5) u[4].c = v.max;  // shoulder at the high end
    u[0].c = std::max(u[0].c, u[0].b);
    u[4].b = std::min(u[4].b, u[4].c);
    u[0].a = v.min;
    u[4].d = v.max;
    // Neighbours overlap around a point m between their cores; each edge reaches a random
    // fraction of the way from m to the far side of the neighbour's core.
    for (size_t i = 0; i + 1 < u.size(); ++i) {
      const double m = u[i].c + Uniform(0.0, 1.0) * (u[i + 1].b - u[i].c);
      u[i].d = m + RampFraction() * (u[i + 1].c - m);
      u[i + 1].a = m - RampFraction() * (m - u[i].b);
    }
    for (size_t i = 0; i < u.size(); ++i) v.sets[descending ? u.size() - 1 - i : i] = u[i];
    return v;
  }

  // fuzzylite compares with a tolerance of 1e-6 (fl::fuzzylite::macheps): near an input
  // ramp narrower than about ten times that it evaluates a different function. Such sets
  // are valid but out of the peer's reach, so the generator leaves them out
  // (docs/fuzzy.md).
  static bool InputRampsWiderThan(const FuzzyParams& p, double width) {
    auto ok = [width](const FuzzyVariable& v) {
      for (const MembershipSet& s : v.sets)
        if ((s.b > s.a && s.b - s.a < width) || (s.d > s.c && s.d - s.c < width)) return false;
      return true;
    };
    return ok(p.z_hp_cm) && ok(p.top.spin_per_s) && ok(p.back.spin_per_s);
  }

  std::mt19937_64 rng_;
};

// Inputs worth probing one variable at: every break point, the middle between each two
// neighbouring ones, and a point outside each end of the universe (skipped below 0 when
// `non_negative`).
inline std::vector<double> ProbeInputs(const FuzzyVariable& v, bool non_negative) {
  std::vector<double> x = {v.min, v.max};
  for (const MembershipSet& s : v.sets) x.insert(x.end(), {s.a, s.b, s.c, s.d});
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  const size_t n = x.size();
  for (size_t i = 0; i + 1 < n; ++i) x.push_back(0.5 * (x[i] + x[i + 1]));
  const double outside = 0.1 * (v.max - v.min);
  if (!non_negative || v.min - outside >= 0.0) x.push_back(v.min - outside);
  x.push_back(v.max + outside);
  return x;
}

}  // namespace spinstrike::test
