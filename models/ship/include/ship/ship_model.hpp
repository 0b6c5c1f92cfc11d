#pragma once
// The ship: low-frequency manoeuvring in surge, sway and yaw with a heading
// autopilot and a speed controller, plus wave-frequency motion in 6 DOF from
// RAOs evaluated at each component's encounter frequency, superposed on the
// low-frequency path; the flight deck's kinematics at every step.
//
// Timing. The wave sum (all components, all DOFs) is evaluated at nodes
// spaced waves.update_interval_s apart; between nodes each channel follows
// the quintic Hermite polynomial through the nodes' value, rate and
// acceleration, so the deck state is continuous in position, velocity and
// acceleration at any step size. The roll oscillator (when used) is
// integrated every step (RK4) under the interpolated wave moment.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/kinematics.hpp"
#include "ship/deck_monitor.hpp"
#include "ship/rao.hpp"
#include "ship/sea.hpp"
#include "common/param_error.hpp"

namespace hsim::ship {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct HullParams {
  HullParticulars main{};
  double displacement_kg = 6.7e6;
  double gm_transverse_m = 1.95;
  double kxx_m = 7.29;   // roll radius of gyration
  double kyy_m = 33.75;  // pitch
  double kzz_m = 33.75;  // yaw
};

enum class RollModel : std::uint8_t { kOscillator, kTable };
enum class FrequencyAxis : std::uint8_t { kEncounter, kWave };

struct RollParams {
  RollModel model = RollModel::kOscillator;
  double added_inertia_fraction = 0.10;  // A44 / I44
  double damping_ratio = 0.08;           // zeta of the linear oscillator
};

struct ManoeuvringParams {
  double surge_added_mass_fraction = 0.05;  // A11 / m
  double sway_added_mass_fraction = 0.80;   // A22 / m
  double yaw_added_inertia_fraction = 0.60; // A66 / Izz
  double surge_damping_lin_Nspm = 2.0e4;
  double surge_damping_quad_Ns2pm2 = 5.3e3;
  double sway_damping_lin_Nspm = 3.0e5;
  double sway_damping_quad_Ns2pm2 = 2.8e5;
  double yaw_damping_lin_Nmsprad = 4.1e8;
  double yaw_damping_quad_Nms2prad2 = 5.0e9;
  double rudder_yaw_moment_Nms2pm2prad = 5.25e5;  // N = this * u|u| * delta
  double rudder_max_deg = 35.0;
  double rudder_rate_degps = 2.5;
  double thrust_max_N = 1.05e6;
  double thrust_astern_max_N = 4.0e5;
  double thrust_rate_Nps = 1.0e5;
};

struct AutopilotParams {
  double heading_kp = 6.0;        // rad rudder per rad heading error, at design speed
  double heading_ki_ps = 0.02;    // per second
  double heading_kd_s = 75.0;     // rad rudder per rad/s yaw rate
  double design_speed_mps = 6.17; // gains scale with (design / u)^2, at most x4
  double speed_kp_Nspm = 3.5e5;
  double speed_ki_Npm = 5.0e3;
};

struct DeckParams {
  frames::Vec3 spot_ship_m{-55.0, 0.0, -6.0};  // landing spot, ship FRD from the reference point
  double x_aft_m = -12.0;
  double x_fwd_m = 10.0;
  double half_width_m = 8.5;
};

struct WaveEvalParams {
  double update_interval_s = 0.1;       // spacing of the wave-sum nodes (see README for the error bound)
  double coefficient_refresh_s = 1.0;   // every component's RAO coefficients are refreshed within this
};

struct Params {
  std::string name = "frigate";
  HullParams hull{};
  RollParams roll{};
  ManoeuvringParams man{};
  AutopilotParams autopilot{};
  DeckParams deck{};
  WaveEvalParams waves{};
  MonitorParams monitor{};
  FrequencyAxis frequency_axis = FrequencyAxis::kEncounter;
  RaoTable rao{};   // filled by the config reader (closed form or file)

  // Derived.
  double izz_kgm2() const noexcept { return hull.displacement_kg * hull.kzz_m * hull.kzz_m; }
  RollOscillator roll_oscillator() const noexcept;
  // Empty if valid, else "key: what is wrong".
  common::Validation validate() const;
};

// The default FREMM-class frigate (the values of config/ship/frigate.toml),
// with its closed-form RAO table: for tests and tools that run without files.
Params default_frigate();
// Closed-form table on hsim's default grid (0.05..4 rad/s, 80 points; 0..180 deg every 15 deg).
RaoTable default_closed_form_table(const Params& p);

struct ShipCommand {
  double speed_mps = 0.0;
  double heading_rad = 0.0;
};

struct ShipState {
  double t_s = 0.0;
  // Low frequency, world NED; u, v, r in the horizontal ship frame.
  double north_m = 0.0, east_m = 0.0, heading_rad = 0.0;
  double u_mps = 0.0, v_mps = 0.0, r_radps = 0.0;
  double udot_mps2 = 0.0, vdot_mps2 = 0.0, rdot_radps2 = 0.0;
  double rudder_rad = 0.0, thrust_N = 0.0;
  double heading_integral_rads = 0.0, speed_integral_m = 0.0;
  // Wave frequency (ship FRD, about the reference point): displacement, rate, acceleration.
  Vec6 wf = Vec6::Zero(), wf_rate = Vec6::Zero(), wf_acc = Vec6::Zero();
  double roll_rad = 0.0, roll_rate_radps = 0.0;  // oscillator state (roll model = oscillator)
  double wave_at_ship_m = 0.0;                   // elevation at the reference point (up)
};

enum class ShipStatus : std::uint8_t { kOk, kNonFinite };

class ShipModel {
 public:
  // Copies the sea; allocates its component arrays here, never in step().
  ShipModel(const Params& p, const Sea& sea);

  // Places the ship (north, east, heading) at speed, steady in calm water, at time t0.
  void reset(double north_m, double east_m, double heading_rad, double speed_mps, double t0_s = 0.0) noexcept;
  void set_command(const ShipCommand& c) noexcept { cmd_ = c; }
  // Sets the roll oscillator's state (free-decay tests).
  void set_roll(double roll_rad, double roll_rate_radps) noexcept;

  ShipStatus step(double dt_s) noexcept;

  const ShipState& state() const noexcept { return s_; }
  ShipStatus status() const noexcept { return status_; }
  const char* status_quantity() const noexcept { return bad_quantity_; }
  const Params& params() const noexcept { return p_; }
  const Sea& sea() const noexcept { return sea_; }

  // Roll, pitch and yaw of the ship (total, rad).
  frames::Euler attitude() const noexcept;
  // The deck at the current time.
  common::DeckState deck() const noexcept;
  // The deck at time t within one step of the current time (the wave part is
  // exact on the node polynomial; the low-frequency part and the roll state
  // are carried with their rates and accelerations).
  common::DeckState deck(double t_s) const noexcept;
  // Sea surface elevation (up) at a world point: the full wave sum, O(N).
  double wave_elevation_m(double north_m, double east_m, double t_s) const noexcept {
    return sea_.elevation_m(north_m, east_m, t_s);
  }
  // Relative heading (deg) of the sea's mean direction seen from the bow.
  double mean_relative_heading_deg() const noexcept;

  // Counters for tests and benches.
  std::uint64_t nodes_evaluated() const noexcept { return nodes_; }

 private:
  static constexpr int kChannels = 8;  // 6 DOFs, roll excitation, wave elevation at the ship
  struct Node {
    double t = 0.0;
    std::array<double, kChannels> x{}, xd{}, xdd{};
  };
  struct Poly {
    double t0 = 0.0, h = 1.0;
    std::array<std::array<double, 6>, kChannels> c{};
  };
  void evaluate_node(double t_node, Node& out) noexcept;
  void refresh_coefficients(std::size_t first, std::size_t count, double heading, double vx, double vy) noexcept;
  void build_poly() noexcept;
  void eval_poly(double t, std::array<double, kChannels>& x, std::array<double, kChannels>& xd,
                 std::array<double, kChannels>& xdd) const noexcept;
  void low_frequency(double dt) noexcept;
  void roll_rk4(double t0, double t1) noexcept;
  void advance_waves(double t_target) noexcept;
  common::DeckState compose(const ShipState& s) const noexcept;

  Params p_;
  Sea sea_;
  RollOscillator roll_;
  double mass_surge_, mass_sway_, inertia_yaw_;
  ShipCommand cmd_{};
  ShipState s_{};
  ShipStatus status_ = ShipStatus::kOk;
  const char* bad_quantity_ = "";
  // Per component (structure of arrays): the wave, and its complex
  // coefficient a * H per channel; scratch for a node's sin/cos and phase rates.
  struct Waves {
    std::vector<double> omega, k, cos_mu, sin_mu, eps;
  } wave_;
  struct Scratch {
    std::vector<double> th, cos_th, sin_th, thd, thdd;
  } scratch_;
  std::array<std::vector<double>, kChannels> coef_re_, coef_im_;
  std::size_t refresh_cursor_ = 0;
  std::size_t refresh_left_ = 0;
  double cycle_heading_ = 0.0, cycle_vx_ = 0.0, cycle_vy_ = 0.0;
  Node a_{}, b_{};
  Poly poly_{}, prev_poly_{};
  std::uint64_t nodes_ = 0;
};

}  // namespace hsim::ship
