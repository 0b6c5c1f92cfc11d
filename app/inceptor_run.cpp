#include "inceptor_run.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>

namespace hsim::app {
namespace {

const char* kind_name(hal::InceptorEventKind k) {
  switch (k) {
    case hal::InceptorEventKind::kChannelStale: return "stale";
    case hal::InceptorEventKind::kChannelFailed: return "failed";
    case hal::InceptorEventKind::kChannelRecovered: return "recovered";
    case hal::InceptorEventKind::kFailSafeEngaged: return "failsafe_engaged";
    case hal::InceptorEventKind::kFailSafeCleared: return "failsafe_cleared";
    case hal::InceptorEventKind::kDeviceLost: return "device_lost";
    case hal::InceptorEventKind::kDeviceFound: return "device_found";
    case hal::InceptorEventKind::kBusStateChanged: return "bus_state";
  }
  return "?";
}

// What the event means for the pilot: a caution while a channel is stale
// (last value held), the fail-safe when it has failed.
const char* consequence(hal::InceptorEventKind k) {
  switch (k) {
    case hal::InceptorEventKind::kChannelStale: return "caution";
    case hal::InceptorEventKind::kChannelFailed:
    case hal::InceptorEventKind::kFailSafeEngaged: return "fail-safe";
    case hal::InceptorEventKind::kDeviceLost: return "caution";
    default: return "";
  }
}

double us(rt::Nanos ns) { return static_cast<double>(ns) / 1e3; }

nlohmann::json age_json(const hal::InputAgeStats& a) {
  if (a.count() == 0) return {{"steps", 0}};
  auto q = [&](double p) {
    const rt::Nanos v = a.quantile_ns(p);
    return v == INT64_MAX ? nlohmann::json(nullptr) : nlohmann::json(us(v));
  };
  return {{"steps", a.count()},
          {"p50_us", q(0.50)},
          {"p99_us", q(0.99)},
          {"max_us", us(a.max_ns())},
          {"mean_us", a.mean_ns() / 1e3},
          {"bin_us", us(hal::InputAgeStats::kBinNs)},
          {"negative", a.negative()},
          // Ages beyond the histogram (200 ms): a quantile that falls there is null.
          {"beyond_range", a.overflow()}};
}

}  // namespace

InceptorRun::InceptorRun(const hal::RigSpec& rig, int priority, int cpu) {
  std::vector<std::unique_ptr<hal::InceptorSource>> sources;
  for (const hal::DeviceSpec& d : rig.devices) sources.push_back(hal::make_source(d));
  hal::IoThreadOptions opt;
  opt.priority = priority;
  opt.cpu = cpu;
  io_ = std::make_unique<hal::InceptorIoThread>(rig, std::move(sources), opt);
  if (std::string err = io_->start(); !err.empty()) throw std::runtime_error("inceptor I/O thread: " + err);
  events_.reserve(1024);
}

InceptorRun::~InceptorRun() { stop(); }

std::size_t InceptorRun::drain() {
  hal::InceptorEvent e;
  std::size_t n = 0;
  for (; io_->pop_event(e); ++n) events_.push_back(e);
  return n;
}

nlohmann::json InceptorRun::event_json(const hal::InceptorEvent& e, const tasks::Simulation& sim) const {
  const hal::RigSpec& rig = io_->rig();
  const double t = sim.sim_time_of(e.t_ns);
  const bool axis = e.channel < hal::kAxisCount;
  return {{"sim_time_s", std::isfinite(t) ? nlohmann::json(t) : nlohmann::json(nullptr)},
          {"monotonic_s", static_cast<double>(e.t_ns) * 1e-9},
          {"kind", kind_name(e.kind)},
          {"consequence", consequence(e.kind)},
          {"device", e.device < rig.devices.size() ? rig.devices[e.device].name : std::string("-")},
          {"channel", axis ? std::string(hal::axis_name(static_cast<hal::Axis>(e.channel)))
                           : (e.channel == hal::kAxisCount ? std::string("buttons") : std::string("-"))},
          {"text", hal::describe_event(e, rig)}};
}

void InceptorRun::stop() {
  if (io_ && io_->running()) io_->stop();
}

nlohmann::json InceptorRun::report(const tasks::Simulation& sim) {
  stop();
  drain();
  const hal::RigSpec& rig = io_->rig();
  hal::InceptorCounters c{};
  io_->counters().read(c);
  nlohmann::json sources = nlohmann::json::array();
  for (std::size_t d = 0; d < rig.devices.size(); ++d) {
    const hal::DeviceSpec& spec = rig.devices[d];
    const hal::SourceCounters& sc = c.devices[d];
    nlohmann::json s = {{"name", spec.name},
                        {"kind", hal::device_kind_name(spec.kind)},
                        {"period_ms", spec.period_ms},
                        {"connected", c.connected[d]},
                        {"frames", sc.frames},
                        {"accepted", sc.accepted},
                        {"rejected", sc.rejected()},
                        {"sequence_gaps", sc.sequence_gaps},
                        {"kernel_drops", sc.kernel_drops},
                        {"no_timestamp", sc.no_timestamp}};
    if (const hal::InputAgeStats* a = sim.input_age() != nullptr ? sim.input_age()->device(d) : nullptr; a != nullptr)
      s["input_age"] = age_json(*a);
    sources.push_back(s);
  }
  nlohmann::json events = nlohmann::json::array();
  for (const hal::InceptorEvent& e : events_) events.push_back(event_json(e, sim));
  nlohmann::json stale = nlohmann::json::object(), failed = nlohmann::json::object();
  for (std::size_t ch = 0; ch <= hal::kAxisCount; ++ch) {
    const std::string n = ch < hal::kAxisCount ? std::string(hal::axis_name(static_cast<hal::Axis>(ch))) : "buttons";
    stale[n] = c.hub.stale[ch];
    failed[n] = c.hub.failed[ch];
  }
  nlohmann::json j = {{"rig", rig.name},
                      {"rig_file", rig.source_file},
                      {"failsafe", std::string(hal::failsafe_name(rig.failsafe))},
                      {"sources", sources},
                      {"events", events},
                      {"stale_transitions", stale},
                      {"failed_transitions", failed},
                      {"failsafe_engaged", c.hub.failsafe_engaged},
                      {"events_dropped", c.hub.events_dropped},
                      {"publications", c.publications}};
  if (sim.input_age() != nullptr) j["input_age_first_read"] = age_json(sim.input_age()->first_read());
  if (!io_->sched_problem().empty()) j["sched_problem"] = io_->sched_problem();
  return j;
}

}  // namespace hsim::app
