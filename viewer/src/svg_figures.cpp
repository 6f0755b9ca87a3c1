#include "tetherplan/viewer/svg_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tetherplan/model/number_text.hpp"

namespace tetherplan::viewer {

using model::Fixed;

namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

struct Box {
  double x0, y0, w, h;            // pixels
  double lo_x, hi_x, lo_y, hi_y;  // data
  double X(double v) const { return x0 + (v - lo_x) / (hi_x - lo_x) * w; }
  double Y(double v) const { return y0 + h - (v - lo_y) / (hi_y - lo_y) * h; }
};

std::string PolylineSvg(const Box& b, const std::vector<std::pair<double, double>>& pts, const char* colour,
                        double width, const char* dash = nullptr) {
  if (pts.empty()) return {};
  std::string s = "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"" + Fixed(width, 1) +
                  "\"" + (dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "") + " points=\"";
  for (const auto& [x, y] : pts) s += Fixed(b.X(x), 1) + "," + Fixed(b.Y(y), 1) + " ";
  return s + "\"/>\n";
}

double NiceStep(double range) {
  const double raw = range / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10.0 * mag;
}

// numeric_x false: the x axis is categories the caller labels itself.
std::string Axes(const Box& b, const std::string& x_label, const std::string& y_label, bool numeric_x = true) {
  std::ostringstream s;
  s << "<rect x=\"" << Fixed(b.x0, 1) << "\" y=\"" << Fixed(b.y0, 1) << "\" width=\"" << Fixed(b.w, 1) << "\" height=\""
    << Fixed(b.h, 1) << "\" fill=\"none\" stroke=\"#444\"/>\n";
  const double sx = NiceStep(b.hi_x - b.lo_x), sy = NiceStep(b.hi_y - b.lo_y);
  for (double v = std::ceil(b.lo_x / sx) * sx; numeric_x && v <= b.hi_x + 1e-9; v += sx)
    s << "<text x=\"" << Fixed(b.X(v), 1) << "\" y=\"" << Fixed(b.y0 + b.h + 14, 1)
      << "\" font-size=\"10\" text-anchor=\"middle\">" << Fixed(v, sx < 1 ? 1 : 0) << "</text>\n";
  for (double v = std::ceil(b.lo_y / sy) * sy; v <= b.hi_y + 1e-9; v += sy)
    s << "<text x=\"" << Fixed(b.x0 - 4, 1) << "\" y=\"" << Fixed(b.Y(v) + 3, 1)
      << "\" font-size=\"10\" text-anchor=\"end\">"
      << Fixed(v, sy < 0.1 ? 2
                  : sy < 1 ? 1
                           : 0)
      << "</text>\n";
  s << "<text x=\"" << Fixed(b.x0 + b.w / 2, 1) << "\" y=\"" << Fixed(b.y0 + b.h + 30, 1)
    << "\" font-size=\"11\" text-anchor=\"middle\">" << Escape(x_label) << "</text>\n";
  s << "<text x=\"" << Fixed(b.x0 - 38, 1) << "\" y=\"" << Fixed(b.y0 + b.h / 2, 1)
    << "\" font-size=\"11\" text-anchor=\"middle\" transform=\"rotate(-90 " << Fixed(b.x0 - 38, 1) << " "
    << Fixed(b.y0 + b.h / 2, 1) << ")\">" << Escape(y_label) << "</text>\n";
  return s.str();
}

// The document's opening: its size, a white background and the title centred at `title_y`.
std::string SvgOpen(double width, double height, const std::string& title, int title_y) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Fixed(width, 0) + "\" height=\"" + Fixed(height, 0) +
         "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" +
         Fixed(width / 2, 0) + "\" y=\"" + std::to_string(title_y) +
         "\" font-size=\"14\" text-anchor=\"middle\">" + Escape(title) + "</text>\n";
}

}  // namespace

std::string TopViewSvg(const std::string& title, const std::vector<TopViewPanel>& panels) {
  const double panel = 220, margin = 45;
  const double width = margin + static_cast<double>(panels.size()) * (panel + margin), height = panel + 2 * margin + 20;
  std::ostringstream s;
  s << SvgOpen(width, height, title, 18);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const TopViewPanel& p = panels[i];
    // Equal scales on both axes; the studio's 4 x 4 m floor unless the flight leaves it.
    double lo = -2.0, hi = 2.0;
    for (const auto* line : {&p.reference, &p.trajectory})
      for (const auto& v : *line) {
        lo = std::min({lo, v.x() - 0.1, v.z() - 0.1});
        hi = std::max({hi, v.x() + 0.1, v.z() + 0.1});
      }
    const Box b{margin + static_cast<double>(i) * (panel + margin), margin, panel, panel, lo, hi, lo, hi};
    s << "<text x=\"" << Fixed(b.x0 + panel / 2, 1) << "\" y=\"" << Fixed(margin - 6, 1)
      << "\" font-size=\"12\" text-anchor=\"middle\">" << Escape(p.title) << "</text>\n";
    s << Axes(b, "x (m, east)", "z (m, north)");
    s << "<path d=\"M" << Fixed(b.X(-0.08), 1) << "," << Fixed(b.Y(0), 1) << " H" << Fixed(b.X(0.08), 1) << " M"
      << Fixed(b.X(0), 1) << "," << Fixed(b.Y(-0.08), 1) << " V" << Fixed(b.Y(0.08), 1)
      << "\" stroke=\"#000\" stroke-width=\"1.5\"/>\n";
    auto xz = [](const model::Polyline& l) {
      std::vector<std::pair<double, double>> out;
      for (const auto& v : l) out.emplace_back(v.x(), v.z());
      return out;
    };
    s << PolylineSvg(b, xz(p.reference), "#888", 1.5, "5,3");
    s << PolylineSvg(b, xz(p.trajectory), kColours[0], 1.2);
    for (const auto& w : p.waypoints)
      s << "<circle cx=\"" << Fixed(b.X(w.x()), 1) << "\" cy=\"" << Fixed(b.Y(w.z()), 1) << "\" r=\"2.5\" fill=\""
        << kColours[1] << "\"/>\n";
  }
  const double ly = height - 12;
  s << "<text x=\"" << Fixed(margin, 0) << "\" y=\"" << Fixed(ly, 0) << "\" font-size=\"11\">"
    << "dashed grey: reference; blue: ground truth (one trial); red: waypoints; +: reel</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string LineChartSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                         const std::vector<Series>& series) {
  const double width = 520, height = 340;
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, hi_y = 0.0;
  for (const auto& se : series) {
    for (double v : se.x) lo_x = std::min(lo_x, v), hi_x = std::max(hi_x, v);
    for (double v : se.y) hi_y = std::max(hi_y, v);
  }
  if (!(hi_x > lo_x)) lo_x = 0, hi_x = 1;
  if (!(hi_y > 0)) hi_y = 1;
  const double pad = 0.05 * (hi_x - lo_x);
  const Box b{70, 40, width - 200, height - 90, lo_x - pad, hi_x + pad, 0.0, hi_y * 1.1};
  std::ostringstream s;
  s << SvgOpen(width, height, title, 22);
  s << Axes(b, x_label, y_label);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const char* colour = kColours[i % 6];
    std::vector<std::pair<double, double>> pts;
    for (std::size_t k = 0; k < series[i].x.size(); ++k) pts.emplace_back(series[i].x[k], series[i].y[k]);
    s << PolylineSvg(b, pts, colour, 2.0);
    for (const auto& [x, y] : pts)
      s << "<circle cx=\"" << Fixed(b.X(x), 1) << "\" cy=\"" << Fixed(b.Y(y), 1) << "\" r=\"3\" fill=\"" << colour
        << "\"/>\n";
    const double ly = b.y0 + 14 + 18.0 * static_cast<double>(i);
    s << "<line x1=\"" << Fixed(b.x0 + b.w + 12, 1) << "\" y1=\"" << Fixed(ly - 4, 1) << "\" x2=\""
      << Fixed(b.x0 + b.w + 32, 1) << "\" y2=\"" << Fixed(ly - 4, 1) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/>\n<text x=\"" << Fixed(b.x0 + b.w + 36, 1) << "\" y=\"" << Fixed(ly, 1)
      << "\" font-size=\"11\">" << Escape(series[i].label) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(rank);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

namespace {

// One box (25th-75th percentile, the median marked, whiskers at the 5th and 95th) centred at cx.
std::string BoxSvg(const Box& b, double cx, double half, const std::vector<double>& v, const char* colour) {
  if (v.empty()) return {};
  const double p5 = Percentile(v, 0.05), p25 = Percentile(v, 0.25), p50 = Percentile(v, 0.5),
               p75 = Percentile(v, 0.75), p95 = Percentile(v, 0.95);
  std::ostringstream s;
  s << "<line x1=\"" << Fixed(cx, 1) << "\" y1=\"" << Fixed(b.Y(p5), 1) << "\" x2=\"" << Fixed(cx, 1) << "\" y2=\""
    << Fixed(b.Y(p95), 1) << "\" stroke=\"" << colour << "\"/>\n"
    << "<rect x=\"" << Fixed(cx - half, 1) << "\" y=\"" << Fixed(b.Y(p75), 1) << "\" width=\"" << Fixed(2 * half, 1)
    << "\" height=\"" << Fixed(b.Y(p25) - b.Y(p75), 1) << "\" fill=\"white\" stroke=\"" << colour << "\"/>\n"
    << "<line x1=\"" << Fixed(cx - half, 1) << "\" y1=\"" << Fixed(b.Y(p50), 1) << "\" x2=\"" << Fixed(cx + half, 1)
    << "\" y2=\"" << Fixed(b.Y(p50), 1) << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
  return s.str();
}

}  // namespace

std::string BoxPlotSvg(const std::string& title, const std::string& y_label, const std::vector<BoxSeries>& boxes) {
  const double width = 520, height = 340;
  double hi_y = 0.0;
  for (const auto& b : boxes) hi_y = std::max(hi_y, Percentile(b.values, 0.95));
  if (!(hi_y > 0)) hi_y = 1;
  const double n = static_cast<double>(std::max<std::size_t>(boxes.size(), 1));
  const Box b{70, 40, width - 110, height - 90, 0.0, n, 0.0, hi_y * 1.1};
  std::ostringstream s;
  s << SvgOpen(width, height, title, 22);
  s << Axes(b, "", y_label);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double cx = b.X(static_cast<double>(i) + 0.5);
    s << "<text x=\"" << Fixed(cx, 1) << "\" y=\"" << Fixed(b.y0 + b.h + 16, 1)
      << "\" font-size=\"11\" text-anchor=\"middle\">" << Escape(boxes[i].label) << " (" << boxes[i].values.size()
      << ")</text>\n";
    s << BoxSvg(b, cx, 0.25 * b.w / n, boxes[i].values, kColours[i % 6]);
  }
  s << "</svg>\n";
  return s.str();
}

std::string GroupedBoxPlotSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                              const std::vector<std::string>& groups, const std::vector<GroupedBoxSeries>& series) {
  const double width = 680, height = 360;
  double hi_y = 0.0;
  for (const auto& se : series)
    for (const auto& v : se.values)
      for (double x : v) hi_y = std::max(hi_y, x);
  if (!(hi_y > 0)) hi_y = 1;
  const double n = static_cast<double>(std::max<std::size_t>(groups.size(), 1));
  const double per = static_cast<double>(std::max<std::size_t>(series.size(), 1));
  // A slot per group, a box per series in it, the group's label under it.
  const Box b{70, 40, width - 230, height - 90, 0.0, n, 0.0, hi_y * 1.1};
  std::ostringstream s;
  s << SvgOpen(width, height, title, 22);
  s << Axes(b, x_label, y_label, false);
  const double slot = b.w / n, half = 0.35 * slot / per;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double x0 = b.x0 + slot * static_cast<double>(g);
    s << "<text x=\"" << Fixed(x0 + slot / 2, 1) << "\" y=\"" << Fixed(b.y0 + b.h + 14, 1)
      << "\" font-size=\"10\" text-anchor=\"middle\">" << Escape(groups[g]) << "</text>\n";
    if (g > 0)
      s << "<line x1=\"" << Fixed(x0, 1) << "\" y1=\"" << Fixed(b.y0, 1) << "\" x2=\"" << Fixed(x0, 1) << "\" y2=\""
        << Fixed(b.y0 + b.h, 1) << "\" stroke=\"#ddd\"/>\n";
    for (std::size_t i = 0; i < series.size(); ++i) {
      if (g >= series[i].values.size()) continue;
      const char* colour = kColours[i % 6];
      const double cx = x0 + slot * (static_cast<double>(i) + 0.5) / per;
      s << BoxSvg(b, cx, half, series[i].values[g], colour);
      // Every trial as a dot beside its box: with a handful of trials the dots are the spread.
      for (double v : series[i].values[g])
        s << "<circle cx=\"" << Fixed(cx + half + 2.5, 1) << "\" cy=\"" << Fixed(b.Y(v), 1) << "\" r=\"1.8\" fill=\""
          << colour << "\" fill-opacity=\"0.6\"/>\n";
    }
  }
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double ly = b.y0 + 14 + 18.0 * static_cast<double>(i);
    s << "<rect x=\"" << Fixed(b.x0 + b.w + 12, 1) << "\" y=\"" << Fixed(ly - 9, 1)
      << "\" width=\"14\" height=\"10\" fill=\"white\" stroke=\"" << kColours[i % 6] << "\" stroke-width=\"2\"/>\n<text x=\""
      << Fixed(b.x0 + b.w + 32, 1) << "\" y=\"" << Fixed(ly, 1) << "\" font-size=\"11\">" << Escape(series[i].label)
      << "</text>\n";
  }
  s << "<text x=\"" << Fixed(b.x0 + b.w + 12, 1) << "\" y=\"" << Fixed(b.y0 + 14 + 18.0 * per + 10, 1)
    << "\" font-size=\"9\" fill=\"#555\">box 25-75 %, line median,</text>\n<text x=\"" << Fixed(b.x0 + b.w + 12, 1)
    << "\" y=\"" << Fixed(b.y0 + 14 + 18.0 * per + 21, 1)
    << "\" font-size=\"9\" fill=\"#555\">whiskers 5-95 %, dots trials</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string ScatterSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<Series>& series) {
  const double width = 520, height = 340;
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (const auto& se : series) {
    for (double v : se.x) lo_x = std::min(lo_x, v), hi_x = std::max(hi_x, v);
    for (double v : se.y) lo_y = std::min(lo_y, v), hi_y = std::max(hi_y, v);
  }
  if (!(hi_x > lo_x)) lo_x -= 1, hi_x += 1;
  if (!(hi_y > lo_y)) lo_y -= 1, hi_y += 1;
  const double px = 0.05 * (hi_x - lo_x), py = 0.1 * (hi_y - lo_y);
  const Box b{70, 40, width - 200, height - 90, lo_x - px, hi_x + px, lo_y - py, hi_y + py};
  std::ostringstream s;
  s << SvgOpen(width, height, title, 22);
  s << Axes(b, x_label, y_label);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const char* colour = kColours[i % 6];
    for (std::size_t k = 0; k < series[i].x.size(); ++k)
      s << "<circle cx=\"" << Fixed(b.X(series[i].x[k]), 1) << "\" cy=\"" << Fixed(b.Y(series[i].y[k]), 1)
        << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    const double ly = b.y0 + 14 + 18.0 * static_cast<double>(i);
    s << "<circle cx=\"" << Fixed(b.x0 + b.w + 20, 1) << "\" cy=\"" << Fixed(ly - 4, 1) << "\" r=\"3\" fill=\""
      << colour << "\"/>\n<text x=\"" << Fixed(b.x0 + b.w + 30, 1) << "\" y=\"" << Fixed(ly, 1)
      << "\" font-size=\"11\">" << Escape(series[i].label) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace tetherplan::viewer
