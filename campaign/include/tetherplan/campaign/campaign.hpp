// A Monte Carlo campaign (docs/campaigns.md): paths x controllers x spacings x plants x trials,
// read from a JSON file, every random thing drawn from its seed.  Parsing expands it: generated
// paths and sampled plants are drawn here, so a campaign is a fixed list of flights, numbered
// in one canonical order that shards, MPI ranks, merge, resume and replay all share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::campaign {

struct CampaignPath {
  std::string name;    // "path1", "gen17"
  std::string origin;  // the file, or "generated"
  model::Polyline corners;
  // A path's own scene (obstacles, limits) and planning mode; without them, the default scene and
  // the campaign's "planning".
  bool has_scene = false;
  planner::Scene scene;
  bool has_planning = false;
  planner::PlanningMode planning = planner::PlanningMode::kOff;
};

struct CampaignPlant {
  std::string name;  // "default", "dynamic", "kinematic3" ...
  model::PlantParams params;
  // The fields a sample varied, with this plant's values (for the completion-against-parameter plots).
  std::vector<std::pair<std::string, double>> varied;
};

// The metric columns a campaign can keep in flights.csv (the contract's metrics and clearances).
const std::vector<std::string>& MetricNames();

struct Campaign {
  std::string name = "campaign";
  std::uint64_t seed = 1;
  int trials = 10;  // per combination
  std::vector<CampaignPath> paths;
  std::vector<control::ControllerKind> controllers;
  std::vector<std::string> spacings;  // "optimized", "uniform:H"
  planner::PlanningMode planning = planner::PlanningMode::kOff;
  int safety_trials = 0;              // per plan (planner::SafetyOptions); the campaign is the test
  model::PlantParams plan_plant;      // what the plans are made for (the executor is configured for it)
  std::vector<CampaignPlant> plants;  // what they fly in
  std::vector<std::string> metrics;   // the columns kept, in MetricNames() order
  std::string canonical;              // the campaign as JSON, files resolved: DIR/campaign.json

  // The planning mode a path is planned with: its own, else the campaign's.
  planner::PlanningMode PlanningOf(int path) const {
    return paths[static_cast<std::size_t>(path)].has_planning ? paths[static_cast<std::size_t>(path)].planning
                                                                : planning;
  }
  // "flights" (bench --flights N): the campaign keeps exactly this many of its Slots() flights,
  // every combination trials - 1 trials and the first ones in canonical order one more
  // (Kept); 0: all of them.
  std::int64_t flights_limit = 0;

  std::int64_t Combinations() const;  // paths x controllers x spacings x plants
  // The flight numbers are [0, Slots()); the campaign flies those Kept(), Flights() of them.
  std::int64_t Slots() const { return Combinations() * trials; }
  std::int64_t Flights() const { return flights_limit > 0 ? flights_limit : Slots(); }
  bool Kept(std::int64_t flight) const {
    if (flight < 0 || flight >= Slots()) return false;
    if (flights_limit <= 0 || flight % trials < trials - 1) return true;
    return flight / trials < flights_limit - Combinations() * (trials - 1);
  }
  std::int64_t Plans() const { return static_cast<std::int64_t>(paths.size() * controllers.size() * spacings.size()); }
};

// One flight's factors, from its index in the canonical order (path, controller, spacing, plant,
// trial; the trial fastest).
struct FlightKey {
  int path = 0, controller = 0, spacing = 0, plant = 0, trial = 0;
  int Plan(const Campaign& c) const {
    return (path * static_cast<int>(c.controllers.size()) + controller) * static_cast<int>(c.spacings.size()) + spacing;
  }
};
FlightKey KeyOf(const Campaign& c, std::int64_t flight);
// The seed a flight flies with (the plant's streams derive from it).
std::uint64_t FlightSeed(const Campaign& c, std::int64_t flight);

// Reads a campaign.  File paths inside it are relative to `base_dir` (the campaign file's own
// directory).  Throws Error(kMalformedInput) naming `source`, the key and the limit for anything
// invalid, Error(kCannotOpen) for a path or plant file that cannot be read.
Campaign ParseCampaignJson(const std::string& text, const std::string& source, const std::string& base_dir);

// Sets the trials per combination and the seed (bench --seed), in `canonical` too, so that
// DIR/campaign.json replays the campaign as it ran.
void Override(Campaign& c, int trials, std::uint64_t seed);
// Sets the campaign's size to exactly `flights` (bench --flights N): the trials per combination
// that reach it, and, where that is more, "flights" in the campaign (in `canonical` too).  Throws
// Error(kUsage) beyond 10^8.
void SetFlights(Campaign& c, std::int64_t flights);

// The built-in suites that are campaigns: "robustness" (1000 generated paths, every controller,
// optimized and uniform spacings, plants varied +-30 % over both models), "optimizer" (the
// optimizer suite's eight missions, its obstacle scene included, every controller, the optimised
// plan and the paper's five densities, in the default plant and three within +-30 %), "paper" (the paper's two
// paths and five densities).  Their JSON is campaign::BuiltinCampaignJson(name).
std::string BuiltinCampaignJson(const std::string& name);
bool IsBuiltinCampaign(const std::string& name);

}  // namespace tetherplan::campaign
