#pragma once
// Stewart platform kinematics. Inverse: platform pose -> six joint-to-joint
// actuator lengths, l_i = | p0 + p + R(pose) b_i - a_i |. Forward: Newton's
// method on the six lengths with the analytic Jacobian (row i = [u_i^T,
// (R b_i x u_i)^T], u_i the unit leg vector), small-rotation updates.
#include <array>

#include "motion/params.hpp"
#include "motion/washout.hpp"

namespace hsim::motion {

using Lengths = std::array<double, 6>;

class StewartKinematics {
 public:
  explicit StewartKinematics(const StewartGeometry& g) noexcept : g_(g) {}
  Lengths inverse(const PlatformPose& pose) const noexcept;
  Lengths neutral_lengths() const noexcept { return inverse(PlatformPose{}); }

  struct ForwardResult {
    PlatformPose pose;
    int iterations = 0;
    double residual_m = 0.0;  // max |l_i(pose) - l_i|
    bool converged = false;
  };
  // Starts from `guess` (the previous solution in a loop, neutral otherwise).
  ForwardResult forward(const Lengths& lengths, const PlatformPose& guess = {}, int max_iterations = 30,
                        double tolerance_m = 1e-12) const noexcept;
  const StewartGeometry& geometry() const noexcept { return g_; }

 private:
  StewartGeometry g_;
};

frames::Quat quat_of(const PlatformPose& pose) noexcept;

}  // namespace hsim::motion
