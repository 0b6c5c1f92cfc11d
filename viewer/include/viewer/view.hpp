#pragma once
// Where the viewer looks from: the pilot's eye (with the head's pose from a
// tracker or the mouse), a chase camera and the deck officer's (LSO) view,
// as a camera pose in world NED; and the matrices that take the world to an
// OpenGL clip space, camera-relative (positions are subtracted in double
// before they become floats, so a frigate 10 km from the origin draws as
// steadily as one at it). Pure math, no GL: the tests check it directly.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <Eigen/Geometry>

#include "hal/visual/visual_frame.hpp"
#include "hal/visual/visual_scene.hpp"

namespace hsim::viewer {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat4f = Eigen::Matrix4f;

enum class ViewMode : std::uint8_t { kCockpit, kChase, kDeck };
const char* to_string(ViewMode v) noexcept;
bool parse_view_mode(std::string_view text, ViewMode& out) noexcept;

// The head relative to the design eye point, in the pilot's seat: x right,
// y up, z back (cm), yaw right, pitch up, roll right ear down (deg) — the
// axes of opentrack's "UDP over network" output with its default mapping.
struct HeadPose {
  double x_cm = 0.0, y_cm = 0.0, z_cm = 0.0;
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
};
// opentrack "UDP over network": six little-endian doubles x, y, z (cm), yaw,
// pitch, roll (deg), 48 bytes. False (and nothing written) for another size,
// a value that is not finite, a position over 1 m or an angle over 180 deg.
inline constexpr std::size_t kOpentrackBytes = 48;
bool decode_opentrack(const std::byte* data, std::size_t size, HeadPose& out) noexcept;

// A camera: its eye in world NED and the rotation from camera FRD (x along
// the line of sight, y right, z down on the image) to world NED.
struct Camera {
  Vec3 eye_ned = Vec3::Zero();
  Quat q_world_cam = Quat::Identity();
};

// Camera x along target - eye, image "up" as close to world up as it can be.
Camera look_at(const Vec3& eye_ned, const Vec3& target_ned) noexcept;

// The camera of a view for a frame and its scene. `head` moves the cockpit
// eye; `orbit_yaw_deg`/`orbit_pitch_deg` turn the chase and deck views about
// their target (the mouse).
struct ViewInput {
  ViewMode mode = ViewMode::kCockpit;
  HeadPose head{};
  double orbit_yaw_deg = 0.0;
  double orbit_pitch_deg = 0.0;
  double chase_distance_m = 40.0;
};
Camera view_camera(const hal::VisualFrame& f, const hal::VisualScene& scene, const ViewInput& in) noexcept;

// Symmetric perspective (vertical field of view, aspect = width / height).
Mat4f perspective(double fovy_rad, double aspect, double near_m, double far_m) noexcept;
// Asymmetric perspective from the four half-angles of an OpenXR view
// (XrFovf: angleLeft < 0 < angleRight, angleDown < 0 < angleUp).
Mat4f perspective_fov(double left_rad, double right_rad, double up_rad, double down_rad, double near_m,
                      double far_m) noexcept;
// World NED (relative to the camera's eye) -> OpenGL eye space (x right, y up, -z forward).
Mat4f view_rotation(const Camera& c) noexcept;

// Where a world point lands on an image of width x height pixels (x right,
// y down from the top-left corner); false when behind the camera.
bool project(const Mat4f& proj, const Camera& c, const Vec3& p_ned, int width, int height, double& px,
             double& py) noexcept;

// Body quaternion of the frame (w, x, y, z), normalised.
Quat quat_of(const std::array<double, 4>& q) noexcept;
inline Vec3 vec_of(const std::array<double, 3>& v) noexcept { return {v[0], v[1], v[2]}; }

}  // namespace hsim::viewer
