#include "campaign_figures.hpp"

#include <cmath>
#include <map>

#include "tetherplan/viewer/svg_figures.hpp"

namespace tetherplan::campaign {

std::vector<std::pair<std::string, std::string>> CampaignFigures(const Campaign& c, const std::vector<FlightRow>& rows) {
  std::vector<std::pair<std::string, std::string>> out;
  int cte = -1;
  for (std::size_t i = 0; i < c.metrics.size(); ++i)
    if (c.metrics[i] == "cross_track_error_mean_m") cte = static_cast<int>(i);
  if (cte >= 0) {
    std::vector<viewer::BoxSeries> boxes;
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      viewer::BoxSeries b{control::ToString(c.controllers[k]), {}};
      for (const auto& r : rows)
        if (r.key.controller == static_cast<int>(k) && std::isfinite(r.metrics[static_cast<std::size_t>(cte)]))
          b.values.push_back(r.metrics[static_cast<std::size_t>(cte)]);
      boxes.push_back(b);
    }
    out.emplace_back("error_by_controller.svg", viewer::BoxPlotSvg("Cross-track error per controller, " + c.name,
                                                                   "cross-track error, mean (m)", boxes));
  }
  // Completion per plant against each field the plants varied.
  std::map<std::string, bool> fields;
  for (const auto& p : c.plants)
    for (const auto& [name, value] : p.varied) fields[name] = true;
  std::vector<std::int64_t> done(c.plants.size(), 0), flown(c.plants.size(), 0);
  for (const auto& r : rows) {
    ++flown[static_cast<std::size_t>(r.key.plant)];
    if (r.status == "completed") ++done[static_cast<std::size_t>(r.key.plant)];
  }
  for (const auto& [field, unused] : fields) {
    viewer::Series kinematic{"kinematic", {}, {}}, dynamic{"dynamic", {}, {}};
    for (std::size_t p = 0; p < c.plants.size(); ++p)
      for (const auto& [name, value] : c.plants[p].varied)
        if (name == field && flown[p] > 0) {
          viewer::Series& s = c.plants[p].params.model == model::PlantModel::kDynamic ? dynamic : kinematic;
          s.x.push_back(value);
          s.y.push_back(100.0 * static_cast<double>(done[p]) / static_cast<double>(flown[p]));
        }
    std::vector<viewer::Series> series;
    for (viewer::Series* s : {&kinematic, &dynamic})
      if (!s->x.empty()) series.push_back(*s);
    if (!series.empty())
      out.emplace_back("completion_vs_" + field + ".svg",
                       viewer::ScatterSvg("Completion per plant against " + field, field, "completed (%)", series));
  }
  return out;
}

}  // namespace tetherplan::campaign
