// Flying a campaign: its plans made, its flights flown and judged, one CSV row per flight
// (DIR/flights.csv, docs/campaigns.md).  Every row is a pure function of the campaign and the
// flight's index, so shards, MPI ranks, resumed runs and replays all produce the same bytes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/control/flight.hpp"
#include "tetherplan/planner/plan.hpp"

namespace tetherplan::campaign {

// The statuses a flight can end in: the contract's trial statuses, and no_plan when `plan`
// refused the path (the reason is in the row's note).
const std::vector<std::string>& StatusNames();

// The CSV header of flights.csv for `c` (its kept metrics).
std::string FlightsCsvHeader(const Campaign& c);

// A row parsed back: what the summaries, merge, resume and replay read.
struct FlightRow {
  std::int64_t flight = -1;
  FlightKey key;
  std::string status;
  int waypoints = 0;
  std::vector<double> metrics;  // c.metrics' columns; NaN where empty
  std::string note;
  std::string line;             // the row as written, without its newline
};
// Throws Error(kMalformedInput) naming `source` and `line_number` for a row that is not one of
// `c`'s (wrong column count, index out of range, factors that disagree with the index).
FlightRow ParseFlightsCsvRow(const Campaign& c, const std::string& line, const std::string& source, long line_number);

struct RunOptions {
  std::int64_t first = 0, last = -1;  // the flights [first, last); last < 0: to the end
  unsigned threads = 0;               // 0: every core (control::DefaultThreads)
  std::function<bool(std::int64_t)> skip;                   // already flown (resume)
  std::function<void(const std::string& row)> on_row;       // each row as it is done (serialised)
  std::function<void(std::int64_t done, std::int64_t total)> progress;       // flights
  std::function<void(std::int64_t done, std::int64_t total)> plan_progress;  // plans, made first
};
// Makes the plans the range needs, flies every flight in it, and returns the rows (without
// newlines) in flight order, skipped flights left out.
std::vector<std::string> RunFlights(const Campaign& c, const RunOptions& options);

// One flight again, with its record (tetherplan replay).
struct Replayed {
  std::string row;
  control::FlightRecord record;
  planner::Plan plan;
  bool planned = false;
};
Replayed ReplayFlight(const Campaign& c, std::int64_t flight);

}  // namespace tetherplan::campaign
