#include "hal/loading/loading_protocol.hpp"

#include <cstring>

#include "hal/motion/motion_frame.hpp"

namespace hsim::hal {

using namespace wire;

namespace {
void header(std::uint8_t* p, LoaderPacketType t) noexcept {
  std::memcpy(p, "HSCL", 4);
  put_u16(p + 4, kLoaderProtocolVersion);
  p[6] = static_cast<std::uint8_t>(t);
  p[7] = 0;
}
bool check(std::span<const std::uint8_t> in, LoaderPacketType t, std::size_t size) noexcept {
  return in.size() >= size && packet_type(in) == static_cast<std::uint8_t>(t);
}
}  // namespace

std::uint8_t packet_type(std::span<const std::uint8_t> in) noexcept {
  if (in.size() < 8 || std::memcmp(in.data(), "HSCL", 4) != 0 || get_u16(in.data() + 4) != kLoaderProtocolVersion)
    return 0;
  return in[6];
}

std::size_t encode(const LoaderCommand& c, std::span<std::uint8_t> out) noexcept {
  if (out.size() < LoaderCommand::kSize) return 0;
  std::uint8_t* p = out.data();
  header(p, LoaderPacketType::kCommand);
  put_u32(p + 8, c.seq);
  put_i64(p + 12, c.time_ns);
  p[7] = c.flags;
  std::uint8_t* a = p + 20;
  for (const LoaderAxisCommand& x : c.axis) {
    put_f32(a, x.trim_m);
    put_f32(a + 4, x.gradient_N_per_m);
    put_f32(a + 8, x.breakout_N);
    put_f32(a + 12, x.friction_N);
    put_f32(a + 16, x.damping_Ns_per_m);
    put_f32(a + 20, x.force_offset_N);
    a += 24;
  }
  return LoaderCommand::kSize;
}

bool decode(std::span<const std::uint8_t> in, LoaderCommand& c) noexcept {
  if (!check(in, LoaderPacketType::kCommand, LoaderCommand::kSize)) return false;
  const std::uint8_t* p = in.data();
  c.flags = p[7];
  c.seq = get_u32(p + 8);
  c.time_ns = get_i64(p + 12);
  const std::uint8_t* a = p + 20;
  for (LoaderAxisCommand& x : c.axis) {
    x.trim_m = get_f32(a);
    x.gradient_N_per_m = get_f32(a + 4);
    x.breakout_N = get_f32(a + 8);
    x.friction_N = get_f32(a + 12);
    x.damping_Ns_per_m = get_f32(a + 16);
    x.force_offset_N = get_f32(a + 20);
    a += 24;
  }
  return true;
}

std::size_t encode(const LoaderReport& r, std::span<std::uint8_t> out) noexcept {
  if (out.size() < LoaderReport::kSize) return 0;
  std::uint8_t* p = out.data();
  header(p, LoaderPacketType::kReport);
  put_u32(p + 8, r.seq);
  put_i64(p + 12, r.time_ns);
  put_u32(p + 20, r.ack_seq);
  put_u32(p + 24, r.status);
  put_u32(p + 28, r.buttons);
  std::uint8_t* a = p + 32;
  for (const LoaderAxisReport& x : r.axis) {
    put_f32(a, x.position_m);
    put_f32(a + 4, x.velocity_mps);
    put_f32(a + 8, x.force_N);
    put_f32(a + 12, x.trim_m);
    a += 16;
  }
  return LoaderReport::kSize;
}

bool decode(std::span<const std::uint8_t> in, LoaderReport& r) noexcept {
  if (!check(in, LoaderPacketType::kReport, LoaderReport::kSize)) return false;
  const std::uint8_t* p = in.data();
  r.seq = get_u32(p + 8);
  r.time_ns = get_i64(p + 12);
  r.ack_seq = get_u32(p + 20);
  r.status = get_u32(p + 24);
  r.buttons = get_u32(p + 28);
  const std::uint8_t* a = p + 32;
  for (LoaderAxisReport& x : r.axis) {
    x.position_m = get_f32(a);
    x.velocity_mps = get_f32(a + 4);
    x.force_N = get_f32(a + 8);
    x.trim_m = get_f32(a + 12);
    a += 16;
  }
  return true;
}

std::size_t encode(const LoaderHeartbeat& h, std::span<std::uint8_t> out) noexcept {
  if (out.size() < LoaderHeartbeat::kSize) return 0;
  header(out.data(), LoaderPacketType::kHeartbeat);
  put_u32(out.data() + 8, h.seq);
  put_i64(out.data() + 12, h.time_ns);
  return LoaderHeartbeat::kSize;
}

bool decode(std::span<const std::uint8_t> in, LoaderHeartbeat& h) noexcept {
  if (!check(in, LoaderPacketType::kHeartbeat, LoaderHeartbeat::kSize)) return false;
  h.seq = get_u32(in.data() + 8);
  h.time_ns = get_i64(in.data() + 12);
  return true;
}

bool LinkMonitor::accept(std::uint32_t seq, std::int64_t now_ns) noexcept {
  if (seen_) {
    const auto diff = static_cast<std::int32_t>(seq - last_seq_);  // wrap-safe
    if (diff <= 0) {
      ++rejected_;
      return false;
    }
    lost_ += static_cast<std::uint64_t>(diff - 1);
  }
  seen_ = true;
  last_seq_ = seq;
  last_ns_ = now_ns;
  return true;
}

}  // namespace hsim::hal
