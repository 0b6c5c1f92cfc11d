#pragma once
// The OpenXR path: with a runtime present, an instance and a system for a
// head-mounted display; with none (Debian 12 ships the loader, no runtime),
// one clear line and the desktop window instead.
#include <array>
#include <string>

#include "viewer/view.hpp"

namespace hsim::viewer {

struct XrProbe {
  bool available = false;
  std::string runtime;  // runtime name and version when available
  std::string reason;   // why not, in one line, when not
};
// Creates (and destroys) an OpenXR instance with XR_KHR_opengl_enable and
// asks for a head-mounted display.
XrProbe probe_openxr();

// An eye's camera from the head camera and the eye's pose relative to the
// head in OpenXR's view space (x right, y up, -z forward; metres; a unit
// quaternion w, x, y, z).
Camera xr_eye_camera(const Camera& head, const std::array<double, 3>& eye_position_xr,
                     const std::array<double, 4>& eye_orientation_xr) noexcept;

}  // namespace hsim::viewer
