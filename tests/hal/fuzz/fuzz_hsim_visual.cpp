// libFuzzer: the hsim-visual decoder (docs/hsim-visual.md) and the FGNetFDM
// pose reader (FlightGear's echo, tools/latency/stick-to-display reads the
// same). Any datagram gives a status, never a read past its end; a frame
// that decodes re-encodes to one that decodes to the same bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "hal/visual_codec.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> in(reinterpret_cast<const std::byte*>(data), size);
  FgNetFdmPose pose;
  if (decode_fgnetfdm_pose(in, pose) && pose.tag >= kFgFrameTagModulus) std::abort();
  VisualFrame f;
  if (decode_hsim_visual(in, f) != HsimDecodeStatus::kOk) return 0;
  if (size != kHsimVisualBytes) std::abort();
  std::array<std::byte, kHsimVisualBytes> out{};
  if (encode_hsim_visual(f, out) != kHsimVisualBytes) std::abort();
  VisualFrame g;
  if (decode_hsim_visual(out, g) != HsimDecodeStatus::kOk) std::abort();
  std::array<std::byte, kHsimVisualBytes> again{};
  encode_hsim_visual(g, again);
  if (std::memcmp(out.data(), again.data(), out.size()) != 0) std::abort();
  return 0;
}
