// The campaign directory's files: atomic writes, fingerprints, JSON paths, quoting (detail.hpp).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "campaign/detail.hpp"

namespace hsim::app::campaign_detail {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A TOML value text (as in an override) as JSON: "stern" -> string, 5 -> number.
ojson value_of(const std::string& text) {
  if (!text.empty() && text.front() == '"') return text.substr(1, text.size() - 2);
  if (text == "true") return true;
  if (text == "false") return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != nullptr && *end == '\0') {
    if (text.find_first_of(".eEn") == std::string::npos) return static_cast<long long>(v);
    return v;
  }
  return text;
}

const nlohmann::json* at_path(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* n = &j;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const auto dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!n->is_object() || !n->contains(part)) return nullptr;
    n = &(*n)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return n;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;  // linear between closest ranks
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the hsim executable (/proc/self/exe)");
  return p.string();
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'')
      out += "'\\''";
    else
      out += ch;
  }
  return out + "'";
}

std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line)) {
    if (!line.empty() && line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

// Wind over the deck: the air's velocity relative to the ship, as the speed
// and the direction it comes from relative to the bow (0 = on the nose,

std::vector<std::string> run_overrides(const Campaign& c, const config::CampaignRun& r) {
  std::vector<std::string> o = c.spec.set;
  for (const auto& s : r.overrides()) o.push_back(s);
  return o;
}

std::string run_dir(const std::string& dir, const config::CampaignRun& r) { return dir + "/runs/" + r.id; }

std::string changed_inputs(const nlohmann::json& meta, const Campaign& c) {
  if (!meta.contains("inputs") || !meta["inputs"].is_array()) return {};
  std::vector<std::string> what;
  std::vector<std::string> recorded;
  for (const auto& i : meta["inputs"]) {
    const std::string file = i.value("file", ""), hash = i.value("fnv1a", "");
    recorded.push_back(file);
    const auto now = std::find_if(c.inputs.begin(), c.inputs.end(), [&](const auto& p) { return p.first == file; });
    if (now == c.inputs.end()) {
      what.push_back(file + " is no longer read");
    } else if (now->second != hash) {
      what.push_back(file + " changed");
    }
  }
  for (const auto& [file, hash] : c.inputs)
    if (std::find(recorded.begin(), recorded.end(), file) == recorded.end()) what.push_back(file + " is new");
  std::string out;
  for (const auto& w : what) out += (out.empty() ? "" : "; ") + w;
  return out;
}

}  // namespace hsim::app::campaign_detail
