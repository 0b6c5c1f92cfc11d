// AVX-512 kernels: eight doubles per call; a remainder of four or fewer goes
// to the AVX kernels (the same bits in a shorter vector). Compiled alone with
// -mavx512f, like avx.cpp.
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"
#include "loops.hpp"

namespace hsim::vecmath::detail {
namespace {

struct Avx512 {
  static constexpr std::size_t kWidth = 8;
  static void atan2(const double* y, const double* x, double* out) noexcept {
    _mm512_storeu_pd(out, Sleef_cinz_atan2d8_u10avx512fnofma(_mm512_loadu_pd(y), _mm512_loadu_pd(x)));
  }
  static void sincos(const double* x, double* s, double* c) noexcept {
    const Sleef___m512d_2 r = Sleef_cinz_sincosd8_u10avx512fnofma(_mm512_loadu_pd(x));
    _mm512_storeu_pd(s, r.x);
    _mm512_storeu_pd(c, r.y);
  }
};

// Values the eight-wide loop takes; a short remainder is left to AVX.
std::size_t wide_part(std::size_t n) noexcept { return n % 8 <= 4 ? n - n % 8 : n; }

}  // namespace

void atan2_avx512(const double* y, const double* x, double* out, std::size_t n) noexcept {
  const std::size_t m = wide_part(n);
  atan2_loop<Avx512>(y, x, out, m);
  atan2_avx(y + m, x + m, out + m, n - m);
}

void sincos_avx512(const double* x, double* s, double* c, std::size_t n) noexcept {
  const std::size_t m = wide_part(n);
  sincos_loop<Avx512>(x, s, c, m);
  sincos_avx(x + m, s + m, c + m, n - m);
}

}  // namespace hsim::vecmath::detail
#endif
