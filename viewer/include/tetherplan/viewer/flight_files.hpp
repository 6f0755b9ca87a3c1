// The flight files `tetherplan simulate` writes (the contract's trajectory CSV and metrics JSON):
// the trajectory CSV's writer, and both read back for the view page.  Errors name the file, line,
// column and value.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tetherplan::viewer {

// The trajectory CSV of these flights, trial t the t-th record: trial,t,x,y,z,x_sensed,y_sensed,
// z_sensed,length,elevation,azimuth,mode,waypoint, then the commanded rates length_rate_cmd,
// elevation_rate_cmd,azimuth_rate_cmd.
std::string TrajectoryCsv(const std::vector<control::FlightRecord>& records);

// The trajectory CSV: a header with at least trial,t,x,y,z,x_sensed,y_sensed,z_sensed,mode,waypoint
// (in any order; other columns ignored), one row a sample, trials in any order, each trial's time
// non-decreasing.  One TrialView per trial, ascending by trial.  Throws Error(kMalformedInput).
std::vector<TrialView> ParseTrajectoryCsv(const std::string& text, const std::string& source);

// The metrics JSON: {"trials": [{"trial", "completed", "status", "time_s",
// "cross_track_error_mean_m", "cross_track_error_max_m", "angular_difference_mean_deg", ...}, ...],
// "aggregate": {...}}; a trial's "clearance" (uav_clearance_m, tether_clearance_m) is read where
// present.  Throws Error(kMalformedInput) naming the key.
std::vector<TrialView> ParseMetricsJson(const std::string& text, const std::string& source);

// Joins a metrics file's trials to the trajectory's by trial number: each trajectory trial takes
// its status and figures; a metrics trial without samples is kept (listed, nothing drawn).
std::vector<TrialView> JoinMetrics(std::vector<TrialView> trajectory, const std::vector<TrialView>& metrics);

}  // namespace tetherplan::viewer
