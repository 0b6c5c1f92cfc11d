#pragma once
// The sea the viewer draws: the ship's own sea (ship::Sea built from the
// scene datagram's SeaParams: the same components, phases and directions),
// of which the kComponents most energetic are summed per vertex (a GPU
// cannot afford the ship model's thousands per vertex per frame; the
// fraction of the variance they carry is reported). elevation_m is the
// sum the vertex shader computes, in double, for the tests.
#include <cstddef>
#include <vector>

#include "hal/visual/visual_scene.hpp"
#include "ship/sea.hpp"

namespace hsim::viewer {

class SeaSurface {
 public:
  static constexpr std::size_t kMaxComponents = 256;

  SeaSurface() = default;
  // Builds the sea of the scene (calm: no components). Allocates: not per frame.
  void set(const hal::VisualSceneSea& sea, std::size_t components = kMaxComponents);

  std::size_t size() const noexcept { return idx_.size(); }
  const ship::Sea& sea() const noexcept { return sea_; }
  bool calm() const noexcept { return idx_.empty(); }
  // Variance of the drawn components over the sea's whole variance (1 when calm).
  double variance_fraction() const noexcept { return fraction_; }

  // The drawn elevation (up) at a world point.
  double elevation_m(double north_m, double east_m, double t_s) const noexcept;

  // Per component for the shader: wavenumber vector (north, east) in rad/m,
  // amplitude (m) and the phase omega t + eps - k . origin reduced to
  // [-pi, pi) at time t for vertices given relative to `origin` (computed in
  // double so that neither a long run nor a distant origin loses precision).
  struct Uniforms {
    float k_north[kMaxComponents];
    float k_east[kMaxComponents];
    float amplitude[kMaxComponents];
    float phase[kMaxComponents];
    int count = 0;
  };
  void uniforms(double t_s, double origin_north_m, double origin_east_m, Uniforms& out) const noexcept;

 private:
  ship::Sea sea_;
  std::vector<std::size_t> idx_;  // the drawn components, by falling amplitude
  double fraction_ = 1.0;
};

// ship::SeaParams from the scene datagram's fields.
ship::SeaParams sea_params(const hal::VisualSceneSea& s) noexcept;

}  // namespace hsim::viewer
