#include "maintbot/report/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace maintbot::report {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_tick(double v) {
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a >= 1000 || a < 0.01) return fmt::format("{:.1e}", v);
  if (a >= 10) return fmt::format("{:.0f}", v);
  if (a >= 1) return fmt::format("{:.1f}", v);
  return fmt::format("{:.2f}", v);
}

struct Frame {
  double x0, x1, y0, y1;  // data range
  double left = 62, right = 16, top = 30, bottom = 44;
  int width = 0;
  int height = 0;
  bool y_down = false;
  [[nodiscard]] double px(double x) const {
    return left + (x - x0) / (x1 - x0) * (width - left - right);
  }
  [[nodiscard]] double py(double y) const {
    const double f = (y - y0) / (y1 - y0);
    return y_down ? top + f * (height - top - bottom) : height - bottom - f * (height - top - bottom);
  }
};

std::string axes(const Frame& f, const ChartOptions& o, bool x_ticks) {
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">{}"
      "</text>\n",
      f.width, f.height, f.width, f.height, f.width / 2, escape(o.title));
  const double xa = f.left, xb = f.width - f.right;
  const double ya = f.top, yb = f.height - f.bottom;
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
                   "stroke=\"#444\"/>\n",
                   xa, ya, xb - xa, yb - ya);
  for (double t : nice_ticks(f.y0, f.y1)) {
    const double y = f.py(t);
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                     "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n",
                     xa, y, xb, y, xa - 4, y + 4, format_tick(t));
  }
  if (x_ticks) {
    for (double t : nice_ticks(f.x0, f.x1)) {
      const double x = f.px(t);
      s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
                       "stroke=\"#ddd\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
                       "text-anchor=\"middle\">{}</text>\n",
                       x, ya, x, yb, x, yb + 14, format_tick(t));
    }
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (xa + xb) / 2,
                   f.height - 8, escape(o.x_label));
  s += fmt::format("<text x=\"14\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {})\">"
                   "{}</text>\n",
                   (ya + yb) / 2, (ya + yb) / 2, escape(o.y_label));
  return s;
}

std::string legend(const Frame& f, const std::vector<std::string>& labels) {
  std::string s;
  double y = f.top + 12;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    const double x = f.width - f.right - 130;
    s += fmt::format("<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"10\" height=\"10\" fill=\"{}\"/>"
                     "<text x=\"{:.0f}\" y=\"{:.0f}\">{}</text>\n",
                     x, y - 9, kPalette[i % std::size(kPalette)], x + 14, y, escape(labels[i]));
    y += 14;
  }
  return s;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  // The 1-2-5 step closest to the raw step (in ratio), so about `target_count` ticks show.
  double step = mag;
  for (double m : {2.0, 5.0, 10.0}) {
    if (std::abs(std::log(m * mag / raw)) < std::abs(std::log(step / raw))) step = m * mag;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string line_chart(const std::vector<LineSeries>& series, const ChartOptions& o) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const LineSeries& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y1 = y0 + 1;
  const double ypad = 0.05 * (y1 - y0);
  y0 -= ypad;
  y1 += ypad;
  Frame f{x0, x1, y0, y1, 62, 16, 30, 44, o.width, o.height, o.y_down};
  f.width = o.width;
  f.height = o.height;
  f.y_down = o.y_down;
  if (o.equal_aspect) {
    // Widen the smaller range so one metre is as long on both axes.
    const double sx = (x1 - x0) / (f.width - f.left - f.right);
    const double sy = (y1 - y0) / (f.height - f.top - f.bottom);
    if (sx > sy) {
      const double grow = (sx * (f.height - f.top - f.bottom) - (y1 - y0)) / 2;
      f.y0 -= grow;
      f.y1 += grow;
    } else {
      const double grow = (sy * (f.width - f.left - f.right) - (x1 - x0)) / 2;
      f.x0 -= grow;
      f.x1 += grow;
    }
  }
  std::string svg = axes(f, o, true);
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const LineSeries& s = series[k];
    labels.push_back(s.label);
    std::string points;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      points += fmt::format("{:.1f},{:.1f} ", f.px(s.x[i]), f.py(s.y[i]));
    }
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{} points=\"{}\"/>\n",
                       kPalette[k % std::size(kPalette)],
                       s.dashed ? " stroke-dasharray=\"5,3\"" : "", points);
  }
  svg += legend(f, labels);
  return svg + "</svg>\n";
}

std::string stacked_bar_chart(const std::vector<BarGroup>& groups,
                              const std::vector<std::string>& series_labels,
                              const ChartOptions& o) {
  double top = 0.0;
  for (const BarGroup& g : groups) {
    double sum = 0.0;
    for (double v : g.values) sum += std::max(0.0, v);
    top = std::max(top, sum);
  }
  if (top <= 0.0) top = 1.0;
  Frame f{0.0, static_cast<double>(std::max<std::size_t>(groups.size(), 1)), 0.0, top * 1.08,
          62, 16, 30, 44, o.width, o.height, false};
  f.width = o.width;
  f.height = o.height;
  f.right = 150;
  std::string svg = axes(f, o, false);
  const double slot = (f.width - f.left - f.right) / std::max<std::size_t>(groups.size(), 1);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double x = f.left + slot * (g + 0.2);
    double base = 0.0;
    for (std::size_t k = 0; k < groups[g].values.size(); ++k) {
      const double v = std::max(0.0, groups[g].values[k]);
      const double ya = f.py(base + v), yb = f.py(base);
      svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                         "fill=\"{}\"><title>{}: {:.1f}</title></rect>\n",
                         x, ya, slot * 0.6, yb - ya, kPalette[k % std::size(kPalette)],
                         escape(k < series_labels.size() ? series_labels[k] : ""), v);
      base += v;
    }
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                       x + slot * 0.3, f.height - f.bottom + 14, escape(groups[g].label));
  }
  Frame legend_frame = f;
  legend_frame.right = 16;
  svg += legend(legend_frame, series_labels);
  return svg + "</svg>\n";
}

}  // namespace maintbot::report
