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
#include "tetherplan/planner/flight_batch.hpp"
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

// The row of a flight whose plan could not be made.
std::string NoPlanRow(const Campaign& c, std::int64_t flight, const PlanSlot& slot) {
  std::string row = Factors(c, flight, KeyOf(c, flight)) + ",0,no_plan";
  for (std::size_t i = 0; i < c.metrics.size(); ++i) row += ",";
  return row + "," + NoteSafe(slot.error);
}

// The row of a flown flight.
std::string FlownRow(const Campaign& c, std::int64_t flight, const PlanSlot& slot, const planner::FlownFlight& f) {
  std::string row = Factors(c, flight, KeyOf(c, flight));
  const control::TrialMetrics& m = f.metrics;
  row += "," + std::to_string(slot.plan.waypoints.size()) + "," + m.status;
  for (const std::string& name : c.metrics) row += "," + Cell(MetricValue(name, m, f.safety));
  std::string note = f.record.fault;
  if (f.safety.collided) note = f.safety.Describe();
  return row + "," + NoteSafe(note);
}

// The batch of the flights `todo` whose plans were made: the executor is configured for the plant
// the plans were made for, not the one it meets; each flight judged against its plan's scene.
planner::FlightBatch CampaignBatch(const Campaign& c, const std::vector<PlanSlot>& slots,
                                   const std::vector<std::int64_t>& todo, std::vector<std::size_t>& flown_of) {
  planner::FlightBatch batch;
  for (const PlanSlot& s : slots)
    batch.plans.push_back({&s.plan.waypoints, s.plan.controller, &s.plan.reference, s.plan.smoothness_weight_m_per_deg,
                           &s.plan.scene});
  for (const CampaignPlant& p : c.plants) batch.plants.push_back(p.params);
  batch.told = c.plan_plant;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const FlightKey k = KeyOf(c, todo[i]);
    const int plan = k.Plan(c);
    if (!slots[static_cast<std::size_t>(plan)].ok) continue;
    flown_of.push_back(i);
    batch.flights.push_back({plan, k.plant, k.trial, FlightSeed(c, todo[i])});
  }
  return batch;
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
  if (res.ec != std::errc() || res.ptr != cells[0].data() + cells[0].size() || !c.Kept(flight))
    return fail("flight '" + cells[0] + "' is not one of the campaign's (within [0, " + std::to_string(c.Slots()) +
                ")" + (c.flights_limit > 0 ? ", the " + std::to_string(c.Flights()) + " it keeps" : std::string()) + ")");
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
  const std::int64_t total = c.Slots();
  const std::int64_t first = std::max<std::int64_t>(0, o.first);
  const std::int64_t last = o.last < 0 ? total : std::min(o.last, total);
  std::vector<std::int64_t> todo;
  for (std::int64_t f = first; f < last; ++f)
    if (c.Kept(f) && (!o.skip || !o.skip(f))) todo.push_back(f);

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
  auto finished = [&](std::size_t i) {  // under the mutex
    ++done;
    if (o.on_row) o.on_row(rows[i]);
    if (o.progress) o.progress(done, static_cast<std::int64_t>(todo.size()));
  };
  std::vector<std::size_t> flown_of;  // the batch's flight j is todo[flown_of[j]]
  planner::FlightBatch batch = CampaignBatch(c, slots, todo, flown_of);
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const PlanSlot& slot = slots[static_cast<std::size_t>(KeyOf(c, todo[i]).Plan(c))];
    if (slot.ok) continue;
    rows[i] = NoPlanRow(c, todo[i], slot);
    finished(i);
  }
  batch.threads = o.threads;
  batch.observe = [&](int j, const planner::FlownFlight& f) {
    const std::size_t i = flown_of[static_cast<std::size_t>(j)];
    rows[i] = FlownRow(c, todo[i], slots[static_cast<std::size_t>(batch.flights[static_cast<std::size_t>(j)].plan)], f);
    std::lock_guard<std::mutex> lock(mutex);
    finished(i);
  };
  planner::FlyBatch(batch);
  return rows;
}

Replayed ReplayFlight(const Campaign& c, std::int64_t flight) {
  if (!c.Kept(flight))
    throw Error(ErrorKind::kUsage, "flight " + std::to_string(flight) + " is not one of the campaign's (within [0, " +
                                       std::to_string(c.Slots()) + ")" +
                                       (c.flights_limit > 0 ? ", the " + std::to_string(c.Flights()) + " it keeps"
                                                            : std::string()) +
                                       ")");
  const FlightKey k = KeyOf(c, flight);
  std::vector<PlanSlot> slots(static_cast<std::size_t>(c.Plans()));
  PlanSlot& slot = slots[static_cast<std::size_t>(k.Plan(c))];
  slot = MakeSlot(c, k);
  Replayed r;
  r.plan = slot.plan;
  r.planned = slot.ok;
  if (!slot.ok) {
    r.row = NoPlanRow(c, flight, slot);
    return r;
  }
  std::vector<std::size_t> flown_of;
  planner::FlightBatch batch = CampaignBatch(c, slots, {flight}, flown_of);
  batch.flights.front().keep_samples = true;
  planner::FlownFlight f = std::move(planner::FlyBatch(batch).front());
  r.row = FlownRow(c, flight, slot, f);
  r.record = std::move(f.record);
  return r;
}

}  // namespace tetherplan::campaign
