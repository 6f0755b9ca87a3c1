// What a campaign's flights say, computed from the rows of flights.csv alone (so that a merged or
// resumed campaign summarises to the same bytes as one run): completion, stuck, fault, collision,
// timeout and no-plan rates with 95 % Wilson intervals, the error and smoothness quantiles, the
// same per factor, the checks (NaN, tether-limit violations, unnamed statuses), and the worst
// flights by replayable row.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/campaign/flights.hpp"

namespace tetherplan::campaign {

struct Rate {
  std::int64_t count = 0, of = 0;
  double value = 0.0, low = 0.0, high = 0.0;  // the fraction and its 95 % Wilson interval
};
Rate WilsonRate(std::int64_t count, std::int64_t of);

struct Quantiles {
  std::int64_t n = 0;
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0, mean = 0.0;
};
Quantiles QuantilesOf(std::vector<double> values);

struct GroupSummary {
  std::string factor, level;  // "all" / "all", "controller" / "position", ...
  std::int64_t flights = 0;
  std::vector<Rate> statuses;  // StatusNames() order
  Quantiles cross_track_error_mean_m, cross_track_error_max_m, angular_difference_mean_deg;
};

struct CampaignSummary {
  std::vector<GroupSummary> groups;  // "all" first, then per factor
  std::int64_t non_finite = 0;       // flights (with a plan) whose time, error or angle is not finite
  std::int64_t tether_limit_violations = 0;  // flights whose length margin went below 0
  std::int64_t unnamed_status = 0;
  std::vector<std::int64_t> worst_error;     // flights with the largest cross-track error max
  std::vector<std::int64_t> not_completed;   // the first not-completed flights
};
CampaignSummary Summarise(const Campaign& c, const std::vector<FlightRow>& rows);

std::string SummaryJson(const Campaign& c, const CampaignSummary& s, const std::vector<FlightRow>& rows);
std::string SummaryMarkdown(const Campaign& c, const CampaignSummary& s, const std::vector<FlightRow>& rows);

}  // namespace tetherplan::campaign
