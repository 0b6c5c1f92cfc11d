#pragma once
// Blade-resolved helicopter flight model: rigid 6-DOF fuselage, N_b rigid
// articulated blades with blade-element aerodynamics, 3-state Pitt-Peters
// inflow with ground effect, closed-form tail rotor, stabilizers, engines
// with governor, rotor speed as a state. See models/heli/README.md.
//
// The model orchestrates its components, each in its own file with its own
// tests: the main rotor (main_rotor.hpp), the tail rotor (tail_rotor.hpp),
// the airframe's aerodynamics (airframe.hpp) and the engines with their
// governor (engines.hpp). It owns the state vector, the coupled solve of
// fuselage, drivetrain and blade accelerations, and the integration.
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>

#include "common/air_field.hpp"
#include "common/kinematics.hpp"
#include "heli/airframe.hpp"
#include "heli/engines.hpp"
#include "heli/main_rotor.hpp"
#include "heli/params.hpp"
#include "heli/rotor_state.hpp"
#include "heli/tail_rotor.hpp"

namespace hsim::heli {

struct State {
  common::BodyKinematics body;
  RotorState rotor;
  double time_s = 0.0;
};

struct Environment {
  Vec3 wind_ned_mps = Vec3::Zero();     // steady wind (air velocity), world
  Vec3 gust_ned_mps = Vec3::Zero();     // gust added to the wind
  double height_above_surface_m = 1e9;  // rotor hub above the surface below it (sea or deck), for ground effect
  double altitude_m = 0.0;              // for the ISA (pass -position_ned_m.z() over the sea)
  double delta_temperature_K = 0.0;     // ISA + dT
  // A wind that varies in space (a ship's airwake, turbulence): when set, the
  // air velocity at the rotor hub, each blade element, the tail rotor, the
  // stabilizers and the fuselage's reference point comes from it (asked once
  // per step, at those parts' positions at its start, and held over the
  // step's four evaluations), and wind_ned_mps and gust_ned_mps are not used. The hub's air is the rotor's freestream
  // (its advance ratio and inflow) and the airspeed in Outputs; each part feels its own air's difference from it. Null:
  // the uniform wind above.
  const common::AirField* air_field = nullptr;
};

struct Inputs {
  BladeAngles controls;
  Environment env;
  Vec3 external_force_body_N = Vec3::Zero();    // contact and other loads, applied at the CG
  Vec3 external_moment_body_Nm = Vec3::Zero();  // about the CG
  // Failures (an instructor's): bit i = engine i+1 gives no torque (it runs
  // down with its time constant, the others share the governor's demand up to
  // their maximum); the tail-rotor drive: no tail-rotor thrust or torque.
  std::uint32_t failed_engines = 0;
  bool tail_rotor_drive_failed = false;
};

struct Outputs {
  double thrust_N = 0.0;              // main rotor, aerodynamic, along the shaft (up)
  double main_rotor_torque_Nm = 0.0;  // aerodynamic torque (drag) about the shaft
  double main_rotor_power_W = 0.0;
  double tail_rotor_thrust_N = 0.0;
  double tail_rotor_torque_Nm = 0.0;
  double tail_rotor_power_W = 0.0;
  double total_shaft_power_W = 0.0;  // main + tail rotor demand
  double engine_power_W = 0.0;       // delivered by the engines
  double governor_torque_command_Nm = 0.0;
  double inflow_ratio = 0.0;                    // uniform induced inflow lambda0 (ground effect applied), / Omega R
  double coning_rad = 0.0;                      // mean flap
  double flap_1c_rad = 0.0, flap_1s_rad = 0.0;  // first flap harmonics (rotor azimuth convention)
  std::array<double, kMaxBlades> flap_rad{};
  std::array<double, kMaxBlades> lag_rad{};
  double azimuth_rad = 0.0;
  double rotor_speed_radps = 0.0;
  double airspeed_mps = 0.0;                     // true airspeed of the CG
  double angle_of_attack_rad = 0.0;              // atan2(w, u), air-relative body velocity
  double sideslip_rad = 0.0;                     // asin(v / V)
  Vec3 specific_force_body_mps2 = Vec3::Zero();  // what an accelerometer at the CG reads
  Vec3 accel_body_mps2 = Vec3::Zero();           // inertial acceleration of the CG, body axes
  Vec3 alpha_body_radps2 = Vec3::Zero();
  double rotor_accel_radps2 = 0.0;
  double air_density_kgpm3 = 0.0;
  // The main rotor's wake at the horizontal stabilizer (Surface::
  // main_rotor_wake_factor): the downwash it sees (m/s, 0 outside the wake)
  // and how far inside the wake's edge it is (0 outside, 1 well inside).
  double stabilizer_downwash_mps = 0.0;
  double stabilizer_in_wake = 0.0;
  // The horizontal stabilizer's section angle of attack (its air, wake
  // included, plus its incidence; 0 when it has no air).
  double stabilizer_angle_of_attack_rad = 0.0;
};

enum class Status : std::uint8_t {
  ok = 0,
  nan_input,
  nan_body_position,
  nan_body_velocity,
  nan_attitude,
  nan_body_rate,
  nan_blade_flap,
  nan_blade_lag,
  nan_inflow,
  nan_rotor_speed,
  nan_tail_inflow,
  nan_engine,
  diverged_body_rate,      // |omega| above 10 rad/s
  diverged_body_velocity,  // |v| above 300 m/s
  diverged_blade_flap,     // |beta| above 60 deg
  diverged_blade_lag,      // |zeta| above 60 deg
  diverged_rotor_speed,    // Omega outside (0.2, 2) Omega_nominal
};
const char* to_string(Status s) noexcept;

class Model {
 public:
  // Throws std::invalid_argument (with the key and reason) if validate() fails.
  explicit Model(Params params);

  // Advances the state by dt_s (fourth-order Runge-Kutta, see README).
  // Never allocates, never throws; on NaN or divergence the state is left
  // at its last good value and the status names the quantity.
  Status step(State& state, const Inputs& inputs, double dt_s, Outputs* out = nullptr) const noexcept;

  // Wind-tunnel mode (used by trim): the fuselage is held fixed at its
  // velocity and attitude and the rotor speed at its value, the engines
  // deliver the torque it takes; the rotor states evolve. Outputs carry the
  // accelerations that the loads would give the free aircraft.
  Status step_captive(State& state, const Inputs& inputs, double dt_s, Outputs* out) const noexcept;

  // Loads and derivatives at a state, without advancing it.
  void evaluate(const State& state, const Inputs& inputs, Outputs& out) const noexcept;

  // A state at rest-like initial conditions: level attitude with heading,
  // NED velocity, blades at a coning guess, nominal rotor speed, inflow from
  // momentum theory, engines at hover torque.
  State initial_state(const Vec3& position_ned_m, const Vec3& velocity_ned_mps, double heading_rad) const noexcept;

  const Params& params() const noexcept { return p_; }
  std::span<const GearPoint> gear_points_body_m() const noexcept { return p_.landing_gear; }
  double nominal_dt_s(int steps_per_rev = 110) const noexcept;

  // Derived quantities (public for tests and reports).
  double lock_number(double density_kgpm3 = 1.225) const noexcept;
  double fuselage_mass_kg() const noexcept { return fus_mass_kg_; }
  int stations() const noexcept { return p_.main_rotor.stations; }

  struct Derivative;  // defined in model.cpp

  // The components (models/heli/README.md, "The model").
  const MainRotorModel& main_rotor() const noexcept { return rotor_; }
  const TailRotorModel& tail_rotor() const noexcept { return tail_rotor_; }
  const AirframeModel& airframe() const noexcept { return airframe_; }

 private:
  // The air at the parts (with an air field), read at the first evaluation of
  // a step and held over its others (model.cpp).
  struct AirAtParts;
  // One evaluation's body motion and rotor kinematics (model.cpp).
  struct Eval;
  struct Accelerations;
  void derivatives(const State& x, const Inputs& in, double density, double speed_of_sound, bool captive, Derivative& d,
                   Outputs* out, AirAtParts* air) const noexcept;
  Eval kinematics(const State& x, const Inputs& in, double density, bool captive, AirAtParts* air) const noexcept;
  Accelerations coupled_solve(const State& x, const Inputs& in, const Eval& ev, const RotorLoads& rl,
                              const TailRotorLoads& tr, const AirframeLoads& af, const EngineOutput& en,
                              Derivative& d) const noexcept;
  void body_derivatives(const State& x, const Eval& ev, const Accelerations& acc, Derivative& d) const noexcept;
  void fill_outputs(const State& x, const Eval& ev, const RotorLoads& rl, const TailRotorLoads& tr,
                    const AirframeLoads& af, const EngineOutput& en, const Accelerations& acc,
                    Outputs& out) const noexcept;
  Status integrate(State& state, const Inputs& in, double dt, bool captive, Outputs* out) const noexcept;

  Params p_;
  MainRotorModel rotor_;
  TailRotorModel tail_rotor_;
  AirframeModel airframe_;
  double fus_mass_kg_ = 0.0;
  Vec3 fus_cg_body_m_ = Vec3::Zero();  // fuselage (non-blade) CG relative to the aircraft CG
  Eigen::Matrix<double, 6, 6> mass_matrix_ = Eigen::Matrix<double, 6, 6>::Identity();  // fuselage about the CG
  Eigen::Matrix3d fus_inertia_kgm2_ = Eigen::Matrix3d::Identity();
};

}  // namespace hsim::heli
