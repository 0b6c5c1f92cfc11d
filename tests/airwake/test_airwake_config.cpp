// The frigate's airwake file: it reproduces the measurements it was built
// from, and malformed tables are refused with the file, the line and what
// is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include "airwake/table.hpp"
#include "config/airwake_config.hpp"
#include "config/toml_reader.hpp"

namespace hsim::airwake {
namespace {

std::string source(const char* rel) { return std::string(HSIM_SOURCE_DIR) + "/" + rel; }

const config::AirwakeFile& frigate() {
  static const config::AirwakeFile f = config::load_airwake(source("config/ship/airwake/frigate-hangar-wake.toml"));
  return f;
}

TEST(AirwakeConfig, TheFrigatesFileLoadsWithItsGridAnglesAndTurbulence) {
  const config::AirwakeFile& f = frigate();
  EXPECT_EQ(f.table.x.count, 21u);
  EXPECT_EQ(f.table.y.count, 17u);
  EXPECT_EQ(f.table.z.count, 41u);
  EXPECT_EQ(f.table.angles_deg, (std::vector<double>{0, 15, 30, 45, 60}));
  EXPECT_TRUE(f.table.mirror);
  ASSERT_TRUE(f.turbulence.has_value());
  EXPECT_EQ(f.turbulence->length_scale_m, 4.0);
  EXPECT_EQ(f.turbulence->nx, 2048u);
  EXPECT_EQ(validate(f.table), std::nullopt);
  // The ship file names it.
  EXPECT_EQ(std::filesystem::canonical(config::ship_airwake_path(source("config/ship/frigate.toml"))),
            std::filesystem::canonical(f.path));
}

// Driver & Seegmiller (1985), AIAA J. 23(2) 163-171, the measured
// backward-facing step (config/ship/airwake/driver-seegmiller-1985.csv).
struct Point {
  double x_h, y_h, u, v, uu, vv;
};
std::vector<Point> measurements() {
  std::ifstream in(source("config/ship/airwake/driver-seegmiller-1985.csv"));
  std::vector<Point> out;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    Point p{};
    double uv = 0;
    char c = 0;
    std::istringstream ss(line);
    ss >> p.x_h >> c >> p.y_h >> c >> p.u >> c >> p.v >> c >> p.uu >> c >> p.vv >> c >> uv;
    out.push_back(p);
  }
  return out;
}

TEST(AirwakeConfig, TheHeadWindCentrePlaneIsTheMeasuredStep) {
  // The table's head-wind centre plane, read at each measured point behind
  // the step (x/h = 1, 4, 6 and 10; up to 2.8 h, the shear layer's outer
  // edge, above which the table blends into the free stream), scaled by the
  // hangar's height H = 7 m aft of the hangar face (x = -45 m) and above the
  // deck (z = -6 m). Each station is normalised by its centre-channel
  // velocity (y/h = 6), as the table is. Measured points on the grid's
  // nodes (every 0.1 h) must come back to the table's rounding; between
  // nodes, to the interpolation's error.
  const config::AirwakeFile& f = frigate();
  const Table t(f.table);
  const std::vector<Point> data = measurements();
  std::map<double, double> ue;
  for (const Point& p : data)
    if (std::abs(p.y_h - 6.0) < 1e-9) ue[p.x_h] = p.u;
  int on_nodes = 0, between = 0;
  double worst_node = 0, worst_between = 0;
  for (const Point& p : data) {
    if (p.x_h < 1.0 || p.y_h > 2.8) continue;
    const double e = ue.at(p.x_h);
    const Vec3 at(-45.0 - 7.0 * p.x_h, 0.0, -6.0 - 7.0 * p.y_h);
    const Cell c = t.normalised(0.0, at);
    const double du = std::abs(-c.u - p.u / e), dw = std::abs(-c.w - p.v / e);
    const double dti = std::abs(c.intensity - std::sqrt((p.uu + p.vv) / 2000.0) / e);
    const double worst = std::max({du, dw, dti});
    const bool node = std::abs(p.y_h * 10.0 - std::round(p.y_h * 10.0)) < 1e-9;
    if (node) {
      EXPECT_LT(worst, 2e-4) << "x/h " << p.x_h << " y/h " << p.y_h << ": u " << -c.u << " against " << p.u / e;
      worst_node = std::max(worst_node, worst);
      ++on_nodes;
    } else {
      EXPECT_LT(du, 0.03) << "x/h " << p.x_h << " y/h " << p.y_h << ": u " << -c.u << " against " << p.u / e;
      EXPECT_LT(dw, 0.01);
      EXPECT_LT(dti, 0.01);
      worst_between = std::max(worst_between, worst);
      ++between;
    }
  }
  std::printf("  %d measured points on the table's nodes (worst difference %.5f), %d between them (worst %.4f)\n",
              on_nodes, worst_node, between, worst_between);
  EXPECT_EQ(on_nodes + between, 4 * 21);
  // The step's reattachment, 6.26 +- 0.10 h downstream (Driver & Seegmiller):
  // the near-deck flow (0.1 h up) runs forward before it and aft after it.
  EXPECT_GT(t.normalised(0.0, Vec3(-45.0 - 7.0 * 4.0, 0.0, -6.7)).u, 0.1F);  // forward: reverse flow
  EXPECT_LT(t.normalised(0.0, Vec3(-45.0 - 7.0 * 10.0, 0.0, -6.7)).u, -0.3F);
}

TEST(AirwakeConfig, ThreeDimensionsTheWakeIsTheHangarsShadowAndSwingsWithTheWind) {
  const Table t(frigate().table);
  constexpr double kDeg = 0.017453292519943295;
  // Over the landing spot (x = -55 m), 3.5 m above the deck: in a head wind,
  // deep in the recirculation; 20 m to the side of the hangar, nearly the
  // free stream.
  EXPECT_LT(std::abs(t.normalised(0.0, Vec3(-55.0, 0.0, -9.5)).u), 0.1F);
  EXPECT_LT(t.normalised(0.0, Vec3(-55.0, 24.0, -9.5)).u, -0.95F);
  // A green (starboard) 30 deg wind sweeps the shadow to port: the port side
  // of the deck aft is in it, the starboard side is not.
  const Cell port = t.normalised(30.0 * kDeg, Vec3(-62.0, -8.0, -9.5));
  const Cell stbd = t.normalised(30.0 * kDeg, Vec3(-62.0, 8.0, -9.5));
  EXPECT_LT(std::hypot(port.u, port.v), 0.6F);
  EXPECT_GT(std::hypot(stbd.u, stbd.v), 0.8F);
  // A red wind is its mirror image.
  const Cell red = t.normalised(-30.0 * kDeg, Vec3(-62.0, 8.0, -9.5));
  EXPECT_NEAR(red.u, port.u, 1e-6);
  EXPECT_NEAR(red.v, -port.v, 1e-6);
}

// Malformed files: each refused, naming the file, the line and the key.
class Malformed : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("hsim_airwake_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // A 2 x 2 x 2 grid at 0 and 30 deg; `rows` replaces the 0 deg CSV's rows.
  std::string write(const std::string& toml_extra, const std::string& rows0, const std::string& grid = "") {
    const std::string g = grid.empty() ? "x_m = { first = -50.0, step = 10.0, count = 2 }\n"
                                         "y_m = { first = -5.0, step = 10.0, count = 2 }\n"
                                         "z_m = { first = -20.0, step = 10.0, count = 2 }\n"
                                       : grid;
    std::ofstream(dir_ / "w.toml") << "[airwake]\nname = \"test\"\n"
                                   << toml_extra << "\n[grid]\n"
                                   << g << "\n[[angle]]\nfrom_bow_deg = 0.0\nfile = \"a0.csv\"\n"
                                   << "\n[[angle]]\nfrom_bow_deg = 30.0\nfile = \"a30.csv\"\n";
    std::ofstream(dir_ / "a0.csv") << "# angle 0\nx_m,y_m,z_m,u,v,w,intensity\n" << rows0;
    std::ofstream(dir_ / "a30.csv") << "x_m,y_m,z_m,u,v,w,intensity\n" << good_rows();
    return (dir_ / "w.toml").string();
  }
  static std::string good_rows() {
    std::string r;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) r += fmt(-50 + 10 * i, -5 + 10 * j, -20 + 10 * k) + ",-1.0,0.0,0.0,0.1\n";
    return r;
  }
  static std::string fmt(int x, int y, int z) {
    return std::to_string(x) + ".0," + std::to_string(y) + ".0," + std::to_string(z) + ".0";
  }
  std::string error_of(const std::string& path) {
    try {
      (void)config::load_airwake(path);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  std::filesystem::path dir_;
};

TEST_F(Malformed, AWellFormedTableLoads) {
  const config::AirwakeFile f = config::load_airwake(write("", good_rows()));
  EXPECT_EQ(f.table.cells.size(), 16u);
  EXPECT_FALSE(f.turbulence.has_value());
}

TEST_F(Malformed, ARaggedTableIsRefusedAtTheRowThatBreaksTheGrid) {
  std::string rows = good_rows();
  rows.erase(rows.find("-40.0,-5.0,-20.0"),
             rows.find('\n', rows.find("-40.0,-5.0,-20.0")) + 1);  // the second row missing
  const std::string e = error_of(write("", rows));
  EXPECT_NE(e.find("a0.csv:4: x_m: row 2 must be the grid point (-40.000, -5.000, -20.000)"), std::string::npos) << e;
  const std::string e2 = error_of(write("", good_rows().substr(0, good_rows().rfind("-50.0,5.0,-10.0"))));
  EXPECT_NE(e2.find("ends after 6 of the grid's 8 points"), std::string::npos) << e2;
  EXPECT_NE(
      error_of(write("", good_rows() + "0.0,0.0,0.0,-1,0,0,0\n")).find("a0.csv:11: more rows than the grid's 8 points"),
      std::string::npos);
  std::string short_row = good_rows();
  short_row.replace(short_row.find(",0.1\n"), 5, "\n");
  EXPECT_NE(error_of(write("", short_row)).find("a0.csv:3: expected 7 comma-separated fields"), std::string::npos);
}

TEST_F(Malformed, NanWrongUnitsAndBadAxesAreRefusedWithTheKey) {
  std::string rows = good_rows();
  rows.replace(rows.find("-1.0,0.0,0.0,0.1"), 16, "-1.0,nan,0.0,0.1");
  EXPECT_NE(error_of(write("", rows)).find("a0.csv:3: v: not finite (nan)"), std::string::npos)
      << error_of(write("", rows));
  rows = good_rows();
  rows.replace(rows.find("-1.0,0.0,0.0,0.1"), 16, "-12.5,0.0,0.0,0.1");
  EXPECT_NE(error_of(write("", rows)).find("a0.csv:3: u: -12.5 is not a normalised velocity"), std::string::npos);
  const std::string feet = write("", "");
  std::ofstream(dir_ / "a0.csv") << "# angle 0\nx_ft,y_ft,z_ft,u,v,w,intensity\n" << good_rows();
  EXPECT_NE(error_of(feet).find("a0.csv:2: expected the header x_m,y_m,z_m,u,v,w,intensity"), std::string::npos)
      << error_of(feet);
  const std::string e = error_of(write("", good_rows(),
                                       "x_m = { first = -50.0, step = -10.0, count = 2 }\n"
                                       "y_m = { first = -5.0, step = 10.0, count = 2 }\n"
                                       "z_m = { first = -20.0, step = 10.0, count = 2 }\n"));
  EXPECT_NE(e.find("w.toml:5: grid.x_m.step"), std::string::npos) << e;
  std::ofstream(dir_ / "w2.toml")
      << "[airwake]\n[grid]\nx_m = { first = 0.0, step = 1.0, count = 2 }\n"
      << "y_m = { first = 0.0, step = 1.0, count = 2 }\nz_m = { first = 0.0, step = 1.0, count = 2 }\n"
      << "[[angle]]\nfrom_bow_deg = 30.0\nfile = \"a0.csv\"\n[[angle]]\nfrom_bow_deg = 0.0\nfile = \"a0.csv\"\n";
  const std::string e2 = error_of((dir_ / "w2.toml").string());
  EXPECT_NE(e2.find("w2.toml:10: angle[1].from_bow_deg: angles must increase (0 after 30)"), std::string::npos) << e2;
  const std::string e3 = error_of(write("[turbulence]\nlength_scale_m = 4.0\nnx = 1000\n", good_rows()));
  EXPECT_NE(e3.find("turbulence.nx: must be a power of two (got 1000)"), std::string::npos) << e3;
}

}  // namespace
}  // namespace hsim::airwake
