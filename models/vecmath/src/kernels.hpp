#pragma once
// One set of kernels per vector width; each processes n values, the last
// partial vector through a zero-padded copy on the stack.
#include <cstddef>

namespace hsim::vecmath::detail {

using Atan2Fn = void (*)(const double*, const double*, double*, std::size_t) noexcept;
using SincosFn = void (*)(const double*, double*, double*, std::size_t) noexcept;

void atan2_portable(const double* y, const double* x, double* out, std::size_t n) noexcept;
void sincos_portable(const double* x, double* s, double* c, std::size_t n) noexcept;
#if defined(__x86_64__)
void atan2_sse2(const double* y, const double* x, double* out, std::size_t n) noexcept;
void sincos_sse2(const double* x, double* s, double* c, std::size_t n) noexcept;
void atan2_avx(const double* y, const double* x, double* out, std::size_t n) noexcept;
void sincos_avx(const double* x, double* s, double* c, std::size_t n) noexcept;
void atan2_avx512(const double* y, const double* x, double* out, std::size_t n) noexcept;
void sincos_avx512(const double* x, double* s, double* c, std::size_t n) noexcept;
#endif

}  // namespace hsim::vecmath::detail
