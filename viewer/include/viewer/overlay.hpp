#pragma once
// The HUD (head-fixed: drawn in the view's own screen space, so it follows
// the head as in the reference system) and the glass panel of the six basic
// instruments plus torque and rotor speed, drawn with Dear ImGui's draw lists
// over the rendered world; and the link's banners.
#include <string>

#include "viewer/flight_data.hpp"

struct ImDrawList;
struct ImFont;

namespace hsim::viewer {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const noexcept { return px >= x && px < x + w && py >= y && py < y + h; }
};

// Where the HUD's fields are in a view of w x h pixels at (x, y).
struct HudLayout {
  Rect heading, airspeed, radar_height, deck_height, vertical_speed, torque, rotor, spot, cue;
};
HudLayout hud_layout(const Rect& view) noexcept;

// The panel's dials: airspeed, attitude, altimeter (top row); turn
// coordinator, heading (HSI), vertical speed (bottom row); torque and rotor
// speed on the right.
struct PanelLayout {
  Rect airspeed, attitude, altimeter, turn, heading, vertical_speed, torque, rotor;
};
PanelLayout panel_layout(const Rect& panel) noexcept;

struct Fonts {
  ImFont* small = nullptr;  // null: ImGui's default
  ImFont* large = nullptr;
};

void draw_hud(ImDrawList* dl, const FlightData& d, const HudLayout& l, const Fonts& fonts);
void draw_panel(ImDrawList* dl, const FlightData& d, const PanelLayout& l, const Fonts& fonts);
// A banner across the middle of the view (LINK LOST, waiting ...): colour 0xAABBGGRR.
void draw_banner(ImDrawList* dl, const Rect& view, const std::string& text, unsigned colour, const Fonts& fonts);

// The HUD's green (ImGui colour, 0xAABBGGRR).
inline constexpr unsigned kHudGreen = 0xFF30FF30u;

}  // namespace hsim::viewer
