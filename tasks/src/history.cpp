#include "tasks/history.hpp"

#include "common/units.hpp"

namespace hsim::tasks {

const char* HistoryRow::csv_header() {
  return "t_s,north_m,east_m,down_m,rel_x_m,rel_y_m,rel_z_m,rel_vx_mps,rel_vy_mps,rel_vz_mps,wheel_height_m,"
         "roll_deg,pitch_deg,heading_deg,p_degps,q_degps,r_degps,airspeed_kt,climb_mps,"
         "ctl_lon,ctl_lat,ctl_col,ctl_ped,pilot_lon,pilot_lat,pilot_col,pilot_ped,"
         "sas_lon,sas_lat,sas_col,sas_ped,trim_lon,trim_lat,trim_col,trim_ped,"
         "theta0_deg,theta1c_deg,theta1s_deg,tail_deg,power_kW,torque_kNm,rotor_radps,"
         "ship_north_m,ship_east_m,ship_heading_deg,ship_speed_kt,ship_roll_deg,ship_pitch_deg,ship_heave_m,"
         "deck_roll_deg,deck_pitch_deg,deck_heave_rate_mps,deck_energy_index,deck_cue,legs_on_deck,pilot_phase,human_in_control,ios_seq";
}

void HistoryRow::write_csv(std::FILE* f) const {
  constexpr double d = units::kDegPerRad;
  std::fprintf(f,
               "%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
               "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.2f,%.3f,"
               "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.3f,%.3f,%.3f,%.3f,%.1f,%.2f,%.3f,"
               "%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,"
               "%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%d,%u",
               s.t_s, s.pos_ned_m[0], s.pos_ned_m[1], s.pos_ned_m[2], s.rel_pos_m[0], s.rel_pos_m[1], s.rel_pos_m[2],
               s.rel_vel_mps[0], s.rel_vel_mps[1], s.rel_vel_mps[2], s.wheel_height_over_deck_m, s.roll_rad * d,
               s.pitch_rad * d, s.heading_rad * d, s.omega_body_radps[0] * d, s.omega_body_radps[1] * d,
               s.omega_body_radps[2] * d, units::mps_to_kt(s.airspeed_mps), s.climb_rate_mps, s.controls[0],
               s.controls[1], s.controls[2], s.controls[3], s.pilot_stick[0], s.pilot_stick[1], s.pilot_stick[2],
               s.pilot_stick[3], s.afcs_series[0], s.afcs_series[1], s.afcs_series[2], s.afcs_series[3], s.afcs_trim[0],
               s.afcs_trim[1], s.afcs_trim[2], s.afcs_trim[3], s.blade_angles_rad[0] * d, s.blade_angles_rad[1] * d,
               s.blade_angles_rad[2] * d, s.blade_angles_rad[3] * d, s.total_power_W / 1e3, s.main_torque_Nm / 1e3,
               s.rotor_speed_radps, s.ship_pos_ned_m[0], s.ship_pos_ned_m[1], s.ship_heading_rad * d,
               units::mps_to_kt(s.ship_speed_mps), s.ship_roll_rad * d, s.ship_pitch_rad * d, s.ship_heave_m,
               s.deck_roll_deg, s.deck_pitch_deg, s.deck_heave_rate_mps, s.deck_energy_index, static_cast<int>(s.deck_cue),
               s.legs_on_deck, s.pilot_phase, s.human_in_control ? 1 : 0, static_cast<unsigned>(s.ios_seq));
}

}  // namespace hsim::tasks
