#pragma once
// Minimal SVG line plots (axes, ticks, legend) for result figures: no
// dependencies, opens in any browser or vector editor.
#include <string>
#include <vector>

namespace sinew::cli {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
  bool dots = false;  // a dot at each point instead of a line (scatter plots)
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<double> vertical_markers;  // x positions of dotted vertical lines (phase boundaries)
  bool equal_axes = false;               // same scale on x and y (top views)
  int width = 720, height = 480;
};

std::string render_svg(const PlotSpec& plot);

// a qualitative palette
const char* palette(int i);

}  // namespace sinew::cli
