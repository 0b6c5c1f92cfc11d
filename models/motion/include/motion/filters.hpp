#pragma once
// Discrete linear filters for the washout: second-order sections obtained from
// continuous transfer functions by the bilinear (Tustin) transform, with the
// step dt given at every call (coefficients are recomputed only when dt
// changes). Transposed direct form II; no allocation.
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

namespace hsim::motion {

// H(s) = (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0); d2 = 0 gives a first-order section.
struct ContinuousSection {
  double n2 = 0.0, n1 = 0.0, n0 = 1.0;
  double d2 = 0.0, d1 = 0.0, d0 = 1.0;
  std::complex<double> response(double omega_radps) const noexcept {
    const std::complex<double> s(0.0, omega_radps);
    return (n2 * s * s + n1 * s + n0) / (d2 * s * s + d1 * s + d0);
  }
};

// Building blocks (omega in rad/s).
inline ContinuousSection highpass2(double omega, double zeta) noexcept {
  return {1.0, 0.0, 0.0, 1.0, 2.0 * zeta * omega, omega * omega};
}
inline ContinuousSection lowpass2(double omega, double zeta) noexcept {
  return {0.0, 0.0, omega * omega, 1.0, 2.0 * zeta * omega, omega * omega};
}
inline ContinuousSection resonant2(double omega, double zeta) noexcept {
  return {0.0, 0.0, 1.0, 1.0, 2.0 * zeta * omega, omega * omega};
}  // 1/(s^2+2 zeta omega s+omega^2)
inline ContinuousSection bandpass2(double omega, double zeta) noexcept {
  return {0.0, 1.0, 0.0, 1.0, 2.0 * zeta * omega, omega * omega};
}  // s/(s^2+...)
inline ContinuousSection highpass1(double omega) noexcept { return {0.0, 1.0, 0.0, 0.0, 1.0, omega}; }
inline ContinuousSection lowpass1(double omega) noexcept { return {0.0, 0.0, omega, 0.0, 1.0, omega}; }
inline ContinuousSection lag1(double omega) noexcept { return {0.0, 0.0, 1.0, 0.0, 1.0, omega}; }  // 1/(s+omega)
inline ContinuousSection unity() noexcept { return {}; }

class DiscreteSection {
 public:
  DiscreteSection() = default;
  explicit DiscreteSection(const ContinuousSection& c) noexcept : c_(c) {}
  double step(double x, double dt_s) noexcept {
    if (dt_s != dt_) design(dt_s);
    const double y = b0_ * x + z1_;
    z1_ = b1_ * x - a1_ * y + z2_;
    z2_ = b2_ * x - a2_ * y;
    return y;
  }
  void reset() noexcept { z1_ = z2_ = 0.0; }
  // Puts the section in its steady state for a constant input x; returns
  // the steady output (the DC gain times x).
  double settle(double x, double dt_s) noexcept {
    if (dt_s != dt_) design(dt_s);
    const double y = (b0_ + b1_ + b2_) / (1.0 + a1_ + a2_) * x;
    z2_ = b2_ * x - a2_ * y;
    z1_ = b1_ * x - a1_ * y + z2_;
    return y;
  }
  double dc_gain() const noexcept { return c_.n0 / c_.d0; }
  // Frequency response of the discrete filter at omega for step dt.
  std::complex<double> discrete_response(double omega_radps, double dt_s) const noexcept;
  const ContinuousSection& continuous() const noexcept { return c_; }

 private:
  void design(double dt_s) noexcept;
  ContinuousSection c_{};
  double dt_ = -1.0;
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double z1_ = 0.0, z2_ = 0.0;
};

// A cascade of up to N sections.
template <std::size_t N>
class Cascade {
 public:
  Cascade() = default;
  void set(std::size_t i, const ContinuousSection& c) noexcept { s_[i] = DiscreteSection(c); }
  double step(double x, double dt_s) noexcept {
    for (auto& s : s_) x = s.step(x, dt_s);
    return x;
  }
  void reset() noexcept {
    for (auto& s : s_) s.reset();
  }
  // Steady state for a constant input if the cascade's DC gain is zero (a
  // high-pass: output 0, no transient when a constant input is applied);
  // otherwise zero state (a steady state with a non-zero output would be a
  // jump). Returns whether it settled.
  bool settle_if_washed_out(double x, double dt_s) noexcept {
    double g = 1.0;
    for (const auto& s : s_) g *= s.dc_gain();
    if (std::abs(g) > 1e-12) {
      reset();
      return false;
    }
    settle(x, dt_s);
    return true;
  }
  // Steady state for a constant input x; returns the steady output.
  double settle(double x, double dt_s) noexcept {
    for (auto& s : s_) x = s.settle(x, dt_s);
    return x;
  }
  std::complex<double> response(double omega_radps) const noexcept {
    std::complex<double> h(1.0, 0.0);
    for (const auto& s : s_) h *= s.continuous().response(omega_radps);
    return h;
  }

 private:
  std::array<DiscreteSection, N> s_{};
};

inline void DiscreteSection::design(double dt_s) noexcept {
  dt_ = dt_s;
  const double k = 2.0 / dt_s, k2 = k * k;
  const double nb0 = c_.n2 * k2 + c_.n1 * k + c_.n0, nb1 = 2.0 * (c_.n0 - c_.n2 * k2),
               nb2 = c_.n2 * k2 - c_.n1 * k + c_.n0;
  const double da0 = c_.d2 * k2 + c_.d1 * k + c_.d0, da1 = 2.0 * (c_.d0 - c_.d2 * k2),
               da2 = c_.d2 * k2 - c_.d1 * k + c_.d0;
  b0_ = nb0 / da0;
  b1_ = nb1 / da0;
  b2_ = nb2 / da0;
  a1_ = da1 / da0;
  a2_ = da2 / da0;
}

inline std::complex<double> DiscreteSection::discrete_response(double omega_radps, double dt_s) const noexcept {
  DiscreteSection d(c_);
  d.design(dt_s);
  const std::complex<double> zi = std::polar(1.0, -omega_radps * dt_s);
  return (d.b0_ + d.b1_ * zi + d.b2_ * zi * zi) / (1.0 + d.a1_ * zi + d.a2_ * zi * zi);
}

}  // namespace hsim::motion
