#pragma once
// One frequency sweep of the helicopter model from trim, as a flight-test
// sweep is flown: a logarithmic chirp on one inceptor (models/hq Chirp),
// the aircraft kept near trim by a sweep pilot (low-gain attitude holds on
// every axis, the on-axis one well below the frequencies of interest), the
// AFCS's SAS on or off, and the aircraft file's control system (servos,
// swashplate) with any added transport delay between the cockpit and the
// rest. The frequency response is then estimated from the on-axis inceptor
// as it moved (chirp plus the pilot's corrections) to the response, so the
// corrections do not bias it.
#include <optional>
#include <string>
#include <vector>

#include "afcs/afcs.hpp"
#include "control_system/control_system.hpp"
#include "heli/model.hpp"
#include "heli/trim.hpp"
#include "hq/chirp.hpp"

namespace hsim::app::hq {

enum class SweepAxis { kPitch, kRoll, kYaw, kHeave };
const char* to_string(SweepAxis a) noexcept;

struct SweepSpec {
  SweepAxis axis = SweepAxis::kPitch;
  bool sas = true;
  // The aircraft's control system (nullopt: the rigging's angles to the
  // blades directly), and a delay added between the cockpit and the AFCS
  // and mix, in whole ticks.
  std::optional<control_system::ControlSystemParams> control_system;
  std::size_t added_delay_ticks = 0;
  hsim::hq::Chirp chirp;  // its amplitude in inceptor units (fraction of travel)
  double hold_s = 3.0;    // trim held before and after the chirp
};

struct SweepRecord {
  double dt_s = 0.0;                 // of the samples below
  std::vector<double> input;         // on-axis inceptor from trim, % of travel, signed so the response is positive
  std::vector<double> response;      // pitch and roll attitude, heading (deg); climb rate (m/s) for heave
  std::vector<double> off_axis;      // roll for a pitch sweep, pitch for a roll sweep (deg); else empty
  double worst_excursion_deg = 0.0;  // of the attitudes from trim, the largest
  std::string failure;               // the model stopped (its status), or empty
};

SweepRecord fly_sweep(const heli::Model& model, const heli::TrimResult& trim, const heli::TrimTarget& target,
                      const afcs::Params& afcs_params, const SweepSpec& spec, double dt_s);

}  // namespace hsim::app::hq
