#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sinew::cli {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

// "nice" tick spacing for a range
double tick_step(double range) {
  if (!(range > 0)) return 1;
  const double raw = range / 6, mag = std::pow(10, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

}  // namespace

const char* palette(int i) {
  static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                 "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colors[((i % 10) + 10) % 10];
}

std::string render_svg(const PlotSpec& p) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : p.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double padx = 0.04 * (x1 - x0), pady = 0.06 * (y1 - y0);
  x0 -= padx, x1 += padx, y0 -= pady, y1 += pady;
  const double L = 70, R = 170, T = 40, B = 50;
  const double W = p.width - L - R, H = p.height - T - B;
  if (p.equal_axes) {  // grow the narrower range so one unit is the same length on both axes
    const double sx = (x1 - x0) / W, sy = (y1 - y0) / H;
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), h = 0.5 * sx * H;
      y0 = c - h, y1 = c + h;
    } else {
      const double c = 0.5 * (x0 + x1), w = 0.5 * sy * W;
      x0 = c - w, x1 = c + w;
    }
  }
  auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * W; };
  auto Y = [&](double v) { return T + H - (v - y0) / (y1 - y0) * H; };

  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(p.width) + "\" height=\"" +
                  std::to_string(p.height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(L + W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(p.title) + "</text>\n";
  // ticks and grid
  for (int axis = 0; axis < 2; ++axis) {
    const double a = axis == 0 ? x0 : y0, b = axis == 0 ? x1 : y1, st = tick_step(b - a);
    for (double t = std::ceil(a / st) * st; t <= b + 1e-12; t += st) {
      char lab[32];
      std::snprintf(lab, sizeof lab, "%g", std::abs(t) < 1e-12 * st ? 0.0 : t);
      if (axis == 0) {
        s += "<line x1=\"" + num(X(t)) + "\" y1=\"" + num(T) + "\" x2=\"" + num(X(t)) + "\" y2=\"" + num(T + H) +
             "\" stroke=\"#eee\"/>\n";
        s += "<text x=\"" + num(X(t)) + "\" y=\"" + num(T + H + 16) + "\" text-anchor=\"middle\">" + lab + "</text>\n";
      } else {
        s += "<line x1=\"" + num(L) + "\" y1=\"" + num(Y(t)) + "\" x2=\"" + num(L + W) + "\" y2=\"" + num(Y(t)) +
             "\" stroke=\"#eee\"/>\n";
        s += "<text x=\"" + num(L - 6) + "\" y=\"" + num(Y(t) + 4) + "\" text-anchor=\"end\">" + lab + "</text>\n";
      }
    }
  }
  for (double v : p.vertical_markers)
    if (v >= x0 && v <= x1)
      s += "<line x1=\"" + num(X(v)) + "\" y1=\"" + num(T) + "\" x2=\"" + num(X(v)) + "\" y2=\"" + num(T + H) +
           "\" stroke=\"#999\" stroke-dasharray=\"2,3\"/>\n";
  s += "<rect x=\"" + num(L) + "\" y=\"" + num(T) + "\" width=\"" + num(W) + "\" height=\"" + num(H) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  s += "<text x=\"" + num(L + W / 2) + "\" y=\"" + num(p.height - 12) + "\" text-anchor=\"middle\">" + escape(p.x_label) +
       "</text>\n";
  s += "<text transform=\"translate(18," + num(T + H / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
       escape(p.y_label) + "</text>\n";
  // series and legend
  for (size_t k = 0; k < p.series.size(); ++k) {
    const Series& se = p.series[k];
    std::string pts;
    for (size_t i = 0; i < se.x.size() && i < se.y.size(); ++i)
      if (std::isfinite(se.x[i]) && std::isfinite(se.y[i])) pts += num(X(se.x[i])) + "," + num(Y(se.y[i])) + " ";
    if (!se.dots)
      s += "<polyline fill=\"none\" stroke=\"" + se.color + "\" stroke-width=\"1.8\"" +
           (se.dashed ? std::string(" stroke-dasharray=\"6,4\"") : std::string()) + " points=\"" + pts + "\"/>\n";
    else
      for (size_t i = 0; i < se.x.size() && i < se.y.size(); ++i)
        if (std::isfinite(se.x[i]) && std::isfinite(se.y[i]))
          s += "<circle cx=\"" + num(X(se.x[i])) + "\" cy=\"" + num(Y(se.y[i])) + "\" r=\"3\" fill=\"" + se.color + "\"/>\n";
    const double ly = T + 14 + 18 * k;
    s += "<line x1=\"" + num(L + W + 12) + "\" y1=\"" + num(ly) + "\" x2=\"" + num(L + W + 36) + "\" y2=\"" + num(ly) +
         "\" stroke=\"" + se.color + "\" stroke-width=\"2\"" +
         (se.dashed ? std::string(" stroke-dasharray=\"6,4\"") : std::string()) + "/>\n";
    s += "<text x=\"" + num(L + W + 42) + "\" y=\"" + num(ly + 4) + "\">" + escape(se.label) + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace sinew::cli
