#pragma once
// PNG plots through Debian's gnuplot (gnuplot-nox, pngcairo terminal), off the
// periodic path. Panels are stacked vertically, each with its own series.
#include <string>
#include <vector>

namespace hsim::app {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot "with" clause: lines, points, boxes, linespoints, impulses
};

struct Panel {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
  std::vector<double> hlines;       // horizontal reference lines (limits)
  bool polar = false;               // x = angle in degrees, y = radius
  double polar_r_max = 0.0;         // polar: radius of the outer circle (0 = gnuplot's choice)
  bool log_y = false;               // logarithmic y axis (histograms with long tails)
  bool log_x = false;               // logarithmic x axis (frequency responses)
  double x_min = 0.0, x_max = 0.0;  // the x range (both 0: gnuplot's choice)
};

// Writes `path` (PNG). Returns an empty string on success, else the reason.
std::string plot_png(const std::string& path, const std::string& title, const std::vector<Panel>& panels,
                     int width_px = 1200, int panel_height_px = 280);

}  // namespace hsim::app
