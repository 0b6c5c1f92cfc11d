// SSE2 kernels (the x86-64 baseline): two doubles per call.
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"

namespace hsim::vecmath::detail {

void atan2_sse2(const double* y, const double* x, double* out, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(out + i, Sleef_cinz_atan2d2_u10sse2(_mm_loadu_pd(y + i), _mm_loadu_pd(x + i)));
  if (i < n) {
    const double yy[2] = {y[i], 0.0}, xx[2] = {x[i], 1.0};
    double o[2];
    _mm_storeu_pd(o, Sleef_cinz_atan2d2_u10sse2(_mm_loadu_pd(yy), _mm_loadu_pd(xx)));
    out[i] = o[0];
  }
}

void sincos_sse2(const double* x, double* s, double* c, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u10sse2(_mm_loadu_pd(x + i));
    _mm_storeu_pd(s + i, r.x);
    _mm_storeu_pd(c + i, r.y);
  }
  if (i < n) {
    const double xx[2] = {x[i], 0.0};
    double so[2], co[2];
    const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u10sse2(_mm_loadu_pd(xx));
    _mm_storeu_pd(so, r.x);
    _mm_storeu_pd(co, r.y);
    s[i] = so[0];
    c[i] = co[0];
  }
}

}  // namespace hsim::vecmath::detail
#endif
