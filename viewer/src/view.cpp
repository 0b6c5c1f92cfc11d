#include "viewer/view.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

namespace hsim::viewer {

namespace {
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

double le_f64(const std::byte* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint64_t>(p[i]);
  return std::bit_cast<double>(v);
}

// Yaw (about z down), then pitch (about y right), then roll (about x forward), FRD.
Quat euler321(double yaw, double pitch, double roll) noexcept {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY())) *
         Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
}
}  // namespace

const char* to_string(ViewMode v) noexcept {
  switch (v) {
    case ViewMode::kCockpit: return "cockpit";
    case ViewMode::kChase: return "chase";
    case ViewMode::kDeck: return "deck";
  }
  return "?";
}

bool parse_view_mode(std::string_view t, ViewMode& out) noexcept {
  if (t == "cockpit")
    out = ViewMode::kCockpit;
  else if (t == "chase")
    out = ViewMode::kChase;
  else if (t == "deck")
    out = ViewMode::kDeck;
  else
    return false;
  return true;
}

bool decode_opentrack(const std::byte* data, std::size_t size, HeadPose& out) noexcept {
  if (size != kOpentrackBytes) return false;
  double v[6];
  for (int i = 0; i < 6; ++i) {
    v[i] = le_f64(data + 8 * i);
    if (!std::isfinite(v[i])) return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > 100.0 || std::abs(v[i + 3]) > 180.0) return false;
  }
  out = {v[0], v[1], v[2], v[3], v[4], v[5]};
  return true;
}

Quat quat_of(const std::array<double, 4>& q) noexcept {
  Quat r(q[0], q[1], q[2], q[3]);
  const double n = r.norm();
  if (!(n > 1e-9) || !std::isfinite(n)) return Quat::Identity();
  r.coeffs() /= n;
  return r;
}

Camera look_at(const Vec3& eye, const Vec3& target) noexcept {
  Camera c;
  c.eye_ned = eye;
  Vec3 x = target - eye;
  if (!(x.norm() > 1e-9)) x = Vec3::UnitX();
  x.normalize();
  Vec3 y = Vec3::UnitZ().cross(x);         // right = down x forward
  if (y.norm() < 1e-9) y = Vec3::UnitY();  // looking straight up or down
  y.normalize();
  const Vec3 z = x.cross(y);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  c.q_world_cam = Quat(r);
  return c;
}

Camera view_camera(const hal::VisualFrame& f, const hal::VisualScene& scene, const ViewInput& in) noexcept {
  const Vec3 p_heli = vec_of(f.heli.position_ned_m);
  const Quat q_wb = quat_of(f.heli.q_world_body);
  switch (in.mode) {
    case ViewMode::kCockpit: {
      const HeadPose& h = in.head;
      // Seat axes x right, y up, z back -> body FRD (x forward, y right, z down).
      const Vec3 head_body(-h.z_cm * 0.01, h.x_cm * 0.01, -h.y_cm * 0.01);
      Camera c;
      c.eye_ned = p_heli + q_wb * (vec_of(scene.heli.pilot_eye_body_m) + head_body);
      c.q_world_cam = q_wb * euler321(h.yaw_deg * kRadPerDeg, h.pitch_deg * kRadPerDeg, h.roll_deg * kRadPerDeg);
      c.q_world_cam.normalize();
      return c;
    }
    case ViewMode::kChase: {
      // Behind the helicopter along its heading and a little above, turned by the orbit.
      const double yaw = f.heli.yaw_rad + in.orbit_yaw_deg * kRadPerDeg;
      const double el = (12.0 + in.orbit_pitch_deg) * kRadPerDeg;
      const double d = in.chase_distance_m;
      const Vec3 back(-std::cos(yaw) * std::cos(el) * d, -std::sin(yaw) * std::cos(el) * d, -std::sin(el) * d);
      return look_at(p_heli + back, p_heli);
    }
    case ViewMode::kDeck: {
      // The deck officer at the starboard forward corner of the flight deck,
      // eyes 1.8 m over it, watching the helicopter.
      const Quat q_ws = quat_of(f.ship.q_world_ship);
      const hal::VisualSceneShip& s = scene.ship;
      const Vec3 at_ship = vec_of(s.spot_ship_m) + Vec3(s.deck_x_fwd_m - 3.0, s.deck_half_width_m - 1.5, -1.8);
      const Vec3 eye = vec_of(f.ship.position_ned_m) + q_ws * at_ship;
      Camera c = look_at(eye, p_heli);
      c.q_world_cam = c.q_world_cam * euler321(in.orbit_yaw_deg * kRadPerDeg, in.orbit_pitch_deg * kRadPerDeg, 0.0);
      return c;
    }
  }
  return {};
}

Mat4f perspective(double fovy, double aspect, double n, double f) noexcept {
  const double t = std::tan(fovy / 2.0);
  return perspective_fov(-std::atan(t * aspect), std::atan(t * aspect), fovy / 2.0, -fovy / 2.0, n, f);
}

Mat4f perspective_fov(double left, double right, double up, double down, double n, double f) noexcept {
  const double l = std::tan(left), r = std::tan(right), u = std::tan(up), d = std::tan(down);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 / (r - l);
  m(0, 2) = (r + l) / (r - l);
  m(1, 1) = 2.0 / (u - d);
  m(1, 2) = (u + d) / (u - d);
  m(2, 2) = -(f + n) / (f - n);
  m(2, 3) = -2.0 * f * n / (f - n);
  m(3, 2) = -1.0;
  return m.cast<float>();
}

Mat4f view_rotation(const Camera& c) noexcept {
  // Camera FRD -> GL eye: x_gl = y_frd, y_gl = -z_frd, z_gl = -x_frd.
  Eigen::Matrix3d frd_to_gl;
  frd_to_gl << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  const Eigen::Matrix3d r = frd_to_gl * c.q_world_cam.toRotationMatrix().transpose();
  Mat4f m = Mat4f::Identity();
  m.topLeftCorner<3, 3>() = r.cast<float>();
  return m;
}

bool project(const Mat4f& proj, const Camera& c, const Vec3& p, int w, int h, double& px, double& py) noexcept {
  const Eigen::Vector4d rel((p - c.eye_ned).x(), (p - c.eye_ned).y(), (p - c.eye_ned).z(), 1.0);
  const Eigen::Vector4d clip = proj.cast<double>() * view_rotation(c).cast<double>() * rel;
  if (!(clip.w() > 1e-9)) return false;
  px = (clip.x() / clip.w() * 0.5 + 0.5) * w;
  py = (0.5 - clip.y() / clip.w() * 0.5) * h;
  return true;
}

}  // namespace hsim::viewer
