#include <cmath>

#include "spinstrike/sim.hpp"

namespace spinstrike {

Rng::Rng(std::uint64_t seed) : engine_(seed) {}

std::uint64_t Rng::Bits() { return engine_(); }

double Rng::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = Uniform();
  while (u1 <= 0.0) u1 = Uniform();
  const double u2 = Uniform();
  const double rad = std::sqrt(-2.0 * std::log(u1));
  spare_ = rad * std::sin(2.0 * kPi * u2);
  has_spare_ = true;
  return rad * std::cos(2.0 * kPi * u2);
}

double Rng::Normal(double mean, double sd) { return mean + sd * Normal(); }

int Rng::Index(int n) { return n <= 1 ? 0 : static_cast<int>(Uniform() * n) % n; }

double Distribution::Sample(Rng& rng) const {
  switch (kind) {
    case Kind::kConstant: return value;
    case Kind::kUniform: return rng.Uniform(min, max);
    case Kind::kNormal:
      for (int i = 0; i < 1000; ++i) {
        const double v = rng.Normal(value, sd);
        if (v >= min && v <= max) return v;
      }
      return std::fmin(std::fmax(value, min), max);  // bounds far in the tail: validated against
    case Kind::kChoice: return values[static_cast<size_t>(rng.Index(static_cast<int>(values.size())))];
  }
  return value;
}

double Distribution::Lowest() const {
  switch (kind) {
    case Kind::kConstant: return value;
    case Kind::kUniform: return min;
    case Kind::kNormal: return min > -1e299 ? min : value - 6.0 * sd;
    case Kind::kChoice: {
      double lo = 1e300;
      for (double v : values) lo = std::fmin(lo, v);
      return lo;
    }
  }
  return value;
}

double Distribution::Highest() const {
  switch (kind) {
    case Kind::kConstant: return value;
    case Kind::kUniform: return max;
    case Kind::kNormal: return max < 1e299 ? max : value + 6.0 * sd;
    case Kind::kChoice: {
      double hi = -1e300;
      for (double v : values) hi = std::fmax(hi, v);
      return hi;
    }
  }
  return value;
}

Distribution Distribution::Constant(double v) {
  Distribution d;
  d.value = v;
  return d;
}

}  // namespace spinstrike
