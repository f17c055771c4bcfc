// The AVX2 build of Rk4Lanes (this file only is compiled with -mavx2, without -mfma);
// features.cpp calls it when the CPU has AVX2.
#include "rk4_lanes.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

namespace spinstrike {
namespace detail {
namespace {
typedef double V4 __attribute__((vector_size(32)));
struct Sqrt4 {
  V4 operator()(V4 x) const { return reinterpret_cast<V4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x))); }
};
}  // namespace

void Rk4LanesAvx2(double k, double g, double inv_ref, double h, int steps, Lanes& s) noexcept {
  Rk4LanesImpl<V4, Sqrt4>(k, g, inv_ref, h, steps, s);
}

}  // namespace detail
}  // namespace spinstrike
#endif
