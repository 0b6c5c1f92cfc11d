#include "contact/contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hsim::contact {

using frames::Mat3;

namespace {

constexpr double kGravity_mps2 = 9.80665;

// g(e; chi) = ln((1 + chi) / (1 - chi e)) - chi (1 + e). For the force law
// K d^n (1 + chi d'/v0) separating variables gives u du / (1 + chi u) =
// -(K / m v0^2) d^n dd with u = d'/v0; integrating over the whole contact
// (d from 0 back to 0, u from 1 to -e) the right side vanishes, so
// integral_{-e}^{1} u / (1 + chi u) du = 0, which is g = 0.
double restitution_residual(double chi, double e) noexcept {
  return std::log1p(chi) - std::log1p(-chi * e) - chi * (1.0 + e);
}

bool finite3(const Vec3& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

bool finite_quat(const frames::Quat& q) noexcept {
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) &&
         q.squaredNorm() > 1e-12;
}

}  // namespace

double flores_hysteresis_factor(double restitution) noexcept { return 8.0 * (1.0 - restitution) / (5.0 * restitution); }

double exact_hysteresis_factor(double restitution) noexcept {
  const double e = restitution;
  if (!(e > 0.0) || e >= 1.0) return 0.0;
  double lo = 1e-9;                       // residual < 0 just above chi = 0
  double hi = (1.0 / e) * (1.0 - 1e-15);  // residual -> +inf at chi = 1 / e
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (restitution_residual(mid, e) < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double effective_restitution(double chi) noexcept {
  if (!(chi > 0.0)) return 1.0;
  double lo = 0.0;  // residual = ln(1 + chi) - chi < 0
  double hi = std::min(1.0, (1.0 / chi) * (1.0 - 1e-15));
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (restitution_residual(chi, mid) < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double stiffness_from_static(double static_load_N, double static_deflection_m) noexcept {
  return static_load_N / std::pow(static_deflection_m, kForceExponent);
}

double LegParams::hysteresis_factor() const noexcept {
  return hysteresis == Hysteresis::kExact ? exact_hysteresis_factor(restitution)
                                          : flores_hysteresis_factor(restitution);
}

double LegParams::static_deflection_m() const noexcept {
  return std::pow(static_load_N / stiffness_N_per_m1p5, 1.0 / kForceExponent);
}

const char* to_string(ContactStatus s) noexcept {
  switch (s) {
    case ContactStatus::kOk: return "ok";
    case ContactStatus::kNonFiniteBody: return "body state not finite";
    case ContactStatus::kNonFiniteDeck: return "deck state not finite";
    case ContactStatus::kNonFiniteSurface: return "surface height not finite";
    case ContactStatus::kBadStep: return "dt not finite or not in (0, 1] s";
    case ContactStatus::kDiverged: return "contact force not finite";
  }
  return "unknown";
}

ContactModel::ContactModel(const std::vector<LegParams>& legs, ContactOptions options) : options_(options) {
  if (legs.empty() || legs.size() > kMaxLegs) {
    throw std::invalid_argument("contact: need 1 to " + std::to_string(kMaxLegs) + " legs (got " +
                                std::to_string(legs.size()) + ")");
  }
  if (!(options.max_substep_s >= 0.0) || !std::isfinite(options.max_substep_s)) {
    throw std::invalid_argument("contact: max_substep_s must be >= 0");
  }
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const LegParams& p = legs[i];
    const auto bad = [&](const char* what) { throw std::invalid_argument("contact: leg '" + p.name + "': " + what); };
    if (!finite3(p.position_body_m)) bad("position not finite");
    if (!(p.stiffness_N_per_m1p5 > 0.0) || !std::isfinite(p.stiffness_N_per_m1p5)) bad("stiffness must be > 0");
    if (!(p.static_load_N > 0.0) || !std::isfinite(p.static_load_N)) bad("static load must be > 0");
    if (!(p.restitution > 0.0 && p.restitution <= 1.0)) bad("restitution must be in (0, 1]");
    if (!(p.rolling_friction >= 0.0 && p.braked_friction >= 0.0 && p.side_friction >= 0.0)) {
      bad("friction coefficients must be >= 0");
    }
    if (p.braked_friction < p.rolling_friction) bad("braked friction below rolling friction");
    if (!(p.tangential_stiffness_N_per_m > 0.0)) bad("tangential stiffness must be > 0");
    if (!(p.tangential_damping_Ns_per_m >= 0.0)) bad("tangential damping must be >= 0");
    if (!(p.impact_speed_floor_mps > 0.0)) bad("impact speed floor must be > 0");
    if (!(p.max_entry_depth_m > 0.0)) bad("max entry depth must be > 0");
    if (!(p.initial_recovery_mps > 0.0)) bad("initial recovery rate must be > 0");
    legs_[i] = p;
    chi_[i] = p.hysteresis_factor();
    heading_body_[i] = Vec3(std::cos(p.wheel_heading_rad), std::sin(p.wheel_heading_rad), 0.0);
    static_deflection_m_[i] = p.static_deflection_m();
  }
  count_ = legs.size();
}

double ContactModel::max_contact_frequency_radps() const noexcept {
  double w = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    // dF/dd = 1.5 K d^0.5 = 1.5 W / d_static at the static point; m = W / g.
    w = std::max(w, std::sqrt(kForceExponent * kGravity_mps2 / static_deflection_m_[i]));
  }
  return w;
}

ContactResult ContactModel::evaluate(ContactState& state, const common::BodyKinematics& body,
                                     const common::DeckState& deck, const Surface& ground_or_sea,
                                     double dt_s) const noexcept {
  ContactResult out;
  out.leg_count = count_;
  if (!finite3(body.position_ned_m) || !finite3(body.velocity_ned_mps) || !finite_quat(body.q_world_body) ||
      !finite3(body.omega_body_radps)) {
    out.status = ContactStatus::kNonFiniteBody;
    return out;
  }
  if (!finite3(deck.spot_position_ned_m) || !finite3(deck.spot_velocity_ned_mps) ||
      !finite3(deck.spot_acceleration_ned_mps2) || !finite3(deck.omega_world_radps) ||
      !finite_quat(deck.q_world_deck) || !std::isfinite(deck.x_aft_m) || !std::isfinite(deck.x_fwd_m) ||
      !std::isfinite(deck.half_width_m)) {
    out.status = ContactStatus::kNonFiniteDeck;
    return out;
  }
  if (!std::isfinite(ground_or_sea.z_ned_m)) {
    out.status = ContactStatus::kNonFiniteSurface;
    return out;
  }
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || dt_s > 1.0) {
    out.status = ContactStatus::kBadStep;
    return out;
  }

  ContactState next = state;  // committed only if every force is finite
  const bool first = !state.initialised;
  const double n_sub_real = options_.max_substep_s > 0.0 ? std::ceil(dt_s / options_.max_substep_s - 1e-9) : 1.0;
  const int n_sub = n_sub_real < 1.0 ? 1 : (n_sub_real > 1000.0 ? 1000 : static_cast<int>(n_sub_real));
  const double h = dt_s / n_sub;
  const double w_sub = h / dt_s;
  out.substeps = static_cast<std::size_t>(n_sub);

  const Mat3 R_wb = body.q_world_body.normalized().toRotationMatrix();
  const Vec3 omega_w = R_wb * body.omega_body_radps;
  const Mat3 R_wd = deck.q_world_deck.normalized().toRotationMatrix();
  const Vec3 n_down_deck0 = R_wd.col(2);
  const Vec3& s0 = deck.spot_position_ned_m;
  const Vec3& vs = deck.spot_velocity_ned_mps;
  const Vec3& as = deck.spot_acceleration_ned_mps2;
  const Vec3& wd = deck.omega_world_radps;
  const bool has_plane = ground_or_sea.kind == SurfaceKind::kLand || ground_or_sea.kind == SurfaceKind::kSea;

  Vec3 total_world = Vec3::Zero();
  Vec3 moment_body = Vec3::Zero();

  for (std::size_t i = 0; i < count_; ++i) {
    const LegParams& p = legs_[i];
    LegContactState& ls = next.legs[i];
    LegResult& lr = out.legs[i];

    Vec3 r_w;
    r_w.noalias() = R_wb * p.position_body_m;
    const Vec3 p0 = body.position_ned_m + r_w;
    const Vec3 v_p = body.velocity_ned_mps + omega_w.cross(r_w);
    Vec3 d_w;
    d_w.noalias() = R_wb * heading_body_[i];

    // Cheap rejection: neither surface can be reached within this step.
    if (ls.on == SurfaceKind::kNone) {
      const Vec3 c0 = R_wd.transpose() * (p0 - s0);
      const Vec3 v_rel0 = v_p - deck.velocity_at(p0);
      const double reach_deck =
          c0.z() + std::abs(n_down_deck0.dot(v_rel0)) * dt_s + 0.5 * as.norm() * dt_s * dt_s + 1e-3;
      const double reach_plane = p0.z() - ground_or_sea.z_ned_m + std::abs(v_p.z()) * dt_s + 1e-3;
      if (reach_deck <= 0.0 && (!has_plane || reach_plane <= 0.0)) {
        ls = LegContactState{};
        continue;
      }
    }

    Vec3 force_sum = Vec3::Zero();
    double normal_sum = 0.0;
    bool touchdown = false;
    double last_pen = 0.0, last_rate = 0.0, last_vt = 0.0;

    for (int k = 0; k < n_sub; ++k) {
      const double tau = k * h;  // start of the sub-step: k = 0 is the given state
      // Extrapolated geometry (README): the body moves with its velocity at t,
      // the deck with its velocity and acceleration, rotations to first order.
      const Vec3 pt = p0 + v_p * tau;
      const Vec3 spot = s0 + vs * tau + as * (0.5 * tau * tau);
      const Vec3 rel = pt - spot;
      const Vec3 rel_back = rel - wd.cross(rel) * tau;
      Vec3 c;
      c.noalias() = R_wd.transpose() * rel_back;
      const bool inside = deck.inside(c);

      SurfaceKind cand = SurfaceKind::kNone;
      double pen = 0.0;
      Vec3 n_down = Vec3::UnitZ();
      Vec3 v_rel = v_p;
      if (inside) {
        const double pen_deck = c.z();
        const bool continuing = ls.on == SurfaceKind::kDeck;
        if (continuing || (pen_deck > 0.0 && (first || pen_deck <= p.max_entry_depth_m))) {
          cand = SurfaceKind::kDeck;
          pen = pen_deck;
          n_down = (n_down_deck0 + wd.cross(n_down_deck0) * tau).normalized();
          v_rel = v_p - (vs + as * tau + wd.cross(rel));
        }
      }
      if (cand == SurfaceKind::kNone && has_plane) {
        const double pen_plane = pt.z() - ground_or_sea.z_ned_m;
        const bool continuing = ls.on == ground_or_sea.kind;
        if (continuing || (pen_plane > 0.0 && (first || pen_plane <= p.max_entry_depth_m))) {
          cand = ground_or_sea.kind;
          pen = pen_plane;
          n_down = Vec3::UnitZ();
          v_rel = v_p;
        }
      }

      const double rate = n_down.dot(v_rel);
      const Vec3 v_t = v_rel - n_down * rate;
      if (cand != SurfaceKind::kNone && ls.on != cand) {
        if (pen <= 0.0) {
          cand = SurfaceKind::kNone;
        } else {
          // A new contact event: latch the approach speed.
          const bool init_offset = first;
          ls = LegContactState{};
          ls.on = cand;
          ls.impact_speed_mps = std::max(rate, p.impact_speed_floor_mps);
          ls.touchdown_normal_speed_mps = rate;
          ls.touchdown_tangential_speed_mps = v_t.norm();
          ls.penetration_offset_m = init_offset ? std::max(0.0, pen - static_deflection_m_[i]) : 0.0;
          touchdown = true;
        }
      }
      if (cand == SurfaceKind::kNone) {
        ls = LegContactState{};
        last_pen = 0.0;
        last_rate = rate;
        last_vt = 0.0;
        continue;
      }

      ls.penetration_offset_m = std::max(0.0, ls.penetration_offset_m - p.initial_recovery_mps * h);
      const double pen_eff = pen - ls.penetration_offset_m;
      if (pen_eff <= 0.0) {
        if (ls.penetration_offset_m > 0.0) {  // still recovering an initial penetration: no force yet
          last_pen = 0.0;
          last_rate = rate;
          last_vt = v_t.norm();
          continue;
        }
        ls = LegContactState{};  // separated
        last_pen = 0.0;
        last_rate = rate;
        last_vt = 0.0;
        continue;
      }

      // Normal force, Flores et al. 2011, never pulling.
      double fn = p.stiffness_N_per_m1p5 * pen_eff * std::sqrt(pen_eff) * (1.0 + chi_[i] * rate / ls.impact_speed_mps);
      fn = std::max(fn, 0.0);

      // Friction: elasto-plastic bristle in wheel axes with an elliptic limit.
      Vec3 e_r = d_w - n_down * n_down.dot(d_w);
      const double e_r_norm = e_r.norm();
      if (e_r_norm > 1e-6)
        e_r /= e_r_norm;
      else
        e_r = (R_wd.col(0) - n_down * n_down.dot(R_wd.col(0))).normalized();
      const Vec3 e_s = n_down.cross(e_r);
      const double u_r = v_t.dot(e_r);
      const double u_s = v_t.dot(e_s);
      const double mu_r = (p.has_brake && next.brakes_on) ? p.braked_friction : p.rolling_friction;
      const double lim_r = mu_r * fn;
      const double lim_s = p.side_friction * fn;
      double z_r = ls.bristle_roll_m + u_r * h;
      double z_s = ls.bristle_side_m + u_s * h;
      double f_r = -p.tangential_stiffness_N_per_m * z_r;
      double f_s = -p.tangential_stiffness_N_per_m * z_s;
      if (lim_r <= 0.0) {
        f_r = 0.0;
        z_r = 0.0;
      }
      if (lim_s <= 0.0) {
        f_s = 0.0;
        z_s = 0.0;
      }
      const auto ellipse = [&](double a, double b) {
        const double xa = lim_r > 0.0 ? a / lim_r : 0.0;
        const double xb = lim_s > 0.0 ? b / lim_s : 0.0;
        return std::sqrt(xa * xa + xb * xb);
      };
      const double s_spring = ellipse(f_r, f_s);
      if (s_spring > 1.0) {
        f_r /= s_spring;
        f_s /= s_spring;
        z_r = -f_r / p.tangential_stiffness_N_per_m;
        z_s = -f_s / p.tangential_stiffness_N_per_m;
        ls.slipping = true;
      } else {
        if (lim_r > 0.0) f_r -= p.tangential_damping_Ns_per_m * u_r;
        if (lim_s > 0.0) f_s -= p.tangential_damping_Ns_per_m * u_s;
        const double s_total = ellipse(f_r, f_s);
        if (s_total > 1.0) {
          f_r /= s_total;
          f_s /= s_total;
        }
        ls.slipping = false;
      }
      ls.bristle_roll_m = z_r;
      ls.bristle_side_m = z_s;

      const Vec3 f = n_down * (-fn) + e_r * f_r + e_s * f_s;
      force_sum += f * w_sub;
      normal_sum += fn * w_sub;
      if (cand == SurfaceKind::kDeck) {
        out.ship_force_world_N -= f * w_sub;
        out.ship_moment_world_Nm -= rel.cross(f) * w_sub;
      }
      last_pen = pen_eff;
      last_rate = rate;
      last_vt = v_t.norm();
    }

    lr.force_world_N = force_sum;
    lr.normal_force_N = normal_sum;
    lr.penetration_m = last_pen;
    lr.penetration_rate_mps = last_rate;
    lr.tangential_speed_mps = last_vt;
    lr.on = ls.on;
    lr.in_contact = ls.on != SurfaceKind::kNone;
    lr.touchdown = touchdown;
    lr.slipping = ls.slipping;
    lr.touchdown_normal_speed_mps = ls.touchdown_normal_speed_mps;
    lr.touchdown_tangential_speed_mps = ls.touchdown_tangential_speed_mps;
    total_world += force_sum;
    Vec3 f_body;
    f_body.noalias() = R_wb.transpose() * force_sum;
    moment_body += p.position_body_m.cross(f_body);
    switch (ls.on) {
      case SurfaceKind::kDeck: ++out.legs_on_deck; break;
      case SurfaceKind::kLand: ++out.legs_on_land; break;
      case SurfaceKind::kSea: ++out.legs_on_sea; break;
      case SurfaceKind::kNone: break;
    }
  }

  out.force_body_N.noalias() = R_wb.transpose() * total_world;
  out.moment_body_Nm = moment_body;
  out.ditching = out.legs_on_sea > 0;
  if (!finite3(out.force_body_N) || !finite3(out.moment_body_Nm) || !finite3(out.ship_force_world_N) ||
      !finite3(out.ship_moment_world_Nm)) {
    ContactResult bad;
    bad.leg_count = count_;
    bad.status = ContactStatus::kDiverged;
    return bad;
  }
  next.initialised = true;
  state = next;
  return out;
}

}  // namespace hsim::contact
