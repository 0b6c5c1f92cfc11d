#include "tasks/test_faults.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "rt/time.hpp"

namespace hsim::tasks {
namespace {

bool number(std::string_view text, double& out) {
  const std::string s(text);
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t p = s.find(sep, start);
    out.push_back(s.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
    if (p == std::string_view::npos) return out;
    start = p + 1;
  }
}

}  // namespace

std::string parse_test_fault(std::string_view spec, TestFaults& faults) {
  const std::size_t at = spec.find('@');
  if (at == std::string_view::npos) return "expected KIND@TIME (nan@T or overrun@T:TASK:RELEASES:MS)";
  const std::string_view kind = spec.substr(0, at);
  const std::vector<std::string_view> f = split(spec.substr(at + 1), ':');
  double t = 0.0;
  if (!number(f[0], t) || t < 0.0) return "the time must be a number of seconds >= 0";
  if (kind == "nan") {
    if (f.size() != 1) return "nan@T takes only a time";
    faults.nan_at_s = t;
    return {};
  }
  if (kind != "overrun") return "unknown fault '" + std::string(kind) + "' (nan, overrun)";
  if (f.size() != 4) return "expected overrun@T:TASK:RELEASES:MS";
  OverrunStorm s;
  s.at_s = t;
  bool found = false;
  for (const ScheduleRow& row : kSchedule) {
    if (f[1] == row.spec.name) {
      s.task = row.id;
      found = true;
    }
  }
  if (!found) return "no task '" + std::string(f[1]) + "' in the schedule";
  double releases = 0.0;
  if (!number(f[2], releases) || releases < 1 || releases > 1e6 || releases != std::floor(releases)) {
    return "RELEASES must be a whole number from 1";
  }
  s.releases = static_cast<std::uint32_t>(releases);
  if (!number(f[3], s.burn_ms) || s.burn_ms <= 0.0 || s.burn_ms > 1000.0) return "MS must be in (0, 1000]";
  if (faults.storm_count == TestFaults::kMaxStorms) return "at most 8 overrun storms";
  faults.storms[faults.storm_count++] = s;
  return {};
}

StormTask::StormTask(rt::Task& inner, TaskId id, const TestFaults& faults) noexcept : inner_(inner) {
  for (std::size_t i = 0; i < faults.storm_count; ++i) {
    if (faults.storms[i].task == id) storms_[count_++] = faults.storms[i];
  }
}

void StormTask::step(const rt::TickContext& ctx) noexcept {
  inner_.step(ctx);
  const double t = static_cast<double>(ctx.tick) * ctx.dt_s;
  for (std::size_t i = 0; i < count_; ++i) {
    if (t + 1e-9 < storms_[i].at_s || burnt_[i] >= storms_[i].releases) continue;
    ++burnt_[i];
    rt::burn_cpu(static_cast<rt::Nanos>(storms_[i].burn_ms * 1e6));
  }
}

}  // namespace hsim::tasks
