// The ship's airwake as a field in the world: the wind over deck's speed and
// angle, the table read in the ship's frame and turned into the world, the
// turbulence convected with the wind over deck (a fixed point sees the
// von Karman spectrum in time), and nothing allocated on the periodic path.
#include <gtest/gtest.h>

#include <fftw3.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "airwake/ship_airwake.hpp"
#include "airwake_test_support.hpp"
#include "rt/alloc_counter.hpp"

namespace hsim::airwake {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;

TEST(WindOverDeck, TheTrueWindLessTheShipsVelocityInTheShipsAxes) {
  // A ship steaming east at 6 m/s in calm air: 6 m/s from the bow.
  WindOverDeck w = wind_over_deck(90.0 * kDeg, Vec3(0.0, 6.0, 0.0), Vec3::Zero());
  EXPECT_NEAR(w.speed, 6.0, 1e-12);
  EXPECT_NEAR(w.from_rad, 0.0, 1e-12);
  // Add 8 m/s of wind from the south (blowing north, onto the starboard side
  // of an eastbound ship): 10 m/s from atan(8/6) off the bow, to starboard
  // (positive).
  w = wind_over_deck(90.0 * kDeg, Vec3(0.0, 6.0, 0.0), Vec3(8.0, 0.0, 0.0));
  EXPECT_NEAR(w.speed, 10.0, 1e-12);
  EXPECT_NEAR(w.from_rad, std::atan2(8.0, 6.0), 1e-12);
  // A stern wind: from pi.
  w = wind_over_deck(0.0, Vec3(2.0, 0.0, 0.0), Vec3(5.0, 0.0, 0.0));
  EXPECT_NEAR(w.speed, 3.0, 1e-12);
  EXPECT_NEAR(std::fabs(w.from_rad), kPi, 1e-12);
  // None: no angle.
  w = wind_over_deck(1.0, Vec3(3.0, 4.0, 0.0), Vec3(3.0, 4.0, 0.0));
  EXPECT_EQ(w.speed, 0.0);
  EXPECT_EQ(w.from_rad, 0.0);
}

// A wake: 30 % velocity deficit and a 0.1 U downwash inside the box, 15 % turbulence.
Cell deficit(double a, double, double, double) {
  Cell c = test::free_cell(a, 0.15F);
  c.u *= 0.7F;
  c.v *= 0.7F;
  c.w = 0.1F;
  return c;
}

// A small box (fast to build) for the tests that do not look at its spectrum.
BoxSpec small_box() {
  BoxSpec b;
  b.nx = 64;
  b.ny = 16;
  b.nz = 16;
  return b;
}

ShipFrame ship_heading_east(double speed_mps) {
  ShipFrame f;
  f.origin_ned_m = Vec3(100.0, 200.0, 0.0);
  f.heading_rad = kPi / 2;
  f.q_world_ship = frames::Quat(Eigen::AngleAxisd(f.heading_rad, Vec3::UnitZ()));
  f.velocity_ned_mps = Vec3(0.0, speed_mps, 0.0);
  return f;
}

TEST(ShipAirwake, TheWindOverDeckIsTheWindMinusTheShipInShipAxes) {
  const Table t(test::make_table({0.0, 30.0}, true, deficit));
  ShipAirwake f(t, nullptr, Vec3::Zero());
  // Heading east at 6 m/s, the wind from the north at 10 m/s: from the port
  // bow, 59 deg off it, at sqrt(136) m/s.
  f.update(ship_heading_east(6.0), Vec3(-10.0, 0.0, 0.0), 0.01);
  EXPECT_NEAR(f.wod_speed_mps(), std::sqrt(136.0), 1e-12);
  EXPECT_NEAR(f.wod_from_rad(), -std::atan2(10.0, 6.0), 1e-12);
  // A head wind of 12 kt from steaming into calm air.
  f.update(ship_heading_east(6.0), Vec3::Zero(), 0.01);
  EXPECT_NEAR(f.wod_speed_mps(), 6.0, 1e-12);
  EXPECT_NEAR(f.wod_from_rad(), 0.0, 1e-12);
}

TEST(ShipAirwake, FarFromTheShipTheAirIsTheWindExactly) {
  const Table t(test::make_table({0.0, 30.0}, true, deficit));
  const TurbulenceBox box(small_box());
  ShipAirwake f(t, &box, Vec3(-40.0, 0.0, -6.0));
  const Vec3 wind(-3.0, 4.0, 0.0);
  f.update(ship_heading_east(6.0), wind, 0.01);
  for (const Vec3& p : {Vec3(-500.0, 200.0, -30.0), Vec3(100.0, 200.0, -200.0), Vec3(100.0, 1e4, -10.0)}) {
    Vec3 out;
    f.velocity_ned(&p, &out, 1);
    EXPECT_EQ(out, wind) << p.transpose();
  }
}

TEST(ShipAirwake, TheTableIsReadInTheShipsFrameAndTurnedIntoTheWorld) {
  const Table t(test::make_table({0.0, 30.0}, true, deficit));
  ShipAirwake f(t, nullptr, Vec3::Zero());
  const ShipFrame ship = ship_heading_east(8.0);
  f.update(ship, Vec3::Zero(), 0.01);  // 8 m/s head wind over deck
  // 40 m aft of the reference point, 10 m above the waterline: inside the
  // table. The ship heads east, so that is 40 m west of it.
  const Vec3 p = ship.origin_ned_m + Vec3(0.0, -40.0, -10.0);
  const PointAir a = f.at(p);
  EXPECT_LT((f.to_ship(p) - Vec3(-40.0, 0.0, -10.0)).norm(), 1e-12);
  // Relative to the ship the air moves aft at 0.7 U and down at 0.1 U; in the
  // world, aft is west and the ship's own 8 m/s east is added back.
  const Vec3 want(0.0, 8.0 - 0.7 * 8.0, 0.1 * 8.0);
  EXPECT_LT((a.mean_ned_mps - want).norm(), 1e-5) << a.mean_ned_mps.transpose();
  EXPECT_DOUBLE_EQ(a.wake_weight, 1.0);
  EXPECT_NEAR(a.intensity, 0.15, 1e-7);
}

TEST(ShipAirwake, TheTurbulenceIsTheBoxConvectedWithTheWindOverDeck) {
  const Table t(test::make_table({0.0}, false, deficit));
  BoxSpec b;
  b.nx = 256;
  b.ny = 32;
  b.nz = 32;
  const TurbulenceBox box(b);
  const Vec3 origin(-40.0, 0.0, -10.0);
  ShipAirwake f(t, &box, origin);
  ShipFrame ship;                    // heading north, at rest
  const Vec3 wind(-10.0, 0.0, 0.0);  // head wind over deck of 10 m/s: the air moves aft (-x)
  const Vec3 p_ship(-44.0, 2.0, -12.0);
  for (int i = 0; i < 50; ++i) f.update(ship, wind, 0.02);
  const PointAir a = f.at(p_ship);
  // The box's x runs downstream (ship -x); after 1 s the air has moved 10 m.
  const Vec3 rel = p_ship - origin;
  const Vec3 xi(-rel.x() - 10.0, -rel.y(), rel.z());
  const Vec3 n = box.sample(xi);
  // Box axes (downstream, its left-to-right, down) to ship axes (fwd, stbd, down): x and y change sign.
  const Vec3 want = 0.15 * 10.0 * Vec3(-n.x(), -n.y(), n.z());
  EXPECT_LT((a.turbulence_ned_mps - want).norm(), 1e-4 * want.norm()) << a.turbulence_ned_mps.transpose();
  // A blob at the point now is 10 m further downstream 1 s later.
  const Vec3 now = a.turbulence_ned_mps;
  for (int i = 0; i < 50; ++i) f.update(ship, wind, 0.02);
  EXPECT_LT((f.at(p_ship + Vec3(-10.0, 0.0, 0.0)).turbulence_ned_mps - now).norm(), 1e-4 * now.norm());
}

TEST(ShipAirwake, AFixedPointSeesTheVonKarmanSpectrumInTime) {
  // Constant intensity 0.15 in the box, U = 10 m/s: at a fixed point the
  // along-wind component's spectrum in time is Phi_u(omega / U) / U
  // (Taylor), sigma = 0.15 U. Octave bands up to a quarter of the grid's
  // Nyquist (trilinear interpolation between nodes smooths beyond), each
  // within 20 % of the form scaled to the variance the box resolves.
  TableData d = test::make_table({0.0}, false, deficit);
  d.x = {-3000.0, 100.0, 61};  // a box long enough for one period of the turbulence
  d.y = {-50.0, 10.0, 11};
  d.z = {-50.0, 5.0, 11};
  d.cells.assign(61 * 11 * 11, test::free_cell(0.0, 0.15F));
  const Table t(d);
  BoxSpec b;  // the wake's box
  b.length_scale_m = 6.0;
  b.spacing_m = 1.5;
  b.nx = 1024;
  b.ny = 32;
  b.nz = 32;
  const TurbulenceBox box(b);
  ShipAirwake f(t, &box, Vec3::Zero());
  const ShipFrame ship;
  const double u_wod = 10.0, dt = 0.05;  // 0.5 m per sample, a third of the spacing
  const std::size_t n = 3072;            // one box length: 1536 m
  // 16 points 12 m apart across the flow (two integral scales): nearly independent records.
  std::vector<Vec3> points;
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 4; ++k) points.emplace_back(-30.0, -18.0 + 12.0 * j, -45.0 + 12.0 * k);
  std::vector<std::vector<double>> series(points.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    f.update(ship, Vec3(-u_wod, 0, 0), dt);
    for (std::size_t k = 0; k < points.size(); ++k)
      series[k][i] = -f.at(points[k]).turbulence_ned_mps.x();  // along the flow
  }
  std::vector<double> psd(n / 2 + 1, 0.0);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  for (auto& s : series) {
    fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), s.data(), out, FFTW_ESTIMATE);
    fftw_execute(plan);
    fftw_destroy_plan(plan);
    for (std::size_t m = 1; m <= n / 2; ++m)
      psd[m] += (out[m][0] * out[m][0] + out[m][1] * out[m][1]) * dt / (static_cast<double>(n) * kPi) /
                static_cast<double>(points.size());
  }
  fftw_free(out);
  const double sigma = 0.15 * u_wod, l = b.length_scale_m;
  const double nyquist_k = kPi / b.spacing_m;
  double resolved = 0;  // the resolved fraction of the von Karman integral (the box's unit variance)
  for (int i = 0; i < 20000; ++i) {
    const double h = nyquist_k / 20000.0;
    resolved += von_karman_longitudinal(1.0, l, (i + 0.5) * h) * h;
  }
  const double d_omega = 2 * kPi / (static_cast<double>(n) * dt);
  int checked = 0;
  for (double lo = 8 * d_omega; 2 * lo <= u_wod * nyquist_k / 4; lo *= 2) {
    double meas = 0, want = 0;
    int count = 0;
    for (std::size_t m = 1; m <= n / 2; ++m) {
      const double w = static_cast<double>(m) * d_omega;
      if (w < lo || w >= 2 * lo) continue;
      meas += psd[m];
      want += von_karman_longitudinal(sigma, l, w / u_wod) / u_wod / resolved;
      ++count;
    }
    std::printf("  band %6.2f-%6.2f rad/s: measured / von Karman = %.3f\n", lo, 2 * lo, meas / want);
    EXPECT_NEAR(meas / want, 1.0, 0.20) << "band " << lo << "-" << 2 * lo << " rad/s";
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(ShipAirwake, UpdateAndReadingAllocateNothing) {
  const Table t(test::make_table({0.0, 30.0}, true, deficit));
  const TurbulenceBox box(small_box());
  ShipAirwake f(t, &box, Vec3(-40, 0, -10));
  std::array<Vec3, 24> p, out;
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = Vec3(100.0 + 0.5 * static_cast<double>(i), 160.0 + static_cast<double>(i), -10.0);
  std::uint64_t allocations = 0;
  {
    rt::alloc_counter::Scope scope;
    for (int i = 0; i < 100; ++i) {
      f.update(ship_heading_east(6.0), Vec3(-5.0, 1.0, 0.0), 0.0026);
      f.velocity_ned(p.data(), out.data(), p.size());
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace hsim::airwake
