#include "viewer/overlay.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

namespace hsim::viewer {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kRadPerDeg = kPi / 180.0f;
constexpr unsigned kWhite = 0xFFFFFFFFu;
constexpr unsigned kPanelBg = 0xFF161616u;
constexpr unsigned kDialBg = 0xFF202020u;
constexpr unsigned kSky = 0xFFC88C3Cu;     // RGB (60, 140, 200)
constexpr unsigned kGround = 0xFF284A78u;  // RGB (120, 74, 40)
constexpr unsigned kAmber = 0xFF00BFFFu;
constexpr unsigned kRed = 0xFF2020FFu;

ImVec2 v(float x, float y) { return {x, y}; }

void text_centered(ImDrawList* dl, ImFont* font, float size, ImVec2 c, unsigned col, const std::string& t) {
  ImFont* f = font != nullptr ? font : ImGui::GetFont();
  const ImVec2 sz = f->CalcTextSizeA(size, 1e9f, 0.0f, t.c_str());
  dl->AddText(f, size, v(c.x - sz.x / 2, c.y - sz.y / 2), col, t.c_str());
}

void text_at(ImDrawList* dl, ImFont* font, float size, ImVec2 p, unsigned col, const std::string& t) {
  dl->AddText(font != nullptr ? font : ImGui::GetFont(), size, p, col, t.c_str());
}

// A HUD field: a box with its value and a label.
void field(ImDrawList* dl, const Fonts& fo, const Rect& r, const std::string& label, const std::string& value,
           unsigned col) {
  dl->AddRect(v(r.x, r.y), v(r.x + r.w, r.y + r.h), col, 0.0f, 0, 2.0f);
  text_at(dl, fo.small, r.h * 0.32f, v(r.x + 4, r.y + 2), col, label);
  text_centered(dl, fo.large, r.h * 0.55f, v(r.x + r.w / 2, r.y + r.h * 0.64f), col, value);
}

// A round dial: face, ticks from a0 to a1 (deg, clockwise from 12 o'clock) for values lo..hi.
struct Dial {
  ImVec2 c;
  float r;
  float lo, hi, a0, a1;
  float angle(float value) const {
    const float u = std::clamp((value - lo) / (hi - lo), 0.0f, 1.0f);
    return (a0 + u * (a1 - a0)) * kRadPerDeg;
  }
  ImVec2 at(float ang, float rr) const { return v(c.x + rr * std::sin(ang), c.y - rr * std::cos(ang)); }
};

Dial dial_face(ImDrawList* dl, const Rect& r, float lo, float hi, float a0, float a1, float major, float minor,
               float label_every, float label_scale, const Fonts& fo, const char* title) {
  Dial d{v(r.x + r.w / 2, r.y + r.h / 2), std::min(r.w, r.h) * 0.46f, lo, hi, a0, a1};
  dl->AddCircleFilled(d.c, d.r, kDialBg, 64);
  dl->AddCircle(d.c, d.r, 0xFF808080u, 64, 2.0f);
  for (float x = lo; x <= hi + 1e-3f; x += minor) {
    const bool big = std::fmod(std::abs(x - lo) + 1e-3f, major) < 2e-3f;
    const float a = d.angle(x);
    dl->AddLine(d.at(a, d.r * (big ? 0.80f : 0.88f)), d.at(a, d.r * 0.97f), kWhite, big ? 2.0f : 1.0f);
  }
  if (label_every > 0) {
    const bool full_turn = std::abs(a1 - a0) >= 359.0f;
    for (float x = lo; x <= hi + 1e-3f - (full_turn ? label_every : 0.0f); x += label_every) {
      text_centered(dl, fo.small, d.r * 0.2f, d.at(d.angle(x), d.r * 0.64f), kWhite,
                    fmt::format("{:.0f}", x * label_scale));
    }
  }
  text_centered(dl, fo.small, d.r * 0.16f, v(d.c.x, d.c.y + d.r * 0.42f), 0xFFB0B0B0u, title);
  return d;
}

void needle(ImDrawList* dl, const Dial& d, float ang, float len, unsigned col, float width) {
  dl->AddLine(d.c, d.at(ang, d.r * len), col, width);
  dl->AddCircleFilled(d.c, d.r * 0.06f, col);
}

// The part of a circle (as a polygon) on the side of the line n . (p - c) >= off.
std::vector<ImVec2> clip_circle(ImVec2 c, float r, ImVec2 n, float off) {
  constexpr int kN = 72;
  std::vector<ImVec2> in, out;
  for (int i = 0; i < kN; ++i) {
    const float a = 2 * kPi * static_cast<float>(i) / kN;
    in.push_back(v(c.x + r * std::cos(a), c.y + r * std::sin(a)));
  }
  const auto side = [&](ImVec2 p) { return n.x * (p.x - c.x) + n.y * (p.y - c.y) - off; };
  for (int i = 0; i < kN; ++i) {
    const ImVec2 a = in[static_cast<std::size_t>(i)], b = in[static_cast<std::size_t>((i + 1) % kN)];
    const float sa = side(a), sb = side(b);
    if (sa >= 0) out.push_back(a);
    if ((sa >= 0) != (sb >= 0)) {
      const float t = sa / (sa - sb);
      out.push_back(v(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
    }
  }
  return out;
}
}  // namespace

HudLayout hud_layout(const Rect& r) noexcept {
  HudLayout l;
  const float u = std::min(r.w, r.h * 16.0f / 9.0f) / 1280.0f;  // scale with the view
  const float bw = 150 * u, bh = 56 * u, cx = r.x + r.w / 2, cy = r.y + r.h / 2;
  l.heading = {cx - 210 * u, r.y + 20 * u, 420 * u, 50 * u};
  l.airspeed = {cx - 420 * u, cy - bh / 2, bw, bh};
  l.radar_height = {cx + 270 * u, cy - bh / 2, bw, bh};
  l.deck_height = {cx + 270 * u, cy + bh, bw, bh};
  l.vertical_speed = {cx + 270 * u, cy - 2.5f * bh, bw, bh};
  l.torque = {cx - 420 * u, cy + bh, bw, bh};
  l.rotor = {cx - 420 * u, cy + 2.5f * bh, bw, bh};
  l.cue = {cx + 270 * u, r.y + 20 * u, bw, bh};
  l.spot = {cx - 210 * u, r.y + r.h - 120 * u, 420 * u, 80 * u};
  return l;
}

PanelLayout panel_layout(const Rect& p) noexcept {
  PanelLayout l;
  const float s = std::min(p.h / 2.0f, p.w / 5.0f);
  const float x0 = p.x + (p.w - 5 * s) / 2, y0 = p.y + (p.h - 2 * s) / 2;
  const auto cell = [&](int col, int row) {
    return Rect{x0 + static_cast<float>(col) * s, y0 + static_cast<float>(row) * s, s, s};
  };
  l.airspeed = cell(0, 0);
  l.attitude = cell(1, 0);
  l.altimeter = cell(2, 0);
  l.turn = cell(0, 1);
  l.heading = cell(1, 1);
  l.vertical_speed = cell(2, 1);
  l.torque = {x0 + 3.2f * s, y0, 1.5f * s, s};
  l.rotor = {x0 + 3.2f * s, y0 + s, 1.5f * s, s};
  return l;
}

void draw_hud(ImDrawList* dl, const FlightData& d, const HudLayout& l, const Fonts& fo) {
  const unsigned g = kHudGreen;
  // Heading tape: ticks every 5 deg over +-30 deg, numbers every 10.
  const Rect& t = l.heading;
  dl->AddLine(v(t.x, t.y + t.h), v(t.x + t.w, t.y + t.h), g, 2.0f);
  const float px_per_deg = t.w / 60.0f;
  const float first = std::ceil((static_cast<float>(d.heading_deg) - 30.0f) / 5.0f) * 5.0f;
  for (float h = first; h <= d.heading_deg + 30.0; h += 5.0f) {
    const float x = t.x + t.w / 2 + (h - static_cast<float>(d.heading_deg)) * px_per_deg;
    const bool ten = std::fmod(std::fmod(h, 10.0f) + 10.0f, 10.0f) < 0.01f;
    dl->AddLine(v(x, t.y + t.h), v(x, t.y + t.h - (ten ? 12.0f : 6.0f)), g, 2.0f);
    if (ten) {
      const int hd = (static_cast<int>(std::lround(h)) % 360 + 360) % 360;
      text_centered(dl, fo.small, t.h * 0.34f, v(x, t.y + t.h * 0.25f), g, fmt::format("{:02d}", hd / 10));
    }
  }
  const float cx = t.x + t.w / 2;
  dl->AddRectFilled(v(cx - 34, t.y + t.h + 4), v(cx + 34, t.y + t.h + 30), 0xA0000000u);
  dl->AddRect(v(cx - 34, t.y + t.h + 4), v(cx + 34, t.y + t.h + 30), g, 0, 0, 2.0f);
  text_centered(dl, fo.large, 22.0f, v(cx, t.y + t.h + 17), g,
                fmt::format("{:03.0f}", std::fmod(std::round(d.heading_deg) + 360.0, 360.0)));
  field(dl, fo, l.airspeed, "KT", fmt::format("{:.0f}", d.airspeed_kt), g);
  field(dl, fo, l.radar_height, "R FT", fmt::format("{:.0f}", d.radar_height_ft), g);
  field(dl, fo, l.deck_height, "DECK FT", fmt::format("{:.0f}", d.wheels_over_deck_ft), g);
  field(dl, fo, l.vertical_speed, "VS FPM", fmt::format("{:+.0f}", std::round(d.vertical_speed_fpm / 10.0) * 10.0), g);
  field(dl, fo, l.torque, "TQ %", fmt::format("{:.0f}", d.torque_pct), d.torque_pct > d.torque_limit_pct ? kRed : g);
  field(dl, fo, l.rotor, "NR %", fmt::format("{:.0f}", d.rotor_pct), g);
  // The landing-period cue.
  const Rect& c = l.cue;
  const char* cue = "DECK --";
  unsigned cc = g;
  switch (d.cue) {
    case hal::LandingCue::kGo: cue = "DECK GO"; break;
    case hal::LandingCue::kCaution:
      cue = "DECK CAUT";
      cc = kAmber;
      break;
    case hal::LandingCue::kNoGo:
      cue = "DECK NO-GO";
      cc = kRed;
      break;
    case hal::LandingCue::kUnavailable: break;
  }
  field(dl, fo, c, d.quiescent_s >= 0 ? fmt::format("QP {:.0f} S", d.quiescent_s) : std::string("QP --"), cue, cc);
  // The spot: where it is from the helicopter in the ship's axes, and the closure.
  const Rect& s = l.spot;
  dl->AddRect(v(s.x, s.y), v(s.x + s.w, s.y + s.h), g, 0, 0, 2.0f);
  text_centered(dl, fo.large, s.h * 0.3f, v(s.x + s.w / 2, s.y + s.h * 0.28f), g,
                fmt::format("SPOT {:.0f} M  {:03.0f}", d.spot_distance_m, d.spot_bearing_deg));
  text_centered(
      dl, fo.large, s.h * 0.3f, v(s.x + s.w / 2, s.y + s.h * 0.72f), g,
      fmt::format("{} {:.0f}  {} {:.0f}  CL {:+.0f} KT", d.spot_ahead_m >= 0 ? "FWD" : "AFT", std::abs(d.spot_ahead_m),
                  d.spot_right_m >= 0 ? "R" : "L", std::abs(d.spot_right_m), d.closure_kt));
  // The boresight and a bearing caret to the spot under the tape.
  const float bx = std::clamp(cx + static_cast<float>(d.spot_relative_bearing_deg) * px_per_deg, t.x, t.x + t.w);
  dl->AddTriangleFilled(v(bx, t.y + t.h + 2), v(bx - 7, t.y + t.h + 14), v(bx + 7, t.y + t.h + 14), g);
}

void draw_panel(ImDrawList* dl, const FlightData& d, const PanelLayout& l, const Fonts& fo) {
  // Airspeed, 0..200 kt over 320 deg.
  {
    const Dial a = dial_face(dl, l.airspeed, 0, 200, 20, 340, 20, 10, 40, 1, fo, "KNOTS");
    needle(dl, a, a.angle(static_cast<float>(d.airspeed_kt)), 0.9f, kWhite, 3.0f);
  }
  // Attitude: as the view outside, the horizon's right end rises in a right
  // bank and the horizon drops below the aircraft symbol when the nose is up
  // (45 deg of pitch to the dial's radius).
  {
    const Rect& r = l.attitude;
    const ImVec2 c = v(r.x + r.w / 2, r.y + r.h / 2);
    const float rad = std::min(r.w, r.h) * 0.46f;
    const float phi = static_cast<float>(d.roll_deg) * kRadPerDeg;
    const float px_per_deg = rad / 45.0f;
    const float pitch_px = static_cast<float>(d.pitch_deg) * px_per_deg;
    dl->AddCircleFilled(c, rad, kSky, 72);
    // n: the screen direction from the horizon toward the ground; along: the horizon, left to right.
    const ImVec2 n = v(std::sin(phi), std::cos(phi));
    const ImVec2 along = v(std::cos(phi), -std::sin(phi));
    const auto ground = clip_circle(c, rad, n, pitch_px);
    if (ground.size() >= 3) dl->AddConvexPolyFilled(ground.data(), static_cast<int>(ground.size()), kGround);
    // Horizon line and pitch ladder every 10 deg (above the horizon: toward -n).
    for (int p = -30; p <= 30; p += 10) {
      const float off = pitch_px - static_cast<float>(p) * px_per_deg;
      if (std::abs(off) > rad * 0.9f) continue;
      const float half = p == 0 ? rad : rad * 0.25f;
      const ImVec2 m = v(c.x + n.x * off, c.y + n.y * off);
      dl->AddLine(v(m.x - along.x * half, m.y - along.y * half), v(m.x + along.x * half, m.y + along.y * half), kWhite,
                  p == 0 ? 2.0f : 1.0f);
    }
    // The fixed aircraft symbol.
    dl->AddLine(v(c.x - rad * 0.5f, c.y), v(c.x - rad * 0.15f, c.y), kAmber, 4.0f);
    dl->AddLine(v(c.x + rad * 0.15f, c.y), v(c.x + rad * 0.5f, c.y), kAmber, 4.0f);
    dl->AddCircleFilled(c, 4.0f, kAmber);
    dl->AddCircle(c, rad, 0xFF808080u, 72, 2.0f);
  }
  // Altimeter: 1000 ft per turn, long needle hundreds, short thousands.
  {
    const Dial a = dial_face(dl, l.altimeter, 0, 1000, 0, 360, 100, 20, 100, 0.01f, fo, "FT");
    const float alt = static_cast<float>(d.altitude_ft);
    needle(dl, a, std::fmod(alt, 1000.0f) / 1000.0f * 2 * kPi, 0.9f, kWhite, 3.0f);
    needle(dl, a, std::fmod(alt, 10000.0f) / 10000.0f * 2 * kPi, 0.55f, kWhite, 5.0f);
    text_centered(dl, fo.small, a.r * 0.2f, v(a.c.x, a.c.y - a.r * 0.35f), kWhite, fmt::format("{:.0f}", alt));
  }
  // Turn coordinator: the wings bank 20 deg at standard rate (3 deg/s); the ball.
  {
    const Rect& r = l.turn;
    const ImVec2 c = v(r.x + r.w / 2, r.y + r.h / 2);
    const float rad = std::min(r.w, r.h) * 0.46f;
    dl->AddCircleFilled(c, rad, kDialBg, 64);
    dl->AddCircle(c, rad, 0xFF808080u, 64, 2.0f);
    const float bank = std::clamp(static_cast<float>(d.turn_rate_dps) / 3.0f * 20.0f, -40.0f, 40.0f) * kRadPerDeg;
    const ImVec2 a = v(std::cos(bank), std::sin(bank));
    dl->AddLine(v(c.x - a.x * rad * 0.7f, c.y - a.y * rad * 0.7f), v(c.x + a.x * rad * 0.7f, c.y + a.y * rad * 0.7f),
                kWhite, 4.0f);
    for (float m : {-20.0f, 20.0f}) {
      const float mm = m * kRadPerDeg;
      dl->AddLine(v(c.x + std::cos(mm) * rad * 0.78f, c.y + std::sin(mm) * rad * 0.78f),
                  v(c.x + std::cos(mm) * rad * 0.95f, c.y + std::sin(mm) * rad * 0.95f), kWhite, 2.0f);
      dl->AddLine(v(c.x - std::cos(mm) * rad * 0.78f, c.y + std::sin(mm) * rad * 0.78f),
                  v(c.x - std::cos(mm) * rad * 0.95f, c.y + std::sin(mm) * rad * 0.95f), kWhite, 2.0f);
    }
    const float ball_y = c.y + rad * 0.5f;
    dl->AddRect(v(c.x - rad * 0.5f, ball_y - rad * 0.1f), v(c.x + rad * 0.5f, ball_y + rad * 0.1f), 0xFF808080u);
    dl->AddCircleFilled(v(c.x + static_cast<float>(d.slip_ball) * rad * 2.0f, ball_y), rad * 0.09f, kWhite);
    text_centered(dl, fo.small, rad * 0.16f, v(c.x, c.y - rad * 0.45f), 0xFFB0B0B0u, "TURN 3 DEG/S");
  }
  // Heading (HSI): the rose turns with the heading; the bearing pointer to the spot.
  {
    const Rect& r = l.heading;
    const Dial a{v(r.x + r.w / 2, r.y + r.h / 2), std::min(r.w, r.h) * 0.46f, 0, 360, 0, 360};
    dl->AddCircleFilled(a.c, a.r, kDialBg, 64);
    dl->AddCircle(a.c, a.r, 0xFF808080u, 64, 2.0f);
    const float hd = static_cast<float>(d.heading_deg);
    for (int k = 0; k < 72; ++k) {
      const float ang = (static_cast<float>(k) * 5.0f - hd) * kRadPerDeg;
      const bool big = k % 6 == 0;
      dl->AddLine(a.at(ang, a.r * (big ? 0.8f : 0.9f)), a.at(ang, a.r * 0.97f), kWhite, big ? 2.0f : 1.0f);
      if (big) {
        static const char* kCardinal[] = {"N", "3", "6", "E", "12", "15", "S", "21", "24", "W", "30", "33"};
        text_centered(dl, fo.small, a.r * 0.18f, a.at(ang, a.r * 0.66f), kWhite, kCardinal[k / 6]);
      }
    }
    const float brg = (static_cast<float>(d.spot_bearing_deg) - hd) * kRadPerDeg;
    dl->AddLine(a.at(brg + kPi, a.r * 0.5f), a.at(brg, a.r * 0.75f), 0xFFFF40FFu, 3.0f);
    dl->AddTriangleFilled(a.at(0, a.r * 0.98f), a.at(-0.08f, a.r * 1.1f), a.at(0.08f, a.r * 1.1f), kAmber);
    text_centered(dl, fo.small, a.r * 0.2f, a.c, kWhite,
                  fmt::format("{:03.0f}", std::fmod(std::round(d.heading_deg) + 360.0, 360.0)));
  }
  // Vertical speed: +-2000 ft/min, zero at 9 o'clock.
  {
    const Dial a = dial_face(dl, l.vertical_speed, -2000, 2000, 100, 440, 500, 100, 1000, 0.001f, fo, "VS 1000 FPM");
    needle(dl, a, a.angle(static_cast<float>(-d.vertical_speed_fpm)) - 2 * kPi, 0.9f, kWhite, 3.0f);
  }
  // Torque and rotor speed: vertical bars with their limits.
  const auto bar = [&](const Rect& r, float value, float lo, float hi, float limit, const char* title,
                       const char* unit) {
    const float bx = r.x + r.w * 0.35f, bw = r.w * 0.3f, by = r.y + r.h * 0.12f, bh = r.h * 0.7f;
    dl->AddRectFilled(v(bx, by), v(bx + bw, by + bh), kDialBg);
    const float u = std::clamp((value - lo) / (hi - lo), 0.0f, 1.0f);
    dl->AddRectFilled(v(bx, by + bh * (1 - u)), v(bx + bw, by + bh), value > limit ? kRed : 0xFF30D030u);
    const float ly = by + bh * (1 - std::clamp((limit - lo) / (hi - lo), 0.0f, 1.0f));
    dl->AddLine(v(bx - 6, ly), v(bx + bw + 6, ly), kRed, 3.0f);
    dl->AddRect(v(bx, by), v(bx + bw, by + bh), 0xFF808080u);
    text_centered(dl, fo.small, r.h * 0.09f, v(r.x + r.w / 2, r.y + r.h * 0.06f), 0xFFB0B0B0u, title);
    text_centered(dl, fo.small, r.h * 0.1f, v(r.x + r.w / 2, r.y + r.h * 0.9f), kWhite,
                  fmt::format("{:.0f} {}", value, unit));
  };
  bar(l.torque, static_cast<float>(d.torque_pct), 0, 120, static_cast<float>(d.torque_limit_pct), "TORQUE", "%");
  bar(l.rotor, static_cast<float>(d.rotor_pct), 80, 115, 110, "ROTOR", "%");
}

void draw_banner(ImDrawList* dl, const Rect& r, const std::string& text, unsigned colour, const Fonts& fo) {
  const float h = std::max(40.0f, r.h * 0.08f);
  const float y = r.y + r.h * 0.42f;
  dl->AddRectFilled(v(r.x, y), v(r.x + r.w, y + h), 0xC0000000u);
  text_centered(dl, fo.large, h * 0.6f, v(r.x + r.w / 2, y + h / 2), colour, text);
}

}  // namespace hsim::viewer
