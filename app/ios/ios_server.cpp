#include "ios/ios_server.hpp"

#include <arpa/inet.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <httplib.h>

#include "ios/instructor_service.hpp"
#include "ios/ios_page.hpp"  // generated from page.html (kIosPage)
#include "run_events.hpp"

namespace hsim::app {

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
    if (o.host.size() >= 2 && o.host.front() == '[' && o.host.back() == ']')
      o.host = o.host.substr(1, o.host.size() - 2);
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

// The HTTP layer: the token, the routes, the event stream; what a route
// does is the InstructorService's.
struct IosServer::Impl {
  IosOptions opt;
  InstructorService service;
  const RunEventLog* events;
  httplib::Server server;
  std::thread thread;
  int port = 0;
  std::atomic<bool> stopping{false};

  Impl(const IosOptions& o, tasks::Simulation& s, const rt::Executive& e, const RunEventLog* ev)
      : opt(o), service(s, e, !o.token.empty()), events(ev) {}

  bool authorised(const httplib::Request& req) const {
    if (opt.token.empty()) return true;
    if (req.get_param_value("token") == opt.token) return true;
    return req.get_header_value("Authorization") == "Bearer " + opt.token;
  }

  void routes() {
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (authorised(req)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 401;
      res.set_content(
          nlohmann::json{{"ok", false}, {"error", "a valid token is required (?token= or Authorization: Bearer)"}}
              .dump(),
          "application/json");
      return httplib::Server::HandlerResponse::Handled;
    });
    server.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(kIosPage, "text/html; charset=utf-8");
    });
    server.Get("/api/scenario", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(service.scenario().dump(), "application/json");
    });
    server.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(service.status().dump(), "application/json");
    });
    server.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
      const InstructorService::Reply r = service.submit(req.body);
      res.status = r.http_status;
      res.set_content(r.body.dump(), "application/json");
    });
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
        out += "event: status\ndata: " + service.status().dump() + "\n\n";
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
        "--ios {}:{}: serving beyond this machine needs a token (--ios-token, or token in the rig file's [ios])",
        o.host, o.port));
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
  const std::string host =
      impl_->opt.host.find(':') != std::string::npos ? "[" + impl_->opt.host + "]" : impl_->opt.host;
  return fmt::format("http://{}:{}/{}", host, impl_->port,
                     impl_->opt.token.empty() ? "" : "?token=" + impl_->opt.token);
}

std::uint32_t IosServer::commands_queued() const noexcept { return impl_->service.queued(); }

}  // namespace hsim::app
