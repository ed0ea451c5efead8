// Minimal SVG charts for the self-contained HTML report: line charts and grouped bar charts with
// axes, ticks and a legend. No scripts, no external resources.
#pragma once

#include <string>
#include <vector>

namespace maintbot::report {

struct LineSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  bool dashed = false;
};

struct ChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 520;
  int height = 300;
  bool equal_aspect = false;  // same scale on both axes (paths in a plane)
  bool y_down = false;        // image coordinates: v grows downwards
};

[[nodiscard]] std::string line_chart(const std::vector<LineSeries>& series, const ChartOptions& options);

struct BarGroup {
  std::string label;          // the group (scenario)
  std::vector<double> values;  // one per series
};

// Stacked bars: every group's values stack in series order (Fig. 10's split of t_exe by mode).
[[nodiscard]] std::string stacked_bar_chart(const std::vector<BarGroup>& groups,
                                            const std::vector<std::string>& series_labels,
                                            const ChartOptions& options);

// Nice tick positions covering [lo, hi].
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int target_count = 5);

}  // namespace maintbot::report
