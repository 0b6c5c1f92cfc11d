#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "hal/inceptors/can_socket_source.hpp"
#include "hal/inceptors/evdev_source.hpp"
#include "hal/inceptors/hidraw_source.hpp"
#include "hal/inceptors/inceptor_io_thread.hpp"
#include "hal/inceptors/inceptor_scripted.hpp"
#include "hal/inceptors/udp_inceptor_source.hpp"

namespace hsim::hal {

std::unique_ptr<InceptorSource> make_source(const DeviceSpec& spec) {
  auto open_file = [&](std::ifstream& in) {
    in.open(spec.file);
    if (!in) throw std::runtime_error(fmt::format("device {}: cannot open {}", spec.name, spec.file));
  };
  switch (spec.kind) {
    case DeviceKind::kEvdev: return std::make_unique<EvdevSource>(spec);
    case DeviceKind::kHidraw: return std::make_unique<HidrawSource>(spec);
    case DeviceKind::kCan: return std::make_unique<CanSocketSource>(spec);
    case DeviceKind::kUdp: return std::make_unique<UdpInceptorSource>(spec);
    case DeviceKind::kScripted: {
      std::vector<Keyframe> frames;
      if (!spec.file.empty()) {
        std::ifstream in;
        open_file(in);
        frames = parse_script(in, spec.file);
      }
      return std::make_unique<ScriptedSource>(spec, std::move(frames));
    }
    case DeviceKind::kReplayCandump: {
      std::ifstream in;
      open_file(in);
      return std::make_unique<CandumpReplaySource>(spec, in, spec.file);
    }
    case DeviceKind::kReplayEvdev: {
      std::ifstream in;
      open_file(in);
      return std::make_unique<EvdevReplaySource>(spec, in, spec.file);
    }
  }
  throw std::runtime_error("unknown device kind");
}

}  // namespace hsim::hal
