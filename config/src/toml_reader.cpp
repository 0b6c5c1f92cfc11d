#include "config/toml_reader.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace hsim::config {

namespace {
std::int64_t line_of_node(const toml::node& n) { return static_cast<std::int64_t>(n.source().begin.line); }
const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
}  // namespace

ConfigError::ConfigError(std::string file, std::int64_t line, std::string key, const std::string& what)
    : std::runtime_error(key.empty() ? fmt::format("{}:{}: {}", file, line, what)
                                     : fmt::format("{}:{}: {}: {}", file, line, key, what)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

bool Range::contains(double v) const noexcept {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min);
  const bool hi = std::isfinite(max);
  if (lo && hi) return fmt::format("in {}{}, {}{}", min_exclusive ? "(" : "[", min, max, max_exclusive ? ")" : "]");
  if (lo) return fmt::format("{} {}", min_exclusive ? ">" : ">=", min);
  if (hi) return fmt::format("{} {}", max_exclusive ? "<" : "<=", max);
  return "finite";
}

Section::Section(const toml::table* table, std::string file, std::string path, std::int64_t line,
                 std::shared_ptr<UsedKeys> used)
    : table_(table), file_(std::move(file)), path_(std::move(path)), line_(line), used_(std::move(used)) {}

std::string Section::full(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* Section::get(std::string_view key) const {
  const toml::node* n = table_ != nullptr ? table_->get(key) : nullptr;
  if (n != nullptr) used_->insert(full(key));
  return n;
}

std::int64_t Section::line_of(std::string_view key) const {
  const toml::node* n = table_ != nullptr ? table_->get(key) : nullptr;
  return n != nullptr ? line_of_node(*n) : line_;
}

void Section::fail(std::string_view key, const std::string& what) const {
  throw ConfigError(file_, line_of(key), full(key), what);
}

void Section::fail_here(const std::string& what) const { throw ConfigError(file_, line_, path_, what); }

bool Section::has(std::string_view key) const { return table_ != nullptr && table_->contains(key); }

double Section::number(std::string_view key, Range range) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_here(fmt::format("missing required key '{}'", full(key)));
  double v = 0.0;
  if (auto f = n->value_exact<double>())
    v = *f;
  else if (auto i = n->value_exact<std::int64_t>())
    v = static_cast<double>(*i);
  else
    fail(key, fmt::format("must be a number (got {})", type_name(*n)));
  if (!range.contains(v)) fail(key, fmt::format("must be {} (got {})", range.describe(), v));
  return v;
}

double Section::number_or(std::string_view key, double fallback, Range range) const {
  return has(key) ? number(key, range) : fallback;
}

std::int64_t Section::integer(std::string_view key, std::int64_t min, std::int64_t max) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_here(fmt::format("missing required key '{}'", full(key)));
  auto i = n->value_exact<std::int64_t>();
  if (!i) fail(key, "must be an integer");
  if (*i < min || *i > max) fail(key, fmt::format("must be in [{}, {}] (got {})", min, max, *i));
  return *i;
}

std::int64_t Section::integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                                 std::int64_t max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

bool Section::boolean_or(std::string_view key, bool fallback) const {
  const toml::node* n = get(key);
  if (n == nullptr) return fallback;
  auto b = n->value_exact<bool>();
  if (!b) fail(key, "must be true or false");
  return *b;
}

std::string Section::string(std::string_view key) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_here(fmt::format("missing required key '{}'", full(key)));
  auto s = n->value_exact<std::string>();
  if (!s) fail(key, "must be a string");
  return *s;
}

std::string Section::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : fallback;
}

double Section::utc_or(std::string_view key, double fallback) const {
  const toml::node* n = get(key);
  if (n == nullptr) return fallback;
  const auto* node = n->as_date_time();
  const toml::date_time* dt = node != nullptr ? &node->get() : nullptr;
  if (dt == nullptr || !dt->offset) {
    fail(key, fmt::format("must be a TOML date-time with a UTC offset, e.g. 2026-06-21T08:00:00Z (got {})",
                          dt == nullptr ? type_name(*n) : "a local date-time"));
  }
  using namespace std::chrono;
  const year_month_day ymd{year{dt->date.year}, month{dt->date.month}, day{dt->date.day}};
  if (!ymd.ok()) fail(key, "is not a calendar date");
  const double days = static_cast<double>(sys_days{ymd}.time_since_epoch().count());
  const double seconds = dt->time.hour * 3600.0 + dt->time.minute * 60.0 + dt->time.second + dt->time.nanosecond * 1e-9;
  return days * 86400.0 + seconds - dt->offset->minutes * 60.0;
}

std::string Section::choice(std::string_view key, const std::vector<std::string>& allowed, std::string fallback) const {
  const std::string v = string_or(key, fallback);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  fail(key, fmt::format("must be one of {} (got \"{}\")", fmt::join(allowed, ", "), v));
}

std::vector<double> Section::numbers(std::string_view key, std::size_t min_count, std::size_t max_count,
                                     Range range) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_here(fmt::format("missing required key '{}'", full(key)));
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, "must be an array of numbers");
  if (arr->size() < min_count || arr->size() > max_count) {
    fail(key, min_count == max_count
                  ? fmt::format("must have {} elements (got {})", min_count, arr->size())
                  : fmt::format("must have {} to {} elements (got {})", min_count, max_count, arr->size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    double v = 0.0;
    if (auto f = e.value_exact<double>())
      v = *f;
    else if (auto iv = e.value_exact<std::int64_t>())
      v = static_cast<double>(*iv);
    else
      throw ConfigError(file_, line_of_node(e), fmt::format("{}[{}]", full(key), i), "must be a number");
    if (!range.contains(v)) {
      throw ConfigError(file_, line_of_node(e), fmt::format("{}[{}]", full(key), i),
                        fmt::format("must be {} (got {})", range.describe(), v));
    }
    out.push_back(v);
  }
  return out;
}

Section Section::section(std::string_view key) const {
  auto s = optional_section(key);
  if (!s) fail_here(fmt::format("missing required table [{}]", full(key)));
  return *s;
}

std::optional<Section> Section::optional_section(std::string_view key) const {
  const toml::node* n = get(key);
  if (n == nullptr) return std::nullopt;
  const toml::table* t = n->as_table();
  if (t == nullptr) fail(key, "must be a table");
  return Section(t, file_, full(key), line_of_node(*n), used_);
}

const toml::array* Section::optional_array(std::string_view key, std::size_t min_count, const char* what) const {
  const toml::node* n = get(key);
  if (n == nullptr) {
    if (min_count > 0) fail_here(fmt::format("missing required key '{}'", full(key)));
    return nullptr;
  }
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, fmt::format("must be an array of {}", what));
  if (arr->size() < min_count) fail(key, fmt::format("needs at least {} elements (got {})", min_count, arr->size()));
  return arr;
}

std::vector<std::string> Section::strings(std::string_view key, std::size_t min_count) const {
  std::vector<std::string> out;
  const toml::array* arr = optional_array(key, min_count, "strings");
  for (std::size_t i = 0; arr != nullptr && i < arr->size(); ++i) {
    const auto v = arr->get(i)->value_exact<std::string>();
    if (!v)
      throw ConfigError(file_, line_of_node(*arr->get(i)), fmt::format("{}[{}]", full(key), i), "must be a string");
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> Section::values_as_text(std::string_view key, std::size_t min_count) const {
  std::vector<std::string> out;
  const toml::array* arr = optional_array(key, min_count, "numbers, strings or booleans");
  for (std::size_t i = 0; arr != nullptr && i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    if (auto iv = e.value_exact<std::int64_t>())
      out.push_back(fmt::format("{}", *iv));
    else if (auto f = e.value_exact<double>())
      out.push_back(fmt::format("{}", *f).find_first_of(".eEn") == std::string::npos ? fmt::format("{}.0", *f)
                                                                                     : fmt::format("{}", *f));
    else if (auto b = e.value_exact<bool>())
      out.push_back(*b ? "true" : "false");
    else if (auto str = e.value_exact<std::string>())
      out.push_back(fmt::format("\"{}\"", *str));
    else
      throw ConfigError(file_, line_of_node(e), fmt::format("{}[{}]", full(key), i),
                        "must be a number, a string or a boolean");
  }
  return out;
}

std::vector<Section> Section::array_of_tables(std::string_view key, std::size_t min_count) const {
  const toml::node* n = get(key);
  std::vector<Section> out;
  if (n == nullptr) {
    if (min_count > 0) fail_here(fmt::format("missing required [[{}]] entries", full(key)));
    return out;
  }
  const toml::array* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) fail(key, "must be an array of tables ([[...]])");
  if (arr->size() < min_count) fail(key, fmt::format("needs at least {} entries (got {})", min_count, arr->size()));
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string p = fmt::format("{}[{}]", full(key), i);
    used_->insert(p);
    out.emplace_back(arr->get(i)->as_table(), file_, p, line_of_node(*arr->get(i)), used_);
  }
  return out;
}

namespace {
// TOML is UTF-8 text: a file with a NUL byte (a binary file given by
// mistake) is refused before the parser sees it, with the line, rather than
// with the parser's message about the first key it cannot read.
void refuse_binary(std::string_view text, const std::string& path) {
  const auto nul = text.find('\0');
  if (nul == std::string_view::npos) return;
  const auto line =
      1 + static_cast<std::int64_t>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
  throw ConfigError(path, line, "", "contains a NUL byte (a TOML file is UTF-8 text)");
}
}  // namespace

Document::Document(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot be read");
  std::ostringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  refuse_binary(text, path);
  try {
    table_ = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path, static_cast<std::int64_t>(e.source().begin.line), "", std::string(e.description()));
  }
}

Document Document::from_string(std::string_view text, const std::string& virtual_path) {
  Document d;
  d.path_ = virtual_path;
  refuse_binary(text, virtual_path);
  try {
    d.table_ = toml::parse(text, virtual_path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(virtual_path, static_cast<std::int64_t>(e.source().begin.line), "", std::string(e.description()));
  }
  return d;
}

void Document::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string where = "--set " + assignment;
  if (eq == std::string::npos || eq == 0) throw ConfigError(where, 0, "", "expected section.key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    // Not TOML: take it as a bare string (--set mission.approach=stern).
    parsed.insert_or_assign("v", value);
  }
  toml::table* t = &table_;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw ConfigError(where, 0, key, "empty key component");
    if (dot == std::string::npos) {
      if (auto* existing = t->get(part); existing != nullptr && existing->is_table()) {
        throw ConfigError(where, 0, key, "is a table, not a value");
      }
      t->insert_or_assign(part, *parsed.get("v"));
      return;
    }
    toml::node* next = t->get(part);
    if (next == nullptr) {
      t->insert_or_assign(part, toml::table{});
      next = t->get(part);
    }
    if (!next->is_table()) throw ConfigError(where, 0, key, fmt::format("'{}' is not a table", part));
    t = next->as_table();
    start = dot + 1;
  }
}

Section Document::root() const { return Section(&table_, path_, "", 1, used_); }

namespace {
void check_used(const toml::table& t, const std::string& prefix, const Section::UsedKeys& used,
                const std::string& file) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (!used.contains(key)) {
      throw ConfigError(file, line_of_node(node), key, "unknown key (misspelt, or not used by this file kind)");
    }
    if (const toml::table* sub = node.as_table()) {
      check_used(*sub, key, used, file);
    } else if (const toml::array* arr = node.as_array(); arr != nullptr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        check_used(*arr->get(i)->as_table(), fmt::format("{}[{}]", key, i), used, file);
      }
    }
  }
}
}  // namespace

void Document::finish() const { check_used(table_, "", *used_, path_); }

std::string relative_to_file(const std::string& naming_file, const std::string& name) {
  std::filesystem::path f(name);
  if (f.is_relative()) f = std::filesystem::path(naming_file).parent_path() / f;
  return f.string();
}

}  // namespace hsim::config
