#pragma once
// hidraw backend: /dev/hidraw* found by identity (HIDIOCGRAWINFO VID:PID,
// HIDIOCGRAWUNIQ serial, HIDIOCGRAWNAME), its report descriptor read
// (HIDIOCGRDESC) and parsed, input reports decoded straight from the bytes
// (devices with more buttons than evdev maps). A configured report layout
// replaces the descriptor for devices whose descriptor is unusable.
// hidraw carries no kernel timestamp: the receive time is taken right after
// read() returns (the difference is the I/O thread's wake-up latency).
#include <string>
#include <vector>

#include "hal/inceptors/hidraw_descriptor.hpp"
#include "hal/inceptors/inceptor_source.hpp"

namespace hsim::hal {

struct HidrawNodeInfo {
  std::string path;
  std::string name;
  std::string uniq;
  std::uint16_t vendor = 0, product = 0;
  std::uint32_t bustype = 0;
};
std::vector<HidrawNodeInfo> list_hidraw_nodes(const std::string& dir = "/dev");

// Decodes input reports for one device's bindings (pure; used by the source
// and by the fuzz target).
class HidReportMapper {
 public:
  // Resolves the bindings against a parsed descriptor; `error` names the first
  // binding whose usage / button the device does not have.
  bool bind(const DeviceSpec& spec, const HidReportDescriptor& d, std::string& error);
  bool bind_layout(const DeviceSpec& spec, std::string& error);
  void handle(const std::uint8_t* report, std::size_t len, rt::Nanos t, SourceOutput& out, SourceCounters& c) noexcept;
  const HidReportDescriptor& descriptor() const noexcept { return desc_; }

 private:
  struct AxisRef {
    std::size_t binding;
    HidField field;
  };
  struct ButtonRef {
    std::size_t binding;
    HidButtonRef ref;
    HidField layout;  // layout mode
  };
  DeviceSpec spec_;
  HidReportDescriptor desc_;
  bool layout_ = false;
  std::vector<AxisRef> axes_;
  std::vector<ButtonRef> buttons_;
};

class HidrawSource final : public InceptorSource {
 public:
  explicit HidrawSource(const DeviceSpec& spec, std::string dir = "/dev");
  ~HidrawSource() override;
  int fd() const noexcept override { return fd_; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  bool reopen() override;
  std::string describe() const override;
  const HidReportMapper& mapper() const noexcept { return mapper_; }

 private:
  bool open_matching();
  DeviceSpec spec_;
  std::string dir_;
  HidReportMapper mapper_;
  int fd_ = -1;
  std::string found_;
  std::string error_;
};

}  // namespace hsim::hal
