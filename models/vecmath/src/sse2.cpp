// SSE2 kernels (the x86-64 baseline): two doubles per call.
#if defined(__x86_64__)
#include <sleef.h>

#include "kernels.hpp"
#include "loops.hpp"

namespace hsim::vecmath::detail {
namespace {

struct Sse2 {
  static constexpr std::size_t kWidth = 2;
  static void atan2(const double* y, const double* x, double* out) noexcept {
    _mm_storeu_pd(out, Sleef_cinz_atan2d2_u10sse2(_mm_loadu_pd(y), _mm_loadu_pd(x)));
  }
  static void sincos(const double* x, double* s, double* c) noexcept {
    const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u10sse2(_mm_loadu_pd(x));
    _mm_storeu_pd(s, r.x);
    _mm_storeu_pd(c, r.y);
  }
};

}  // namespace

void atan2_sse2(const double* y, const double* x, double* out, std::size_t n) noexcept {
  atan2_loop<Sse2>(y, x, out, n);
}
void sincos_sse2(const double* x, double* s, double* c, std::size_t n) noexcept { sincos_loop<Sse2>(x, s, c, n); }

}  // namespace hsim::vecmath::detail
#endif
