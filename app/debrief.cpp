#include "debrief.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "atomic_file.hpp"
#include "tasks/history.hpp"

namespace hsim::app {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.3f}", v.get<double>());
  return v.dump();
}

std::string row(const std::vector<std::string>& cells, const char* tag = "td") {
  std::string r = "<tr>";
  for (const std::string& c : cells) r += fmt::format("<{0}>{1}</{0}>", tag, esc(c));
  return r + "</tr>\n";
}

// The fields of an event line other than its time, source and event.
std::string details(const nlohmann::json& e) {
  std::string d;
  for (const auto& [k, v] : e.items()) {
    if (k == "t_s" || k == "monotonic_s" || k == "source" || k == "event") continue;
    d += (d.empty() ? "" : ", ") + k + " " + text(v);
  }
  return d;
}

constexpr std::size_t kMaxEventRows = 5000;

// The result and touchdown, the run's times and seed, and the data files.
std::string result_section(const std::string& dir, const nlohmann::json& s) {
  std::string h;
  const std::string scenario = s.value("scenario", std::string("?"));
  h += "<!doctype html><html><head><meta charset='utf-8'><title>hsim run: " + esc(scenario) +
       "</title>\n"
       "<style>body{font-family:sans-serif;max-width:1300px;margin:1em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:2px 6px;font-size:13px;text-align:left}th{background:#eee}"
       "img{max-width:100%}</style></head><body>\n";
  h += "<h1>hsim run: " + esc(scenario) + "</h1>\n";
  if (s.contains("mission")) {
    const auto& m = s["mission"];
    const std::string reason = text(m.value("reason", nlohmann::json("")));
    h += fmt::format("<p><b>{}</b>{} at t = {:.1f} s</p>\n", esc(text(m.value("result", nlohmann::json("?")))),
                     reason.empty() ? "" : " (" + esc(reason) + ")", m.value("time_s", 0.0));
    if (m.contains("touchdown")) {
      h += "<table>\n" + row({"touchdown", "value"}, "th");
      for (const auto& [k, v] : m["touchdown"].items()) h += row({k, text(v)});
      h += "</table>\n";
    }
  }
  if (s.contains("run")) {
    const auto& r = s["run"];
    h += fmt::format("<p>started {}, ended {} by {}; seed {}</p>\n",
                     esc(text(r.value("started_utc", nlohmann::json("")))),
                     esc(text(r.value("ended_utc", nlohmann::json("")))),
                     esc(text(r.value("ended_by", nlohmann::json("")))), esc(text(s.value("seed", nlohmann::json(0)))));
  }
  h += "<p>Data: <a href='summary.json'>summary.json</a>";
  for (const char* f : {"history.csv", "history-columns.json", "events.jsonl"}) {
    if (std::filesystem::exists(dir + "/" + f)) h += fmt::format(", <a href='{0}'>{0}</a>", f);
  }
  h += "; the latency report, when <code>tools/latency/report</code> has made it: <a "
       "href='latency.html'>latency.html</a></p>\n";

  return h;
}

// The instructor's commands with their simulated times.
std::string commands_section(const nlohmann::json& s) {
  std::string h;
  if (s.contains("ios")) {
    const auto& ios = s["ios"];
    h += fmt::format("<h2>Instructor's commands</h2>\n<p>served on {}, frozen {:.1f} s in all</p>\n<table>\n",
                     esc(text(ios.value("address", nlohmann::json("")))), ios.value("frozen_s", 0.0));
    h += row({"#", "t (s)", "command", "details"}, "th");
    for (const auto& c : ios.value("commands", nlohmann::json::array())) {
      std::string d;
      for (const auto& [k, v] : c.items()) {
        if (k == "seq" || k == "t_s" || k == "command") continue;
        d += (d.empty() ? "" : ", ") + k + " " + text(v);
      }
      h += row({text(c["seq"]), fmt::format("{:.3f}", c.value("t_s", 0.0)), text(c["command"]), d});
    }
    h += "</table>\n";
  }

  return h;
}

std::string plots_section(const std::string& dir) {
  std::string h;
  h += "<h2>Plots</h2>\n";
  for (const char* p :
       {"approach.png", "ship.png", "controls.png", "helicopter.png", "executive.png", "latency.png", "tasks.png"}) {
    if (std::filesystem::exists(dir + "/" + p)) h += fmt::format("<p><img src='{0}' alt='{0}'></p>\n", p);
  }

  return h;
}

// events.jsonl as a table (the first kMaxEventRows lines).
std::string events_section(const std::string& dir) {
  std::string h;
  std::ifstream ev(dir + "/events.jsonl");
  if (ev) {
    std::vector<std::string> rows;
    std::size_t lines = 0;
    std::string line;
    while (std::getline(ev, line)) {
      ++lines;
      if (rows.size() >= kMaxEventRows) continue;
      try {
        const nlohmann::json e = nlohmann::json::parse(line);
        const std::string t =
            e.contains("t_s") && e["t_s"].is_number() ? fmt::format("{:.3f}", e["t_s"].get<double>()) : "-";
        rows.push_back(row(
            {t, text(e.value("source", nlohmann::json(""))), text(e.value("event", nlohmann::json(""))), details(e)}));
      } catch (const std::exception&) {
        rows.push_back(row({"-", "?", "unreadable line", line}));
      }
    }
    h += fmt::format("<h2>Event log</h2>\n<p>{} lines of events.jsonl{}</p>\n<table>\n", lines,
                     lines > kMaxEventRows ? fmt::format(" (the first {} here)", kMaxEventRows) : "");
    h += row({"t (s)", "source", "event", "details"}, "th");
    for (const std::string& r : rows) h += r;
    h += "</table>\n";
  }
  return h;
}

// What each column of history.csv is (tasks/history.hpp; also history-columns.json).
std::string columns_section(const std::string& dir) {
  std::string h;
  if (std::filesystem::exists(dir + "/history.csv")) {
    // What each column of history.csv is (tasks/history.hpp; also history-columns.json).
    h += "<h2>The columns of history.csv</h2>\n<table>\n" + row({"column", "unit", "what it is"}, "th");
    for (const tasks::HistoryColumn& c : tasks::kHistoryColumns) h += row({c.name, c.unit, c.meaning});
    h += "</table>\n";
  }
  return h;
}

}  // namespace

void write_debrief_page(const std::string& dir, const nlohmann::json& s) {
  const std::string h = result_section(dir, s) + commands_section(s) + plots_section(dir) + events_section(dir) +
                        columns_section(dir) + "</body></html>\n";
  write_atomically(dir + "/index.html", h);
}

}  // namespace hsim::app
