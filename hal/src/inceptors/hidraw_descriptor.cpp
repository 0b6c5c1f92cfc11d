#include "hal/inceptors/hidraw_descriptor.hpp"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

namespace hsim::hal {

namespace {

struct Globals {
  std::uint32_t usage_page = 0;
  std::int64_t logical_min = 0;
  std::int64_t logical_max = 0;
  std::uint32_t logical_max_raw = 0;
  std::uint32_t logical_max_size = 0;
  std::uint32_t report_size = 0;
  std::uint32_t report_id = 0;
  std::uint32_t report_count = 0;
};

struct UsageRange {
  std::uint32_t first = 0;
  std::uint32_t last = 0;
};

std::uint32_t item_unsigned(const std::uint8_t* p, std::uint32_t size) noexcept {
  std::uint32_t v = 0;
  for (std::uint32_t i = 0; i < size; ++i) v |= std::uint32_t{p[i]} << (8 * i);
  return v;
}
std::int32_t item_signed(const std::uint8_t* p, std::uint32_t size) noexcept {
  switch (size) {
    case 1: return static_cast<std::int8_t>(p[0]);
    case 2: return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
    case 4: return static_cast<std::int32_t>(item_unsigned(p, 4));
    default: return 0;
  }
}

std::int64_t sign_extend(std::uint32_t raw, std::uint32_t size) noexcept {
  switch (size) {
    case 1: return static_cast<std::int8_t>(raw & 0xFF);
    case 2: return static_cast<std::int16_t>(raw & 0xFFFF);
    default: return static_cast<std::int32_t>(raw);
  }
}

}  // namespace

std::size_t HidReportDescriptor::report_bytes(std::uint8_t id) const noexcept {
  for (std::size_t i = 0; i < report_ids.size(); ++i) {
    if (report_ids[i] == id) return (report_bits[i] + 7) / 8 + (uses_report_ids ? 1 : 0);
  }
  return 0;
}

int HidReportDescriptor::find_usage(std::uint32_t page, std::uint32_t id) const noexcept {
  const std::uint32_t u = (page << 16) | id;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!fields[i].is_array && fields[i].usage == u) return static_cast<int>(i);
  }
  return -1;
}

std::uint32_t HidReportDescriptor::button_count() const noexcept {
  std::uint32_t n = 0;
  for (const HidField& f : fields) {
    if (!f.is_array && (f.usage >> 16) == kHidPageButton) n = std::max(n, f.usage & 0xFFFF);
    if (f.is_array && (f.usage_max >> 16) == kHidPageButton) n = std::max(n, f.usage_max & 0xFFFF);
  }
  return n;
}

bool parse_hid_descriptor(const std::uint8_t* data, std::size_t len, HidReportDescriptor& out, std::string& error) {
  out = HidReportDescriptor{};
  if (data == nullptr || len == 0) {
    error = "empty descriptor";
    return false;
  }
  if (len > kHidMaxDescriptorBytes) {
    error = fmt::format("descriptor of {} bytes exceeds {}", len, kHidMaxDescriptorBytes);
    return false;
  }
  Globals g;
  std::vector<Globals> stack;
  std::vector<std::uint32_t> usages;  // local: explicit usages, in order
  std::vector<UsageRange> ranges;     // local: usage min/max pairs, in order of appearance
  std::vector<int> order;             // local: 0 = next explicit usage, 1 = next range
  bool have_min = false;
  std::uint32_t pending_min = 0;
  int collection_depth = 0;
  // bit position per input report id
  std::vector<std::pair<std::uint8_t, std::uint32_t>> positions;
  auto position = [&](std::uint8_t id) -> std::uint32_t& {
    for (auto& p : positions) {
      if (p.first == id) return p.second;
    }
    positions.emplace_back(id, 0);
    return positions.back().second;
  };
  auto reset_locals = [&] {
    usages.clear();
    ranges.clear();
    order.clear();
    have_min = false;
  };
  auto extended = [&](std::uint32_t v, std::uint32_t size) {
    return size == 4 ? v : ((g.usage_page << 16) | (v & 0xFFFF));
  };

  std::size_t i = 0;
  while (i < len) {
    const std::uint8_t prefix = data[i];
    if (prefix == 0xFE) {  // long item: skip
      if (i + 2 >= len) {
        error = fmt::format("byte {}: truncated long item", i);
        return false;
      }
      const std::size_t n = data[i + 1];
      if (i + 3 + n > len) {
        error = fmt::format("byte {}: truncated long item", i);
        return false;
      }
      i += 3 + n;
      continue;
    }
    std::uint32_t size = prefix & 0x3U;
    if (size == 3) size = 4;
    const std::uint32_t type = (prefix >> 2) & 0x3U;
    const std::uint32_t tag = (prefix >> 4) & 0xFU;
    if (i + 1 + size > len) {
      error = fmt::format("byte {}: item 0x{:02x} truncated", i, prefix);
      return false;
    }
    const std::uint8_t* p = data + i + 1;
    const std::uint32_t uval = item_unsigned(p, size);
    const std::int32_t sval = item_signed(p, size);
    if (type == 0) {  // main
      switch (tag) {
        case 0x8:    // Input
        case 0x9:    // Output
        case 0xB: {  // Feature
          if (g.report_size == 0 || g.report_size > 32) {
            error = fmt::format("byte {}: report size {} (must be 1..32)", i, g.report_size);
            return false;
          }
          if (g.report_count == 0 || g.report_count > kHidMaxReportBits) {
            error = fmt::format("byte {}: report count {}", i, g.report_count);
            return false;
          }
          const std::uint64_t bits = std::uint64_t{g.report_size} * g.report_count;
          if (tag == 0x8) {
            const auto id = static_cast<std::uint8_t>(g.report_id);
            std::uint32_t& pos = position(id);
            if (pos + bits > kHidMaxReportBits) {
              error = fmt::format("byte {}: input report {} longer than {} bits", i, id, kHidMaxReportBits);
              return false;
            }
            const bool constant = (uval & 0x1U) != 0;
            const bool variable = (uval & 0x2U) != 0;
            const bool relative = (uval & 0x4U) != 0;
            // Expand the usage list in declaration order.
            std::vector<std::uint32_t> list;
            std::size_t ui = 0;
            std::size_t ri = 0;
            for (int o : order) {
              if (o == 0 && ui < usages.size()) {
                list.push_back(usages[ui++]);
              } else if (o == 1 && ri < ranges.size()) {
                const UsageRange& r = ranges[ri++];
                if (!variable) {
                  list.push_back(r.first);  // arrays keep the range itself (below)
                  continue;
                }
                for (std::uint64_t u = r.first; u <= r.last && list.size() < g.report_count; ++u) {
                  list.push_back(static_cast<std::uint32_t>(u));
                }
              }
            }
            if (!constant) {
              std::int32_t lmin = static_cast<std::int32_t>(g.logical_min);
              std::int32_t lmax = static_cast<std::int32_t>(g.logical_max);
              if (variable) {
                if (out.fields.size() + g.report_count > kHidMaxFields) {
                  error = fmt::format("byte {}: more than {} fields", i, kHidMaxFields);
                  return false;
                }
                for (std::uint32_t k = 0; k < g.report_count; ++k) {
                  HidField f;
                  f.report_id = id;
                  f.bit_offset = pos + k * g.report_size;
                  f.bit_size = g.report_size;
                  f.logical_min = lmin;
                  f.logical_max = lmax;
                  f.is_relative = relative;
                  f.usage = list.empty() ? 0 : list[std::min<std::size_t>(k, list.size() - 1)];
                  out.fields.push_back(f);
                }
              } else {
                if (out.fields.size() + 1 > kHidMaxFields) {
                  error = fmt::format("byte {}: more than {} fields", i, kHidMaxFields);
                  return false;
                }
                HidField f;
                f.report_id = id;
                f.bit_offset = pos;
                f.bit_size = g.report_size;
                f.count = g.report_count;
                f.is_array = true;
                f.logical_min = lmin;
                f.logical_max = lmax;
                if (!ranges.empty()) {
                  f.usage_min = ranges.front().first;
                  f.usage_max = ranges.front().last;
                } else if (!usages.empty()) {
                  f.usage_min = usages.front();
                  f.usage_max = usages.back();
                }
                out.fields.push_back(f);
              }
            }
            pos += static_cast<std::uint32_t>(bits);
            if (std::find(out.report_ids.begin(), out.report_ids.end(), id) == out.report_ids.end()) {
              out.report_ids.push_back(id);
              out.report_bits.push_back(0);
            }
          }
          reset_locals();
          break;
        }
        case 0xA:  // Collection
          if (++collection_depth > 32) {
            error = fmt::format("byte {}: collections nested deeper than 32", i);
            return false;
          }
          reset_locals();
          break;
        case 0xC:  // End Collection
          if (--collection_depth < 0) {
            error = fmt::format("byte {}: End Collection without Collection", i);
            return false;
          }
          reset_locals();
          break;
        default: error = fmt::format("byte {}: unknown main item tag 0x{:x}", i, tag); return false;
      }
    } else if (type == 1) {  // global
      switch (tag) {
        case 0x0: g.usage_page = uval & 0xFFFF; break;
        case 0x1: g.logical_min = sval; break;
        case 0x2:
          g.logical_max_raw = uval;
          g.logical_max_size = size;
          g.logical_max = sval;
          break;
        case 0x3:
        case 0x4:
        case 0x5:
        case 0x6: break;  // physical min/max, unit exponent, unit
        case 0x7: g.report_size = uval; break;
        case 0x8:
          if (uval == 0 || uval > 255) {
            error = fmt::format("byte {}: report id {} (must be 1..255)", i, uval);
            return false;
          }
          g.report_id = uval;
          out.uses_report_ids = true;
          break;
        case 0x9: g.report_count = uval; break;
        case 0xA:
          if (stack.size() >= 16) {
            error = fmt::format("byte {}: Push deeper than 16", i);
            return false;
          }
          stack.push_back(g);
          break;
        case 0xB:
          if (stack.empty()) {
            error = fmt::format("byte {}: Pop without Push", i);
            return false;
          }
          g = stack.back();
          stack.pop_back();
          break;
        default: error = fmt::format("byte {}: unknown global item tag 0x{:x}", i, tag); return false;
      }
      // Linux (hid-core.c) reads Logical Maximum as unsigned unless Logical
      // Minimum is negative: "0x25 0xFF" after a minimum of 0 means 255.
      if ((tag == 0x1 || tag == 0x2) && g.logical_max_size > 0) {
        g.logical_max = g.logical_min < 0 ? sign_extend(g.logical_max_raw, g.logical_max_size)
                                          : static_cast<std::int64_t>(g.logical_max_raw);
        if (g.logical_max > INT32_MAX) g.logical_max = INT32_MAX;
      }
    } else if (type == 2) {  // local
      switch (tag) {
        case 0x0:
          if (usages.size() >= 4096) {
            error = fmt::format("byte {}: more than 4096 usages", i);
            return false;
          }
          usages.push_back(extended(uval, size));
          order.push_back(0);
          break;
        case 0x1:
          pending_min = extended(uval, size);
          have_min = true;
          break;
        case 0x2: {
          if (!have_min) {
            error = fmt::format("byte {}: Usage Maximum without Usage Minimum", i);
            return false;
          }
          const std::uint32_t mx = extended(uval, size);
          if (mx < pending_min) {
            error = fmt::format("byte {}: Usage Maximum below Usage Minimum", i);
            return false;
          }
          if (ranges.size() >= 256) {
            error = fmt::format("byte {}: more than 256 usage ranges", i);
            return false;
          }
          ranges.push_back({pending_min, mx});
          order.push_back(1);
          have_min = false;
          break;
        }
        default: break;  // designators, strings, delimiters: not needed
      }
    } else {
      error = fmt::format("byte {}: reserved item type", i);
      return false;
    }
    i += 1 + size;
  }
  if (collection_depth != 0) {
    error = "unbalanced Collection / End Collection";
    return false;
  }
  for (std::size_t k = 0; k < out.report_ids.size(); ++k) out.report_bits[k] = position(out.report_ids[k]);
  if (out.fields.empty()) {
    error = "no input fields";
    return false;
  }
  return true;
}

std::uint32_t hid_extract_bits(const std::uint8_t* data, std::size_t len, std::uint32_t bit_offset,
                               std::uint32_t bit_size) noexcept {
  std::uint64_t v = 0;
  const std::uint32_t first = bit_offset / 8;
  const std::uint32_t last = (bit_offset + bit_size - 1) / 8;
  for (std::uint32_t b = first; b <= last && b < len; ++b) v |= std::uint64_t{data[b]} << (8 * (b - first));
  v >>= bit_offset % 8;
  return static_cast<std::uint32_t>(v & ((std::uint64_t{1} << bit_size) - 1));
}

bool hid_field_value(const HidReportDescriptor& d, const HidField& f, std::uint32_t element, const std::uint8_t* report,
                     std::size_t len, std::int32_t& value) noexcept {
  if (report == nullptr || f.bit_size == 0 || f.bit_size > 32 || element >= f.count) return false;
  const std::size_t skip = d.uses_report_ids ? 1 : 0;
  if (len < skip) return false;
  if (d.uses_report_ids && report[0] != f.report_id) return false;
  const std::uint64_t off = std::uint64_t{f.bit_offset} + std::uint64_t{element} * f.bit_size;
  if (off + f.bit_size > (len - skip) * 8) return false;
  const std::uint32_t raw = hid_extract_bits(report + skip, len - skip, static_cast<std::uint32_t>(off), f.bit_size);
  if (f.logical_min < 0 && f.bit_size < 32) {
    const std::uint32_t sign = 1u << (f.bit_size - 1);
    value = static_cast<std::int32_t>(static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign));
  } else {
    value = static_cast<std::int32_t>(raw);
  }
  return true;
}

HidButtonRef hid_find_button(const HidReportDescriptor& d, std::uint32_t number) noexcept {
  const std::uint32_t u = (kHidPageButton << 16) | number;
  for (std::size_t i = 0; i < d.fields.size(); ++i) {
    const HidField& f = d.fields[i];
    if (!f.is_array && f.usage == u) return {static_cast<int>(i), false, u};
    if (f.is_array && u >= f.usage_min && u <= f.usage_max) return {static_cast<int>(i), true, u};
  }
  return {};
}

bool hid_button_pressed(const HidReportDescriptor& d, const HidButtonRef& b, const std::uint8_t* report,
                        std::size_t len, bool& pressed) noexcept {
  if (b.field < 0) return false;
  const HidField& f = d.fields[static_cast<std::size_t>(b.field)];
  if (!b.in_array) {
    std::int32_t v = 0;
    if (!hid_field_value(d, f, 0, report, len, v)) return false;
    pressed = v != 0;
    return true;
  }
  // Array: element values are indices from logical_min, mapping to usage_min.
  pressed = false;
  for (std::uint32_t e = 0; e < f.count; ++e) {
    std::int32_t v = 0;
    if (!hid_field_value(d, f, e, report, len, v)) return false;
    if (v < f.logical_min || v > f.logical_max) continue;  // out of range = no usage (HID 1.11 6.2.2.5)
    const std::int64_t usage = static_cast<std::int64_t>(f.usage_min) + (v - f.logical_min);
    if (usage == static_cast<std::int64_t>(b.usage)) pressed = true;
  }
  return true;
}

}  // namespace hsim::hal
