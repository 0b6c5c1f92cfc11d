// What the viewer draws, read back from an offscreen framebuffer: the
// horizon at the roll and pitch, the deck in view on short final, the cue
// light's colour, the attitude indicator's horizon and the HUD's numbers
// where the layout puts them. Runs under xvfb-run (tests/viewer/CMakeLists.txt)
// with Mesa's llvmpipe: the same GL calls a real GPU gets.
#include <gtest/gtest.h>

#include <SDL.h>
#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "aw101_scene.hpp"
#include "viewer/flight_data.hpp"
#include "viewer/overlay.hpp"
#include "viewer/renderer.hpp"
#include "viewer/xr.hpp"

namespace {

using namespace hsim;
using namespace hsim::viewer;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kW = 640, kH = 360;
constexpr double kFovy = 60.0 * kDeg;

struct Gl {
  SDL_Window* win = nullptr;
  SDL_GLContext ctx = nullptr;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<Framebuffer> fb;
};
Gl* g_gl = nullptr;

class ViewerRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (g_gl != nullptr) return;
    ASSERT_EQ(SDL_Init(SDL_INIT_VIDEO), 0) << SDL_GetError() << " (run under xvfb-run)";
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
    g_gl = new Gl;
    g_gl->win = SDL_CreateWindow("test", 0, 0, kW, kH, SDL_WINDOW_OPENGL | SDL_WINDOW_HIDDEN);
    ASSERT_NE(g_gl->win, nullptr) << SDL_GetError();
    g_gl->ctx = SDL_GL_CreateContext(g_gl->win);
    ASSERT_NE(g_gl->ctx, nullptr) << SDL_GetError();
    g_gl->renderer = std::make_unique<Renderer>();
    g_gl->fb = std::make_unique<Framebuffer>(kW, kH);
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ASSERT_TRUE(ImGui_ImplOpenGL3_Init("#version 330"));
  }

  // The scene with the scenarios' sea state 5 (2400 components, 256 drawn) or calm.
  static hal::VisualScene scene(bool calm) {
    hal::VisualScene s = test::aw101_scene(calm);
    if (!calm) {
      s.sea.n_frequencies = 100;
      s.sea.n_directions = 24;
      s.sea.seed = 1;
    }
    return s;
  }

  static void set_attitude(hal::VisualFrame& f, double yaw, double pitch, double roll) {
    const Quat q = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY())) *
                   Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
    f.heli.q_world_body = {q.w(), q.x(), q.y(), q.z()};
    f.heli.yaw_rad = yaw;
    f.heli.pitch_rad = pitch;
    f.heli.roll_rad = roll;
  }

  // The world from the pilot's eye, fog off (visibility 1e7 m) unless given.
  static std::vector<std::uint8_t> world(const hal::VisualFrame& f, const hal::VisualScene& s,
                                         Camera* cam_out = nullptr, double visibility_m = 1e7) {
    g_gl->renderer->set_scene(s);
    g_gl->fb->bind();
    glClearColor(1, 0, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const Camera cam = view_camera(f, s, ViewInput{});
    DrawOptions o;
    o.visibility_m = visibility_m;
    o.draw_body = false;
    g_gl->renderer->draw(f, cam, perspective(kFovy, static_cast<double>(kW) / kH, o.near_m, o.far_m), o);
    if (cam_out != nullptr) *cam_out = cam;
    return g_gl->fb->read_rgba();
  }

  // The HUD or the panel over a black image.
  template <class Draw>
  static std::vector<std::uint8_t> overlay(Draw draw) {
    g_gl->fb->bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(kW, kH);
    io.DeltaTime = 1.0f / 60.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    draw(ImGui::GetForegroundDrawList());
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    return g_gl->fb->read_rgba();
  }

  static const std::uint8_t* px(const std::vector<std::uint8_t>& img, int x, int y) {
    return img.data() + (static_cast<std::size_t>(y) * kW + x) * 4;
  }
  static double brightness(const std::vector<std::uint8_t>& img, int x, int y) {
    const auto* p = px(img, x, y);
    return (p[0] + p[1] + p[2]) / 3.0;
  }

  static void save(const std::vector<std::uint8_t>& img, const std::string& name) {
    if (const char* dir = std::getenv("HSIM_VIEWER_SHOTS"))
      write_png((std::string(dir) + "/" + name + ".png").c_str(), kW, kH, img);
  }

  // Least-squares line through (x, y): slope and intercept.
  static void fit(const std::vector<double>& x, const std::vector<double>& y, double& slope, double& at0) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      sx += x[i];
      sy += y[i];
      sxx += x[i] * x[i];
      sxy += x[i] * y[i];
    }
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    at0 = (sy - slope * sx) / n;
  }

  // Per column, the row where the brightness falls most from one pixel to the next (sky to sea).
  static void horizon(const std::vector<std::uint8_t>& img, std::vector<double>& xs, std::vector<double>& ys, int x0,
                      int x1) {
    for (int x = x0; x < x1; x += 4) {
      double best = 0.0;
      int row = -1;
      for (int y = 1; y < kH; ++y) {
        const double drop = brightness(img, x, y - 1) - brightness(img, x, y);
        if (drop > best) {
          best = drop;
          row = y;
        }
      }
      if (row > 0 && best > 30.0) {
        xs.push_back(x);
        ys.push_back(row - 0.5);
      }
    }
  }
};

TEST_F(ViewerRender, TheHorizonLineTiltsByTheRoll) {
  for (double roll_deg : {0.0, 20.0, -35.0}) {
    hal::VisualFrame f;
    f.heli.position_ned_m = {0.0, 0.0, -100.0};
    f.ship.position_ned_m = {-20000.0, 0.0, 0.0};  // out of sight
    f.ship.q_world_ship = {1, 0, 0, 0};
    set_attitude(f, 0.0, 0.0, roll_deg * kDeg);
    const auto img = world(f, scene(true));
    save(img, "horizon_roll_" + std::to_string(static_cast<int>(roll_deg)));
    std::vector<double> xs, ys;
    horizon(img, xs, ys, 120, kW - 120);
    ASSERT_GT(xs.size(), 60u) << "no horizon found at roll " << roll_deg;
    double slope = 0, at0 = 0;
    fit(xs, ys, slope, at0);
    // Image rows grow downward: a right bank raises the line's right end.
    EXPECT_NEAR(std::atan(-slope) / kDeg, roll_deg, 1.0) << "roll " << roll_deg;
  }
}

TEST_F(ViewerRender, TheHorizonHeightFollowsThePitch) {
  const double f_px = (kH / 2.0) / std::tan(kFovy / 2.0);
  for (double pitch_deg : {0.0, 10.0, -8.0}) {
    hal::VisualFrame f;
    f.heli.position_ned_m = {0.0, 0.0, -100.0};
    f.ship.position_ned_m = {-20000.0, 0.0, 0.0};
    f.ship.q_world_ship = {1, 0, 0, 0};
    set_attitude(f, 0.0, pitch_deg * kDeg, 0.0);
    const auto img = world(f, scene(true));
    std::vector<double> xs, ys;
    horizon(img, xs, ys, 40, kW - 40);
    ASSERT_GT(xs.size(), 100u);
    double slope = 0, at0 = 0;
    fit(xs, ys, slope, at0);
    const double row = at0 + slope * kW / 2.0;
    // Nose up: the horizon drops below the centre by f tan(pitch) (to within 1.5 px).
    EXPECT_NEAR(row - kH / 2.0, f_px * std::tan(pitch_deg * kDeg), 1.5) << "pitch " << pitch_deg;
    EXPECT_NEAR(slope, 0.0, 0.01);
  }
}

TEST_F(ViewerRender, TheDeckIsInViewFromThePilotsEyeOnShortFinal) {
  // 40 m behind the spot and 12 m over the deck, lined up with the ship's
  // heading (north), 4 deg nose down, in the sea state 5 of the scenarios.
  const hal::VisualScene s = scene(false);
  hal::VisualFrame f;
  f.sim_time_s = 100.0;
  f.ship.position_ned_m = {0.0, 0.0, 0.0};
  f.ship.q_world_ship = {1, 0, 0, 0};
  f.ship.spot_position_ned_m = {-55.0, 0.0, -6.0};
  f.heli.position_ned_m = {-95.0, 0.0, -6.0 - 12.0 - 1.9};
  set_attitude(f, 0.0, -4.0 * kDeg, 0.0);
  f.hud.landing_cue = hal::LandingCue::kGo;
  Camera cam;
  const auto img = world(f, s, &cam, 20000.0);
  save(img, "short_final");
  double sx = 0, sy = 0;
  const Mat4f proj = perspective(kFovy, static_cast<double>(kW) / kH, 0.3, 40000.0);
  ASSERT_TRUE(project(proj, cam, Vec3(-55.0, 0.0, -6.0), kW, kH, sx, sy));
  ASSERT_GT(sx, 0);
  ASSERT_LT(sx, kW);
  ASSERT_GT(sy, kH / 2.0);  // below the horizon, in the lower half
  ASSERT_LT(sy, kH);
  // Around the spot: the deck (grey, neither the blue sea nor the sky) or its markings.
  int deck = 0, yellow = 0;
  for (int y = static_cast<int>(sy) - 8; y <= static_cast<int>(sy) + 8; ++y) {
    for (int x = static_cast<int>(sx) - 8; x <= static_cast<int>(sx) + 8; ++x) {
      const auto* p = px(img, x, y);
      const bool grey = std::abs(p[0] - p[2]) < 20 && p[0] < 120;
      deck += grey ? 1 : 0;
    }
  }
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const auto* p = px(img, x, y);
      yellow += p[0] > 140 && p[1] > 110 && p[2] < 90 ? 1 : 0;
    }
  }
  EXPECT_GT(deck, 17 * 17 / 2) << "the spot's surroundings are not deck";
  EXPECT_GT(yellow, 200) << "the landing circle is not in view";
}

TEST_F(ViewerRender, TheCueLightShowsTheLandingPeriodsColour) {
  const hal::VisualScene s = scene(true);
  hal::VisualFrame f;
  f.ship.q_world_ship = {1, 0, 0, 0};
  f.heli.position_ned_m = {-95.0, 0.0, -6.0 - 8.0 - 1.9};
  set_attitude(f, 0.0, 0.0, 0.0);
  const ShipMeshes meshes = build_ship(s.ship);
  const Vec3 light(meshes.hangar_top_ship[0], meshes.hangar_top_ship[1], meshes.hangar_top_ship[2]);
  for (auto [cue, want] : {std::pair{hal::LandingCue::kGo, 1}, std::pair{hal::LandingCue::kNoGo, 0}}) {
    f.hud.landing_cue = cue;
    Camera cam;
    const auto img = world(f, s, &cam);
    double lx = 0, ly = 0;
    ASSERT_TRUE(project(perspective(kFovy, static_cast<double>(kW) / kH, 0.3, 40000.0), cam, light, kW, kH, lx, ly));
    const auto* p = px(img, static_cast<int>(lx), static_cast<int>(ly));
    if (want == 1) {
      EXPECT_GT(p[1], 200);
      EXPECT_LT(p[0], 80);
    } else {
      EXPECT_GT(p[0], 200);
      EXPECT_LT(p[1], 80);
    }
  }
}

TEST_F(ViewerRender, TheAttitudeIndicatorsHorizonMatchesTheRollAndPitch) {
  const PanelLayout l = panel_layout(Rect{0, 0, kW, kH});
  const Rect& ai = l.attitude;
  const float cx = ai.x + ai.w / 2, cy = ai.y + ai.h / 2, rad = std::min(ai.w, ai.h) * 0.46f;
  for (auto [roll, pitch] : {std::pair{25.0, 0.0}, std::pair{-15.0, 9.0}}) {
    FlightData d;
    d.roll_deg = roll;
    d.pitch_deg = pitch;
    const auto img = overlay([&](ImDrawList* dl) { draw_panel(dl, d, l, Fonts{}); });
    save(img, "panel_roll_" + std::to_string(static_cast<int>(roll)));
    // Per column in the dial's middle, the first ground-brown pixel from the top.
    std::vector<double> xs, ys;
    for (int x = static_cast<int>(cx - rad * 0.5f); x < static_cast<int>(cx + rad * 0.5f); x += 2) {
      for (int y = static_cast<int>(cy - rad * 0.85f); y < static_cast<int>(cy + rad * 0.85f); ++y) {
        const auto* p = px(img, x, y);
        if (p[0] > 100 && p[2] < 70 && p[1] < 100) {  // (120, 74, 40)
          xs.push_back(static_cast<double>(x) - cx);
          ys.push_back(y - 0.5 - cy);
          break;
        }
      }
    }
    ASSERT_GT(xs.size(), 20u);
    double slope = 0, at0 = 0;
    fit(xs, ys, slope, at0);
    EXPECT_NEAR(std::atan(-slope) / kDeg, roll, 1.5) << "roll " << roll;
    // The line's distance below the centre, along its normal: 45 deg of pitch to the radius.
    EXPECT_NEAR(at0 * std::cos(roll * kDeg), pitch * rad / 45.0, 2.0) << "pitch " << pitch;
  }
}

TEST_F(ViewerRender, TheHudsNumbersAreDrawnWhereTheLayoutPutsThem) {
  const HudLayout l = hud_layout(Rect{0, 0, kW, kH});
  FlightData a;
  a.airspeed_kt = 45;
  a.radar_height_ft = 120;
  FlightData b = a;
  b.airspeed_kt = 118;
  const auto ia = overlay([&](ImDrawList* dl) { draw_hud(dl, a, l, Fonts{}); });
  const auto ib = overlay([&](ImDrawList* dl) { draw_hud(dl, b, l, Fonts{}); });
  save(ia, "hud");
  int green = 0, changed_inside = 0, changed_outside = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const auto* p = px(ia, x, y);
      const auto* q = px(ib, x, y);
      const bool inside = l.airspeed.contains(static_cast<float>(x), static_cast<float>(y));
      if (inside && p[1] > 150 && p[0] < 120) ++green;
      const bool differ = std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 60;
      (inside ? changed_inside : changed_outside) += differ ? 1 : 0;
    }
  }
  EXPECT_GT(green, 60) << "no HUD green in the airspeed box";
  EXPECT_GT(changed_inside, 20) << "45 and 118 kt look the same";
  EXPECT_EQ(changed_outside, 0) << "the airspeed changed pixels outside its box";
}

TEST_F(ViewerRender, WithoutAnOpenXrRuntimeTheSessionSaysSoInOneLine) {
  ::setenv("XR_RUNTIME_JSON", "/nonexistent/openxr_runtime.json", 1);
  std::string why;
  const auto xr = XrStereo::open(g_gl->win, why);
  EXPECT_EQ(xr, nullptr);
  EXPECT_NE(why.find("no OpenXR runtime"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos);
}

TEST(ViewerXr, EyePosesAndAsymmetricFrustaFollowOpenXrsAxes) {
  Camera head;
  head.eye_ned = {10.0, 20.0, -30.0};
  head.q_world_cam = Quat(Eigen::AngleAxisd(90.0 * kDeg, Vec3::UnitZ()));  // looking east
  // The left eye 32 mm to the left (OpenXR x right): north of a head looking east.
  Camera left = xr_eye_camera(head, {-0.032, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR((left.eye_ned - Vec3(10.032, 20.0, -30.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((left.q_world_cam * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  // Turning 10 deg about OpenXR's up (+y) turns the view to the left: from east toward north.
  const Quat turn(Eigen::AngleAxisd(10.0 * kDeg, Vec3::UnitY()));
  const Camera c = xr_eye_camera(head, {0.0, 0.1, 0.0}, {turn.w(), turn.x(), turn.y(), turn.z()});
  const Vec3 fwd = c.q_world_cam * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()) / kDeg, 80.0, 1e-9);
  EXPECT_NEAR(c.eye_ned.z(), -30.1, 1e-12);  // 10 cm up
  // A symmetric XrFovf is the symmetric perspective.
  const double h = 45.0 * kDeg, v = 40.0 * kDeg;
  const Mat4f a = perspective_fov(-h, h, v, -v, 0.3, 1000.0);
  const Mat4f b = perspective(2 * v, std::tan(h) / std::tan(v), 0.3, 1000.0);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5f);
  // An asymmetric one puts the straight-ahead direction off centre, toward the narrow side.
  const Mat4f asym = perspective_fov(-50.0 * kDeg, 40.0 * kDeg, 45.0 * kDeg, -45.0 * kDeg, 0.3, 1000.0);
  Camera ahead;
  double px = 0, py = 0;
  ASSERT_TRUE(project(asym, ahead, Vec3(100.0, 0.0, 0.0), 1000, 1000, px, py));
  const double t50 = std::tan(50.0 * kDeg), t40 = std::tan(40.0 * kDeg);
  EXPECT_NEAR(px, ((t50 - t40) / (t50 + t40) * 0.5 + 0.5) * 1000.0, 1e-3);
  EXPECT_GT(px, 500.0);
  EXPECT_NEAR(py, 500.0, 1e-6);
}

}  // namespace
