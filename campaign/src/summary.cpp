#include "tetherplan/campaign/summary.hpp"

#include "decimal.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace tetherplan::campaign {

namespace {

using Json = nlohmann::ordered_json;

int MetricIndex(const Campaign& c, const std::string& name) {
  for (std::size_t i = 0; i < c.metrics.size(); ++i)
    if (c.metrics[i] == name) return static_cast<int>(i);
  return -1;
}

double Metric(const FlightRow& r, int index) {
  return index < 0 ? std::numeric_limits<double>::quiet_NaN() : r.metrics[static_cast<std::size_t>(index)];
}

// Rounded to what the rows carry, so that JSON numbers do not show binary noise.
double Round(double v, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::round(v * f) / f;
}

std::string Fixed(double v, int decimals) { return internal::Decimal(v, decimals, "-"); }

std::string Percent(const Rate& r) {
  return Fixed(100.0 * r.value, 2) + " % [" + Fixed(100.0 * r.low, 2) + ", " + Fixed(100.0 * r.high, 2) + "]";
}

GroupSummary Group(const Campaign& c, const std::string& factor, const std::string& level,
                   const std::vector<const FlightRow*>& rows) {
  GroupSummary g;
  g.factor = factor;
  g.level = level;
  g.flights = static_cast<std::int64_t>(rows.size());
  for (const std::string& status : StatusNames()) {
    std::int64_t n = 0;
    for (const FlightRow* r : rows) n += r->status == status ? 1 : 0;
    g.statuses.push_back(WilsonRate(n, g.flights));
  }
  const int cte = MetricIndex(c, "cross_track_error_mean_m"), cte_max = MetricIndex(c, "cross_track_error_max_m"),
            angle = MetricIndex(c, "angular_difference_mean_deg");
  std::vector<double> a, b, d;
  for (const FlightRow* r : rows) {
    if (r->status == "no_plan") continue;
    if (std::isfinite(Metric(*r, cte))) a.push_back(Metric(*r, cte));
    if (std::isfinite(Metric(*r, cte_max))) b.push_back(Metric(*r, cte_max));
    if (std::isfinite(Metric(*r, angle))) d.push_back(Metric(*r, angle));
  }
  g.cross_track_error_mean_m = QuantilesOf(a);
  g.cross_track_error_max_m = QuantilesOf(b);
  g.angular_difference_mean_deg = QuantilesOf(d);
  return g;
}

Json QuantilesJson(const Quantiles& q) {
  return {{"n", q.n}, {"mean", Round(q.mean, 4)}, {"p50", Round(q.p50, 4)}, {"p90", Round(q.p90, 4)},
          {"p99", Round(q.p99, 4)}, {"max", Round(q.max, 4)}};
}

}  // namespace

Rate WilsonRate(std::int64_t count, std::int64_t of) {
  Rate r;
  r.count = count;
  r.of = of;
  if (of <= 0) return r;
  const double n = static_cast<double>(of), p = static_cast<double>(count) / n, z = 1.959963984540054;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  r.value = p;
  // Exact at the ends: none seen has 0 as its lower bound, all seen 1 as its upper.
  r.low = count == 0 ? 0.0 : std::max(0.0, centre - half);
  r.high = count == of ? 1.0 : std::min(1.0, centre + half);
  return r;
}

Quantiles QuantilesOf(std::vector<double> v) {
  Quantiles q;
  q.n = static_cast<std::int64_t>(v.size());
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least p of the values at or below it.
  auto at = [&](double p) {
    const auto k = static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(v.size()))));
    return v[std::min(k, v.size()) - 1];
  };
  q.p50 = at(0.5);
  q.p90 = at(0.9);
  q.p99 = at(0.99);
  q.max = v.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  q.mean = sum / static_cast<double>(v.size());
  return q;
}

CampaignSummary Summarise(const Campaign& c, const std::vector<FlightRow>& rows) {
  CampaignSummary s;
  std::vector<const FlightRow*> all;
  for (const FlightRow& r : rows) all.push_back(&r);
  s.groups.push_back(Group(c, "all", "all", all));
  // Per factor, the levels in the campaign's own order.
  auto by = [&](const std::string& factor, std::size_t levels, auto level_of, auto name_of) {
    if (levels < 2) return;
    std::vector<std::vector<const FlightRow*>> split(levels);
    for (const FlightRow& r : rows) split[static_cast<std::size_t>(level_of(r))].push_back(&r);
    for (std::size_t l = 0; l < levels; ++l)
      if (!split[l].empty()) s.groups.push_back(Group(c, factor, name_of(l), split[l]));
  };
  by("controller", c.controllers.size(), [](const FlightRow& r) { return r.key.controller; },
     [&](std::size_t l) { return std::string(control::ToString(c.controllers[l])); });
  by("spacing", c.spacings.size(), [](const FlightRow& r) { return r.key.spacing; },
     [&](std::size_t l) { return c.spacings[l]; });
  bool both_models = false;
  for (const auto& p : c.plants) both_models = both_models || p.params.model != c.plants.front().params.model;
  if (both_models)
    by("plant_model", 2,
       [&](const FlightRow& r) { return c.plants[static_cast<std::size_t>(r.key.plant)].params.model == model::PlantModel::kDynamic ? 1 : 0; },
       [](std::size_t l) { return std::string(l == 1 ? "dynamic" : "kinematic"); });
  by("plant", c.plants.size(), [](const FlightRow& r) { return r.key.plant; },
     [&](std::size_t l) { return c.plants[l].name; });

  const int time = MetricIndex(c, "time_s"), cte = MetricIndex(c, "cross_track_error_mean_m"),
            cte_max = MetricIndex(c, "cross_track_error_max_m"), angle = MetricIndex(c, "angular_difference_mean_deg"),
            margin = MetricIndex(c, "length_margin_m");
  std::vector<std::pair<double, std::int64_t>> worst;
  for (const FlightRow& r : rows) {
    bool named = false;
    for (const std::string& st : StatusNames()) named = named || st == r.status;
    if (!named) ++s.unnamed_status;
    if (r.status == "no_plan") {
      s.not_completed.push_back(r.flight);
      continue;
    }
    for (int i : {time, cte, cte_max, angle})
      if (i >= 0 && !std::isfinite(Metric(r, i))) {
        ++s.non_finite;
        break;
      }
    if (margin >= 0 && Metric(r, margin) < 0.0) ++s.tether_limit_violations;
    if (r.status != "completed") s.not_completed.push_back(r.flight);
    if (cte_max >= 0 && std::isfinite(Metric(r, cte_max))) worst.push_back({Metric(r, cte_max), r.flight});
  }
  std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (std::size_t i = 0; i < std::min<std::size_t>(10, worst.size()); ++i) s.worst_error.push_back(worst[i].second);
  std::sort(s.not_completed.begin(), s.not_completed.end());
  if (s.not_completed.size() > 20) s.not_completed.resize(20);
  return s;
}

std::string SummaryJson(const Campaign& c, const CampaignSummary& s, const std::vector<FlightRow>& rows) {
  std::map<std::int64_t, const FlightRow*> by_flight;
  for (const FlightRow& r : rows) by_flight[r.flight] = &r;
  Json doc;
  doc["campaign"] = c.name;
  doc["seed"] = c.seed;
  doc["flights"] = static_cast<std::int64_t>(rows.size());
  doc["campaign_flights"] = c.Flights();
  doc["checks"] = {{"non_finite", s.non_finite},
                   {"tether_limit_violations", s.tether_limit_violations},
                   {"unnamed_status", s.unnamed_status}};
  doc["groups"] = Json::array();
  for (const GroupSummary& g : s.groups) {
    Json j;
    j["factor"] = g.factor;
    j["level"] = g.level;
    j["flights"] = g.flights;
    for (std::size_t i = 0; i < g.statuses.size(); ++i) {
      const Rate& r = g.statuses[i];
      j[StatusNames()[i]] = {{"count", r.count}, {"rate", Round(r.value, 6)}, {"low", Round(r.low, 6)},
                             {"high", Round(r.high, 6)}};
    }
    j["cross_track_error_mean_m"] = QuantilesJson(g.cross_track_error_mean_m);
    j["cross_track_error_max_m"] = QuantilesJson(g.cross_track_error_max_m);
    j["angular_difference_mean_deg"] = QuantilesJson(g.angular_difference_mean_deg);
    doc["groups"].push_back(j);
  }
  auto listed = [&](const std::vector<std::int64_t>& flights) {
    Json a = Json::array();
    for (std::int64_t f : flights) {
      const FlightRow& r = *by_flight.at(f);
      a.push_back({{"flight", f}, {"row", r.line}});
    }
    return a;
  };
  doc["worst_cross_track_error"] = listed(s.worst_error);
  doc["not_completed"] = listed(s.not_completed);
  return doc.dump(2) + "\n";
}

std::string SummaryMarkdown(const Campaign& c, const CampaignSummary& s, const std::vector<FlightRow>& rows) {
  std::map<std::int64_t, const FlightRow*> by_flight;
  for (const FlightRow& r : rows) by_flight[r.flight] = &r;
  std::ostringstream md;
  md << "# Campaign `" << c.name << "`\n\n"
     << rows.size() << " flights (" << c.paths.size() << " paths x " << c.controllers.size() << " controllers x "
     << c.spacings.size() << " spacings x " << c.plants.size() << " plants x " << c.trials << " trials), seed "
     << c.seed << ". Rates with their 95 % Wilson intervals; errors in m, angles in deg (p50 / p90 / p99 / max).\n\n"
     << "Checks: " << s.non_finite << " flights with a non-finite metric, " << s.tether_limit_violations
     << " tether-limit violations, " << s.unnamed_status << " flights without a named status.\n\n"
     << "| factor | level | flights | completed | stuck | collision | timeout | fault | no plan | CTE mean | CTE max | angle |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto q = [](const Quantiles& x) {
    return x.n == 0 ? std::string("-")
                    : Fixed(x.p50, 3) + " / " + Fixed(x.p90, 3) + " / " + Fixed(x.p99, 3) + " / " + Fixed(x.max, 3);
  };
  for (const GroupSummary& g : s.groups) {
    md << "| " << g.factor << " | " << g.level << " | " << g.flights << " | " << Percent(g.statuses[0]) << " | "
       << Percent(g.statuses[2]) << " | " << Percent(g.statuses[4]) << " | " << Percent(g.statuses[1]) << " | "
       << Percent(g.statuses[3]) << " | " << Percent(g.statuses[5]) << " | " << q(g.cross_track_error_mean_m) << " | "
       << q(g.cross_track_error_max_m) << " | " << q(g.angular_difference_mean_deg) << " |\n";
  }
  auto list = [&](const std::vector<std::int64_t>& flights) {
    if (flights.empty()) {
      md << "None.\n";
      return;
    }
    md << "Replay one with `tetherplan replay DIR/flights.csv FLIGHT --trajectory t.csv`.\n\n";
    for (std::int64_t f : flights) md << "- flight " << f << ": `" << by_flight.at(f)->line << "`\n";
  };
  md << "\n## Largest cross-track error\n\n";
  list(s.worst_error);
  md << "\n## Flights that did not complete (the first 20)\n\n";
  list(s.not_completed);
  return md.str();
}

}  // namespace tetherplan::campaign
