#pragma once
// The main rotor (one component of heli::Model, as JSBSim's FGRotor is):
// N_b rigid articulated blades on a spherical hinge with blade-element
// aerodynamics (NACA 0012 sections, tip loss), the hub motion they feel, the
// 3-state Pitt-Peters inflow with ground effect, and the blades' loads on the
// hub. The blades' accelerations are affine in the aircraft's unknown
// accelerations y = [CG acceleration, angular acceleration, Omega_dot]: the
// loads carry that affine form (value + Jacobian) for the model's coupled
// solve (models/heli/README.md).
#include <array>

#include <Eigen/Core>

#include "common/air_field.hpp"
#include "heli/params.hpp"
#include "heli/rotor_state.hpp"

namespace hsim::heli {

using RotorJacobian = Eigen::Matrix<double, 3, 7>;  // a 3-vector's derivative with respect to the 7 unknowns
using RotorRow = Eigen::Matrix<double, 1, 7>;

// The fuselage's motion at one evaluation, as the rotor needs it.
struct BodyMotion {
  Eigen::Matrix3d r_wb = Eigen::Matrix3d::Identity();  // body to world
  Vec3 omega_body_radps = Vec3::Zero();
  Vec3 gravity_body_mps2 = Vec3::Zero();
  Vec3 v_air_body_mps = Vec3::Zero();  // the CG relative to the hub's air
};

// The rotor's hub frame (computation frame: counter-clockwise, z down along
// the shaft) and inflow at one evaluation. Accelerations are the parts that
// do not depend on the unknowns y (specific: gravity removed).
struct RotorKinematics {
  double sgn = 1.0, big_omega = 0.0, omega_r = 1.0;  // rotation sense, Omega, Omega R (at least 1 m/s)
  Vec3 up = Vec3::Zero(), w_h = Vec3::Zero();        // the shaft's up, the body's rate in the rotor frame
  Vec3 a_hub0 = Vec3::Zero(), v_hub = Vec3::Zero(), w_tot = Vec3::Zero(), alpha_tot0 = Vec3::Zero();
  double mu_x = 0.0, mu_y = 0.0, mu = 0.0, mu_z = 0.0;  // in-plane (downstream) and normal air, / Omega R
  double lam0 = 0.0, lam_s = 0.0, lam_c = 0.0;          // Pitt-Peters states
  double lam0_eff = 0.0;                                // lambda0 with ground effect
  double lam0_blade = 0.0;                              // what the blade elements see (times the induced power factor)
};

// The air at every blade element (an air field), read at a step's first
// evaluation and held over its others.
struct ElementAir {
  std::array<Vec3, kMaxBlades * kMaxStations> elements;  // world NED; blade k, station j at k * stations + j
  // Each element's air relative to the hub's, rotor frame (the attitude
  // turns by hundredths of a degree over a step: held with the air).
  std::array<Vec3, kMaxBlades * kMaxStations> dw_rotor;
};

struct RotorAir {
  const common::AirField* field = nullptr;
  Vec3 hub_ned_m = Vec3::Zero();        // where the hub is
  Vec3 hub_air_ned_mps = Vec3::Zero();  // the air there (the rotor's freestream)
  bool sample = false;                  // read the field now (the step's first evaluation) into `held`
  ElementAir* held = nullptr;
};

// The blades' equations (affine in the rotor-frame unknowns) and their loads
// on the hub, with the inflow's rates.
struct RotorLoads {
  Vec3 f_hub = Vec3::Zero(), m_hub = Vec3::Zero();  // rotor frame, at the parts independent of y
  // Sums over the blades for the hub loads' Jacobians in z.
  Vec3 sum_h = Vec3::Zero(), sum_rh = Vec3::Zero();
  Eigen::Matrix3d sum_q = Eigen::Matrix3d::Zero();
  RotorJacobian sum_rf = RotorJacobian::Zero(), sum_rm = RotorJacobian::Zero();
  RotorJacobian j_fhub, j_mhub;  // the hub force's and moment's Jacobians in y
  // Each blade's flap and lag acceleration: ddbeta0 + g_beta . z (z: the rotor-frame unknowns).
  std::array<double, kMaxBlades> ddbeta0{}, ddzeta0{};
  std::array<RotorRow, kMaxBlades> g_beta, g_zeta;
  double thrust = 0.0, torque_aero = 0.0, mom_s = 0.0, mom_c = 0.0;  // along up; first sine/cosine moments; drag torque
  Vec3 f_aero = Vec3::Zero();           // the blades' aerodynamic force, rotor frame (its direction: the wake's axis)
  std::array<double, 3> inflow_rate{};  // d/dt of the Pitt-Peters states
};

class MainRotorModel {
 public:
  explicit MainRotorModel(const MainRotor& m);

  RotorKinematics kinematics(const RotorState& x, const BodyMotion& body, double height_above_surface_m) const noexcept;
  // `air`: null in a uniform wind.
  void loads(const RotorState& x, const BladeAngles& controls, const BodyMotion& body, const RotorKinematics& kin,
             double density_kgpm3, const RotorAir* air, RotorLoads& rl) const noexcept;

  // Body axes to the rotor computation frame: the shaft's tilt, then a mirror
  // of y for a clockwise rotor, so that the rotor equations are written once
  // for a counter-clockwise rotor.
  const Eigen::Matrix3d& body_to_hub() const noexcept { return body_to_hub_; }
  const MainRotor& params() const noexcept { return m_; }

 private:
  // Pass 1: each blade's frame and the velocity components (u_t, u_p) at
  // each of its elements, with every element's inflow angle.
  struct BladeFrames {
    struct Frame {
      double cp, sp, cb, sbt;
      Vec3 e_r1, e_t1, b, n_b, r_h, w_lag, w_b;
      double theta_b;
    };
    std::array<Frame, kMaxBlades> frame;
    std::array<double, kMaxBlades * kMaxStations> el_ut{}, el_up{}, el_phi{};
  };
  void blade_frames(const RotorState& x, const BladeAngles& ctl, const BodyMotion& body, const RotorKinematics& ev,
                    BladeFrames& bf, const RotorAir* air) const noexcept;
  void element_air(const common::AirField& field, const BodyMotion& body, const RotorAir& at, const BladeFrames& bf,
                   ElementAir& air) const noexcept;
  void element_loads(const RotorKinematics& ev, double rho, const BladeFrames& bf, std::size_t blade, RotorLoads& rl,
                     Vec3& f_aero, Vec3& m_aero) const noexcept;
  void blade_loads(const RotorState& x, const RotorKinematics& ev, double rho, const BladeFrames& bf,
                   RotorLoads& rl) const noexcept;
  void hub_jacobians(const RotorKinematics& ev, RotorLoads& rl) const noexcept;
  void inflow_rates(const RotorKinematics& ev, double rho, RotorLoads& rl) const noexcept;

  MainRotor m_;
  // Blade-element stations: radius from the shaft, span width, lift weight (tip loss), twist.
  std::array<double, kMaxStations> st_r_m_{};
  std::array<double, kMaxStations> st_dr_m_{};
  std::array<double, kMaxStations> st_lift_w_{};
  std::array<double, kMaxStations> st_twist_rad_{};
  std::array<double, kMaxBlades> blade_cos_{}, blade_sin_{};  // of 2 pi k / N_b
  double tan_delta3_ = 0.0;
  Eigen::Matrix3d body_to_hub_ = Eigen::Matrix3d::Identity();
};

}  // namespace hsim::heli
