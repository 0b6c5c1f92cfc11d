#pragma once
// `hsim view`: the window, its loop and its report. One process, beside
// `hsim run` on the cockpit PC or alone on an image-generator PC.
#include <cstdint>
#include <string>

#include "viewer/view.hpp"

namespace hsim::viewer {

struct ViewerOptions {
  std::string listen_host = "127.0.0.1";
  std::uint16_t listen_port = 5600;
  int head_tracker_port = 0;  // opentrack "UDP over network" port; 0 = none (the mouse turns the head)
  ViewMode view = ViewMode::kCockpit;
  int width = 1280, height = 720;
  bool fullscreen = false;
  bool vsync = true;
  bool xr = false;  // try OpenXR first
  bool hud = true;
  bool panel = true;      // the instrument panel below the windscreen (cockpit view)
  double fov_deg = 60.0;  // vertical field of view of the desktop window
  double visibility_m = 20000.0;
  int sea_components = 256;
  double duration_s = 0.0;            // 0: until the window is closed
  double exit_after_silence_s = 0.0;  // > 0: exit this long after the stream stops (tools, scripts)
  std::string screenshot;             // a PNG of the last frame drawn, written at exit
  std::string report;                 // the latency report (JSON) written at exit
  std::string frame_log;              // CSV, one line per hsim frame shown: seq, its timestamps and the swap's
  bool json = false;                  // the report on stdout at exit
  bool quiet = false;
};

// Runs until the window closes, the duration ends or SIGINT/SIGTERM.
// Returns the process exit status (2: no display or no OpenGL 3.3).
int run_viewer(const ViewerOptions& o);

}  // namespace hsim::viewer
