#pragma once
// The control loader as an inceptor source: the stick positions the loader
// reports over HSCL (docs/control-loading.md) become the sample's axes, its
// buttons the trim-release and beep-trim buttons, so that the hub judges them
// like any other inceptor (valid, stale after min(3 report periods, the rig's
// stale_max_ms), failed later). The same object owns the host link, because
// the loader answers to the address the commands come from: commands are
// sent through link() and reports read by poll(), both from one thread (the
// loading task); neither allocates.
//
// Positions are grip travel in metres from the axis centre, signs as the
// sample's (cyclic forward, cyclic right, collective up, right pedal forward
// positive). The mapping to normalised units is linear over each axis's travel
// [min_m, max_m]: -1..+1 (cyclic, pedals) or 0..1 (collective).
#include <array>
#include <cstdint>
#include <string>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "hal/motion/motion_link.hpp"

namespace hsim::hal {

struct LoaderTravel {
  double min_m = -0.1;
  double max_m = 0.1;
};

class LoaderInceptorSource final : public InceptorSource {
 public:
  // `timeout_ns`: the host link's own loss timeout (LoaderInceptorSample::stale).
  LoaderInceptorSource(const std::array<LoaderTravel, kLoaderAxes>& travel, std::int64_t timeout_ns) noexcept;
  // Returns "" or why the socket could not be opened.
  std::string open(const std::string& host, std::uint16_t port, const std::string& bind_address = "127.0.0.1");
  int fd() const noexcept override { return link_.fd(); }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  std::string describe() const override;

  LoaderHostLink& link() noexcept { return link_; }
  const LoaderHostLink& link() const noexcept { return link_; }
  // The newest report as the host link holds it (stale flag included).
  const LoaderInceptorSample& last() const noexcept { return last_; }
  std::uint64_t reports() const noexcept { return counters_.accepted; }

  double to_normalised(std::size_t axis, double position_m) const noexcept;
  double to_metres(std::size_t axis, double normalised) const noexcept;

  // A one-device rig for an InceptorHub judging this source: the four axes
  // and the cyclic trim buttons, expected every `report_period_ms`.
  static RigSpec rig_spec(double report_period_ms, double stale_max_ms, double failed_after_ms);

 private:
  std::array<LoaderTravel, kLoaderAxes> travel_;
  LoaderHostLink link_;
  LoaderInceptorSample last_{};
  std::uint32_t last_seq_ = 0;
  bool have_seq_ = false;
  std::string where_;
};

}  // namespace hsim::hal
