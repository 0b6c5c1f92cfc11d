// `hsim view`: the pilot's display (viewer/README.md). Receives the
// hsim-visual stream `hsim run` sends and draws the world, the HUD and the
// instruments; reports the stick-to-display latency up to the buffer swap.
#include <iostream>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "viewer/app.hpp"
#include "viewer/link.hpp"

namespace hsim::app {
namespace {

struct Options {
  viewer::ViewerOptions v;
  std::string listen = "127.0.0.1:5600";
  std::string view = "cockpit";
  std::string size = "1280x720";
  bool no_vsync = false, no_hud = false, no_panel = false;
};

int run(Options& o) {
  const auto colon = o.listen.rfind(':');
  try {
    o.v.listen_host = colon == std::string::npos ? o.listen : o.listen.substr(0, colon);
    o.v.listen_port =
        colon == std::string::npos ? 5600 : static_cast<std::uint16_t>(std::stoul(o.listen.substr(colon + 1)));
  } catch (const std::exception&) {
    std::cerr << fmt::format("hsim view: --listen \"{}\": expected host:port, e.g. 0.0.0.0:5600\n", o.listen);
    return 2;
  }
  if (!viewer::parse_view_mode(o.view, o.v.view)) {
    std::cerr << fmt::format("hsim view: --view \"{}\": one of cockpit, chase, deck\n", o.view);
    return 2;
  }
  if (std::sscanf(o.size.c_str(), "%dx%d", &o.v.width, &o.v.height) != 2 || o.v.width < 64 || o.v.height < 64) {
    std::cerr << fmt::format("hsim view: --size \"{}\": expected WIDTHxHEIGHT, e.g. 1920x1080\n", o.size);
    return 2;
  }
  o.v.vsync = !o.no_vsync;
  o.v.hud = !o.no_hud;
  o.v.panel = !o.no_panel;
  try {
    return viewer::run_viewer(o.v);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}

void add_view(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("view", "Draw what hsim run flies: the world, the HUD and the instruments (its own window)");
  cmd->add_option("--listen", o->listen, "host:port to receive hsim-visual on (0.0.0.0:5600: from another PC)")
      ->capture_default_str();
  cmd->add_option("--view", o->view, "cockpit | chase | deck (keys 1, 2, 3)")->capture_default_str();
  cmd->add_option("--size", o->size, "window size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--fullscreen", o->v.fullscreen, "full screen (key F)");
  cmd->add_option("--head-tracker", o->v.head_tracker_port,
                  "opentrack \"UDP over network\" port (opentrack's default is 4242); 0 = the mouse")
      ->capture_default_str();
  cmd->add_flag("--xr", o->v.xr, "render to an OpenXR headset when a runtime is present");
  cmd->add_option("--fov-deg", o->v.fov_deg, "vertical field of view of the window")->capture_default_str();
  cmd->add_option("--visibility-m", o->v.visibility_m, "meteorological visibility (fog)")->capture_default_str();
  cmd->add_option("--sea-components", o->v.sea_components, "wave components summed per vertex (the most energetic)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--no-vsync", o->no_vsync, "swap without waiting for the display's refresh");
  cmd->add_flag("--no-hud", o->no_hud, "no HUD (key H)");
  cmd->add_flag("--no-panel", o->no_panel, "no instrument panel (key P)");
  cmd->add_option("--duration-s", o->v.duration_s, "exit after this long (0: when the window closes)")
      ->capture_default_str();
  cmd->add_option("--exit-after-silence-s", o->v.exit_after_silence_s,
                  "exit this long after the stream stops (0: never; for scripts and tools/latency)");
  cmd->add_option("--screenshot", o->v.screenshot, "write the last frame drawn as a PNG at exit");
  cmd->add_option("--report", o->v.report, "write the latency report (JSON) at exit");
  cmd->add_flag("--json", o->v.json, "print the latency report (JSON) at exit");
  cmd->add_option("--frame-log", o->v.frame_log,
                  "CSV of every hsim frame shown: its timestamps and the swap's (tools/latency)");
  cmd->add_flag("--quiet", o->v.quiet, "no status lines");
  cmd->callback([o] { exit_code() = run(*o); });
}

const Registrar kRegister{"view", 15, &add_view};

}  // namespace
}  // namespace hsim::app
