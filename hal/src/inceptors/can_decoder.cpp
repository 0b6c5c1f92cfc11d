#include "hal/inceptors/can_decoder.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace hsim::hal {

const char* decode_result_name(DecodeResult r) noexcept {
  switch (r) {
    case DecodeResult::kOk: return "ok";
    case DecodeResult::kWrongLength: return "wrong length";
    case DecodeResult::kWrongType: return "wrong type";
    case DecodeResult::kNonFinite: return "non-finite";
    case DecodeResult::kOutOfRange: return "out of range";
  }
  return "?";
}

namespace {
std::uint32_t be32(const std::uint8_t* p) noexcept {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
std::int16_t be16s(const std::uint8_t* p) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
}
constexpr double kCasRangeMargin = 1e-3;
}  // namespace

DecodeResult decode_canaerospace(const CanFrame& f, CasMessage& out) noexcept {
  if (f.rtr || f.error) return DecodeResult::kWrongType;
  if (f.len < 4) return DecodeResult::kWrongLength;
  out.id = f.id;
  out.node = f.data[0];
  out.data_type = f.data[1];
  out.service_code = f.data[2];
  out.message_code = f.data[3];
  double v = 0.0;
  switch (static_cast<CasType>(f.data[1])) {
    case CasType::kFloat: {
      if (f.len != 8) return DecodeResult::kWrongLength;
      const float x = std::bit_cast<float>(be32(&f.data[4]));
      if (!std::isfinite(x)) return DecodeResult::kNonFinite;
      v = x;
      break;
    }
    case CasType::kShort:
      if (f.len != 6) return DecodeResult::kWrongLength;
      v = be16s(&f.data[4]) / 32767.0;
      break;
    case CasType::kShort2:
      if (f.len != 8) return DecodeResult::kWrongLength;
      v = be16s(&f.data[4]) / 32767.0;
      break;
    default: return DecodeResult::kWrongType;
  }
  if (v < -1.0 - kCasRangeMargin || v > 1.0 + kCasRangeMargin) return DecodeResult::kOutOfRange;
  out.value = std::clamp(v, -1.0, 1.0);
  return DecodeResult::kOk;
}

CanFrame make_canaerospace_float(std::uint32_t id, std::uint8_t node, std::uint8_t message_code, float value) noexcept {
  CanFrame f;
  f.id = id;
  f.len = 8;
  f.data[0] = node;
  f.data[1] = static_cast<std::uint8_t>(CasType::kFloat);
  f.data[2] = 0;
  f.data[3] = message_code;
  const std::uint32_t w = std::bit_cast<std::uint32_t>(value);
  for (int i = 0; i < 4; ++i) f.data[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(w >> (24 - 8 * i));
  return f;
}

CanFrame make_canaerospace_short2(std::uint32_t id, std::uint8_t node, std::uint8_t message_code, std::int16_t a,
                                  std::int16_t b) noexcept {
  CanFrame f;
  f.id = id;
  f.len = 8;
  f.data[0] = node;
  f.data[1] = static_cast<std::uint8_t>(CasType::kShort2);
  f.data[3] = message_code;
  const auto ua = static_cast<std::uint16_t>(a);
  const auto ub = static_cast<std::uint16_t>(b);
  f.data[4] = static_cast<std::uint8_t>(ua >> 8);
  f.data[5] = static_cast<std::uint8_t>(ua);
  f.data[6] = static_cast<std::uint8_t>(ub >> 8);
  f.data[7] = static_cast<std::uint8_t>(ub);
  return f;
}

namespace {
std::uint32_t signal_bytes(const CanSignal& s) noexcept { return (s.bit_offset + s.width_bits + 7) / 8; }
}  // namespace

DecodeResult decode_signal(const CanSignal& s, const CanFrame& f, double& physical) noexcept {
  if (f.rtr || f.error) return DecodeResult::kWrongType;
  if (s.width_bits < 1 || s.width_bits > 32 || s.bit_offset > 7) return DecodeResult::kWrongType;
  const std::uint32_t nbytes = signal_bytes(s);
  if (s.byte_offset + nbytes > f.len) return DecodeResult::kWrongLength;
  std::uint64_t word = 0;
  for (std::uint32_t i = 0; i < nbytes; ++i) {
    const std::uint64_t b = f.data[s.byte_offset + i];
    word |= s.big_endian ? (b << (8 * (nbytes - 1 - i))) : (b << (8 * i));
  }
  const std::uint64_t mask = (s.width_bits == 64) ? ~std::uint64_t{0} : ((std::uint64_t{1} << s.width_bits) - 1);
  const std::uint64_t raw = (word >> s.bit_offset) & mask;
  double v = 0.0;
  if (s.is_float) {
    if (s.width_bits != 32) return DecodeResult::kWrongType;
    const float x = std::bit_cast<float>(static_cast<std::uint32_t>(raw));
    if (!std::isfinite(x)) return DecodeResult::kNonFinite;
    v = x;
  } else if (s.is_signed) {
    const std::uint64_t sign = std::uint64_t{1} << (s.width_bits - 1);
    v = static_cast<double>(static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign));
  } else {
    v = static_cast<double>(raw);
  }
  v = v * s.scale + s.offset;
  if (!std::isfinite(v)) return DecodeResult::kNonFinite;
  if (v < s.valid_min || v > s.valid_max) return DecodeResult::kOutOfRange;
  physical = v;
  return DecodeResult::kOk;
}

void encode_signal_raw(const CanSignal& s, std::uint64_t raw, CanFrame& f) noexcept {
  const std::uint32_t nbytes = signal_bytes(s);
  if (s.byte_offset + nbytes > f.data.size()) return;
  const std::uint64_t mask = ((std::uint64_t{1} << s.width_bits) - 1) << s.bit_offset;
  std::uint64_t word = 0;
  for (std::uint32_t i = 0; i < nbytes; ++i) {
    const std::uint64_t b = f.data[s.byte_offset + i];
    word |= s.big_endian ? (b << (8 * (nbytes - 1 - i))) : (b << (8 * i));
  }
  word = (word & ~mask) | ((raw << s.bit_offset) & mask);
  for (std::uint32_t i = 0; i < nbytes; ++i) {
    const unsigned shift = s.big_endian ? 8 * (nbytes - 1 - i) : 8 * i;
    f.data[s.byte_offset + i] = static_cast<std::uint8_t>(word >> shift);
  }
  f.id = s.can_id;
  f.extended = s.extended;
  f.len = std::max<std::uint8_t>(f.len, static_cast<std::uint8_t>(s.byte_offset + nbytes));
}

const char* can_bus_state_name(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::kActive: return "error-active";
    case CanBusState::kWarning: return "error-warning";
    case CanBusState::kPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "?";
}

bool CanBusMonitor::on_error_frame(const CanFrame& f, SourceCounters& c) noexcept {
  ++c.error_frames;
  const CanBusState before = state_;
  const std::uint32_t cls = f.id & CAN_ERR_MASK;
  if (f.len >= 8) {
    tx_errors_ = f.data[6];
    rx_errors_ = f.data[7];
  }
  if ((cls & CAN_ERR_RESTARTED) != 0U) {
    ++c.bus_restarts;
    state_ = CanBusState::kActive;
  }
  if ((cls & CAN_ERR_CRTL) != 0U && f.len >= 2) {
    const std::uint8_t st = f.data[1];
    if ((st & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      state_ = CanBusState::kPassive;
    } else if ((st & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
      state_ = CanBusState::kWarning;
    } else if ((st & CAN_ERR_CRTL_ACTIVE) != 0U) {
      state_ = CanBusState::kActive;
    }
  }
  if ((cls & CAN_ERR_BUSOFF) != 0U) state_ = CanBusState::kBusOff;
  if (state_ != before) {
    if (state_ == CanBusState::kWarning) ++c.bus_warning;
    if (state_ == CanBusState::kPassive) ++c.bus_passive;
    if (state_ == CanBusState::kBusOff) ++c.bus_off;
    return true;
  }
  return false;
}

std::uint32_t CanBusMonitor::status_bits() const noexcept {
  switch (state_) {
    case CanBusState::kActive: return 0;
    case CanBusState::kWarning:
    case CanBusState::kPassive: return kStatusBusWarning;
    case CanBusState::kBusOff: return kStatusBusOff;
  }
  return 0;
}

// ---- candump log lines
namespace {
int hexval(char ch) noexcept {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}
std::string_view next_token(std::string_view& s) noexcept {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  std::size_t j = i;
  while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r' && s[j] != '\n') ++j;
  const std::string_view tok = s.substr(i, j - i);
  s.remove_prefix(j);
  return tok;
}
}  // namespace

bool parse_candump_line(std::string_view line, CanFrame& out, std::string* iface) noexcept {
  CanFrame f;
  std::string_view rest = line;
  const std::string_view ts = next_token(rest);
  if (ts.size() < 3 || ts.front() != '(' || ts.back() != ')') return false;
  const std::string_view num = ts.substr(1, ts.size() - 2);
  const std::size_t dot = num.find('.');
  if (dot == std::string_view::npos || dot == 0 || num.size() - dot - 1 < 1 || num.size() - dot - 1 > 9) return false;
  std::int64_t sec = 0;
  std::int64_t frac = 0;
  {
    auto r1 = std::from_chars(num.data(), num.data() + dot, sec);
    if (r1.ec != std::errc{} || r1.ptr != num.data() + dot || sec < 0 || sec > 9'000'000'000LL) return false;
    auto r2 = std::from_chars(num.data() + dot + 1, num.data() + num.size(), frac);
    if (r2.ec != std::errc{} || r2.ptr != num.data() + num.size() || frac < 0) return false;
    for (std::size_t d = num.size() - dot - 1; d < 9; ++d) frac *= 10;
  }
  f.t_kernel_ns = sec * rt::kNanosPerSecond + frac;
  const std::string_view ifn = next_token(rest);
  if (ifn.empty() || ifn.size() > 16) return false;
  const std::string_view fr = next_token(rest);
  const std::size_t hash = fr.find('#');
  if (hash == std::string_view::npos) return false;
  const std::string_view idtxt = fr.substr(0, hash);
  if (idtxt.size() != 3 && idtxt.size() != 8) return false;
  std::uint32_t id = 0;
  for (char ch : idtxt) {
    const int h = hexval(ch);
    if (h < 0) return false;
    id = (id << 4) | static_cast<std::uint32_t>(h);
  }
  if (idtxt.size() == 3) {
    if (id > CAN_SFF_MASK) return false;
    f.id = id;
  } else {
    if ((id & CAN_ERR_FLAG) != 0U) {
      f.error = true;
      f.id = id & CAN_ERR_MASK;
    } else {
      f.extended = true;
      f.id = id & CAN_EFF_MASK;
    }
  }
  std::string_view payload = fr.substr(hash + 1);
  if (!payload.empty() && payload.front() == '#') {
    f.fd = true;
    payload.remove_prefix(1);
    if (payload.empty()) return false;
    const int fl = hexval(payload.front());
    if (fl < 0) return false;
    f.fd_flags = static_cast<std::uint8_t>(fl);
    payload.remove_prefix(1);
  } else if (!payload.empty() && (payload.front() == 'R' || payload.front() == 'r')) {
    f.rtr = true;
    payload.remove_prefix(1);
    if (payload.size() == 1) {
      const int l = hexval(payload.front());
      if (l < 0 || l > 8) return false;
      f.len = static_cast<std::uint8_t>(l);
    } else if (!payload.empty()) {
      return false;
    }
    out = f;
    if (iface != nullptr) iface->assign(ifn);
    return true;
  }
  const std::size_t maxlen = f.fd ? 64 : 8;
  std::size_t n = 0;
  for (std::size_t i = 0; i < payload.size();) {
    if (payload[i] == '.') {  // candump -l never writes separators, lib.c accepts them
      ++i;
      continue;
    }
    if (i + 1 >= payload.size()) return false;
    const int hi = hexval(payload[i]);
    const int lo = hexval(payload[i + 1]);
    if (hi < 0 || lo < 0 || n >= maxlen) return false;
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  if (f.fd) {
    // CAN FD lengths are 0..8, 12, 16, 20, 24, 32, 48, 64.
    static constexpr std::uint8_t kFdLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
    if (std::find(std::begin(kFdLens), std::end(kFdLens), n) == std::end(kFdLens)) return false;
  }
  f.len = static_cast<std::uint8_t>(n);
  out = f;
  if (iface != nullptr) iface->assign(ifn);
  return true;
}

std::string format_candump_line(const CanFrame& f, std::string_view iface) {
  std::string s = fmt::format("({}.{:06d}) {} ", f.t_kernel_ns / rt::kNanosPerSecond,
                              (f.t_kernel_ns % rt::kNanosPerSecond) / 1000, iface);
  if (f.error) {
    s += fmt::format("{:08X}#", f.id | CAN_ERR_FLAG);
  } else if (f.extended) {
    s += fmt::format("{:08X}#", f.id);
  } else {
    s += fmt::format("{:03X}#", f.id);
  }
  if (f.rtr) return f.len == 0 ? s + "R" : s + fmt::format("R{:X}", f.len);  // can-utils lib.c: "R<len>"
  if (f.fd) s += fmt::format("#{:X}", f.fd_flags & 0xF);
  for (std::size_t i = 0; i < f.len; ++i) s += fmt::format("{:02X}", f.data[i]);
  return s;
}

// ---- per-device decoder
CanDeviceDecoder::CanDeviceDecoder(const DeviceSpec& spec)
    : protocol_(spec.protocol),
      node_(spec.match.can_node),
      signals_(spec.signals),
      axes_(spec.axes),
      buttons_(spec.buttons) {
  const double period_s = std::max(1e-4, spec.period_ms * 1e-3);
  rate_hz_ = spec.flood_max_hz > 0.0 ? spec.flood_max_hz : std::max(1000.0, 4.0 / period_s);
  burst_ = std::max(8.0, rate_hz_ * 0.05);  // 50 ms worth of frames
  if (protocol_ == CanProtocol::kCanAerospace) {
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      Route r;
      r.can_id = axes_[i].input;
      r.axis_binding = static_cast<std::int32_t>(i);
      r.tokens = burst_;
      routes_.push_back(r);
    }
  } else {
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      if (axes_[i].input >= signals_.size()) continue;
      Route r;
      r.can_id = signals_[axes_[i].input].can_id;
      r.extended = signals_[axes_[i].input].extended;
      r.signal = static_cast<std::int32_t>(axes_[i].input);
      r.axis_binding = static_cast<std::int32_t>(i);
      r.tokens = burst_;
      routes_.push_back(r);
    }
    for (std::size_t i = 0; i < buttons_.size(); ++i) {
      if (buttons_[i].input >= signals_.size()) continue;
      Route r;
      r.can_id = signals_[buttons_[i].input].can_id;
      r.extended = signals_[buttons_[i].input].extended;
      r.signal = static_cast<std::int32_t>(buttons_[i].input);
      r.button_binding = static_cast<std::int32_t>(i);
      r.tokens = burst_;
      routes_.push_back(r);
    }
  }
}

std::vector<std::pair<std::uint32_t, bool>> CanDeviceDecoder::identifiers() const {
  std::vector<std::pair<std::uint32_t, bool>> ids;
  for (const Route& r : routes_) {
    const std::pair<std::uint32_t, bool> k{r.can_id, r.extended};
    if (std::find(ids.begin(), ids.end(), k) == ids.end()) ids.push_back(k);
  }
  return ids;
}

bool CanDeviceDecoder::admit(Route& r, rt::Nanos t) noexcept {
  if (r.t_last_ns != 0 && t > r.t_last_ns) {
    r.tokens = std::min(burst_, r.tokens + static_cast<double>(t - r.t_last_ns) * 1e-9 * rate_hz_);
  }
  r.t_last_ns = std::max(r.t_last_ns, t);
  if (r.tokens < 1.0) return false;
  r.tokens -= 1.0;
  return true;
}

void CanDeviceDecoder::apply_axis(std::int32_t b, double v, rt::Nanos t, SourceOutput& out, SourceCounters&) noexcept {
  const AxisBinding& ab = axes_[static_cast<std::size_t>(b)];
  out.set_axis(ab.axis, ab.cal.apply(v), t, v);
}

void CanDeviceDecoder::handle(const CanFrame& f, SourceOutput& out, SourceCounters& c) noexcept {
  ++c.frames;
  if (f.error) {
    bus_.on_error_frame(f, c);
    out.flags |= bus_.status_bits();
    return;
  }
  out.flags |= bus_.status_bits();
  bool matched = false;
  bool accepted = false;
  for (Route& r : routes_) {
    if (r.can_id != f.id || r.extended != f.extended) continue;
    matched = true;
    if (protocol_ == CanProtocol::kCanAerospace) {
      CasMessage m;
      const DecodeResult res = decode_canaerospace(f, m);
      switch (res) {
        case DecodeResult::kOk: break;
        case DecodeResult::kWrongLength: ++c.rejected_length; return;
        case DecodeResult::kWrongType: ++c.rejected_type; return;
        case DecodeResult::kNonFinite: ++c.rejected_nonfinite; return;
        case DecodeResult::kOutOfRange: ++c.rejected_range; return;
      }
      if (node_ >= 0 && m.node != node_) {
        ++c.rejected_peer;
        return;
      }
      if (r.have_code) {
        const auto step = static_cast<std::uint8_t>(m.message_code - r.last_code);
        if (step == 0) {
          ++c.rejected_sequence;  // a repeated message code: the same datum again, or a babbling node
          return;
        }
        if (step > 128) {
          ++c.rejected_sequence;  // older than the last one accepted
          return;
        }
        c.sequence_gaps += step - 1U;
      }
      if (!admit(r, f.t_kernel_ns)) {
        ++c.rejected_flood;
        return;
      }
      r.have_code = true;
      r.last_code = m.message_code;
      apply_axis(r.axis_binding, m.value, f.t_kernel_ns, out, c);
      accepted = true;
    } else {
      double v = 0.0;
      const DecodeResult res = decode_signal(signals_[static_cast<std::size_t>(r.signal)], f, v);
      switch (res) {
        case DecodeResult::kOk: break;
        case DecodeResult::kWrongLength: ++c.rejected_length; return;
        case DecodeResult::kWrongType: ++c.rejected_type; return;
        case DecodeResult::kNonFinite: ++c.rejected_nonfinite; return;
        case DecodeResult::kOutOfRange: ++c.rejected_range; return;
      }
      if (!admit(r, f.t_kernel_ns)) {
        ++c.rejected_flood;
        return;
      }
      if (r.axis_binding >= 0) {
        apply_axis(r.axis_binding, v, f.t_kernel_ns, out, c);
      } else {
        const ButtonBinding& bb = buttons_[static_cast<std::size_t>(r.button_binding)];
        out.set_button(bb.button, (v != 0.0) != bb.invert, f.t_kernel_ns);
      }
      accepted = true;
    }
  }
  if (!matched) ++c.unmapped;
  if (accepted) ++c.accepted;
}

}  // namespace hsim::hal
