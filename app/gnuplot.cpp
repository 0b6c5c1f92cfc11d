#include "gnuplot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

namespace hsim::app {
namespace {
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string plot_png(const std::string& path, const std::string& title, const std::vector<Panel>& panels, int width_px,
                     int panel_height_px) {
  if (panels.empty()) return "nothing to plot";
  namespace fs = std::filesystem;
  const fs::path out(path);
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  const std::string base = path + ".gp";
  const std::string data = path + ".dat";
  {
    std::ofstream d(data);
    for (const Panel& p : panels) {
      for (const Series& s : p.series) {
        if (s.x.empty() || s.y.empty()) continue;  // no block: gnuplot merges empty ones
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
          d << fmt::format("{:.9g} {:.9g}\n", s.x[i], s.y[i]);
        d << "\n\n";  // gnuplot data block separator (index)
      }
    }
  }
  std::ofstream g(base);
  const int height = panel_height_px * static_cast<int>(panels.size()) + 40;
  g << fmt::format("set terminal pngcairo size {},{} font 'DejaVu Sans,10'\n", width_px, height);
  g << "set output " << quote(path) << "\n";
  g << "set grid\nset key outside right top\n";
  g << fmt::format("set multiplot layout {},1 title {}\n", panels.size(), quote(title));
  int index = 0;
  for (const Panel& p : panels) {
    g << "unset polar\nset size noratio\nset xtics auto\nset ytics auto\nunset raxis\nunset rtics\nset border\n"
         "set autoscale x\nset autoscale y\nset rrange [*:*]\nset key outside right top\n";
    if (p.polar) {
      g << "set polar\nset angles degrees\nset size square\nset theta clockwise top\nunset xtics\nunset ytics\n"
           "set border polar\nset rtics\nset grid polar 30\nset key below\n";
      if (p.polar_r_max > 0) {
        g << fmt::format("set rrange [0:{0}]\nset xrange [-{0}:{0}]\nset yrange [-{0}:{0}]\n", p.polar_r_max);
      }
    }
    g << (p.log_y ? "set logscale y\n" : "unset logscale y\n");
    g << (p.log_x ? "set logscale x\n" : "unset logscale x\n");
    if (p.x_min != 0.0 || p.x_max != 0.0) g << fmt::format("set xrange [{}:{}]\n", p.x_min, p.x_max);
    g << "set title " << quote(p.title) << "\n";
    g << "set xlabel " << quote(p.xlabel) << "\nset ylabel " << quote(p.ylabel) << "\n";
    bool any = false;
    for (const Series& s : p.series) any = any || !s.x.empty();
    if (!any) {
      // A constant outside the range: an empty frame that gnuplot accepts.
      g << "set label 1 'no data' at graph 0.5,0.5 center\nplot [0:1][0:1] -1 notitle\nunset label 1\n";
      continue;
    }
    std::string cmd = "plot ";
    bool first = true;
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      if (p.series[i].x.empty() || p.series[i].y.empty()) continue;
      if (!first) cmd += ", ";
      first = false;
      cmd += fmt::format("{} index {} using 1:2 with {} title {}", quote(data), index++, p.series[i].style,
                         quote(p.series[i].label));
    }
    for (double h : p.hlines) cmd += fmt::format(", {} with lines dashtype 2 lc rgb 'red' notitle", h);
    g << cmd << "\n";
  }
  g << "unset multiplot\n";
  g.close();
  const std::string command = fmt::format("gnuplot {} 2>{}.log", quote(base), quote(path));
  const int rc = std::system(command.c_str());
  if (rc != 0) {
    std::ifstream log(path + ".log");
    std::string first;
    std::getline(log, first);
    return fmt::format("gnuplot failed (exit {}): {}; script kept in {}", WEXITSTATUS(rc), first, base);
  }
  fs::remove(base, ec);
  fs::remove(data, ec);
  fs::remove(path + ".log", ec);
  return {};
}

}  // namespace hsim::app
