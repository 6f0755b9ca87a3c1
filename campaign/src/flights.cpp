#include "tetherplan/campaign/flights.hpp"

#include "decimal.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/flight_safety.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::campaign {

namespace {

// Four decimals; empty for a value that does not exist.
std::string Cell(double v) { return internal::Decimal(v, 4, ""); }

std::string NoteSafe(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ';';
  return s;
}

double MetricValue(const std::string& name, const control::TrialMetrics& m, const planner::FlightSafety& s) {
  if (name == "time_s") return m.time_s;
  if (name == "cross_track_error_mean_m") return m.cross_track_error_mean_m;
  if (name == "cross_track_error_max_m") return m.cross_track_error_max_m;
  if (name == "angular_difference_mean_deg") return m.angular_difference_mean_deg;
  if (name == "objective") return m.objective;
  if (name == "uav_clearance_min_m") return s.uav_clearance_m;
  if (name == "tether_clearance_min_m") return s.tether_clearance_m;
  if (name == "ground_clearance_m") return s.ground_clearance_m;
  if (name == "length_margin_m") return s.length_margin_m;
  return std::numeric_limits<double>::quiet_NaN();
}

std::string Factors(const Campaign& c, std::int64_t flight, const FlightKey& k) {
  std::string s = std::to_string(flight) + "," + c.paths[k.path].name + "," +
                  control::ToString(c.controllers[k.controller]) + "," + c.spacings[k.spacing] + "," +
                  planner::ToString(c.PlanningOf(k.path)) + "," + c.plants[k.plant].name + "," +
                  model::ToString(c.plants[k.plant].params.model) + "," + std::to_string(k.trial) + "," +
                  std::to_string(FlightSeed(c, flight));
  return s;
}

planner::PlanRequest Request(const Campaign& c, const FlightKey& k) {
  planner::PlanRequest r;
  r.path = c.paths[k.path].corners;
  r.source = c.paths[k.path].name;
  r.controller = c.controllers[k.controller];
  r.spacing = planner::ParseSpacingSpec(c.spacings[k.spacing]);
  r.planning = c.PlanningOf(k.path);
  if (c.paths[k.path].has_scene) r.scene = c.paths[k.path].scene;
  r.seed = c.seed;
  r.plant = c.plan_plant;
  r.safety.trials = c.safety_trials;
  return r;
}

struct PlanSlot {
  bool done = false, ok = false;
  planner::Plan plan;
  std::string error;
};

// One flight of a made plan (or none): the row, and the record when asked.
std::string FlyRow(const Campaign& c, std::int64_t flight, const PlanSlot& slot, control::FlightRecord* keep) {
  const FlightKey k = KeyOf(c, flight);
  std::string row = Factors(c, flight, k);
  if (!slot.ok) {
    row += ",0,no_plan";
    for (std::size_t i = 0; i < c.metrics.size(); ++i) row += ",";
    return row + "," + NoteSafe(slot.error);
  }
  control::FlightOptions options;
  options.executor.controller = slot.plan.controller;
  // The executor is configured for the plant the plans were made for, not the one it meets.
  options.executor.limits = control::RateLimits::FromPlant(c.plan_plant);
  control::FlightRecord record = control::Fly(slot.plan.waypoints, c.plants[k.plant].params, options, FlightSeed(c, flight));
  const planner::FlightSafety safety = planner::AssessFlight(record, slot.plan.scene);
  planner::EndAtCollision(record, safety);
  const control::TrialMetrics m =
      control::EvaluateTrial(k.trial, record, slot.plan.reference, slot.plan.smoothness_weight_m_per_deg);
  row += "," + std::to_string(slot.plan.waypoints.size()) + "," + m.status;
  for (const std::string& name : c.metrics) row += "," + Cell(MetricValue(name, m, safety));
  std::string note = record.fault;
  if (safety.collided) note = safety.Describe();
  row += "," + NoteSafe(note);
  if (keep) *keep = std::move(record);
  return row;
}

PlanSlot MakeSlot(const Campaign& c, const FlightKey& k) {
  PlanSlot s;
  s.done = true;
  try {
    s.plan = planner::MakePlan(Request(c, k)).plan;
    s.ok = true;
  } catch (const Error& e) {
    s.error = std::string(ToString(e.kind())) + ": " + e.what();
  }
  return s;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char ch : line) {
    if (ch == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += ch;
    }
  }
  cells.push_back(cell);
  return cells;
}

}  // namespace

const std::vector<std::string>& StatusNames() {
  static const std::vector<std::string> names = {"completed", "timeout", "stuck", "fault", "collision", "no_plan"};
  return names;
}

std::string FlightsCsvHeader(const Campaign& c) {
  std::string h = "flight,path,controller,spacing,planning,plant,plant_model,trial,seed,waypoints,status";
  for (const std::string& m : c.metrics) h += "," + m;
  return h + ",note";
}

FlightRow ParseFlightsCsvRow(const Campaign& c, const std::string& line, const std::string& source, long line_number) {
  const auto fail = [&](const std::string& what) -> FlightRow {
    throw Error(ErrorKind::kMalformedInput, source + ":" + std::to_string(line_number) + ": " + what);
  };
  const std::vector<std::string> cells = Split(line);
  const std::size_t expected = 11 + c.metrics.size() + 1;
  if (cells.size() != expected)
    return fail(std::to_string(cells.size()) + " columns, the campaign's rows have " + std::to_string(expected));
  FlightRow r;
  r.line = line;
  std::int64_t flight = -1;
  const auto res = std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), flight);
  if (res.ec != std::errc() || res.ptr != cells[0].data() + cells[0].size() || flight < 0 || flight >= c.Flights())
    return fail("flight '" + cells[0] + "' is not within [0, " + std::to_string(c.Flights()) + ")");
  r.flight = flight;
  r.key = KeyOf(c, flight);
  // The factors must be this flight's: a row of another campaign is not mistaken for one of this.
  if (Split(Factors(c, flight, r.key)) != std::vector<std::string>(cells.begin(), cells.begin() + 9))
    return fail("the factors of flight " + cells[0] + " are not this campaign's (another campaign's row?)");
  r.waypoints = std::atoi(cells[9].c_str());
  r.status = cells[10];
  bool named = false;
  for (const std::string& s : StatusNames()) named = named || s == r.status;
  if (!named) return fail("status '" + r.status + "' is not a status");
  for (std::size_t i = 0; i < c.metrics.size(); ++i) {
    const std::string& cell = cells[11 + i];
    double v = std::numeric_limits<double>::quiet_NaN();
    if (!cell.empty()) {
      const auto rv = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (rv.ec != std::errc() || rv.ptr != cell.data() + cell.size())
        return fail(c.metrics[i] + " = '" + cell + "' is not a number");
    }
    r.metrics.push_back(v);
  }
  r.note = cells.back();
  return r;
}

std::vector<std::string> RunFlights(const Campaign& c, const RunOptions& o) {
  const std::int64_t total = c.Flights();
  const std::int64_t first = std::max<std::int64_t>(0, o.first);
  const std::int64_t last = o.last < 0 ? total : std::min(o.last, total);
  std::vector<std::int64_t> todo;
  for (std::int64_t f = first; f < last; ++f)
    if (!o.skip || !o.skip(f)) todo.push_back(f);

  // The plans the flights need, made once each (in parallel: Ipopt is serialised inside).
  std::vector<PlanSlot> slots(static_cast<std::size_t>(c.Plans()));
  std::vector<int> needed;
  for (std::int64_t f : todo) {
    const int p = KeyOf(c, f).Plan(c);
    if (!slots[static_cast<std::size_t>(p)].done) {
      slots[static_cast<std::size_t>(p)].done = true;
      needed.push_back(p);
    }
  }
  const int nc = static_cast<int>(c.controllers.size()), ns = static_cast<int>(c.spacings.size());
  std::function<void(int, int)> plans_done;
  if (o.plan_progress) plans_done = [&](int made, int plans) { o.plan_progress(made, plans); };
  control::ParallelFor(
      static_cast<int>(needed.size()),
      [&](int i) {
        const int p = needed[static_cast<std::size_t>(i)];
        FlightKey k;
        k.spacing = p % ns;
        k.controller = (p / ns) % nc;
        k.path = p / (ns * nc);
        slots[static_cast<std::size_t>(p)] = MakeSlot(c, k);
      },
      o.threads, plans_done);

  std::vector<std::string> rows(todo.size());
  std::mutex mutex;
  std::int64_t done = 0;
  control::ParallelFor(static_cast<int>(todo.size()), [&](int i) {
    const std::int64_t f = todo[static_cast<std::size_t>(i)];
    rows[static_cast<std::size_t>(i)] = FlyRow(c, f, slots[static_cast<std::size_t>(KeyOf(c, f).Plan(c))], nullptr);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (o.on_row) o.on_row(rows[static_cast<std::size_t>(i)]);
    if (o.progress) o.progress(done, static_cast<std::int64_t>(todo.size()));
  }, o.threads);
  return rows;
}

Replayed ReplayFlight(const Campaign& c, std::int64_t flight) {
  if (flight < 0 || flight >= c.Flights())
    throw Error(ErrorKind::kUsage, "flight " + std::to_string(flight) + " is not within [0, " +
                                       std::to_string(c.Flights()) + ")");
  const FlightKey k = KeyOf(c, flight);
  const PlanSlot slot = MakeSlot(c, k);
  Replayed r;
  r.row = FlyRow(c, flight, slot, &r.record);
  r.plan = slot.plan;
  r.planned = slot.ok;
  return r;
}

}  // namespace tetherplan::campaign
