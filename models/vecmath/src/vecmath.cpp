#include "vecmath/vecmath.hpp"

#include <sleef.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "kernels.hpp"

namespace hsim::vecmath {
namespace detail {

void atan2_portable(const double* y, const double* x, double* out, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) out[i] = Sleef_cinz_atan2d1_u10purec(y[i], x[i]);
}

void sincos_portable(const double* x, double* s, double* c, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const Sleef_double_2 r = Sleef_cinz_sincosd1_u10purec(x[i]);
    s[i] = r.x;
    c[i] = r.y;
  }
}

}  // namespace detail

namespace {

struct Kernels {
  Isa isa;
  detail::Atan2Fn atan2;
  detail::SincosFn sincos;
};

Kernels kernels_for(Isa isa) noexcept {
  switch (isa) {
#if defined(__x86_64__)
    case Isa::kAvx512: return {isa, detail::atan2_avx512, detail::sincos_avx512};
    case Isa::kAvx: return {isa, detail::atan2_avx, detail::sincos_avx};
    case Isa::kSse2: return {isa, detail::atan2_sse2, detail::sincos_sse2};
#endif
    default: return {Isa::kPortable, detail::atan2_portable, detail::sincos_portable};
  }
}

constexpr Isa kWidestFirst[] = {Isa::kAvx512, Isa::kAvx, Isa::kSse2, Isa::kPortable};

// HSIM_VECMATH_ISA=portable|sse2|avx|avx512 narrows the choice (to compare
// machines of different generations on one); otherwise the widest supported.
Kernels choose() noexcept {
  if (const char* want = std::getenv("HSIM_VECMATH_ISA"); want != nullptr && *want != '\0') {
    for (const Isa isa : kWidestFirst) {
      if (std::strcmp(want, to_string(isa)) == 0 && supported(isa)) return kernels_for(isa);
    }
    std::fprintf(stderr,
                 "hsim: HSIM_VECMATH_ISA=%s is not one of portable, sse2, avx, avx512 that this CPU runs; "
                 "using the widest supported\n",
                 want);
  }
  for (const Isa isa : kWidestFirst) {
    if (supported(isa)) return kernels_for(isa);
  }
  return kernels_for(Isa::kPortable);
}

// Chosen during static initialisation, before any model exists.
const Kernels kActive = choose();

}  // namespace

const char* to_string(Isa isa) noexcept {
  switch (isa) {
    case Isa::kPortable: return "portable";
    case Isa::kSse2: return "sse2";
    case Isa::kAvx: return "avx";
    case Isa::kAvx512: return "avx512";
  }
  return "unknown";
}

bool supported(Isa isa) noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  // Also needed before main (libgcc's checks include the OS's XSAVE state).
  __builtin_cpu_init();
  switch (isa) {
    case Isa::kPortable: return true;
    case Isa::kSse2: return true;  // x86-64 baseline
    case Isa::kAvx: return __builtin_cpu_supports("avx") != 0;
    case Isa::kAvx512: return __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx") != 0;
  }
  return false;
#else
  return isa == Isa::kPortable;
#endif
}

Isa active() noexcept { return kActive.isa; }

void atan2(const double* y, const double* x, double* out, std::size_t n) noexcept { kActive.atan2(y, x, out, n); }

void sincos(const double* x, double* s, double* c, std::size_t n) noexcept { kActive.sincos(x, s, c, n); }

void atan2(Isa isa, const double* y, const double* x, double* out, std::size_t n) noexcept {
  kernels_for(isa).atan2(y, x, out, n);
}

void sincos(Isa isa, const double* x, double* s, double* c, std::size_t n) noexcept {
  kernels_for(isa).sincos(x, s, c, n);
}

}  // namespace hsim::vecmath
