#pragma once
// Force feel of one inceptor axis, as a control loader renders it.
//
// Position x is the grip travel along the axis (m at the grip reference
// point; the same model serves angular axes in any consistent unit). The
// static feel, the force the pilot must apply to hold the stick still at x
// (friction aside), is
//
//   F_static(x) = K (x - x_trim) + B_o sat((x - x_trim) / w_b)            spring + breakout
//               + K_s [max(0, x - x_s+)]  - K_s [max(0, x_s- - x)]         soft stops
//               + sum_d F_d sin(pi (x - x_d) / w_d)  for |x - x_d| < w_d   detents
//
// with sat() the unit ramp of half-width w_b (a continuous breakout). The
// dynamics the loader simulates (admittance form) are
//
//   m x'' = F_pilot - F_static(x) - c x' - F_friction,
//
// with Coulomb friction F_c (Karnopp stick-slip: the stick stays stuck while
// |F_pilot - F_static| <= F_c at rest). Trim: the spring centre x_trim
// follows the stick while force-trim release is held (no spring force), and
// stays where it was released; beep trim moves it at trim_rate; an AFCS
// parallel-trim rate or position command moves it too (back-driven stick).
#include <array>
#include <cstddef>
#include <string>
#include "common/param_error.hpp"

namespace hsim::loading {

struct Detent {
  double position_m = 0.0;
  double force_N = 0.0;  // peak holding force
  double width_m = 0.0;  // half-width of the detent
};

struct AxisParams {
  std::string name = "axis";
  double min_m = -0.1;  // travel (hard end stops)
  double max_m = 0.1;
  double gradient_N_per_m = 200.0;  // spring gradient about the trim point
  double breakout_N = 5.0;
  double breakout_width_m = 0.001;  // half-width of the breakout ramp
  double friction_N = 2.0;          // Coulomb
  double damping_Ns_per_m = 20.0;
  double mass_kg = 1.0;              // effective moving mass at the grip
  double soft_stop_margin_m = 0.01;  // soft stop starts this far inside each end
  double soft_stop_gradient_N_per_m = 20000.0;
  double trim_rate_mps = 0.01;        // beep-trim rate
  double afcs_trim_limit_mps = 0.05;  // fastest AFCS back-drive
  std::array<Detent, 4> detents{};
  std::size_t detent_count = 0;
};

common::Validation validate(const AxisParams& p);

struct AxisInput {
  double pilot_force_N = 0.0;       // measured grip force (positive pushes +x)
  double extra_force_N = 0.0;       // force the loader adds on top of the feel (shaker, g-loading)
  bool trim_release = false;        // force-trim release held
  int beep = 0;                     // -1, 0, +1
  double afcs_trim_rate_mps = 0.0;  // parallel-trim actuator rate command
  bool afcs_trim_position_valid = false;
  double afcs_trim_position_m = 0.0;  // or a position command (rate-limited)
  bool passive = false;               // link lost, passive: spring and trim frozen at zero gradient
};

struct AxisOutput {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double trim_m = 0.0;          // current spring centre
  double feel_force_N = 0.0;    // static + damping + friction force of the loader on the grip (opposing)
  double static_force_N = 0.0;  // F_static(position)
  bool stuck = false;           // held by friction
  bool at_stop = false;         // on a hard end stop
};

class ForceFeelAxis {
 public:
  explicit ForceFeelAxis(const AxisParams& p) noexcept : p_(p) {}
  void reset(double position_m, double trim_m) noexcept;
  const AxisOutput& step(const AxisInput& in, double dt_s) noexcept;
  const AxisOutput& output() const noexcept { return out_; }
  // F_static at x for the current trim (what the pilot must push to hold x).
  double static_force_N(double x_m) const noexcept { return static_force_N(x_m, trim_); }
  double static_force_N(double x_m, double trim_m) const noexcept;
  const AxisParams& params() const noexcept { return p_; }
  double trim_m() const noexcept { return trim_; }
  // Feel parameters changed at run time (a host sending gradients): clamped
  // to be non-negative; takes effect at the next step, no allocation.
  void set_feel(double gradient_N_per_m, double breakout_N, double friction_N, double damping_Ns_per_m) noexcept;

 private:
  void substep(const AxisInput& in, double h) noexcept;
  AxisParams p_;
  double x_ = 0.0, v_ = 0.0, trim_ = 0.0;
  bool stuck_ = true;
  AxisOutput out_{};
};

// The four helicopter inceptor axes.
enum class Axis : std::size_t { kCyclicPitch = 0, kCyclicRoll = 1, kCollective = 2, kPedals = 3 };
inline constexpr std::size_t kAxisCount = 4;

struct LoadingParams {
  std::array<AxisParams, kAxisCount> axes{};
};
LoadingParams default_loading_params();

class ForceFeel {
 public:
  explicit ForceFeel(const LoadingParams& p) noexcept;
  const std::array<AxisOutput, kAxisCount>& step(const std::array<AxisInput, kAxisCount>& in, double dt_s) noexcept;
  ForceFeelAxis& axis(Axis a) noexcept { return axes_[static_cast<std::size_t>(a)]; }
  const std::array<AxisOutput, kAxisCount>& output() const noexcept { return out_; }

 private:
  std::array<ForceFeelAxis, kAxisCount> axes_;
  std::array<AxisOutput, kAxisCount> out_{};
};

}  // namespace hsim::loading
