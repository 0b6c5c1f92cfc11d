// AVX kernels: four doubles per call. This file alone is compiled with -mavx
// and holds no inline C++ library code, so no AVX instruction can reach a
// function shared with the rest of the program.
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"

namespace hsim::vecmath::detail {

void atan2_avx(const double* y, const double* x, double* out, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(out + i, Sleef_cinz_atan2d4_u10avx(_mm256_loadu_pd(y + i), _mm256_loadu_pd(x + i)));
  if (i < n) {
    double yy[4] = {0.0, 0.0, 0.0, 0.0}, xx[4] = {1.0, 1.0, 1.0, 1.0}, o[4];
    for (std::size_t j = 0; i + j < n; ++j) {
      yy[j] = y[i + j];
      xx[j] = x[i + j];
    }
    _mm256_storeu_pd(o, Sleef_cinz_atan2d4_u10avx(_mm256_loadu_pd(yy), _mm256_loadu_pd(xx)));
    for (std::size_t j = 0; i + j < n; ++j) out[i + j] = o[j];
  }
}

void sincos_avx(const double* x, double* s, double* c, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const Sleef___m256d_2 r = Sleef_cinz_sincosd4_u10avx(_mm256_loadu_pd(x + i));
    _mm256_storeu_pd(s + i, r.x);
    _mm256_storeu_pd(c + i, r.y);
  }
  if (i < n) {
    double xx[4] = {0.0, 0.0, 0.0, 0.0}, so[4], co[4];
    for (std::size_t j = 0; i + j < n; ++j) xx[j] = x[i + j];
    const Sleef___m256d_2 r = Sleef_cinz_sincosd4_u10avx(_mm256_loadu_pd(xx));
    _mm256_storeu_pd(so, r.x);
    _mm256_storeu_pd(co, r.y);
    for (std::size_t j = 0; i + j < n; ++j) {
      s[i + j] = so[j];
      c[i + j] = co[j];
    }
  }
}

}  // namespace hsim::vecmath::detail
#endif
