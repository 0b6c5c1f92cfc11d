// AVX kernels: four doubles per call. This file alone is compiled with -mavx
// (and holds no inline C++ library code that could reach a function shared
// with the rest of the program).
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"
#include "loops.hpp"

namespace hsim::vecmath::detail {
namespace {

struct Avx {
  static constexpr std::size_t kWidth = 4;
  static void atan2(const double* y, const double* x, double* out) noexcept {
    _mm256_storeu_pd(out, Sleef_cinz_atan2d4_u10avx(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
  }
  static void sincos(const double* x, double* s, double* c) noexcept {
    const Sleef___m256d_2 r = Sleef_cinz_sincosd4_u10avx(_mm256_loadu_pd(x));
    _mm256_storeu_pd(s, r.x);
    _mm256_storeu_pd(c, r.y);
  }
};

}  // namespace

void atan2_avx(const double* y, const double* x, double* out, std::size_t n) noexcept { atan2_loop<Avx>(y, x, out, n); }
void sincos_avx(const double* x, double* s, double* c, std::size_t n) noexcept { sincos_loop<Avx>(x, s, c, n); }

}  // namespace hsim::vecmath::detail
#endif
