// Internal to spinstrike_features: RK4 of the drag model on 8 trajectories at once (the
// fit's base trajectory and its finite-difference perturbations), structure of arrays.
// Every lane does exactly the IEEE operations of features.cpp's scalar Rk4 (no FMA
// contraction, same order), so the SSE2 and AVX2 builds give the same bits.
#pragma once

#include <cstring>

namespace spinstrike {
namespace detail {

inline constexpr int kLanes = 8;

struct Lanes {
  alignas(64) double p[3][kLanes], v[3][kLanes], a[3][kLanes];  // position, velocity, extra acceleration
};

// `steps` RK4 steps of length h (s) of dp = v, dv = -k |v| v + a |v| inv_ref - g e_z.
void Rk4Lanes(double k, double g, double inv_ref, double h, int steps, Lanes& s) noexcept;
#if defined(__x86_64__) && defined(__GNUC__)
void Rk4LanesAvx2(double k, double g, double inv_ref, double h, int steps, Lanes& s) noexcept;  // rk4_lanes_avx2.cpp
#endif

// The body, for a GCC vector type V of W doubles and a lane-wise sqrt.
template <class V, class Sqrt>
inline void Rk4LanesImpl(double k, double g, double inv_ref, double h, int steps, Lanes& s) noexcept {
  constexpr int W = sizeof(V) / sizeof(double), B = kLanes / W;
  V p[3][B], v[3][B], a[3][B];
  std::memcpy(p, s.p, sizeof p);
  std::memcpy(v, s.v, sizeof v);
  std::memcpy(a, s.a, sizeof a);
  const double hh = 0.5 * h, h6 = h / 6.0;
  auto acc = [&](const V (&u)[3][B], V (&r)[3][B]) {
    for (int b = 0; b < B; ++b) {
      const V speed = Sqrt()(u[0][b] * u[0][b] + u[1][b] * u[1][b] + u[2][b] * u[2][b]);
      const V drag = -k * speed, scale = speed * inv_ref;
      r[0][b] = drag * u[0][b] + scale * a[0][b];
      r[1][b] = drag * u[1][b] + scale * a[1][b];
      r[2][b] = drag * u[2][b] + scale * a[2][b] - g;
    }
  };
  V a1[3][B], a2[3][B], a3[3][B], a4[3][B], v2[3][B], v3[3][B], v4[3][B];
  for (int st = 0; st < steps; ++st) {
    acc(v, a1);
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < B; ++b) v2[c][b] = v[c][b] + hh * a1[c][b];
    acc(v2, a2);
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < B; ++b) v3[c][b] = v[c][b] + hh * a2[c][b];
    acc(v3, a3);
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < B; ++b) v4[c][b] = v[c][b] + h * a3[c][b];
    acc(v4, a4);
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < B; ++b) {
        p[c][b] += h6 * (v[c][b] + 2.0 * v2[c][b] + 2.0 * v3[c][b] + v4[c][b]);
        v[c][b] += h6 * (a1[c][b] + 2.0 * a2[c][b] + 2.0 * a3[c][b] + a4[c][b]);
      }
  }
  std::memcpy(s.p, p, sizeof p);
  std::memcpy(s.v, v, sizeof v);
}

}  // namespace detail
}  // namespace spinstrike
