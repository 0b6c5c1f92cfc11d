#pragma once
// HID report descriptor parsing and input report decoding (Device Class
// Definition for HID 1.11, sections 5 and 6.2.2), for hidraw: a sim grip
// with more than 80 buttons, or axes evdev does not map, is read straight
// from its reports. Only Input main items matter here; Output and Feature
// items are parsed (to keep the state right) and then ignored.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hsim::hal {

inline constexpr std::uint32_t kHidPageGenericDesktop = 0x01;
inline constexpr std::uint32_t kHidPageSimulation = 0x02;
inline constexpr std::uint32_t kHidPageButton = 0x09;

struct HidField {
  std::uint8_t report_id = 0;    // 0 when the device uses no report ids
  std::uint32_t bit_offset = 0;  // from the first data byte (after the report id byte)
  std::uint32_t bit_size = 0;    // of one element
  std::uint32_t count = 1;       // elements (array fields); 1 for variable fields
  bool is_array = false;         // array: each element holds a usage index (buttons as a list)
  bool is_relative = false;
  bool is_constant = false;  // padding
  std::int32_t logical_min = 0;
  std::int32_t logical_max = 0;
  std::uint32_t usage = 0;      // (page << 16) | id, for variable fields
  std::uint32_t usage_min = 0;  // array fields: usage of index logical_min, as (page << 16) | id
  std::uint32_t usage_max = 0;
};

struct HidReportDescriptor {
  std::vector<HidField> fields;  // input fields only, constant (padding) fields omitted
  std::vector<std::uint8_t> report_ids;
  std::vector<std::uint32_t> report_bits;  // per entry of report_ids, data bits (without id byte)
  bool uses_report_ids = false;
  // Bytes of an input report with this id, including the id byte if any; 0 if unknown id.
  std::size_t report_bytes(std::uint8_t id) const noexcept;
  // Index of the first variable input field with this usage, -1 if none.
  int find_usage(std::uint32_t page, std::uint32_t id) const noexcept;
  // Number of buttons (usage page 9) and, for button n (1-based), where it is.
  std::uint32_t button_count() const noexcept;
};

// Limits that keep a hostile descriptor from costing memory or time.
inline constexpr std::size_t kHidMaxDescriptorBytes = 4096;  // HID_MAX_DESCRIPTOR_SIZE
inline constexpr std::size_t kHidMaxFields = 4096;
inline constexpr std::size_t kHidMaxReportBits = 4096 * 8;  // HID_MAX_BUFFER_SIZE bytes

// Returns false with a message in `error` for a malformed descriptor
// (truncated item, unbalanced collection or push/pop, report too large,
// usage range reversed, Input before Report Size/Count ...).
bool parse_hid_descriptor(const std::uint8_t* data, std::size_t len, HidReportDescriptor& out, std::string& error);

// Reads one element of a field from an input report (which starts with the
// report id byte when the device uses ids). Returns false when the report is
// too short or carries another id. Signed when logical_min < 0.
bool hid_field_value(const HidReportDescriptor& d, const HidField& f, std::uint32_t element, const std::uint8_t* report,
                     std::size_t len, std::int32_t& value) noexcept;

// Raw little-endian bit extraction (exposed for the configured layouts).
std::uint32_t hid_extract_bits(const std::uint8_t* data, std::size_t len, std::uint32_t bit_offset,
                               std::uint32_t bit_size) noexcept;

// Where button n (1-based) is: a variable bit field, or an array field.
struct HidButtonRef {
  int field = -1;         // index into fields
  bool in_array = false;  // array: pressed when any element equals the usage
  std::uint32_t usage = 0;
};
HidButtonRef hid_find_button(const HidReportDescriptor& d, std::uint32_t number) noexcept;
bool hid_button_pressed(const HidReportDescriptor& d, const HidButtonRef& b, const std::uint8_t* report,
                        std::size_t len, bool& pressed) noexcept;

}  // namespace hsim::hal
