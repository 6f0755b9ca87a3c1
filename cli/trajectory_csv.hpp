// The contract's trajectory CSV.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"

namespace tetherplan::cli {

// trial,t,x,y,z,x_sensed,y_sensed,z_sensed,length,elevation,azimuth,mode,waypoint, then the
// commanded rates length_rate_cmd,elevation_rate_cmd,azimuth_rate_cmd.
std::string TrajectoryCsv(const std::vector<control::FlightRecord>& records);

}  // namespace tetherplan::cli
