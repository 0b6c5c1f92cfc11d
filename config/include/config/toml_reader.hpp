#pragma once
// Validated reading of hsim's TOML files. Every error names the file, the
// line and the full key: "config/aircraft/aw101.toml:42: main_rotor.radius_m:
// must be > 0 (got -1)". Unknown keys are errors too (a misspelt key would
// otherwise silently fall back to a default).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace hsim::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::int64_t line, std::string key, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  std::int64_t line() const noexcept { return line_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::string key_;
};

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double v) const noexcept;
  std::string describe() const;
};

// A view of one TOML table that remembers which keys were read.
class Section {
 public:
  using UsedKeys = std::set<std::string, std::less<>>;
  Section(const toml::table* table, std::string file, std::string path, std::int64_t line,
          std::shared_ptr<UsedKeys> used);

  bool has(std::string_view key) const;
  double number(std::string_view key, Range range = {}) const;
  double number_or(std::string_view key, double fallback, Range range = {}) const;
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max) const;
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;
  // A TOML offset date-time (2026-06-21T08:00:00Z, 2026-06-21T10:00:00+02:00)
  // as seconds since 1970-01-01T00:00:00Z (POSIX time: no leap seconds).
  double utc_or(std::string_view key, double fallback) const;
  std::string choice(std::string_view key, const std::vector<std::string>& allowed, std::string fallback) const;
  std::vector<double> numbers(std::string_view key, std::size_t min_count, std::size_t max_count,
                              Range range = {}) const;
  std::vector<std::string> strings(std::string_view key, std::size_t min_count) const;
  // An array of scalars (numbers, strings, booleans), each written back as a
  // TOML value ("5", "12.5", "\"stern\"", "true"), as a --set override takes it.
  std::vector<std::string> values_as_text(std::string_view key, std::size_t min_count) const;
  Section section(std::string_view key) const;  // required sub-table
  std::optional<Section> optional_section(std::string_view key) const;
  std::vector<Section> array_of_tables(std::string_view key, std::size_t min_count) const;

  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  [[noreturn]] void fail_here(const std::string& what) const;
  const std::string& file() const noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }
  std::int64_t line_of(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key) const;
  // The array at `key` (null when absent and not required), with at least `min_count` elements.
  const toml::array* optional_array(std::string_view key, std::size_t min_count, const char* what) const;
  std::string full(std::string_view key) const;
  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::int64_t line_;
  std::shared_ptr<UsedKeys> used_;
};

// A parsed file; the root section. Throws ConfigError on syntax errors.
class Document {
 public:
  explicit Document(const std::string& path);
  static Document from_string(std::string_view text, const std::string& virtual_path);
  Section root() const;
  // Applies a command-line override "section.key=value" before reading; the
  // value is TOML (12, 3.5, "stern", true, [1, 2]). Errors name the option.
  void apply_override(const std::string& assignment);
  // Throws ConfigError for the first key in the file that no Section read
  // (a misspelt key must not silently fall back to a default).
  void finish() const;
  const std::string& path() const noexcept { return path_; }

 private:
  Document() = default;
  toml::table table_;
  std::string path_;
  std::shared_ptr<Section::UsedKeys> used_ = std::make_shared<Section::UsedKeys>();
};

// A file name another file gives (a ship's RAO table, an airwake table's
// CSVs): relative to the folder of the file that names it, unless absolute.
std::string relative_to_file(const std::string& naming_file, const std::string& name);

}  // namespace hsim::config
