#include "config/airwake_config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

#include "config/toml_reader.hpp"

namespace hsim::config {
namespace {

constexpr const char* kHeader = "x_m,y_m,z_m,u,v,w,intensity";
constexpr const char* kColumns[] = {"x_m", "y_m", "z_m", "u", "v", "w", "intensity"};

airwake::Axis read_axis(const Section& grid, const char* key) {
  const Section a = grid.section(key);
  airwake::Axis ax;
  ax.first = a.number("first", Range::closed(-10000.0, 10000.0));
  ax.step = a.number("step", Range{0.0, 1000.0, true, false});
  ax.count = static_cast<std::size_t>(a.integer("count", 2, 4096));
  return ax;
}

bool power_of_two(std::int64_t n) { return n >= 2 && (n & (n - 1)) == 0; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// One angle's CSV into its part of the cells: every row the grid point it
// must be (x fastest, then y, then z), every value a finite number in range.
void read_angle_csv(const std::string& path, const airwake::TableData& t, std::size_t first_cell,
                    std::vector<airwake::Cell>& cells) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "", "cannot open the airwake table");
  const std::size_t nx = t.x.count, ny = t.y.count, nz = t.z.count, n = nx * ny * nz;
  std::string line;
  std::int64_t ln = 0;
  bool header = false;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ++ln;
    const std::string_view l = trim(line);
    if (l.empty() || l.front() == '#') continue;
    if (!header) {
      std::string h;
      for (char c : l)
        if (c != ' ' && c != '\t') h += c;
      if (h != kHeader)
        throw ConfigError(path, ln, "",
                          fmt::format("expected the header {} (positions in m, ship axes; velocities over the wind "
                                      "over deck's speed; intensity sigma / U); got '{}'",
                                      kHeader, std::string(l)));
      header = true;
      continue;
    }
    if (row >= n) throw ConfigError(path, ln, "", fmt::format("more rows than the grid's {} points", n));
    std::string_view f[8];
    std::size_t nf = 0, pos = 0;
    while (nf < 8) {
      const std::size_t comma = l.find(',', pos);
      f[nf++] = trim(l.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    if (nf != 7) throw ConfigError(path, ln, "", fmt::format("expected 7 comma-separated fields ({})", kHeader));
    double v[7];
    for (std::size_t c = 0; c < 7; ++c) {
      const auto [end, ec] = std::from_chars(f[c].data(), f[c].data() + f[c].size(), v[c]);
      if (f[c].empty() || ec != std::errc() || end != f[c].data() + f[c].size())
        throw ConfigError(path, ln, kColumns[c], fmt::format("not a number: '{}'", std::string(f[c])));
      if (!std::isfinite(v[c]))
        throw ConfigError(path, ln, kColumns[c], fmt::format("not finite ({})", std::string(f[c])));
    }
    const std::size_t i = row % nx, j = (row / nx) % ny, k = row / (nx * ny);
    const double want[3] = {t.x.first + t.x.step * static_cast<double>(i),
                            t.y.first + t.y.step * static_cast<double>(j),
                            t.z.first + t.z.step * static_cast<double>(k)};
    for (int c = 0; c < 3; ++c) {
      if (std::abs(v[c] - want[c]) > 1e-3)
        throw ConfigError(
            path, ln, kColumns[c],
            fmt::format("row {} must be the grid point ({:.3f}, {:.3f}, {:.3f}) (rows go x fastest, then y, "
                        "then z, over the [grid]); got ({}, {}, {})",
                        row + 1, want[0], want[1], want[2], v[0], v[1], v[2]));
    }
    for (int c = 3; c < 6; ++c) {
      if (std::abs(v[c]) > 3.0)
        throw ConfigError(
            path, ln, kColumns[c],
            fmt::format("{} is not a normalised velocity (|{}| over the wind over deck's speed is at most 3): "
                        "is the file in m/s?",
                        v[c], kColumns[c]));
    }
    if (v[6] < 0.0 || v[6] > 2.0)
      throw ConfigError(path, ln, "intensity", fmt::format("must be within 0..2 (sigma / U; got {})", v[6]));
    cells[first_cell + row] = {static_cast<float>(v[3]), static_cast<float>(v[4]), static_cast<float>(v[5]),
                               static_cast<float>(v[6])};
    ++row;
  }
  if (!header) throw ConfigError(path, ln, "", fmt::format("no header line ({})", kHeader));
  if (row != n) throw ConfigError(path, ln, "", fmt::format("ends after {} of the grid's {} points", row, n));
}

}  // namespace

AirwakeFile load_airwake(const std::string& path) {
  Document doc(path);
  const Section root = doc.root();
  AirwakeFile f;
  f.path = path;
  airwake::TableData& t = f.table;
  const Section aw = root.section("airwake");
  t.name = aw.string_or("name", std::filesystem::path(path).stem().string());
  t.mirror = aw.boolean_or("mirror", false);
  t.free_intensity = aw.number_or("free_intensity", 0.0, Range::closed(0.0, 2.0));
  t.edge_blend_m = aw.number_or("edge_blend_m", t.edge_blend_m, Range::closed(0.0, 1000.0));
  t.angle_fade_deg = aw.number_or("angle_fade_deg", t.angle_fade_deg, Range::closed(0.0, 180.0));
  const Section grid = root.section("grid");
  t.x = read_axis(grid, "x_m");
  t.y = read_axis(grid, "y_m");
  t.z = read_axis(grid, "z_m");
  const std::size_t per = t.x.count * t.y.count * t.z.count;
  if (per > 20'000'000) grid.fail_here(fmt::format("{} points per angle is more than 20 million", per));
  const std::vector<Section> angles = root.array_of_tables("angle", 1);
  std::vector<std::string> files;
  for (std::size_t a = 0; a < angles.size(); ++a) {
    const double deg = angles[a].number("from_bow_deg", Range::closed(-180.0, 180.0));
    if (a > 0 && !(deg > t.angles_deg.back()))
      angles[a].fail("from_bow_deg", fmt::format("angles must increase ({} after {})", deg, t.angles_deg.back()));
    if (a == 0 && t.mirror && deg != 0.0)
      angles[a].fail("from_bow_deg",
                     "a mirrored table (airwake.mirror) starts at 0 deg: port winds are its mirror image");
    t.angles_deg.push_back(deg);
    files.push_back(relative_to_file(path, angles[a].string("file")));
  }
  if (auto tu = root.optional_section("turbulence")) {
    airwake::BoxSpec b;
    b.length_scale_m = tu->number("length_scale_m", Range{0.0, 1000.0, true, false});
    b.spacing_m = tu->number_or("spacing_m", b.length_scale_m / 4.0, Range{0.0, 1000.0, true, false});
    const auto dim = [&](const char* key, std::int64_t fallback) {
      const std::int64_t v = tu->integer_or(key, fallback, 2, 8192);
      if (!power_of_two(v)) tu->fail(key, fmt::format("must be a power of two (got {})", v));
      return static_cast<std::size_t>(v);
    };
    b.nx = dim("nx", 1024);
    b.ny = dim("ny", 32);
    b.nz = dim("nz", 32);
    if (b.nx * b.ny * b.nz > (std::size_t{1} << 24))
      tu->fail_here(fmt::format("{} x {} x {} points is more than 2^24", b.nx, b.ny, b.nz));
    if (b.spacing_m > b.length_scale_m / 2.0)
      tu->fail("spacing_m", fmt::format("{} m does not resolve the length scale of {} m (at most half of it)",
                                        b.spacing_m, b.length_scale_m));
    f.turbulence = b;
  }
  doc.finish();
  t.cells.assign(per * t.angles_deg.size(), airwake::Cell{});
  for (std::size_t a = 0; a < files.size(); ++a) read_angle_csv(files[a], t, a * per, t.cells);
  if (auto e = airwake::validate(t)) root.fail_here(*e);
  return f;
}

std::string ship_airwake_path(const std::string& ship_path) {
  Document doc(ship_path);
  const auto aw = doc.root().optional_section("airwake");
  if (!aw) return {};
  const std::string f = relative_to_file(ship_path, aw->string("table"));
  if (!std::filesystem::is_regular_file(f)) aw->fail("table", "no such file: " + f);
  return f;
}

}  // namespace hsim::config
