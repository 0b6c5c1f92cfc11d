#pragma once
// Elementary functions over short arrays, vectorised with SLEEF (Shibata &
// Petrogalli, "SLEEF: A Portable Vectorized Library of C Standard
// Mathematical Functions", IEEE TPDS 31(6), 2020; Debian's libsleef).
//
// Only SLEEF's deterministic functions (the "cinz" family: no fused
// multiply-add, no flush-to-zero) are used, so a result has the same bits
// whichever vector width this CPU offers (AVX-512, AVX, SSE2 or none): a
// campaign spread over machines of different generations gives the same
// rows. Accuracy: at most 1.0 ULP (SLEEF's u10 functions).
//
// The widest kernel the CPU and the OS support is chosen once, when the
// library is loaded (the environment variable HSIM_VECMATH_ISA = portable,
// sse2, avx or avx512 may name a narrower one); a call is a function
// pointer, no allocation, no lock.
#include <cstddef>

namespace hsim::vecmath {

enum class Isa { kPortable, kSse2, kAvx, kAvx512 };

const char* to_string(Isa isa) noexcept;
// True when this CPU and OS can run the kernels of `isa`.
bool supported(Isa isa) noexcept;
// The kernels in use (the widest supported).
Isa active() noexcept;

// out[i] = atan2(y[i], x[i]) for i < n.
void atan2(const double* y, const double* x, double* out, std::size_t n) noexcept;
// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
void sincos(const double* x, double* s, double* c, std::size_t n) noexcept;

// The same with the kernels of a given `isa`, which must be supported (tests
// compare them bit for bit).
void atan2(Isa isa, const double* y, const double* x, double* out, std::size_t n) noexcept;
void sincos(Isa isa, const double* x, double* s, double* c, std::size_t n) noexcept;

}  // namespace hsim::vecmath
