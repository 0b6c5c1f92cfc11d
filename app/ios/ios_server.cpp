#include "ios/ios_server.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <httplib.h>

#include "common/units.hpp"
#include "ios/ios_page.hpp"  // generated from page.html (kIosPage)
#include "pilot/pilot.hpp"
#include "rt/report.hpp"
#include "run_events.hpp"

namespace hsim::app {
namespace {

constexpr double kSeaFadeS = 60.0;  // a sea change's default duration

const char* cue_name(ship::LandingCue c) {
  switch (c) {
    case ship::LandingCue::kRed: return "red";
    case ship::LandingCue::kAmber: return "amber";
    case ship::LandingCue::kGreen: return "green";
  }
  return "?";
}

// Direction the air comes from (deg, 0..360) and speed (kt) of an NED velocity of the air.
std::pair<double, double> from_and_speed(double n, double e) {
  const double speed = std::hypot(n, e);
  double from = units::rad_to_deg(std::atan2(-e, -n));
  if (from < 0) from += 360.0;
  return {speed < 1e-9 ? 0.0 : from, units::mps_to_kt(speed)};
}

double number_field(const nlohmann::json& body, const char* key, double lo, double hi, const char* unit,
                    std::string& err) {
  if (!err.empty()) return 0.0;
  if (!body.contains(key)) {
    err = fmt::format("'{}' is missing ({} in [{}, {}])", key, unit, lo, hi);
    return 0.0;
  }
  const nlohmann::json& v = body.at(key);
  if (!v.is_number()) {
    err = fmt::format("'{}' must be a number ({})", key, unit);
    return 0.0;
  }
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) {
    err = fmt::format("'{}' = {} is outside [{}, {}] {}", key, x, lo, hi, unit);
    return 0.0;
  }
  return x;
}

}  // namespace

bool is_loopback(const std::string& host) {
  in_addr a{};
  if (host == "localhost") return true;
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  in6_addr a6{};
  if (inet_pton(AF_INET6, host.c_str(), &a6) == 1) return IN6_IS_ADDR_LOOPBACK(&a6);
  return false;
}

IosOptions parse_ios_address(const std::string& spec) {
  IosOptions o;
  std::string port = spec;
  if (const std::size_t colon = spec.rfind(':'); colon != std::string::npos) {
    o.host = spec.substr(0, colon);
    port = spec.substr(colon + 1);
    if (o.host.size() >= 2 && o.host.front() == '[' && o.host.back() == ']') o.host = o.host.substr(1, o.host.size() - 2);
    in_addr a{};
    in6_addr a6{};
    if (o.host.empty() || (o.host != "localhost" && inet_pton(AF_INET, o.host.c_str(), &a) != 1 &&
                           inet_pton(AF_INET6, o.host.c_str(), &a6) != 1)) {
      throw std::runtime_error(fmt::format("--ios {}: '{}' is not an IP address", spec, o.host));
    }
  }
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || end != port.c_str() + port.size() || p < 0 || p > 65535) {
    throw std::runtime_error(fmt::format("--ios {}: the port must be a number in [0, 65535] ([ADDR:]PORT)", spec));
  }
  o.port = static_cast<int>(p);
  return o;
}

namespace {
bool bool_field(const nlohmann::json& body, const char* key, bool fallback, std::string& err) {
  if (!err.empty() || !body.contains(key)) return fallback;
  if (!body.at(key).is_boolean()) {
    err = fmt::format("'{}' must be true or false", key);
    return fallback;
  }
  return body.at(key).get<bool>();
}
}  // namespace

std::string parse_ios_command(const nlohmann::json& body, int engine_count, IosRequest& out) {
  if (!body.is_object()) return "the body must be a JSON object such as {\"command\": \"freeze\"}";
  if (!body.contains("command") || !body.at("command").is_string()) return "'command' (a string) is missing";
  const std::string c = body.at("command").get<std::string>();
  std::string err;
  out = IosRequest{};
  tasks::IosCommand& k = out.command;
  namespace cmd = tasks::cmd;
  if (c == "freeze") {
    k.what = cmd::Freeze{};
  } else if (c == "run") {
    k.what = cmd::Run{};
  } else if (c == "wind") {
    cmd::Wind w;
    w.from_deg = number_field(body, "from_deg", 0.0, 360.0, "deg, the direction the wind blows from", err);
    w.speed_kt = number_field(body, "speed_kt", 0.0, 80.0, "kt", err);
    k.what = w;
  } else if (c == "reset") {
    k.what = cmd::Restart{};
    out.restart.to_start = true;
  } else if (c == "reposition") {
    k.what = cmd::Restart{};
    out.restart.rel_x_m = number_field(body, "x_m", -3000.0, 3000.0, "m forward of the landing spot, ship axes", err);
    out.restart.rel_y_m = number_field(body, "y_m", -3000.0, 3000.0, "m starboard of the landing spot, ship axes", err);
    out.restart.height_m = number_field(body, "height_m", 1.0, 600.0, "m of the wheels over the deck", err);
  } else if (c == "ship") {
    cmd::Ship sh;
    sh.speed_kt = number_field(body, "speed_kt", 0.0, 30.0, "kt", err);
    sh.heading_deg = number_field(body, "heading_deg", 0.0, 360.0, "deg true", err);
    k.what = sh;
  } else if (c == "sea") {
    cmd::Sea sea;
    if (body.contains("sea_state")) {
      if (body.contains("hs_m") || body.contains("tp_s")) return "give either 'sea_state' or 'hs_m' and 'tp_s', not both";
      const double n = number_field(body, "sea_state", 2.0, 8.0, "(Bales 1983, North Atlantic)", err);
      ship::SeaParams sp;
      if (err.empty() && (n != std::floor(n) || !ship::SeaParams::from_sea_state(static_cast<int>(n), sp))) {
        err = "'sea_state' must be a whole number in [2, 8]";
      }
      sea.hs_m = sp.hs_m;
      sea.tp_s = sp.tp_s;
    } else {
      sea.hs_m = number_field(body, "hs_m", 0.0, 14.0, "m, the significant wave height (or give 'sea_state')", err);
      sea.tp_s = number_field(body, "tp_s", 3.0, 25.0, "s, the peak period", err);
    }
    // Where the waves come from, turned into where they go by queue(); unchanged if not given (NaN).
    sea.toward_deg = body.contains("from_deg")
                         ? number_field(body, "from_deg", 0.0, 360.0, "deg true, where the waves come from", err)
                         : std::nan("");
    sea.fade_s = body.contains("fade_s") ? number_field(body, "fade_s", 5.0, 600.0, "s, the time the change takes", err)
                                         : kSeaFadeS;
    k.what = sea;
  } else if (c == "autopilot") {
    if (!body.contains("engaged")) err = "'engaged' (true or false) is missing";
    k.what = cmd::Autopilot{bool_field(body, "engaged", false, err)};
  } else if (c == "afcs") {
    std::uint32_t bits = 0;
    for (const tasks::AfcsModeName& m : tasks::kAfcsModeNames) {
      if (bool_field(body, m.name, m.bit == tasks::kAfcsSas, err)) bits |= m.bit;  // SAS on unless said, holds off
    }
    for (const auto& [key, v] : body.items()) {
      const bool known = key == "command" || std::any_of(tasks::kAfcsModeNames.begin(), tasks::kAfcsModeNames.end(),
                                                         [&key](const tasks::AfcsModeName& m) { return key == m.name; });
      if (err.empty() && !known) {
        err = fmt::format("unknown AFCS mode '{}' (sas, attitude, altitude, radar_altitude, heading, airspeed)", key);
      }
    }
    k.what = cmd::Afcs{bits};
  } else if (c == "failure") {
    if (!body.contains("failure") || !body.at("failure").is_string()) {
      return "'failure' is missing (engine, all_engines, sas, tail_rotor_drive, inceptor)";
    }
    const std::string f = body.at("failure").get<std::string>();
    int which = -1;
    for (int i = 0; i < static_cast<int>(tasks::Failure::kCount); ++i) {
      if (f == tasks::to_string(static_cast<tasks::Failure>(i))) which = i;
    }
    if (which < 0) return fmt::format("unknown failure '{}' (engine, all_engines, sas, tail_rotor_drive, inceptor)", f);
    cmd::Fail fl;
    fl.which = static_cast<tasks::Failure>(which);
    fl.active = bool_field(body, "active", true, err);
    if (fl.which == tasks::Failure::kEngine) {
      const double n = number_field(body, "engine", 1.0, engine_count, "the engine's number", err);
      if (err.empty() && n != std::floor(n)) err = "'engine' must be a whole number";
      fl.index = static_cast<int>(n);
    } else if (fl.which == tasks::Failure::kInceptor) {
      hal::Axis axis{};
      if (!body.contains("axis") || !body.at("axis").is_string() ||
          !hal::parse_axis(body.at("axis").get<std::string>(), axis)) {
        err = "'axis' must be one of cyclic_x, cyclic_y, collective, pedals";
      }
      fl.index = static_cast<int>(axis);
    }
    k.what = fl;
  } else {
    return fmt::format("unknown command '{}' (freeze, run, wind, reset, reposition, ship, sea, autopilot, afcs, failure)", c);
  }
  return err;
}

struct IosServer::Impl {
  IosOptions opt;
  tasks::Simulation& sim;
  const rt::Executive& ex;
  const RunEventLog* events;
  httplib::Server server;
  std::thread thread;
  int port = 0;
  std::mutex push_mutex;  // one producer of the command ring at a time
  std::uint32_t next_seq = 1;
  std::uint32_t restarts_sent = 0;
  std::atomic<std::uint32_t> queued{0};
  std::atomic<bool> stopping{false};

  Impl(const IosOptions& o, tasks::Simulation& s, const rt::Executive& e, const RunEventLog* ev)
      : opt(o), sim(s), ex(e), events(ev) {}

  bool authorised(const httplib::Request& req) const {
    if (opt.token.empty()) return true;
    if (req.get_param_value("token") == opt.token) return true;
    return req.get_header_value("Authorization") == "Bearer " + opt.token;
  }

  nlohmann::json scenario() const {
    const tasks::SimSetup& s = sim.setup();
    const auto& deck = s.ship.deck;
    return {{"scenario", s.scenario.name},
            {"description", s.scenario.description},
            {"approach", s.scenario.approach},
            {"sea_state", s.scenario.sea_state},
            {"waves_toward_deg", s.sea.toward_deg},
            {"ship", {{"name", s.ship.name},
                      {"length_m", s.ship.hull.main.length_pp_m},
                      {"beam_m", s.ship.hull.main.beam_m},
                      {"spot_x_m", deck.spot_ship_m.x()},
                      {"spot_y_m", deck.spot_ship_m.y()},
                      {"deck_aft_m", deck.spot_ship_m.x() + deck.x_aft_m},
                      {"deck_fwd_m", deck.spot_ship_m.x() + deck.x_fwd_m},
                      {"deck_half_width_m", deck.half_width_m}}},
            {"start", {{"x_m", s.scenario.start_x_m}, {"y_m", s.scenario.start_y_m}, {"height_m", s.scenario.start_height_m}}},
            {"dt_s", s.dt_s},
            {"token_required", !opt.token.empty()}};
  }

  nlohmann::json status() const {
    tasks::SimState st;
    const bool stepped = sim.state().read(st) != 0;
    const tasks::MissionStatus m = sim.mission();
    const std::uint64_t k = ex.ticks_done();
    const tasks::SimClock::Phase ph = sim.instructor().clock.at(k);
    const double tick_s = static_cast<double>(ex.options().tick_ns) * 1e-9;
    constexpr double d = units::kDegPerRad;
    const double dist = std::hypot(st.rel_pos_m[0], st.rel_pos_m[1]);
    // Closure: the rate at which the horizontal distance to the spot shrinks.
    const double closure =
        dist > 1e-6 ? -(st.rel_pos_m[0] * st.rel_vel_mps[0] + st.rel_pos_m[1] * st.rel_vel_mps[1]) / dist : 0.0;
    const auto [wind_from, wind_kt] = from_and_speed(st.wind_ned_mps[0], st.wind_ned_mps[1]);
    // Wind over deck: the air relative to the moving ship, from the bow (deg, + starboard).
    const double sh = st.ship_heading_rad;
    const double ship_n = st.ship_speed_mps * std::cos(sh), ship_e = st.ship_speed_mps * std::sin(sh);
    const auto [wod_from, wod_kt] = from_and_speed(st.wind_ned_mps[0] - ship_n, st.wind_ned_mps[1] - ship_e);
    double wod_rel = wod_from - units::rad_to_deg(sh);
    while (wod_rel > 180.0) wod_rel -= 360.0;
    while (wod_rel < -180.0) wod_rel += 360.0;
    nlohmann::json j;
    j["t_s"] = stepped ? st.t_s : 0.0;
    j["frozen"] = ph.frozen;
    j["freeze_planned"] = sim.instructor().clock.planned_frozen();
    j["frozen_s"] = static_cast<double>(k - ph.sim_tick) * tick_s;
    j["ios_seq"] = st.ios_seq;
    j["aircraft"] = {{"rel_m", {st.rel_pos_m[0], st.rel_pos_m[1], st.rel_pos_m[2]}},
                     {"rel_vel_mps", {st.rel_vel_mps[0], st.rel_vel_mps[1], st.rel_vel_mps[2]}},
                     {"distance_m", dist},
                     {"closure_mps", closure},
                     {"height_over_deck_m", st.wheel_height_over_deck_m},
                     // Over the calm-water deck (the frame the automatic pilot flies, and a reset places in).
                     {"mean_rel_m", {st.mean_rel_pos_m[0], st.mean_rel_pos_m[1], st.mean_rel_pos_m[2]}},
                     {"height_over_mean_deck_m", st.wheel_height_over_mean_deck_m},
                     {"radar_height_m", st.radar_height_m},
                     {"heading_deg", st.heading_rad * d},
                     {"roll_deg", st.roll_rad * d},
                     {"pitch_deg", st.pitch_rad * d},
                     {"airspeed_kt", units::mps_to_kt(st.airspeed_mps)},
                     {"climb_mps", st.climb_rate_mps},
                     {"torque_kNm", st.main_torque_Nm / 1e3},
                     {"rotor_radps", st.rotor_speed_radps},
                     {"power_kW", st.total_power_W / 1e3},
                     {"legs_on_deck", st.legs_on_deck},
                     {"human_in_control", st.human_in_control}};
    j["ship"] = {{"heading_deg", sh * d},
                 {"speed_kt", units::mps_to_kt(st.ship_speed_mps)},
                 {"roll_deg", st.ship_roll_rad * d},
                 {"pitch_deg", st.ship_pitch_rad * d},
                 {"heave_m", st.ship_heave_m}};
    j["deck"] = {{"roll_deg", st.deck_roll_deg},
                 {"pitch_deg", st.deck_pitch_deg},
                 {"heave_rate_mps", st.deck_heave_rate_mps},
                 {"energy_index", st.deck_energy_index},
                 {"cue", cue_name(st.deck_cue)}};
    const auto sea = [](const tasks::SeaSummary& x) {
      nlohmann::json o = {{"hs_m", x.hs_m}, {"tp_s", x.tp_s}, {"toward_deg", x.toward_deg}, {"from_deg", x.from_deg()}};
      if (const int n = ship::bales_sea_state_of(x.hs_m, x.tp_s); n != 0) o["sea_state"] = n;
      return o;
    };
    j["sea"] = sea(st.sea);
    if (st.sea_change_progress >= 0.0) j["sea"]["changing"] = {{"progress", st.sea_change_progress}, {"to", sea(st.sea_incoming)}};
    j["wind"] = {{"from_deg", wind_from}, {"speed_kt", wind_kt}, {"over_deck_kt", wod_kt}, {"over_deck_from_bow_deg", wod_rel}};
    j["mission"] = {{"phase", pilot::to_string(static_cast<pilot::Phase>(st.pilot_phase))},
                    {"result", mission::to_string(m.result)},
                    {"finished", m.finished},
                    {"reason", m.reason}};
    nlohmann::json tasks_j = nlohmann::json::array();
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const rt::TaskStats& ts = ex.stats(i);
      tasks_j.push_back({{"name", ex.table()[i].name},
                         {"misses", ts.deadline_misses.load(std::memory_order_relaxed)},
                         {"wakeup_max_us", static_cast<double>(ts.wakeup_max_ns.load(std::memory_order_relaxed)) / 1e3}});
    }
    j["executive"] = {{"ticks", k}, {"tasks", tasks_j}};
    if (const auto* lat = sim.visual_latency(); lat != nullptr) {
      tasks::VisualLatencyReport r;
      if (lat->read(r) != 0) {
        j["latency"] = {{"frames", r.frames}, {"over_budget", r.over_budget}, {"budget_us", r.budget_us}, {"last_us", r.last_us},
                        {"p50_us", r.p50_us}, {"p99_us", r.p99_us}, {"max_us", r.max_us}};
      }
    }
    nlohmann::json failed_engines = nlohmann::json::array();
    for (int e = 0; e < sim.setup().aircraft.engines.count; ++e) {
      if (((st.failures.engines >> e) & 1U) != 0) failed_engines.push_back(e + 1);
    }
    nlohmann::json held = nlohmann::json::array();
    for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
      if (((st.failures.inceptor_axes >> a) & 1U) != 0) held.push_back(std::string(hal::axis_name(static_cast<hal::Axis>(a))));
    }
    j["failures"] = {{"engines", failed_engines},
                     {"sas", st.failures.sas},
                     {"tail_rotor_drive", st.failures.tail_rotor_drive},
                     {"inceptor_axes", held}};
    const afcs::ModeRequest& scen = sim.setup().afcs_modes;
    const afcs::ModeRequest m2 = (st.afcs_modes & tasks::kAfcsSetByIos) != 0 ? tasks::AfcsTask::modes_of(st.afcs_modes) : scen;
    nlohmann::json afcs_j = {{"set_by_ios", (st.afcs_modes & tasks::kAfcsSetByIos) != 0}};
    for (const tasks::AfcsModeName& mn : tasks::kAfcsModeNames) afcs_j[mn.name] = m2.*mn.mode;
    j["afcs"] = afcs_j;
    j["autopilot_engaged"] = st.autopilot_engaged;
    j["engines"] = sim.setup().aircraft.engines.count;
    if (const auto* in = sim.setup().inceptors; in != nullptr) {
      hal::InceptorSample is;
      nlohmann::json axes = nlohmann::json::object();
      if (in->read(is) != 0) {
        for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
          axes[std::string(hal::axis_name(static_cast<hal::Axis>(a)))] = std::string(hal::channel_state_name(is.axes[a].state));
        }
      }
      j["inceptors"] = axes;
    }
    return j;
  }

  void queue(const httplib::Request& req, httplib::Response& res) {
    nlohmann::json body;
    try {
      body = nlohmann::json::parse(req.body);
    } catch (const std::exception& e) {
      res.status = 400;
      res.set_content(nlohmann::json{{"ok", false}, {"error", fmt::format("not JSON: {}", e.what())}}.dump(),
                      "application/json");
      return;
    }
    IosRequest rq;
    if (std::string err = parse_ios_command(body, sim.setup().aircraft.engines.count, rq); !err.empty()) {
      res.status = 400;
      res.set_content(nlohmann::json{{"ok", false}, {"error", err}}.dump(), "application/json");
      return;
    }
    const std::lock_guard<std::mutex> lock(push_mutex);
    tasks::IosCommand& c = rq.command;
    const auto full = [&res] {
      res.status = 503;
      res.set_content(nlohmann::json{{"ok", false}, {"error", "the command queue is full; try again"}}.dump(),
                      "application/json");
    };
    nlohmann::json reply = {{"ok", true}};
    if (c.kind() == tasks::IosCommandKind::kRestart) {
      // Trimmed here, off the periodic path; the tasks read it at the restart's boundary.
      tasks::Restart r;
      if (std::string err = sim.prepare_restart(rq.restart, r); !err.empty()) {
        res.status = 400;
        res.set_content(nlohmann::json{{"ok", false}, {"error", err}}.dump(), "application/json");
        return;
      }
      // A jump of the aircraft is never flown into: the simulation freezes
      // first (the motion platform parks), and the instructor runs it again.
      if (!sim.instructor().clock.planned_frozen()) {
        tasks::IosCommand f;
        f.what = tasks::cmd::Freeze{};
        f.seq = next_seq;
        if (!sim.instructor().commands.push(f)) return full();
        reply["froze"] = f.seq;
        ++next_seq;
        queued.fetch_add(1, std::memory_order_relaxed);
      }
      c.seq = next_seq;
      r.seq = c.seq;
      sim.instructor().restart.publish(r);
    }
    if (auto* sea = std::get_if<tasks::cmd::Sea>(&c.what)) {
      // Built here, off the periodic path, and offered under the command's seq.
      tasks::SimState st;
      const double toward_now = sim.state().read(st) != 0 ? st.sea.toward_deg : sim.setup().sea.toward_deg;
      // parse_ios_command left where the waves come from (NaN: not given).
      sea->toward_deg = std::isnan(sea->toward_deg) ? toward_now : tasks::reciprocal_deg(sea->toward_deg);
      if (std::string err = sim.offer_sea(sea->hs_m, sea->tp_s, sea->toward_deg, next_seq); !err.empty()) {
        res.status = 409;
        res.set_content(nlohmann::json{{"ok", false}, {"error", err}}.dump(), "application/json");
        return;
      }
      reply["hs_m"] = sea->hs_m;
      reply["tp_s"] = sea->tp_s;
      reply["toward_deg"] = sea->toward_deg;
      reply["fade_s"] = sea->fade_s;
    }
    c.seq = next_seq;
    if (!sim.instructor().commands.push(c)) {
      if (c.kind() == tasks::IosCommandKind::kSea) sim.instructor().sea.withdraw();
      return full();
    }
    ++next_seq;
    queued.fetch_add(1, std::memory_order_relaxed);
    if (c.kind() == tasks::IosCommandKind::kRestart) {
      // The prepared start stays put until every model task has read it: its
      // boundary at least 16 ticks in the past (or the run has ended).
      ++restarts_sent;
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (std::chrono::steady_clock::now() < until && !ex.stopping()) {
        const std::uint64_t k = ex.ticks_done();
        if (k > tasks::SimClock::kLead && sim.instructor().clock.at(k - tasks::SimClock::kLead).restarts >= restarts_sent) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    reply["seq"] = c.seq;
    reply["command"] = tasks::to_string(c.kind());
    res.set_content(reply.dump(), "application/json");
  }

  void routes() {
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (authorised(req)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 401;
      res.set_content(nlohmann::json{{"ok", false}, {"error", "a valid token is required (?token= or Authorization: Bearer)"}}.dump(),
                      "application/json");
      return httplib::Server::HandlerResponse::Handled;
    });
    server.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(kIosPage, "text/html; charset=utf-8"); });
    server.Get("/api/scenario", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(scenario().dump(), "application/json");
    });
    server.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(status().dump(), "application/json");
    });
    server.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) { queue(req, res); });
    server.Get("/api/stream", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      auto cursor = std::make_shared<std::uint64_t>(0);
      res.set_chunked_content_provider("text/event-stream", [this, cursor](std::size_t, httplib::DataSink& sink) {
        if (stopping.load(std::memory_order_acquire)) {
          sink.done();
          return true;
        }
        std::string out;
        if (events != nullptr) {
          std::vector<std::string> lines;
          *cursor = events->lines_since(*cursor, lines);
          for (const std::string& l : lines) out += "event: log\ndata: " + l + "\n\n";
        }
        out += "event: status\ndata: " + status().dump() + "\n\n";
        if (!sink.write(out.data(), out.size())) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        return true;
      });
    });
  }
};

IosServer::IosServer(const IosOptions& o, tasks::Simulation& sim, const rt::Executive& ex, const RunEventLog* events)
    : impl_(std::make_unique<Impl>(o, sim, ex, events)) {
  if (!is_loopback(o.host) && o.token.empty()) {
    throw std::runtime_error(fmt::format(
        "--ios {}:{}: serving beyond this machine needs a token (--ios-token, or token in the rig file's [ios])", o.host,
        o.port));
  }
  impl_->routes();
  Impl& m = *impl_;
  m.port = o.port == 0 ? m.server.bind_to_any_port(o.host) : (m.server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (m.port <= 0) throw std::runtime_error(fmt::format("--ios {}:{}: cannot listen there (in use?)", o.host, o.port));
  m.thread = std::thread([&m] { m.server.listen_after_bind(); });
}

IosServer::~IosServer() {
  impl_->stopping.store(true, std::memory_order_release);
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int IosServer::port() const noexcept { return impl_->port; }

std::string IosServer::url() const {
  const std::string host = impl_->opt.host.find(':') != std::string::npos ? "[" + impl_->opt.host + "]" : impl_->opt.host;
  return fmt::format("http://{}:{}/{}", host, impl_->port, impl_->opt.token.empty() ? "" : "?token=" + impl_->opt.token);
}

std::uint32_t IosServer::commands_queued() const noexcept { return impl_->queued.load(std::memory_order_relaxed); }

}  // namespace hsim::app
