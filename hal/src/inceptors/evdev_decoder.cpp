#include "hal/inceptors/evdev_decoder.hpp"

#include <charconv>
#include <cstdio>
#include <istream>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

namespace hsim::hal {

EvdevDecoder::EvdevDecoder(const DeviceSpec& spec) : axes_(spec.axes), buttons_(spec.buttons) {
  abs_binding_.fill(-1);
  key_binding_.fill(-1);
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (axes_[i].input < kAbsCount) abs_binding_[axes_[i].input] = static_cast<std::int8_t>(i);
  }
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    if (buttons_[i].input < kKeyCount && key_binding_[buttons_[i].input] < 0) {
      key_binding_[buttons_[i].input] = static_cast<std::int16_t>(i);
    }
  }
  pending_axis_.assign(axes_.size(), 0);
  pending_axis_set_.assign(axes_.size(), false);
  pending_button_.assign(buttons_.size(), -1);
}

void EvdevDecoder::set_abs_range(std::uint16_t code, std::int32_t min, std::int32_t max) noexcept {
  if (code >= kAbsCount || max <= min) return;
  abs_min_[code] = min;
  abs_max_[code] = max;
  abs_known_[code] = true;
  const int b = abs_binding_[code];
  if (b >= 0 && axes_[static_cast<std::size_t>(b)].cal.from_device) {
    axes_[static_cast<std::size_t>(b)].cal.take_device_range(min, max);
  }
}

void EvdevDecoder::seed_abs(std::uint16_t code, std::int32_t value, rt::Nanos) noexcept {
  if (code >= kAbsCount || abs_binding_[code] < 0) return;
  const auto b = static_cast<std::size_t>(abs_binding_[code]);
  pending_axis_[b] = value;
  pending_axis_set_[b] = true;
  any_pending_ = true;
}

void EvdevDecoder::seed_key(std::uint16_t code, bool pressed, rt::Nanos) noexcept {
  if (code >= kKeyCount) return;
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    if (buttons_[i].input == code) {
      pending_button_[i] = static_cast<std::int8_t>(pressed ? 1 : 0);
      any_pending_ = true;
    }
  }
}

void EvdevDecoder::flush(rt::Nanos t, SourceOutput& out, SourceCounters& c) noexcept {
  if (!any_pending_) return;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (!pending_axis_set_[i]) continue;
    out.set_axis(axes_[i].axis, axes_[i].cal.apply(pending_axis_[i]), t, pending_axis_[i]);
    pending_axis_set_[i] = false;
  }
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    if (pending_button_[i] < 0) continue;
    out.set_button(buttons_[i].button, (pending_button_[i] != 0) != buttons_[i].invert, t);
    pending_button_[i] = -1;
  }
  any_pending_ = false;
  ++c.accepted;
}

void EvdevDecoder::begin_resync(SourceOutput& out, SourceCounters& c) noexcept {
  ++c.resyncs;
  out.flags |= kStatusResynced;
  any_pending_ = false;
  dropping_ = false;
  pending_axis_set_.assign(pending_axis_set_.size(), false);
  pending_button_.assign(pending_button_.size(), -1);
}

void EvdevDecoder::handle(const EvdevEvent& e, SourceOutput& out, SourceCounters& c) noexcept {
  if (e.type == kEvSyn) {
    if (e.code == kSynDropped) {
      ++c.resyncs;
      out.flags |= kStatusResynced;
      dropping_ = true;
      any_pending_ = false;
      pending_axis_set_.assign(pending_axis_set_.size(), false);
      pending_button_.assign(pending_button_.size(), -1);
      return;
    }
    if (e.code == kSynReport) {
      ++c.frames;
      if (dropping_) {
        dropping_ = false;
        return;
      }
      flush(e.t_ns, out, c);
    }
    return;
  }
  if (dropping_) return;
  if (e.type == kEvAbs) {
    if (e.code >= kAbsCount || abs_binding_[e.code] < 0) {
      ++c.unmapped;
      return;
    }
    if (abs_known_[e.code] && (e.value < abs_min_[e.code] || e.value > abs_max_[e.code])) {
      ++c.rejected_range;
      return;
    }
    const auto b = static_cast<std::size_t>(abs_binding_[e.code]);
    pending_axis_[b] = e.value;
    pending_axis_set_[b] = true;
    any_pending_ = true;
  } else if (e.type == kEvKey) {
    if (e.code >= kKeyCount || key_binding_[e.code] < 0) {
      ++c.unmapped;
      return;
    }
    if (e.value == 2) return;  // autorepeat
    if (e.value != 0 && e.value != 1) {
      ++c.rejected_range;
      return;
    }
    for (std::size_t i = static_cast<std::size_t>(key_binding_[e.code]); i < buttons_.size(); ++i) {
      if (buttons_[i].input == e.code) pending_button_[i] = static_cast<std::int8_t>(e.value);
    }
    any_pending_ = true;
  }
}

// ---- evemu text
namespace {
std::string_view token(std::string_view& s) noexcept {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  std::size_t j = i;
  while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r' && s[j] != '\n' && s[j] != '#') ++j;
  const std::string_view t = s.substr(i, j - i);
  s.remove_prefix(j);
  return t;
}
template <typename T>
bool number(std::string_view t, T& v, int base = 10) noexcept {
  if (t.empty()) return false;
  const char* b = t.data();
  if (base == 10 && *b == '+') ++b;
  const auto r = std::from_chars(b, t.data() + t.size(), v, base);
  return r.ec == std::errc{} && r.ptr == t.data() + t.size();
}
}  // namespace

bool parse_evemu_event_line(std::string_view line, EvdevEvent& out) noexcept {
  std::string_view s = line;
  if (token(s) != "E:") return false;
  const std::string_view ts = token(s);
  const std::size_t dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || ts.size() - dot - 1 < 1 || ts.size() - dot - 1 > 9) return false;
  std::int64_t sec = 0;
  std::int64_t frac = 0;
  if (!number(ts.substr(0, dot), sec) || !number(ts.substr(dot + 1), frac) || sec < 0 || sec > 9'000'000'000LL ||
      frac < 0) {
    return false;
  }
  for (std::size_t d = ts.size() - dot - 1; d < 9; ++d) frac *= 10;
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
  if (!number(token(s), type, 16) || !number(token(s), code, 16) || !number(token(s), value)) return false;
  const std::string_view rest = token(s);
  if (!rest.empty()) return false;
  out.t_ns = sec * rt::kNanosPerSecond + frac;
  out.type = type;
  out.code = code;
  out.value = value;
  return true;
}

EvdevRecording parse_evemu(std::istream& in, const std::string& file_name) {
  EvdevRecording rec;
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& what) { throw std::runtime_error(fmt::format("{}:{}: {}", file_name, n, what)); };
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::string_view s = line;
    if (line.rfind("N:", 0) == 0) {
      rec.name = line.substr(2);
      while (!rec.name.empty() && rec.name.front() == ' ') rec.name.erase(0, 1);
    } else if (line.rfind("I:", 0) == 0) {
      token(s);
      if (!number(token(s), rec.bustype, 16) || !number(token(s), rec.vendor, 16) ||
          !number(token(s), rec.product, 16) || !number(token(s), rec.version, 16)) {
        fail("I: needs bustype vendor product version in hex");
      }
    } else if (line.rfind("A:", 0) == 0) {
      token(s);
      EvdevRecording::Abs a{};
      if (!number(token(s), a.code, 16) || !number(token(s), a.min) || !number(token(s), a.max) ||
          !number(token(s), a.fuzz) || !number(token(s), a.flat)) {
        fail("A: needs code(hex) min max fuzz flat [resolution]");
      }
      const std::string_view r = token(s);
      if (!r.empty() && !number(r, a.resolution)) fail("A: bad resolution");
      if (a.code >= kAbsCount || a.max < a.min) fail("A: bad axis code or range");
      rec.abs.push_back(a);
    } else if (line.rfind("E:", 0) == 0) {
      EvdevEvent e;
      if (!parse_evemu_event_line(line, e)) fail("E: needs sec.usec type(hex) code(hex) value");
      if (!rec.events.empty() && e.t_ns < rec.events.back().t_ns) fail("event time goes backwards");
      rec.events.push_back(e);
    }
    // B:, P:, L:, S: (bit masks, properties, LEDs, switches) are not needed for replay.
  }
  return rec;
}

void write_evemu(std::ostream& out, const EvdevRecording& rec) {
  out << "# EVEMU 1.3\n";
  out << "N: " << rec.name << "\n";
  out << fmt::format("I: {:04x} {:04x} {:04x} {:04x}\n", rec.bustype, rec.vendor, rec.product, rec.version);
  for (const auto& a : rec.abs) {
    out << fmt::format("A: {:02x} {} {} {} {} {}\n", a.code, a.min, a.max, a.fuzz, a.flat, a.resolution);
  }
  for (const auto& e : rec.events) {
    out << fmt::format("E: {}.{:06d} {:04x} {:04x} {}\n", e.t_ns / rt::kNanosPerSecond,
                       (e.t_ns % rt::kNanosPerSecond) / 1000, e.type, e.code, e.value);
  }
}

}  // namespace hsim::hal
