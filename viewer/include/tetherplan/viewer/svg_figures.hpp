// SVG figures written directly (no plotting dependency): top views of flights (the paper's
// Fig. 5-7, 10), box plots of a metric at each density flown (Fig. 8, 9, 11) and line charts.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/model/polyline.hpp"

namespace tetherplan::viewer {

struct TopViewPanel {
  std::string title;
  model::Polyline reference;
  model::Polyline waypoints;
  model::Polyline trajectory;
};
// Panels side by side; x east to the right, z north up; the reel at the origin.
std::string TopViewSvg(const std::string& title, const std::vector<TopViewPanel>& panels);

struct Series {
  std::string label;
  std::vector<double> x, y;
};
std::string LineChartSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                         const std::vector<Series>& series);

// Box plots (whiskers at the 5th and 95th percentiles, the box from the 25th to the 75th, the
// median marked), one per series: the spread over flights, not only the mean.
struct BoxSeries {
  std::string label;
  std::vector<double> values;
};
std::string BoxPlotSvg(const std::string& title, const std::string& y_label, const std::vector<BoxSeries>& boxes);

// Box plots in groups (the paper's Fig. 8, 9 and 11: one group per waypoint interval, one box per
// controller in each), with every value as a dot beside its box.  values[g] is group g's.
struct GroupedBoxSeries {
  std::string label;
  std::vector<std::vector<double>> values;
};
std::string GroupedBoxPlotSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                              const std::vector<std::string>& groups, const std::vector<GroupedBoxSeries>& series);

// Points only (no lines), one colour per series.
std::string ScatterSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<Series>& series);

}  // namespace tetherplan::viewer
