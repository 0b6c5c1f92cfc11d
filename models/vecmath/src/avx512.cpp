// AVX-512 kernels: eight doubles per call; a remainder of four or fewer goes
// to the AVX kernels (same bits, shorter vector). Compiled alone with
// -mavx512f, like avx.cpp.
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"

namespace hsim::vecmath::detail {

void atan2_avx512(const double* y, const double* x, double* out, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm512_storeu_pd(out + i, Sleef_cinz_atan2d8_u10avx512fnofma(_mm512_loadu_pd(y + i), _mm512_loadu_pd(x + i)));
  if (n - i > 4) {
    double yy[8] = {0, 0, 0, 0, 0, 0, 0, 0}, xx[8] = {1, 1, 1, 1, 1, 1, 1, 1}, o[8];
    for (std::size_t j = 0; i + j < n; ++j) {
      yy[j] = y[i + j];
      xx[j] = x[i + j];
    }
    _mm512_storeu_pd(o, Sleef_cinz_atan2d8_u10avx512fnofma(_mm512_loadu_pd(yy), _mm512_loadu_pd(xx)));
    for (std::size_t j = 0; i + j < n; ++j) out[i + j] = o[j];
  } else if (i < n) {
    atan2_avx(y + i, x + i, out + i, n - i);
  }
}

void sincos_avx512(const double* x, double* s, double* c, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const Sleef___m512d_2 r = Sleef_cinz_sincosd8_u10avx512fnofma(_mm512_loadu_pd(x + i));
    _mm512_storeu_pd(s + i, r.x);
    _mm512_storeu_pd(c + i, r.y);
  }
  if (n - i > 4) {
    double xx[8] = {0, 0, 0, 0, 0, 0, 0, 0}, so[8], co[8];
    for (std::size_t j = 0; i + j < n; ++j) xx[j] = x[i + j];
    const Sleef___m512d_2 r = Sleef_cinz_sincosd8_u10avx512fnofma(_mm512_loadu_pd(xx));
    _mm512_storeu_pd(so, r.x);
    _mm512_storeu_pd(co, r.y);
    for (std::size_t j = 0; i + j < n; ++j) {
      s[i + j] = so[j];
      c[i + j] = co[j];
    }
  } else if (i < n) {
    sincos_avx(x + i, s + i, c + i, n - i);
  }
}

}  // namespace hsim::vecmath::detail
#endif
