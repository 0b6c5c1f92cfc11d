#include "flight/instructed.hpp"

#include <type_traits>

#include "mission/ship_relative.hpp"

namespace hsim::flight {

using frames::Vec3;

void Instructed::apply(const IosCommand& c, const mission::Stick& stick_flown, int engine_count) noexcept {
  if (const auto* w = std::get_if<cmd::Wind>(&c.what)) {
    wind_target_ = mission::wind_ned_mps(w->from_deg, w->speed_kt);
    return;
  }
  if (const auto* a = std::get_if<cmd::Afcs>(&c.what)) {
    afcs_modes_ = a->modes | kAfcsSetByIos;
    return;
  }
  const auto* f = std::get_if<cmd::Fail>(&c.what);
  if (f == nullptr) return;
  const bool on = f->active;
  const auto bit = [on](auto& mask, unsigned n) {
    using M = std::remove_reference_t<decltype(mask)>;
    mask = on ? static_cast<M>(mask | (1U << n)) : static_cast<M>(mask & ~(1U << n));
  };
  switch (f->which) {
    case Failure::kEngine: bit(failures_.engines, static_cast<unsigned>(f->index) - 1U); break;
    case Failure::kAllEngines: failures_.engines = on ? (1U << engine_count) - 1U : 0U; break;
    case Failure::kSas: failures_.sas = on; break;
    case Failure::kTailRotorDrive: failures_.tail_rotor_drive = on; break;
    case Failure::kInceptor: {
      const auto axis = static_cast<unsigned>(f->index);
      if (on) held_stick_[axis] = stick_flown[axis];
      bit(failures_.inceptor_axes, axis);
      break;
    }
    case Failure::kCount: break;
  }
}

const Vec3& Instructed::step_wind(double dt_s) noexcept {
  if (wind_target_ != wind_) {
    const Vec3 d = wind_target_ - wind_;
    const double step = kWindRate_mps2 * dt_s;
    wind_ = d.norm() <= step ? wind_target_ : Vec3(wind_ + d.normalized() * step);
  }
  return wind_;
}

void Instructed::hold_failed_axes(mission::Stick& stick) const noexcept {
  if (failures_.inceptor_axes == 0) return;
  for (std::size_t a = 0; a < held_stick_.size(); ++a) {
    if (((failures_.inceptor_axes >> a) & 1U) != 0) stick[a] = held_stick_[a];
  }
}

void place_restart(const Restart& r, const ship::ShipState& ss, const Vec3& spot, double wheel_z_m,
                   heli::State& s) noexcept {
  const frames::Quat qh(Eigen::AngleAxisd(ss.heading_rad, Vec3::UnitZ()));
  Vec3 p = Vec3(ss.north_m, ss.east_m, 0.0) + qh * Vec3(spot.x() + r.rel_x_m, spot.y() + r.rel_y_m, 0.0);
  p.z() = spot.z() - r.height_m - wheel_z_m;
  common::BodyKinematics& b = s.body;
  b.position_ned_m = p;
  b.velocity_ned_mps = Vec3(r.velocity_ned_mps[0], r.velocity_ned_mps[1], r.velocity_ned_mps[2]);
  b.q_world_body = frames::Quat(r.q_world_body[0], r.q_world_body[1], r.q_world_body[2], r.q_world_body[3]);
  b.omega_body_radps = Vec3(r.omega_body_radps[0], r.omega_body_radps[1], r.omega_body_radps[2]);
  s.rotor = r.rotor;
}

}  // namespace hsim::flight
