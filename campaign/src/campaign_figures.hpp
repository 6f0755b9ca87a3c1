// The campaign directory's SVG figures (drawn with viewer/svg_figures.hpp): box plots of the
// cross-track error per controller, and completion per plant against each field the plants varied.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/campaign/flights.hpp"

namespace tetherplan::campaign {

// (file name in DIR, SVG text), in a fixed order.
std::vector<std::pair<std::string, std::string>> CampaignFigures(const Campaign& c, const std::vector<FlightRow>& rows);

}  // namespace tetherplan::campaign
