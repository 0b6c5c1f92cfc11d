#pragma once
// The array loops shared by the kernels: whole vectors of K::kWidth values,
// then one padded vector for the rest (atan2(0, 1) and sincos(0) in the
// padding, which is discarded). Each kernel file instantiates them with its
// own K in an anonymous namespace, so every instantiation stays local to the
// file and compiled for that file's instruction set. Plain arrays only: no
// inline library code that the linker could share between files.
#include <cstddef>

namespace hsim::vecmath::detail {

// K: static constexpr std::size_t kWidth; static void atan2(const double* y,
// const double* x, double* out) and static void sincos(const double* x,
// double* s, double* c), each on exactly kWidth values.
template <class K>
void atan2_loop(const double* y, const double* x, double* out, std::size_t n) noexcept {
  constexpr std::size_t w = K::kWidth;
  std::size_t i = 0;
  for (; i + w <= n; i += w) K::atan2(y + i, x + i, out + i);
  if (i == n) return;
  double yy[w], xx[w], o[w];
  for (std::size_t j = 0; j < w; ++j) {
    yy[j] = i + j < n ? y[i + j] : 0.0;
    xx[j] = i + j < n ? x[i + j] : 1.0;
  }
  K::atan2(yy, xx, o);
  for (std::size_t j = 0; i + j < n; ++j) out[i + j] = o[j];
}

template <class K>
void sincos_loop(const double* x, double* s, double* c, std::size_t n) noexcept {
  constexpr std::size_t w = K::kWidth;
  std::size_t i = 0;
  for (; i + w <= n; i += w) K::sincos(x + i, s + i, c + i);
  if (i == n) return;
  double xx[w], so[w], co[w];
  for (std::size_t j = 0; j < w; ++j) xx[j] = i + j < n ? x[i + j] : 0.0;
  K::sincos(xx, so, co);
  for (std::size_t j = 0; i + j < n; ++j) {
    s[i + j] = so[j];
    c[i + j] = co[j];
  }
}

}  // namespace hsim::vecmath::detail
