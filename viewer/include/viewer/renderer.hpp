#pragma once
// The world in OpenGL 3.3 core (through libepoxy): sky and horizon, the sea
// displaced by the ship's wave components, the frigate on its 6-DOF pose
// with the deck and its cue light, the helicopter with each blade at its
// azimuth and flap, and fog. Needs a current GL context; never allocates or
// builds a shader once constructed (set_scene uploads new meshes).
#include <cstdint>
#include <memory>
#include <vector>

#include "hal/visual/visual_frame.hpp"
#include "hal/visual/visual_scene.hpp"
#include "viewer/meshes.hpp"
#include "viewer/sea_surface.hpp"
#include "viewer/view.hpp"

namespace hsim::viewer {

struct DrawOptions {
  double visibility_m = 20000.0;  // fog: 5 % contrast left at this distance (meteorological visibility)
  bool draw_body = true;          // the fuselage (off from the pilot's seat: the view is through the canopy)
  double near_m = 0.3;
  double far_m = 40000.0;
};

class Renderer {
 public:
  Renderer();  // compiles the shaders; throws std::runtime_error with the GL log on failure
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // A new scene: meshes and sea rebuilt (allocates; on a scene change only).
  void set_scene(const hal::VisualScene& scene, std::size_t sea_components = SeaSurface::kMaxComponents);
  bool has_scene() const noexcept { return has_scene_; }
  const SeaSurface& sea() const noexcept { return sea_; }

  // Draws into the bound framebuffer's viewport (x, y, w, h) with the
  // projection `proj` (vertical fov and aspect, or an XR eye's).
  void draw(const hal::VisualFrame& f, const Camera& cam, const Mat4f& proj, const DrawOptions& o) noexcept;

 private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  SeaSurface sea_;
  SeaSurface::Uniforms sea_uniforms_{};
  bool has_scene_ = false;
  int blades_ = 0;
  int tail_blades_ = 0;
  bool clockwise_ = false;
  hal::VisualSceneAircraft heli_{};
};

// An offscreen colour + depth target of a fixed size (tests, screenshots,
// OpenXR-less stereo), read back as RGBA rows from the top.
class Framebuffer {
 public:
  Framebuffer(int width, int height);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;
  void bind() const noexcept;
  static void bind_default() noexcept;
  int width() const noexcept { return w_; }
  int height() const noexcept { return h_; }
  std::vector<std::uint8_t> read_rgba() const;  // width * height * 4, first row = top of the image

 private:
  int w_, h_;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

// Reads the bound framebuffer's w x h pixels (rows from the top).
std::vector<std::uint8_t> read_pixels(int width, int height);
// Writes RGBA rows (from the top) as a PNG; false on failure.
bool write_png(const char* path, int width, int height, const std::vector<std::uint8_t>& rgba);

}  // namespace hsim::viewer
