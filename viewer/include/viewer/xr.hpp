#pragma once
// The OpenXR path: with a runtime present, a stereo session on a
// head-mounted display; with none (Debian 12 ships the loader, no runtime),
// one clear line and the desktop window instead.
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "viewer/view.hpp"

namespace hsim::viewer {

// An eye's camera from the head camera and the eye's pose relative to the
// head in OpenXR's view space (x right, y up, -z forward; metres; a unit
// quaternion w, x, y, z).
Camera xr_eye_camera(const Camera& head, const std::array<double, 3>& eye_position_xr,
                     const std::array<double, 4>& eye_orientation_xr) noexcept;

// A stereo session on a head-mounted display: the OpenXR instance, a session
// bound to the window's GLX context (XR_KHR_opengl_enable, Xlib), a LOCAL
// reference space (its origin where the head was when the session began: the
// design eye point), one swapchain per eye. Each frame waits for the
// runtime's timing, locates the eyes, lets the caller draw each eye into its
// swapchain image and submits them as one projection layer.
class XrStereo {
 public:
  // Needs the SDL window's GL context current. Null and `why` (one line) when
  // there is no runtime, no headset, or the runtime refuses the context.
  static std::unique_ptr<XrStereo> open(void* sdl_window, std::string& why);
  ~XrStereo();
  XrStereo(const XrStereo&) = delete;
  XrStereo& operator=(const XrStereo&) = delete;

  // Handles the runtime's events (session state); false once it asks the
  // viewer to stop (exiting, loss pending).
  bool poll();
  bool running() const noexcept { return running_; }
  const std::string& runtime() const noexcept { return runtime_; }
  std::uint64_t frames_submitted() const noexcept { return submitted_; }

  // One frame. `head` is the camera at the design eye point (the
  // helicopter's attitude, no head motion: the headset's pose is added per
  // eye). draw(eye, camera, projection, width, height) runs with that eye's
  // image bound as the framebuffer. False when the runtime had no frame to
  // draw (not running, or not visible).
  using DrawEye = std::function<void(int eye, const Camera& camera, const Mat4f& projection, int width, int height)>;
  bool frame(const Camera& head, double near_m, double far_m, const DrawEye& draw);

 private:
  XrStereo() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string runtime_;
  bool running_ = false;
  std::uint64_t submitted_ = 0;
};

}  // namespace hsim::viewer
