#pragma once
// Motion RAOs: complex response per metre of wave amplitude, per DOF, on a
// grid of frequency and relative wave heading.
//
// Conventions (used everywhere in hsim::ship; importers convert to them):
//  - DOFs in ship FRD axes about the reference point (midship, waterline):
//    surge (x fwd), sway (y starboard), heave (z down), roll (starboard
//    down +), pitch (bow up +), yaw (bow to starboard +).
//  - Relative heading beta: direction the waves travel toward, measured
//    from the bow, positive toward starboard. 0 = following sea, 90 = waves
//    travelling toward starboard (coming from port), 180 = head sea.
//  - Phase lead against the wave elevation at the reference point: a wave
//    zeta = a cos(theta) gives x = a |H| cos(theta + arg H).
//  - Translations in m/m, rotations in rad/m.
#include <array>
#include <complex>
#include <string>
#include <vector>
#include "common/param_error.hpp"

namespace hsim::ship {

enum Dof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };
inline constexpr int kDofs = 6;
inline constexpr const char* kDofNames[kDofs] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

using Complex = std::complex<double>;

struct RaoTable {
  std::vector<double> omega_radps;  // strictly ascending, > 0
  std::vector<double> heading_deg;  // strictly ascending in [0, 360); a table that ends at <= 180
                                    // is mirrored for port-starboard symmetry (sway, roll, yaw change sign)
  // value[dof][i_omega * heading_deg.size() + i_heading]
  std::array<std::vector<Complex>, kDofs> value;

  // Bilinear in (omega, heading) on the real and imaginary parts (not on
  // amplitude and phase, which would misbehave where the phase wraps).
  // Below the first frequency the first row is used; above the last, zero.
  Complex at(int dof, double omega_radps, double heading_deg_in) const noexcept;
  // Empty if usable, else what is wrong.
  common::Validation validate() const;
  bool half_plane() const noexcept { return !heading_deg.empty() && heading_deg.back() <= 180.0 + 1e-9; }
};

// Main dimensions used by the closed-form RAOs.
struct HullParticulars {
  double length_pp_m = 135.0;
  double beam_m = 19.7;
  double draught_m = 5.0;
  double block_coefficient = 0.49;
};

// Closed-form zero-speed RAOs (see README, "RAOs from main dimensions"):
//  heave, pitch: Jensen, Mansour & Olsen (2004), "Estimation of ship motions
//    using closed-form expressions", Ocean Engineering 31, 61-85: a
//    homogeneous box barge of length L, draught T and beam C_B B, strip
//    theory with the 2-D wave-amplitude damping ratio A, Smith correction
//    kappa = exp(-k_e T), added mass equal to the displaced mass;
//  surge, sway, yaw: the long-wave (Froude-Krylov, particle-following)
//    approximation averaged over the hull's length, beam and draught;
//  roll: not filled here (the roll oscillator supplies it; see
//    roll_excitation and RollOscillator).
Complex closed_form_rao(const HullParticulars& h, int dof, double omega_radps, double heading_deg) noexcept;

// Equivalent wave slope for roll (rad per metre of wave amplitude): the
// transverse slope of the best-fit plane through the wave surface over the
// waterplane, attenuated with depth over the draught; the static roll a
// long wave would give. Roll moment = C44 * this.
Complex roll_excitation(const HullParticulars& h, double omega_radps, double heading_deg) noexcept;

// 1-DOF roll: (I44 + A44) phi'' + B44 phi' + C44 phi = C44 * excitation.
struct RollOscillator {
  double inertia_kgm2 = 0.0;      // I44 + A44
  double stiffness_Nmprad = 0.0;  // C44 = rho g V GM
  double damping_Nmsprad = 0.0;   // B44 = 2 zeta sqrt(C44 (I44 + A44))
  double natural_period_s() const noexcept;
  double damping_ratio() const noexcept;
  // phi / excitation at encounter frequency omega_e (>= 0).
  Complex response(double omega_e_radps) const noexcept;
};

// A table on the given grid from the closed forms (roll from the oscillator at zero speed).
RaoTable make_closed_form_table(const HullParticulars& h, const RollOscillator& roll,
                                const std::vector<double>& omega_radps, const std::vector<double>& heading_deg);

}  // namespace hsim::ship
