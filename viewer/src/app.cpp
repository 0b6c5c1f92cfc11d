#include "viewer/app.hpp"

#include <SDL.h>
#include <arpa/inet.h>
#include <epoxy/gl.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rt/histogram.hpp"
#include "rt/time.hpp"
#include "viewer/flight_data.hpp"
#include "viewer/link.hpp"
#include "viewer/overlay.hpp"
#include "viewer/renderer.hpp"
#include "viewer/xr.hpp"

namespace hsim::viewer {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// opentrack's "UDP over network" output on a port of this host.
class HeadTracker {
 public:
  explicit HeadTracker(int port) {
    if (port <= 0) return;
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw LinkError(
          fmt::format("hsim view: cannot listen for the head tracker on port {}: {}", port, std::strerror(errno)));
    }
  }
  ~HeadTracker() {
    if (fd_ >= 0) ::close(fd_);
  }
  HeadTracker(const HeadTracker&) = delete;
  HeadTracker& operator=(const HeadTracker&) = delete;
  bool active() const { return fd_ >= 0; }
  void poll(HeadPose& pose) {
    if (fd_ < 0) return;
    std::array<std::byte, 256> buf;
    for (;;) {
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n < 0) return;
      if (decode_opentrack(buf.data(), static_cast<std::size_t>(n), pose))
        ++poses_;
      else
        ++rejected_;
    }
  }
  std::uint64_t poses() const { return poses_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  int fd_ = -1;
  std::uint64_t poses_ = 0, rejected_ = 0;
};

// The parts of the stick-to-display chain of each newly shown frame.
struct Chain {
  static constexpr std::size_t kBins = 200'000;  // 1 us bins up to 200 ms
  rt::Histogram<kBins> read_to_send, send_to_receive, receive_to_drawn, drawn_to_swap, read_to_swap, frame_interval;
  rt::Histogram<kBins> inceptor_to_swap;  // the inceptor sample's kernel receive in hsim -> swap
  std::uint64_t over_dt = 0;
};

nlohmann::json stats(const rt::Histogram<Chain::kBins>& h) {
  return {{"count", h.count()},
          {"p50_us", h.percentile_us(0.5)},
          {"p99_us", h.percentile_us(0.99)},
          {"max_us", static_cast<double>(h.max_ns()) * 1e-3}};
}

void scene_line(const hal::VisualScene& s, const SeaSurface& sea) {
  std::cerr << fmt::format(
      "hsim view: scene {} revision {}: {}, {}, {}; sea Hs {:.2f} m Tp {:.1f} s, {} of {} components drawn ({:.0f} % "
      "of the variance)\n",
      s.run_id, s.revision, hal::scene_name(s.scenario), hal::scene_name(s.aircraft), hal::scene_name(s.ship_name),
      s.sea.hs_m, s.sea.tp_s, sea.size(), sea.sea().size(), sea.variance_fraction() * 100.0);
}

}  // namespace

int run_viewer(const ViewerOptions& o) {
  g_stop.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Link link(o.listen_host, o.listen_port);
  HeadTracker tracker(o.head_tracker_port);
  std::string xr_note;
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::cerr << fmt::format("hsim view: no display ({}); set DISPLAY, or run under xvfb-run\n", SDL_GetError());
    return 2;
  }
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
  const Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE |
                       (o.fullscreen ? static_cast<Uint32>(SDL_WINDOW_FULLSCREEN_DESKTOP) : 0u);
  SDL_Window* win =
      SDL_CreateWindow("hsim view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, o.width, o.height, flags);
  SDL_GLContext ctx = win != nullptr ? SDL_GL_CreateContext(win) : nullptr;
  if (ctx == nullptr) {
    std::cerr << fmt::format("hsim view: no OpenGL 3.3 core context ({})\n", SDL_GetError());
    if (win != nullptr) SDL_DestroyWindow(win);
    SDL_Quit();
    return 2;
  }
  SDL_GL_SetSwapInterval(o.vsync ? 1 : 0);
  const std::string gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string gl_version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  Fonts fonts;
  for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono-Bold.ttf"}) {
    if (std::filesystem::exists(path)) {
      fonts.small = io.Fonts->AddFontFromFileTTF(path, 18.0f);
      fonts.large = io.Fonts->AddFontFromFileTTF(path, 32.0f);
    }
  }
  ImGui_ImplSDL2_InitForOpenGL(win, ctx);
  ImGui_ImplOpenGL3_Init("#version 330");
  int status = 0;
  std::unique_ptr<XrStereo> xr;
  if (o.xr) {
    std::string why;
    xr = XrStereo::open(win, why);
    xr_note = xr ? fmt::format("stereo on the headset of OpenXR runtime {}; the window mirrors the cockpit view",
                               xr->runtime())
                 : fmt::format("{}: showing the desktop window", why);
    std::cerr << "hsim view --xr: " << xr_note << "\n";
  }
  {
    auto renderer = std::make_unique<Renderer>();
    const auto chain_storage = std::make_unique<Chain>();  // 9.6 MB of histograms: not on the stack
    Chain& chain = *chain_storage;
    ViewInput input;
    input.mode = o.view;
    HeadPose mouse_head;
    std::uint64_t scenes_seen = 0;
    std::uint64_t last_seq = 0;
    std::int64_t last_swap = 0;
    std::uint64_t frames_drawn = 0;
    bool hud = o.hud, panel = o.panel, fullscreen = o.fullscreen;
    bool dragging = false;
    const std::int64_t t0 = rt::monotonic_now();
    std::vector<std::uint8_t> shot;
    int shot_w = 0, shot_h = 0;
    const std::string where = fmt::format("{}:{}", link.address(), link.port());
    std::FILE* frame_log = nullptr;
    if (!o.frame_log.empty()) {
      frame_log = std::fopen(o.frame_log.c_str(), "w");
      if (frame_log == nullptr) throw LinkError("hsim view: cannot write the frame log " + o.frame_log);
      std::fputs("seq,tick,inceptor_seq,inceptor_rx_ns,dynamics_read_ns,visual_send_ns,viewer_rx_ns,drawn_ns,swap_ns\n",
                 frame_log);
    }
    const std::string driver = SDL_GetCurrentVideoDriver() != nullptr ? SDL_GetCurrentVideoDriver() : "?";
    if (driver == "offscreen" || driver == "dummy") {
      std::cerr << fmt::format(
          "hsim view: no display (SDL video driver \"{}\"): drawing offscreen, nothing is shown; set DISPLAY\n",
          driver);
    }
    if (!o.quiet)
      std::cerr << fmt::format(
          "hsim view: listening on {} ({}, {}); keys 1 cockpit, 2 chase, 3 deck, H HUD, P panel, F full screen, Q "
          "quit\n",
          where, gl_renderer, gl_version);
    for (bool last = false; !last;) {
      const std::int64_t now = rt::monotonic_now();
      last = g_stop.load() || (o.duration_s > 0.0 && now - t0 >= static_cast<std::int64_t>(o.duration_s * 1e9)) ||
             (o.exit_after_silence_s > 0.0 && link.has_frame() &&
              now - link.frame_rx_ns() >= static_cast<std::int64_t>(o.exit_after_silence_s * 1e9));
      SDL_Event e;
      while (SDL_PollEvent(&e)) {
        ImGui_ImplSDL2_ProcessEvent(&e);
        if (e.type == SDL_QUIT) last = true;
        if (e.type == SDL_KEYDOWN) {
          switch (e.key.keysym.sym) {
            case SDLK_1: input.mode = ViewMode::kCockpit; break;
            case SDLK_2: input.mode = ViewMode::kChase; break;
            case SDLK_3: input.mode = ViewMode::kDeck; break;
            case SDLK_h: hud = !hud; break;
            case SDLK_p: panel = !panel; break;
            case SDLK_r:
              mouse_head = {};
              input.orbit_yaw_deg = input.orbit_pitch_deg = 0;
              break;
            case SDLK_f:
              fullscreen = !fullscreen;
              SDL_SetWindowFullscreen(win, fullscreen ? SDL_WINDOW_FULLSCREEN_DESKTOP : 0);
              break;
            case SDLK_ESCAPE:
            case SDLK_q: last = true; break;
            default: break;
          }
        }
        if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_LEFT) dragging = true;
        if (e.type == SDL_MOUSEBUTTONUP && e.button.button == SDL_BUTTON_LEFT) dragging = false;
        if (e.type == SDL_MOUSEMOTION && dragging) {
          const double dx = e.motion.xrel * 0.2, dy = -e.motion.yrel * 0.2;
          if (input.mode == ViewMode::kCockpit) {
            mouse_head.yaw_deg = std::clamp(mouse_head.yaw_deg + dx, -170.0, 170.0);
            mouse_head.pitch_deg = std::clamp(mouse_head.pitch_deg + dy, -80.0, 80.0);
          } else {
            input.orbit_yaw_deg += dx;
            input.orbit_pitch_deg = std::clamp(input.orbit_pitch_deg + dy, -60.0, 75.0);
          }
        }
        if (e.type == SDL_MOUSEWHEEL && input.mode == ViewMode::kChase) {
          input.chase_distance_m = std::clamp(input.chase_distance_m * (e.wheel.y > 0 ? 0.9 : 1.1), 12.0, 400.0);
        }
      }
      if (xr && !xr->poll()) last = true;
      link.poll();
      input.head = mouse_head;
      if (tracker.active()) tracker.poll(input.head);
      if (link.scene_changes() != scenes_seen) {
        scenes_seen = link.scene_changes();
        renderer->set_scene(link.scene(), static_cast<std::size_t>(std::max(0, o.sea_components)));
        if (!o.quiet) scene_line(link.scene(), renderer->sea());
      }
      // The headset: each eye from the design eye point moved by the headset's
      // pose, the HUD head-locked (drawn at the same place in both eyes: at
      // infinity, as a collimated HUD).
      if (xr && xr->running() && link.has_frame()) {
        ViewInput seat;
        seat.mode = ViewMode::kCockpit;
        const hal::VisualFrame& fx = link.frame();
        const FlightData fd = flight_data(fx, link.scene());
        DrawOptions d;
        d.visibility_m = o.visibility_m;
        d.draw_body = false;
        xr->frame(view_camera(fx, link.scene(), seat), d.near_m, d.far_m,
                  [&](int, const Camera& cam, const Mat4f& proj, int ew, int eh) {
                    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
                    renderer->draw(fx, cam, proj, d);
                    if (!hud) return;
                    ImGuiIO& eio = ImGui::GetIO();
                    eio.DisplaySize = ImVec2(static_cast<float>(ew), static_cast<float>(eh));
                    eio.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
                    ImGui_ImplOpenGL3_NewFrame();
                    ImGui::NewFrame();
                    const float m = 0.2f;  // the HUD in the middle of the eye's field, where it is sharp
                    draw_hud(
                        ImGui::GetForegroundDrawList(), fd,
                        hud_layout(Rect{static_cast<float>(ew) * m, static_cast<float>(eh) * m,
                                        static_cast<float>(ew) * (1 - 2 * m), static_cast<float>(eh) * (1 - 2 * m)}),
                        fonts);
                    ImGui::Render();
                    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
                  });
      }
      int w = 0, h = 0;
      SDL_GL_GetDrawableSize(win, &w, &h);
      const bool cockpit = input.mode == ViewMode::kCockpit;
      const int panel_h = cockpit && panel ? h * 3 / 10 : 0;
      const Rect view{0.0f, 0.0f, static_cast<float>(w), static_cast<float>(h - panel_h)};
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      const bool have = link.has_frame();
      const hal::VisualFrame& f = link.frame();
      if (have) {
        glViewport(0, panel_h, w, h - panel_h);
        const Camera cam = view_camera(f, link.scene(), input);
        DrawOptions d;
        d.visibility_m = o.visibility_m;
        d.draw_body = !cockpit;
        const double aspect = static_cast<double>(w) / std::max(1, h - panel_h);
        renderer->draw(f, cam, perspective(o.fov_deg * 3.14159265358979 / 180.0, aspect, d.near_m, d.far_m), d);
        glViewport(0, 0, w, h);
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplSDL2_NewFrame();
      ImGui::NewFrame();
      ImDrawList* dl = ImGui::GetForegroundDrawList();
      if (have) {
        const FlightData fd = flight_data(f, link.scene());
        if (hud && cockpit) draw_hud(dl, fd, hud_layout(view), fonts);
        if (panel_h > 0) {
          const Rect pr{0.0f, static_cast<float>(h - panel_h), static_cast<float>(w), static_cast<float>(panel_h)};
          dl->AddRectFilled(ImVec2(pr.x, pr.y), ImVec2(pr.x + pr.w, pr.y + pr.h), 0xFF161616u);
          draw_panel(dl, fd, panel_layout(pr), fonts);
        }
        if (!cockpit) {
          dl->AddText(fonts.small, 18.0f, ImVec2(10, 10), kHudGreen,
                      fmt::format("{} view  {:.0f} kt  {:.0f} ft  spot {:.0f} m", to_string(input.mode), fd.airspeed_kt,
                                  fd.radar_height_ft, fd.spot_distance_m)
                          .c_str());
        }
      }
      const LinkState ls = link.state(now);
      if (ls == LinkState::kWaiting) draw_banner(dl, view, "waiting for hsim on " + where, 0xFFFFFFFFu, fonts);
      if (ls == LinkState::kLost) draw_banner(dl, view, "LINK LOST", 0xFF2020FFu, fonts);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glFinish();
      const std::int64_t t_drawn = rt::monotonic_now();
      if (last && !o.screenshot.empty()) {
        shot = read_pixels(w, h);
        shot_w = w;
        shot_h = h;
      }
      SDL_GL_SwapWindow(win);
      const std::int64_t t_swap = rt::monotonic_now();
      ++frames_drawn;
      if (last_swap != 0) chain.frame_interval.add(t_swap - last_swap);
      last_swap = t_swap;
      // A frame shown for the first time: its chain from the dynamics' read of the stick to this swap.
      if (have && f.seq != last_seq) {
        last_seq = f.seq;
        const hal::VisualTimestamps& ts = f.t;
        if (ts.dynamics_read_ns != 0 && ts.visual_send_ns != 0) {
          chain.read_to_send.add(ts.visual_send_ns - ts.dynamics_read_ns);
          chain.send_to_receive.add(link.frame_rx_ns() - ts.visual_send_ns);
          chain.read_to_swap.add(t_swap - ts.dynamics_read_ns);
          const double dt = link.scene().dynamics_dt_s;
          if (dt > 0.0 && static_cast<double>(t_swap - ts.dynamics_read_ns) > dt * 1e9) ++chain.over_dt;
        }
        if (ts.inceptor_rx_ns != 0) chain.inceptor_to_swap.add(t_swap - ts.inceptor_rx_ns);
        chain.receive_to_drawn.add(t_drawn - link.frame_rx_ns());
        chain.drawn_to_swap.add(t_swap - t_drawn);
        if (frame_log != nullptr) {
          std::fprintf(frame_log, "%llu,%llu,%llu,%lld,%lld,%lld,%lld,%lld,%lld\n",
                       static_cast<unsigned long long>(f.seq), static_cast<unsigned long long>(f.tick),
                       static_cast<unsigned long long>(f.inceptor_seq), static_cast<long long>(ts.inceptor_rx_ns),
                       static_cast<long long>(ts.dynamics_read_ns), static_cast<long long>(ts.visual_send_ns),
                       static_cast<long long>(link.frame_rx_ns()), static_cast<long long>(t_drawn),
                       static_cast<long long>(t_swap));
        }
      }
    }
    if (frame_log != nullptr) std::fclose(frame_log);
    if (!o.screenshot.empty()) {
      if (shot.empty() || !write_png(o.screenshot.c_str(), shot_w, shot_h, shot)) {
        std::cerr << "hsim view: could not write the screenshot " << o.screenshot << "\n";
        status = 1;
      }
    }
    const LinkCounters& c = link.counters();
    nlohmann::json r = {
        {"display", {{"gl_renderer", gl_renderer}, {"gl_version", gl_version}, {"vsync", o.vsync}}},
        {"frames_drawn", frames_drawn},
        {"frame_interval", stats(chain.frame_interval)},
        {"link",
         {{"listen", where},
          {"frames", c.frames},
          {"scenes", c.scenes},
          {"stale", c.stale},
          {"rejected",
           {{"bad_magic", c.bad_magic},
            {"bad_version", c.bad_version},
            {"bad_length", c.bad_length},
            {"bad_value", c.bad_value}}}}},
        {"latency",
         {{"dynamics_read_to_send", stats(chain.read_to_send)},
          {"send_to_receive", stats(chain.send_to_receive)},
          {"receive_to_drawn", stats(chain.receive_to_drawn)},
          {"drawn_to_swap", stats(chain.drawn_to_swap)},
          {"dynamics_read_to_swap", stats(chain.read_to_swap)},
          {"inceptor_receive_to_swap", stats(chain.inceptor_to_swap)},
          {"over_one_dt", chain.over_dt},
          {"dt_s", link.scene().dynamics_dt_s}}},
        {"scene", link.has_scene() ? nlohmann::json{{"run_id", link.scene().run_id},
                                                    {"revision", link.scene().revision},
                                                    {"scenario", std::string(hal::scene_name(link.scene().scenario))},
                                                    {"sea_components_drawn", renderer->sea().size()},
                                                    {"sea_variance_drawn", renderer->sea().variance_fraction()}}
                                   : nlohmann::json(nullptr)},
        {"head_tracker", tracker.active() ? nlohmann::json{{"poses", tracker.poses()}, {"rejected", tracker.rejected()}}
                                          : nlohmann::json(nullptr)},
        {"xr", o.xr ? nlohmann::json{{"note", xr_note},
                                     {"stereo", xr != nullptr},
                                     {"frames_submitted", xr ? xr->frames_submitted() : 0}}
                    : nlohmann::json(nullptr)}};
    if (o.json) std::cout << r.dump(2) << "\n";
    if (!o.report.empty()) {
      std::ofstream out(o.report);
      out << r.dump(2) << "\n";
      if (!out) {
        std::cerr << "hsim view: could not write the report " << o.report << "\n";
        status = 1;
      }
    }
    if (!o.quiet) {
      std::cerr << fmt::format(
          "hsim view: {} frames drawn, {} hsim frames received, {} rejected; stick-to-swap p50 {:.0f} us, p99 {:.0f} "
          "us, {} over one dt\n",
          frames_drawn, c.frames, c.rejected(), chain.read_to_swap.percentile_us(0.5),
          chain.read_to_swap.percentile_us(0.99), chain.over_dt);
    }
  }
  xr.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  SDL_GL_DeleteContext(ctx);
  SDL_DestroyWindow(win);
  SDL_Quit();
  return status;
}

}  // namespace hsim::viewer
