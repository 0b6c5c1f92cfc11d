#pragma once
// Per-axis calibration: raw device units -> normalised axis value.
//
//   centred axis (cyclic, pedals): min -> -1, centre -> 0, max -> +1, piecewise
//     linear so an off-centre mechanical neutral still reads exactly 0.
//   unipolar axis (collective):   min -> 0, max -> 1.
// Then, in this order: dead band around the centre (a fraction of the half
// range; the output is rescaled so it stays continuous: no jump at the band's
// edge), curve (cubic expo, y = (1 - c) x + c x^3, which keeps the slope at
// full deflection equal to 1 + 2c), inversion, clamping to the range.
#include <string>

namespace hsim::hal {

struct Calibration {
  double min = -1.0;      // raw value at full negative (or bottom) deflection
  double centre = 0.0;    // raw value at mechanical neutral (centred axes only)
  double max = 1.0;       // raw value at full positive (or top) deflection
  bool centred = true;    // false for a unipolar axis (collective)
  double deadband = 0.0;  // 0..0.5 of the half range; default 0 (no dead band)
  double curve = 0.0;     // 0..1 cubic expo; 0 = linear
  bool invert = false;
  bool from_device = true;  // true: min/centre/max not configured, take the device's reported range

  // Raw -> normalised, in [-1, 1] (centred) or [0, 1] (unipolar). `raw` must be finite.
  double apply(double raw) const noexcept;
  // Empty if consistent, else what is wrong ("min must be < centre < max").
  std::string check() const;
  // Sets min/max from a device range, centre halfway (used when from_device).
  void take_device_range(double lo, double hi) noexcept;
};

}  // namespace hsim::hal
