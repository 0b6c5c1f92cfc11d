// libFuzzer: the hsim-visual frame and scene decoders (docs/hsim-visual.md) and the FGNetFDM
// pose reader (FlightGear's echo, tools/latency/stick-to-display reads the
// same). Any datagram gives a status, never a read past its end; a frame
// that decodes re-encodes to one that decodes to the same bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_scene.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> in(reinterpret_cast<const std::byte*>(data), size);
  FgNetFdmPose pose;
  if (decode_fgnetfdm_pose(in, pose) && pose.tag >= kFgFrameTagModulus) std::abort();
  VisualScene sc;
  if (decode_hsim_scene(in, sc) == SceneDecodeStatus::kOk) {
    if (size != kHsimSceneBytes || sc.heli.blade_count > 8 || sc.scenario.back() != '\0') std::abort();
    std::array<std::byte, kHsimSceneBytes> b{};
    if (encode_hsim_scene(sc, b) != kHsimSceneBytes) std::abort();
    VisualScene again;
    std::array<std::byte, kHsimSceneBytes> b2{};
    if (decode_hsim_scene(b, again) != SceneDecodeStatus::kOk || encode_hsim_scene(again, b2) != kHsimSceneBytes ||
        b2 != b) {
      std::abort();  // (compared as encodings: the struct's padding is not a field)
    }
  }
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
