#include "tetherplan/campaign/calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"

namespace tetherplan::campaign {

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Bad(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

double Uniform(model::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); }

// A stream of the flight's seed for each thing drawn, so that adding a draw to one never moves
// another.
// The smoothness weight of the contract's J (m/deg): the weights' J.
constexpr double kWeightMPerDeg = 0.01;

constexpr std::uint64_t kPathStream = 1, kPlantStream = 2, kDesignStream = 3, kFlightStream = 4;

model::Polyline DrawPath(const CalibrationCampaign& c, model::Rng& rng) {
  const int corners = c.min_corners + static_cast<int>(rng.NextU64() % static_cast<std::uint64_t>(
                                                                            c.max_corners - c.min_corners + 1));
  const double max_length = std::min(40.0, 0.9 * c.nominal.max_length_m);
  // The path's scale: half the paths studio-sized (tether lengths 1.5-4.5 m, the paper's), half
  // out to 35 m.
  const double studio = 4.5, far = std::max(studio, std::min(35.0, max_length));
  const bool small = rng.Uniform01() < 0.5;
  const double scale = std::exp(small ? Uniform(rng, std::log(1.5), std::log(studio))
                                      : Uniform(rng, std::log(studio), std::log(far)));
  const double min_el = 8.0 * model::kDegToRad, max_el = 78.0 * model::kDegToRad;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    model::Polyline path;
    model::TetherState q{scale * Uniform(rng, 0.6, 1.25), Uniform(rng, min_el, max_el), Uniform(rng, -model::kPi, model::kPi)};
    bool ok = true;
    for (int k = 0; k < corners && ok; ++k) {
      if (k > 0) {
        model::TetherState n = q;
        if (rng.Uniform01() < 0.2) {
          // Across the reel's axis: the far side, over or near the apex (path 2's kind of leg).
          n.azimuth = q.azimuth + model::kPi + Uniform(rng, -0.6, 0.6);
          n.elevation = Uniform(rng, 25.0 * model::kDegToRad, max_el);
          n.length = scale * Uniform(rng, 0.6, 1.25);
        } else {
          n.azimuth = q.azimuth + Uniform(rng, -1.7, 1.7);
          n.elevation = std::clamp(q.elevation + Uniform(rng, -0.6, 0.6), min_el, max_el);
          n.length = q.length * std::exp(Uniform(rng, -0.5, 0.5));
        }
        q = n;
      }
      q.length = std::clamp(q.length, 1.0, max_length);
      const model::Vec3 p = model::ToCartesian(q);
      if (p.y() < 0.3) q.elevation = std::asin(std::min(0.3 / q.length, 0.99));
      const model::Vec3 placed = model::ToCartesian(q);
      if (!path.empty() && (placed - path.back()).norm() < 0.3) ok = false;
      path.push_back(placed);
    }
    if (ok) {
      // To the millimetre, as a user's file would be.
      for (auto& p : path)
        for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 1000.0) / 1000.0;
      return path;
    }
  }
  throw Error(ErrorKind::kInternal, "calibration: no path drawn in 1000 attempts");
}

}  // namespace

std::string CalibrationCampaign::Validate() const {
  std::ostringstream os;
  const std::string plant_why = nominal.Validate();
  if (!plant_why.empty()) return "plant: " + plant_why;
  if (!(std::isfinite(band_min) && std::isfinite(band_max) && band_min >= 0.1 && band_min <= 1.0 && band_max >= 1.0 &&
        band_max <= 10.0))
    os << "band [" << band_min << ", " << band_max << "] must satisfy 0.1 <= min <= 1 <= max <= 10";
  else if (!(std::isfinite(told_fraction) && told_fraction >= 0.0 && told_fraction <= 0.9))
    os << "told_fraction " << told_fraction << " must be within [0, 0.9]";
  else if (flights < 1 || flights > 100000000)
    os << "flights " << flights << " must be within [1, 100000000]";
  else if (min_corners < 2 || max_corners < min_corners || max_corners > 50)
    os << "corners [" << min_corners << ", " << max_corners << "] must satisfy 2 <= min <= max <= 50";
  else if (held_out_every < 2 || held_out_every > 1000000)
    os << "held_out_every " << held_out_every << " must be within [2, 1000000]";
  if (!os.str().empty()) return os.str();
  return network.Validate();
}

std::string CalibrationCampaign::ToJson() const {
  Json j;
  j["calibration"] = model::ToString(nominal.model);
  j["plant"] = Json::parse(model::PlantParamsToJson(nominal));
  j["flights"] = flights;
  j["seed"] = seed;
  j["band"] = {band_min, band_max};
  j["told_fraction"] = told_fraction;
  j["corners"] = {min_corners, max_corners};
  j["held_out_every"] = held_out_every;
  Json n;
  n["hidden"] = network.hidden;
  n["epochs"] = network.epochs;
  n["batch"] = network.batch;
  n["learning_rate"] = network.learning_rate;
  n["weight_decay"] = network.weight_decay;
  if (averaged != Averaged::kNone) n["average"] = averaged == Averaged::kPosition ? "position" : "both";
  j["network"] = n;
  return j.dump(1);
}

namespace {
CalibrationCampaign::Averaged ParseAveraged(const Json& v, const std::string& source) {
  const std::string a = v.is_string() ? v.get<std::string>() : std::string();
  if (a == "none") return CalibrationCampaign::Averaged::kNone;
  if (a == "position") return CalibrationCampaign::Averaged::kPosition;
  if (a != "both") Bad(source, "key \"network.average\" must be \"none\", \"position\" or \"both\"");
  return CalibrationCampaign::Averaged::kBoth;
}
}  // namespace

CalibrationCampaign ParseCalibrationCampaign(const std::string& text, const std::string& source) {
  const Json j = model::ParseJsonDocument<Json>(text, source);
  if (!j.is_object()) Bad(source, "a calibration campaign must be a JSON object");
  model::OnlyKeys(j, {"calibration", "plant", "flights", "seed", "band", "told_fraction", "corners", "held_out_every",
                      "network"},
                  source, "");
  CalibrationCampaign c;
  if (!j.contains("calibration") || !j["calibration"].is_string())
    Bad(source, "key \"calibration\" must be \"kinematic\" or \"dynamic\" (the plant model calibrated)");
  const std::string kind = j["calibration"].get<std::string>();
  if (kind == "dynamic")
    c.nominal.model = model::PlantModel::kDynamic;
  else if (kind != "kinematic")
    Bad(source, "key \"calibration\": \"" + kind + "\" must be \"kinematic\" or \"dynamic\"");
  if (j.contains("plant")) {
    if (!j["plant"].is_object()) Bad(source, "key \"plant\" must be a plant object (as simulate --plant reads)");
    Json p = j["plant"];
    if (!p.contains("model")) p["model"] = kind;
    c.nominal = model::ParsePlantParamsJson(p.dump(), source + " (plant)");
    if (c.nominal.model != (kind == "dynamic" ? model::PlantModel::kDynamic : model::PlantModel::kKinematic))
      Bad(source, "key \"plant\": its model is not the campaign's \"" + kind + "\"");
  }
  auto integer = [&](const char* key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_number_integer()) Bad(source, std::string("key \"") + key + "\" must be an integer");
    const std::int64_t v = j[key].get<std::int64_t>();
    if (v < lo || v > hi)
      Bad(source, std::string("key \"") + key + "\": " + std::to_string(v) + " must be within [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "]");
    return v;
  };
  auto number = [&](const Json& o, const char* key, double fallback) {
    if (!o.contains(key)) return fallback;
    if (!o[key].is_number()) Bad(source, std::string("key \"") + key + "\" must be a number");
    return o[key].get<double>();
  };
  auto pair = [&](const char* key, bool integers) {
    if (!j[key].is_array() || j[key].size() != 2 || !j[key][0].is_number() || !j[key][1].is_number() ||
        (integers && (!j[key][0].is_number_integer() || !j[key][1].is_number_integer())))
      Bad(source, std::string("key \"") + key + "\" must be [min, max]");
    return std::make_pair(j[key][0].get<double>(), j[key][1].get<double>());
  };
  c.flights = integer("flights", 1, 100000000, c.flights);
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) Bad(source, "key \"seed\" must be a non-negative integer");
    c.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("band")) std::tie(c.band_min, c.band_max) = pair("band", false);
  c.told_fraction = number(j, "told_fraction", c.told_fraction);
  if (j.contains("corners")) {
    const auto [lo, hi] = pair("corners", true);
    c.min_corners = static_cast<int>(lo);
    c.max_corners = static_cast<int>(hi);
  }
  c.held_out_every = static_cast<int>(integer("held_out_every", 2, 1000000, c.held_out_every));
  if (j.contains("network")) {
    const Json& n = j["network"];
    if (!n.is_object()) Bad(source, "key \"network\" must be an object");
    model::OnlyKeys(n, {"hidden", "epochs", "batch", "learning_rate", "weight_decay", "average"}, source, "network.");
    for (const char* key : {"hidden", "epochs", "batch"})
      if (n.contains(key) && !n[key].is_number_integer())
        Bad(source, std::string("key \"network.") + key + "\" must be an integer");
    c.network.hidden = n.value("hidden", c.network.hidden);
    c.network.epochs = n.value("epochs", c.network.epochs);
    c.network.batch = n.value("batch", c.network.batch);
    c.network.learning_rate = number(n, "learning_rate", c.network.learning_rate);
    c.network.weight_decay = number(n, "weight_decay", c.network.weight_decay);
    if (n.contains("average")) c.averaged = ParseAveraged(n["average"], source);
  }
  c.network.seed = c.seed;
  const std::string why = c.Validate();
  if (!why.empty()) Bad(source, why);
  return c;
}

CalibrationFlight DrawCalibrationFlight(const CalibrationCampaign& c, std::int64_t flight) {
  const std::uint64_t seed = model::DeriveSeed(c.seed, static_cast<std::uint64_t>(flight));
  CalibrationFlight out;
  model::Rng path_rng(model::DeriveSeed(seed, kPathStream));
  out.reference = DrawPath(c, path_rng);

  model::Rng plant_rng(model::DeriveSeed(seed, kPlantStream));
  out.plant = c.nominal;
  out.told = c.nominal;
  const double lo = std::log(c.band_min), hi = std::log(c.band_max);
  // The plant flown: each field by a log-uniform factor; the plant the executor is told: the
  // flown one, each field off by up to told_fraction (as the band's plants are off the nominal a
  // plan is told).
  auto perturb = [&](double& flown, double& told) {
    flown *= std::exp(Uniform(plant_rng, lo, hi));
    told = flown / (1.0 + c.told_fraction * Uniform(plant_rng, -1.0, 1.0));
  };
  // Every field the model reads (planner::PlantFeatureFields, in its order), the dynamic
  // airframe's for the dynamic model only.
  for (const auto& f : planner::PlantFeatureFields().shared) perturb(out.plant.*f.second, out.told.*f.second);
  if (c.nominal.model == model::PlantModel::kDynamic)
    for (const auto& f : planner::PlantFeatureFields().dynamic)
      perturb(out.plant.dynamic.*f.second, out.told.dynamic.*f.second);

  // The legs as the optimiser sees them for the plant it is told; every leg may be flown by either
  // primitive (the composite's guard still acts in flight, as it does for a plan).
  const control::SingularityGuard guard;
  planner::LegBounds bounds;
  bounds.max_speed_mps = out.told.max_length_rate_mps;
  out.legs = planner::DescribeLegs(out.reference, control::ControllerKind::kComposite, guard, out.told, bounds);
  model::Rng design(model::DeriveSeed(seed, kDesignStream));
  const double kind = design.Uniform01();
  out.controller = kind < 0.5    ? control::ControllerKind::kComposite
                   : kind < 0.75 ? control::ControllerKind::kPosition
                                 : control::ControllerKind::kVelocity;
  for (planner::LegGeometry& leg : out.legs) {
    leg.velocity_allowed = true;
    planner::LegChoice choice;
    choice.segments = std::round(std::exp(std::log(leg.max_segments) * design.Uniform01()));
    // Up to the leg's capacity, and never below the 0.3 m/s a uniform plan flies at.
    choice.speed_mps = Uniform(design, leg.min_speed_mps, std::max(leg.max_speed_mps, 0.32));
    choice.acceptance_radius_m = Uniform(design, leg.min_acceptance_radius_m, leg.max_acceptance_radius_m);
    const double primitive = design.Uniform01();
    switch (out.controller) {
      case control::ControllerKind::kComposite:
        choice.velocity_share = primitive < 0.5 ? 1.0 : 0.0;
        break;
      case control::ControllerKind::kPosition:
        choice.velocity_share = 0.0;
        break;
      case control::ControllerKind::kVelocity:
        choice.velocity_share = 1.0;
        break;
    }
    out.choices.push_back(choice);
  }
  return out;
}

std::vector<LegOutcome> FlyCalibration(const CalibrationCampaign& c, const std::function<bool(std::int64_t)>& has,
                                       const std::function<void(std::int64_t, std::int64_t)>& progress) {
  const std::string why = c.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, "calibration: " + why);
  std::vector<std::int64_t> mine;
  for (std::int64_t f = 0; f < c.flights; ++f)
    if (!has || has(f)) mine.push_back(f);
  std::vector<LegOutcome> out;
  // Flights per batch: bounded memory and progress between batches; large, so that the few
  // flights that run to their timeout (a trapped apex) do not leave a core idle for long.
  constexpr std::size_t kBlock = 8000;
  std::int64_t done = 0;
  for (std::size_t start = 0; start < mine.size(); start += kBlock) {
    const std::size_t end = std::min(mine.size(), start + kBlock);
    const int count = static_cast<int>(end - start);
    std::vector<CalibrationFlight> drawn(end - start);
    std::vector<control::WaypointList> waypoints(end - start);
    std::vector<std::vector<int>> first(end - start);
    // Each flight drawn from its own seed: the draws run in parallel and are the same in any order.
    control::ParallelFor(count, [&](int i) {
      const std::size_t k = static_cast<std::size_t>(i);
      drawn[k] = DrawCalibrationFlight(c, mine[start + k]);
      waypoints[k] = planner::BuildWaypoints(drawn[k].legs, drawn[k].choices, drawn[k].controller, 0.4, &first[k]);
    });
    planner::FlightBatch batch;
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      batch.plans.push_back({&waypoints[i], drawn[i].controller, nullptr, 0.0, nullptr, &drawn[i].told});
      batch.plants.push_back(drawn[i].plant);
      const std::uint64_t seed =
          model::DeriveSeed(model::DeriveSeed(c.seed, static_cast<std::uint64_t>(mine[start + i])), kFlightStream);
      batch.flights.push_back({static_cast<int>(i), static_cast<int>(i), static_cast<int>(i), seed});
    }
    batch.told = c.nominal;
    std::vector<std::vector<LegOutcome>> per_flight(drawn.size());
    batch.observe = [&](int i, const planner::FlownFlight& flown) {
      const CalibrationFlight& d = drawn[static_cast<std::size_t>(i)];
      const std::vector<int>& fi = first[static_cast<std::size_t>(i)];
      const std::vector<planner::LegObservation> seen =
          planner::ObserveLegs(flown.record, d.reference, d.legs, d.choices, fi);
      int furthest = 0;
      for (const auto& s : flown.record.samples) furthest = std::max(furthest, s.waypoint);
      std::vector<LegOutcome>& o = per_flight[static_cast<std::size_t>(i)];
      std::size_t k = 0;
      for (std::size_t leg = 0; leg < d.legs.size(); ++leg) {
        LegOutcome r;
        r.flight = mine[start + static_cast<std::size_t>(i)];
        r.leg = static_cast<int>(leg);
        if (k < seen.size() && seen[k].leg == static_cast<int>(leg)) {
          r.finished = true;
          r.error_m = seen[k].error_m;
          r.angle_deg = seen[k].angle_deg;
          ++k;
          o.push_back(r);
        } else if (flown.record.completed() || furthest > fi[leg + 1]) {
          continue;  // finished, but too short to measure
        } else if (furthest >= fi[leg] + 1) {
          o.push_back(r);  // started and not finished: the flight ended in it
          break;
        } else {
          break;
        }
      }
    };
    planner::FlyBatch(batch);
    for (auto& v : per_flight) out.insert(out.end(), v.begin(), v.end());
    done += static_cast<std::int64_t>(end - start);
    if (progress) progress(done, static_cast<std::int64_t>(mine.size()));
  }
  return out;
}

namespace {
std::string Shortest(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}
}  // namespace

std::string LegOutcomesCsv(const std::vector<LegOutcome>& outcomes) {
  std::string s = "flight,leg,finished,cross_track_error_m,angular_difference_deg\n";
  for (const LegOutcome& o : outcomes) {
    s += std::to_string(o.flight) + "," + std::to_string(o.leg) + "," + (o.finished ? "1" : "0") + "," +
         Shortest(o.error_m) + "," + Shortest(o.angle_deg) + "\n";
  }
  return s;
}

std::vector<LegOutcome> ParseLegOutcomesCsv(const std::string& text, const std::string& source) {
  std::vector<LegOutcome> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  if (!std::getline(in, line) || line != "flight,leg,finished,cross_track_error_m,angular_difference_deg")
    Bad(source + ":1", "not a calibration outcomes file (header)");
  ++number;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    LegOutcome o;
    const char* p = line.data();
    const char* end = p + line.size();
    auto field = [&](auto& value) {
      const auto r = std::from_chars(p, end, value);
      if (r.ec != std::errc() || (r.ptr != end && *r.ptr != ','))
        Bad(source + ":" + std::to_string(number), "malformed outcome line \"" + line + "\"");
      p = r.ptr == end ? end : r.ptr + 1;
    };
    int finished = 0;
    field(o.flight);
    field(o.leg);
    field(finished);
    field(o.error_m);
    field(o.angle_deg);
    if (p != end || finished < 0 || finished > 1 || o.flight < 0 || o.leg < 0 || !std::isfinite(o.error_m) ||
        !std::isfinite(o.angle_deg))
      Bad(source + ":" + std::to_string(number), "malformed outcome line \"" + line + "\"");
    o.finished = finished == 1;
    out.push_back(o);
  }
  return out;
}

namespace {

// The training rows of the outcomes (sorted by flight), with what the weights need: each row's
// set (velocity 0, position 1), its index there, its flight's group and its leg's length.
struct CalibrationRows {
  planner::TrainingSet sets[2];
  struct Row {
    int set = 0;
    std::size_t index = 0, group = 0;
    double length = 0.0;
  };
  std::vector<Row> rows;
  std::vector<double> group_length;
};

CalibrationRows BuildRows(const CalibrationCampaign& c, const std::vector<LegOutcome>& outcomes,
                          planner::PlantAwareModel& m) {
  CalibrationRows out;
  for (auto& s : out.sets) {
    s.inputs = static_cast<int>(planner::LegModelInputNames().size());
    s.outputs = planner::kLegModelOutputs;
  }
  out.rows.reserve(outcomes.size());
  for (const LegOutcome& o : outcomes)
    if (o.flight >= c.flights)
      throw Error(ErrorKind::kMalformedInput, "calibration: flight " + std::to_string(o.flight) + " is not in the campaign");
  // The flights are drawn again (their legs' geometry, DescribeLegs, is most of the rows' cost), a
  // block at a time on all cores; the rows are then built in flight order, so the bits do not
  // depend on the cores.  Small blocks: the test campaign's 120 flights cross two boundaries, so
  // its byte-for-byte model (Calibration.ShardsMerged...) checks them.
  constexpr std::size_t kBlock = 48;
  std::vector<CalibrationFlight> block;
  std::vector<std::int64_t> block_flights;
  std::int64_t drawn_flight = -1;
  std::size_t in_block = 0;
  // The block of the distinct flights from outcomes[from] on.
  auto draw_block = [&](std::size_t from) {
    block_flights.clear();
    for (std::size_t i = from; i < outcomes.size() && block_flights.size() < kBlock; ++i)
      if (block_flights.empty() || block_flights.back() != outcomes[i].flight)
        block_flights.push_back(outcomes[i].flight);
    block.assign(block_flights.size(), CalibrationFlight{});
    control::ParallelFor(static_cast<int>(block_flights.size()), [&](int k) {
      block[static_cast<std::size_t>(k)] = DrawCalibrationFlight(c, block_flights[static_cast<std::size_t>(k)]);
    });
    in_block = 0;
  };
  for (std::size_t oi = 0; oi < outcomes.size(); ++oi) {
    const LegOutcome& o = outcomes[oi];
    if (o.flight != drawn_flight) {
      if (drawn_flight < 0 || ++in_block >= block.size()) draw_block(oi);
      drawn_flight = o.flight;
      out.group_length.push_back(0.0);
      ++m.flights;
      for (const auto& [name, value] : planner::PlantFeatureValues(block[in_block].plant)) {
        auto it = m.trained_band.find(name);
        if (it == m.trained_band.end())
          m.trained_band[name] = {value, value};
        else
          it->second = {std::min(it->second.first, value), std::max(it->second.second, value)};
      }
    }
    const CalibrationFlight& d = block[in_block];
    if (o.leg >= static_cast<int>(d.legs.size()))
      throw Error(ErrorKind::kMalformedInput, "calibration: flight " + std::to_string(o.flight) + " has no leg " +
                                                  std::to_string(o.leg));
    const planner::LegGeometry& leg = d.legs[static_cast<std::size_t>(o.leg)];
    const planner::LegChoice& choice = d.choices[static_cast<std::size_t>(o.leg)];
    CalibrationRows::Row r;
    r.set = choice.velocity_share >= 0.5 ? 0 : 1;
    planner::TrainingSet& s = out.sets[r.set];
    r.index = s.rows();
    r.group = out.group_length.size() - 1;
    r.length = leg.length_m;
    out.group_length.back() += leg.length_m;
    out.rows.push_back(r);
    for (const planner::NetworkInput& in : planner::LegModelInputs(leg, choice, d.plant, d.controller))
      s.x.push_back(in.value);
    s.y.insert(s.y.end(), {o.error_m, o.angle_deg, o.finished ? 0.0 : 1.0});
    s.mask.insert(s.mask.end(), {static_cast<unsigned char>(o.finished), static_cast<unsigned char>(o.finished), 1});
    s.weight.push_back(0.0);
    s.held_out.push_back(o.flight % c.held_out_every == c.held_out_every - 1 ? 1 : 0);
  }
  return out;
}

// Whether network k (0 the velocity legs', 1 the position legs') is fitted with averaging.
bool Averages(const CalibrationCampaign& c, int k) {
  return c.averaged == CalibrationCampaign::Averaged::kBoth ||
         (c.averaged == CalibrationCampaign::Averaged::kPosition && k == 1);
}

// The weights make the fit least squares in the relative error of a flight's J (the benchmark's
// measure), a studio path counting as much as a 30 m one: a row's weight is its share of its
// flight's length over the square of its flight's J.  That J must not be the measured one: a
// flight whose legs were lucky would weigh more, and the fit come out low (it did: -25 % on
// position plans).  So a first, shorter pass weighs by length alone, and the weights are then
// set from the J it predicts (iteratively reweighted least squares, once).
void SetWeights(const CalibrationCampaign& c, CalibrationRows& data) {
  for (const auto& r : data.rows) data.sets[r.set].weight[r.index] = r.length / data.group_length[r.group];
  planner::TrainingOptions first_pass = c.network;
  first_pass.epochs = std::max(2, c.network.epochs / 3);
  // The two primitives' networks are independent fits (each its own seed and rows): trained side
  // by side, each in one thread, they are the bits of one after the other.
  planner::LegNetwork first_nets[2];
  control::ParallelFor(2, [&](int k) {
    planner::TrainingOptions pass = first_pass;
    pass.seed = c.seed + static_cast<std::uint64_t>(k);
    pass.average = Averages(c, k);
    first_nets[k] = planner::TrainLegNetwork(data.sets[k], pass);
  });
  std::vector<double> group_j(data.group_length.size(), 0.0);
  const std::size_t n = static_cast<std::size_t>(data.sets[0].inputs);
  for (const auto& r : data.rows) {
    double y[planner::kLegModelOutputs];
    first_nets[r.set].Evaluate(&data.sets[r.set].x[r.index * n], y);
    group_j[r.group] += r.length * (std::max(y[0], 0.0) + kWeightMPerDeg * std::max(y[1], 0.0));
  }
  for (const auto& r : data.rows) {
    const double j = std::max(group_j[r.group] / data.group_length[r.group], 0.02);
    data.sets[r.set].weight[r.index] = r.length / (data.group_length[r.group] * j * j);
  }
}

}  // namespace

CalibrationFit FitCalibration(const CalibrationCampaign& c, std::vector<LegOutcome> outcomes,
                              const std::string& command) {
  std::sort(outcomes.begin(), outcomes.end(), [](const LegOutcome& a, const LegOutcome& b) {
    return a.flight != b.flight ? a.flight < b.flight : a.leg < b.leg;
  });
  for (std::size_t i = 1; i < outcomes.size(); ++i)
    if (outcomes[i].flight == outcomes[i - 1].flight && outcomes[i].leg == outcomes[i - 1].leg)
      throw Error(ErrorKind::kMalformedInput, "calibration: flight " + std::to_string(outcomes[i].flight) + " leg " +
                                                  std::to_string(outcomes[i].leg) + " appears twice (a shard merged twice?)");
  CalibrationFit fit;
  planner::PlantAwareModel& m = fit.model;
  m.plant_model = c.nominal.model;
  CalibrationRows data = BuildRows(c, outcomes, m);
  m.observations = static_cast<long>(outcomes.size());
  SetWeights(c, data);
  control::ParallelFor(2, [&](int k) {
    planner::TrainingOptions options = c.network;
    options.seed = c.seed + static_cast<std::uint64_t>(k);
    options.average = Averages(c, k);
    (k == 0 ? m.velocity : m.position) =
        planner::TrainLegNetwork(data.sets[k], options, k == 0 ? &fit.velocity : &fit.position);
  });
  m.velocity_held_out_rms = fit.velocity.held_out_rms;
  m.position_held_out_rms = fit.position.held_out_rms;
  m.campaign_json = c.ToJson();
  m.command = command;
  m.seed = c.seed;
  return fit;
}

}  // namespace tetherplan::campaign
